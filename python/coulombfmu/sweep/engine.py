"""Running a sweep on Dask distributed, writing each row as it finishes, and resuming.

``DIR/spec.toml`` (the spec, copied), ``DIR/spec.json`` (what identifies it, for resume),
``DIR/rows/run_NNNNNN.json`` (one per finished run, written atomically: a crash loses nothing
completed), ``DIR/results.parquet`` (all rows, rewritten at the end) and ``DIR/summary.md``.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from .spec import SpecError, SweepSpec


#: runs per task at most, and tasks per worker at least (when there are enough runs)
MAX_BATCH, BATCHES_PER_WORKER = 50, 4


class SweepError(RuntimeError):
    """A sweep that could not run (bad folder, no cluster): the message says why."""


@dataclass
class SweepResult:
    total: int
    ok: int
    failed: int
    reused: int
    wall_s: float
    out: Path

    @property
    def exit_status(self) -> int:
        return 0 if self.failed == 0 else 3


def _prepare(spec: SweepSpec, out: Path) -> dict[int, dict]:
    """Create or check ``out``; the rows already there (a resume) by run number."""
    out.mkdir(parents=True, exist_ok=True)
    ident = out / "spec.json"
    if ident.exists():
        if ident.read_text() != spec.canonical():
            raise SweepError(f"{out}: holds the results of another spec; choose an empty folder (or the same spec "
                             "to resume)")
    elif any(p for p in out.iterdir()):
        raise SweepError(f"{out}: is not empty and holds no sweep; choose an empty folder")
    ident.write_text(spec.canonical())
    shutil.copyfile(spec.source, out / "spec.toml")
    rows = {}
    for f in sorted((out / "rows").glob("run_*.json")) if (out / "rows").is_dir() else []:
        try:
            row = json.loads(f.read_text())
            rows[int(row["run"])] = row
        except (ValueError, KeyError):
            f.unlink()                              # a row cut short by a crash: run it again
    return rows


def _write_row(out: Path, row: dict) -> None:
    d = out / "rows"
    d.mkdir(exist_ok=True)
    tmp = d / f".run_{row['run']:06d}.tmp"
    tmp.write_text(json.dumps(row, allow_nan=True))
    tmp.replace(d / f"run_{row['run']:06d}.json")


def _client(workers: int | None, scheduler: str | None):
    from distributed import Client, LocalCluster
    if scheduler:
        try:
            return Client(scheduler, timeout=30), None
        except Exception as exc:
            raise SweepError(f"cannot connect to the Dask scheduler at {scheduler}: {exc}") from None
    n = workers or os.cpu_count() or 1
    # worker processes, one thread each: one simulation per process (a pythonfmu FMU runs Python in-process,
    # and each worker keeps its system's instances open between runs)
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address="127.0.0.1:0",
                           silence_logs=40)
    return Client(cluster), cluster


def _export_system_fmu(spec: SweepSpec, out: Path, log) -> Path:
    """The system FMU the draws run on, copied into the sweep's folder (``system.fmu``) from its cached
    export; every varied name must be one of its parameters."""
    from fmpy import read_model_description
    from ..cosim.ssd import SspError
    from ..packaging.system_fmu import cached_system_fmu
    from .runner import SYSTEM_FMU
    try:
        fmu = out / SYSTEM_FMU
        shutil.copyfile(cached_system_fmu(Path(spec.system), spec.algorithm, spec.step, log=log), fmu)
    except (SspError, RuntimeError) as exc:
        raise SweepError(f"runner = 'system-fmu': {exc}") from None
    parameters = {v.name for v in read_model_description(str(fmu)).modelVariables if v.causality == "parameter"}
    unknown = [n for n in spec.vary if n not in parameters]
    if unknown:
        raise SweepError(f"runner = 'system-fmu': vary.{unknown[0]!r} is not a parameter of the system FMU (its "
                         "parameters are the components' parameters and the inputs the .ssv files set; "
                         "runner = 'master' sets any input)")
    return fmu


def _failed_row(spec: SweepSpec, k: int, message: str) -> dict:
    from .draws import parameters
    return {"run": k, "status": "failed", "message": message, **parameters(spec, k), "wall_s": math.nan}


def run_sweep(spec: SweepSpec, out: Path, workers: int | None = None, scheduler: str | None = None,
              log=print) -> SweepResult:
    from distributed import as_completed
    from .runner import run_point, run_points
    out = Path(out)
    rows = _prepare(spec, out)
    missing = [k for k in range(spec.total) if k not in rows]
    if spec.runner == "system-fmu" and missing:
        _export_system_fmu(spec, out, log)
    t0 = time.perf_counter()
    log(f"sweep: {spec.total} runs, {len(rows)} already done, {len(missing)} to run")
    if missing:
        client, cluster = _client(workers, scheduler)
        try:
            if client.dashboard_link:
                log(f"sweep: Dask dashboard {client.dashboard_link}")
            # small runs in batches, a few per worker, so that a run costs a Dask task only when it is long
            # enough to be worth one; a batch whose worker died is run again one run per task, so that only
            # the run that kills its worker becomes a failed row
            n_workers = max(1, sum(client.nthreads().values()))
            size = max(1, min(MAX_BATCH, math.ceil(len(missing) / (BATCHES_PER_WORKER * n_workers))))
            batches = [missing[i:i + size] for i in range(0, len(missing), size)]
            tag = os.getpid()
            futures = {client.submit(run_points, spec, batch, str(out), key=f"coulombfmu-runs-{batch[0]}-{tag}",
                                     pure=False, retries=0): batch for batch in batches}
            done = 0
            pending = as_completed(futures)
            for fut in pending:
                batch = futures[fut]
                try:
                    finished = fut.result()
                except Exception as exc:               # the worker died (segfault, OOM)
                    if len(batch) > 1:
                        for k in batch:
                            single = client.submit(run_points, spec, [k], str(out), pure=False, retries=0,
                                                   key=f"coulombfmu-run-{k}-{tag}")
                            futures[single] = [k]
                            pending.add(single)
                        continue
                    finished = [_failed_row(spec, batch[0], f"worker failed: {type(exc).__name__}: {exc}")]
                for row in finished:
                    rows[row["run"]] = row
                    _write_row(out, row)
                    done += 1
                    _progress(log, done, len(missing), rows, t0)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    write_results(out, spec, rows)
    failed = sum(1 for r in rows.values() if r["status"] != "ok")
    return SweepResult(spec.total, spec.total - failed, failed, spec.total - len(missing),
                       time.perf_counter() - t0, out)


def _progress(log, done: int, total: int, rows: dict, t0: float) -> None:
    elapsed = time.perf_counter() - t0
    eta = elapsed / done * (total - done)
    failed = sum(1 for r in rows.values() if r["status"] != "ok")
    if sys.stderr.isatty() or done == total or done % max(1, total // 20) == 0:
        log(f"sweep: {done}/{total} runs, {failed} failed, ETA {eta:.0f} s")


def columns(spec: SweepSpec, rows: dict) -> list[str]:
    fixed = ["run", "status", "message", "wall_s", *spec.vary]
    extra = sorted({c for r in rows.values() for c in r} - set(fixed))
    return fixed + extra


def write_results(out: Path, spec: SweepSpec, rows: dict) -> None:
    import pyarrow as pa
    import pyarrow.parquet as pq
    cols = columns(spec, rows)
    ordered = [rows[k] for k in sorted(rows)]
    table = pa.table({c: _column(c, [r.get(c) for r in ordered]) for c in cols})
    tmp = out / ".results.parquet.tmp"
    pq.write_table(table, tmp)
    tmp.replace(out / "results.parquet")
    from .summary import write_summary
    write_summary(out, spec, ordered)


def _column(name: str, values: list):
    import pyarrow as pa
    if name == "run":
        return pa.array(values, pa.int64())
    if all(v is None or (isinstance(v, (int, float)) and not isinstance(v, bool)) for v in values):
        return pa.array([math.nan if v is None else float(v) for v in values], pa.float64())
    return pa.array([None if v is None else (v if isinstance(v, (str, bool)) else str(v)) for v in values])


def load(out):
    """The result table of a sweep folder (``pyarrow.Table``): results.parquet, or the finished rows
    of a sweep that is still running or was killed."""
    import pyarrow.parquet as pq
    out = Path(out)
    if not (out / "spec.json").is_file():
        raise SweepError(f"{out}: is not a sweep folder (no spec.json)")
    rows_dir = out / "rows"
    n_rows = len(list(rows_dir.glob("run_*.json"))) if rows_dir.is_dir() else 0
    if (out / "results.parquet").is_file():
        table = pq.read_table(out / "results.parquet")
        if table.num_rows >= n_rows:
            return table
    import pyarrow as pa
    vary = list(json.loads((out / "spec.json").read_text())["vary"])
    rows = [json.loads(f.read_text()) for f in sorted(rows_dir.glob("run_*.json"))] if rows_dir.is_dir() else []
    fixed = ["run", "status", "message", "wall_s", *vary]
    cols = fixed + sorted({c for r in rows for c in r} - set(fixed))
    rows.sort(key=lambda r: r["run"])
    return pa.table({c: _column(c, [r.get(c) for r in rows]) for c in cols})


__all__ = ["SpecError", "SweepError", "SweepResult", "load", "run_sweep"]
