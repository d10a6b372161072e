"""The variable table: one list of :class:`Variable` per FMU.

From this one table come the pythonfmu registration (``slave.py``), the
modelDescription.xml (``model_description.py``), the README variable table
(``docs.py``) and the validation of parameters at initialization.

Defaults follow FMI 2.0: parameters are ``fixed`` with ``initial="exact"``;
inputs are ``continuous`` (Real) or ``discrete``; outputs are ``calculated``
from the state at initialization and after each step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

CAUSALITIES = ("parameter", "calculatedParameter", "input", "output", "local")
TYPES = ("Real", "Integer", "Boolean", "String")


def xml_literal(value) -> str:
    """A value as the XML Schema literal FMI and SSP attributes use (``true``, ``1e-05``, ``3``)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value) if isinstance(value, float) else str(value)


@dataclass(frozen=True)
class Variable:
    name: str
    causality: str
    type: str = "Real"
    unit: str = "1"
    description: str = ""
    start: Any = None
    min: float | None = None
    max: float | None = None
    #: the bounds exclude the end points (e.g. mass in (0, inf)); the XML min/max stay inclusive
    exclusive: bool = False
    #: meanings of the allowed values of an Integer selector, e.g. {1: "CW", 2: "nonlinear"}
    choices: dict[int, str] = field(default_factory=dict)
    variability: str | None = None
    initial: str | None = None
    #: Model Exchange: this variable is the time derivative of the named continuous state (FMI 2.0 derivative)
    derivative: str | None = None

    def __post_init__(self):
        if self.causality not in CAUSALITIES:
            raise ValueError(f"{self.name}: causality {self.causality!r} not in {CAUSALITIES}")
        if self.type not in TYPES:
            raise ValueError(f"{self.name}: type {self.type!r} not in {TYPES}")
        if self.causality in ("parameter", "input") and self.start is None:
            raise ValueError(f"{self.name}: a {self.causality} needs a start value")

    @property
    def fmi_variability(self) -> str:
        if self.variability:
            return self.variability
        if self.causality in ("parameter", "calculatedParameter"):
            return "fixed"
        return "continuous" if self.type == "Real" else "discrete"

    @property
    def fmi_initial(self) -> str | None:
        if self.initial:
            return self.initial
        if self.causality == "parameter":
            return "exact"
        if self.causality in ("output", "local", "calculatedParameter"):
            return "calculated"
        return None  # inputs carry no initial attribute

    @property
    def full_description(self) -> str:
        if not self.choices:
            return self.description
        opts = ", ".join(f"{k} {v}" for k, v in self.choices.items())
        return f"{self.description} ({opts})"

    def range_text(self) -> str:
        if self.choices:
            return "{" + ", ".join(str(k) for k in self.choices) + "}"
        lo = "-inf" if self.min is None else f"{self.min:g}"
        hi = "inf" if self.max is None else f"{self.max:g}"
        if self.min is None and self.max is None:
            return "finite" if self.type == "Real" else "any"
        left = "(" if (self.exclusive or self.min is None) else "["
        right = ")" if (self.exclusive or self.max is None) else "]"
        return f"{left}{lo}, {hi}{right}"

    def check(self, value: Any) -> str | None:
        """None if ``value`` is valid for this variable, else a message naming variable, value and range."""
        if self.type == "Real":
            ok = isinstance(value, (int, float)) and math.isfinite(value)
            if ok and self.min is not None:
                ok = value > self.min if self.exclusive else value >= self.min
            if ok and self.max is not None:
                ok = value < self.max if self.exclusive else value <= self.max
        elif self.type == "Integer":
            ok = not self.choices or value in self.choices
            if ok and self.min is not None:
                ok = value >= self.min
            if ok and self.max is not None:
                ok = value <= self.max
        else:
            ok = True
        if ok:
            return None
        unit = f" {self.unit}" if self.type == "Real" and self.unit != "1" else ""
        return f"{self.name} = {value!r}{unit} is invalid: valid range is {self.range_text()}"


def vector(name: str, n: int, causality: str, description: str, unit: str = "1",
           start: Any = 0.0, **kw) -> list[Variable]:
    """Structured-name vector ``name[1..n]`` (FMI 2.0 structured naming convention)."""
    starts = list(start) if isinstance(start, (list, tuple)) else [start] * n
    out = []
    for i in range(n):
        s = starts[i] if causality in ("parameter", "input") else None
        out.append(Variable(f"{name}[{i + 1}]", causality, unit=unit,
                            description=f"{description}, component {i + 1}", start=s, **kw))
    return out


def matrix(name: str, rows: int, cols: int, causality: str, description: str, unit: str = "1",
           start: Any = None, **kw) -> list[Variable]:
    """Structured-name matrix ``name[i,j]``, row-major; ``start`` is a nested list or None."""
    out = []
    for i in range(rows):
        for j in range(cols):
            s = start[i][j] if start is not None else None
            out.append(Variable(f"{name}[{i + 1},{j + 1}]", causality, unit=unit,
                                description=f"{description}, row {i + 1} column {j + 1}", start=s, **kw))
    return out
