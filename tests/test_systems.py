"""SSP systems through the master: schema, portability (libcosim), references, recording, bad input."""

import math
import signal
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest

from coulombfmu.analysis.static_formations import OMEGA_GEO_SEED001, formation_positions, solve_equilibrium
from coulombfmu.cosim import load, references
from coulombfmu.cosim.master import SimulationError, run_system
from coulombfmu.cosim.results import recover
from coulombfmu.cosim.ssd import SspError, read_ssd, validate_schema
from coulombfmu.cosim.systems import SYSTEMS
from coulombfmu.fmi.build import build_systems
from coulombfmu.physics import cw
from coulombfmu.physics import electrostatics as es

ROOT = Path(__file__).resolve().parents[1]
SSP = ROOT / "build" / "ssp"


@pytest.fixture(scope="module")
def ssp_paths(fmu_paths):
    return {p.stem: p for p in build_systems(ROOT, log=lambda *_: None)}


def positions(d, comp, n=3):
    return np.column_stack([d[f"{comp}.r[{i}]"] for i in range(1, n + 1)])


@pytest.mark.parametrize("name", sorted(SYSTEMS))
def test_ssd_validates_against_the_ssp_schema_and_is_current(name, tmp_path):
    ssd = ROOT / "ssp" / name / "SystemStructure.ssd"
    assert validate_schema(ssd) == []
    sys.path.insert(0, str(ROOT / "tools"))
    try:
        from make_systems import generate
    finally:
        sys.path.pop(0)
    for f in generate(tmp_path):
        rel = f.relative_to(tmp_path)
        assert (ROOT / "ssp" / rel).read_bytes() == f.read_bytes(), f"ssp/{rel} is stale: run tools/make_systems.py"
    assert (ROOT / "ssp" / name / "README.md").is_file()


