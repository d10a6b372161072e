"""SSP files that would run wrongly are refused with the file, the element and the reason; what the
writer emits runs unchanged in other tools (OMSimulator's annotation) and stays SSP 1.0 valid."""

import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

from coulombfmu.cosim import load
from coulombfmu.cosim.master import run_system
from coulombfmu.cosim.ssd import NS, SspError, read_ssd, validate_schema

ROOT = Path(__file__).resolve().parents[1]
EXE = Path(sys.executable).parent / "coulombfmu"


@pytest.fixture(scope="module")
def ssp(fmu_paths):
    from coulombfmu.packaging.systems import build_systems
    return {p.stem: p for p in build_systems(ROOT, log=lambda *_: None)}


SSD, CHG = "SystemStructure.ssd", "resources/chg.ssv"


def unpacked(ssp_file: Path, tmp: Path, file: str, edit) -> Path:
    """The system unpacked into ``tmp``, with ``edit(text) -> text`` applied to one of its files."""
    folder = tmp / "sys"
    with zipfile.ZipFile(ssp_file) as z:
        z.extractall(folder)
    f = folder / file
    text = f.read_text()
    f.write_text(edit(text))
    assert f.read_text() != text, "the edit changed nothing"
    return folder / "SystemStructure.ssd"


def validate(path):
    return subprocess.run([str(EXE), "validate", str(path)], capture_output=True, text=True, timeout=300)


def test_two_connections_into_one_input_are_refused(ssp, tmp_path):
    dup = ('<ssd:Connection startElement="env" startConnector="lambda_D" endElement="chg" endConnector="lambda_D"/>')
    twice = dup.replace('startConnector="lambda_D"', 'startConnector="T_ph"')
    ssd = unpacked(ssp["ChargingTransient"], tmp_path, SSD, lambda s: s.replace(dup, dup + twice))
    with pytest.raises(SspError, match=r"input chg.lambda_D has two connections, from env.lambda_D and env.T_ph"):
        read_ssd(ssd)


@pytest.mark.parametrize("given, expected", [('<ssv:Real value="0.9"/>', "ssv:Real 0.9, but the FMU variable is Integer"),
                                             ('<ssv:Boolean value="true"/>', "ssv:Boolean True, but the FMU variable is Integer")])
def test_ssv_value_of_the_wrong_type_is_refused(ssp, tmp_path, given, expected):
    ssd = unpacked(ssp["ChargingTransient"], tmp_path,
                   CHG, lambda s: s.replace('<ssv:Integer value="2"/>', given))
    with pytest.raises(SspError, match=expected) as info:
        run_system(ssd, progress=False)
    assert "chg.ssv" in str(info.value) and "chg.mode" in str(info.value)
    assert validate(ssd).returncode == 1


def test_ssv_string_for_a_real_is_refused(ssp, tmp_path):
    ssd = unpacked(ssp["ChargingTransient"], tmp_path,
                   CHG, lambda s: s.replace('<ssv:Real value="0.5"/>', '<ssv:String value="0.5"/>'))
    with pytest.raises(SspError, match=r"chg.radius is given as ssv:String '0.5', but the FMU variable is Real"):
        run_system(ssd, progress=False)


def test_ssv_units_are_converted_or_refused(ssp, tmp_path):
    """0.5 m given as 0.0005 km runs exactly as 0.5 m; a unit that is not a prefix of the FMU's is refused."""
    km = unpacked(ssp["ChargingTransient"], tmp_path / "a", CHG, lambda s: s.replace(
        '<ssv:Real value="0.5"/>', '<ssv:Real value="0.0005" unit="km"/>'))
    a = run_system(km, progress=False).final["chg"]["C"]
    b = run_system(ssp["ChargingTransient"], progress=False).final["chg"]["C"]
    assert a == pytest.approx(b, rel=1e-15)
    ft = unpacked(ssp["ChargingTransient"], tmp_path / "b", CHG, lambda s: s.replace(
        '<ssv:Real value="0.5"/>', '<ssv:Real value="1.64" unit="ft"/>'))
    with pytest.raises(SspError, match=r"chg.radius has unit 'ft', but the FMU variable's unit is 'm'"):
        run_system(ft, progress=False)


