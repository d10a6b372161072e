"""The native FMUs and kernels under AddressSanitizer and UndefinedBehaviorSanitizer: zero reports.

Every native FMU is built again with ``-fsanitize=address,undefined -fno-sanitize-recover=undefined``
(any undefined behaviour aborts the process) and then
- the hostile-input, FMI-contract and kernel-twin tests run on them in a Python process with the ASan
  runtime preloaded (leak detection off there: the interpreter itself keeps memory until exit), and
- the C host (tests/native_host/fmi2_host.c, built with the sanitizers too) runs each FMU through many
  instantiate/free cycles, reading every kind of data file, and a refused parameter, with LeakSanitizer
  on: an FMU that leaks one byte per cycle fails here.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from coulombfmu.packaging import native
from coulombfmu.packaging.fmus import discover, load_slave_class

from test_native_host import CASES, CYCLE_CASES, ME_CASES, compile_host, host_environment, run_host

ROOT = Path(__file__).resolve().parents[1]
SANITIZE = ["-fsanitize=address,undefined", "-fno-sanitize-recover=undefined", "-fno-omit-frame-pointer", "-g"]
REPORTS = ("ERROR: AddressSanitizer", "ERROR: LeakSanitizer", "runtime error:", "SUMMARY: ")


def _runtime(name: str) -> str | None:
    try:
        cc = native.compiler()
    except native.CompilerMissing:
        return None
    res = subprocess.run([*cc, f"-print-file-name={name}"], capture_output=True, text=True)
    path = res.stdout.strip()
    return path if res.returncode == 0 and os.path.isabs(path) and Path(path).exists() else None


LIBASAN = _runtime("libasan.so")
pytestmark = [pytest.mark.skipif(LIBASAN is None, reason="the C compiler has no AddressSanitizer runtime"),
              pytest.mark.skipif(os.environ.get("COULOMBFMU_SANITIZED") == "1", reason="already sanitized")]


def build_native_fmus_with(out: Path, cflags: list[str], standard: int = 2) -> Path:
    """Every native FMU built again into `out` with extra C flags (-Werror and the sanitizer's), as FMI 2.0 or
    (standard 3) FMI 3.0 FMUs; also tests/test_threads.py's ThreadSanitizer builds."""
    saved = os.environ.get("COULOMBFMU_CFLAGS")
    os.environ["COULOMBFMU_CFLAGS"] = " ".join(["-Werror", *cflags])
    try:
        for src in discover(ROOT):
            if native.has_native_model(src.path.parent):
                native.build_native_fmu(ROOT, src.path.parent, load_slave_class(src), out, log=lambda *_: None,
                                        standard=standard)
    finally:
        if saved is None:
            os.environ.pop("COULOMBFMU_CFLAGS")
        else:
            os.environ["COULOMBFMU_CFLAGS"] = saved
    return out


@pytest.fixture(scope="module")
def sanitized_fmus(tmp_path_factory) -> Path:
    return build_native_fmus_with(tmp_path_factory.mktemp("sanitized"), SANITIZE)


@pytest.fixture(scope="module")
def sanitized_fmus3(tmp_path_factory) -> Path:
    return build_native_fmus_with(tmp_path_factory.mktemp("sanitized3"), SANITIZE, standard=3)


def assert_clean(res: subprocess.CompletedProcess) -> None:
    text = res.stdout + res.stderr
    found = [r for r in REPORTS if r in text]
    assert res.returncode == 0 and not found, f"{found}\n{text[-6000:]}"


def test_the_fmi_and_kernel_tests_pass_on_sanitized_builds(sanitized_fmus, sanitized_fmus3):
    env = dict(os.environ, COULOMBFMU_TEST_FMUS=str(sanitized_fmus), COULOMBFMU_TEST_FMUS3=str(sanitized_fmus3),
               COULOMBFMU_SANITIZED="1", COULOMBFMU_FLAVORS="native",
               COULOMBFMU_KERNEL_CFLAGS=" ".join(SANITIZE), LD_PRELOAD=LIBASAN,
               ASAN_OPTIONS="detect_leaks=0:abort_on_error=0:halt_on_error=1",
               UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1")
    modules = ["test_native_fmus.py", "test_fmu_errors.py", "test_fmi_contract.py", "test_native_kernels.py",
               "test_electrostatic_force_fmu.py", "test_airless_body_fmu.py", "test_field_force_fmu.py",
               "test_orbital_propagator_fmu.py", "test_plasma_fmus.py", "test_attitude_fmu.py",
               "test_charge_controller_fmu.py", "test_eglider_controller_fmu.py", "test_model_exchange.py",
               "test_fmi3_fmus.py"]
    res = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-x",
                          *[str(ROOT / "tests" / m) for m in modules]],
                         capture_output=True, text=True, env=env, cwd=ROOT, timeout=3000)
    assert_clean(res)
    assert " passed" in res.stdout


