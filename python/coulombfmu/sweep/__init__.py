"""Sweeps and Monte Carlo on Dask distributed (``coulombfmu sweep SPEC.toml --out DIR``).

- ``spec``: the TOML spec, parsed and checked (every bad key named);
- ``draws``: the parameters of run k, from the spec and k alone (reproducible on any cluster);
- ``runner``: one run in a worker process (a system through the master, or an analysis point);
- ``engine``: the Dask client (a LocalCluster of worker processes, or a scheduler address),
  results written as runs finish, resume, progress, ``results.parquet`` and ``summary.md``;
- ``plots``: ``coulombfmu sweep-plot DIR``.

``load(DIR)`` returns a sweep's result table (a ``pyarrow.Table``).
"""

from .engine import load

__all__ = ["load"]
