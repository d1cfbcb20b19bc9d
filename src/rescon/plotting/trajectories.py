"""Plot consensus trajectories (the leaf behind :meth:`SimulationResult.plot`).

Normal nodes are solid lines colored by their node color; adversaries are dashed grey
lines (malicious: the value they sent; Byzantine adversaries have no single value and are
not drawn). matplotlib is imported on first use, and figures are created without pyplot
(no global state, works headless).
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["plot_trajectories"]


#: the largest |y| limit of the "normal" zoom (see plot_trajectories)
_MAX_LIMIT = 1e306


def plot_trajectories(
    result: Any,
    ax: Any = None,
    *,
    coordinate: int = 0,
    title: str | None = None,
    legend: bool = True,
    ylim: Any = "normal",
):
    """Draw the trajectories of a :class:`~rescon.consensus.result.SimulationResult`.

    Parameters
    ----------
    result : SimulationResult
    ax : matplotlib Axes, optional
        Where to draw; a new ``Figure`` (no pyplot) is made otherwise.
    coordinate : int
        Which coordinate of vector states to draw.
    title : str, optional
        Default: algorithm, F, model, and the agreement verdict.
    legend : bool
        One legend entry per node color (and one for adversaries).
    ylim : "normal", None or (low, high)
        ``"normal"`` zooms on the range of the normal values (adversaries may send huge or
        infinite values).

    Returns
    -------
    matplotlib.axes.Axes
    """
    from rescon.errors import require

    require("matplotlib", "plot")
    from matplotlib.figure import Figure

    from rescon.errors import GraphInputError
    from rescon.plotting.graphs import _color_ranks, palette

    traj = result._trajectories()  # a one-line error saying how to keep them
    dim = traj.shape[2] if traj.ndim == 3 else 1
    if isinstance(coordinate, bool) or not isinstance(coordinate, int | np.integer):
        raise GraphInputError(f"`coordinate` must be an integer, got {coordinate!r}")
    if not 0 <= coordinate < dim:
        raise GraphInputError(
            f"`coordinate` must be in 0..{dim - 1} (the states have {dim} coordinate(s)), "
            f"got {coordinate}"
        )
    if traj.ndim == 3:
        traj = traj[:, :, coordinate]
    if ax is None:
        ax = Figure(figsize=(7, 4)).add_subplot()
    steps = np.arange(traj.shape[0])
    # the fills of draw_network: ranked by color label, so both figures share one key
    distinct = tuple(dict.fromkeys(result.colors))
    fills = palette(len(distinct))
    rank = dict(zip(distinct, _color_ranks(distinct), strict=True))
    order = sorted(range(len(result.labels)), key=lambda i: rank[result.colors[i]])
    seen: set = set()
    for i in order:
        col = result.colors[i]
        if result.normal_mask[i]:
            label = f"color {col}" if legend and col not in seen else None
            seen.add(col)
            ax.plot(steps, traj[:, i], color=fills[rank[col] % len(fills)], lw=1.2, label=label)
        else:
            y = traj[:, i]
            if not np.isfinite(y).any():
                continue
            label = "adversary" if legend and "adv" not in seen else None
            seen.add("adv")
            ax.plot(
                steps,
                np.where(np.isfinite(y), y, np.nan),
                color="0.4",
                lw=1.0,
                ls="--",
                label=label,
            )
    if ylim == "normal":
        normal = traj[:, result.normal_mask]
        normal = normal[np.isfinite(normal)]
        if normal.size:
            # matplotlib's tick locator overflows (a traceback from savefig) on limits near
            # the largest float, which normal values reach only outside the threat model;
            # lines past the clipped limits simply leave the axes
            lo = float(np.clip(np.min(normal), -_MAX_LIMIT, _MAX_LIMIT))
            hi = float(np.clip(np.max(normal), -_MAX_LIMIT, _MAX_LIMIT))
            pad = 0.05 * (hi - lo) if hi > lo else max(0.5, 1e-9 * abs(hi))
            ax.set_ylim(lo - pad, hi + pad)
    elif ylim is not None:
        ax.set_ylim(*ylim)
    ax.set_xlabel("step")
    ax.set_ylabel("state")
    if title is None:
        verdict = (
            f"agreement at step {result.agreement_step}"
            if result.agreement
            else f"no agreement (spread {result.final_spread:.3g})"
        )
        from rescon.consensus.algorithms import get_algorithm

        name = get_algorithm(result.algorithm).title
        title = f"{name}, F={result.F} ({result.model}): {verdict}"
        if dim > 1:
            title += f"; coordinate {coordinate}"
    ax.set_title(title, fontsize="medium")
    if legend:
        # colors in label order, adversaries last (they are drawn in node order)
        handles, names = ax.get_legend_handles_labels()
        pairs = sorted(zip(handles, names, strict=True), key=lambda hn: hn[1] == "adversary")
        from rescon.plotting import legend_layout, literal_text

        shown = ax.legend(
            [h for h, _ in pairs],
            [n for _, n in pairs],
            fontsize="small",
            **legend_layout(len(pairs)),
        )
        literal_text(shown.get_texts())
    return ax
