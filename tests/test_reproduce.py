"""`coulombfmu reproduce --quick`: every status follows from the numbers; inputs move results as the
equations say; the report is a readable document."""

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from coulombfmu.analysis import reproduce as rp

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def report(fmu_paths, tmp_path_factory):
    from coulombfmu.fmi.build import build_systems
    build_systems(ROOT, log=lambda *_: None)
    out = tmp_path_factory.mktemp("report")
    exe = Path(sys.executable).parent / "coulombfmu"
    res = subprocess.run([str(exe), "reproduce", "--quick", "--out", str(out)], capture_output=True, text=True,
                         timeout=600, cwd=ROOT)
    assert res.returncode == 0, res.stderr[-3000:]
    return out


def test_every_status_is_computed_from_the_numbers(report):
    rows = json.loads((report / "results.json").read_text())
    assert len(rows) >= 30 and len({r["id"] for r in rows}) == len(rows)
    for r in rows:
        assert set(r) >= {"id", "published", "ours", "unit", "rel_diff", "status"}
        expected, rel = rp.status_of(r["published"], r["ours"], r["tolerance"],
                                     r["status"] != "not reproducible", r["kind"])
        assert expected == r["status"], r["id"]
        if rel is not None:
            assert math.isclose(rel, r["rel_diff"], rel_tol=1e-12, abs_tol=1e-300)
    statuses = {r["status"] for r in rows}
    assert statuses <= {"agrees", "differs", "not reproducible"} and "agrees" in statuses
    # no fakes: rows that cannot be reproduced say why
    for r in rows:
        if r["status"] != "agrees":
            assert len(r["note"]) > 20, r["id"]


def test_report_has_every_figure_with_a_caption(report):
    text = (report / "report.md").read_text()
    figs = sorted((report / "figures").glob("*.png"))
    needed = ["000_fig4", "000_fig6_7", "001_fig9", "001_fig12", "001_fig13", "001_fig14", "002_fig3_4",
              "004_fig3_4", "004_fig5", "004_fig6_7"]
    for n in needed:
        match = [f for f in figs if f.name.startswith(n)]
        assert match, n
        assert f"figures/{match[0].name}" in text
        caption = text.split(f"figures/{match[0].name})", 1)[1].splitlines()[2]
        assert caption.startswith("*Seed") and len(caption) > 60
    for seed in rp.SEEDS:
        assert f"## Seed {seed}" in text


def test_changing_the_craft_mass_moves_table_4_as_eq_6_says(tmp_path):
    # Eq. 6: sum Q_i Q_j ... = k_c m a, so reduced charges scale with sqrt(m); the normalized
    # voltages (Eq. 16, Q / sqrt(m L^3)) do not change.
    base = {r.id: r for r in rp.seed001(rp.Config(quick=True, out=tmp_path / "a"))}
    heavy = {r.id: r for r in rp.seed001(rp.Config(quick=True, mass=600.0, out=tmp_path / "b"))}
    assert math.isclose(heavy["001.table4.3z.V0r0"].ours / base["001.table4.3z.V0r0"].ours, 2.0, rel_tol=1e-9)
    assert math.isclose(heavy["001.table4.3x.V0r0"].ours, base["001.table4.3x.V0r0"].ours, rel_tol=1e-9)
    assert heavy["001.table4.3z.V0r0"].status == "differs" and base["001.table4.3z.V0r0"].status == "agrees"
