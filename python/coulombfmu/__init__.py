"""coulombfmu: FMI 2.0 co-simulation components for electrostatically actuated spacecraft.

Layout (see README.md and ../shared/DESIGN.md):

- ``physics/``  pure SI functions, one home for each equation, citing the seeds;
- ``fmi/``      the shared FMI glue: variable tables, the slave base, the build pipeline;
- ``analysis/`` paper analyses built on ``physics/``;
- ``cosim/``    the co-simulation master and recorder.

Every import inside this package is relative, so that ``coulombfmu build`` can
bundle the package into an FMU under a build-unique name (see ``fmi/build.py``).
"""

__version__ = "0.1.0"
