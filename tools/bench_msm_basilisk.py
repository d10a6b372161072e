"""MSM time per update against sphere count, beside Basilisk's msmForceTorque for the same layout.

    .venv/bin/python tools/bench_msm_basilisk.py

Two bodies of n Surface-MSM spheres each (radius 1 m spheres sized to the exact capacitance) 10 m
apart, random attitudes: the median time of one exact MSM force and torque evaluation
(``physics.interaction.MsmModel``, direct solve) for n = 1, 10, 50, 200. The Basilisk column is
``msmForceTorque``'s time per update for the same layout as measured with bsk 2.12.1 and reported
in issue 12 (Basilisk is not installed here); ours is measured in this one run.
"""

from __future__ import annotations

import numpy as np

from coulombfmu.analysis.electrostatic_accuracy import random_dcm
from coulombfmu.physics import body_models as bm
from coulombfmu.physics import electrostatics as es
from coulombfmu.physics.interaction import MsmModel

from bench_electrostatics import median_time          # tools/ is the script's folder

#: spheres per craft -> Basilisk msmForceTorque time per update [s] (bsk 2.12.1, issue 12)
BASILISK = {1: 0.44e-6, 10: 4.3e-6, 50: 122e-6, 200: 2.87e-3}


def main() -> None:
    rng = np.random.default_rng(0)
    positions = np.array([[0.0, 0.0, 0.0], [7.0, 7.0, 1.0]])
    dcms = [random_dcm(rng), random_dcm(rng)]
    V = np.array([20e3, -10e3])
    print(f"{'spheres/craft':>13} {'coulombfmu MSM':>15} {'Basilisk (bsk 2.12.1)':>22} {'ratio':>7}")
    for n in BASILISK:
        body = bm.BodyModel("sphere", [[0, 0, 0]], [1.0]) if n == 1 else \
            bm.smsm_model(f"s{n}", bm.fibonacci_sphere(n, 1.0), es.sphere_capacitance(1.0))
        model = MsmModel([body, body], shielding=False)
        t = median_time(lambda: model.evaluate(positions, dcms, V, np.inf), budget=2.0)
        print(f"{n:>13d} {t * 1e6:>13.2f}us {BASILISK[n] * 1e6:>20.2f}us {t / BASILISK[n]:>7.2f}")


if __name__ == "__main__":
    main()
