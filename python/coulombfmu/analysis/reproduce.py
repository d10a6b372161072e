"""``coulombfmu reproduce``: every quantitative seed result this component set covers, ours beside theirs.

Each result is computed here from the same analysis and physics functions, FMUs
and SSP systems a user gets; its status is *computed* from the numbers and a
tolerance stated with the result (:func:`status_of`), never written by hand:
``agrees`` within the tolerance, ``differs`` otherwise (with the explanation
we can give), or ``not reproducible`` where the seed's data is not available
(then ``ours`` is the closest substitute and the reason is given).

Outputs: ``report.md`` (one section per seed), ``results.json`` (one object per
result: id, published, ours, unit, rel_diff, status) and ``figures/*.png``.
``--quick`` uses cheaper settings (fewer shell points, shorter runs).
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

SEEDS = {
    "000": "Hughes & Schaub, Appropriate Fidelity Measures for electrostatic force and torque",
    "001": "King et al., inter-spacecraft Coulomb forces, GEO plasma and static Coulomb formations",
    "002": "Corradino, the E-Glider thesis (charging, Mars blimp, 2D control, AMOSPy)",
    "004": "Jones & Schaub, periodic Coulomb formations, Floquet stability and perturbed re-propagation",
}


@dataclass
class Config:
    quick: bool = False
    mass: float = 150.0          # seed 001 §3.4 craft mass [kg]
    separation: float = 10.0     # seed 001 §3.4 L [m]
    out: Path = Path("report")
    figures: list = field(default_factory=list)
    tables: dict = field(default_factory=dict)      # seed -> extra markdown blocks for the report


@dataclass
class Result:
    id: str
    seed: str
    where: str
    quantity: str
    published: float | None
    ours: float | None
    unit: str
    tolerance: float | None          # relative; None: compare order of magnitude (factor 10)
    kind: str = "value"              # "value": |ours - published| within tolerance; "upper": ours <= published
    status: str = ""
    rel_diff: float | None = None
    note: str = ""
    command: str = ""


def status_of(published, ours, tolerance, reproducible: bool = True, kind: str = "value") -> tuple[str, float | None]:
    """The status and relative difference from the numbers (the rule every row follows)."""
    if not reproducible or published is None or ours is None or not np.isfinite(ours):
        return "not reproducible", None
    rel = (ours - published) / abs(published) if published != 0 else float("inf")
    if kind == "upper":            # a requirement: ours must not exceed the published bound
        ok = ours <= published
    elif tolerance is None:
        ok = published != 0 and ours != 0 and np.sign(ours) == np.sign(published) and \
            abs(math.log10(abs(ours / published))) <= 1.0
    else:
        ok = abs(rel) <= tolerance
    return ("agrees" if ok else "differs"), float(rel)


def make(rid, seed, where, quantity, published, ours, unit, tolerance, note="", command="",
         reproducible=True, kind="value") -> Result:
    r = Result(rid, seed, where, quantity, published, None if ours is None else float(ours), unit, tolerance,
               kind=kind, note=note, command=command or f"coulombfmu reproduce --only {rid}")
    r.status, r.rel_diff = status_of(published, r.ours, tolerance, reproducible, kind)
    return r


def _figure(cfg: Config, name: str, caption: str):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig = plt.figure(figsize=(7.5, 4.5))
    path = cfg.out / "figures" / f"{name}.png"
    cfg.figures.append((path, caption))
    return fig, path


def _save(fig, path):
    import matplotlib.pyplot as plt
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


# -- seed 000 ----------------------------------------------------------------------------------------

def seed000(cfg: Config) -> list[Result]:
    from ..physics.body_models import load_body_model
    from . import electrostatic_accuracy as acc
    box = load_body_model("box_panel_smsm")
    shells = np.geomspace(15, 200, 5 if cfg.quick else 10)
    table = acc.afm_error_table(box, box, shells, points_per_shell=8 if cfg.quick else 20, seed=0)
    cfg.tables.setdefault("000", []).append(
        "Mean percent error per shell of AFM against SMSM (seed 000 Eq. 60, Fig. 4 procedure; "
        f"{8 if cfg.quick else 20} golden-spiral points per shell, random attitudes, box-and-panel craft):\n\n"
        + acc.format_table(table))
    fig, path = _figure(cfg, "000_fig4_afm_error", "")
    ax1 = fig.add_subplot(121)
    ax2 = fig.add_subplot(122)
    r = [s.radius for s in table]
    for k, c in zip((0, 1, 2), ("r", "g", "b")):
        ax1.loglog(r, [s.force_mean[k] for s in table], c + "-o", ms=3, label=f"order {k}")
    for k, c in zip((1, 2), ("g", "b")):
        ax2.loglog(r, [s.torque_mean[k] for s in table], c + "-o", ms=3, label=f"order {k}")
    from matplotlib.ticker import NullFormatter, ScalarFormatter
    for ax, what, pub in ((ax1, "force", 25.0), (ax2, "torque", 48.0)):
        ax.set_xticks([15, 20, 30, 50, 100, 200])
        ax.xaxis.set_major_formatter(ScalarFormatter())
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.axhline(5.0, color="gray", ls=":")
        ax.plot([pub], [5.0], "k*", ms=10, label=f"seed: 5 % at {pub:g} m")
        ax.set_xlabel("shell radius [m]")
        ax.set_ylabel(f"mean {what} error [%]")
        ax.legend(fontsize=7)
    cfg.figures[-1] = (path, "Seed 000 Fig. 4 procedure: AFM versus SMSM, mean percent error per golden-spiral "
                             "shell (random attitudes), box-and-panel craft modelled after the text (its geometry "
                             "is not published); stars: the separations the seed quotes for the 5 % crossings.")
    _save(fig, path)
    out = []
    note_geom = ("the box-and-panel geometry is not published; ours (2 m bus, 3 m boom, 3 x 2 m panel, 270 spheres) "
                 "crosses 5 % at smaller separations; the trends (ordering by order, fall with separation) agree")
    out.append(make("000.fig4.force2.5pct", "000", "Fig. 4", "separation where 2nd-order force error < 5 %",
                    25.0, acc.crossing_separation(table, "force", 2), "m", 0.5, note_geom))
    out.append(make("000.fig4.torque2.5pct", "000", "Fig. 4", "separation where 2nd-order torque error < 5 %",
                    48.0, acc.crossing_separation(table, "torque", 2), "m", 0.5, note_geom))
    cyl, tug = load_body_model("cylinder_3x1_smsm"), load_body_model("sphere_d1m")
    th = np.linspace(0.05, math.pi - 0.05, 12)
    gamma, resid = acc.fit_sin2theta(th, acc.cylinder_torque(cyl, tug, 15.0, th, 10e3), 10e3)
    out.append(make("000.eq61.gamma", "000", "Eq. 61 (ref. 33 fit)", "far-field torque coefficient gamma at 15 m",
                    2.234e-14, gamma, "N m/V2", 0.10, f"MSM on our 156-sphere SMSM cylinder; sin 2theta rms residual "
                    f"{100 * resid:.2f} %"))
    out.append(make("000.eq69.G", "000", "Eq. 69", "AFM coefficient G at 15 m", 2.531e-14, acc.afm_G(cyl, tug, 15.0),
                    "N m/V2", 0.10, "psi_B - psi_s from our SMSM cylinder"))
    thf = np.linspace(0, 2 * math.pi, 73)
    base = np.max(np.abs(acc.cylinder_torque(cyl, tug, 15.0, thf, 10e3)))
    offsets = [0.0, 0.02, 0.05, 0.1, 0.2, 0.3]
    curves = [acc.cylinder_torque(cyl.shifted([0, d, 0]), tug, 15.0, thf, 10e3) for d in offsets]
    amp = {d: np.max(np.abs(c)) / base for d, c in zip(offsets, curves)}
    fig, path = _figure(cfg, "000_fig6_7_cylinder_torque", "")
    ax = fig.add_subplot(111)
    for d, c in zip(offsets, curves):
        ax.plot(np.degrees(thf), c * 1e6, label=f"CM offset {100 * d:g} cm")
    ax.set_xlabel("theta [deg]")
    ax.set_ylabel("torque about z [uN m]")
    ax.legend(fontsize=7)
    cfg.figures[-1] = (path, "Seed 000 Fig. 6-7: MSM torque on a 3 m x 1 m cylinder from a 1 m sphere at 15 m "
                             "(both 10 kV): sin 2theta without offset; a centre-of-mass offset along the axis adds "
                             "the cos theta term of Eq. 70.")
    _save(fig, path)
    d_needed = float(np.interp(3.38, [amp[d] for d in offsets], offsets))
    out.append(make("000.eq70.amplification", "000", "Eq. 70, Fig. 7", "peak-torque amplification by a CM offset",
                    3.38, None, "1", 0.1, f"the seed does not state the offset of its Fig. 7 legend; on our cylinder "
                    f"x3.38 needs a {100 * d_needed:.0f} cm offset (x{amp[0.02]:.2f} at 2 cm, x{amp[0.1]:.2f} at 10 cm)",
                    reproducible=False))
    return out


# -- seed 001 ----------------------------------------------------------------------------------------

def table4(cfg: Config) -> dict:
    from .static_formations import OMEGA_GEO_SEED001, formation_positions, solve_equilibrium
    m, L = cfg.mass, cfg.separation
    norm = math.sqrt(m * L**3)
    res = {}
    for f in ("3x", "3z", "5", "7"):
        P = formation_positions(f, L)
        res[f] = {"min": solve_equilibrium(P, m, OMEGA_GEO_SEED001),
                  "eq": solve_equilibrium(P, m, OMEGA_GEO_SEED001, equal_magnitude=True) if f in ("3x", "3z") else None}
    res["norm"] = norm
    return res


def seed001(cfg: Config) -> list[Result]:
    from ..physics import charging, plasma
    from . import charging_figures as cf
    from .static_formations import OMEGA_GEO_SEED001, formation_positions, residuals, three_craft_x_collector_voltages
    out = []
    lengths = [plasma.electron_debye_length(p) for n in ("geo_average", "geo_worst")
               for p in plasma.load_environment(n).electrons]
    note = ("electron Debye lengths of the Table 1-2 populations; Eq. 2.1 over all species gives "
            f"{plasma.debye_length(plasma.load_environment('geo_worst')):.0f}-"
            f"{plasma.debye_length(plasma.load_environment('geo_average')):.0f} m")
    out.append(make("001.sec2_1.debye_min", "001", "§2.1", "shortest GEO Debye length", 140.0, min(lengths), "m", 0.35, note))
    out.append(make("001.sec2_1.debye_max", "001", "§2.1", "longest GEO Debye length", 1400.0, max(lengths), "m", 0.15, note))
    t4 = table4(cfg)
    norm = t4["norm"]
    out.append(make("001.table4.3x.V0r0", "001", "Table 4", "3-x reduced charge, all craft", 13.8,
                    abs(t4["3x"]["eq"].reduced_charges[0]) / norm, "normalized", 0.01,
                    "matches the equal-magnitude solution in normalized units (seed 001 Eq. 16), not kV m and not the "
                    f"minimum norm ({t4['3x']['min'].reduced_charges[0] / 1e3:.3f}, "
                    f"{t4['3x']['min'].reduced_charges[1] / 1e3:.3f} kV m)"))
    out.append(make("001.table4.3z.V0r0", "001", "Table 4", "3-z reduced charge, all craft", 2.39,
                    abs(t4["3z"]["eq"].reduced_charges[0]) / 1e3, "kV m", 0.01,
                    "matches the equal-magnitude solution in kV m; the minimum norm is "
                    f"{t4['3z']['min'].reduced_charges[0] / 1e3:.3f} / {t4['3z']['min'].reduced_charges[1] / 1e3:.3f} kV m"))
    P5 = formation_positions("5", cfg.separation)
    row5 = np.array([-4.78, 3.96, 7.92, 3.96, 7.92]) * 1e3 * math.sqrt(cfg.mass / 150.0) * (cfg.separation / 10.0) ** 1.5
    res5 = np.max(np.abs(residuals(row5, P5, np.full(5, cfg.mass), OMEGA_GEO_SEED001))) / (OMEGA_GEO_SEED001**2 * cfg.separation)
    out.append(make("001.table4.5.residual", "001", "Table 4", "5-craft row: Eq. 6 residual of the printed charges",
                    2e-3, res5, "relative", None, kind="upper", note=
                    "bound: what rounding to 3 digits allows (about 2e-3); the printed row satisfies Eq. 6 to print precision "
                    "(combiner of opposite sign) but is not the "
                    f"minimum norm, whose cost is {t4['5']['min'].reduced_charges @ t4['5']['min'].reduced_charges / (row5 @ row5):.2f} "
                    "of the printed row's"))
    out.append(make("001.table4.7.V0r0", "001", "Table 4", "7-craft combiner reduced charge", 12.7,
                    t4["7"]["min"].reduced_charges[0] / 1e3, "kV m", 0.05,
                    "the printed 7-craft row satisfies Eq. 6 for no sign pattern in either unit; ours is the Eq. 6 "
                    "minimum norm", reproducible=False))
    # Fig. 9: three-craft x solution set
    fig, path = _figure(cfg, "001_fig9_three_craft", "Seed 001 Fig. 9: normalized collector voltages of the x-axis "
                        "three-craft formation versus the combiner's (Eq. 14), with the Eq. 15 bound; the z- and y-axis "
                        "families (y: all neutral, z: from Eq. 6) for comparison.")
    ax = fig.add_subplot(111)
    V0 = np.linspace(-100, 100, 2001)
    for sign, style in ((0, "b-"), (1, "b--")):
        vals = [three_craft_x_collector_voltages(v) for v in V0]
        ax.plot(V0, [v[sign] if v else np.nan for v in vals], style, label="x axis" if sign == 0 else None)
    kW = 8.9875517923e9 * OMEGA_GEO_SEED001**2
    Vz = np.linspace(-100, 100, 2001)
    # z axis: V1 (V0 + V1/4) = k W^2 (from Eq. 6 with q1 = q2): V1 = 2 (-V0 +/- sqrt(V0^2 + k W^2))
    for sgn, style in ((1, "g-"), (-1, "g--")):
        ax.plot(Vz, 2 * (-Vz + sgn * np.sqrt(Vz**2 + kW)), style, label="z axis" if sgn == 1 else None)
    ax.axhline(0, color="orange", label="y axis (all neutral)")
    ax.set_xlim(-100, 100)
    ax.set_ylim(-400, 400)
    ax.set_xlabel("combiner normalized voltage V_0n")
    ax.set_ylabel("collector normalized voltage V_1n = V_2n")
    ax.legend(fontsize=7)
    _save(fig, path)
    k = cf.king_transient()
    out.append(make("001.fig12.t6kV", "001", "Fig. 12, §4.1", "time to 6 kV with 200 mW", 8e-3, k["constant_power_s"],
                    "s", 0.15, f"constant-power supply; with I_e = P/V_final held constant (Eq. 22 literally) "
                    f"{1e3 * k['constant_current_s']:.1f} ms"))
    env, col = plasma.load_environment("geo_average"), plasma.Collector(radius=0.5)
    C = plasma.sphere_capacitance_vacuum(0.5)
    fig, path = _figure(cfg, "001_fig12_transient", "Seed 001 Fig. 12: potential of a 1 m diameter craft in the "
                        "average GEO plasma charged by constant-power emitters; the seed's 200 mW reaches 6 kV in about 8 ms.")
    ax = fig.add_subplot(111)
    for P in (0.05, 0.1, 0.2, 0.5):
        em = charging.Emitter(1e-3, P)
        ts = np.linspace(0, 0.03, 61)
        V, Vs = 0.0, [0.0]
        for a, b in zip(ts[:-1], ts[1:]):
            V = charging.propagate_potential(V, b - a, env, col, C, em, 1, 1e-3, False, plasma.debye_length(env)).V
            Vs.append(V)
        ax.plot(ts * 1e3, np.array(Vs) / 1e3, label=f"{1e3 * P:g} mW")
    ax.axhline(6, color="gray", ls=":")
    ax.plot([8], [6], "k*", ms=10, label="seed: 6 kV at 8 ms (200 mW)")
    ax.set_xlabel("time [ms]")
    ax.set_ylabel("potential [kV]")
    ax.legend(fontsize=7)
    _save(fig, path)
    d = np.linspace(5, 100, 40)
    fig, path = _figure(cfg, "001_fig13_isp", "Seed 001 Fig. 13: specific impulse of a two-craft formation "
                        "(1 m diameter craft, average GEO, H+ emission) versus separation for several powers, with "
                        "the emission current equal to the electron thermal current (the assumption that reproduces "
                        "the values the text quotes).")
    ax = fig.add_subplot(111)
    for P in (1e-3, 1e-2, 1e-1, 1.0):
        ax.semilogy(d, cf.isp_versus_separation(P, d), label=f"{1e3 * P:g} mW")
    ax.plot([20, 20], [1e4, 1e10], "k*", ms=10, label="seed: 1e4 s (1 mW), 1e10 s (1 W)")
    ax.set_xlabel("separation [m]")
    ax.set_ylabel("Isp [s]")
    ax.legend(fontsize=7)
    _save(fig, path)
    note13 = ("the text says the emitted current is the ion saturation current, which gives "
              f"{cf.isp_versus_separation(1e-3, np.array([20.0]), species='ion')[0]:.2g} s; the quoted values follow "
              "from the electron thermal current")
    out.append(make("001.fig13.isp_1mW_20m", "001", "Fig. 13, §4.2", "Isp at 1 mW and 20 m", 1e4,
                    cf.isp_versus_separation(1e-3, np.array([20.0]))[0], "s", None, note13))
    out.append(make("001.fig13.isp_1W_20m", "001", "Fig. 13, §4.2", "Isp at 1 W and 20 m", 1e10,
                    cf.isp_versus_separation(1.0, np.array([20.0]))[0], "s", None, note13))
    # Fig. 14: Coulomb-to-jet force ratio (Eq. 34-35)
    I_e = cf.emission_current("geo_average", 0.5, "electron")
    lam = plasma.debye_length(env)
    fig, path = _figure(cfg, "001_fig14_coulomb_jet", "Seed 001 Fig. 14 (Eq. 34): ratio of the Coulomb force on both "
                        "craft to the ion-beam jet force versus separation and power (same assumptions as Fig. 13).")
    ax = fig.add_subplot(111)
    for P in (1e-3, 1e-2, 1e-1, 1.0):
        ratio = [2 * charging.coulomb_force_from_power(P, I_e, I_e, 0.5, 0.5, x, lam) / (2 * charging.jet_force(I_e, P / I_e))
                 for x in d]
        ax.semilogy(d, ratio, label=f"{1e3 * P:g} mW")
    ax.set_xlabel("separation [m]")
    ax.set_ylabel("F_Coulomb / F_jet")
    ax.legend(fontsize=7)
    _save(fig, path)
    # Fig. 4 order: force between two 1 m spheres at 10 m
    from ..physics import electrostatics as es
    F10 = float(np.linalg.norm(es.point_charge_forces(np.array([[0, 0, 0], [10.0, 0, 0]]),
                                                      es.sphere_charge(np.array([30e3, 30e3]), 1.0), lam)[1]))
    out.append(make("001.fig4.force_10m", "001", "Fig. 4", "force between 1 m spheres at 10 m, 30 kV each",
                    1e-3, F10, "N", None, "order of magnitude (the figure's potentials are not stated in the text)"))
    return out


# -- seed 002 ----------------------------------------------------------------------------------------

def seed002(cfg: Config) -> list[Result]:
    from ..physics import kepler
    from . import charging_figures as cf
    out = []
    m = cf.mars_blimp()
    out.append(make("002.eq2_12.q_over_m", "002", "Eq. 2.12", "Mars levitation charge-to-mass ratio", 7.8e-3,
                    m["q_over_m_C_per_kg"], "C/kg", 0.01))
    out.append(make("002.eq2_1.mars_debye", "002", "Eq. 2.1, §2.5.2", "Debye length at 10 km on Mars", 0.015,
                    m["debye_length_m"], "m", 0.05))
    out.append(make("002.eq2_13.jsat", "002", "Eq. 2.13", "negative-ion saturation current density", 2.5e-8,
                    m["J_sat_A_per_m2"], "A/m2", 0.02))
    out.append(make("002.eq2_17.p_over_m", "002", "Eq. 2.17", "power per mass of the Mars blimp", 0.33,
                    m["power_per_mass_W_per_kg"], "W/kg", 0.03))
    out.append(make("002.eq2_18.areal_mass", "002", "Eq. 2.18", "breakdown bound on M/R^2", 7.5e-6,
                    m["breakdown_areal_mass_bound_kg_per_m2"], "kg/m2", 0.1,
                    "our value follows from the thesis's own Eq. 2.15 with V_BR = 1 kV; the printed bound is ~130x smaller"))
    worst = max(abs(kepler.eccentric_anomaly(M, e) - e * math.sin(kepler.eccentric_anomaly(M, e)) - M)
                for e in (0.0, 0.5, 0.9, 0.99) for M in np.linspace(-math.pi, math.pi, 201))
    out.append(make("002.a2.kepler_residual", "002", "Appendix A2", "Kepler residual |E - e sin E - M|, e <= 0.99",
                    1e-12, max(worst, 1e-17), "rad", None, "requirement: below 1e-12 (ours is the worst over a grid)",
                    kind="upper"))
    # E-Glider 2D PID (seed 002 §3.1) on an analytic field model (the PIC fields are not available)
    res = eglider_response(quick=cfg.quick)
    fig, path = _figure(cfg, "002_fig3_4_eglider", "Seed 002 Fig. 3.4-style response of the 2D E-Glider charge "
                        "controller (Eq. 3.5-3.8, PID) from an offset start, in an analytic field model (uniform "
                        "field plus constant gradient balancing gravity at the reference; the thesis's PIC fields are "
                        "not available).")
    ax1 = fig.add_subplot(121)
    ax2 = fig.add_subplot(122)
    ax1.plot(res["t"] / 60, res["err"][:, 0], label="X error [m]")
    ax1.plot(res["t"] / 60, res["err"][:, 1], label="R error [m]")
    ax1.plot(res["t"] / 60, np.degrees(res["err"][:, 2]), label="theta error [deg]")
    ax1.set_xlabel("time [min]")
    ax1.set_ylabel("state error [m] / [deg]")
    ax1.legend(fontsize=7)
    ax2.plot(res["t"] / 60, res["Q"] * 1e6, label="Q [uC]")
    ax2.plot(res["t"] / 60, res["q1"] * 1e6, label="q1 [uC]")
    ax2.plot(res["t"] / 60, res["q2"] * 1e6, label="q2 [uC]")
    ax2.set_xlabel("time [min]")
    ax2.set_ylabel("commanded charge [uC]")
    ax2.legend(fontsize=7)
    _save(fig, path)
    e0 = np.linalg.norm(res["initial_error"][:2])
    out.append(make("002.sec3_1.pid_converges", "002", "§3.1, Fig. 3.4", "final/initial position error of the 2D PID",
                    0.01, max(np.linalg.norm(res["err"][-1, :2]) / e0, 1e-6), "1", None,
                    "converges from the offset start (seed: 'few to no oscillations'); bound: 1 % of the initial offset",
                    kind="upper"))
    out.append(make("002.eq2_4.hover_q_over_m", "002", "Eq. 2.4, §2.3.1", "hovering charge-to-mass ratio", None,
                    res["hover_q_over_m"], "C/kg", None, "the PIC field data are not available; ours is Eq. 2.4 with "
                    "the documented analytic field (1 km, 2000 kg/m3 asteroid, 1 V/m at 1131 m)", reproducible=False))
    return out


def eglider_response(quick: bool = False) -> dict:
    """Closed loop of the seed 002 §3.1 controller on a documented analytic plant.

    The PIC fields of the thesis are not available. Plant (2D, X axial, R radial, inertial as in
    §3.1.2): a 1 km radius, 2000 kg/m^3 asteroid; the reference point 800 m along X and 800 m
    along R from its centre (off the axis, where seed 002 notes Eq. 3.5 is singular); a local field
    ``E(s) = E0 + G (s - s0)`` with |E0| = 1 V/m pointing away from the asteroid (so that the
    equilibrium charge of Eq. 2.4 alone balances gravity) and a symmetric, trace-free gradient
    G = [[-0.5, 0.2], [0.2, 0.5]] V/m^2 of near-surface photoelectron-sheath order. Q0 from Eq. 2.4
    (no SRP); electrodes at L/2 = 0.5 m; charges limited to 5 Q0 and 0.05 C.
    """
    from scipy.integrate import solve_ivp
    from . import charge_control as cc
    GM = 6.674e-11 * 2000 * 4 / 3 * math.pi * 1000.0**3
    s0 = np.array([800.0, 800.0])
    g0 = -GM * s0 / np.linalg.norm(s0) ** 3
    E0 = -g0 / np.linalg.norm(g0) * 1.0
    Gf = np.array([[-0.5, 0.2], [0.2, 0.5]])
    m, I, arm = 1.0, 0.1, 1.0
    Q0 = float(-m * (g0 @ E0) / (E0 @ E0))        # Eq. 2.4 along the field: Q0 E0 + m g0 = 0
    p = cc.EGliderParams(mass=m, inertia=I, arm=arm, Q0=Q0, target=(s0[0], s0[1], 0.0),
                         kp=(4e-4, 4e-4, 4e-3), ki=(1e-7, 0.0, 0.0), kd=(4e-2, 4e-2, 0.12),
                         Q_max=abs(Q0) * 5, q_max=0.05, deadband=1.0)
    dt, t_end = 1.0, 1500.0 if quick else 1800.0
    x = np.array([s0[0] + 10.0, s0[1] - 8.0, 0.3, 0.0, 0.0, 0.0])   # offset start (X, R, theta, rates)
    integ, ts, errs, Qs, q1s, q2s = 0.0, [], [], [], [], []
    for k in range(int(t_end / dt)):
        s, th = x[0:2], x[2]
        E = E0 + Gf @ (s - s0)
        err = np.array([s[0] - s0[0], s[1] - s0[1], th])
        integ = min(max(integ + err[0] * dt, -p.integral_limit), p.integral_limit)
        acc = cc.eglider_accelerations(err, x[3:6], np.array([integ, 0, 0]), p)
        Q, q1, q2, _ = cc.eglider_charges(acc, s, th, E, Gf, p)
        S = cc.eglider_dipole(q1, q2, th, arm)

        def rhs(t, y):
            ss = y[0:2]
            EE = E0 + Gf @ (ss - s0)
            a = -GM * ss / np.linalg.norm(ss) ** 3 + (Q * EE + Gf @ S) / m
            return np.concatenate((y[3:6], [a[0], a[1], (S[1] * EE[0] - S[0] * EE[1]) / I]))
        x = solve_ivp(rhs, (0, dt), x, rtol=1e-9, atol=1e-12).y[:, -1]
        ts.append((k + 1) * dt)
        errs.append(np.array([x[0] - s0[0], x[1] - s0[1], x[2]]))
        Qs.append(Q)
        q1s.append(q1)
        q2s.append(q2)
    return {"t": np.array(ts), "err": np.array(errs), "Q": np.array(Qs), "q1": np.array(q1s), "q2": np.array(q2s),
            "hover_q_over_m": Q0 / m, "initial_error": np.array([10.0, -8.0, 0.3])}


# -- seed 004 ----------------------------------------------------------------------------------------

def seed004(cfg: Config) -> list[Result]:
    from . import periodic_orbits as po
    out = []
    out.append(make("004.eq25.ratio_2pi", "004", "Eq. 25, §4.1", "case B A_y/A_x at tau_p = 2 pi", -2.0,
                    po.ellipse_ratio(1.0, "B"), "1", 1e-9, "the CW 2:1 ellipse"))
    A = po.full_state_orbit("A", 20, 10, 2)
    out.append(make("004.sec5_3.period_A", "004", "§5.3", "full-state case A period (20, 10, B_z 2)", 0.73,
                    A.period_s / 86400, "day", 0.02))
    B4 = po.full_state_orbit("B", 20, 10, 4)
    out.append(make("004.sec5_3.period_B4", "004", "§5.3", "full-state case B period (20, 10, B_z 4)", 4.4,
                    B4.period_s / 86400, "day", 0.02, "Eq. 29 gives 4.04 days = 97 h, which is what Table 5 lists "
                    "(1 revolution, 97 h): the text's 4.4 days disagrees with both"))
    for case, Ax, Az, Bz, revs, tf in [("A", 20, 10, 2, 2.5, 43.9), ("B", 20, 10, 2, 2, 98.7), ("B", 10, 45, 4, 1, 97.0),
                                       ("B", 10, 45, 2, 2, 98.7)]:
        o = po.full_state_orbit(case, Ax, Az, Bz)
        out.append(make(f"004.table5.tf.{case}_{Ax}_{Az}_{Bz}", "004", "Table 5", f"t_f of {revs} revs, case {case} "
                        f"({Ax}, {Az}, B_z {Bz})", tf, revs * o.period_s / 3600, "h", 0.005))
    sB = po.full_state_orbit("B", 10, 45, 2).floquet()
    out.append(make("004.sec5_4.sigma_min_B", "004", "§5.4", "smallest case B |sigma|_max (B_z 2, A_x 10, A_z 45)",
                    1.8, sB["max_modulus"], "1", 0.1))
    a12, b12 = (po.in_plane_orbit(c, 20, 12 * 3600).floquet()["max_modulus"] for c in "AB")
    out.append(make("004.sec5_2.A_more_unstable", "004", "§5.2", "case A |sigma|_max exceeds case B (1 = yes; "
                    "A_x 20 m, 12 h)", 1.0, float(a12 > b12), "1", 0.0, f"|sigma|_max A {a12:.4g}, B {b12:.4g}"))
    sig_bz = [po.full_state_orbit("B", 10, 45, bz).floquet()["max_modulus"] for bz in (2, 4, 6)]
    out.append(make("004.sec5_4.grows_with_Bz", "004", "§5.4", "|sigma|_max grows with B_z (1 = yes; case B, 10, 45)",
                    1.0, float(sig_bz[0] < sig_bz[1] < sig_bz[2]), "1", 0.0,
                    "B_z 2, 4, 6: " + ", ".join(f"{x:.4g}" for x in sig_bz)))
    sA = po.full_state_orbit("A", 50, 80, 2).floquet()
    out.append(make("004.sec5_4.sigma_min_A", "004", "§5.4", "smallest case A |sigma|_max (B_z 2, A_x 50, A_z 80)",
                    3511.0, sA["max_modulus"], "1", None, "order of magnitude"))
    # Fig. 3-4: planar orbits and potentials, Fig. 5: multipliers, Fig. 6-7: full-state orbits
    fig, path = _figure(cfg, "004_fig3_4_planar", "Seed 004 Fig. 3-4: planar periodic orbits (A_x = 20 m, tau_p = pi) "
                        "of cases A and B propagated open loop through Eq. 13, and their craft-1 potential histories (Eq. 14).")
    ax1, ax2 = fig.add_subplot(121), fig.add_subplot(122)
    for case in "AB":
        o = po.in_plane_orbit(case, 20.0, math.pi / po.TABLE2["omega"])
        sol = o.propagate(1.0, dense=True)
        tau = np.linspace(0, o.tau_p, 400)
        Y = sol.sol(tau)
        ax1.plot(Y[1], Y[0], label=f"case {case}")
        t, phi = o.potential_history(200)
        ax2.plot(t / 3600, phi / 1e3, label=f"case {case}")
    ax1.set_xlabel("y [m]")
    ax1.set_ylabel("x [m]")
    ax1.set_aspect("equal")
    ax1.legend(fontsize=7)
    ax2.set_xlabel("time [h]")
    ax2.set_ylabel("craft-1 potential [kV]")
    _save(fig, path)
    fig, path = _figure(cfg, "004_fig5_floquet", "Seed 004 Fig. 5: Floquet multipliers of case B planar orbits in "
                        "the complex plane for several A_x and periods, with the unit circle.")
    ax = fig.add_subplot(111)
    phi = np.linspace(0, 2 * math.pi, 200)
    ax.plot(np.cos(phi), np.sin(phi), "k:", lw=0.8)
    for Ax in (10.0, 30.0):
        for hours in (1.0, 2.4, 6.0, 12.0):
            sig = po.in_plane_orbit("B", Ax, hours * 3600).floquet()["multipliers"]
            ax.plot(sig.real, sig.imag, "o", ms=3, label=f"A_x {Ax:g} m, {hours:g} h")
    ax.set_aspect("equal")
    ax.set_xlabel("Re sigma")
    ax.set_ylabel("Im sigma")
    ax.legend(fontsize=6, ncol=2)
    _save(fig, path)
    fig, path = _figure(cfg, "004_fig6_7_full_state", "Seed 004 Fig. 6-7: full-state periodic orbits (A_x = 20 m, "
                        "A_z = 10 m): case A with B_z = 2 (0.73 day) and case B with B_z = 4 (4.04 days).")
    ax = fig.add_subplot(111, projection="3d")
    for o, lab in ((A, "case A, B_z 2"), (B4, "case B, B_z 4")):
        tau = np.linspace(0, o.tau_p, 600)
        Y = np.array([o.state(t) for t in tau])
        ax.plot(Y[:, 0], Y[:, 1], Y[:, 2], label=lab)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.legend(fontsize=7)
    _save(fig, path)
    out += perturbed_runs(cfg)
    return out


#: coupling of the Tables 3-5 co-simulations (``cosim.master``): the midpoint extrapolation is second
#: order in the step, so at 60 s the coupling error stays well below the perturbations being measured
COUPLING = "extrapolate"


def _deviation_run(ssp, stop, step, sets, orbit, w) -> tuple[float, str]:
    """Run the PeriodicInPlane system; X_err of craft 1 (relative to the pair's CM) at the end, or at the last
    recorded step if the formation collapsed (bodies overlap), with a note saying so."""
    import tempfile
    from ..cosim.master import SimulationError, run_system
    from ..cosim.results import load
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "run.mcap"
        note = ""
        try:
            run_system(ssp, stop=stop, step=step, overrides=sets, out=out, interval=10, progress=False,
                       coupling=COUPLING)
        except SimulationError as exc:
            note = f" The co-simulated formation collapsed ({str(exc).split(': ', 1)[0]}); X_err is taken at the last recorded step."
        d = load(out)
    t = d["time"][-1]
    r1 = np.array([d[f"craft1.r[{i}]"][-1] for i in (1, 2, 3)])
    r2 = np.array([d[f"craft2.r[{i}]"][-1] for i in (1, 2, 3)])
    return float(np.linalg.norm((r1 - r2) / 2 - orbit.state(w * t)[:3])), note


def perturbed_runs(cfg: Config) -> list[Result]:
    """Seed 004 Tables 3-4 re-run through the PeriodicInPlane SSP system (SRP and Debye variation)."""
    from ..fmi.build import project_root
    from . import periodic_orbits as po
    ssp = project_root() / "build" / "ssp" / "PeriodicInPlane.ssp"
    rows = [("3", "A", 20, 12, 48, 1.05e3, False), ("3", "B", 20, 12, 48, 3.65e-2, False),
            ("3", "B", 20, 2.4, 48, 7.34e-3, False), ("4", "A", 20, 2.4, 48, 2.66e3, True),
            ("4", "B", 20, 2.4, 48, 1.76e-1, True)]
    if cfg.quick:
        rows = [r for r in rows if r[0] == "4"]
    # With the midpoint extrapolation the stable case-B deviations (mm to dm) still carry coupling error
    # at 30 s (Table 3 case B 2.4 h: 0.077, 0.0125, 0.0046 m at 30, 15, 10 s), so the full report runs
    # Tables 3-4 at 10 s; Table 5's deviations (m to km) are run at 30 s.
    step = 30.0 if cfg.quick else 10.0
    step5 = 30.0
    out, names = [], []
    w = po.TABLE2["omega"]
    for table, case, Ax, tp, tf, pub, debye in rows:
        o = po.in_plane_orbit(case, float(Ax), tp * 3600)
        X = o.state(0.0)
        r0, v0 = X[:3], w * X[3:]
        sets = [f"control.pp_case={1 if case == 'A' else 2}", f"control.pp_Ax={Ax}", f"control.pp_period={tp * 3600}",
                "env.debye_model=1", "env.environment=geo_average"]
        for k, sgn in ((1, 1), (2, -1)):
            sets += [f"craft{k}.r0[{i + 1}]={sgn * r0[i]}" for i in range(3)]
            sets += [f"craft{k}.v0[{i + 1}]={sgn * v0[i]}" for i in range(3)]
        if not debye:
            # the seed's constant lambda_D = 180 m (Table 2): the local-time model with no variation
            # (the GEO environment's own Debye length, 179.45 m, would shift the orbit)
            sets += ["env.Kp=0"] + [f"env.lambda_{f}[{k}]=0" for f in ("cos", "sin") for k in (1, 2, 3)]
        err, collapsed = _deviation_run(ssp, tf * 3600, step, sets, o, w)
        rid = f"004.table{table}.{case}_{Ax}_{tp:g}h"
        names.append((table, case, err, pub))
        out.append(make(rid, "004", f"Table {table}", f"X_err after {tf} h, case {case}, A_x {Ax} m, t_p {tp:g} h"
                        + (" (SRP, Debye variation)" if debye else " (SRP only)"), pub, err, "m", None,
                        f"co-simulation at {step:g} s steps with midpoint extrapolation (second order; a zero-order "
                        "hold would add about 20 m per 2.4 h period here). The small case-B values still depend on the "
                        "step: Table 3 case B 2.4 h gives 0.077, 0.0125 and 0.0046 m at 30, 15 and 10 s, case B 12 h "
                        "0.30, 0.10 and 0.067 m. The stable case-B values are small differences of large motions and follow the "
                        "model details (our Debye model is of the seed's form but not its data; the feed-forward "
                        "runs on the time schedule). Case A is unstable (Floquet multipliers in the thousands): "
                        "its deviation amplifies every small difference, the step included (Table 4 case A: 1.5 km "
                        "at 30 s, 19 m at 10 s)." + collapsed,
                        f"coulombfmu reproduce --only {rid}"))
    if not cfg.quick:
        for case, Ax, Az, Bz, Kp, revs, tf, pub in [("A", 20, 10, 2, 0, 2.5, 43.9, 1.59e3), ("B", 20, 10, 2, 0, 2, 98.7, 3.66e2),
                                                    ("B", 10, 45, 4, 0, 1, 97.0, 5.43e1), ("B", 10, 45, 2, 0, 2, 98.7, 4.91e-1),
                                                    ("B", 10, 45, 2, 4, 2, 98.7, 1.85e1), ("B", 10, 45, 2, 8, 2, 98.7, 5.64)]:
            o = po.full_state_orbit(case, float(Ax), float(Az), Bz)
            X = o.state(0.0)
            r0, v0 = X[:3], w * X[3:]
            sets = [f"control.pp_case={1 if case == 'A' else 2}", f"control.pp_Ax={Ax}", f"control.pp_Az={Az}",
                    f"control.pp_Bz={Bz}", f"env.Kp={Kp}"]
            for k, sgn in ((1, 1), (2, -1)):
                sets += [f"craft{k}.r0[{i + 1}]={sgn * r0[i]}" for i in range(3)]
                sets += [f"craft{k}.v0[{i + 1}]={sgn * v0[i]}" for i in range(3)]
            t_end = revs * o.period_s
            err, collapsed = _deviation_run(ssp, t_end, step5, sets, o, w)
            names.append(("5", case, err, pub))
            rid = f"004.table5.{case}_{Ax}_{Az}_{Bz}_Kp{Kp}"
            out.append(make(rid, "004", "Table 5", f"X_err after {revs} revs ({tf} h), case {case} ({Ax}, {Az}, B_z {Bz}), "
                            f"Kp {Kp}", pub, err, "m", None, "as Tables 3-4: co-simulation at "
                            f"{step5:g} s with midpoint extrapolation, and our Debye model." + collapsed, f"coulombfmu reproduce --only {rid}"))
    fig, path = _figure(cfg, "004_tables3_5_deviations", "Seed 004 Tables 3-5: final position deviation X_err of "
                        "craft 1 from the nominal periodic orbit, published (monolithic integration) beside ours "
                        f"(PeriodicInPlane SSP system through the master with midpoint extrapolation, Tables 3-4 at "
                        f"{step:g} s and Table 5 at {step5:g} s steps, SRP and Debye variation).")
    ax = fig.add_subplot(111)
    labels = [f"T{t} {c}" for t, c, _, _ in names]
    x = np.arange(len(names))
    ax.semilogy(x - 0.1, [n[3] for n in names], "k*", ms=9, label="published")
    ax.semilogy(x + 0.1, [n[2] for n in names], "bo", label="ours (co-simulation)")
    ax.set_xticks(x)
    ax.set_xticklabels(labels, rotation=45, fontsize=7)
    ax.set_ylabel("X_err [m]")
    ax.legend(fontsize=7)
    _save(fig, path)
    for table in sorted({n[0] for n in names}):
        rows_t = [n for n in names if n[0] == table]
        A = [n for n in rows_t if n[1] == "A"]
        B = [n for n in rows_t if n[1] == "B"]
        if A and B:
            pub_rank = float(min(a[3] for a in A) > max(b[3] for b in B))
            our_rank = float(min(a[2] for a in A) > max(b[2] for b in B))
            out.append(make(f"004.table{table}.ranking", "004", f"Table {table}", "case A deviates more than case B "
                            "(1 = yes)", pub_rank, our_rank, "1", 0.0, "the ranking of the cases"))
    return out


SECTIONS = {"000": seed000, "001": seed001, "002": seed002, "004": seed004}


def reproduce(out: Path, only: list[str] | None = None, quick: bool = False, log=print, cfg: Config | None = None
              ) -> list[Result]:
    cfg = cfg or Config(quick=quick, out=Path(out))
    cfg.out = Path(out)
    cfg.quick = quick
    (cfg.out / "figures").mkdir(parents=True, exist_ok=True)
    results = []
    for seed, fn in SECTIONS.items():
        if only and not any(o.startswith(seed) for o in only):
            continue
        t0 = time.perf_counter()
        rows = fn(cfg)
        if only:
            rows = [r for r in rows if any(r.id.startswith(o) or o == seed for o in only)]
        for r in rows:
            log(f"  {r.id:<34} {r.status:<16} ours {r.ours!s:<24} published {r.published}")
        log(f"seed {seed}: {len(rows)} results in {time.perf_counter() - t0:.1f} s")
        results += rows
    (cfg.out / "results.json").write_text(json.dumps(
        [{"id": r.id, "published": r.published, "ours": r.ours, "unit": r.unit, "rel_diff": r.rel_diff,
          "status": r.status, "tolerance": r.tolerance, "kind": r.kind, "note": r.note} for r in results], indent=1))
    write_report(cfg, results)
    return results


def _num(x) -> str:
    return "—" if x is None else (f"{x:.4g}" if isinstance(x, float) else str(x))


def write_report(cfg: Config, results: list[Result]) -> Path:
    lines = ["# coulombfmu verification report", "",
             "Every row is recomputed by `coulombfmu reproduce` from the shipped physics, analysis, FMUs and SSP "
             "systems. The status follows from the numbers: *agrees* when |ours - published| / |published| is "
             "within the stated tolerance (or within a factor 10 where the tolerance is 'order'), *differs* "
             "otherwise, *not reproducible* where the seed's data is not available (then *ours* is the closest "
             "substitute).", ""]
    if cfg.quick:
        lines += ["_Quick mode: fewer shell points and fewer perturbed runs._", ""]
    for seed, title in SEEDS.items():
        rows = [r for r in results if r.seed == seed]
        if not rows:
            continue
        lines += [f"## Seed {seed}: {title}", "",
                  "| seed | where | quantity | published | ours | unit | rel. diff | tolerance | status | explanation | command |",
                  "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
        for r in rows:
            tol = "order" if r.tolerance is None else f"{100 * r.tolerance:g} %"
            rel = "—" if r.rel_diff is None else f"{100 * r.rel_diff:+.3g} %"
            lines.append(f"| {seed} | {r.where} | {r.quantity} | {_num(r.published)} | {_num(r.ours)} | {r.unit} | "
                         f"{rel} | {tol} | **{r.status}** | {r.note} | `{r.command}` |")
        for block in cfg.tables.get(seed, []):
            lines += ["", block]
        figs = [(p, c) for p, c in cfg.figures if p.name.startswith(seed)]
        for p, c in figs:
            lines += ["", f"![{p.stem}](figures/{p.name})", "", f"*{c}*"]
        lines.append("")
    path = cfg.out / "report.md"
    path.write_text("\n".join(lines) + "\n")
    return path
