"""``./run demo`` (for now): a one-day CW relative orbit of one craft.

Loads the built OrbitalPropagator FMU through FMPy as any importer would,
flies the bounded 2:1 relative ellipse (y0' = -2 n x0) for one day at a 60 s
communication step, compares every sample with the closed-form CW solution,
prints a summary and writes a PNG plot.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .constants import MU_EARTH, R_GEO
from .fmi.build import project_root
from .fmutools import LoadedFmu
from .physics import cw

R_NAMES = [f"r[{i}]" for i in (1, 2, 3)]
V_NAMES = [f"v[{i}]" for i in (1, 2, 3)]


def run_demo(out_dir: Path, fmu_path: Path | None = None, x0: float = 25.0, z0: float = 5.0,
             step: float = 60.0, duration: float = 86400.0) -> dict:
    fmu_path = fmu_path or project_root() / "build" / "fmus" / "OrbitalPropagator.fmu"
    n = math.sqrt(MU_EARTH / R_GEO**3)
    X0 = cw.bounded_ellipse_state(x0, n)
    X0[2] = z0
    fmu = LoadedFmu(fmu_path, "craft1")
    start = {"model": 1, "mass": 150.0, "mean_motion": n}
    start.update({f"r0[{i + 1}]": X0[i] for i in range(3)})
    start.update({f"v0[{i + 1}]": X0[3 + i] for i in range(3)})
    fmu.initialize(start)
    steps = int(round(duration / step))
    t = np.arange(steps + 1) * step
    X = np.empty((steps + 1, 6))
    X[0] = fmu.get(R_NAMES + V_NAMES)
    for k in range(steps):
        fmu.step(k * step, step)
        X[k + 1] = fmu.get(R_NAMES + V_NAMES)
    fmu.close()
    exact = np.array([cw.propagate(X0, n, tk) for tk in t])
    pos_err = float(np.max(np.linalg.norm(X[:, :3] - exact[:, :3], axis=1)))
    summary = {
        "period_h": 2 * math.pi / n / 3600,
        "max_radial_m": float(np.max(np.abs(X[:, 0]))),
        "max_along_track_m": float(np.max(np.abs(X[:, 1]))),
        "max_error_vs_closed_form_m": pos_err,
    }
    print(f"One-day CW relative orbit of one craft at GEO (OrbitalPropagator model 1, {step:g} s steps)")
    print(f"  initial state   r0 = {X0[:3].round(6).tolist()} m, v0 = {X0[3:].round(9).tolist()} m/s")
    print(f"  final state     r  = {X[-1, :3].round(6).tolist()} m")
    print(f"  orbit period    {summary['period_h']:.4f} h (sidereal day)")
    print(f"  ellipse         radial +/-{summary['max_radial_m']:.3f} m, "
          f"along-track +/-{summary['max_along_track_m']:.3f} m (2:1)")
    print(f"  max |r - r_CW closed form| over the day = {pos_err:.3e} m")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    out_dir.mkdir(parents=True, exist_ok=True)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.5))
    ax1.plot(X[:, 1], X[:, 0], label="FMU (model 1)")
    ax1.plot(exact[::30, 1], exact[::30, 0], "k.", ms=3, label="closed-form CW")
    ax1.set_xlabel("along-track y [m]")
    ax1.set_ylabel("radial x [m]")
    ax1.set_aspect("equal")
    ax1.legend(loc="center")
    ax1.set_title("Relative orbit in the Hill frame")
    for i, lab in enumerate(("x radial", "y along-track", "z normal")):
        ax2.plot(t / 3600, X[:, i], label=lab)
    ax2.set_xlabel("time [h]")
    ax2.set_ylabel("position in H [m]")
    ax2.legend()
    ax2.set_title("Components versus time")
    fig.suptitle("coulombfmu demo: bounded CW ellipse at GEO, one day")
    fig.tight_layout()
    png = out_dir / "demo.png"
    fig.savefig(png, dpi=110)
    plt.close(fig)
    print(f"  plot            {png}")
    return summary
