"""Drawings of colored networks (the paper's Figures 3 and 4 style).

matplotlib is imported inside the functions. Without an ``ax`` a new figure is made on an
Agg canvas directly (no pyplot, so the global backend of an interactive session is left
alone); save it with ``ax.figure.savefig(path)``.
"""

from __future__ import annotations

import math
from collections.abc import Hashable, Iterable, Mapping
from typing import Any

from rescon._checks import as_number
from rescon.errors import GraphInputError, require
from rescon.network import Network, network_of

__all__ = ["circular_positions", "draw_network", "new_figure", "palette"]

# Colorblind-friendly first (Okabe-Ito-like), then more; see palette().
_PALETTE = (
    "#4C72B0",  # blue
    "#E69F00",  # orange
    "#009E73",  # green
    "#CC79A7",  # pink
    "#56B4E9",  # sky
    "#D55E00",  # vermillion
    "#F0E442",  # yellow
    "#8C8C8C",  # grey
    "#7B4173",  # plum
    "#637939",  # olive
)


def palette(n: int | None = None) -> tuple[str, ...]:
    """Fill colors, in the sorted order of the color labels.

    Colors are ranked by their labels (numbers numerically, else as strings), so ``C1``,
    ``C2``, ``C3`` get the same fills in every drawing whatever the node order. The first
    ten are fixed; ``n`` above ten adds as many more, all distinct (cycling ten fills
    drew colors 1 and 11 alike), stepping the hue by the golden ratio.
    """
    if n is None or n <= len(_PALETTE):
        return _PALETTE
    import colorsys

    extra = n - len(_PALETTE)
    # golden-ratio hue steps keep neighbours in rank apart; two lightness levels
    more = []
    for i in range(extra):
        hue = (0.13 + i * 0.618033988749895) % 1.0
        r, g, b = colorsys.hls_to_rgb(hue, 0.45 if i % 2 else 0.65, 0.75)
        more.append(f"#{round(r * 255):02X}{round(g * 255):02X}{round(b * 255):02X}")
    return _PALETTE + tuple(more)


def _color_ranks(labels: tuple) -> list[int]:
    try:
        order = sorted(range(len(labels)), key=lambda c: labels[c])
    except TypeError:
        order = sorted(range(len(labels)), key=lambda c: (type(labels[c]).__name__, str(labels[c])))
    rank = [0] * len(labels)
    for r, c in enumerate(order):
        rank[c] = r
    return rank


def new_figure(width: float = 4.0, height: float = 4.0, *, ncols: int = 1):
    """A matplotlib figure on an Agg canvas (no pyplot) and its axes (list when ncols > 1)."""
    require("matplotlib", "plot")
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(fig)
    axes = [fig.add_subplot(1, ncols, i + 1) for i in range(ncols)]
    return fig, (axes[0] if ncols == 1 else axes)


def circular_positions(net: Network) -> dict[Hashable, tuple[float, float]]:
    """Nodes on a circle in label order, the first at the top, clockwise."""
    n = net.n
    return {
        lab: (math.sin(2 * math.pi * i / n), math.cos(2 * math.pi * i / n))
        for i, lab in enumerate(net.labels)
    }


