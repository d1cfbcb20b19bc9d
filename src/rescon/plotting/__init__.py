"""Plotting: thin leaves over the results (matplotlib, imported on first use).

:func:`check_figure_path` and :func:`save_figure` are shared by every command that writes
a figure, so that a bad path fails before any work and a failed write never leaves a
half-written file behind.
"""

from __future__ import annotations

import io
from pathlib import Path

from rescon.errors import GraphInputError
from rescon.io import check_output_path

__all__ = ["FIGURE_FORMATS", "check_figure_path", "save_figure"]

#: figure file extensions (matplotlib's Agg canvas writes each of these)
FIGURE_FORMATS = ("png", "pdf", "svg", "svgz", "eps", "ps", "jpg", "jpeg", "tif", "tiff", "webp")


def literal_text(texts) -> None:
    """Draw these matplotlib Text artists as the plain text they hold.

    Node labels, color labels and column values come from the user's files: matplotlib
    read a label such as ``$x^$`` as math and failed with a parse traceback at the save
    (``$b$`` drew an italic b). Titles given by the user may still use math."""
    for t in texts:
        t.set_parse_math(False)


#: legend entries per column: a taller legend ran off the figure (36 colors)
LEGEND_ROWS = 20


def legend_layout(entries: int, *, beside: bool = False) -> dict:
    """``ax.legend`` keywords for ``entries`` entries: inside the axes for a few (unless
    ``beside``), beside them in columns of :data:`LEGEND_ROWS` for more (a long legend
    over the lines hid the data and ran past the bottom edge)."""
    if entries <= 8 and not beside:
        return {"loc": "best"}
    return {
        "loc": "upper left",
        "bbox_to_anchor": (1.0, 1.0),
        "ncols": -(-entries // LEGEND_ROWS),
        "frameon": False,
    }


def check_figure_path(path: str | Path, what: str = "figure file") -> Path:
    """``path`` as a Path, or a one-line error if no figure can be written there: an
    extension outside :data:`FIGURE_FORMATS` (matplotlib would silently append ``.png``),
    a directory, or a missing parent directory. Imports nothing heavy."""
    p = Path(path)
    ext = p.suffix.lower().lstrip(".")
    if p.is_dir():
        raise GraphInputError(f"{what} {str(p)!r} is a directory, not a file")
    if ext not in FIGURE_FORMATS:
        raise GraphInputError(
            f"{what} {str(p)!r}: unknown figure format {ext or '(no extension)'!r}; "
            f"use one of .{', .'.join(FIGURE_FORMATS)}"
        )
    check_output_path(p, what)
    return p


def save_figure(fig, path: str | Path, *, dpi: int = 120, tight: bool = False) -> Path:
    """Write ``fig`` to ``path`` (format by extension, see :func:`check_figure_path`),
    atomically. ``tight=True`` crops the figure to its drawn content."""
    from rescon.io import atomic_write

    p = check_figure_path(path)
    buf = io.BytesIO()
    fig.savefig(
        buf, format=p.suffix.lower().lstrip("."), dpi=dpi, bbox_inches="tight" if tight else None
    )
    atomic_write(p, buf.getvalue())
    return p
