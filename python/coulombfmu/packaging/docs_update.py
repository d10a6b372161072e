"""Regenerate (or check) the generated blocks of README.md and fmus/*/README.md."""

from __future__ import annotations

from pathlib import Path

from .fmus import discover, load_slave_class, project_root
from .docs import catalogue, render_fmu_readme, replace_block


def update_docs(root: Path | None = None, check: bool = False) -> list[Path]:
    """Rewrite stale blocks (or, with ``check``, only list them). Returns the stale files."""
    root = root or project_root()
    stale = []
    slaves = [(src.name, load_slave_class(src), src) for src in discover(root)]
    for name, cls, src in slaves:
        old = src.readme.read_text()
        new = render_fmu_readme(src.readme, cls.variables)
        if new != old:
            stale.append(src.readme)
            if not check:
                src.readme.write_text(new)
    readme = root / "README.md"
    old = readme.read_text()
    new = replace_block(old, "CATALOGUE", catalogue([(n, c) for n, c, _ in slaves]))
    if new != old:
        stale.append(readme)
        if not check:
            readme.write_text(new)
    return stale
