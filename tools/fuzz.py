"""A longer libFuzzer campaign over every target of tests/fuzz_targets.py; prints executions per target.

    .venv/bin/python tools/fuzz.py --seconds 600            # every target, 10 minutes each
    .venv/bin/python tools/fuzz.py --seconds 60 json state_Attitude

Needs clang (Debian: apt-get install clang) and the built FMUs (``./run build``). A target that finds
something prints libFuzzer's report and the path of the input; copy that input into
tests/fuzz/regressions/<target>/ with the fix, so that every ``./run test`` replays it.
"""
from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT / "python"))

import fuzz_targets  # noqa: E402
from test_fuzz import serialized_states  # noqa: E402
from test_native_fmus import NAMES  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=120.0, help="time per target (default 120)")
    ap.add_argument("targets", nargs="*", help="target names (default: all)")
    args = ap.parse_args()
    cc = fuzz_targets.clang()
    if cc is None:
        print("clang with libFuzzer not found (Debian: apt-get install clang)")
        return 2
    wanted = set(args.targets)
    failed = 0
    with tempfile.TemporaryDirectory(prefix="coulombfmu-fuzz-") as tmp:
        work = Path(tmp)
        targets = [t for t in fuzz_targets.build_readers(cc, work / "readers") if not wanted or t.name in wanted]
        for name in NAMES:
            if wanted and f"state_{name}" not in wanted:
                continue
            fmu = ROOT / "build" / "fmus" / f"{name}.fmu"
            targets.append(fuzz_targets.build_state(cc, fmu, serialized_states(fmu, name), work / "states"))
        print(f"{'target':<28} {'executions':>12} {'per second':>11} {'new units':>10}  result")
        for target in targets:
            run = fuzz_targets.run(target, args.seconds, work)
            ok = run.returncode == 0
            failed += not ok
            print(f"{run.target:<28} {run.executions:>12} {run.executions / args.seconds:>11.0f} {run.new_units:>10}  "
                  f"{'nothing found' if ok else 'FOUND SOMETHING'}", flush=True)
            if not ok:
                print(run.output)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
