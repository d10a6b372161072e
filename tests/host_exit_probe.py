"""Subprocess probe for tests/test_host_exit.py (run as a script, prints JSON).

Loads one FMU through FMPy, drives it into fmi2Fatal (bad parameter) as a
careless host would, and reads pythonfmu's file-static ``shared_ptr<PyState>``
(symbol ``(anonymous namespace)::pyState`` in the wrapper library) before and
after Python's exit handlers run. The static must be empty once they ran, so
that the library's late ELF destructor (which runs after the C++ static
destructors at process exit) has nothing to release. See
coulombfmu.fmi.exit_guard for the bug.
"""

import atexit
import ctypes
import json
import sys
from pathlib import Path

from elftools.elf.elffile import ELFFile

from coulombfmu.cosim.fmu import LoadedFmu

PYSTATE_SYMBOL = "_ZN12_GLOBAL__N_17pyStateE"


def py_state(fmu: LoadedFmu) -> list[int]:
    """The two pointers (object, control block) of the static, 0 when empty."""
    library = Path(fmu._dir) / "binaries" / "linux64" / f"{fmu.md.coSimulation.modelIdentifier}.so"
    with open(library, "rb") as f:
        symtab = ELFFile(f).get_section_by_name(".symtab")
        value = lambda name: symtab.get_symbol_by_name(name)[0]["st_value"]
        load_bias = ctypes.cast(fmu.slave.dll.fmi2Instantiate, ctypes.c_void_p).value - value("fmi2Instantiate")
        address = load_bias + value(PYSTATE_SYMBOL)
    return [p or 0 for p in (ctypes.c_void_p * 2).from_address(address)]


fmu = LoadedFmu(Path(sys.argv[1]), "probe")
try:
    fmu.initialize({sys.argv[2]: float(sys.argv[3])})
except Exception:
    pass
before = py_state(fmu)
atexit._run_exitfuncs()   # what Py_FinalizeEx does first, before the C exit handlers
after = py_state(fmu)
print(json.dumps({"fatal": fmu.fatal, "before": before, "after": after}))
