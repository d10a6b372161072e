"""Every C kernel of the native FMUs (fmus/native/) against its Python twin (python/coulombfmu/physics/,
control/), on random inputs, through a test-only binding (tests/native_kernels/binding.c, loaded with
ctypes) -- not only through the FMI API.

Two kinds of twins:
- the same operations in the same order (physics/floats.py, the fixed-order loops, the integrators that
  are ports of each other): the results must be the same bits. A difference means one side changed.
- where the Python twin calls LAPACK (the MSM elastance, the AFM and point-charge capacitances) the C side
  factors with its own Cholesky/LU: they agree to round-off times the conditioning of the elastance
  (the tolerance of each test says what was measured and why it holds).

The library is built here with -Werror; COULOMBFMU_KERNEL_CFLAGS adds flags (tests/test_sanitizers.py
builds it with AddressSanitizer and UBSan).
"""

from __future__ import annotations

import ctypes
import json
import math
import os
import shutil
import struct
import sys
import subprocess
from pathlib import Path

import numpy as np
import pytest

from coulombfmu.control import charge_control, eglider
from coulombfmu.packaging import native
from coulombfmu.physics import (airless_body, charging, cw, field_force, kepler, plasma, relative_motion,
                                rigid_body, spherical_harmonics as sh)
from coulombfmu.physics.body_models import load_body_model
from coulombfmu.physics.field_grid import load_field_grid
from coulombfmu.physics.integrators import Dop853
from coulombfmu.physics.interaction import AfmModel, MsmModel, PointChargeModel
from coulombfmu.physics.rotations import dcm_from_quaternion_list

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "python" / "coulombfmu" / "data"
N_RANDOM = 200

pytestmark = pytest.mark.skipif(shutil.which(os.environ.get("COULOMBFMU_CC", "cc")) is None,
                                reason="needs a C compiler")

D = ctypes.c_double
P = ctypes.POINTER(ctypes.c_double)


@pytest.fixture(scope="module")
def lib(tmp_path_factory):
    out = tmp_path_factory.mktemp("kernels")
    # the runtime as an FMU's sources/ hold it (layer folders, generated headers in numerics/), without
    # the FMI glue (binding.c stands in for it) and the system FMU's container (a model)
    tree = out / "sources"
    for rel, data in native.runtime_files(ROOT).items():
        (tree / rel).parent.mkdir(parents=True, exist_ok=True)
        (tree / rel).write_bytes(data)
    sources = [tree / rel for rel in sorted(native.runtime_files(ROOT))
               if rel.endswith(".c") and rel not in ("runtime/fmi2_glue.c", "runtime/fmi3_glue.c", "runtime/instance.c",
                                                     "runtime/fmu_state.c")
               and not rel.startswith("system/")]
    cc = native.compiler()
    extra = os.environ.get("COULOMBFMU_KERNEL_CFLAGS", "").split()
    so = out / "libkernels.so"
    subprocess.run([*cc, "-O2", "-std=c99", "-Wall", "-Wextra", "-Werror", "-fPIC", "-shared", "-fvisibility=hidden",
                    *extra, "-I", str(tree), "-o", str(so),
                    str(ROOT / "tests" / "native_kernels" / "binding.c"), *map(str, sources), "-lm"],
                   check=True, capture_output=True, text=True)
    return ctypes.CDLL(str(so))


def arr(values) -> ctypes.Array:
    flat = np.asarray(values, dtype=float).ravel()
    return (D * len(flat))(*flat)


def out(n: int) -> ctypes.Array:
    return (D * n)()


def paths(*files) -> ctypes.Array:
    return (ctypes.c_char_p * len(files))(*[str(f).encode() for f in files])


def why() -> ctypes.Array:
    return ctypes.create_string_buffer(4096)


def rng(seed: int) -> np.random.Generator:
    return np.random.default_rng(seed)


def random_unit_quaternion(g) -> np.ndarray:
    q = g.normal(size=4)
    return q / np.linalg.norm(q)


# -- orbits ------------------------------------------------------------------------------------------------

def test_kepler_is_its_twin(lib):
    g = rng(1)
    for _ in range(N_RANDOM):
        M, e = float(g.uniform(-20, 20)), float(g.uniform(0, 0.99))
        o = out(3)
        lib.k_kepler(D(M), D(e), o)
        nu = kepler.true_anomaly(M, e)
        assert list(o) == [kepler.eccentric_anomaly(M, e), nu, kepler.mean_anomaly_from_true(nu, e)]


def test_the_cw_transition_matrices_are_their_twins(lib):
    g = rng(2)
    for _ in range(N_RANDOM):
        n, t = float(10 ** g.uniform(-6, -2)), float(g.uniform(-1e5, 1e5))
        Phi, Gamma = out(36), out(18)
        lib.k_cw(D(n), D(t), Phi, Gamma)
        assert list(Phi) == [x for row in cw.stm_list(n, t) for x in row]
        assert list(Gamma) == [x for row in cw.forced_response_list(n, t) for x in row]


