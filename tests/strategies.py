"""Hypothesis strategies for random colored graphs, and fixed test graphs (shared by the
test suites).

``colored_graphs()`` draws a networkx ``Graph`` or ``DiGraph`` on nodes ``0..n-1`` with a
``color`` attribute on every node. Defaults: 1-9 nodes, directed or not, 1-6 colors.
Import it as ``from graph_strategies import colored_graphs`` (registered by
``tests/conftest.py``) or ``from strategies import colored_graphs``.
"""

from __future__ import annotations

import networkx as nx
from hypothesis import strategies as st

__all__ = ["color_lists", "colored_graphs", "edge_density_graphs", "two_halves"]


@st.composite
def color_lists(draw, n: int, *, min_colors: int = 1, max_colors: int = 6) -> list[int]:
    """A list of ``n`` color ids drawn from ``range(c)`` for ``c`` in [min_colors, max_colors]."""
    c = draw(st.integers(min_colors, max_colors))
    return draw(st.lists(st.integers(0, c - 1), min_size=n, max_size=n))


@st.composite
def colored_graphs(
    draw,
    *,
    min_nodes: int = 1,
    max_nodes: int = 9,
    directed: bool | None = None,
    min_colors: int = 1,
    max_colors: int = 6,
    labels: str = "int",
) -> nx.Graph:
    """A random colored graph.

    Parameters
    ----------
    min_nodes, max_nodes : int
        Node count range.
    directed : bool or None
        ``None`` draws both kinds.
    min_colors, max_colors : int
        Range of the number of color *ids* available (not all need to be used); the
        default reaches 5 and 6, where mono-chromatic robustness becomes possible.
    labels : {"int", "str"}
        ``"str"`` relabels node ``i`` to ``"v{i}"`` (checks that labels survive).

    The edge set is drawn edge by edge with a drawn density, so sparse, dense, empty and
    complete graphs all appear.
    """
    n = draw(st.integers(min_nodes, max_nodes))
    is_directed = draw(st.booleans()) if directed is None else directed
    G: nx.Graph = nx.DiGraph() if is_directed else nx.Graph()
    G.add_nodes_from(range(n))
    pairs = [(u, v) for u in range(n) for v in range(n) if u != v and (is_directed or u < v)]
    density = draw(st.sampled_from([0.0, 0.2, 0.4, 0.6, 0.8, 1.0]))
    if pairs:
        mask = draw(
            st.lists(st.floats(0, 1, exclude_max=True), min_size=len(pairs), max_size=len(pairs))
        )
        G.add_edges_from(p for p, x in zip(pairs, mask, strict=False) if x < density)
    colors = draw(color_lists(n, min_colors=min_colors, max_colors=max_colors))
    nx.set_node_attributes(G, dict(enumerate(colors)), "color")
    if labels == "str":
        G = nx.relabel_nodes(G, {i: f"v{i}" for i in range(n)})
    return G


@st.composite
def edge_density_graphs(
    draw, n: int, p: float, *, directed: bool = False, n_colors: int = 3
) -> nx.Graph:
    """A G(n, p) graph with a seed drawn by hypothesis and ``n_colors`` random colors."""
    seed = draw(st.integers(0, 2**32 - 1))
    G = nx.gnp_random_graph(n, p, seed=seed, directed=directed)
    colors = draw(st.lists(st.integers(0, n_colors - 1), min_size=n, max_size=n))
    nx.set_node_attributes(G, dict(enumerate(colors)), "color")
    return G


def two_halves() -> nx.Graph:
    """Two 6-regular halves of 30 nodes joined by a perfect matching: the halves break
    r = 2 (one outside neighbour each), so max r = 1."""
    H1 = nx.random_regular_graph(6, 30, seed=3)
    H2 = nx.relabel_nodes(nx.random_regular_graph(6, 30, seed=4), lambda v: v + 30)
    G = nx.union(H1, H2)
    G.add_edges_from((v, v + 30) for v in range(30))
    return G