@pytest.mark.parametrize("name", sorted(SYSTEMS))
def test_libcosim_gives_the_same_trajectories(ssp_paths, name):
    # libcosim's fixed-step algorithm is Jacobi; 20 steps in both, every Real output compared.
    pytest.importorskip("libcosimpy")
    res = subprocess.run([sys.executable, str(ROOT / "tests" / "libcosim_compare.py"), str(ssp_paths[name]), "20"],
                         capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr[-2000:]
    import json
    out = json.loads(res.stdout.strip().splitlines()[-1])
    assert out["compared"] > 100 and out["worst"] <= 1e-9, out


def test_tether_converges_to_the_monolithic_reference_at_first_order(ssp_paths, tmp_path):
    t_end = 7200.0
    ref = references.two_craft_tether(t_end)
    errors = []
    for h in (40.0, 20.0, 10.0):
        res = run_system(ssp_paths["TwoCraftTether"], stop=t_end, step=h, progress=False)
        r = np.concatenate([[res.final[f"craft{k}"][f"r[{i}]"] for i in (1, 2, 3)] for k in (1, 2)])
        errors.append(np.linalg.norm(r - np.concatenate((ref[0:3], ref[6:9]))))
    # zero-order-hold coupling is first order in the communication step: halving h halves the error
    assert errors[0] > errors[1] > errors[2]
    for a, b in zip(errors, errors[1:]):
        assert 1.6 < a / b < 2.5
    assert errors[-1] < 1e-3


def test_two_craft_tether_holds_25_m_for_a_day(ssp_paths, tmp_path):
    out = tmp_path / "tether.mcap"
    run_system(ssp_paths["TwoCraftTether"], step=30.0, out=out, progress=False)
    d = load(out)
    sep = np.linalg.norm(positions(d, "craft2") - positions(d, "craft1"), axis=1)
    t = d["time"]
    assert t[-1] == 86400.0 and math.isclose(sep[0], 25.1, rel_tol=1e-12)
    assert np.max(np.abs(sep[t >= 3 * 3600] - 25.0)) < 0.01          # within 1 cm after the transient
    assert np.max(np.abs(d["chg1.V"])) < 50e3 and np.max(np.abs(d["chg2.V"])) < 50e3
    assert 0.1 < d["chg1.P_beam"][-1] + d["chg2.P_beam"][-1] < 20     # beam power of watt order


def static_jacobian(V):
    """Linearized 3-craft dynamics about the x-axis equilibrium with the given (constant) potentials."""
    P = formation_positions("3x", 10.0)
    A, B = cw.system_matrices(OMEGA_GEO_SEED001)
    q = es.sphere_charge(np.asarray(V), 1.0)

    def f(y):
        r = y.reshape(3, 6)[:, :3]
        F = es.point_charge_forces(r, q, math.inf)
        return np.concatenate([A @ y.reshape(3, 6)[k] + B @ (F[k] / 150.0) for k in range(3)])
    y0 = np.concatenate([np.concatenate((P[k], np.zeros(3))) for k in range(3)])
    J = np.empty((18, 18))
    for j in range(18):
        e = np.zeros(18)
        e[j] = 1e-4
        J[:, j] = (f(y0 + e) - f(y0 - e)) / 2e-4
    return J, y0


def test_three_craft_static_holds_and_departs_along_the_unstable_mode(ssp_paths, tmp_path):
    run_system(ssp_paths["ThreeCraftStatic"], stop=3600.0, out=tmp_path / "hold.mcap", progress=False)
    d = load(tmp_path / "hold.mcap")
    P = formation_positions("3x", 10.0)
    dev = max(np.max(np.linalg.norm(positions(d, f"craft{k}") - P[k], axis=1)) for k in range(3))
    assert dev < 1e-3                                                   # holds to 1 mm for an hour
    # perturbed by 1 mm: the deviation grows at the unstable eigenvalue of the linearized system
    run_system(ssp_paths["ThreeCraftStatic"], stop=19800.0, step=10.0, overrides=["craft1.r0[1]=10.001"],
               out=tmp_path / "depart.mcap", progress=False)
    d = load(tmp_path / "depart.mcap")
    eq = solve_equilibrium(P, 150.0, OMEGA_GEO_SEED001)
    J, y0 = static_jacobian(eq.potentials(1.0))
    w, vecs = np.linalg.eig(J)
    k = int(np.argmax(w.real))
    lam_u = w[k].real
    assert lam_u > 0
    t = d["time"]
    y = np.column_stack([np.column_stack((positions(d, f"craft{j}"), np.column_stack([d[f"craft{j}.v[{i}]"] for i in (1, 2, 3)])))
                         for j in range(3)])
    delta = y - y0
    # Window 3.5-5.5 h: the second unstable mode (1.8e-4 1/s here) has decayed to ~15 % of the first
    # relative to it, and the deviation (below 1 m) is still small against L = 10 m; both bias the
    # fitted rate by a few percent, hence the 8 % tolerance.
    late = (t > 3.5 * 3600) & (t < 5.5 * 3600)
    slope = np.polyfit(t[late], np.log(np.linalg.norm(delta[late][:, [0, 1, 2, 6, 7, 8, 12, 13, 14]], axis=1)), 1)[0]
    assert abs(slope / lam_u - 1) < 0.08
    u = vecs[:, k].real
    pos_idx = [0, 1, 2, 6, 7, 8, 12, 13, 14]
    at = np.argmin(np.abs(t - 5.5 * 3600))
    cosang = abs(delta[at][pos_idx] @ u[pos_idx]) / (np.linalg.norm(delta[at][pos_idx]) * np.linalg.norm(u[pos_idx]))
    assert cosang > 0.99


def test_charging_transient_system_reproduces_fig_12(ssp_paths, tmp_path):
    run_system(ssp_paths["ChargingTransient"], out=tmp_path / "c.mcap", progress=False)
    d = load(tmp_path / "c.mcap")
    reached = d["time"][np.argmax(d["chg.V"] >= 0.999 * 6000.0)]
    assert 4e-3 <= reached <= 16e-3 and np.max(d["chg.P_beam"]) <= 0.2 * (1 + 1e-9)


def test_despin_torque_slows_the_spin(ssp_paths, tmp_path):
    run_system(ssp_paths["ElectrostaticDespin"], stop=4000.0, out=tmp_path / "s.mcap", progress=False)
    d = load(tmp_path / "s.mcap")
    w = d["att.omega[3]"]
    assert w[0] == pytest.approx(3e-4) and w[-1] < 0.8 * w[0] and np.all(np.diff(w) <= 1e-15)


def final_positions(res, comps):
    return np.array([[res.final[c][f"r[{i}]"] for i in (1, 2, 3)] for c in comps])


def convergence(run, reference, steps):
    """Max-norm errors against the monolithic reference at each step, and their successive ratios."""
    errors = [np.abs(run(h) - reference).max() for h in steps]
    return errors, [a / b for a, b in zip(errors, errors[1:])]


# Halving the step must divide the coupling error by 2 for the zero-order hold (first order) and by 4
# for the midpoint extrapolation (second order); the bands allow for the pre-asymptotic part.
FIRST, SECOND = (1.7, 2.3), (3.5, 4.6)


@pytest.mark.parametrize("algorithm, coupling, band", [("gauss-seidel", "zoh", FIRST),
                                                       ("gauss-seidel", "extrapolate", SECOND),
                                                       ("jacobi", "extrapolate", SECOND)])
def test_three_craft_static_converges_to_the_monolithic_reference(ssp_paths, algorithm, coupling, band):
    ref = references.three_craft_static(7200.0, dx1=1e-3)
    errors, ratios = convergence(lambda h: final_positions(run_system(
        ssp_paths["ThreeCraftStatic"], stop=7200.0, step=h, overrides=["craft1.r0[1]=10.001"], progress=False,
        algorithm=algorithm, coupling=coupling), ["craft0", "craft1", "craft2"]), ref, (40.0, 20.0, 10.0))
    assert all(band[0] < r < band[1] for r in ratios), (errors, ratios)


@pytest.mark.parametrize("coupling, band", [("zoh", FIRST), ("extrapolate", SECOND)])
def test_periodic_in_plane_converges_to_the_monolithic_reference(ssp_paths, coupling, band):
    # One 2.4 h period with SRP and the varying Debye length. The zero-order hold of a Coulomb force
    # that turns over on the orbit's time scale costs ~20 m per period at 60 s (the cause of the
    # Table 3-4 differences in the verification report); the midpoint extrapolation ~0.15 m.
    ref = references.periodic_in_plane(8640.0)
    errors, ratios = convergence(lambda h: final_positions(run_system(
        ssp_paths["PeriodicInPlane"], stop=8640.0, step=h, progress=False, coupling=coupling),
        ["craft1", "craft2"]), ref, (60.0, 30.0, 15.0))
    assert all(band[0] < r < band[1] for r in ratios), (errors, ratios)
    assert errors[0] < (30.0 if coupling == "zoh" else 0.3)


@pytest.mark.parametrize("coupling, band", [("zoh", FIRST), ("extrapolate", SECOND)])
def test_despin_converges_to_the_monolithic_reference(ssp_paths, coupling, band):
    ref = references.electrostatic_despin(4000.0)

    def attitude(h):
        att = run_system(ssp_paths["ElectrostaticDespin"], stop=4000.0, step=h, progress=False,
                         coupling=coupling).final["att"]
        return np.array([att[f"q[{i}]"] for i in (1, 2, 3, 4)])
    errors, ratios = convergence(attitude, ref[:4], (40.0, 20.0, 10.0))
    assert all(band[0] < r < band[1] for r in ratios), (errors, ratios)


def test_charging_transient_equals_the_monolithic_reference_at_every_step(ssp_paths, tmp_path):
    # The environment is constant, so there is no coupling error at all: the co-simulation must match
    # the one-ODE solution (Radau, rtol 1e-10) at every step, to 1e-8 of the 6 kV command.
    times = np.array([0.005, 0.01, 0.02, 0.03])
    ref = references.charging_transient(times)
    for h in (1e-3, 5e-4, 2.5e-4):
        run_system(ssp_paths["ChargingTransient"], step=h, out=tmp_path / "c.mcap", progress=False)
        d = load(tmp_path / "c.mcap")
        assert np.abs(np.interp(times, d["time"], d["chg.V"]) - ref).max() < 6e3 * 1e-8, h


def test_mcap_layout_time_and_poses(ssp_paths, tmp_path):
    from mcap.reader import make_reader
    from foxglove_schemas_protobuf.FrameTransform_pb2 import FrameTransform
    out = tmp_path / "r.mcap"
    run_system(ssp_paths["TwoCraftTether"], stop=100.0, out=out, progress=False)
    with open(out, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        topics = {c.topic for c in summary.channels.values()}
        assert {"/craft1", "/coulomb", "/control", "/tf"} <= topics
        assert all(c.message_encoding == "protobuf" for c in summary.channels.values())
        tf = [(m.log_time, FrameTransform.FromString(m.data)) for s, c, m in reader.iter_messages(topics=["/tf"])]
    assert [lt for lt, _ in tf[::2]] == [k * 10_000_000_000 for k in range(11)]      # integer ns from step count
    assert all(ft.timestamp.ToNanoseconds() == lt for lt, ft in tf)
    d = load(out)
    assert "craft1.r[1]" in d and d["time"][-1] == 100.0 and d["craft1.r[1]"][0] == -12.5


def test_recorded_selection_and_interval(ssp_paths, tmp_path):
    """--record keeps exactly the matching outputs (brackets literal), --interval thins the time base,
    and the values are those of the full recording at the same steps."""
    full, part = tmp_path / "full.mcap", tmp_path / "part.mcap"
    run_system(ssp_paths["TwoCraftTether"], stop=200.0, out=full, progress=False)
    run_system(ssp_paths["TwoCraftTether"], stop=200.0, out=part, progress=False, interval=4,
               record=["craft?.r[*]", "coulomb.body[1].F[1]"])
    a, b = load(full), load(part)
    assert set(b) == {"time", "coulomb.body[1].F[1]"} | {f"craft{c}.r[{i}]" for c in (1, 2) for i in (1, 2, 3)}
    assert np.array_equal(b["time"], a["time"][::4]) and b["time"][-1] == 200.0
    for key in set(b) - {"time"}:
        assert np.array_equal(b[key], a[key][::4]), key
    with pytest.raises(SspError, match=r"--record 'craft1.r1' matches no output"):
        run_system(ssp_paths["TwoCraftTether"], stop=10.0, out=tmp_path / "x.mcap", progress=False,
                   record=["craft1.r1"])


def test_a_killed_run_leaves_a_recoverable_mcap(ssp_paths, tmp_path):
    out = tmp_path / "killed.mcap"
    code = ("import sys; from pathlib import Path; from coulombfmu.cosim.master import run_system; "
            f"run_system(Path({str(ssp_paths['TwoCraftTether'])!r}), out=Path({str(out)!r}), progress=False, "
            "flush_seconds=0.3)")
    proc = subprocess.Popen([sys.executable, "-c", code])
    deadline = time.time() + 60
    while time.time() < deadline and (not out.exists() or out.stat().st_size < 200_000):
        time.sleep(0.2)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    data = recover(out)
    assert len(data["time"]) > 10 and np.all(np.diff(data["time"]) > 0)
    assert np.all(np.isfinite(data["craft1.r[1]"]))
    assert load(out)["time"].shape == data["time"].shape          # load() falls back to recovery


def corrupt(ssp: Path, tmp: Path, edit) -> Path:
    folder = tmp / "sys"
    with zipfile.ZipFile(ssp) as z:
        z.extractall(folder)
    ssd = folder / "SystemStructure.ssd"
    ssd.write_text(edit(ssd.read_text()))
    return ssd


def test_missing_fmu_is_reported(ssp_paths, tmp_path):
    ssd = corrupt(ssp_paths["ChargingTransient"], tmp_path, lambda s: s)
    (tmp_path / "sys" / "resources" / "PlasmaCharging.fmu").unlink()
    with pytest.raises(SspError, match=r"component 'chg': FMU 'resources/PlasmaCharging.fmu' not found"):
        run_system(ssd, progress=False)


def test_connection_to_an_unknown_variable(ssp_paths, tmp_path):
    ssd = corrupt(ssp_paths["ChargingTransient"], tmp_path,
                  lambda s: s.replace('endConnector="lambda_D"', 'endConnector="lambda_X"'))
    with pytest.raises(SspError, match=r"connector chg.lambda_X is not declared"):
        read_ssd(ssd)
    ssd.write_text(ssd.read_text().replace('name="lambda_D" kind="input"', 'name="lambda_X" kind="input"'))
    with pytest.raises(SspError, match=r"connector chg.lambda_X is not a variable of PlasmaCharging"):
        run_system(ssd, progress=False)


def test_type_mismatch_is_reported(ssp_paths, tmp_path):
    ssd = corrupt(ssp_paths["ChargingTransient"], tmp_path, lambda s: s.replace(
        '<ssd:Connector name="sunlit" kind="input">\n            <ssc:Real/>',
        '<ssd:Connector name="sunlit" kind="input">\n            <ssc:Integer/>'))
    with pytest.raises(SspError, match=r"env.sunlit \(Real\) -> chg.sunlit \(Integer\): type mismatch"):
        read_ssd(ssd)


def test_parameter_out_of_range_stops_at_initialization(ssp_paths, tmp_path):
    out = tmp_path / "bad.mcap"
    with pytest.raises(SimulationError, match=r"(?s)component 'chg' failed at t = 0 s in initialization.*radius = -1.0 m is invalid"):
        run_system(ssp_paths["ChargingTransient"], overrides=["chg.radius=-1"], out=out, progress=False)


def test_failure_mid_run_names_component_and_time_and_keeps_results(ssp_paths, tmp_path):
    out = tmp_path / "collapse.mcap"
    # a strongly charged combiner pulls the (opposite) collectors onto itself: the bodies overlap
    with pytest.raises(SimulationError) as info:
        run_system(ssp_paths["ThreeCraftStatic"], overrides=["control.V_const[1]=200000"], out=out, progress=False)
    msg = str(info.value)
    assert "component 'coulomb' failed at t = " in msg and "overlap" in msg
    d = load(out)
    assert len(d["time"]) > 3 and np.all(np.isfinite(d["craft1.r[1]"]))


def test_cli_run_exit_code_and_message(ssp_paths, tmp_path):
    exe = Path(sys.executable).parent / "coulombfmu"
    res = subprocess.run([str(exe), "run", str(ssp_paths["ChargingTransient"]), "--set", "chg.radius=0"],
                         capture_output=True, text=True)
    assert res.returncode == 1 and "radius = 0.0 m is invalid" in res.stderr


def test_cli_plot_writes_a_png(ssp_paths, tmp_path):
    out = tmp_path / "c.mcap"
    run_system(ssp_paths["ChargingTransient"], out=out, progress=False)
    exe = Path(sys.executable).parent / "coulombfmu"
    res = subprocess.run([str(exe), "plot", str(out), "--vars", "chg.V", "chg.P_beam"], capture_output=True, text=True)
    png = out.with_suffix(".png")
    assert res.returncode == 0 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
