"""The data shipped with the package (``coulombfmu/data/<kind>/*.json``), addressed by name or by file path."""

from __future__ import annotations

import json
from importlib import resources
from pathlib import Path


def data_dir(kind: str) -> Path:
    return Path(str(resources.files(__package__).joinpath("data", kind)))


def names(kind: str, suffix: str = ".json") -> list[str]:
    return sorted(p.stem for p in data_dir(kind).glob(f"*{suffix}"))


def resolve(kind: str, name_or_path: str | Path, suffix: str = ".json") -> Path:
    """The library file ``<kind>/<name><suffix>`` if ``name_or_path`` names one, else ``name_or_path`` as a path."""
    lib = data_dir(kind) / f"{name_or_path}{suffix}"
    return lib if lib.is_file() else Path(name_or_path)


def read_json(kind: str, name_or_path: str, what: str, variable: str, extra_names: list[str] = ()) -> tuple[dict, str]:
    """(data, source) of a library entry ``name_or_path`` or of the JSON file at that path.

    ``what`` names the thing in messages ("body model"), ``variable`` the parameter ("geometry").
    """
    path = resolve(kind, name_or_path)
    if not path.is_file():
        raise ValueError(f"{variable} = {name_or_path!r} is neither a library {what} "
                         f"({', '.join(sorted(names(kind) + list(extra_names)))}) nor a readable file")
    try:
        return json.loads(path.read_text()), str(path)
    except json.JSONDecodeError as exc:
        raise ValueError(f"{what} file {path}: invalid JSON ({exc})") from None