def draw_network(
    net: Any,
    ax: Any = None,
    *,
    highlight_edges: Iterable[tuple[Hashable, Hashable]] | None = None,
    adversaries: Iterable[Hashable] | None = None,
    pos: Mapping[Hashable, tuple[float, float]] | None = None,
    title: str | None = None,
    color_attr: str = "color",
    node_size: float | None = None,
    adversary_label: str = "adversary",
    show_labels: bool | None = None,
    certificate: Any = None,
):
    """Draw a network with nodes filled by their color, labels shown and a color legend;
    the edges of a directed network are arrows u -> v (v hears u).

    Parameters
    ----------
    net : Network or networkx graph
        The network (colors from ``color_attr``).
    ax : matplotlib Axes, optional
        Where to draw; a new Agg figure is made when omitted.
    highlight_edges : iterable of (u, v), optional
        Edges (user labels) drawn thick and dashed in red, e.g. the edges a minimum
        augmentation adds (they need not be edges of ``net``).
    adversaries : iterable of labels, optional
        Drawn with a thick black ring and a bold label; listed in the legend.
    pos : mapping label -> (x, y), optional
        Node positions; default: a networkx graph's ``pos`` node attribute when every node
        has one (e.g. ``nx.random_geometric_graph``), else :func:`circular_positions` (up
        to 24 nodes, like the paper's small examples) or a seeded spring layout.
    node_size : float, optional
        Marker area; default 420 up to 24 nodes, smaller beyond (readable at hundreds).
    show_labels : bool, optional
        Write each node's label on it; default up to 40 nodes.
    title : str, optional
        Axes title.
    adversary_label : str, default "adversary"
        Legend text of the ringed nodes (e.g. ``"S1"`` when marking one side of a
        certificate instead).
    certificate : Certificate or (S1, S2), optional
        A violating pair (e.g. ``is_robust(...).certificate``), in user labels: the nodes
        of S1 are drawn as squares, those of S2 as diamonds, each named in the legend with
        its size. The sets must be disjoint and made of nodes of ``net``.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on (``ax.figure`` is the figure).

    Examples
    --------
    >>> import networkx as nx
    >>> g = nx.cycle_graph(4)
    >>> nx.set_node_attributes(g, {0: "a", 1: "b", 2: "a", 3: "b"}, "color")
    >>> ax = draw_network(g, title="C4")
    >>> ax.get_title()
    'C4'
    """
    require("matplotlib", "plot")
    from matplotlib.collections import LineCollection
    from matplotlib.lines import Line2D

    given = net
    net = network_of(net, color_attr=color_attr)
    if ax is None:
        _, ax = new_figure()
    if pos is None and hasattr(given, "nodes") and not isinstance(given, Network):
        attr = dict(given.nodes(data="pos"))
        if attr and all(p is not None for p in attr.values()):
            pos = {lab: tuple(xy[:2]) for lab, xy in attr.items()}
    if node_size is None:
        node_size = 420.0 if net.n <= 24 else max(15.0, 420.0 * 24 / net.n)
    if show_labels is None:
        show_labels = net.n <= 40
    if pos is None:
        if net.n <= 24:
            pos = circular_positions(net)
        else:
            import networkx as nx

            pos = nx.spring_layout(net.to_networkx(), seed=0)
    missing = [lab for lab in net.labels if lab not in pos]
    if missing:
        raise GraphInputError(f"`pos` has no position for node {missing[0]!r}")
    clean = {}
    for lab in net.labels:
        # a NaN or text position drew the node nowhere (or raised deep in matplotlib)
        xy = pos[lab]
        bad = f"`pos` of node {lab!r} must be two finite numbers (x, y), got {xy!r}"
        if not isinstance(xy, Iterable) or isinstance(xy, str | bytes):
            raise GraphInputError(bad)
        coords = [as_number(c, bad) for c in tuple(xy)[:2]]
        if len(coords) < 2 or not all(math.isfinite(c) for c in coords):
            raise GraphInputError(bad)
        clean[lab] = (coords[0], coords[1])  # a 3-D position is drawn by its x and y
    pos = clean
    node_size = as_number(node_size, f"`node_size` must be a number, got {node_size!r}")
    if not (math.isfinite(node_size) and node_size > 0):
        raise GraphInputError(f"`node_size` must be a finite number > 0, got {node_size:g}")
    known = set(net.labels)
    highlight_edges = list(highlight_edges or ())  # iterators are read once
    adversaries = list(adversaries or ())
    for name, labels in (
        ("highlight_edges", [lab for e in highlight_edges for lab in _edge_ends(e)]),
        ("adversaries", adversaries),
    ):
        for lab in labels:
            # an unknown adversary was drawn as nothing at all, an unknown edge end was a
            # KeyError traceback
            if not _is_known(lab, known):
                raise GraphInputError(f"`{name}` names {lab!r}, not a node of the network")

    if net.directed:
        _draw_arcs(ax, net, pos, node_size)
    else:
        segs = [(pos[net.labels[u]], pos[net.labels[v]]) for u, v in net.edge_list()]
        ax.add_collection(LineCollection(segs, colors="#555555", linewidths=1.2, zorder=1))
    legend = []
    hl = list(highlight_edges or ())
    if hl:
        hsegs = [(pos[u], pos[v]) for u, v in hl]
        ax.add_collection(
            LineCollection(hsegs, colors="#D62728", linewidths=2.6, linestyles="--", zorder=2)
        )
        legend.append(
            Line2D([], [], color="#D62728", lw=2.6, ls="--", label=f"added edges ({len(hl)})")
        )

    adv = set(adversaries or ())
    sides = _certificate_sides(net, certificate)
    rank = _color_ranks(net.color_labels)
    shades = palette(net.n_colors)
    fills = [shades[rank[int(c)]] for c in net.colors]
    xs = [pos[lab][0] for lab in net.labels]
    ys = [pos[lab][1] for lab in net.labels]
    edgecolors = ["black" if lab in adv else "#333333" for lab in net.labels]
    widths = [3.0 if lab in adv else 1.0 for lab in net.labels]
    # one scatter per marker shape (matplotlib takes one marker per call); without a
    # certificate every node is in the first, so the node collection is the last one
    paired = sides[0] | sides[1]
    for marker, size, keep in (
        ("o", node_size, lambda lab: lab not in paired),
        ("s", node_size * 0.9, lambda lab: lab in sides[0]),
        ("D", node_size * 0.7, lambda lab: lab in sides[1]),
    ):
        idx = [i for i, lab in enumerate(net.labels) if keep(lab)]
        if marker != "o" and not idx:
            continue
        ax.scatter(
            [xs[i] for i in idx],
            [ys[i] for i in idx],
            s=size,
            marker=marker,
            c=[fills[i] for i in idx],
            edgecolors=[edgecolors[i] for i in idx],
            linewidths=[widths[i] for i in idx],
            zorder=3,
        )
    for lab, x, y in zip(net.labels, xs, ys, strict=True) if show_labels else ():
        ax.text(
            x,
            y,
            str(lab),
            ha="center",
            va="center",
            fontsize=9,
            zorder=4,
            fontweight="bold" if lab in adv else "normal",
            parse_math=False,  # labels from files: "$x^$" is a label, not math
        )

    if net.n_colors > 1 or net.color_labels[0] != 0:
        sizes = net.color_class_sizes()
        for c in sorted(range(net.n_colors), key=lambda c: rank[c]):
            lab = net.color_labels[c]
            legend.append(
                Line2D(
                    [],
                    [],
                    marker="o",
                    ls="",
                    markersize=9,
                    markerfacecolor=shades[rank[c]],
                    markeredgecolor="#333333",
                    label=f"{lab} ({sizes[c]})",
                )
            )
    marked = () if certificate is None else zip(("S1", "S2"), ("s", "D"), sides, strict=True)
    for name, marker, members in marked:
        legend.append(
            Line2D(
                [],
                [],
                marker=marker,
                ls="",
                markersize=8,
                markerfacecolor="white",
                markeredgecolor="#333333",
                label=f"{name} of the violating pair ({len(members)})",
            )
        )
    if adv:
        legend.append(
            Line2D(
                [],
                [],
                marker="o",
                ls="",
                markersize=9,
                markerfacecolor="white",
                markeredgecolor="black",
                markeredgewidth=3.0,
                label=adversary_label,
            )
        )
    if legend:
        from rescon.plotting import legend_layout, literal_text

        shown = ax.legend(handles=legend, fontsize=8, **legend_layout(len(legend), beside=True))
        literal_text(shown.get_texts())
    if title:
        ax.set_title(title, fontsize=10)
    ax.set_aspect("equal")
    pad = 0.18
    ax.set_xlim(min(xs) - pad, max(xs) + pad)
    ax.set_ylim(min(ys) - pad, max(ys) + pad)
    ax.set_axis_off()
    return ax


