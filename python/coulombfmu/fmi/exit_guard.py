"""Keep pythonfmu 0.7.0's native wrapper from corrupting the host's heap at exit.

The bug (pythonfmu 0.7.0, ``pythonfmu-export/src/pythonfmu/PySlaveInstance.cpp``):
the wrapper library keeps a file-static ``std::shared_ptr<PyState> pyState``
and an ``__attribute__((destructor))`` that runs ``pyState = nullptr``. When a
library copy is still loaded at process exit, glibc runs the C++ static
destructors (``__cxa_atexit``) *before* the ELF destructors (``_dl_fini``), so
the destructor assigns to an already-destroyed ``shared_ptr`` and decrements a
reference count inside freed memory. Valgrind shows it as "Invalid read of
size 4 in finalizePythonInterpreter"; depending on what malloc has put in that
chunk it is silent, a segfault, or ``corrupted double-linked list`` (SIGABRT)
after the host has already finished its work. A library copy stays loaded at
exit when the host never unloads it: after ``fmi2Fatal`` (FMI allows no
further call, so no ``fmi2FreeInstance``), when the host simply exits, and
(observed with FMPy on glibc) the first copy a process loads stays mapped even
after ``fmi2FreeInstance`` and ``dlclose``. CI saw it as a host killed by
SIGABRT after a correct ``fmi2Fatal`` report.

The fix, from inside the FMU so that every Python host gets it (FMPy, libcosimpy,
pytest, a user's script): each library copy that instantiates a slave registers
a Python ``atexit`` handler. Python runs those in ``Py_FinalizeEx``, before the
C exit handlers, while the static is still alive; the handler calls the
library's exported ``finalizePythonInterpreter`` (the same function its
destructor calls), which releases the ``PyState`` properly and leaves a null
pointer behind, so the late destructor does nothing. A copy that was already
unloaded is skipped (``RTLD_NOLOAD``): its destructor ran while its statics
were alive, which is safe. In a non-Python host pythonfmu finalizes Python
itself from inside that same release, and the handler then finds the pointer
already null (a no-op).
"""

from __future__ import annotations

import atexit
import ctypes
import os
import sys
from pathlib import Path

_registered: set[str] = set()


def _release_python_state(library: str) -> None:
    try:
        lib = ctypes.CDLL(library, mode=os.RTLD_NOLOAD)
    except OSError:
        return  # already unloaded: its destructor ran while its statics were alive
    release = getattr(lib, "finalizePythonInterpreter", None)
    if release is not None:
        release()


def guard_library(resources: str | None) -> None:
    """Register the exit handler once for the wrapper library beside ``resources``."""
    if not resources or not sys.platform.startswith("linux"):
        return  # the Windows wrapper releases the state from DllMain, where this bug does not arise
    binaries = Path(resources).parent / "binaries" / "linux64"
    for library in sorted(binaries.glob("*.so")):
        name = str(library)
        if name not in _registered:
            _registered.add(name)
            atexit.register(_release_python_state, name)
