"""AirlessBody FMU, loaded through FMPy, against the closed forms of seed 002 and the grid physics."""

import math

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from coulombfmu.physics import airless_body as ab
from coulombfmu.physics import kepler
from coulombfmu.physics.field_grid import load_field_grid
from coulombfmu import library

OUT3 = lambda n: [f"{n}[{i}]" for i in (1, 2, 3)]
OUT33 = lambda n: [f"{n}[{i},{j}]" for i in (1, 2, 3) for j in (1, 2, 3)]
MU = 6.6743e-11 * 2000.0 * 4.0 / 3.0 * math.pi * 1000.0**3


def query(fmu, r):
    fmu.set({f"r[{i + 1}]": float(x) for i, x in enumerate(r)})
    g, G, E, Ge = (np.array(fmu.get(n(v))) for n, v in ((OUT3, "g"), (OUT33, "G_g"), (OUT3, "E"), (OUT33, "G_e")))
    return g, G.reshape(3, 3), E, Ge.reshape(3, 3), fmu.get(["phi", "sunlit"])


def test_point_mass_gravity_and_its_gradient(load):
    # seed 002 Eq. 4.24-4.25, and G_g is the Jacobian of g (central difference through the FMU)
    fmu = load("AirlessBody")
    fmu.initialize({"field_model": 0})
    r = np.array([-1300.0, 700.0, 400.0])
    g, G, E, Ge, (phi, _) = query(fmu, r)
    n = np.linalg.norm(r)
    assert g == pytest.approx(-MU * r / n**3, rel=1e-14)
    assert G == pytest.approx(-MU / n**3 * (np.eye(3) - 3 * np.outer(r, r) / n**2), rel=1e-13)
    h = 1e-3
    J = np.column_stack([(query(fmu, r + h * e)[0] - query(fmu, r - h * e)[0]) / (2 * h) for e in np.eye(3)])
    assert J == pytest.approx(G, rel=1e-6, abs=1e-9 * np.abs(G).max())
    assert phi == 0.0 and not E.any() and not Ge.any()           # field_model 0


def test_the_sheath_field_is_the_grid_s_in_ric(load):
    # the library example (an analytic Yukawa potential of a -10 V body, 300 m Debye length): on the
    # subsolar axis (-X) the field points toward the negatively charged body, and every output equals
    # the grid physics mapped to RIC (x_grid = -X)
    fmu = load("AirlessBody")
    fmu.initialize()
    grid = load_field_grid(library.data_dir("fields") / "yukawa_sheath_example.txt", 300.0)
    for r in ([-1500.0, 0.0, 0.0], [-1200.0, 600.0, -300.0], [800.0, 900.0, 100.0]):
        _, _, E, Ge, (phi, _) = query(fmu, r)
        phi0, E0, G0 = ab.sheath_field(grid, np.array(r))
        assert phi == pytest.approx(phi0, rel=1e-14) and E == pytest.approx(E0, rel=1e-13, abs=1e-18)
        assert Ge == pytest.approx(G0, rel=1e-12, abs=1e-18)
    _, _, E, _, (phi, _) = query(fmu, [-1500.0, 0.0, 0.0])
    exact_phi = -10.0 * 1000.0 / 1500.0 * math.exp(-500.0 / 300.0)
    assert phi == pytest.approx(exact_phi, rel=0.02)              # the 200 m example grid's accuracy
    assert E[0] > 0 and E[0] == pytest.approx(-exact_phi * (1 / 1500 + 1 / 300), rel=0.03)
    assert abs(E[1]) < 1e-12 * E[0] and abs(E[2]) < 1e-12 * E[0]


def test_shadow_and_solar_flux_over_an_eccentric_orbit(load):
    fmu = load("AirlessBody")
    a, e, M0 = 1.5 * ab.AU, 0.2, 0.3
    fmu.initialize({"orbit_sma": a, "orbit_eccentricity": e, "orbit_M0": M0, "field_model": 0})
    assert query(fmu, [-1500.0, 0.0, 0.0])[4][1] == 1.0             # sunward
    assert query(fmu, [1500.0, 999.0, 0.0])[4][1] == 0.0            # behind, inside the shadow cylinder
    assert query(fmu, [1500.0, 0.0, 1001.0])[4][1] == 1.0           # behind, outside it
    assert fmu.get(OUT3("sun_dir")) == [-1.0, 0.0, 0.0]
    h, t = 86400.0 * 30, 0.0
    for _ in range(4):
        fmu.step(t, h)
        t += h
        nu = kepler.true_anomaly(M0 + math.sqrt(ab.MU_SUN / a**3) * t, e)
        d = a * (1 - e * e) / (1 + e * math.cos(nu))
        flux, dist, rate = fmu.get(["solar_flux", "sun_distance", "frame_rate"])
        assert dist == pytest.approx(d, rel=1e-12)
        assert flux == pytest.approx(1372.5398 * (ab.AU / d) ** 2, rel=1e-12)
        assert rate == pytest.approx(math.sqrt(ab.MU_SUN * a * (1 - e * e)) / d**2, rel=1e-12)   # h/d^2


def test_a_query_inside_the_body_is_discarded_with_the_reason(load):
    fmu = load("AirlessBody", "inside")
    fmu.initialize()
    fmu.step(0.0, 1.0)
    before = fmu.get(OUT3("g"))
    fmu.set({"r[1]": -900.0})
    with pytest.raises(FMICallException):
        fmu.step(1.0, 1.0)
    assert "is inside the body (|r| = 900 m, radius = 1000 m)" in fmu.messages()
    assert fmu.get(OUT3("g")) == before
    fmu.set({"r[1]": -1500.0})
    fmu.step(1.0, 1.0)


def test_a_bad_field_file_fails_initialization_naming_the_file_and_line(load, tmp_path):
    bad = tmp_path / "field.txt"
    bad.write_text("# x r phi Ex Er\n0 0 1 0 0\n0 1 one 0 0\n")
    fmu = load("AirlessBody", "badfile")
    with pytest.raises(FMICallException):
        fmu.initialize({"field_file": str(bad)})
    assert f"field_file = '{bad}' is invalid: {bad}, line 3: not a number" in fmu.messages()
