"""The network model: a graph plus a coloring, normalised once into arrays.

Every public function of rescon accepts either a networkx graph (colors in a node attribute,
``"color"`` by default) or a :class:`Network`, and calls :func:`as_network` exactly once at
its door. Inside the library nodes are the integers ``0..n-1``; ``Network.labels`` maps them
back to the user's labels, which every result uses.

Conventions (SPEC §1)
---------------------
* An edge ``u -> v`` means that v *receives* u's value; ``N(v)`` is the set of
  **in-neighbours** of v. An undirected edge counts in both directions.
* Self-loops and parallel edges are ignored; :attr:`Network.notes` says so.
* A graph without any color is a one-color network (color label ``0``). A graph where some
  nodes have a color and others do not is an error naming the first uncolored node. A NaN
  color (how pandas and numpy write a missing value) counts as no color.
"""

from __future__ import annotations

import math
from collections.abc import Hashable, Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

import networkx as nx
import numpy as np

from rescon._checks import check_int
from rescon.errors import GraphInputError

__all__ = ["DEFAULT_COLOR", "Network", "as_network", "network_of"]

#: Color given to every node of a graph that carries no colors at all.
DEFAULT_COLOR: Hashable = 0


@dataclass(frozen=True, eq=False)
class Network:
    """A directed or undirected graph with one color per node, stored as arrays.

    Attributes
    ----------
    labels : tuple
        ``labels[i]`` is the user's label of node ``i``.
    indptr, indices : numpy.ndarray
        CSR of **in**-neighbours: the in-neighbours of ``i`` are
        ``indices[indptr[i]:indptr[i+1]]`` (sorted, no self-loops, no repeats).
        ``indptr`` is int64 of length ``n+1``, ``indices`` int32. Like ``colors``, they
        are read-only views (``.copy()`` for a writable array).
    colors : numpy.ndarray
        int32 color id per node, ``0..n_colors-1``.
    color_labels : tuple
        ``color_labels[c]`` is the user's label of color id ``c`` (ids are given in order of
        first appearance along the node order).
    directed : bool
        Whether the source graph was directed.
    n_edges : int
        Number of distinct edges (undirected edges counted once), self-loops excluded.
    notes : tuple of str
        What normalisation ignored (self-loops, parallel edges), for the user to see.
    """

    labels: tuple
    indptr: np.ndarray
    indices: np.ndarray
    colors: np.ndarray
    color_labels: tuple
    directed: bool
    n_edges: int
    notes: tuple[str, ...] = ()
    _index: dict = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        # frozen fields do not freeze arrays: read-only views, so that no result (whose
        # network may share these arrays with the caller's) can corrupt another network
        for name in ("indptr", "indices", "colors"):
            arr = getattr(self, name)
            if isinstance(arr, np.ndarray) and arr.flags.writeable:
                view = arr.view()
                view.setflags(write=False)
                object.__setattr__(self, name, view)

    # ------------------------------------------------------------------ basic facts
    @property
    def n(self) -> int:
        """Number of nodes."""
        return len(self.labels)

    @property
    def n_colors(self) -> int:
        """Number of distinct colors in use."""
        return len(self.color_labels)

    @property
    def in_degree(self) -> np.ndarray:
        """In-degree of every node (int64)."""
        return np.diff(self.indptr)

    def color_class_sizes(self) -> np.ndarray:
        """Number of nodes of each color id."""
        return np.bincount(self.colors, minlength=self.n_colors)

    @property
    def largest_class(self) -> int:
        """Size of the largest color class: no one-color attacker can ever exceed it."""
        return int(self.color_class_sizes().max())

    def index_of(self, label: Hashable) -> int:
        """Internal index of a node label; :class:`GraphInputError` if unknown."""
        try:
            i = self._index[label]
            # True == 1 and hashes alike: without this, True named node 1 (and a boolean
            # mask passed as labels named nodes 0 and 1)
            if isinstance(label, bool | np.bool_) == isinstance(self.labels[i], bool | np.bool_):
                return i
            raise KeyError(label)
        except (KeyError, TypeError):
            # labels read from files are text: 1 for '1' is the usual slip
            alike = [lab for lab in self.labels if str(lab) == str(label)]
            hint = f" (the graph has {alike[0]!r})" if len(alike) == 1 else ""
            if isinstance(label, bool | np.bool_) and not hint:
                hint = " (a bool names no node 0 or 1)"
            raise GraphInputError(f"unknown node {label!r}{hint}") from None

    def indices_of(self, labels: Iterable[Hashable]) -> np.ndarray:
        """Internal indices of several labels, in the order given."""
        return np.array([self.index_of(x) for x in labels], dtype=np.int64)

    def label_list(self, idx: Iterable[int]) -> list:
        """User labels of internal indices, in the order given."""
        return [self.labels[int(i)] for i in idx]

    def in_neighbors(self, i: int) -> np.ndarray:
        """In-neighbours (internal indices) of internal node ``i``."""
        return self.indices[self.indptr[i] : self.indptr[i + 1]]

    def color_of(self, label: Hashable) -> Hashable:
        """User color label of a node given by its user label."""
        return self.color_labels[int(self.colors[self.index_of(label)])]

    def coloring(self) -> dict:
        """The coloring as a dict ``node label -> color label``."""
        return {
            lab: self.color_labels[int(c)] for lab, c in zip(self.labels, self.colors, strict=True)
        }

    # ------------------------------------------------------------------ derived forms
    def in_masks(self) -> np.ndarray:
        """In-neighbourhoods as uint64 bit masks (bit j set when j -> i); needs n <= 64."""
        if self.n > 64:
            raise GraphInputError(f"bit masks need at most 64 nodes, the graph has {self.n}")
        masks = np.zeros(self.n, dtype=np.uint64)
        for i in range(self.n):
            m = 0
            for j in self.in_neighbors(i):
                m |= 1 << int(j)
            masks[i] = np.uint64(m)
        return masks

    def out_csr(self) -> tuple[np.ndarray, np.ndarray]:
        """CSR of **out**-neighbours (who receives from ``i``), same dtypes as the in-CSR."""
        n = self.n
        src = self.indices.astype(np.int64)
        dst = np.repeat(np.arange(n, dtype=np.int64), np.diff(self.indptr))
        order = np.lexsort((dst, src))
        counts = np.bincount(src, minlength=n)
        indptr = np.zeros(n + 1, dtype=np.int64)
        np.cumsum(counts, out=indptr[1:])
        return indptr, dst[order].astype(np.int32)

    def edge_list(self) -> list[tuple[int, int]]:
        """Distinct edges as internal index pairs ``(u, v)`` meaning ``u -> v``.

        For an undirected network each edge appears once with ``u < v``.
        """
        out = []
        for v in range(self.n):
            for u in self.in_neighbors(v):
                u = int(u)
                if self.directed or u < v:
                    out.append((u, v))
        return out

    def to_networkx(self, *, color_attr: str = "color") -> nx.Graph:
        """A networkx graph with the user's labels and the coloring in ``color_attr``."""
        g: nx.Graph = nx.DiGraph() if self.directed else nx.Graph()
        for lab, c in zip(self.labels, self.colors, strict=True):
            g.add_node(lab, **{color_attr: self.color_labels[int(c)]})
        g.add_edges_from((self.labels[u], self.labels[v]) for u, v in self.edge_list())
        return g

    def with_coloring(self, coloring: Mapping[Hashable, Hashable] | np.ndarray) -> Network:
        """The same graph with another coloring.

        ``coloring`` is a mapping over **all** node labels, or an array of color labels
        indexed by internal node index.
        """
        if isinstance(coloring, Mapping):
            missing = [lab for lab in self.labels if lab not in coloring]
            if missing:
                raise GraphInputError(f"coloring has no color for node {missing[0]!r}")
            extra = [k for k in coloring if k not in self._index]
            if extra:
                raise GraphInputError(f"coloring names unknown node {extra[0]!r}")
            values = [coloring[lab] for lab in self.labels]
        else:
            values = list(np.asarray(coloring).tolist())
            if len(values) != self.n:
                raise GraphInputError(
                    f"coloring has {len(values)} entries for a graph of {self.n} nodes"
                )
        colors, color_labels = _encode_colors(values, self.labels)
        return Network(
            labels=self.labels,
            indptr=self.indptr,
            indices=self.indices,
            colors=colors,
            color_labels=color_labels,
            directed=self.directed,
            n_edges=self.n_edges,
            notes=self.notes,
            _index=self._index,
        )

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_edges(
        cls,
        n_or_labels: int | Iterable[Hashable],
        edges: Iterable[tuple[Hashable, Hashable]],
        *,
        colors: Mapping[Hashable, Hashable] | Iterable[Hashable] | None = None,
        directed: bool = False,
    ) -> Network:
        """Build a network from labels (or a node count) and an edge list."""
        g: nx.Graph = nx.DiGraph() if directed else nx.Graph()
        if isinstance(n_or_labels, int | np.integer) and not isinstance(n_or_labels, bool):
            # numpy ints too (np.max(...) + 1): they were iterated, a TypeError traceback
            labels: Iterable[Hashable] = range(check_int("n_or_labels", n_or_labels, lo=0))
        elif isinstance(n_or_labels, str | bytes) or not isinstance(n_or_labels, Iterable):
            # a string was iterated into one node per character
            raise GraphInputError(
                "`n_or_labels` must be a node count or an iterable of node labels, "
                f"got {type(n_or_labels).__name__}"
            )
        else:
            labels = list(n_or_labels)
        g.add_nodes_from(labels)
        g.add_edges_from(edges)
        if colors is not None:
            # a sequence follows the labels given here (edges may add further nodes)
            colors = _colors_mapping(colors, tuple(labels))
        return as_network(g, colors=colors)


