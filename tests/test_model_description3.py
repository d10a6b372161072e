"""Groundwork for issue 31 (FMI 3.0): the FMI 3.0 modelDescription.xml of every native FMU from the same variable
table, vectors and matrices as arrays, valid against FMI 3.0's schema (FMPy's copy)."""
from pathlib import Path

import pytest
from fmpy import read_model_description

from coulombfmu.packaging.fmus import discover, load_slave_class
from coulombfmu.packaging.model_description3 import array_variables, model_description3_xml
from coulombfmu.packaging.native import model_exchange, native_variables

ROOT = Path(__file__).resolve().parents[1]
FOLDERS = {f.name: f for f in discover(ROOT)}


@pytest.mark.parametrize("name", sorted(FOLDERS))
def test_every_fmu_s_fmi3_description_is_valid_and_keeps_every_value(name, tmp_path):
    cls = load_slave_class(FOLDERS[name])
    variables = native_variables(cls)
    xml = model_description3_xml(name, cls.summary, variables, cls.experiment, "0", "coulombfmu", model_exchange(cls),
                                 cls.direct_feedthrough)
    (tmp_path / "modelDescription.xml").write_bytes(xml)
    md = read_model_description(str(tmp_path / "modelDescription.xml"), validate=True)
    arrays = array_variables(variables)
    # every element of the table is in exactly one FMI 3 variable, at its own value reference
    covered = sorted(a.value_reference + i for a in arrays for i in range(len(a.elements)))
    assert covered == list(range(len(variables)))
    assert len(md.modelVariables) == len(arrays) + 1             # and the independent variable time
