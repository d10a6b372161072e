"""Reading recorded MCAP files back: :func:`load`, :func:`recover` and :func:`plot`."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np


def _decode_stream(records):
    """Collect component messages from MCAP records; returns {comp: (names, [(t_ns, values)])}."""
    from mcap.records import Channel, Message, Schema
    from .recorder import message_class
    schemas, channels, classes, data = {}, {}, {}, {}
    for rec in records:
        if isinstance(rec, Schema):
            schemas[rec.id] = rec
        elif isinstance(rec, Channel):
            channels[rec.id] = rec
        elif isinstance(rec, Message):
            ch = channels.get(rec.channel_id)
            if ch is None or "variables" not in ch.metadata:
                continue           # e.g. /tf
            comp = ch.topic.lstrip("/")
            if comp not in classes:
                sch = schemas[ch.schema_id]
                classes[comp] = (message_class(sch.data, sch.name), json.loads(ch.metadata["variables"]))
            cls, names = classes[comp]
            msg = cls.FromString(rec.data)
            fields = [f.name for f in cls.DESCRIPTOR.fields][1:]
            data.setdefault(comp, (names, []))[1].append((rec.log_time, [getattr(msg, f) for f in fields]))
    return data


def _to_arrays(data) -> dict[str, np.ndarray]:
    out: dict[str, np.ndarray] = {}
    times = None
    for comp, (names, rows) in data.items():
        rows.sort(key=lambda r: r[0])
        t = np.array([r[0] for r in rows], dtype=np.int64)
        vals = np.array([r[1] for r in rows], dtype=float).reshape(len(rows), len(names))
        if times is None or len(t) < len(times):
            times = t
        for i, n in enumerate(names):
            out[f"{comp}.{n}"] = vals[:, i]
    n = len(times) if times is not None else 0
    out = {k: v[:n] for k, v in out.items()}            # a truncated file may end mid-step
    out["time"] = (times.astype(float) / 1e9) if times is not None else np.zeros(0)
    return out


class RecordingError(ValueError):
    """A recording that cannot be read whole: damaged, truncated, or not an MCAP file."""


def _records(path: Path, stop_at_damage: bool):
    """(records, None) of a whole, CRC-checked file; with ``stop_at_damage`` the records before the
    first damage and where it starts ((records, (byte offset, reason)) then)."""
    from mcap.records import Footer
    from mcap.stream_reader import StreamReader
    collected = []
    with open(path, "rb") as f:
        try:
            for rec in StreamReader(f, validate_crcs=True).records:
                collected.append(rec)
        except Exception as exc:
            if not stop_at_damage:
                raise
            return collected, (f.tell(), f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__)
    if not any(isinstance(r, Footer) for r in collected):
        if not stop_at_damage:
            raise RecordingError("the file ends without its footer")
        return collected, (Path(path).stat().st_size, "the file ends without its footer")
    return collected, None


def load(path) -> dict[str, np.ndarray]:
    """``{"<component>.<variable>": array, "time": array}`` from a finished MCAP recording.

    Every chunk's and the data section's CRC is checked: a damaged or unfinished file raises
    :class:`RecordingError` (``coulombfmu recover`` salvages what is intact), never wrong data.
    """
    path = Path(path)
    if not path.is_file():
        raise RecordingError(f"{path}: no such recording")
    try:
        records, _ = _records(path, stop_at_damage=False)
    except Exception as exc:
        raise RecordingError(f"{path}: the recording is damaged or unfinished ({str(exc) or type(exc).__name__}); "
                             f"`coulombfmu recover {path}` salvages the intact part") from None
    return _to_arrays(_decode_stream(records))


def recover(path, report: dict | None = None) -> dict[str, np.ndarray]:
    """Salvage every intact record (and chunk) of an MCAP file up to its first damage.

    ``report``, if given, receives ``damage_offset`` (byte offset where reading stopped, None if the
    file is whole), ``reason`` and ``samples``. A file that is not MCAP raises :class:`RecordingError`.
    """
    path = Path(path)
    if not path.is_file():
        raise RecordingError(f"{path}: no such recording")
    from .recorder import MCAP_MAGIC
    with open(path, "rb") as f:
        if f.read(len(MCAP_MAGIC)) != MCAP_MAGIC:
            raise RecordingError(f"{path}: not an MCAP file (no MCAP magic at its start)")
    records, damage = _records(path, stop_at_damage=True)
    data = _to_arrays(_decode_stream(records))
    if report is not None:
        report.update(damage_offset=None if damage is None else damage[0],
                      reason="" if damage is None else damage[1], samples=len(data["time"]))
    return data


def plot(path, variables: list[str] | None = None, out: Path | None = None) -> Path:
    """PNG of the recorded variables, one panel per component (the first 24 variables when none are given)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    data = load(path)
    t = data["time"]
    names = variables or [k for k in data if k != "time"][:24]
    missing = [n for n in names if n not in data]
    if missing:
        raise RecordingError(f"{path} has no recorded variable(s) {', '.join(missing)}; it has "
                             f"{', '.join(list(k for k in data if k != 'time')[:6])}, ...")
    groups: dict[str, list[str]] = {}
    for n in names:
        groups.setdefault(n.split(".", 1)[0], []).append(n)
    fig, axes = plt.subplots(len(groups), 1, figsize=(10, 2.6 * len(groups)), sharex=True, squeeze=False)
    for ax, (comp, vs) in zip(axes[:, 0], groups.items()):
        for v in vs:
            ax.plot(t / 3600.0, data[v], label=v.split(".", 1)[1])
        ax.set_title(comp)
        ax.legend(fontsize=7, ncol=3)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("time [h]")
    fig.tight_layout()
    out = Path(out) if out else Path(path).with_suffix(".png")
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return out