def test_the_cw_equations_are_their_twin_and_the_transition_matrices_derivative(lib):
    """cw_rhs (the Model Exchange right-hand side of model 1) against cw.rhs_list bit for bit, and against the
    matrices of the same equations, A X + B a (cw.system_matrices, the ones the tests check the transition
    matrices with through expm), to round-off."""
    g = rng(30)
    for _ in range(N_RANDOM):
        n = float(10 ** g.uniform(-6, -2))
        X, a = g.normal(size=6) * [1e3, 1e3, 1e3, 1.0, 1.0, 1.0], g.normal(size=3) * 1e-5
        dX = out(6)
        lib.k_cw_rhs(D(n), arr(X), arr(a), dX)
        assert list(dX) == cw.rhs_list(X.tolist(), n, a.tolist())
        A, B = cw.system_matrices(n)
        expected = A @ X + B @ a
        assert np.allclose(list(dX), expected, rtol=1e-14, atol=1e-15 * np.abs(expected).max())


def test_the_next_eclipse_boundary_is_its_twin_and_where_sunlit_changes(lib):
    """next_eclipse_boundary (PlasmaEnvironment's time events) against its Python twin, and the definition:
    is_sunlit is constant on (t, next) and changes at next."""
    from coulombfmu.physics import environment_model as em
    g = rng(31)
    nxt = ctypes.c_double()
    for _ in range(N_RANDOM):
        start, duration = float(g.uniform(0, 1e4)), float(g.choice([0.0, g.uniform(1, 5e3)]))
        period = float(g.choice([0.0, duration + g.uniform(1, 1e4)]))
        t = float(g.uniform(0, 5e4))
        defined = lib.k_next_eclipse(D(t), D(start), D(duration), D(period), ctypes.byref(nxt))
        expected = em.next_eclipse_boundary(t, start, duration, period)
        assert (nxt.value if defined else None) == expected
        if expected is not None:
            lit = em.is_sunlit(t, start, duration, period)
            assert all(em.is_sunlit(t + f * (expected - t), start, duration, period) == lit for f in (0.25, 0.5, 0.99))
            assert em.is_sunlit(expected, start, duration, period) != lit or em.is_sunlit(expected + 1e-6 * max(1.0, expected), start, duration, period) != lit


def test_relative_motion_is_its_twin(lib):
    g = rng(3)
    for _ in range(N_RANDOM):
        r, v, a = g.normal(size=3) * 1e3, g.normal(size=3), g.normal(size=3) * 1e-6
        d, w, w_dot, mu = float(g.uniform(7e6, 4.2e7)), float(g.uniform(1e-5, 1e-3)), float(g.normal() * 1e-9), 3.986e14
        o = out(3)
        lib.k_rotating_frame_acceleration(arr(r), arr(v), D(d), D(w), D(w_dot), D(mu), arr(a), o)
        assert list(o) == relative_motion._rotating_frame_acceleration(r.tolist(), v.tolist(), d, w, w_dot, mu,
                                                                       a.tolist())
        theta, omega = float(g.uniform(-7, 7)), float(g.uniform(1e-5, 1e-3))
        o = out(12)
        lib.k_hill_inertial(arr(r), arr(v), D(theta), D(omega), o)
        dR, dV = relative_motion.hill_to_inertial_list(r.tolist(), v.tolist(), theta, omega)
        rH, vH = relative_motion.inertial_to_hill_list(r.tolist(), v.tolist(), theta, omega)
        assert list(o) == [*dR, *dV, *rH, *vH]
        e, M0, t = float(g.uniform(0, 0.9)), float(g.uniform(-3, 3)), float(g.uniform(0, 1e5))
        chief = relative_motion.ChiefOrbit(mu, w, e, M0)
        o = out(10)
        lib.k_chief(D(mu), D(w), D(e), D(M0), D(t), o)
        nu, dd, nu_dot, nu_ddot = chief.anomaly_rates(t)
        R, V = chief.state_from_anomaly_list(nu, dd, nu_dot)
        assert list(o) == [nu, dd, nu_dot, nu_ddot, *R, *V]


# -- rigid body ----------------------------------------------------------------------------------------------

def random_inertia(g) -> np.ndarray:
    A = g.normal(size=(3, 3))
    return A @ A.T + np.diag(g.uniform(10, 100, size=3))


