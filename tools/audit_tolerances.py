"""How close does each numeric assertion of the test suite come to its limit?

Runs pytest (any arguments after ``--`` go to it) with a plugin that records, for every assertion
site in ``tests/``, the largest *use* of its limit seen in the run:

- ``assert a < b`` / ``<=`` (also inside ``and``): ``a / b`` for positive numbers;
  ``assert a > b`` / ``>=``: ``b / a`` (for a lower bound, such as a convergence order, that is
  not a tolerance: read those by hand);
- ``pytest.approx``: ``|actual - expected| / tolerance`` of the worst element;
- ``np.isclose`` / ``np.allclose`` / ``np.testing.assert_allclose``:
  ``max |a - b| / (atol + rtol |b|)``.

Each site is kept per test (a helper's assertion is reached from several), with the largest use.

A use of 1 is at the limit; the project's rule is a limit that is derived or at least 10x above what
is measured, i.e. a use below 0.1 unless the comment beside the assertion derives it. The report
lists the sites above ``--threshold`` (default 0.1), with the test, file and line, and writes every
site to ``--json``. Run it once as is and once under other floating-point kernels
(``OPENBLAS_CORETYPE=Prescott``, ``NPY_DISABLE_CPU_FEATURES``, ``GLIBC_TUNABLES``: the
``--other-kernels`` flag sets what ``tests/kernel_guard.py`` sets) and compare.

    .venv/bin/python tools/audit_tolerances.py [--threshold 0.1] [--json out/audit.json] [--other-kernels] -- tests/ -q
"""

from __future__ import annotations

import argparse
import ast
import json
import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RECORD_ENV = "COULOMBFMU_AUDIT_RECORD"


# -- the plugin (imported by pytest in the child process) --------------------------------------------

def _site() -> tuple[str, int, str]:
    """(file, line, function) of the innermost frame in tests/ that called the comparison."""
    f = sys._getframe(2)
    tests = str(ROOT / "tests")
    while f is not None:
        if f.f_code.co_filename.startswith(tests):
            return os.path.relpath(f.f_code.co_filename, ROOT), f.f_lineno, f.f_code.co_name
        f = f.f_back
    return "?", 0, "?"


_uses: dict[tuple, dict] = {}


def _record(kind: str, use: float, site=None) -> None:
    if not math.isfinite(use):
        return
    file, line, func = site or _site()
    test = os.environ.get("PYTEST_CURRENT_TEST", "?").rsplit(" ", 1)[0]
    key = (file, line, test)
    entry = _uses.setdefault(key, {"file": file, "line": line, "test": test, "kind": kind, "use": 0.0})
    entry["use"] = max(entry["use"], float(use))


def _as_float(x):
    try:
        import numpy as np
        if isinstance(x, np.ndarray):
            return float(x) if x.size == 1 else None
        return float(x)
    except (TypeError, ValueError):
        return None


def _audit_compare(left, right, op: str, file: str, line: int):
    result = {"<": lambda: left < right, "<=": lambda: left <= right,
              ">": lambda: left > right, ">=": lambda: left >= right}[op]()
    a, b = _as_float(left), _as_float(right)
    if a is not None and b is not None and a >= 0 and b > 0:
        _record("upper bound" if op in ("<", "<=") else "lower bound",
                a / b if op in ("<", "<=") else (b / a if a > 0 else math.inf), (file, line, "?"))
    return result


class _Rewriter(ast.NodeTransformer):
    """``assert a < b`` (single comparison, also as a term of ``and``) -> ``assert _audit_compare(a, b, '<', ...)``."""

    OPS = {ast.Lt: "<", ast.LtE: "<=", ast.Gt: ">", ast.GtE: ">="}

    def __init__(self, file: str):
        self.file = file

    def _wrap(self, node):
        if isinstance(node, ast.Compare) and len(node.ops) == 1 and type(node.ops[0]) in self.OPS:
            call = ast.Call(func=ast.Attribute(value=ast.Name("__audit__", ast.Load()), attr="_audit_compare",
                                               ctx=ast.Load()),
                            args=[node.left, node.comparators[0], ast.Constant(self.OPS[type(node.ops[0])]),
                                  ast.Constant(self.file), ast.Constant(node.lineno)], keywords=[])
            return ast.copy_location(call, node)
        if isinstance(node, ast.BoolOp) and isinstance(node.op, ast.And):
            node.values = [self._wrap(v) for v in node.values]
        return node

    def visit_Assert(self, node):
        node.test = self._wrap(node.test)
        return node


