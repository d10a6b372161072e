"""Command line: ``coulombfmu build | info | validate | docs | demo``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path


def cmd_build(args) -> int:
    from .fmi.build import build_all
    print("Building FMUs:")
    build_all(force=args.force, only=args.only or None)
    return 0


def cmd_info(args) -> int:
    from fmpy import read_model_description
    md = read_model_description(args.fmu)
    print(f"{md.modelName}  (FMI {md.fmiVersion}, guid {md.guid})")
    if md.description:
        print(md.description)
    de = md.defaultExperiment
    if de is not None:
        print(f"default experiment: start {de.startTime} s, stop {de.stopTime} s, step {de.stepSize} s")
    print()
    header = f"{'name':<22} {'causality':<10} {'type':<8} {'unit':<7} {'start':>14} {'min':>10} {'max':>10}  description"
    print(header)
    print("-" * len(header))
    for v in md.modelVariables:
        start = "" if v.start is None else str(v.start)
        lo = "" if getattr(v, "min", None) is None else str(v.min)
        hi = "" if getattr(v, "max", None) is None else str(v.max)
        print(f"{v.name:<22} {v.causality:<10} {v.type:<8} {(v.unit or ''):<7} {start:>14} {lo:>10} {hi:>10}  "
              f"{v.description or ''}")
    return 0


def cmd_validate(args) -> int:
    from fmpy.validation import validate_fmu
    path = Path(args.path)
    if not path.exists():
        print(f"{path}: no such file", file=sys.stderr)
        return 2
    if path.suffix != ".fmu":
        print(f"{path}: only .fmu files can be validated so far", file=sys.stderr)
        return 2
    problems = validate_fmu(str(path))
    for p in problems:
        print(f"{path}: {p}")
    print(f"{path}: {'valid' if not problems else f'{len(problems)} problem(s)'}")
    return 0 if not problems else 1


def cmd_docs(args) -> int:
    from .fmi.docs_update import update_docs
    changed = update_docs(check=args.check)
    for p in changed:
        print(("stale: " if args.check else "updated: ") + str(p))
    return 1 if (args.check and changed) else 0


def cmd_demo(args) -> int:
    from .demo import run_demo
    run_demo(out_dir=Path(args.out))
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="coulombfmu", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("build", help="build every fmus/<Name> into build/fmus/<Name>.fmu (incremental)")
    p.add_argument("--force", action="store_true", help="rebuild even if the sources are unchanged")
    p.add_argument("only", nargs="*", help="FMU names to build (default: all)")
    p.set_defaults(func=cmd_build)
    p = sub.add_parser("info", help="print the variable table of a built FMU")
    p.add_argument("fmu")
    p.set_defaults(func=cmd_info)
    p = sub.add_parser("validate", help="validate an FMU with fmpy.validation")
    p.add_argument("path")
    p.set_defaults(func=cmd_validate)
    p = sub.add_parser("docs", help="regenerate the README tables from the variable tables")
    p.add_argument("--check", action="store_true", help="only report stale READMEs (exit 1 if any)")
    p.set_defaults(func=cmd_docs)
    p = sub.add_parser("demo", help="run the default simulation and write out/demo.png")
    p.add_argument("--out", default="out")
    p.set_defaults(func=cmd_demo)
    args = parser.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
