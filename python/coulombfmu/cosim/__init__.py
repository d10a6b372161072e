"""System simulation: SSP files, the FMPy co-simulation master and MCAP recording.

- ``ssd``: the system model, SSP 1.0 reading (with validation), writing and packing;
- ``systems``: the reference systems of ``ssp/`` as code (the .ssd files are generated from it);
- ``master``: the stepping algorithm (Gauss-Seidel or Jacobi, fixed step);
- ``recorder``: the MCAP observer; ``results``: ``load`` / ``recover`` / plots.

As in libcosim, the stepping algorithm, the observers and the system model
are separate pieces combined by :func:`master.run_system`.
"""

from .results import load

__all__ = ["load"]
