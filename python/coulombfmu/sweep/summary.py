"""``DIR/summary.md``: counts, statistics per output, the slowest and the failed runs."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .spec import SweepSpec


def _fmt(x) -> str:
    return f"{x:.6g}" if isinstance(x, float) else str(x)


def output_columns(spec: SweepSpec, rows: list[dict]) -> list[str]:
    fixed = {"run", "status", "message", "wall_s", *spec.vary}
    return sorted({c for r in rows for c, v in r.items() if c not in fixed and isinstance(v, (int, float))
                   and not isinstance(v, bool)})


def write_summary(out: Path, spec: SweepSpec, rows: list[dict]) -> Path:
    ok = [r for r in rows if r["status"] == "ok"]
    failed = [r for r in rows if r["status"] != "ok"]
    what = f"analysis `{spec.analysis}`" if spec.analysis else f"system `{Path(spec.system).name}`"
    lines = [f"# Sweep of {what}", "",
             f"{len(rows)} of {spec.total} runs: {len(ok)} ok, {len(failed)} failed "
             f"({spec.grid_points} grid points x {spec.runs} draws, seed {spec.seed}).", "",
             "| output | runs | min | mean | max | std |", "| --- | --- | --- | --- | --- | --- |"]
    for c in output_columns(spec, ok):
        v = np.array([r[c] for r in ok if isinstance(r.get(c), (int, float)) and math.isfinite(r[c])], float)
        if len(v):
            lines.append(f"| `{c}` | {len(v)} | {v.min():.6g} | {v.mean():.6g} | {v.max():.6g} | {v.std():.3g} |")
    slow = sorted((r for r in rows if math.isfinite(r.get("wall_s", math.nan))), key=lambda r: -r["wall_s"])[:5]
    lines += ["", "Slowest runs:", "", "| run | wall [s] | parameters |", "| --- | --- | --- |"]
    lines += [f"| {r['run']} | {r['wall_s']:.2f} | " + ", ".join(f"`{n}` = {_fmt(r[n])}" for n in spec.vary) + " |"
              for r in slow]
    if failed:
        lines += ["", "Failed runs:", "", "| run | parameters | message |", "| --- | --- | --- |"]
        lines += [f"| {r['run']} | " + ", ".join(f"`{n}` = {_fmt(r[n])}" for n in spec.vary)
                  + f" | {r['message'].splitlines()[0] if r['message'] else ''} |" for r in failed]
    path = out / "summary.md"
    path.write_text("\n".join(lines) + "\n")
    return path
