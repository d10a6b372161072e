"""Write python/coulombfmu/data/gravity/mascon_example.json, the example spherical-harmonics field
the AirlessBody FMU ships (gravity_file = "mascon_example"):

    python tools/make_gravity_example.py

Not a measured asteroid field: the exact exterior expansion (degree 12, fully normalized) of three
point masses (50 %, 30 %, 20 % of the body at 20-27 m from its centre of mass, an elongated
contact-binary-like shape) about a 50 m reference radius, so that the coefficient-file path, the
normalization and the convergence can be exercised and checked against the masses themselves
(physics.spherical_harmonics.mascon_coefficients).
"""

from pathlib import Path

import numpy as np

from coulombfmu.physics import spherical_harmonics as sh

MASSES = [0.5, 0.3, 0.2]
POSITIONS = np.array([[20.0, 5.0, 0.0], [-25.0, -5.0, 4.0], [-12.5, -5.0, -6.0]])   # about the CM [m]
R, DEGREE, MU = 50.0, 12, 6.6743e-11 * 2200.0 * 4.0 / 3.0 * np.pi * 50.0**3
OUT = Path(__file__).resolve().parents[1] / "python" / "coulombfmu" / "data" / "gravity" / "mascon_example.json"


def main() -> None:
    C, S = sh.mascon_coefficients(MASSES, POSITIONS, R, DEGREE)
    OUT.write_text(sh.to_json(C, S, R, MU, "example field, NOT a measured asteroid: the exterior expansion of "
                              f"point masses {MASSES} at {POSITIONS.tolist()} m about a {R:g} m reference radius",
                              "tools/make_gravity_example.py (coulombfmu)",
                              mascons={"fractions": MASSES, "positions_m": POSITIONS.tolist()}))
    print(f"wrote {OUT} (degree {DEGREE})")


if __name__ == "__main__":
    main()
