"""The FMI glue, written once for every FMU.

- ``variables``: the variable table type (one table per FMU is the single
  source for registration, modelDescription.xml, README tables and parameter
  validation);
- ``units``: unit names and their SI base-unit exponents;
- ``slave``: the slave base class every ``fmus/<Name>/<Name>.py`` derives from;
- ``body_gravity``: the spherical-harmonics parameters of a rotating body, shared by the FMUs
  that take them;
- ``model_description``: modelDescription.xml generated from a table;
- ``build``: ``coulombfmu build`` (pythonfmu packaging, bundling, post-processing).
"""

from .slave import Fmi2Slave, FmuError
from .variables import Variable, vector, matrix

__all__ = ["Fmi2Slave", "FmuError", "Variable", "vector", "matrix"]