def _is_missing(c: Any) -> bool:
    # NaN is how pandas and numpy spell "no value"; as a dict key each NaN object would
    # also be a color of its own (NaN != NaN), so nodes would be silently told apart.
    # pandas' nullable columns use pd.NA / pd.NaT (named here: pandas is optional)
    # numpy's float32 / float16 are no float subclass (float64 is): their NaN too
    if c is None or (isinstance(c, float | np.floating) and math.isnan(c)):
        return True
    return type(c).__name__ in ("NAType", "NaTType") and type(c).__module__.startswith("pandas")


def _encode_colors(values: list, labels: tuple) -> tuple[np.ndarray, tuple]:
    ids: dict = {}
    out = np.empty(len(values), dtype=np.int32)
    for i, v in enumerate(values):
        if _is_missing(v):
            raise GraphInputError(f"node {labels[i]!r} has color {v!r}, a missing value")
        try:
            # True == 1 in Python: key booleans apart so that they stay colors of their own
            out[i] = ids.setdefault((isinstance(v, bool | np.bool_), v), len(ids))
        except TypeError:
            raise GraphInputError(f"color {v!r} is not hashable") from None
    return out, tuple(v for _, v in ids)


def _colors_mapping(colors: Any, labels: tuple) -> dict:
    """``colors=`` as a dict: a mapping (or a pandas Series, by its index) as is, a
    sequence in node order by position."""
    if isinstance(colors, Mapping):
        return dict(colors)
    if hasattr(colors, "items") and hasattr(colors, "index"):  # pandas Series
        return dict(colors.items())
    if isinstance(colors, str | bytes) or not isinstance(colors, list | tuple | np.ndarray):
        raise GraphInputError(
            "`colors` must be a mapping node -> color or a sequence in node order, "
            f"got {type(colors).__name__}"
        )
    if len(colors) != len(labels):
        raise GraphInputError(
            f"`colors` has {len(colors)} entries for {len(labels)} nodes (a sequence is "
            "taken in node order)"
        )
    return dict(zip(labels, list(colors), strict=True))


