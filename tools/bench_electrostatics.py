"""Benchmark (not a test): cost and accuracy of the electrostatic fidelity levels.

Two Surface-MSM spheres (radius 1 m, n equal spheres each, sized to the exact
capacitance) 10 m apart at +20 kV and -10 kV, with random attitudes. For total
sphere counts from 2 to 1000, prints the median wall time of one force and
torque evaluation for

- MSM exact, direct solve of the assembled system,
- MSM exact, block Gauss-Seidel on the self blocks factored once,
- AFM order 2 (susceptibilities computed once),

and the speedup of AFM over exact MSM beside the accuracy it loses (relative
force and torque error against exact MSM), all measured in this one run.

    .venv/bin/python tools/bench_electrostatics.py
"""

from __future__ import annotations

import statistics
import time

import numpy as np

from coulombfmu.analysis.electrostatic_accuracy import random_dcm
from coulombfmu.physics import body_models as bm
from coulombfmu.physics import electrostatics as es
from coulombfmu.physics.interaction import AfmModel, MsmModel


def median_time(fn, min_repeats=5, budget=1.0):
    times = []
    t_end = time.perf_counter() + budget
    while len(times) < min_repeats or time.perf_counter() < t_end:
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
        if len(times) >= 200:
            break
    return statistics.median(times)


def main() -> None:
    rng = np.random.default_rng(0)
    positions = np.array([[0.0, 0.0, 0.0], [7.0, 7.0, 1.0]])
    dcms = [random_dcm(rng), random_dcm(rng)]
    V = np.array([20e3, -10e3])
    print("Two SMSM spheres (R = 1 m) 10 m apart; time per force + torque evaluation")
    print(f"{'spheres':>8} {'MSM direct':>12} {'MSM block':>12} {'AFM 2':>10} {'AFM speedup':>12} "
          f"{'AFM force err':>14} {'AFM torque err':>15} {'block err':>10}")
    target = None
    for per_body in (1, 5, 25, 100, 200, 350, 500):
        body = bm.smsm_model(f"sphere_{per_body}", bm.fibonacci_sphere(per_body, 1.0), es.sphere_capacitance(1.0)) \
            if per_body > 1 else bm.BodyModel("sphere", [[0, 0, 0]], [1.0])
        msm = MsmModel([body, body], shielding=False)
        afm = AfmModel([body, body], 2)
        truth = msm.evaluate(positions, dcms, V, np.inf)
        block = msm.evaluate(positions, dcms, V, np.inf, method="block")
        approx = afm.evaluate(positions, dcms, V)
        t_direct = median_time(lambda: msm.evaluate(positions, dcms, V, np.inf))
        t_block = median_time(lambda: msm.evaluate(positions, dcms, V, np.inf, method="block"))
        t_afm = median_time(lambda: afm.evaluate(positions, dcms, V))
        f_err = np.linalg.norm(approx.F_W - truth.F_W) / np.linalg.norm(truth.F_W)
        torque_scale = np.linalg.norm(truth.L_B)
        l_err = np.linalg.norm(approx.L_B - truth.L_B) / torque_scale if torque_scale > 0 else float("nan")
        b_err = np.linalg.norm(block.F_W - truth.F_W) / np.linalg.norm(truth.F_W)
        print(f"{2 * per_body:>8d} {t_direct * 1e3:>10.3f}ms {t_block * 1e3:>10.3f}ms {t_afm * 1e6:>8.1f}us "
              f"{t_direct / t_afm:>11.0f}x {100 * f_err:>13.3f}% {100 * l_err:>14.2f}% {b_err:>10.1e}")
        if per_body == 200:
            target = t_direct / t_afm
    print(f"AFM 2 over exact MSM at 200 spheres per body: {target:.0f}x (issue 3 asks for at least 100x)")


if __name__ == "__main__":
    main()
