"""Other floating-point kernels on this machine, to catch results that depend on the CPU.

Three things choose which machine code computes a float here, and each differs between the CPU a
commit was made on and a user's:

- **OpenBLAS** (numpy's and scipy's BLAS/LAPACK) picks its kernels by CPU; ``OPENBLAS_CORETYPE``
  forces one. ``Prescott`` (SSE3) runs on every x86-64 CPU, and its dot products, matrix products
  and factorizations round differently from the Haswell/Zen/SkylakeX kernels.
- **numpy's own SIMD loops** are dispatched by CPU feature; ``NPY_DISABLE_CPU_FEATURES`` turns the
  dispatched targets off, leaving the baseline build.
- **glibc's libm** (exp, log, pow, sin, ... of Python's ``math``, numpy and C code) selects FMA
  variants on CPUs that have FMA; ``GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA,...`` selects the
  others, whose last bits differ.

:func:`other_kernel_environment` is the environment that changes all three (x86-64 only: other
architectures have other kernels and none of these switches).
"""

from __future__ import annotations

import platform


def applies() -> str | None:
    """None where the switches exist, else why the guard does not apply on this machine."""
    machine = platform.machine().lower()
    if machine not in ("x86_64", "amd64"):
        return f"the kernel switches are x86-64 ones; this machine is {machine}"
    return None


def numpy_dispatched_features() -> list[str]:
    """numpy's dispatch targets that this CPU has (what NPY_DISABLE_CPU_FEATURES may turn off)."""
    from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__
    return [f for f in __cpu_dispatch__ if __cpu_features__.get(f)]


def other_kernel_environment() -> dict[str, str]:
    env = {"OPENBLAS_CORETYPE": "Prescott",
           "GLIBC_TUNABLES": "glibc.cpu.hwcaps=-AVX2,-FMA,-AVX512F"}
    features = numpy_dispatched_features()
    if features:
        env["NPY_DISABLE_CPU_FEATURES"] = " ".join(features)
    return env
