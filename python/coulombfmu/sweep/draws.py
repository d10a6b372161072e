"""The parameters of run k: a function of the spec and k alone, so that the same spec gives the same
table on any number of workers, in any order, and a resumed sweep draws what the first would have.

Runs are numbered grid point by grid point: run k is draw ``k % runs`` at grid point ``k // runs``
(grids form a Cartesian product in the order of ``[vary]``, the last varying fastest). The random
parameters of run k come from ``numpy.random.default_rng([seed, k])``, drawn in ``[vary]`` order.
"""

from __future__ import annotations

import itertools

import numpy as np

from .spec import SweepSpec


def grid_point(spec: SweepSpec, index: int) -> dict:
    grids = [spec.vary[n].args for n in spec.grid_names]
    point = next(itertools.islice(itertools.product(*grids), index, None)) if grids else ()
    return dict(zip(spec.grid_names, point))


def parameters(spec: SweepSpec, k: int) -> dict:
    """{parameter name: value} of run k (0 <= k < spec.total)."""
    if not 0 <= k < spec.total:
        raise IndexError(f"run {k} is outside the sweep's {spec.total} runs")
    values = grid_point(spec, k // spec.runs)
    rng = np.random.default_rng([spec.seed, k])
    out = {}
    for name, d in spec.vary.items():
        if d.kind == "grid":
            out[name] = values[name]
        elif d.kind == "uniform":
            out[name] = float(rng.uniform(*d.args))
        elif d.kind == "normal":
            out[name] = float(rng.normal(*d.args))
        else:                                          # choice
            out[name] = d.args[int(rng.integers(len(d.args)))]
    return out
