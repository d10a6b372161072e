"""Figure plumbing shared by the renderers (matplotlib, headless)."""

from __future__ import annotations

from contextlib import contextmanager
from pathlib import Path


@contextmanager
def figure(out: Path, name: str, rendered, caption: str, size=(7.5, 4.5)):
    """A matplotlib figure saved as ``out/figures/<name>.png`` and listed in ``rendered`` with its caption."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig = plt.figure(figsize=size)
    path = out / "figures" / f"{name}.png"
    try:
        yield fig
        path.parent.mkdir(parents=True, exist_ok=True)
        fig.tight_layout()
        fig.savefig(path, dpi=100)
        rendered.figures.append((path, caption))
    finally:
        plt.close(fig)


def log_axis_ticks(ax, ticks) -> None:
    """Plain numbers on a logarithmic x axis (15, 20, 30 ... rather than 10^1.2)."""
    from matplotlib.ticker import NullFormatter, ScalarFormatter
    ax.set_xticks(ticks)
    ax.xaxis.set_major_formatter(ScalarFormatter())
    ax.xaxis.set_minor_formatter(NullFormatter())