def _draw_arcs(ax: Any, net: Network, pos: Mapping, node_size: float) -> None:
    """Directed edges as arrows u -> v (v hears u); the two edges of a reciprocal pair
    bend apart instead of lying on top of each other."""
    from matplotlib.patches import FancyArrowPatch

    edges = net.edge_list()
    both = set(edges)
    # stop the arrow at the marker's rim: its radius in points is sqrt(area) / 2
    rim = math.sqrt(node_size) / 2 + 1.0
    for u, v in edges:
        bend = 0.18 if (v, u) in both else 0.0
        ax.add_patch(
            FancyArrowPatch(
                pos[net.labels[u]],
                pos[net.labels[v]],
                arrowstyle="-|>",
                mutation_scale=10,
                color="#555555",
                linewidth=1.0,
                shrinkA=rim,
                shrinkB=rim,
                connectionstyle=f"arc3,rad={bend}",
                zorder=1,
            )
        )


def _is_known(lab: Any, known: set) -> bool:
    try:
        return lab in known
    except TypeError:  # unhashable
        return False


def _edge_ends(edge: Any) -> tuple:
    ends = tuple(edge) if isinstance(edge, Iterable) and not isinstance(edge, str) else ()
    if len(ends) != 2:
        raise GraphInputError(f"`highlight_edges` holds {edge!r}, not a pair (u, v)")
    return ends


def _certificate_sides(net: Network, certificate: Any) -> tuple[set, set]:
    """The two sets of ``certificate`` (a Certificate or a pair of label collections),
    checked: disjoint and made of nodes of ``net``; two empty sets for None."""
    if certificate is None:
        return set(), set()
    parts: tuple[Any, ...] = ()
    if hasattr(certificate, "S1") and hasattr(certificate, "S2"):
        parts = (certificate.S1, certificate.S2)
    elif isinstance(certificate, Mapping) and set(certificate) == {"S1", "S2"}:
        parts = (certificate["S1"], certificate["S2"])  # the JSON form
    elif isinstance(certificate, Iterable) and not isinstance(certificate, (str, Mapping)):
        parts = tuple(certificate)
    if len(parts) != 2 or not all(
        isinstance(p, Iterable) and not isinstance(p, str) for p in parts
    ):
        raise GraphInputError(
            "`certificate` must be a Certificate, a pair (S1, S2) of node sets or "
            '{"S1": [...], "S2": [...]}'
        )
    known = set(net.labels)
    sides = []
    for name, part in zip(("S1", "S2"), parts, strict=True):
        labs = list(part)  # part may be an iterator
        for lab in labs:
            if not _is_known(lab, known):
                raise GraphInputError(f"`certificate` {name} names {lab!r}, not a node")
        if not labs:
            raise GraphInputError(
                f"`certificate` {name} is empty; a violating pair has two non-empty sets"
            )
        sides.append(set(labs))
    common = sides[0] & sides[1]
    if common:
        raise GraphInputError(
            f"`certificate` S1 and S2 must be disjoint; both hold {next(iter(common))!r}"
        )
    return sides[0], sides[1]
