"""Drawing of aggregated sweep results (matplotlib, imported on first use).

The tables come from :mod:`rescon.experiments.views` (:func:`~rescon.experiments.views.aggregate`
and the standard views); this module only draws them: one line per ``by`` value, the mean
with its standard error as error bars.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from rescon.plotting import legend_layout, literal_text, save_figure

__all__ = ["plot_table", "plot_tables", "save_figure"]

_LABELS = {
    "colored_F_total": "colored F_total (RCP-C tolerance, Thm 1a)",
    "colored_F_local": "colored F_local (Thm 1b)",
    "classic_F_total": "classic F_total (W-MSR tolerance)",
    "classic_F_local": "classic F_local",
    "agreement_rate": "agreement rate",
    "safety_held_rate": "safety rate",
    "avg_degree": "target average degree",
    "measured_avg_degree": "average degree",
    "measured_density": "edge density",
    "colors": "colors",
}


def _figure(width: float, height: float, ncols: int = 1):
    # an Agg canvas without pyplot: no global figure state, works without a display
    from rescon.errors import require

    require("matplotlib", "plot")
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height))
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, ncols, squeeze=False)[0]
    return fig, list(axes)


def plot_table(table, x: str, y: str, by: str | None = None, *, ax=None, title: str | None = None):
    """Draw one aggregated table (columns ``[by,] x, y, y_sem, count``) on ``ax``.

    Returns the axes.
    """
    if ax is None:
        _, (ax,) = _figure(5.5, 4.0)
    groups: list[tuple[Any, Any]] = (
        list(table.groupby(by, sort=True)) if by is not None else [(None, table)]
    )
    # a text x (algorithm, attack, strategy) is drawn at positions 0, 1, ... in sorted order
    categories = None
    import pandas as pd  # ``table`` is a DataFrame: pandas is there

    if not pd.api.types.is_numeric_dtype(table[x].dtype):  # bools are numeric (0/1)
        categories = sorted({str(v) for v in table[x]})
        where = {c: i for i, c in enumerate(categories)}
    # matplotlib's color cycle repeats after ten lines: more groups get distinct colors
    from rescon.plotting.graphs import palette

    shades = palette(len(groups)) if len(groups) > 10 else None
    for k, (value, part) in enumerate(groups):
        part = part.sort_values(x)
        label = None if by is None else f"{by} = {value}"
        xs_part = (
            part[x].to_numpy(dtype=float)
            if categories is None
            else np.array([where[str(v)] for v in part[x]], dtype=float)
        )
        ax.errorbar(
            xs_part,
            part[y].to_numpy(dtype=float),
            yerr=part[f"{y}_sem"].to_numpy(dtype=float),
            marker="o",
            capsize=3,
            label=label,
            **({} if shades is None else {"color": shades[k]}),
        )
    if categories is not None:
        ax.set_xticks(np.arange(len(categories)), categories)
        literal_text(ax.get_xticklabels())
    else:
        xs = np.unique(table[x].to_numpy(dtype=float))
        if 0 < xs.size <= 15 and np.all(xs == np.round(xs)):
            ax.set_xticks(xs)  # integer grid values (k, F, colors): no 2.5 ticks
    ax.set_xlabel(_LABELS.get(x, x))
    ax.set_ylabel(_LABELS.get(y, y))
    if y.endswith("_rate"):
        ax.set_ylim(-0.03, 1.03)
    ax.grid(True, alpha=0.3)
    if by is not None:
        entries = len(ax.get_legend_handles_labels()[0])
        literal_text(ax.legend(**legend_layout(entries)).get_texts())
    if title:
        ax.set_title(title)
    return ax


def plot_tables(
    tables: Sequence, x: str, ys: Sequence[str], by: str | None = None, *, title: str | None = None
):
    """One panel per ``y`` side by side; returns the figure."""
    fig, axes = _figure(5.5 * len(ys), 4.2, len(ys))
    for ax, table, y in zip(axes, tables, ys, strict=True):
        plot_table(table, x, y, by, ax=ax)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig
