"""The spherical-harmonics gravity parameters of a rotating main body, declared once for the FMUs
that take them (AirlessBody, which publishes the field, and OrbitalPropagator model 5, which
integrates it) so that both read the same file, degree and rotation the same way.

Names: ``<prefix>gravity_file``, ``<prefix>gravity_degree``, ``<prefix>rotation_rate``,
``<prefix>rotation_axis[1..3]``, ``<prefix>rotation_angle0``.
"""

from __future__ import annotations

import numpy as np

from ..physics import airless_body as ab
from ..physics import spherical_harmonics as sh
from .variables import Variable, vector


def variables(prefix: str, when: str, file_start: str) -> list[Variable]:
    """The five parameters; ``when`` says in which configuration they apply."""
    return [
        Variable(f"{prefix}gravity_file", "parameter", "String", start=file_start,
                 description=f"{when}: spherical-harmonics coefficient file, a library name (mascon_example, an "
                             "example, not a measured field) or the path of a JSON file (AirlessBody README)"),
        Variable(f"{prefix}gravity_degree", "parameter", "Integer", start=8, min=0, max=sh.MAX_DEGREE,
                 description=f"{when}: degree and order of the expansion used (at most the file's)"),
        Variable(f"{prefix}rotation_rate", "parameter", unit="rad/s", start=0.0, min=-1.0, max=1.0,
                 description=f"{when}: spin rate of the body frame about the rotation axis"),
        *vector(f"{prefix}rotation_axis", 3, "parameter", f"{when}: spin axis, in the perifocal frame of the "
                "body's heliocentric orbit (RIC at t = 0 when the mean anomaly is 0 then)", start=[0.0, 0.0, 1.0]),
        Variable(f"{prefix}rotation_angle0", "parameter", unit="rad", start=0.0,
                 description=f"{when}: rotation angle of the body frame at t = 0"),
    ]


def load(values: dict, prefix: str, mu: float) -> ab.RotatingBodyGravity:
    """The rotating field from a slave's parameter values; ValueError naming the parameter and value."""
    name = values[f"{prefix}gravity_file"]
    try:
        field = sh.load_gravity_field(name, mu, values[f"{prefix}gravity_degree"])
    except ValueError as exc:
        raise ValueError(f"{prefix}gravity_file = {name!r} is invalid: {exc}") from None
    axis = np.array([values[f"{prefix}rotation_axis[{i}]"] for i in (1, 2, 3)])
    if not np.linalg.norm(axis) > 0.0:
        raise ValueError(f"{prefix}rotation_axis = [0, 0, 0] is invalid: valid range is any non-zero vector")
    return ab.RotatingBodyGravity(field, values[f"{prefix}rotation_rate"], tuple(axis.tolist()),
                                  values[f"{prefix}rotation_angle0"])