def test_rigid_body_kernels_are_their_twins(lib):
    g = rng(4)
    for _ in range(N_RANDOM):
        J = random_inertia(g)
        Jl = J.tolist()
        J_inv = rigid_body.inverse_3x3_list(Jl)
        o = out(9)
        lib.k_inverse3(arr(J), o)
        assert list(o) == [x for row in J_inv for x in row]
        y = [*random_unit_quaternion(g), *(g.normal(size=3) * 0.01)]
        L = (g.normal(size=3) * 1e-4).tolist()
        o = out(7)
        lib.k_attitude_rhs(arr(y), arr(J), arr(L), o)
        assert list(o) == rigid_body.attitude_rhs_list(y, Jl, J_inv, L)
        R = (g.normal(size=3) * 7e6).tolist()
        G, T = out(9), out(3)
        lib.k_gravity_gradient(arr(R), D(3.986e14), arr(J), G, T)
        Gp = rigid_body.gravity_gradient_tensor_list(R, 3.986e14)
        assert list(G) == [x for row in Gp for x in row]
        assert list(T) == rigid_body.gravity_gradient_torque_list(Gp, Jl)
        q = g.normal(size=4) * 3             # not unit: both normalize first
        o = out(9)
        lib.k_dcm(arr(q), o)
        assert list(o) == [x for row in dcm_from_quaternion_list(q.tolist()) for x in row]


def test_dop853_takes_the_same_steps_as_its_twin(lib):
    """The C integrator is a port of physics/integrators.Dop853: the same steps, the same evaluations, the
    same proposed next step carried across communication steps, the same bits."""
    g = rng(5)
    for _ in range(30):
        J = random_inertia(g)
        L = (g.normal(size=3) * 1e-3).tolist()
        y0 = [*random_unit_quaternion(g), *(g.normal(size=3) * 0.05)]
        calls, t_end = int(g.integers(1, 20)), float(g.uniform(10, 2000))
        rtol, atol = 10 ** float(g.uniform(-12, -6)), 1e-12
        y, stats = arr(y0), out(3)
        assert lib.k_attitude_dop853(arr(J), arr(L), y, D(t_end), calls, D(rtol), D(atol), stats) == 0
        Jl = J.tolist()
        J_inv = rigid_body.inverse_3x3_list(Jl)
        integrator = Dop853(rtol, [atol] * 7)
        yp, h = list(y0), t_end / calls
        for k in range(calls):
            yp = integrator.integrate(lambda t, s: rigid_body.attitude_rhs_list(s, Jl, J_inv, L), k * h, yp, (k + 1) * h)
        assert list(y) == yp
        assert list(stats) == [integrator.steps, integrator.evaluations, integrator.h]


# -- electrostatics ------------------------------------------------------------------------------------------

