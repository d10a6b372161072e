"""Units used in modelDescription.xml, with their SI base-unit exponents.

FMI 2.0 ``<BaseUnit>`` attributes: kg, m, s, A, K, mol, cd, rad, factor, offset.
Every Real variable's ``unit`` must be a key of :data:`UNITS` (a test checks it).
"""

from __future__ import annotations

from ..constants import ELEMENTARY_CHARGE   # the eV

#: unit name -> (base-unit exponents, factor)
UNITS: dict[str, tuple[dict[str, int], float]] = {
    "1": ({}, 1.0),
    "m": ({"m": 1}, 1.0),
    "m/s": ({"m": 1, "s": -1}, 1.0),
    "m.s": ({"m": 1, "s": 1}, 1.0),
    "m/s2": ({"m": 1, "s": -2}, 1.0),
    "m2": ({"m": 2}, 1.0),
    "m3/s2": ({"m": 3, "s": -2}, 1.0),
    "1/m3": ({"m": -3}, 1.0),
    "1/s": ({"s": -1}, 1.0),
    "1/s2": ({"s": -2}, 1.0),
    "1/s3": ({"s": -3}, 1.0),
    "V/m": ({"kg": 1, "m": 1, "s": -3, "A": -1}, 1.0),
    "V/m2": ({"kg": 1, "s": -3, "A": -1}, 1.0),
    "C2": ({"A": 2, "s": 2}, 1.0),
    "s": ({"s": 1}, 1.0),
    "kg": ({"kg": 1}, 1.0),
    "kg.m2": ({"kg": 1, "m": 2}, 1.0),
    "N": ({"kg": 1, "m": 1, "s": -2}, 1.0),
    "N.m": ({"kg": 1, "m": 2, "s": -2}, 1.0),
    "rad": ({"rad": 1}, 1.0),
    "rad/s": ({"rad": 1, "s": -1}, 1.0),
    "rad/s2": ({"rad": 1, "s": -2}, 1.0),
    "W/m2": ({"kg": 1, "s": -3}, 1.0),
    "W": ({"kg": 1, "m": 2, "s": -3}, 1.0),
    "J": ({"kg": 1, "m": 2, "s": -2}, 1.0),
    "V": ({"kg": 1, "m": 2, "s": -3, "A": -1}, 1.0),
    "V/s": ({"kg": 1, "m": 2, "s": -4, "A": -1}, 1.0),
    "C": ({"A": 1, "s": 1}, 1.0),
    "A": ({"A": 1}, 1.0),
    "A/m2": ({"A": 1, "m": -2}, 1.0),
    "F": ({"kg": -1, "m": -2, "s": 4, "A": 2}, 1.0),
    "eV": ({"kg": 1, "m": 2, "s": -2}, ELEMENTARY_CHARGE),
    "kg/s": ({"kg": 1, "s": -1}, 1.0),
    "N.m.s": ({"kg": 1, "m": 2, "s": -1}, 1.0),
    "C.m": ({"A": 1, "s": 1, "m": 1}, 1.0),
}
