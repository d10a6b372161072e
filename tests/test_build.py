"""The build pipeline: valid, enriched, stable, documented and isolated FMUs."""

import re
import shutil
import subprocess
import sys
import textwrap
import zipfile
from pathlib import Path

import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu
from lxml import etree

from coulombfmu.fmi import Variable
from coulombfmu.packaging.fmus import PACKAGE_DIR, build_fmu, discover, fingerprint
from coulombfmu.packaging.docs_update import update_docs
from coulombfmu.packaging.model_description import interface_guid
from coulombfmu.packaging.native import native_variables
from coulombfmu.fmi.units import UNITS

from conftest import FLAVORS, is_native

ROOT = Path(__file__).resolve().parents[1]
FMU_NAMES = [s.name for s in discover(ROOT)]


#: the README's FMU catalogue: what `coulombfmu build` must produce
CATALOGUE = {"AirlessBody", "Attitude", "ChargeController", "EGliderController", "ElectrostaticForce", "FieldForce", "OrbitalPropagator",
             "PlasmaCharging", "PlasmaEnvironment"}


def test_every_fmu_of_the_catalogue_is_built_and_listed(fmu_paths, python_fmu_paths):
    assert set(fmu_paths) == CATALOGUE
    assert all((ROOT / "build" / "fmus" / f"{n}.fmu").is_file() for n in CATALOGUE)
    assert all(python_fmu_paths[n].is_file() for n in CATALOGUE)
    readme = (ROOT / "README.md").read_text()
    assert all(f"[{n}](fmus/{n}/README.md)" in readme for n in CATALOGUE)


def flavor_path(fmu_paths, python_fmu_paths, name, flavor):
    path = (fmu_paths if flavor == "native" else python_fmu_paths)[name]
    if flavor == "native" and not is_native(path):
        pytest.skip(f"{name} has no native model yet")
    return path


@pytest.mark.parametrize("flavor", FLAVORS)
@pytest.mark.parametrize("name", FMU_NAMES)
def test_fmu_passes_fmpy_validation(fmu_paths, python_fmu_paths, name, flavor):
    assert validate_fmu(str(flavor_path(fmu_paths, python_fmu_paths, name, flavor))) == []


@pytest.mark.parametrize("flavor", FLAVORS)
@pytest.mark.parametrize("name", FMU_NAMES)
def test_model_description_is_enriched(fmu_paths, python_fmu_paths, name, flavor):
    with zipfile.ZipFile(flavor_path(fmu_paths, python_fmu_paths, name, flavor)) as z:
        root = etree.fromstring(z.read("modelDescription.xml"))
        files = set(z.namelist())
    assert root.get("variableNamingConvention") == "structured"
    assert root.find("CoSimulation").get("needsExecutionTool") == "false"
    assert root.find("DefaultExperiment").get("stepSize")
    defined = {u.get("name") for u in root.iter("Unit")}
    for sv in root.iter("ScalarVariable"):
        assert sv.get("description"), sv.get("name")
        real = sv.find("Real")
        if real is not None:
            assert real.get("unit") in defined and real.get("unit") in UNITS
        # FMI 2.0.4 §2.2.9, variableNamingConvention="structured": a name, or der(name) for a state derivative
        structured = r"[A-Za-z_]\w*(\[\d+(,\d+)*\])?(\.[A-Za-z_]\w*(\[\d+(,\d+)*\])?)*"
        assert re.fullmatch(rf"{structured}|der\({structured}\)", sv.get("name"))
    for sv in root.iter("ScalarVariable"):
        if sv.get("causality") == "parameter" and sv.find("Real") is not None:
            r = sv.find("Real")
            assert r.get("start") is not None
    n_out = sum(1 for sv in root.iter("ScalarVariable") if sv.get("causality") == "output")
    assert len(root.find("ModelStructure/Outputs")) == n_out
    # FMI 2.0.4 §2.2.8: the initial unknowns are the calculated outputs, the states that are no output (the
    # native locals a model integrates: OrbitalPropagator's X, EGliderController's integral) and the state
    # derivatives
    variables = list(root.iter("ScalarVariable"))
    derivative_of = [int(sv.find("Real").get("derivative")) for sv in variables
                     if sv.find("Real") is not None and sv.find("Real").get("derivative")]
    n_derivatives = len(derivative_of)
    local_states = sum(1 for i in derivative_of if variables[i - 1].get("causality") == "local")
    assert len(root.find("ModelStructure/InitialUnknowns")) == n_out + local_states + n_derivatives
    assert len(root.find("ModelStructure/Derivatives") if n_derivatives else []) == n_derivatives
    # the base units are SI exponents: a newton is kg m s^-2
    newton = [u for u in root.iter("Unit") if u.get("name") == "N"]
    if newton:
        b = newton[0].find("BaseUnit")
        assert (b.get("kg"), b.get("m"), b.get("s")) == ("1", "1", "-2")
    assert "documentation/README.md" in files
    if flavor == "native":
        # the source-code FMU: every listed file in sources/, the binary, the state capabilities
        listed = [f.get("name") for f in root.iter("File")]
        assert listed and all(f"sources/{f}" in files for f in listed) and "model.c" in listed
        assert f"binaries/linux64/{name}.so" in files
        cs = root.find("CoSimulation")
        assert cs.get("canGetAndSetFMUstate") == "true" and cs.get("canSerializeFMUstate") == "true"
        return
    # pythonfmu: isolation layout, build-unique slave module and package, host requirements
    with zipfile.ZipFile(python_fmu_paths[name]) as z:
        slave_module = z.read("resources/slavemodule.txt").decode()
    assert re.fullmatch(rf"{name}_[0-9a-f]{{10}}", slave_module)
    assert f"resources/{slave_module}.py" in files and f"resources/{slave_module}_slave.py" in files
    assert any(f.startswith(f"resources/coulombfmu_{slave_module[-10:]}/physics/") for f in files)
    assert "resources/requirements.txt" in files and "documentation/README.md" in files


