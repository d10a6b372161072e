"""coulombfmu: FMI 2.0 co-simulation components for electrostatically actuated spacecraft.

Layout (README.md, "Layout"), imports flowing one way, runtime first:

The runtime (what an FMU bundles, ``packaging.fmus.RUNTIME``):

- ``constants``, ``library`` and ``data/``: physical constants and the body-model and
  environment data, one place each;
- ``physics/``  pure SI functions, one home for each equation, citing the seeds;
- ``control/``  the control laws the controller FMUs fly;
- ``fmi/``      the slave-side FMI glue: variable tables, the slave base, the exit guard.

The tooling, which no FMU contains:

- ``analysis/``  paper analyses built on the runtime (equilibria, AFM accuracy, charging figures);
- ``cosim/``     host side: FMU loading, SSP model/reader/writer, the system specs, the master,
  the MCAP recorder and results;
- ``packaging/`` ``coulombfmu build``: FMUs, modelDescription.xml, generated docs, the SSP stage;
- ``reports/``   ``coulombfmu reproduce``: compute and render per seed;
- ``sweep/``     ``coulombfmu sweep``: sweeps and Monte Carlo on Dask distributed;
- ``cli``, ``demo``: the command line.

Every import inside this package is relative, so that ``coulombfmu build`` can
bundle the runtime into an FMU under a build-unique name (see ``packaging/fmus.py``).
"""

__version__ = "0.3.0"
