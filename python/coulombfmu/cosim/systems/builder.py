"""Building a :class:`~coulombfmu.cosim.ssd.System` from code, checked against the FMUs' variables.

A *catalog* maps FMU name -> {variable: (causality, type)}; it is read from the
slave classes (:func:`catalog_from_slaves`, at build time) or the built FMUs
(:func:`catalog_from_fmus`), so a system that names a variable an FMU does not
have, or sets an output, fails when it is built, not when it runs.
"""

from __future__ import annotations

from ..ssd import Component, Connection, PoseSource, SspError, System, cast_value

ENV_SIGNALS = [f"{v}[{k}]" for v in ("n_e", "T_e", "n_i", "T_i") for k in (1, 2)] + ["lambda_D", "sunlit", "j_ph", "T_ph"]


class SystemBuilder:
    def __init__(self, name: str, description: str, stop: float, step: float, catalog: dict):
        self.system = System(name, {}, [], 0.0, stop, step, description)
        self.catalog = catalog

    def _var(self, fmu: str, var: str) -> tuple[str, str]:
        try:
            return self.catalog[fmu][var]
        except KeyError:
            raise SspError(f"system {self.system.name}: {fmu} has no variable {var!r}") from None

    def add(self, name: str, fmu: str, **params) -> "SystemBuilder":
        comp = Component(name, f"resources/{fmu}.fmu")
        for key, value in params.items():
            var = key.replace("__", ".")
            causality, t = self._var(fmu, var)
            if causality not in ("parameter", "input"):
                raise SspError(f"system {self.system.name}: {name}.{var} is an {causality}, not settable")
            comp.parameters[var] = (t, cast_value(t, value, f"system {self.system.name}: {name}.{var}"))
        self.system.components[name] = comp
        return self

    def connect(self, a: str, a_var: str, b: str, b_var: str) -> "SystemBuilder":
        ca, cb = self.system.components[a], self.system.components[b]
        ka, ta = self._var(ca.fmu_name, a_var)
        kb, tb = self._var(cb.fmu_name, b_var)
        ca.connectors[a_var] = (ka, ta)
        cb.connectors[b_var] = (kb, tb)
        self.system.connections.append(Connection(a, a_var, b, b_var))
        return self

    def pose(self, frame: str, position: str, angle: str | None = None, attitude: str | None = None):
        """Declare a craft's pose on /tf (:class:`~coulombfmu.cosim.ssd.PoseSource`)."""
        for what, n in ((position, 3), (attitude, 4)):
            if what:
                comp, var = what.split(".", 1)
                for i in range(1, n + 1):
                    self._var(self.system.components[comp].fmu_name, f"{var}[{i}]")
        if angle:
            comp, var = angle.split(".", 1)
            self._var(self.system.components[comp].fmu_name, var)
        self.system.poses.append(PoseSource(frame, position, angle, attitude))
        return self

    def connect_vector(self, a, a_base, b, b_base, n=3):
        for i in range(1, n + 1):
            self.connect(a, f"{a_base}[{i}]", b, f"{b_base}[{i}]")
        return self


def vec_params(prefix: str, values) -> dict:
    return {f"{prefix}[{i + 1}]": float(v) for i, v in enumerate(values)}


def catalog_from_slaves(slaves: dict) -> dict:
    """{fmu: {var: (causality, type)}} from slave classes (``packaging.fmus.load_slave_class``)."""
    return {name: {v.name: (v.causality, v.type) for v in cls.variables} for name, cls in slaves.items()}


def catalog_from_fmus(paths) -> dict:
    from fmpy import read_model_description
    out = {}
    for p in paths:
        md = read_model_description(str(p))
        out[md.modelName] = {v.name: (v.causality, v.type) for v in md.modelVariables}
    return out