def test_guid_changes_only_with_the_interface():
    a = [Variable("x", "parameter", unit="m", start=1.0, description="one")]
    same = [Variable("x", "parameter", unit="m", start=2.0, description="another text", max=5.0)]
    renamed = [Variable("y", "parameter", unit="m", start=1.0)]
    other_unit = [Variable("x", "parameter", unit="s", start=1.0)]
    g = interface_guid("M", a)
    assert g == interface_guid("M", same)
    assert g != interface_guid("M", renamed) and g != interface_guid("M", other_unit)


@pytest.mark.parametrize("name", FMU_NAMES)
def test_built_guid_is_reproducible(fmu_paths, python_fmu_paths, name):
    # the interface's GUID, one per flavor (hosts such as libcosim cache unpacked FMUs by GUID)
    from coulombfmu.packaging.fmus import load_slave_class
    src = next(s for s in discover(ROOT) if s.name == name)
    cls = load_slave_class(src)
    assert read_model_description(str(python_fmu_paths[name])).guid == interface_guid(name, cls.variables)
    if is_native(fmu_paths[name]):
        assert read_model_description(str(fmu_paths[name])).guid == interface_guid(name, native_variables(cls), "native")


def test_readmes_are_generated_from_the_variable_tables():
    stale = update_docs(ROOT, check=True)
    assert stale == [], f"stale generated README blocks in {stale}: run ./run docs"


def test_package_imports_are_relative():
    # The build bundles the package under a build-unique name; an absolute
    # `coulombfmu` import inside it would escape to the host's version.
    offenders = []
    for f in PACKAGE_DIR.rglob("*.py"):
        for i, line in enumerate(f.read_text().splitlines(), 1):
            if re.match(r"\s*(from|import)\s+coulombfmu\b", line):
                offenders.append(f"{f.relative_to(PACKAGE_DIR)}:{i}")
    assert offenders == []


def test_build_is_incremental(fmu_paths, tmp_path):
    src = next(s for s in discover(ROOT) if s.name == "Attitude")
    messages = []
    out = build_fmu(src, tmp_path, log=messages.append)
    mtime = out.stat().st_mtime_ns
    build_fmu(src, tmp_path, log=messages.append)
    assert out.stat().st_mtime_ns == mtime and "up to date" in messages[-1]


HOST_WITH_OTHER_VERSION = textwrap.dedent("""
    import json, math, sys
    sys.path.insert(0, sys.argv[1])            # a different coulombfmu, first on the path
    import coulombfmu, coulombfmu.physics.cw   # ... and already imported by the host
    assert coulombfmu.__version__ == "0.0-other"
    from fmpy import read_model_description, extract
    from fmpy.fmi2 import FMU2Slave
    md = read_model_description(sys.argv[2])
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(sys.argv[2]), modelIdentifier="OrbitalPropagator",
                    instanceName="iso")
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setReal([vr["r0[1]"]], [10.0])
    fmu.exitInitializationMode()
    fmu.doStep(0.0, 1000.0)
    print(json.dumps(fmu.getReal([vr["r[1]"]])))
""")