@pytest.fixture(scope="module")
def sanitized_host(tmp_path_factory) -> Path:
    return compile_host(tmp_path_factory.mktemp("host") / "fmi2_host", SANITIZE)


LEAK_CHECK = {"ASAN_OPTIONS": "detect_leaks=1:halt_on_error=1", "UBSAN_OPTIONS": "halt_on_error=1:print_stacktrace=1"}


@pytest.mark.parametrize("name", sorted(CASES))
def test_instantiate_free_cycles_leak_nothing(sanitized_fmus, sanitized_host, name, tmp_path):
    values, h = CYCLE_CASES.get(name, CASES[name][:2])
    res, statuses, _ = run_host(sanitized_host, sanitized_fmus / f"{name}.fmu", values, h, 2, [], tmp_path,
                                cycles=300, env=LEAK_CHECK)
    assert_clean(res)
    assert all(code == "0" for _, code in statuses), statuses


@pytest.mark.parametrize("name", sorted(ME_CASES))
def test_a_model_exchange_run_with_its_events_is_clean_and_leaks_nothing(sanitized_fmus, sanitized_host, name,
                                                                        tmp_path):
    """The C host integrating each FMU's Model Exchange interface (every ME function, the event iteration, the
    time and state events of tests/test_native_host.py ME_CASES), LeakSanitizer on."""
    import c_host
    values, h, steps, _ = ME_CASES[name]
    run, _ = c_host.run_host(sanitized_host, sanitized_fmus / f"{name}.fmu", values, h, steps, [], tmp_path,
                             env=host_environment(False, LEAK_CHECK), model_exchange=True)
    assert_clean(subprocess.CompletedProcess([], run.returncode, run.stdout, run.stderr))
    assert run.finished and all(code in ("0", "1") for _, code in run.statuses), run.explain()


def test_a_refused_parameter_leaks_nothing(sanitized_fmus, sanitized_host, tmp_path):
    for name, values in [("PlasmaCharging", {"radius": 0.0}), ("ElectrostaticForce", {"model": 2, "n_bodies": 9}),
                         ("AirlessBody", {"gravity_model": 2, "gravity_degree": 60}),
                         ("OrbitalPropagator", {"model": 7})]:
        res, statuses, _ = run_host(sanitized_host, sanitized_fmus / f"{name}.fmu", values, 1.0, 1, [], tmp_path,
                                    env=LEAK_CHECK)
        assert_clean(res)
        assert statuses[-1][1] == "3" and "freed" in res.stdout, (name, statuses)


@pytest.fixture(scope="module")
def sanitized_system_fmu(tmp_path_factory, fmu_paths) -> Path:
    """TwoCraftTether's system FMU (fmus/native/system/container.c and nine glues in one library) with the
    sanitizers."""
    from coulombfmu.packaging.system_fmu import export_system_fmu
    from coulombfmu.packaging.systems import build_systems
    ssp = {p.stem: p for p in build_systems(ROOT, log=lambda *_: None)}["TwoCraftTether"]
    saved = os.environ.get("COULOMBFMU_CFLAGS")
    os.environ["COULOMBFMU_CFLAGS"] = " ".join(["-Werror", *SANITIZE])
    try:
        return export_system_fmu(ssp, tmp_path_factory.mktemp("system") / "TwoCraftTether.fmu", log=lambda *_: None)
    finally:
        if saved is None:
            os.environ.pop("COULOMBFMU_CFLAGS")
        else:
            os.environ["COULOMBFMU_CFLAGS"] = saved


def test_the_system_fmu_s_cycles_state_round_trips_and_refusals_are_clean(sanitized_system_fmu, sanitized_host,
                                                                           tmp_path):
    """Instantiate/free cycles with 30 steps and an FMU state round trip of every component each, and a
    component's refused parameter: no sanitizer report, no leak."""
    import c_host
    from test_native_host import host_environment
    run, _ = c_host.run_host(sanitized_host, sanitized_system_fmu, {}, 10.0, 30, ["craft1.r[1]"], tmp_path / "a",
                             cycles=20, state_at=15, env=host_environment(False, LEAK_CHECK))
    assert run.finished, run.explain()
    assert not [r for r in REPORTS if r in run.stdout + run.stderr], run.explain()
    assert all(code == "0" for _, code in run.statuses), run.statuses
    assert run.again == run.reals, "the state round trip reproduces the run"
    run, _ = c_host.run_host(sanitized_host, sanitized_system_fmu, {"craft1.mass": -1.0}, 10.0, 1, [], tmp_path / "b",
                             env=host_environment(False, LEAK_CHECK))
    assert run.returncode == 0 and not [r for r in REPORTS if r in run.stdout + run.stderr], run.explain()
    assert run.statuses[-1][1] == "3" and "freed" in run.stdout, run.statuses
