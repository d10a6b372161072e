"""The six systems as SSP 2.0 with the FMI 3.0 FMUs (build/ssp-fmi3/), run by the master.

- The files: every SystemStructure.ssd and .ssv valid against the SSP 2.0 schemas (modelica/ssp-standard v2.0,
  shipped in python/coulombfmu/data/ssp-2.0/); vectors connected as arrays where the specs connect every
  element in order.
- The same system: read back, the SSP 2.0 file gives the SSP 1.0 file's scalar connections and parameter
  values exactly (array parameters carry the FMU's start values for the elements the spec leaves alone).
- The same numbers: the master runs each system on the FMI 3.0 FMUs and gives the FMI 2.0 run's outputs bit for
  bit (the same C kernels, the same steps, the same exchange: any difference is a bug in the FMI 3.0 path) --
  Gauss-Seidel and Jacobi on the prepared calls, the general loop (extrapolating coupling), and the
  model-exchange algorithm on the FMUs' Model Exchange interface.
"""
from __future__ import annotations

from pathlib import Path

import pytest

from conftest import ROOT
from coulombfmu.cosim.master import run_system
from coulombfmu.cosim.ssd import SspError, open_system, read_ssd, validate_schema
from coulombfmu.packaging.systems import build_systems

SYSTEMS = ["ChargingTransient", "EGliderHover", "ElectrostaticDespin", "PeriodicInPlane", "ThreeCraftStatic",
           "TwoCraftTether"]
SSD2 = ROOT / "build" / "ssp-fmi3" / "ssd"
#: simulated time per system: enough steps to couple every component many times, little wall time
STOP = {"ChargingTransient": 2.0, "EGliderHover": 600.0, "ElectrostaticDespin": 600.0, "PeriodicInPlane": 3600.0,
        "ThreeCraftStatic": 600.0, "TwoCraftTether": 3600.0}


@pytest.fixture(scope="module")
def systems(fmu_paths) -> dict[str, tuple[Path, Path]]:
    """{name: (SSP 1.0 with the FMI 2.0 FMUs, SSP 2.0 with the FMI 3.0 FMUs)}."""
    build_systems(ROOT, log=lambda *_: None)
    pairs = {name: (ROOT / "build" / "ssp" / f"{name}.ssp", ROOT / "build" / "ssp-fmi3" / f"{name}.ssp")
             for name in SYSTEMS}
    missing = [n for n, (_, b) in pairs.items() if not b.exists()]
    if missing:
        pytest.skip(f"no SSP 2.0 build of {missing} (no FMI 3.0 FMUs: no C compiler?)")
    return pairs


@pytest.mark.parametrize("name", SYSTEMS)
def test_the_ssp2_files_are_valid_and_connect_vectors_as_arrays(systems, name):
    folder = SSD2 / name
    assert validate_schema(folder / "SystemStructure.ssd") == []
    for ssv in sorted((folder / "resources").glob("*.ssv")):
        assert validate_schema(ssv, "SystemStructureParameterValues.xsd") == [], ssv.name
    text = (folder / "SystemStructure.ssd").read_text()
    assert 'version="2.0"' in text and "<ssc:Dimension" in text and "<ssc:Float64/>" in text


def test_vectors_are_one_connection(systems):
    """TwoCraftTether: craft1's position r (3 elements) goes to the force model's body[1].r as one connection."""
    from lxml import etree
    root = etree.parse(str(SSD2 / "TwoCraftTether" / "SystemStructure.ssd")).getroot()
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription"}
    whole = [(c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
             for c in root.iterfind(".//ssd:Connection", ns) if c.get("startIndices") is None]
    assert ("craft1", "r", "coulomb", "body[1].r") in whole


@pytest.mark.parametrize("name", SYSTEMS)
def test_the_ssp2_system_is_the_ssp1_system(systems, name):
    a = read_ssd(ROOT / "ssp" / name / "SystemStructure.ssd")
    b = read_ssd(SSD2 / name / "SystemStructure.ssd")
    assert sorted(map(repr, a.connections)) == sorted(map(repr, b.connections))
    assert (a.start_time, a.stop_time, a.step_size, a.poses) == (b.start_time, b.stop_time, b.step_size, b.poses)
    for comp in a.components:
        given, read = a.components[comp].parameters, b.components[comp].parameters
        assert all(read[k] == v for k, v in given.items()), comp      # the spec's values, exactly
        assert set(a.components[comp].connectors) <= set(b.components[comp].connectors)


def _run(path: Path, name: str, tmp_path: Path, **kw):
    return run_system(path, stop=STOP[name], out=tmp_path / f"{path.parent.name}.mcap", progress=False, **kw)


@pytest.mark.parametrize("name", SYSTEMS)
def test_the_fmi3_run_is_the_fmi2_run_bit_for_bit(systems, name, tmp_path):
    ssp1, ssp2 = systems[name]
    a, b = _run(ssp1, name, tmp_path), _run(ssp2, name, tmp_path)
    assert a.steps == b.steps > 0
    assert a.final == b.final


@pytest.mark.parametrize("kw", [{"algorithm": "jacobi"}, {"coupling": "extrapolate"}])
def test_jacobi_and_the_general_loop_too(systems, tmp_path, kw):
    ssp1, ssp2 = systems["TwoCraftTether"]
    a, b = _run(ssp1, "TwoCraftTether", tmp_path, **kw), _run(ssp2, "TwoCraftTether", tmp_path, **kw)
    assert a.final == b.final


#: simulated time of the Model Exchange runs (the system's integrator, LSODA at rtol 1e-8, sampled each step)
ME_STOP = {"ChargingTransient": 0.2, "EGliderHover": 300.0, "ElectrostaticDespin": 300.0, "PeriodicInPlane": 3600.0,
           "ThreeCraftStatic": 300.0, "TwoCraftTether": 3600.0}


@pytest.mark.parametrize("name", SYSTEMS)
def test_the_model_exchange_run_is_the_fmi2_run_bit_for_bit(systems, name):
    """The model-exchange algorithm on the FMI 3.0 FMUs' Model Exchange interface (fmi3SetTime, ...,
    fmi3UpdateDiscreteStates): the FMI 2.0 FMUs' run bit for bit, events included."""
    ssp1, ssp2 = systems[name]
    a = run_system(ssp1, stop=ME_STOP[name], algorithm="model-exchange", progress=False)
    b = run_system(ssp2, stop=ME_STOP[name], algorithm="model-exchange", progress=False)
    assert a.steps == b.steps > 0
    assert a.final == b.final


def test_an_ssp2_connection_of_arrays_of_different_sizes_is_refused(systems, tmp_path):
    import shutil
    shutil.copytree(SSD2 / "TwoCraftTether", tmp_path / "sys")
    bad = tmp_path / "sys" / "SystemStructure.ssd"
    bad.write_text(bad.read_text().replace('endConnector="body[1].r"', 'endConnector="body[1].V"', 1))
    with pytest.raises(SspError, match="joins 3 elements to 1"):
        read_ssd(bad)
    assert open_system(systems["TwoCraftTether"][1]).name == "TwoCraftTether"