def test_fmu_runs_its_own_physics_when_host_has_another_coulombfmu(python_fmu_paths, tmp_path):
    other = tmp_path / "other" / "coulombfmu"
    (other / "physics").mkdir(parents=True)
    (other / "__init__.py").write_text('__version__ = "0.0-other"\n')
    (other / "physics" / "__init__.py").write_text("")
    (other / "physics" / "cw.py").write_text("def propagate(*a, **k):\n    raise RuntimeError('host version')\n")
    (other / "fmi").mkdir()
    (other / "fmi" / "__init__.py").write_text("raise ImportError('host version of coulombfmu.fmi')\n")
    script = tmp_path / "host.py"
    script.write_text(HOST_WITH_OTHER_VERSION)
    res = subprocess.run([sys.executable, str(script), str(tmp_path / "other"), str(python_fmu_paths["OrbitalPropagator"])],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    import json, math
    from coulombfmu.physics import cw
    from coulombfmu.constants import MU_EARTH, R_GEO
    n = math.sqrt(MU_EARTH / R_GEO**3)
    expected = cw.propagate([10.0, 0, 0, 0, 0, 0], n, 1000.0)[0]
    assert abs(json.loads(res.stdout.strip().splitlines()[-1])[0] - expected) < 1e-12


def test_fmus_built_from_different_versions_work_side_by_side(tmp_path, load_python):
    # A second build from a modified package (its CW adds 1 m radial per step)
    # loaded in the same process as the regular build: each runs its own physics.
    variant_pkg = tmp_path / "pkg" / "coulombfmu"
    shutil.copytree(PACKAGE_DIR, variant_pkg, ignore=shutil.ignore_patterns("__pycache__"))
    cw_file = variant_pkg / "physics" / "cw.py"
    cw_file.write_text(cw_file.read_text() + textwrap.dedent("""
        _exact_propagate = propagate
        def propagate(X0, n, t, accel_H=None):
            return _exact_propagate(X0, n, t, accel_H) + np.array([1.0, 0, 0, 0, 0, 0])
    """))
    src = next(s for s in discover(ROOT) if s.name == "OrbitalPropagator")
    assert fingerprint(src, variant_pkg) != fingerprint(src)
    variant = build_fmu(src, tmp_path / "fmus", package_dir=variant_pkg, log=lambda *_: None)
    from coulombfmu.cosim.fmu import LoadedFmu
    a = load_python("OrbitalPropagator", "regular")
    b = LoadedFmu(variant, "variant")
    try:
        for f in (a, b):
            f.initialize({"r0[1]": 10.0})
        for k in range(5):
            a.step(k * 100.0, 100.0)
            b.step(k * 100.0, 100.0)
        ra, rb = a.get(["r[1]"])[0], b.get(["r[1]"])[0]
    finally:
        b.close()
    import math
    from coulombfmu.constants import MU_EARTH, R_GEO
    from coulombfmu.physics import cw
    exact = cw.propagate([10.0, 0, 0, 0, 0, 0], math.sqrt(MU_EARTH / R_GEO**3), 500.0)[0]
    assert abs(ra - exact) < 1e-12
    assert 4.9 < rb - exact < 5.1  # five steps of the variant's +1 m


def test_instantiate_and_free_leave_no_slave_class_behind(python_fmu_paths):
    """pythonfmu 0.7.0 re-executes the entry module at every fmi2Instantiate and never releases the
    classes that execution defines (13 kB per cycle before the entry module became an import); its
    over-release of the module namespace must not break the second instantiation either."""
    import gc

    from coulombfmu.cosim.fmu import LoadedFmu

    cycles = 12
    for i in range(cycles):
        fmu = LoadedFmu(python_fmu_paths["PlasmaEnvironment"], f"cycle{i}")
        fmu.initialize()
        fmu.step(0.0, 1.0)
        fmu.close()
    gc.collect()
    made = [o for o in gc.get_objects() if isinstance(o, type) and o.__name__ == "PlasmaEnvironment"
            and o.__module__.startswith("PlasmaEnvironment_")]
    assert len(made) == 1, f"{len(made)} slave classes alive after {cycles} instantiate/free cycles"