def as_network(
    graph: Any,
    *,
    color_attr: str | None = "color",
    colors: Mapping[Hashable, Hashable] | Iterable[Hashable] | None = None,
) -> Network:
    """Normalise a graph into a :class:`Network` (the one door of every public function).

    Parameters
    ----------
    graph : Network or networkx.Graph / DiGraph / MultiGraph / MultiDiGraph
        The network. A :class:`Network` is returned as is unless ``colors`` is given.
    color_attr : str or None, default "color"
        Node attribute holding the color; ``None`` ignores the graph's own colors (the
        design functions, which choose the colors themselves, read graphs this way).
    colors : mapping, sequence or pandas Series, optional
        ``node -> color`` (a sequence: one color per node, in node order); overrides the
        attribute. Must name only existing nodes and cover all of them (or, together with
        the attribute, leave none uncolored).

    Raises
    ------
    GraphInputError
        Empty graph, a node without a color while others have one, unknown nodes in
        ``colors``, or an object that is not a graph.

    Examples
    --------
    >>> import networkx as nx
    >>> net = as_network(nx.path_graph(3))
    >>> net.n, net.n_colors, net.in_neighbors(1).tolist()
    (3, 1, [0, 2])
    """
    if isinstance(graph, Network):
        if color_attr is None and colors is None:
            return graph.with_coloring(np.zeros(graph.n, dtype=np.int64))
        if colors is None:
            return graph
        colors = _colors_mapping(colors, graph.labels)
        return graph.with_coloring({**graph.coloring(), **colors})
    if not isinstance(graph, nx.Graph):
        raise GraphInputError(
            f"expected a networkx graph or rescon.Network, got {type(graph).__name__}"
        )
    labels = tuple(graph.nodes)
    n = len(labels)
    if n == 0:
        raise GraphInputError("the graph is empty (no nodes)")
    if colors is not None:
        colors = _colors_mapping(colors, labels)
    index = {lab: i for i, lab in enumerate(labels)}
    directed = graph.is_directed()

    if colors is not None:
        unknown = [k for k in colors if k not in index]
        if unknown:
            raise GraphInputError(f"colors name unknown node {unknown[0]!r}")
    values: list = []
    have = 0
    first_missing = None
    for lab in labels:
        if colors is not None and lab in colors:
            c = colors[lab]
        else:
            c = None if color_attr is None else graph.nodes[lab].get(color_attr)
        if _is_missing(c):
            first_missing = lab if first_missing is None else first_missing
        else:
            have += 1
        values.append(c)
    if have == 0:
        values = [DEFAULT_COLOR] * n
    elif first_missing is not None:
        raise GraphInputError(
            f"node {first_missing!r} has no color ({color_attr!r}) while {have} other nodes have one"
        )
    col, color_labels = _encode_colors(values, labels)

    notes = []
    if have == 0 and color_attr not in (None, "color") and colors is None:
        # most likely a misspelt attribute: say so rather than answer for one color
        notes.append(f"no node has the attribute {color_attr!r}: read as one color")
    in_sets: list[set[int]] = [set() for _ in range(n)]
    loops = 0
    parallel = 0
    seen_pairs = 0
    for u, v in graph.edges():
        iu, iv = index[u], index[v]
        if iu == iv:
            loops += 1
            continue
        seen_pairs += 1
        before = len(in_sets[iv])
        in_sets[iv].add(iu)
        if not directed:
            in_sets[iu].add(iv)
        if len(in_sets[iv]) == before:
            parallel += 1
    if loops:
        notes.append(f"ignored {loops} self-loop(s)")
    if parallel:
        notes.append(f"ignored {parallel} duplicate edge(s)")
    indptr = np.zeros(n + 1, dtype=np.int64)
    np.cumsum([len(s) for s in in_sets], out=indptr[1:])
    indices = np.fromiter(
        (j for s in in_sets for j in sorted(s)), dtype=np.int32, count=int(indptr[-1])
    )
    n_edges = int(indptr[-1]) if directed else int(indptr[-1]) // 2
    return Network(
        labels=labels,
        indptr=indptr,
        indices=indices,
        colors=col,
        color_labels=color_labels,
        directed=directed,
        n_edges=n_edges,
        notes=tuple(notes),
        _index=index,
    )


def network_of(graph: Any, color_attr: str | None = "color") -> Network:
    """:func:`as_network` for the analysis entry points (robustness, simulation, design).

    A :class:`Network` holds the colors it was built with, so a ``color_attr`` other than
    the default cannot apply to it: refused, where it used to be ignored (a simulation
    then checked and ran the adversaries under the wrong attribute).
    """
    if isinstance(graph, Network) and color_attr not in ("color", None):
        raise GraphInputError(
            f"color_attr={color_attr!r} reads a networkx graph's node attribute, but a "
            "rescon.Network already holds its colors; build it with "
            f"as_network(G, color_attr={color_attr!r}) (or read_graph(..., "
            f"color_attr={color_attr!r})) and leave color_attr out here"
        )
    return as_network(graph, color_attr=color_attr)