def _install() -> None:
    """Patch pytest's assertion rewriter, approx and numpy's closeness checks (child process only)."""
    import _pytest.assertion.rewrite as rw
    try:
        import _pytest.approx as api
    except ImportError:       # pytest < 9
        import _pytest.python_api as api
    import numpy as np

    original_rewrite = rw.rewrite_asserts

    def rewrite_asserts(mod, source, module_path=None, config=None):
        if module_path is not None and str(module_path).startswith(str(ROOT / "tests")):
            file = os.path.relpath(str(module_path), ROOT)
            _Rewriter(file).visit(mod)
            at = 0   # after the docstring and the __future__ imports
            while at < len(mod.body) and (
                    (isinstance(mod.body[at], ast.Expr) and isinstance(mod.body[at].value, ast.Constant))
                    or (isinstance(mod.body[at], ast.ImportFrom) and mod.body[at].module == "__future__")):
                at += 1
            mod.body.insert(at, ast.Import(names=[ast.alias(name="audit_tolerances", asname="__audit__")]))
            ast.fix_missing_locations(mod)
        return original_rewrite(mod, source, module_path, config)

    rw.rewrite_asserts = rewrite_asserts

    original_eq = api.ApproxScalar.__eq__

    def approx_eq(self, actual):
        result = original_eq(self, actual)
        try:
            tol = self.tolerance
            diff = abs(float(actual) - float(self.expected))
            _record("approx", diff / tol if tol > 0 else (0.0 if diff == 0 else math.inf))
        except (TypeError, ValueError, OverflowError):
            pass
        return result

    api.ApproxScalar.__eq__ = approx_eq

    def closeness(a, b, rtol, atol):
        try:
            a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
            with np.errstate(all="ignore"):
                scale = atol + rtol * np.abs(b)
                use = np.abs(a - b) / np.where(scale > 0, scale, np.nan)
                use = np.where((np.abs(a - b) == 0), 0.0, use)
            if use.size:
                return float(np.nanmax(use)) if np.any(np.isfinite(use)) else 0.0
        except (TypeError, ValueError):
            pass
        return None

    original_isclose = np.isclose

    def isclose(a, b, rtol=1e-05, atol=1e-08, equal_nan=False):
        use = closeness(a, b, rtol, atol)
        if use is not None:
            _record("isclose/allclose", use)
        return original_isclose(a, b, rtol=rtol, atol=atol, equal_nan=equal_nan)

    np.isclose = isclose
    np._core.numeric.isclose = isclose
    original_allclose = np.allclose

    def allclose(a, b, rtol=1e-05, atol=1e-08, equal_nan=False):
        use = closeness(a, b, rtol, atol)
        if use is not None:
            _record("isclose/allclose", use)
        return bool(original_isclose(a, b, rtol=rtol, atol=atol, equal_nan=equal_nan).all())

    np.allclose = allclose
    original_assert_allclose = np.testing.assert_allclose

    def assert_allclose(actual, desired, rtol=1e-07, atol=0, *args, **kw):
        use = closeness(actual, desired, rtol, atol)
        if use is not None:
            _record("assert_allclose", use)
        return original_assert_allclose(actual, desired, rtol, atol, *args, **kw)

    np.testing.assert_allclose = assert_allclose


def pytest_configure(config):
    _install()


def pytest_unconfigure(config):
    out = os.environ.get(RECORD_ENV)
    if out:
        Path(out).write_text(json.dumps(sorted(_uses.values(), key=lambda e: (e["file"], e["line"], e["test"])),
                                        indent=1))


# -- the driver ---------------------------------------------------------------------------------------

def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--threshold", type=float, default=0.1)
    ap.add_argument("--json", type=Path, default=ROOT / "out" / "tolerance_audit.json")
    ap.add_argument("--other-kernels", action="store_true",
                    help="run under the floating-point kernels of the CI guard (tests/kernel_guard.py)")
    ap.add_argument("pytest_args", nargs="*")
    args = ap.parse_args(argv)
    env = dict(os.environ)
    if args.other_kernels:
        sys.path.insert(0, str(ROOT / "tests"))
        from kernel_guard import other_kernel_environment
        env.update(other_kernel_environment())
    args.json.parent.mkdir(parents=True, exist_ok=True)
    env[RECORD_ENV] = str(args.json.resolve())
    env["PYTHONPATH"] = os.pathsep.join([str(Path(__file__).parent), env.get("PYTHONPATH", "")])
    # pytest caches rewritten test modules beside their sources: a cache of its own, so that the
    # instrumented modules are neither taken from nor left to an ordinary run
    pycache = tempfile.TemporaryDirectory(prefix="audit_pycache_")
    env["PYTHONPYCACHEPREFIX"] = pycache.name
    rc = subprocess.call([sys.executable, "-m", "pytest", "-p", "audit_tolerances", "-p", "no:cacheprovider",
                          *(args.pytest_args or ["tests", "-q"])], cwd=ROOT, env=env)
    sites = json.loads(args.json.read_text())
    lines = [f"{e['use']:9.3g}  {e['kind']:<16} {e['file']}:{e['line']}  {e['test']}" for e in
             sorted(sites, key=lambda e: -e["use"]) if e["use"] > args.threshold]
    print(f"\n{len(sites)} assertion sites recorded; {len(lines)} use more than {args.threshold:g} of their limit "
          f"(pytest exit status {rc}):")
    print("\n".join(lines))
    return rc


if __name__ == "__main__":
    sys.exit(main())