def random_body(g, path: Path, max_spheres: int = 8) -> Path:
    """A body model of well-separated spheres (elastance far from singular) written as a geometry file."""
    n = int(g.integers(1, max_spheres + 1))
    cells = g.choice(27, size=n, replace=False)
    spheres = [{"position": [float(c // 9 - 1 + g.uniform(-0.1, 0.1)), float(c // 3 % 3 - 1 + g.uniform(-0.1, 0.1)),
                             float(c % 3 - 1 + g.uniform(-0.1, 0.1))], "radius": float(g.uniform(0.1, 0.35))}
               for c in cells]
    path.write_text(json.dumps({"name": path.stem, "spheres": spheres}))
    return path


def random_scene(g, n: int, spread: float = 12.0):
    r = np.zeros((n, 3))
    for b in range(1, n):            # each body at least `spread` from every other: outside their bounding spheres
        while True:
            r[b] = g.normal(size=3) * spread
            if all(np.linalg.norm(r[b] - r[c]) > spread for c in range(b)):
                break
    C = np.array([dcm_from_quaternion_list(random_unit_quaternion(g).tolist()) for _ in range(n)])
    V = g.uniform(-3e4, 3e4, size=n)
    return r, C, V


def assert_vectors_close(got, expected, rtol, what):
    """Each row (a body's vector) to rtol of the largest row: components near zero carry the round-off of
    the vector's size, not their own."""
    got, expected = np.asarray(got).reshape(np.shape(expected)), np.asarray(expected)
    scale = np.abs(expected).max()
    assert np.all(np.abs(got - expected) <= rtol * scale), (what, np.abs(got - expected).max() / scale)


#: MSM and AFM through LAPACK (Python) and the runtime's Cholesky/LU (C): measured 2e-14 relative at most on
#: these bodies (condition numbers of the elastance below 1e3); 1e-11 leaves room for a thousand times that.
LAPACK_RTOL = 1e-11


def test_msm_is_its_twin(lib, tmp_path):
    g = rng(6)
    solvers = {1: (True, "direct"), 2: (True, "block"), 3: (False, "direct")}
    for trial in range(40):
        n = int(g.integers(2, 5))
        files = [random_body(g, tmp_path / f"b{trial}_{b}.json") for b in range(n)]
        r, C, V = random_scene(g, n)
        lam, law, solver = float(10 ** g.uniform(0.5, 3)), int(g.integers(1, 3)), int(g.integers(1, 4))
        F, L, Q, dip, w = out(3 * n), out(3 * n), out(n), out(3 * n), why()
        assert lib.k_msm(n, paths(*files), arr(r), arr(C), arr(V), D(lam), law, solver, F, L, Q, dip, w, 4096) == 0, \
            w.value
        exact, method = solvers[solver]
        model = MsmModel([load_body_model(str(f)) for f in files], exact=exact, law="gradient" if law == 1 else "king")
        res = model.evaluate(r, list(C), V, lam, exact=exact, method=method)
        for got, expected, what in ((F, res.F_W, "F"), (L, res.L_B, "L"), (Q, res.Q, "Q"), (dip, res.dipole_B, "dipole")):
            assert_vectors_close(list(got), expected, LAPACK_RTOL, what)


def test_afm_is_its_twin(lib, tmp_path):
    g = rng(7)
    for trial in range(40):
        n = int(g.integers(2, 5))
        files = [random_body(g, tmp_path / f"b{trial}_{b}.json") for b in range(n)]
        r, C, V = random_scene(g, n, spread=15.0)
        order = int(g.integers(0, 3))
        F, L, Q, dip, C_S, w = out(3 * n), out(3 * n), out(n), out(3 * n), out(n), why()
        assert lib.k_afm(n, paths(*files), arr(r), arr(C), arr(V), order, F, L, Q, dip, C_S, w, 4096) == 0, w.value
        model = AfmModel([load_body_model(str(f)) for f in files], order)
        res = model.evaluate(r, list(C), V)
        assert_vectors_close(list(C_S), model.C_S, LAPACK_RTOL, "C_S")
        for got, expected, what in ((F, res.F_W, "F"), (L, res.L_B, "L"), (Q, res.Q, "Q"), (dip, res.dipole_B, "dipole")):
            assert_vectors_close(list(got), expected, LAPACK_RTOL, what)


def test_shielded_point_charges_are_their_twin(lib, tmp_path):
    g = rng(8)
    for trial in range(60):
        n, mutual = int(g.integers(2, 6)), bool(g.integers(0, 2))
        models = [load_body_model(str(random_body(g, tmp_path / f"p{trial}_{b}.json", 3))) for b in range(n)]
        r, _, V = random_scene(g, n)
        debye, law = float(10 ** g.uniform(0.5, 3)), int(g.integers(1, 3))
        model = PointChargeModel(models, "gradient" if law == 1 else "king", mutual)
        F, Q, w = out(3 * n), out(n), why()
        assert lib.k_point_charges(n, arr(model.C_S), int(mutual), arr(r), arr(V), D(debye), law, F, Q, w, 4096) == 0
        res = model.evaluate(r, None, V, debye)
        if n == 2 and not mutual:     # the two-craft float path: the same operations
            assert list(F) == res.F_W.ravel().tolist() and list(Q) == res.Q.tolist()
        else:                         # numpy's pairwise sums, LAPACK's solve
            assert_vectors_close(list(F), res.F_W, LAPACK_RTOL, "F")
            assert_vectors_close(list(Q), res.Q, LAPACK_RTOL, "Q")


# -- plasma and charging ----------------------------------------------------------------------------------------

ENVIRONMENTS = sorted((DATA / "environments").glob("*.json"))


def random_collector(g) -> tuple[list[float], plasma.Collector]:
    model = int(g.integers(1, 5))
    radius, cuboid = float(g.uniform(0.2, 3)), g.uniform(0.5, 3, size=3).tolist()
    wire = [float(g.uniform(1e-5, 1e-3)), float(g.uniform(1, 100))]
    flow = float(g.uniform(0, 3))
    return [model, radius, *cuboid, *wire, flow], plasma.Collector(model, radius, tuple(cuboid), tuple(wire), flow)


def test_plasma_currents_are_their_twins(lib):
    g = rng(9)
    for _ in range(N_RANDOM):
        env_file = ENVIRONMENTS[int(g.integers(len(ENVIRONMENTS)))]
        flat, col = random_collector(g)
        V = float(g.choice([0.0, g.uniform(-3e4, 3e4), g.uniform(-20, 20)]))
        sunlit = bool(g.integers(0, 2))
        env = plasma.load_environment(str(env_file))
        o, w = out(2), why()
        assert lib.k_plasma_current(str(env_file).encode(), arr(flat), D(V), int(sunlit), D(-1.0), o, w, 4096) == 0
        assert list(o) == [plasma.plasma_current(V, env, col, sunlit, plasma.debye_length(env)), plasma.debye_length(env)]


def test_the_charging_loop_is_its_twin(lib):
    """The same Radau IIA (physics/integrators.Radau5Scalar, fmus/native/numerics/radau.c) and the same exact
    exponential step: the same bits, every mode."""
    g = rng(10)
    for _ in range(80):
        env_file = ENVIRONMENTS[int(g.integers(len(ENVIRONMENTS)))]
        flat, col = random_collector(g)
        env = plasma.load_environment(str(env_file))
        em_values = [float(10 ** g.uniform(-5, -2)), float(10 ** g.uniform(-1, 2)), 1.67e-27, float(10 ** g.uniform(-4, -1))]
        em = charging.Emitter(*em_values)
        # at least the body's own capacitance (4 pi eps0 R): with less the loop is stiffer than any body
        # (a 40 pF, 2.8 m sphere ran 30,000 Radau steps per 10 ms in both flavors, 540 s for the step in Python)
        C, mode = 1.11265e-10 * col.radius * float(g.uniform(1, 3)), int(g.integers(0, 3))
        command = float(g.uniform(-1e-4, 1e-4)) if mode == 1 else float(g.uniform(-2e4, 2e4))
        sunlit, V0, h = bool(g.integers(0, 2)), float(g.uniform(-2e4, 2e4)), float(10 ** g.uniform(-3, 1))
        debye = plasma.debye_length(env)
        o, w = out(4), why()
        rc = lib.k_propagate_potential(str(env_file).encode(), arr(flat), D(C), arr(em_values), mode, D(command),
                                       int(sunlit), D(debye), D(V0), D(h), o, w, 4096)
        try:
            s = charging.propagate_potential(V0, h, env, col, C, em, mode, command, sunlit, debye)
        except RuntimeError as exc:
            assert rc != 0 and w.value.decode() in str(exc)
            continue
        assert rc == 0, w.value
        assert list(o) == [s.V, s.I_plasma, s.I_beam, float(s.saturated)]


# -- airless body --------------------------------------------------------------------------------------------

def random_field_file(g, path: Path, degree: int, R: float) -> Path:
    C = np.zeros((degree + 1, degree + 1))
    S = np.zeros((degree + 1, degree + 1))
    for n in range(degree + 1):
        for m in range(n + 1):
            scale = 0.1 * 0.5 ** n * sh.normalization(n, m)          # unnormalized, decaying with degree
            C[n, m], S[n, m] = g.normal() * scale, (g.normal() * scale if m else 0.0)
    C[0, 0] = 1.0
    path.write_text(sh.to_json(C, S, R, 1.0, "random test field", "tests/test_native_kernels.py"))
    return path


def test_spherical_harmonics_are_their_twin(lib, tmp_path):
    """Cunningham's recursion with exact g and G_g: the same operations in the same order."""
    g = rng(11)
    for trial in range(40):
        degree, R, mu = int(g.integers(0, 21)), float(g.uniform(10, 1000)), float(10 ** g.uniform(-2, 3))
        f = random_field_file(g, tmp_path / f"f{trial}.json", degree, R)
        field = sh.load_gravity_field(str(f), mu, degree)
        for _ in range(5):
            r = g.normal(size=3)
            r *= R * float(g.uniform(1.01, 10)) / np.linalg.norm(r)
            gc, Gc, w = out(3), out(9), why()
            assert lib.k_sh_gravity(str(f).encode(), D(mu), degree, arr(r), gc, Gc, w, 4096) == 0, w.value
            gp, Gp = sh.gravity(field, r)
            assert list(gc) == gp.tolist() and list(Gc) == Gp.ravel().tolist()


def test_the_rotating_body_s_harmonics_are_their_twin(lib, tmp_path):
    g = rng(12)
    for trial in range(20):
        degree, R = int(g.integers(2, 13)), 50.0
        f = random_field_file(g, tmp_path / f"f{trial}.json", degree, R)
        field = sh.load_gravity_field(str(f), 0.077, degree)
        axis = g.normal(size=3)
        axis /= np.linalg.norm(axis)
        rate, angle0 = float(g.uniform(-1e-3, 1e-3)), float(g.uniform(-3, 3))
        body = airless_body.RotatingBodyGravity(field, rate, tuple(axis.tolist()), angle0)
        t, nu = float(g.uniform(0, 1e5)), float(g.uniform(-3, 3))
        r = g.normal(size=3) * 150
        gc, Gc, C, w = out(3), out(9), out(9), why()
        assert lib.k_rotating_body_gravity(str(f).encode(), D(0.077), degree, D(rate), arr(axis), D(angle0), D(t),
                                           D(nu), arr(r), gc, Gc, w, 4096) == 0
        gp, Gp = body.gravity(t, nu, r)
        assert list(gc) == gp.tolist() and list(Gc) == Gp.ravel().tolist()
        lib.k_body_fixed_dcm(D(t), D(nu), D(rate), arr(axis), D(angle0), C)
        assert list(C) == [x for row in airless_body.body_fixed_dcm_list(t, nu, rate, axis.tolist(), angle0) for x in row]


FIELDS = sorted((DATA / "fields").glob("*.txt"))


def test_the_grid_sheath_field_is_its_twin(lib):
    """The bicubic not-a-knot spline of the (x, r) grid and the exponential decay outside it, in RIC."""
    g = rng(13)
    for f in FIELDS:
        decay = float(g.uniform(50, 500))
        grid = load_field_grid(str(f), decay)
        for _ in range(N_RANDOM):
            # inside the grid, beyond it in x and in r (the decay), on the axis (r = 0)
            r = g.normal(size=3) * float(g.choice([800.0, 2500.0, 5000.0]))
            if g.integers(0, 5) == 0:
                r[1:] = 0.0
            if np.linalg.norm(r) < 1000.0:
                r *= 1100.0 / np.linalg.norm(r)
            o, w = out(13), why()
            assert lib.k_sheath_field(str(f).encode(), D(decay), arr(r), o, w, 4096) == 0, w.value
            phi, E, G = airless_body.sheath_field(grid, r)
            assert list(o) == [phi, *E.tolist(), *G.ravel().tolist()]


def test_the_analytic_sheath_gravity_shadow_and_orbit_are_their_twins(lib):
    g = rng(14)
    for _ in range(N_RANDOM):
        r = g.normal(size=3) * 2000
        phi_s, R, lam = float(g.uniform(-100, 100)), float(g.uniform(100, 1000)), float(g.uniform(10, 1000))
        o = out(13)
        lib.k_yukawa(arr(r), D(phi_s), D(R), D(lam), o)
        phi, E, G = airless_body.yukawa_sheath(r, phi_s, R, lam)
        assert list(o) == [phi, *E.tolist(), *G.ravel().tolist()]
        mu = float(10 ** g.uniform(-3, 3))
        o = out(12)
        lib.k_point_mass(arr(r), D(mu), o)
        gp, Gp = airless_body.point_mass_gravity(r, mu)
        assert list(o) == [*gp.tolist(), *Gp.ravel().tolist()]
        assert bool(lib.k_sunlit(arr(r), D(R))) == airless_body.sunlit(r, R)
        lib.k_shadow_indicator.restype = ctypes.c_double
        z = lib.k_shadow_indicator(arr(r), D(R))
        assert z == airless_body.shadow_indicator(r, R)
        if np.linalg.norm(r) > R:                      # outside the body: its sign is sunlit's
            assert (z > 0) == airless_body.sunlit(r, R)
        a, e, M0, t = float(g.uniform(0.5, 5)) * 1.496e11, float(g.uniform(0, 0.99)), float(g.uniform(-3, 3)), float(g.uniform(0, 1e9))
        o = out(4)
        lib.k_heliocentric(D(a), D(e), D(M0), D(1.32712440018e20), D(t), o)
        assert list(o) == list(airless_body.HeliocentricOrbit(a, e, M0, 1.32712440018e20).state(t))


def test_field_forces_are_their_twins(lib):
    g = rng(15)
    grid_file = FIELDS[0]
    grid = load_field_grid(str(grid_file), 300.0)
    for _ in range(60):
        n = int(g.integers(1, 12))
        pos, q = g.normal(size=(n, 3)), g.normal(size=n) * 1e-6
        E, G = g.normal(size=3), g.normal(size=(3, 3)) * 1e-3
        C = np.array(dcm_from_quaternion_list(random_unit_quaternion(g).tolist()))
        o = out(10)
        lib.k_moments_force_torque(n, arr(pos), arr(q), arr(E), arr(G), arr(C), o)
        m = field_force.charge_moments(pos, q)
        F, L = field_force.moments_force_torque(m, E, G, C)
        assert list(o) == [*F.tolist(), *L.tolist(), float(m.Q), *m.q.tolist()]
        r = np.array([-float(g.uniform(1100, 3000)), *g.normal(size=2) * 300])
        o, w = out(6), why()
        assert lib.k_parts_force_torque(n, arr(pos), arr(q), arr(r), arr(C), str(grid_file).encode(), D(300.0), o, w,
                                        4096) == 0
        F, L = field_force.parts_force_torque(pos, q, r, C,
                                              lambda pts: np.array([airless_body.sheath_E(grid, p) for p in pts]))
        assert list(o) == [*F.tolist(), *L.tolist()]
        Q, q1, q2, arm = (float(x) for x in g.normal(size=4))
        p4, c4 = out(12), out(4)
        lib.k_eglider_electrodes(D(Q), D(q1), D(q2), D(abs(arm)), p4, c4)
        pe, ce = field_force.eglider_electrodes(Q, q1, q2, abs(arm))
        assert list(p4) == pe.ravel().tolist() and list(c4) == ce.tolist()


# -- control laws --------------------------------------------------------------------------------------------------

def test_the_eglider_law_is_its_twin(lib):
    g = rng(16)
    for _ in range(N_RANDOM):
        p = eglider.EGliderParams(float(g.uniform(0.5, 5)), float(g.uniform(0.05, 1)), float(g.uniform(0.5, 3)),
                                  float(g.normal() * 1e-6), tuple(g.normal(size=3).tolist()),
                                  tuple((10 ** g.uniform(-5, -2, size=3)).tolist()),
                                  tuple((10 ** g.uniform(-8, -5, size=3)).tolist()),
                                  tuple((10 ** g.uniform(-3, -1, size=3)).tolist()), 100.0,
                                  float(10 ** g.uniform(-7, -4)), float(10 ** g.uniform(-7, -4)), float(g.uniform(0, 2)))
        flat = [p.mass, p.inertia, p.arm, p.Q0, *p.target, *p.kp, *p.ki, *p.kd, p.integral_limit, p.Q_max, p.q_max,
                p.deadband]
        err, err_dot, integral = g.normal(size=3), g.normal(size=3) * 0.1, np.array([g.normal() * 10, 0.0, 0.0])
        s, theta = g.normal(size=2) * 2, float(g.uniform(-3, 3))
        E, G = g.normal(size=2) + 0.1, g.normal(size=(2, 2)) * 0.01
        o = out(7)
        rc = lib.k_eglider(arr(err), arr(err_dot), arr(integral), arr(s), D(theta), arr(E), arr(G), arr(flat), o)
        accel = eglider.eglider_accelerations(err, err_dot, integral, p)
        assert list(o)[:3] == accel.tolist()
        assert rc == 0
        Q, q1, q2, sat = eglider.eglider_charges(accel, s, theta, E, G, p)
        assert list(o)[3:] == [Q, q1, q2, float(sat)]


def test_the_tether_law_is_its_twin(lib):
    g = rng(17)
    for _ in range(N_RANDOM):
        r1, v1, r2, v2 = g.normal(size=3) * 5, g.normal(size=3) * 0.01, g.normal(size=3) * 5 + 20, g.normal(size=3) * 0.01
        params = [float(g.uniform(50, 500)), float(g.uniform(50, 500)), float(g.uniform(0.5, 2)), float(g.uniform(0.5, 2)),
                  7.29e-5, float(10 ** g.uniform(1, 3)), float(g.uniform(10, 40)), float(10 ** g.uniform(-8, -5)),
                  float(10 ** g.uniform(-4, -2)), float(g.uniform(1e3, 5e4))]
        o = out(4)
        lib.k_tether_potentials(arr(r1), arr(v1), arr(r2), arr(v2), arr(params), o)
        gains = charge_control.TetherGains(params[6], params[7], params[8])
        V1, V2, Q12, sat = charge_control.tether_potentials(r1.tolist(), v1.tolist(), r2.tolist(), v2.tolist(),
                                                            *params[:6], gains, params[9])
        assert list(o) == [V1, V2, Q12, float(sat)]
        Q12, R1, R2, V_max = float(g.normal() * 1e-12), float(g.uniform(0.5, 2)), float(g.uniform(0.5, 2)), float(g.uniform(1e3, 5e4))
        o = out(3)
        lib.k_split_charge_product(D(Q12), D(R1), D(R2), D(V_max), o)
        V1, V2, sat = charge_control.split_charge_product(Q12, R1, R2, V_max)
        assert list(o) == [V1, V2, float(sat)]


# -- text: the messages are the twin's word for word ---------------------------------------------------------------

def test_numbers_in_messages_read_as_python_s_repr(lib):
    g = rng(18)
    buf = ctypes.create_string_buffer(64)
    special = [0.0, -0.0, 1.0, 0.1, 1e16, 1e-4, 9.999999999999999e-05, 1e-5, 123456789012345678.0, 5e-324,
               1.7976931348623157e308, math.inf, -math.inf, math.nan, 2.0 ** 53, 0.30000000000000004]
    randoms = [struct.unpack("<d", struct.pack("<Q", int(b)))[0] for b in g.integers(0, 2 ** 63, size=2000, dtype=np.uint64)]
    for x in special + randoms + [float(v) for v in g.normal(size=1000) * 10 ** g.uniform(-20, 20, size=1000)]:
        lib.k_repr(D(x), buf, 64)
        assert buf.value.decode() == repr(x)
        if math.isfinite(x):
            consumed = ctypes.c_int()
            lib.k_parse_double.restype = D
            assert lib.k_parse_double(repr(x).encode(), ctypes.byref(consumed)) == x


def test_fmt_g_is_printf_s_g_in_the_c_locale(lib):
    """fmt_g (messages' %g without the C library's locale): Python's '%.{p}g' % x, which is C's printf in
    the C locale, on random doubles of every magnitude and every precision the messages use."""
    g = rng(24)
    buf = ctypes.create_string_buffer(64)
    xs = [0.0, -0.0, 1.0, 1e-4, 9.9999e-05, 123456.0, 1234567.0, 0.5, 2.5, 1e16, 5e-324, math.inf, -math.inf,
          math.nan, 999999.5, 9.9999995e-5]
    xs += [float(v) for v in g.normal(size=3000) * 10 ** g.uniform(-30, 30, size=3000)]
    for x in xs:
        for precision in (3, 6, 9, 12):
            lib.k_fmt_g(D(x), precision, buf)
            assert buf.value.decode() == f"%.{precision}g" % x, (x, precision)


def test_parse_double_reads_every_spelling_as_float_does(lib):
    """parse_double gives strtod digits and an exponent only, never a decimal point: every spelling of a
    number (leading zeros, no integer or fraction part, exponents, 800+ digits, signs, inf/nan words) reads
    as Python's float() reads it, and it says how much it read."""
    g = rng(25)
    lib.k_parse_double.restype = D
    consumed = ctypes.c_int()
    texts = ["1.5", "0.05", ".5", "5.", "-0.0", "+3e2", "1E-3", "007.250", "1e400", "-1e-400", "2.5e-324",
             "0." + "0" * 400 + "1", "1" * 820 + ".5", "0.1" + "0" * 900 + "1", "Infinity", "-inf", "nan", " 4.25",
             "1.7976931348623157e308", "4.9406564584124654e-324", "2.2250738585072011e-308"]
    for _ in range(2000):
        digits = "".join(str(int(d)) for d in g.integers(0, 10, size=int(g.integers(1, 25))))
        point = int(g.integers(0, len(digits) + 1))
        texts.append(digits[:point] + "." + digits[point:] + f"e{int(g.integers(-330, 310))}")
    for text in texts:
        x = lib.k_parse_double(text.encode(), ctypes.byref(consumed))
        expected = float(text)
        assert x == expected or (math.isnan(x) and math.isnan(expected)), text
        assert consumed.value == len(text), text
    assert lib.k_parse_double(b"1.5,3", ctypes.byref(consumed)) == 1.5 and consumed.value == 3
    lib.k_parse_double(b"x", ctypes.byref(consumed))
    assert consumed.value == 0


def test_a_large_body_file_is_read_in_one_pass(lib, tmp_path):
    """16 MB of spheres, one per line, with a syntax error at the very end: refused with Python's message
    and position. The reader used to count lines from the start for every value (a 2.4 MB file took 72 s
    to be refused, this one would take about an hour): it now counts on from the last position. The
    subprocess's bound is not a timing claim but a hang guard, 100x the linear reader's 0.3 s here."""
    sphere = '{"position": [0.125, -1.5, 2.25], "radius": 0.0625}'
    lines = ",\n".join([sphere] * 310_000)
    text = '{"name": "big", "spheres": [\n' + lines + "\n]"          # the closing brace is missing
    assert len(text) > 16e6
    doc = tmp_path / "big.json"
    doc.write_text(text)
    try:
        json.loads(text)
    except json.JSONDecodeError as exc:
        expected = str(exc)
    script = ("import ctypes, sys\nlib = ctypes.CDLL(sys.argv[1])\nbuf = ctypes.create_string_buffer(512)\n"
              "text = open(sys.argv[2], 'rb').read()\nprint(lib.k_json_error(text, buf, 512), buf.value.decode())")
    res = subprocess.run([sys.executable, "-c", script, lib._name, str(doc)], capture_output=True, text=True,
                         timeout=60)
    assert res.stdout.split(" ", 1)[1].strip() == expected, (res.stdout, res.stderr)


def test_json_errors_read_as_python_s(lib):
    """The body, environment and gravity files are JSON read by the C runtime's parser: each refusal
    must name the fault, line and column as Python's json module does (the pythonfmu twin's message)."""
    g = rng(19)
    valid = json.dumps({"name": "x", "spheres": [{"position": [0.5, -1e-3, 2], "radius": 0.25}], "flag": True,
                        "none": None, "text": "a\\u00e9\\n"}, indent=1)
    docs = ["", "{", "[1, 2", '{"a" 1}', '{"a": 1,}', "[1,]", "tru", "01", "1.", "-", '"\\x"', '"abc', "{} x",
            "[1] [2]", "1e", "NaN", "Infinity", '{"a": -Infinity}']
    for _ in range(300):            # one character deleted, replaced or inserted
        i = int(g.integers(len(valid)))
        c = valid[int(g.integers(len(valid)))]
        kind = int(g.integers(3))
        docs.append(valid[:i] + valid[i + 1:] if kind == 0 else valid[:i] + c + valid[i + 1:] if kind == 1 else
                    valid[:i] + c + valid[i:])
    w = why()
    for doc in docs:
        ok = lib.k_json_error(doc.encode(), w, 4096)
        try:
            json.loads(doc)
            assert ok, (doc, w.value)
        except json.JSONDecodeError as exc:
            assert not ok, doc
            assert w.value.decode() == str(exc), doc
