"""Recordings that never lie and a command line that refuses what would run wrongly: CRC-checked
loading, safe --out, the 1 ns time resolution, failures while closing, and exit statuses (2 for
a wrong command line, 1 for a failed run or file)."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from coulombfmu.cosim import load
from coulombfmu.cosim.master import run_system
from coulombfmu.cosim.results import RecordingError, recover
from coulombfmu.cosim.ssd import SspError

ROOT = Path(__file__).resolve().parents[1]
EXE = Path(sys.executable).parent / "coulombfmu"


@pytest.fixture(scope="module")
def ssp(fmu_paths):
    from coulombfmu.packaging.systems import build_systems
    return {p.stem: p for p in build_systems(ROOT, log=lambda *_: None)}


def cli(*args, env=None):
    return subprocess.run([str(EXE), *map(str, args)], capture_output=True, text=True, timeout=300, cwd=ROOT,
                          env=env)


@pytest.fixture(scope="module")
def recording(ssp, tmp_path_factory):
    out = tmp_path_factory.mktemp("rec") / "t.mcap"
    run_system(ssp["TwoCraftTether"], stop=600.0, out=out, progress=False)
    return out


def test_every_damaged_byte_is_refused_or_harmless(recording, tmp_path):
    """Single-byte flips anywhere in a finished file: load() either raises a RecordingError that points
    at `coulombfmu recover`, or (a flip in bytes no reader uses) returns exactly the original data."""
    good = load(recording)
    data = recording.read_bytes()
    rng = np.random.default_rng(0)
    silent_wrong = []
    for k, pos in enumerate(rng.choice(len(data), size=40, replace=False)):
        bad = tmp_path / f"flip{k}.mcap"
        b = bytearray(data)
        b[pos] ^= 0x5A
        bad.write_bytes(bytes(b))
        try:
            d = load(bad)
        except RecordingError as exc:
            assert "coulombfmu recover" in str(exc)
            continue
        if d.keys() != good.keys() or any(not np.array_equal(d[k], good[k]) for k in good):
            silent_wrong.append(int(pos))
    assert silent_wrong == []


def test_recover_says_how_much_it_kept_and_where_the_damage_starts(recording, tmp_path):
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(recording.read_bytes()[: len(recording.read_bytes()) * 2 // 3])
    with pytest.raises(RecordingError, match="coulombfmu recover"):
        load(cut)
    res = cli("recover", cut)
    assert res.returncode == 0 and "recovered" in res.stdout and "reading stopped at byte" in res.stdout
    report = {}
    d = recover(cut, report)
    assert report["samples"] == len(d["time"]) > 0 and report["damage_offset"] is not None
    assert np.array_equal(d["craft1.r[1]"], load(recording)["craft1.r[1]"][: len(d["time"])])


def test_recover_refuses_a_file_that_is_not_mcap():
    res = cli("recover", "/etc/passwd")
    assert res.returncode == 1 and "not an MCAP file" in res.stderr


def test_out_never_overwrites_the_system_or_a_foreign_file(ssp, tmp_path):
    system = tmp_path / "self.ssp"
    system.write_bytes(ssp["ChargingTransient"].read_bytes())
    res = cli("run", system, "--out", system)
    assert res.returncode == 2 and "is the system being run" in res.stderr
    assert system.read_bytes() == ssp["ChargingTransient"].read_bytes()
    notes = tmp_path / "notes.txt"
    notes.write_text("keep me")
    res = cli("run", ssp["ChargingTransient"], "--out", notes)
    assert res.returncode == 2 and "--force" in res.stderr and notes.read_text() == "keep me"
    assert cli("run", ssp["ChargingTransient"], "--out", notes, "--force").returncode == 0
    assert load(notes)["time"][-1] == pytest.approx(0.03)
    assert cli("run", ssp["ChargingTransient"], "--out", tmp_path).returncode == 2


@pytest.mark.parametrize("args, message", [
    (["--stop", "-5"], "stop = -5.0 s is invalid"), (["--stop", "inf"], "stop = inf s is invalid"),
    (["--stop", "nan"], "stop = nan s is invalid"), (["--step", "inf"], "step = inf s is invalid"),
    (["--step", "1e-10"], "at least 1e-09 s"), (["--stop", "0.0255", "--step", "0.001"], "use 0.025 or 0.026"),
    (["--interval", "0"], "interval = 0 is invalid"), (["--interval", "-3"], "interval = -3 is invalid"),
])
def test_bad_run_arguments_are_usage_errors(ssp, args, message, tmp_path):
    res = cli("run", ssp["ChargingTransient"], *args, "--out", tmp_path / "x.mcap")
    assert res.returncode == 2 and message in res.stderr and "Traceback" not in res.stderr, res.stderr
    assert not (tmp_path / "x.mcap").exists()


def test_missing_files_are_one_line_usage_errors(tmp_path):
    for args in (["info", tmp_path / "no.fmu"], ["recover", tmp_path / "no.mcap"], ["plot", tmp_path / "no.mcap"]):
        res = cli(*args)
        assert res.returncode == 2 and res.stderr.count("\n") == 1 and "Traceback" not in res.stderr, args


def test_plot_of_an_unknown_variable_names_it(recording):
    res = cli("plot", recording, "--vars", "nope.x")
    assert res.returncode == 2 and "no recorded variable(s) nope.x" in res.stderr


def test_failure_at_initialization_does_not_point_at_an_old_recording(ssp, tmp_path):
    old = tmp_path / "old.mcap"
    assert cli("run", ssp["ChargingTransient"], "--out", old).returncode == 0
    res = cli("run", ssp["ChargingTransient"], "--set", "chg.radius=0", "--out", old)
    assert res.returncode == 1 and "results up to the failure" not in res.stderr


def test_a_failing_recording_still_releases_the_fmus(ssp, tmp_path):
    """--out /dev/full: the run fails with a clear message, and the FMUs are terminated and their
    unpack folders removed (the run used to skip both)."""
    tmp = tmp_path / "unpack"
    tmp.mkdir()
    env = {**os.environ, "TMPDIR": str(tmp)}
    res = cli("run", ssp["ChargingTransient"], "--out", "/dev/full", "--force", env=env)
    assert res.returncode == 1 and "No space left on device" in res.stderr and "Traceback" not in res.stderr
    assert list(tmp.iterdir()) == []


def test_unpack_folder_with_characters_pythonfmu_cannot_take(ssp, tmp_path):
    """TMPDIR named café (or holding # or %): FMUs unpack elsewhere and run; nothing is left behind."""
    for name in ("café", "a#b", "50%"):
        tmp = tmp_path / name
        tmp.mkdir()
        res = cli("run", ssp["ChargingTransient"], "--stop", "0.003", env={**os.environ, "TMPDIR": str(tmp)})
        assert res.returncode == 0, (name, res.stderr)


CYCLES = """
import os, sys
from coulombfmu.cosim.fmu import LoadedFmu
for i in range(5):
    f = LoadedFmu(sys.argv[1], f"x{i}")
    f.initialize()
    f.close()
print(len(os.listdir(sys.argv[2])))
"""


def test_closed_instances_leave_no_unpack_folder(fmu_paths, tmp_path):
    """Five instantiate/close cycles leave at most the one folder whose library glibc keeps mapped,
    and nothing once the process exits (each run used to leave ~1.4 MB per instance in /tmp)."""
    tmp = tmp_path / "unpack"
    tmp.mkdir()
    res = subprocess.run([sys.executable, "-c", CYCLES, str(fmu_paths["PlasmaEnvironment"]), str(tmp)],
                         capture_output=True, text=True, timeout=120, env={**os.environ, "TMPDIR": str(tmp)})
    assert res.returncode == 0, res.stderr
    assert int(res.stdout.strip()) <= 1 and list(tmp.iterdir()) == []


def test_a_scalar_wired_into_a_vector_input_records(ssp, tmp_path):
    """env.lambda_D into coulomb.body[2].r[1] (legal: a Real into a Real) used to break the recorder's
    pose lookup with KeyError 'lambda_D[1]'."""
    import zipfile
    folder = tmp_path / "sys"
    with zipfile.ZipFile(ssp["TwoCraftTether"]) as z:
        z.extractall(folder)
    ssd = folder / "SystemStructure.ssd"
    s = ssd.read_text()
    s = s.replace('<ssd:Connection startElement="craft2" startConnector="r[1]" endElement="coulomb" '
                  'endConnector="body[2].r[1]"/>', '<ssd:Connection startElement="env" startConnector="lambda_D" '
                  'endElement="coulomb" endConnector="body[2].r[1]"/>')
    ssd.write_text(s)
    run_system(ssd, stop=30.0, out=tmp_path / "s.mcap", progress=False)
    d = load(tmp_path / "s.mcap")
    assert len(d["time"]) == 4


def test_analyze_equilibrium_json_and_table():
    """--json used to crash on the numpy integer family dimension; the table's combiner row aligns."""
    import json
    res = cli("analyze", "equilibrium", "--formation", "5", "--json")
    assert res.returncode == 0, res.stderr
    out = json.loads(res.stdout)
    assert isinstance(out["family_dimension"], int) and len(out["charges"]) == 5
    table = cli("analyze", "equilibrium", "--formation", "3x").stdout.splitlines()
    header = next(line for line in table if "charge [C]" in line)
    rows = [line for line in table if line.strip()[:1].isdigit()]
    assert len({len(r) for r in rows + [header]}) == 1          # every row as wide as the header


def test_the_recorder_s_encoding_is_protobuf_s():
    """The recorder writes its double-field messages directly (its hot path): protobuf must decode
    them to the values, fields past 15 (two-byte tags) and zeros included."""
    from coulombfmu.cosim.recorder import component_message, encode_doubles, field_tags, message_class
    names = [f"body[{i}].F[1]" for i in range(1, 41)]
    fds, full = component_message("coulomb", names)
    cls = message_class(fds.SerializeToString(), full)
    values = [12.5] + [(-1.0) ** i * 10.0 ** (i - 20) if i % 7 else 0.0 for i in range(40)]
    msg = cls.FromString(encode_doubles(field_tags(41), values))
    assert [getattr(msg, f.name) for f in cls.DESCRIPTOR.fields] == values
    from coulombfmu.cosim.recorder import DoublesEncoder
    assert DoublesEncoder(41).encode(values) == encode_doubles(field_tags(41), values)   # the strided writer