def test_ssv_binding_to_an_output_is_refused(ssp, tmp_path):
    ssd = unpacked(ssp["ChargingTransient"], tmp_path, CHG, lambda s: s.replace(
        '<ssv:Parameter name="radius">', '<ssv:Parameter name="P_beam"><ssv:Real value="1.0"/></ssv:Parameter>'
        '<ssv:Parameter name="radius">'))
    with pytest.raises(SspError, match=r"chg.P_beam: P_beam is an output of PlasmaCharging"):
        run_system(ssd, progress=False)


def test_connection_into_a_fixed_parameter_is_refused(ssp, tmp_path):
    def edit(s):
        s = s.replace('<ssd:Connector name="T_ph" kind="input">', '<ssd:Connector name="radius" kind="input">'
                      '<ssc:Real/></ssd:Connector><ssd:Connector name="T_ph" kind="input">', 1)
        return s.replace('endElement="chg" endConnector="T_ph"', 'endElement="chg" endConnector="radius"')
    ssd = unpacked(ssp["ChargingTransient"], tmp_path, SSD, edit)
    with pytest.raises(SspError, match=r"connector chg.radius has kind 'input' but the FMU variable's causality is "
                                       r"'parameter' \(fixed"):
        run_system(ssd, progress=False)


@pytest.mark.parametrize("edit, message", [
    (lambda s: s.replace('baseStepSize="0.001"', 'baseStepSize="0"'), "baseStepSize = 0.0 s is invalid"),
    (lambda s: s.replace('baseStepSize="0.001"', 'baseStepSize="nan"'), "baseStepSize = 'nan' is invalid"),
    (lambda s: s.replace('baseStepSize="0.001"', 'baseStepSize="inf"'), "baseStepSize = 'inf' is invalid"),
    (lambda s: s.replace('stopTime="0.03"', 'stopTime="abc"'), "stopTime = 'abc' is not a number"),
    (lambda s: s.replace('startTime="0.0"', 'startTime="-1.0"'), "startTime = -1.0 s is invalid"),
])
def test_validate_checks_the_experiment(ssp, tmp_path, edit, message):
    ssd = unpacked(ssp["ChargingTransient"], tmp_path, SSD, edit)
    res = validate(ssd)
    assert res.returncode == 1 and message in res.stdout, res.stdout + res.stderr
    with pytest.raises(SspError, match=message.replace("(", r"\(").replace(")", r"\)")):
        run_system(ssd, progress=False)


def test_validate_finds_an_unknown_ssv_parameter(ssp, tmp_path):
    ssd = unpacked(ssp["ChargingTransient"], tmp_path, CHG, lambda s: s.replace(
        '<ssv:Parameter name="radius">', '<ssv:Parameter name="radiuss"><ssv:Real value="1.0"/></ssv:Parameter>'
        '<ssv:Parameter name="radius">'))
    res = validate(ssd)
    assert res.returncode == 1 and "chg.radiuss is not a variable of PlasmaCharging" in res.stdout


def test_every_system_carries_omsimulator_s_annotation_and_stays_valid(ssp):
    for name, path in ssp.items():
        ssd = ROOT / "ssp" / name / "SystemStructure.ssd"
        assert validate_schema(ssd) == []
        from lxml import etree
        root = etree.parse(str(ssd)).getroot()
        step = float(root.find("ssd:DefaultExperiment/ssd:Annotations/ssc:Annotation/osp:Algorithm/"
                               "osp:FixedStepAlgorithm", NS).get("baseStepSize"))
        oms = root.find("ssd:System/ssd:Annotations/ssc:Annotation[@type='org.openmodelica']/oms:Annotations/"
                        "oms:SimulationInformation/oms:FixedStepMaster", NS)
        assert oms is not None and float(oms.get("stepSize")) == step, name


def test_a_zip_bomb_is_refused_before_unpacking(ssp, tmp_path):
    bomb = tmp_path / "bomb.ssp"
    with zipfile.ZipFile(ssp["ChargingTransient"]) as zin, zipfile.ZipFile(bomb, "w", zipfile.ZIP_DEFLATED) as z:
        for item in zin.infolist():
            z.writestr(item, zin.read(item.filename))
        with z.open("resources/zeros.bin", "w") as f:       # 64 MiB of zeros: ~64 kB compressed
            block = bytes(1 << 20)
            for _ in range(64):
                f.write(block)
    with pytest.raises(SspError, match=r"zeros.bin' unpacks to 67108864 bytes .* compression ratio over 200"):
        run_system(bomb, progress=False)
    assert not list((tmp_path).glob("**/zeros.bin"))
