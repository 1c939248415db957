"""Saving a Matplotlib figure as a PNG file, atomically, at the project's resolution."""

from __future__ import annotations

from pathlib import Path

from matplotlib.figure import Figure

from railbridge.outputs import atomic_path

__all__ = ["FIGURE_DPI", "save_figure"]

#: Resolution of every figure the package writes (dots per inch).
FIGURE_DPI = 120


def save_figure(fig: Figure, path: str | Path, dpi: float = FIGURE_DPI) -> Path:
    """Write ``fig`` to ``path`` (format from the suffix); a failure leaves no partial file.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    path = Path(path)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=dpi)
    return path
