"""Graph files: read and write networks (graph + coloring) in common formats.

Formats
-------
============ =============================== ==============================================
format       extensions                      notes
============ =============================== ==============================================
``graphml``  ``.graphml``, ``.xml``          parsed through :mod:`defusedxml`: entity
                                             declarations (billion laughs) and external
                                             entities are refused, never expanded. Node ids
                                             are strings; typed ``<data>`` (int, double...)
                                             keeps its type, so a ``color`` key of type
                                             ``long`` gives int colors. A nested graph is
                                             refused unless its node is a yEd group; a
                                             group without edges of its own is a
                                             container, not a node (dropped, with a note).
``gml``      ``.gml``                        node labels are the ``label`` attributes when
                                             every node has one (GML writes them as
                                             strings) and no two repeat, else the integer
                                             ``id``\\ s (with a note).
``json``     ``.json``                       networkx node-link JSON (``"edges"`` or the
                                             older ``"links"`` key). Ids keep their JSON
                                             type; a list id (or color) becomes a tuple.
``edgelist`` ``.edgelist``, ``.edges``,      one ``u v`` per line (``u,v`` in ``.csv``),
             ``.txt``, ``.tsv``, ``.csv``    ``#`` starts a comment (so does a ``%`` at the
                                             start of a line), a line with one token
                                             declares an isolated node, further columns
                                             (weights) are ignored. Labels are strings;
                                             an empty CSV cell (``,c``) is an error. A
                                             ``.tsv`` whose lines all use tabs is split
                                             at the tabs (cells may hold spaces).
                                             ``u v`` means ``u -> v`` when directed.
                                             A ``.csv`` header ``source,target`` is
                                             skipped (``u,v``, ``from,to``... too,
                                             unless a cell is a node further down);
                                             ``target,source`` (also
                                             ``to,from``, ``dst,src``) reads each row
                                             as the edge second -> first.
============ =============================== ==============================================

The format comes from the file extension unless ``fmt=`` is given (``fmt="csv"``: a comma
edge list whatever the extension); a file with an unknown extension is read as GraphML
when it starts with ``<``, since :func:`write_graph` writes GraphML there. Node labels are kept as
the reader produces them and never renumbered; the readers above are the only coercions
(GraphML and edge lists give strings, GML gives its labels).

Colors
------
The color of a node is its ``color`` node attribute (``color_attr=`` picks another one), or
comes from a separate colors file: a JSON object ``{"node": color, ...}`` or a two-column CSV
``node,color`` (an optional header row is recognised when its first cell is one of ``node``,
``id``, ``label``, ``name``, ``vertex`` and that cell is not a node of the graph). The colors
file overrides the attribute node by node. JSON object keys and CSV cells are strings, so a
key that is not a node label as such is matched against ``str(label)`` (an int GML or JSON
id ``3`` is found by the key ``"3"``; a key that several labels print as, such as the int 1
and the string "1", is an error); a key matching no node is an error naming the node and
the file. A CSV color is text, so where the graph's own colors are numbers a CSV cell
``2`` is the graph's color ``2`` (or ``2.0``); a JSON color keeps its type unless it prints
as exactly one of the graph's colors (``"2"`` for the color ``2``), which it then is. A GraphML
``<key>`` default colors the nodes without their own ``<data>`` (an empty ``<data/>`` of a
numeric or boolean key counts as none). A graph without any color is a one-color network.

Self-loops and duplicate edges are ignored; :attr:`rescon.Network.notes` says how many,
and also names nodes a GraphML or JSON file declares twice (when the declarations agree;
two values for one attribute are an error) or uses in an edge undeclared.

Writing is atomic: the file is written to a temporary file in the same directory and moved
into place with :func:`os.replace`, so an interrupted write never leaves a truncated file.
"""

from __future__ import annotations

import contextlib
import csv
import errno
import io as _io
import json
import math
import os
import re
import stat
import sys
import tempfile
import warnings
from collections.abc import Hashable, Iterable, Mapping
from dataclasses import replace
from pathlib import Path
from typing import Any

from rescon._checks import json_keys_once
from rescon._labels import unstable_text
from rescon.errors import GraphInputError, refuse_deep_nesting

__all__ = [
    "FORMATS",
    "atomic_write",
    "check_output_path",
    "output_format",
    "read_colors",
    "read_graph",
    "write_colors",
    "write_graph",
]

#: format name -> file extensions recognised for it (first one = canonical).
FORMATS: dict[str, tuple[str, ...]] = {
    "graphml": (".graphml", ".xml"),
    "gml": (".gml",),
    "json": (".json",),
    "edgelist": (".edgelist", ".edges", ".txt", ".tsv", ".csv"),
}

_FMT_ALIASES = {"node-link": "json", "nodelink": "json", "edges": "edgelist", "csv": "edgelist"}

#: first-cell values that mark a header row in a colors CSV
_NODE_HEADER_WORDS = frozenset({"node", "nodes", "id", "label", "name", "vertex"})

#: edge-list header pairs recognised in ``.csv`` edge lists
_EDGE_HEADERS = frozenset(
    {("source", "target"), ("u", "v"), ("from", "to"), ("src", "dst"), ("node1", "node2")}
)
#: the named headers the other way round ("target,source"): the sender is the second
#: column, so each row is read as the edge second -> first ("v,u" stays an edge: a pair
#: of one-letter labels is as likely a first edge as a header)
_REVERSED_EDGE_HEADERS = frozenset({("target", "source"), ("to", "from"), ("dst", "src")})

# An edge-list comment that records the direction, written by write_graph so that a round
# trip keeps it; read only when directed= is not given.
_DIRECTED_MARK = re.compile(r"^#\s*rescon:\s*directed\s*=\s*(true|false)\s*$", re.IGNORECASE)


# ---------------------------------------------------------------------------- format choice
def _fmt_list() -> str:
    listed = ", ".join(f"{name} ({' '.join(ext)})" for name, ext in FORMATS.items())
    return f"{listed}, csv (a comma edge list, any extension)"


def _resolve_format(path: Path, fmt: str | None) -> str:
    if fmt is not None:
        key = str(fmt).lower()
        key = _FMT_ALIASES.get(key, key)
        if key not in FORMATS:
            raise GraphInputError(f"unknown graph format {fmt!r}; valid formats: {_fmt_list()}")
        return key
    suffix = path.suffix.lower()
    for name, exts in FORMATS.items():
        if suffix in exts:
            return name
    raise GraphInputError(
        f"{path}: cannot tell the graph format from the extension {suffix or '(none)'!r}; "
        f"valid formats: {_fmt_list()} (or pass fmt= / --format)"
    )


def _looks_like_xml(data: bytes) -> bool:
    return data[:512].lstrip(b"\xef\xbb\xbf \t\r\n").startswith(b"<")


def _is_csv(path: Path, fmt: str | None) -> bool:
    """Comma-separated edge list: ``fmt="csv"`` or a ``.csv`` file."""
    return (fmt is not None and str(fmt).lower() == "csv") or path.suffix.lower() == ".csv"


def _read_bytes(path: Path, what: str) -> bytes:
    try:
        return path.read_bytes()
    except FileNotFoundError:
        raise GraphInputError(f"{what} {str(path)!r} not found") from None
    except IsADirectoryError:
        raise GraphInputError(f"{what} {str(path)!r} is a directory, not a file") from None
    except OSError as exc:
        raise GraphInputError(f"cannot read {what} {str(path)!r}: {exc.strerror or exc}") from None


def _decode(data: bytes, path: Path, what: str) -> str:
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise GraphInputError(f"{what} {str(path)!r} is not UTF-8 text: {exc.reason}") from None


# ---------------------------------------------------------------------------- readers
def _element(el) -> str:
    """A GraphML element as an error names it: ``node 'a'``, ``edge ('a', 'b')``."""
    tag = el.tag.rsplit("}", 1)[-1]
    if el.get("id") is None and tag == "edge":
        return f"edge ({el.get('source')!r}, {el.get('target')!r})"
    return f"{tag} {el.get('id')!r}"


def _read_graphml(data: bytes, path: Path):
    import defusedxml.ElementTree as DET
    from defusedxml import DefusedXmlException
    from networkx.readwrite.graphml import GraphMLReader

    try:
        # A plain DOCTYPE is tolerated (some tools write one); any entity declaration
        # (billion laughs) or external entity/DTD reference is refused before expansion.
        root = DET.fromstring(data, forbid_dtd=False, forbid_entities=True, forbid_external=True)
    except DefusedXmlException as exc:
        raise GraphInputError(
            f"{path}: refused unsafe GraphML ({type(exc).__name__}: entity declarations and "
            "external references are not allowed in graph files)"
        ) from None
    except DET.ParseError as exc:
        raise GraphInputError(f"{path}: not well-formed XML: {exc}") from None

    class _TreeReader(GraphMLReader):
        """networkx's GraphML reader fed with the already (safely) parsed tree."""

        def read_tree(self, tree):
            keys, defaults = self.find_graphml_keys(tree)
            self.keys, self.key_defaults = keys, defaults  # for the declaration checks
            return [
                self.make_graph(g, keys, defaults)
                for g in tree.findall(f"{{{self.NS_GRAPHML}}}graph")
            ]

        def decode_data_elements(self, graphml_keys, obj_xml):
            # networkx keeps the last of two <data> of one key: a node with two colors
            # would silently get the second
            seen: dict = {}
            for el in obj_xml.findall(f"{{{self.NS_GRAPHML}}}data"):
                k, text = el.get("key"), (el.text or "").strip()
                if k in seen and seen[k] != text:
                    name = graphml_keys.get(k, {}).get("name", k)
                    raise GraphInputError(
                        f"{path}: {_element(obj_xml)} has two values for {name!r}: "
                        f"{seen[k]!r} and {text!r}"
                    )
                seen[k] = text
            try:
                data = super().decode_data_elements(graphml_keys, obj_xml)
            except (KeyError, ValueError, TypeError) as exc:
                # networkx says only KeyError('maybe') for a boolean key holding "maybe"
                raise GraphInputError(
                    f"{path}: {_element(obj_xml)}: a <data> value does not fit its key's "
                    f"attr.type ({exc})"
                ) from None
            # networkx reads an empty <data> as "" whatever the key's type: for an int,
            # double or boolean key that is no value (a node without a color, or the key's
            # <default>), not a color "" of its own next to the numbers
            for el in obj_xml.findall(f"{{{self.NS_GRAPHML}}}data"):
                key = graphml_keys.get(el.get("key"), {})
                empty = el.text is None and len(el) == 0
                if empty and key.get("type") is not str and data.get(key.get("name")) == "":
                    del data[key["name"]]
            return data

    import networkx as nx

    # networkx reads a missing endpoint as the node "None" (str(None)), which would only
    # show up in a note on undeclared endpoints
    ns = GraphMLReader.NS_GRAPHML
    first = root.find(f"{{{ns}}}graph")
    for k, ed in enumerate([] if first is None else first.iter(f"{{{ns}}}edge")):
        for end, other in (("source", "target"), ("target", "source")):
            if ed.get(end) is None:
                known = f" ({other} {ed.get(other)!r})" if ed.get(other) is not None else ""
                raise GraphInputError(
                    f"{path}: edge #{k}{known} of the GraphML file has no '{end}'"
                )
    for nd in [] if first is None else first.iter(f"{{{ns}}}node"):
        if nd.find(f"{{{ns}}}graph") is not None and nd.get("yfiles.foldertype") != "group":
            # networkx reads the nodes and edges inside a nested graph only for yEd groups:
            # those of any other (a yEd folder included) would be dropped without a word
            raise GraphInputError(
                f"{path}: node {nd.get('id')!r} holds a nested graph, which is only read for "
                "yEd group nodes; flatten the file (or make it a group)"
            )
    # force_multigraph keeps parallel edges so that as_network can count them in its note
    reader = _TreeReader(node_type=str, force_multigraph=True)
    try:
        # networkx warns (two lines of Python on stderr) for a <key> without attr.type;
        # the file is fine, so that becomes a note on the network
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            graphs = reader.read_tree(root)
    except GraphInputError:
        raise
    except (nx.NetworkXError, ValueError, KeyError, TypeError) as exc:
        raise GraphInputError(f"{path}: invalid GraphML: {exc}") from None
    except AttributeError:
        # networkx calls .lower() on the text of an empty boolean <default></default>
        raise GraphInputError(
            f"{path}: invalid GraphML: a boolean <key> has an empty <default>"
        ) from None
    if not graphs:
        raise GraphInputError(f"{path}: no <graph> element in the GraphML file")
    if first is not None and first.get("edgedefault") not in (None, "directed", "undirected"):
        # networkx reads any other value (even "Directed") as undirected
        raise GraphInputError(
            f"{path}: edgedefault must be 'directed' or 'undirected', "
            f"got {first.get('edgedefault')!r}"
        )
    # a <key> <default> (for="node" or "all") is the value of every node without its own
    # <data> (GraphML spec); networkx only records the for="node" ones, in node_default
    keys, key_defaults = reader.keys, reader.key_defaults
    node_defaults = {
        keys[k]["name"]: v for k, v in key_defaults.items() if keys[k]["for"] in ("node", "all")
    }
    elems = [] if first is None else list(first.iter(f"{{{reader.NS_GRAPHML}}}node"))
    decls = []
    for k, nd in enumerate(elems):
        if nd.get("id") is None:
            raise GraphInputError(f"{path}: node #{k} of the GraphML file has no 'id'")
        try:
            attrs = {**node_defaults, **reader.decode_data_elements(keys, nd)}
        except GraphInputError:
            raise
        except (nx.NetworkXError, ValueError, KeyError, TypeError) as exc:
            raise GraphInputError(f"{path}: invalid GraphML: {exc}") from None
        decls.append((nd.get("id"), attrs))
    _refuse_conflicts(decls, path)
    for name, value in node_defaults.items():
        for _, attrs_of in graphs[0].nodes(data=True):
            attrs_of.setdefault(name, value)
    notes = _declaration_notes(graphs[0], [i for i, _ in decls])
    untyped = []
    for w in caught:
        m = re.fullmatch(r"No key type for id (.*)\. Using string", str(w.message))
        if m is None:
            warnings.warn(w.message, w.category, stacklevel=2)
        elif m.group(1) not in untyped:
            untyped.append(m.group(1))
    if untyped:
        notes.append(
            f"GraphML key(s) {', '.join(map(repr, untyped))} declare no attr.type: their "
            "values were read as text"
        )
    if len(graphs) > 1:
        notes.append("read the first of several graphs in the file")
    g = graphs[0]
    groups = [
        nd.get("id")
        for nd in ([] if first is None else first.iter(f"{{{ns}}}node"))
        if nd.find(f"{{{ns}}}graph") is not None
    ]
    # a yEd group is a box drawn around its nodes, which networkx reads as a node too: as
    # an isolated extra node it broke every robustness figure (a triangle in a group read
    # as not even 1-robust). A group with edges of its own is a node the file means
    bare = [v for v in groups if v in g and g.degree(v) == 0]
    g.remove_nodes_from(bare)
    if bare:
        notes.append(
            f"{len(bare)} yEd group node(s) without edges of their own are containers, not "
            f"nodes: dropped (e.g. {bare[0]!r}); their member nodes are kept"
        )
    linked = [v for v in groups if v in g]
    if linked:
        notes.append(
            f"{len(linked)} yEd group node(s) with edges of their own kept as nodes "
            f"(e.g. {linked[0]!r})"
        )
    return g, notes


def _refuse_conflicts(decls: list[tuple[Any, dict]], path: Path) -> None:
    """Refuse two declarations of one node that give one attribute two values (say, two
    colors), and ids that differ in the file but are one node in Python (``1``, ``1.0`` and
    ``true``): merging them would keep one side's value silently. ``decls`` holds each
    declaration's parsed attributes (defaults included); a declaration that leaves an
    attribute out does not disagree with one that sets it."""
    first: dict[Any, tuple[Any, dict]] = {}
    for i, data in decls:
        try:
            hash(i)
        except TypeError:
            raise GraphInputError(f"{path}: the node id {i!r} is not a usable label") from None
        if i not in first:
            first[i] = (i, dict(data))
            continue
        j, before = first[i]
        if type(j) is not type(i) or repr(j) != repr(i):
            raise GraphInputError(
                f"{path}: the node ids {j!r} and {i!r} would be one node; use distinct labels"
            )
        for name in before.keys() & data.keys():
            a, b = before[name], data[name]
            both_nan = isinstance(a, float) and isinstance(b, float) and a != a and b != b
            if a != b and not both_nan:
                raise GraphInputError(
                    f"{path}: node {i!r} is declared twice with different {name!r} values "
                    f"({a!r} and {b!r})"
                )
        before.update(data)


def _declaration_notes(g, ids: list) -> list[str]:
    """Notes on nodes declared twice, or used by an edge without a declaration (the
    readers accept both, as networkx does; the output should still say so)."""
    notes = []
    seen: set = set()
    twice = []
    for i in ids:
        if i in seen:
            twice.append(i)
        seen.add(i)
    if twice:
        notes.append(f"{len(twice)} node id(s) declared more than once, merged (e.g. {twice[0]!r})")
    extra = [v for v in g.nodes if v not in seen]
    if extra:
        notes.append(
            f"{len(extra)} edge endpoint(s) not declared as nodes, added (e.g. {extra[0]!r})"
        )
    return notes


_GML_TOKEN = re.compile(r'"[^"]*"|\[|\]|[^\s\[\]"]+')


def _gml_graph_key(text: str, key: str) -> str | None:
    """The raw value of ``key`` directly inside the top ``graph [ ... ]`` (not a node's or
    an edge's attribute of that name), or None. GML is ``key value`` pairs, a value being a
    token or a ``[ ... ]`` list."""
    tokens = _GML_TOKEN.findall(text)
    depth, expect_key = 0, True
    for k, tok in enumerate(tokens):
        if tok in ("[", "]"):
            depth += 1 if tok == "[" else -1
            expect_key = True
        elif depth == 1 and expect_key:
            if tok == key and k + 1 < len(tokens):
                return tokens[k + 1]
            expect_key = False
        elif depth == 1:
            expect_key = True
    return None


def _gml_not_a_list(path: Path) -> str:
    # networkx calls .pop() on the graph, a node or an edge given as a value ("edge 5")
    return f"{path}: invalid GML: a graph, node or edge is a single value, not a [ ... ] list"


def _read_gml(text: str, path: Path):
    import networkx as nx

    notes: list[str] = []
    flag = _gml_graph_key(text, "directed")
    if flag is not None and flag not in ("0", "1"):
        # networkx takes any value it can read as true ("0" in quotes included)
        raise GraphInputError(f"{path}: GML 'directed' must be 0 or 1, got {flag}")

    def parse(src: str, label: str):
        return nx.parse_gml(src.splitlines(), label=label)

    label = "label"
    why = "nodes without labels"
    try:
        try:
            g = parse(text, label)
        except nx.NetworkXError as exc:
            msg = str(exc)
            repeated = msg.startswith("node label") and msg.endswith("is duplicated")
            if "has no 'label' attribute" not in msg and not repeated:
                raise
            if repeated:
                # labels that do not tell nodes apart (yEd writes label "" for unnamed
                # nodes) cannot name them; the ids do, as when labels are missing
                why = f"node labels repeat ({msg.removeprefix('node label ').split(' is ')[0]})"
            # set before parsing again: if that parse fails on a duplicate edge, the
            # multigraph retry below must key the nodes by their ids too
            label = "id"
            g = parse(text, label)
    except nx.NetworkXError as exc:
        if "is duplicated" in str(exc) and str(exc).startswith("edge"):
            # networkx refuses parallel edges in a non-multigraph file; read it as a
            # multigraph instead so that duplicates are ignored with a note like elsewhere.
            text2 = re.sub(r"\bmultigraph\s+0\b", "", text)
            text2 = re.sub(r"\bgraph\s*\[", "graph [ multigraph 1 ", text2, count=1)
            try:
                g = parse(text2, label)
            except (nx.NetworkXError, ValueError, TypeError) as exc2:
                raise GraphInputError(f"{path}: invalid GML: {exc2}") from None
            except AttributeError:
                raise GraphInputError(_gml_not_a_list(path)) from None
        else:
            raise GraphInputError(f"{path}: invalid GML: {exc}") from None
    except (ValueError, TypeError) as exc:
        raise GraphInputError(f"{path}: invalid GML: {exc}") from None
    except AttributeError:
        raise GraphInputError(_gml_not_a_list(path)) from None
    if label == "id":
        notes.append(f"GML {why}: used the node ids")
    return g, notes


def _hashable(x: Any) -> Any:
    if isinstance(x, list):
        return tuple(_hashable(y) for y in x)
    return x


def _read_json(text: str, path: Path):
    import networkx as nx

    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise GraphInputError(f"{path}: invalid JSON: {exc}") from None
    if not isinstance(data, dict) or "nodes" not in data:
        raise GraphInputError(
            f"{path}: not networkx node-link JSON (expected an object with a 'nodes' list)"
        )
    data = dict(data)
    flag = data.get("directed")
    if not (flag is None or isinstance(flag, bool) or (isinstance(flag, int) and flag in (0, 1))):
        # networkx would take any truthy value ("false", "no") as directed
        raise GraphInputError(f"{path}: 'directed' must be true or false, got {flag!r}")
    for i, nd in enumerate(data["nodes"] if isinstance(data["nodes"], list) else [None]):
        if not isinstance(nd, dict) or "id" not in nd:
            # networkx would number such nodes silently; labels must come from the file
            raise GraphInputError(f"{path}: node #{i} of the node-link JSON has no 'id'")
        if isinstance(nd["id"], float) and math.isnan(nd["id"]):
            # NaN != NaN: every mention of it would be a different node
            raise GraphInputError(f"{path}: node #{i} has the id {nd['id']}, not a usable label")
    _refuse_conflicts(
        [(_hashable(nd["id"]), {k: v for k, v in nd.items() if k != "id"}) for nd in data["nodes"]],
        path,
    )
    if "adjacency" in data and "edges" not in data and "links" not in data:
        # networkx's adjacency JSON has a node list too: read as node-link, its edges
        # would be lost (isolated nodes, without a word)
        raise GraphInputError(
            f"{path}: networkx adjacency JSON (an 'adjacency' key, no 'edges'), not "
            "node-link JSON; convert it with networkx.node_link_data"
        )
    edges_key = "links" if "links" in data and "edges" not in data else "edges"
    data.setdefault(edges_key, [])
    try:
        # JSON has no tuples: turn lists back into tuples so that ids can be node labels
        # and colors (written from tuples) color labels
        data["nodes"] = [{k: _hashable(v) for k, v in nd.items()} for nd in data["nodes"]]
        data[edges_key] = [
            {**e, "source": _hashable(e.get("source")), "target": _hashable(e.get("target"))}
            if isinstance(e, dict)
            else e
            for e in data[edges_key]
        ]
        # always a multigraph so that as_network sees (and notes) duplicate edges
        data["multigraph"] = True
        g = nx.node_link_graph(data, edges=edges_key)
    except (KeyError, TypeError, ValueError, AttributeError, nx.NetworkXError) as exc:
        raise GraphInputError(f"{path}: invalid node-link JSON: {exc!r}") from None
    ids = [nd["id"] for nd in data["nodes"]]
    return g, _declaration_notes(g, ids)


_OTHER_FORMATS = (
    (re.compile(r"<(?:\?xml|graphml|!DOCTYPE)", re.I), "GraphML/XML", "graphml"),
    (re.compile(r'\{\s*"'), "JSON", "json"),
    # igraph, yEd and Cytoscape write Creator / Version lines before the graph
    (re.compile(r"(?:(?:Creator|Version|comment)\b[^\n]*\n\s*)*graph\s*\["), "GML", "gml"),
)


def _other_format(text: str) -> tuple[str, str] | None:
    """``(name, fmt)`` of the format the text starts like, if it is not an edge list."""
    head = text.lstrip("\ufeff \t\r\n")
    for pattern, name, fmt in _OTHER_FORMATS:
        if pattern.match(head):
            return name, fmt
    return None


def _refuse_other_format(text: str, path: Path) -> None:
    """An edge list does not start like an XML, JSON or GML document: such a file under an
    edge-list extension would otherwise be read as an edge list of its tokens. Only used
    when the format came from the extension (``fmt="edgelist"`` reads the file as asked,
    with a note)."""
    other = _other_format(text)
    if other is not None:
        name, fmt = other
        raise GraphInputError(
            f"{path}: the file looks like {name}, not an edge list; rename it with the "
            f"right extension or pass --format {fmt} (fmt={fmt!r})"
        )


def _read_edgelist(
    text: str, path: Path, *, directed: bool | None, csv_style: bool, sniff: bool = True
):
    import networkx as nx

    if sniff:
        _refuse_other_format(text, path)
    notes: list[str] = []
    other = None if sniff else _other_format(text)
    if other is not None:
        notes.append(
            f"the file looks like {other[0]} but was read as an edge list, as asked; "
            f"--format {other[1]} (fmt={other[1]!r}) reads it as {other[0]}"
        )
    nodes: list[str] = []
    edges: list[tuple[str, str]] = []
    extra_cols = 0
    percent = 0
    mark: bool | None = None
    comma_line: tuple[int, str] | None = None  # first one-token line holding a comma

    inner_hash: tuple[int, str] | None = None  # (line, label): the first with a '#' inside

    def body_of(line: str, lineno: int) -> str:
        nonlocal percent, inner_hash
        stripped = line.lstrip()
        if stripped.startswith("%"):
            # KONECT and networkrepository comment lines: read as edges, "% 1234 567" was
            # the edge % -- 1234, a node too many (and Matrix Market adds its size line)
            if stripped.startswith("%%MatrixMarket"):
                raise GraphInputError(
                    f"{path}: a Matrix Market file, not an edge list (its size line would "
                    "be read as an edge); convert it, e.g. with scipy.io.mmread and "
                    "networkx.from_scipy_sparse_array"
                )
            percent += 1
            return ""
        # a comment starts at a '#' at the start of the line or after a space or tab, as in
        # colors files: cutting at any '#' read the edge "n#1 n#2" as the self-loop n -- n
        body = _strip_csv_comment(line) if csv_style else _strip_comment(line)
        if "#" in body and inner_hash is None:
            inner_hash = (lineno, next(t for t in re.split(r"[\s,]+", body) if "#" in t))
        return body

    swap = False  # a reversed header: each row is the edge second -> first
    spaced: tuple[int, str] | None = None  # a tab-separated cell holding a space
    bodies = []  # (line number, text without its comment) of the lines that hold any
    for lineno, line in enumerate(text.splitlines(), 1):
        m = _DIRECTED_MARK.match(line.strip())
        if m:
            mark = m.group(1).lower() == "true"
        body = body_of(line, lineno)
        if body.strip():
            bodies.append((lineno, body))
    if csv_style:
        rows = [(lineno, next(csv.reader([body]))) for lineno, body in bodies]
        if rows:
            first = tuple(c.strip().lower() for c in rows[0][1][:2])
            # "source,target" is always the header (write_graph puts it above a first edge
            # that may be named so); another header word that is also a node further down
            # ("u,v" over "v,w") makes the row a first edge: dropping it lost the node u
            # without a word
            if first != ("source", "target") and (
                first in _EDGE_HEADERS or first in _REVERSED_EDGE_HEADERS
            ):
                cells = {c.strip() for c in rows[0][1][:2]}
                later = {c.strip() for _, row in rows[1:] for c in row[:2]}
                if cells & later:
                    ln0 = rows[0][0]
                    notes.append(
                        f"line {ln0}: '{','.join(rows[0][1][:2])}' could be a header, but "
                        f"{sorted(cells & later)[0]!r} is a node of the list: read as an edge"
                    )
                    first = ("",)
            if first in _EDGE_HEADERS:
                if first != ("source", "target"):
                    # rescon writes source,target; any other header word is worth a line
                    notes.append(
                        f"line {rows[0][0]}: '{','.join(rows[0][1][:2])}' read as a header "
                        "row, not an edge"
                    )
                rows = rows[1:]
            elif first in _REVERSED_EDGE_HEADERS:
                # a "target,source" header names the columns the other way round: read
                # each row as the edge second -> first (as a row under "source,target"
                # reads first -> second) rather than the header as an edge and every
                # edge of a directed list reversed
                swap = True
                ln0, row0 = rows[0]
                notes.append(
                    f"line {ln0}: header '{row0[0].strip()},{row0[1].strip()}' names the "
                    "columns in reverse order: each row is read as the edge from its "
                    "second column to its first"
                )
                rows = rows[1:]

        def csv_tokens():
            for ln, row in rows:
                cells = [c.strip() for c in row]
                for col, cell in enumerate(cells[:2], 1):
                    if not cell:
                        # ",c" is no isolated node c: the row lost its other endpoint
                        raise GraphInputError(
                            f"{path}: line {ln}: column {col} is empty; an empty label is "
                            "not a node (a line with one label declares an isolated node)"
                        )
                # empty extra columns ("a,b,") are no weights worth a note
                yield ln, cells[:2] + [c for c in cells[2:] if c]

        tokens_iter = csv_tokens()
    else:
        # a .tsv whose lines of two columns all separate them by tabs: a cell may hold
        # spaces ("New York<TAB>Boston" was the edge New - York, Boston a weight). Only
        # for .tsv, whose name promises tabs: elsewhere "1 2<TAB>0.5" is an edge 1 - 2
        by_tab = (
            path.suffix.lower() == ".tsv"
            and any("\t" in b for _, b in bodies)
            and all("\t" in b or len(b.split()) < 2 for _, b in bodies)
        )

        def gen():
            nonlocal spaced
            for lineno, body in bodies:
                cells = [c.strip() for c in body.split("\t") if c.strip()]
                if spaced is None and "\t" in body and any(len(c.split()) > 1 for c in cells[:2]):
                    spaced = (lineno, next(c for c in cells[:2] if len(c.split()) > 1))
                yield lineno, cells if by_tab else body.split()

        tokens_iter = gen()
    for lineno, toks in tokens_iter:
        if not toks:
            continue
        if not csv_style and not edges and len(toks) >= 2:
            pair = (toks[0].lower(), toks[1].lower())
            if (pair in _EDGE_HEADERS and pair != ("u", "v")) or pair in _REVERSED_EDGE_HEADERS:
                # read as an edge, as documented (a whitespace list has no header row),
                # but a header there adds two nodes that are not in the network
                note = (
                    f"line {lineno} '{toks[0]} {toks[1]}' was read as an edge; if it is a "
                    "header, delete it (only .csv edge lists take a header row)"
                )
                if pair in _REVERSED_EDGE_HEADERS:
                    # and every 'u v' line is u -> v, whatever the header says
                    note += "; each line 'u v' is the edge u -> v, so a list under this header is read reversed"
                notes.append(note)
        # node order = order of first appearance in the file, so outputs follow the file
        nodes.extend(toks[:2])
        if len(toks) == 1:
            if comma_line is None and not csv_style and "," in toks[0]:
                comma_line = (lineno, toks[0])
            continue
        if len(toks) > 2:
            extra_cols += 1
        edges.append((toks[1], toks[0]) if swap else (toks[0], toks[1]))
    if not csv_style and not edges and comma_line is not None and mark is None:
        # the mirror case: a comma-separated file under .txt/.edges/.tsv (or --format
        # edgelist) came out as isolated nodes named "a,b", a graph without edges (a file
        # write_graph wrote, with its direction line, holds such nodes on purpose)
        ln, tok = comma_line
        raise GraphInputError(
            f"{path}: line {ln}: {tok!r} has no space or tab; a {path.suffix or 'whitespace'} "
            "edge list is 'u v' per line (for comma-separated lists use .csv, or fmt='csv' / "
            "--format csv)"
        )
    if csv_style and not edges and mark is None:
        for ln, row in rows:
            if len(row) == 1 and any(sep in row[0].strip() for sep in (";", "\t", " ")):
                # every line one cell: a file separated by ';', tabs or spaces came out as
                # isolated nodes named "a;b", a graph without edges
                raise GraphInputError(
                    f"{path}: line {ln}: {row[0].strip()!r} has no comma; a CSV edge list is "
                    "'u,v' per line (for tab- or space-separated lists use .tsv or .txt)"
                )
    if directed is None:
        directed = bool(mark)
    g = nx.MultiDiGraph() if directed else nx.MultiGraph()
    g.add_nodes_from(nodes)
    g.add_edges_from(edges)
    if spaced is not None and by_tab:
        notes.append(
            f"line {spaced[0]}: columns are separated by tabs, so {spaced[1]!r} is one label "
            "(spaces inside a cell are part of it)"
        )
    if extra_cols:
        note = f"ignored extra columns (e.g. weights) on {extra_cols} line(s)"
        if spaced is not None and not by_tab:
            # "New York<TAB>Boston" in a .txt: the columns were split at the space too
            note += (
                f"; line {spaced[0]} separates its columns by tabs: if {spaced[1]!r} is one "
                "label, name the file .tsv"
            )
        notes.append(note)
    if percent:
        notes.append(f"skipped {percent} line(s) starting with '%' as comments")
    if inner_hash is not None:
        ln, tok = inner_hash
        notes.append(
            f"line {ln}: the '#' in {tok!r} is part of the label (a comment starts at a '#' "
            "at the start of a line or after a space or tab; networkx.read_edgelist would "
            "cut the label there)"
        )
    return g, notes


# ---------------------------------------------------------------------------- colors
def read_colors(path: str | os.PathLike, *, nodes: Iterable[Hashable] | None = None) -> dict:
    """Read a colors file: a JSON object ``node -> color`` or a two-column CSV.

    Parameters
    ----------
    path : path-like
        ``.json`` files (or text starting with ``{``) must hold one JSON object;
        anything else is read as CSV
        ``node,color`` rows (blank lines and ``#`` comments skipped: a ``#`` at the start of
        a line or after a space; ``a,#ff0000`` is the color ``#ff0000``). A header row is
        recognised when its first cell is ``node``, ``id``, ``label``, ``name`` or
        ``vertex`` (case-insensitive), unless ``nodes`` is given and contains that cell.
    nodes : iterable, optional
        The graph's node labels, only used to tell a header row from a node named ``id``.

    Returns
    -------
    dict
        ``node -> color`` with string keys (JSON object keys, CSV cells); CSV colors are
        strings, JSON colors keep their type (lists become tuples). :func:`read_graph`
        then matches a color to the graph's own color that prints the same (CSV ``1`` or
        JSON ``"1"`` is the graph's color ``1``).

    Raises
    ------
    GraphInputError
        Missing or unreadable file, invalid (or too deeply nested) JSON, a row without
        exactly two cells, or a node given two different colors; the message names the
        file (and line).
    """
    return _read_colors(path, nodes)[0]


def _strip_comment(line: str) -> str:
    """``line`` of a whitespace edge list without its comment: from a ``#`` at the start or
    after a space or tab (a ``#`` inside a label is text)."""
    if "#" not in line:  # the usual line, at C speed
        return line
    for i, ch in enumerate(line):
        if ch == "#" and (i == 0 or line[i - 1] in " \t"):
            return line[:i]
    return line


def _strip_csv_comment(line: str) -> str:
    """``line`` without its comment: from a ``#`` at the start or after a space or tab,
    outside quotes. A ``#`` that opens a cell (``a,#ff0000``, the usual way to write a
    color) or sits inside one is text: cutting there left the row one cell short."""
    if "#" not in line:  # the usual line, at C speed
        return line
    quoted = False
    for i, ch in enumerate(line):
        if ch == '"':
            quoted = not quoted
        elif ch == "#" and not quoted and (i == 0 or line[i - 1] in " \t"):
            return line[:i]
    return line


def _read_colors(path: str | os.PathLike, nodes: Iterable[Hashable] | None) -> tuple[dict, bool]:
    """:func:`read_colors` and whether the file was CSV (whose colors are text)."""
    p = Path(path)
    text = _decode(_read_bytes(p, "colors file"), p, "colors file")
    if p.suffix.lower() == ".json" or text.lstrip().startswith("{"):
        once = json_keys_once(f"colors file {str(p)!r}", "colors")
        with refuse_deep_nesting(f"colors file {str(p)!r}"):
            try:
                data = json.loads(text, object_pairs_hook=once)
            except json.JSONDecodeError as exc:
                raise GraphInputError(f"colors file {str(p)!r}: invalid JSON: {exc}") from None
            if not isinstance(data, dict):
                raise GraphInputError(
                    f"colors file {str(p)!r}: expected a JSON object node -> color, "
                    f"got {type(data).__name__}"
                )
            out = {}
            for k, v in data.items():
                v = _hashable(v)
                if v is None or isinstance(v, dict):
                    raise GraphInputError(
                        f"colors file {str(p)!r}: node {k!r} has no usable color ({v!r})"
                    )
                out[k] = v
        return out, False
    node_strs = None if nodes is None else {str(x) for x in nodes}
    rows = []
    for lineno, line in enumerate(text.splitlines(), 1):
        body = _strip_csv_comment(line)
        if not body.strip():
            continue
        row = [c.strip() for c in next(csv.reader([body], skipinitialspace=True))]
        while row and row[-1] == "":
            row.pop()
        rows.append((lineno, body, row))
    if rows and rows[0][2] and rows[0][2][0].lower() in _NODE_HEADER_WORDS:
        word = rows[0][2][0]
        # a header, unless the graph has a node of that name; even then, when the node
        # comes again further down (write_colors puts "node,color" above every file)
        if node_strs is None or word not in node_strs or any(r[:1] == [word] for *_, r in rows[1:]):
            rows = rows[1:]
    out = {}
    for lineno, body, row in rows:
        if len(row) != 2 or not row[0] or not row[1]:
            # the row as written: a count of cells misled where empty ones were dropped
            raise GraphInputError(
                f"colors file {str(p)!r} line {lineno}: expected two non-empty cells "
                f"'node,color', got {body.strip()!r}"
            )
        node, color = row
        if node in out and out[node] != color:
            raise GraphInputError(
                f"colors file {str(p)!r} line {lineno}: node {node!r} has two colors "
                f"({out[node]!r} and {color!r})"
            )
        out[node] = color
    return out, True


class LabelMatcher:
    """Find node labels from text keys (colors files, CLI node lists): the key itself when
    it is a label, else the one label that prints as the key; a key that several labels
    print as (the int 1 and the string "1") is an error, never a silent pick.

    ``text=True`` (keys typed on a command line or read from a file, which cannot say
    which of those labels they mean): such a key is an error even when it is itself a
    label."""

    def __init__(self, labels: Iterable[Hashable], *, text: bool = False):
        self.text = text
        self.labels = set(labels)
        self.by_str: dict[str, Any] = {}
        self.clash: set[str] = set()
        for lab in self.labels:
            s = str(lab)
            if s in self.by_str and self.by_str[s] != lab:
                self.clash.add(s)
            self.by_str[s] = lab

    def find(self, key: Any, source: str) -> Any:
        s = str(key)
        try:
            if key in self.labels and not (self.text and s in self.clash):
                return key
        except TypeError:
            pass
        if s in self.clash:
            raise GraphInputError(
                f"{source}: node {key!r} is ambiguous (several node labels print as {s!r})"
            )
        if s in self.by_str:
            return self.by_str[s]
        raise GraphInputError(f"{source}: unknown node {key!r}")


def _align_color_types(g, mapping: dict, color_attr: str) -> dict:
    """A CSV colors file's text ``"1"`` is the graph's own color ``1`` (or ``1.0``) when the
    graph already uses it: a CSV cell is always text, and without this a partial override
    would turn one color into two. (JSON colors: :func:`_align_json_color_types`.)"""
    own: dict[str, Any] = {}
    numeric: dict[float, Any] = {}
    for _, data in g.nodes(data=True):
        c = data.get(color_attr)
        if c is None or isinstance(c, str):
            continue
        own.setdefault(str(c), c)
        if isinstance(c, int | float) and not isinstance(c, bool):
            numeric.setdefault(float(c), c)

    def same(c: Any) -> Any:
        if not isinstance(c, str):
            return c
        if c in own:
            return own[c]
        try:
            return numeric.get(float(c), c)
        except ValueError:
            return c

    return mapping if not own else {v: same(c) for v, c in mapping.items()}


def _align_json_color_types(g, mapping: dict, color_attr: str) -> dict:
    """A JSON colors file's ``"0"`` is the graph's own color ``0`` (and ``0`` its ``"0"``)
    when that text names exactly one of the graph's colors: two colors that print alike
    (``'0'`` and ``0``) are never what a partial override means, and they read as a
    contradiction in every later message. Colors whose text the graph does not use keep
    their JSON type."""
    by_text: dict[str, Any] = {}
    clash: set[str] = set()
    for _, data in g.nodes(data=True):
        c = data.get(color_attr)
        if c is None:
            continue
        t = str(c)
        if t in by_text and (type(by_text[t]) is not type(c) or by_text[t] != c):
            clash.add(t)
        by_text.setdefault(t, c)
    for t in clash:
        del by_text[t]
    if not by_text:
        return mapping
    return {v: by_text.get(str(c), c) for v, c in mapping.items()}


def _match_colors(graph, colors: Mapping, source: str) -> dict:
    """Map colors keys to node labels (see :class:`LabelMatcher`)."""
    # a file's keys are text; a mapping's keys are the caller's own objects
    match = LabelMatcher(graph.nodes, text=source != "colors")
    return {match.find(key, source): color for key, color in colors.items()}


# ---------------------------------------------------------------------------- read_graph
def read_graph(
    path: str | os.PathLike,
    *,
    fmt: str | None = None,
    colors: str | os.PathLike | Mapping[Hashable, Hashable] | None = None,
    color_attr: str | None = "color",
    directed: bool | None = None,
):
    """Read a graph file into a :class:`rescon.Network`.

    Parameters
    ----------
    path : path-like
        The graph file.
    fmt : {"graphml", "gml", "json", "edgelist", "csv"}, optional
        The format; by default from the extension (see the module docstring).
        ``"edgelist"`` is a whitespace ``u v`` list, ``"csv"`` a comma ``u,v`` list.
    colors : path-like or mapping, optional
        A colors file (JSON object or two-column CSV, see :func:`read_colors`) or a mapping
        ``node -> color``. Overrides the node attribute node by node.
    color_attr : str or None, default "color"
        Node attribute holding the color in the graph file; None ignores the file's colors
        (a one-color network, even where only some nodes have a color).
    directed : bool, optional
        Edge lists: whether ``u v`` means the edge ``u -> v`` (default: undirected, unless
        the file carries the ``# rescon: directed=true`` line :func:`write_graph` writes).
        Other formats declare their direction themselves; ``directed=True`` then turns an
        undirected file into the equivalent digraph (both directions), ``directed=False``
        on a directed file is an error.

    Returns
    -------
    rescon.Network
        With the file's labels; ``notes`` records ignored self-loops and duplicate edges.

    Raises
    ------
    GraphInputError
        Missing/unreadable file, unknown format, malformed or unsafe content (a document
        nested too deeply included), an empty graph, a colors file naming an unknown node,
        or a node without a color while others have one. Also ambiguous content: a
        GraphML, JSON or GML document under an edge-list extension (without ``fmt``), a
        direction flag that is not a boolean, two declarations of a node giving one
        attribute two values, ids that are one node in Python (``1`` and ``true``), or a
        GraphML node without an id. Every message names the file.

    Examples
    --------
    >>> from importlib.resources import files
    >>> net = read_graph(files("rescon") / "data" / "example.graphml")
    >>> net.n, net.n_colors
    (8, 3)
    """
    from rescon.network import as_network

    p = Path(path)
    if p.is_dir():
        raise GraphInputError(f"graph file {str(p)!r} is a directory, not a file")
    data = None
    try:
        kind = _resolve_format(p, fmt)
    except GraphInputError:
        if fmt is not None:
            raise
        # write_graph writes GraphML under an unknown extension: read such files back. The
        # file is read once and sniffed in memory: a pipe (/dev/stdin, <(...)) has no
        # extension, and a sniff that opened it again lost its head. A mistyped name ("g"
        # for "g.graphml") is "not found" here, not a format question.
        data = _read_bytes(p, "graph file")
        if not _looks_like_xml(data):
            raise
        kind = "graphml"
    if data is None:
        data = _read_bytes(p, "graph file")
    with refuse_deep_nesting(str(p)):
        if kind == "graphml":
            g, notes = _read_graphml(data, p)
        else:
            text = _decode(data, p, "graph file")
            if kind == "gml":
                g, notes = _read_gml(text, p)
            elif kind == "json":
                g, notes = _read_json(text, p)
            else:
                g, notes = _read_edgelist(
                    text, p, directed=directed, csv_style=_is_csv(p, fmt), sniff=fmt is None
                )
    if kind != "edgelist" and directed is not None and directed != g.is_directed():
        if directed:
            g = g.to_directed()
            notes.append("undirected file read as directed (each edge in both directions)")
        else:
            raise GraphInputError(
                f"{p}: the file holds a directed graph; directed=False cannot undo that"
            )
    if g.number_of_nodes() == 0:
        raise GraphInputError(f"{p}: the graph is empty (no nodes)")

    mapping = None
    source = f"{p}"
    if colors is not None:
        if isinstance(colors, Mapping):
            raw, csource = dict(colors), "colors"
        else:
            raw, is_csv = _read_colors(colors, g.nodes)
            csource = f"colors file {str(colors)!r}"
        mapping = _match_colors(g, raw, csource)
        if not isinstance(colors, Mapping) and color_attr is not None:
            align = _align_color_types if is_csv else _align_json_color_types
            mapping = align(g, mapping, color_attr)
        source = f"{p} (colors from {csource})" if csource != "colors" else source
    try:
        net = as_network(g, color_attr=color_attr, colors=mapping)
    except GraphInputError as exc:
        raise GraphInputError(f"{source}: {exc}") from None
    if mapping is not None and color_attr is not None and len(mapping) < g.number_of_nodes():
        # merged node by node: say so, a partial (or empty) file changed less than it seems
        notes.append(
            f"{'the colors mapping' if csource == 'colors' else csource} gives the colors "
            f"of {len(mapping)} of {g.number_of_nodes()} nodes; "
            f"the others keep the graph's {color_attr!r} attribute"
        )
    if notes:
        net = replace(net, notes=tuple(notes) + net.notes)
    return net


# ---------------------------------------------------------------------------- writers
def check_output_path(path: str | os.PathLike, what: str = "output file") -> None:
    """A one-line error unless a file can be created at ``path``: not a directory, its
    parent directory exists, and :func:`atomic_write` can create its temporary file there
    (tried, then removed), so that a long run does not end in a write error that loses
    its result. Existing devices, pipes and files under /dev or /proc are not tried
    (opening a FIFO would block; atomic_write writes those in place); a new file there is
    created and removed again."""
    p = Path(path)
    if p.is_dir():
        raise GraphInputError(f"{what} {str(p)!r} is a directory, not a file")
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.is_dir():
        if parent.exists():
            raise GraphInputError(f"{what} {str(p)!r}: {str(parent)!r} is not a directory")
        raise GraphInputError(f"{what} {str(p)!r}: directory {str(parent)!r} does not exist")
    real = Path(os.path.realpath(p))
    try:
        st: os.stat_result | None = os.stat(p)
    except FileNotFoundError:
        st = None  # a new file (or a dangling link to one)
    except OSError as exc:  # e.g. a symlink loop
        raise GraphInputError(f"{what} {str(p)!r}: {exc.strerror}") from None
    if st is not None and (not stat.S_ISREG(st.st_mode) or _is_special(p, real)):
        return  # a device, a pipe, /dev/stdout...: written in place, never tried
    if st is None and _is_special(p, real):
        # a new file under /dev or /proc is created in place (atomic_write does not
        # rename there): try creating it
        try:
            with open(p, "xb"):
                pass
        except OSError as exc:
            raise GraphInputError(f"{what} {str(p)!r}: {exc.strerror}") from None
        os.unlink(p)
        return
    directory = real.parent if str(real.parent) else Path(".")
    try:
        fd, tmp = tempfile.mkstemp(dir=directory, prefix=f".{real.name}.", suffix=".tmp")
    except OSError as exc:
        raise GraphInputError(
            f"{what} {str(p)!r}: cannot write in {str(directory)!r} ({exc.strerror})"
        ) from None
    os.close(fd)
    os.unlink(tmp)


def output_format(path: str | os.PathLike, fmt: str | None = None) -> str:
    """The format :func:`write_graph` writes ``path`` in: ``fmt``, else from the extension,
    GraphML when the extension is unknown or absent."""
    p = Path(path)
    if fmt is not None:
        return _resolve_format(p, fmt)
    try:
        return _resolve_format(p, None)
    except GraphInputError:
        return "graphml"


def atomic_write(path: str | os.PathLike, payload: bytes) -> None:
    """Write ``payload`` to ``path`` through a temporary file and ``os.replace``, so that a
    crash never leaves a half-written file. Otherwise as a plain ``open(path, "wb")``
    would: a symlink is written through (its target is replaced, the link stays), our own
    stdout or stderr (``/dev/stdout``, whether a pipe or a redirected file) is written
    through its descriptor after what was printed, any other device, FIFO or path into
    /dev or /proc is written in place, an existing file keeps its mode and a new one gets
    the umask's. A directory at ``path`` is an error naming ``path``, and so is any other
    ``OSError`` with an errno (a full disk, a symlink loop): its ``filename`` is ``path``."""
    try:
        _write_atomically(Path(path), payload)
    except OSError as exc:
        if exc.errno is None:
            raise  # no errno to rebuild it from (and its message says what it says)
        # name the file the caller asked for: not the temporary file beside it or the
        # target of a link, and not nothing (a full disk or device names no file); the
        # errno picks the same subclass (PermissionError, BrokenPipeError, ...)
        raise OSError(exc.errno, exc.strerror, os.fspath(path)) from None


def _write_atomically(path: Path, payload: bytes) -> None:
    try:
        st: os.stat_result | None = os.stat(path)  # follows links, /proc/self/fd/N too
    except FileNotFoundError:
        st = None  # a new file, or a link to one
    if st is not None and stat.S_ISDIR(st.st_mode):
        raise IsADirectoryError(errno.EISDIR, "is a directory, not a file", str(path))
    if st is not None and _to_std_stream(st, payload):
        return
    real = Path(os.path.realpath(path))
    if (st is not None and not stat.S_ISREG(st.st_mode)) or _is_special(path, real):
        # a device or a pipe (/dev/stdout | cat), or a file a shell opened for us
        # (/dev/stdout > f): os.replace would put a new file where it was, or unlink the
        # one the descriptor writes to
        with open(path, "wb") as fh:
            fh.write(payload)
        return
    path = real
    umask = os.umask(0)
    os.umask(umask)
    mode = stat.S_IMODE(st.st_mode) if st is not None else 0o666 & ~umask
    directory = path.parent if str(path.parent) else Path(".")
    fd, tmp = tempfile.mkstemp(dir=directory, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(payload)
            fh.flush()
            os.fsync(fh.fileno())
        # mkstemp creates the file 0600; give it the mode a plain open() would have
        os.chmod(tmp, mode)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def _to_std_stream(st: os.stat_result, payload: bytes) -> bool:
    """Write ``payload`` to our stdout or stderr if ``st`` is the file behind it
    (/dev/stdout, /proc/self/fd/1): through the descriptor, after what was printed."""
    for fd, stream in ((1, sys.stdout), (2, sys.stderr)):
        try:
            fst = os.fstat(fd)
        except OSError:
            continue
        if (st.st_dev, st.st_ino) == (fst.st_dev, fst.st_ino):
            stream.flush()
            view = memoryview(payload)
            while view:
                view = view[os.write(fd, view) :]
            return True
    return False


def _is_special(path: Path, real: Path) -> bool:
    """A path into /dev or /proc (such as /dev/stdout), before or after its links."""
    return any(
        p.is_absolute() and len(p.parts) > 1 and p.parts[1] in ("dev", "proc")
        for p in (path.absolute(), real)
    )


def _tab_separated(path: Path, sep: str) -> bool:
    """A whitespace edge list named .tsv: written with tabs, and read back split at them
    (see :func:`_read_edgelist`), so its labels may hold inner spaces."""
    return sep == " " and path.suffix.lower() == ".tsv"


def _edgelist_token(label: Any, path: Path, sep: str) -> str:
    s = str(label)
    # a CSV cell may hold commas and quotes (csv.writer quotes it), but the reader splits
    # lines first and strips each cell; a .tsv cell may hold spaces, not tabs
    if _tab_separated(path, sep):
        bad = "\t" in s or unstable_text(s)
    else:
        bad = any(c.isspace() for c in s) if sep == " " else unstable_text(s)
    # a leading '%' would make the line a comment when read back
    if (not s) or "#" in s or s.startswith("%") or bad:
        where = "a tab or outer whitespace" if _tab_separated(path, sep) else "whitespace"
        raise GraphInputError(
            f"{path}: node label {label!r} cannot be written to an edge list "
            f"(empty, starts with '%', or contains '#' or {where}); use GraphML or JSON"
        )
    return s


def check_labels_writable(
    labels: Iterable[Any], path: str | os.PathLike, *, fmt: str | None = None
) -> None:
    """Refuse node labels that :func:`write_graph` could not write to ``path`` so that
    they read back as themselves: labels printing alike in a text-label format, and
    labels an edge-list line cannot hold.

    The commands that search before they write (design, grow, augment) call it on the
    input's labels first, so a clash ends the run before the search, not after it.
    """
    p = Path(path)
    kind = output_format(p, fmt)
    if kind == "json":
        return
    sep = "," if _is_csv(p, fmt) else " "
    # these formats store labels as text: two labels printing alike would merge
    seen: dict[str, Any] = {}
    for lab in labels:
        other = seen.setdefault(str(lab), lab)
        if other is not lab and other != lab:
            raise GraphInputError(
                f"{p}: node labels {other!r} and {lab!r} are both written as {str(lab)!r} "
                f"in {kind}; use node-link JSON (.json) or distinct labels"
            )
        if kind == "edgelist":
            _edgelist_token(lab, p, sep)


def write_graph(
    graph: Any, path: str | os.PathLike, *, fmt: str | None = None, color_attr: str = "color"
) -> None:
    """Write a network (graph + coloring) to a file, atomically.

    Parameters
    ----------
    graph : rescon.Network or networkx graph
        Normalised through :func:`rescon.as_network` (self-loops and duplicates dropped).
    path : path-like
        Target file; the format comes from its extension (GraphML when unknown or absent).
    fmt : {"graphml", "gml", "json", "edgelist"}, optional
        Overrides the extension.
    color_attr : str, default "color"
        Node attribute the colors are written to (GraphML, GML, JSON).

    Notes
    -----
    Edge lists cannot hold colors: write them with :func:`write_colors`. They record the
    direction in a ``# rescon: directed=...`` comment, and isolated nodes as one-token lines.
    GraphML and GML store labels as strings (GML in its ``label`` field), so non-string
    labels come back as strings (two labels that print alike, such as ``1`` and ``"1"``,
    are refused); node-link JSON keeps ints and strings (and tuples, read back from
    lists). GraphML writes colors of mixed or non-scalar types as strings, GML bool and
    non-scalar ones.
    """
    from rescon.network import as_network

    net = as_network(graph, color_attr=color_attr)
    p = Path(path)
    atomic_write(p, graph_payload(net, p, fmt=fmt, color_attr=color_attr))


def graph_payload(
    net: Any, path: str | os.PathLike, *, fmt: str | None = None, color_attr: str = "color"
) -> bytes:
    """The bytes :func:`write_graph` would write for the :class:`~rescon.Network` ``net``
    to ``path``, or the :class:`GraphInputError` it would raise; nothing is written (a
    dry run tells, before a long search, whether its result can be written)."""
    import networkx as nx

    p = Path(path)
    kind = output_format(p, fmt)
    check_labels_writable(net.labels, p, fmt=fmt)
    g = net.to_networkx(color_attr=color_attr)
    types = {type(c) for c in net.color_labels}
    # GraphML types each key once (mixed types would split the colors over two keys) and
    # knows only scalars; GML knows no bools (True is written as 1, merging with a color
    # 1) nor tuples (read back as lists): write such colors as strings
    if (kind == "graphml" and (len(types) > 1 or not types <= {str, int, float, bool})) or (
        kind == "gml" and not types <= {str, int, float}
    ):
        if len({str(c) for c in net.color_labels}) < net.n_colors:
            raise GraphInputError(
                f"{p}: two colors print alike ({list(net.color_labels)!r}); "
                f"{'GraphML' if kind == 'graphml' else 'GML'} would merge them, use "
                "node-link JSON (.json)"
            )
        nx.set_node_attributes(g, {lab: str(c) for lab, c in net.coloring().items()}, color_attr)
    if kind == "graphml":
        payload = ("\n".join(nx.generate_graphml(g)) + "\n").encode("utf-8")
    elif kind == "gml":
        # the label field as str(label), as GraphML and edge lists write it: networkx's
        # own stringizer wrote the tuple (1, 2) as "(1,2)"
        g = nx.relabel_nodes(g, {v: str(v) for v in g})
        try:
            payload = ("\n".join(nx.generate_gml(g)) + "\n").encode("utf-8")
        except nx.NetworkXError as exc:
            raise GraphInputError(f"{p}: cannot write GML: {exc}") from None
    elif kind == "json":
        data = nx.node_link_data(g, edges="edges")
        try:
            payload = (json.dumps(data, indent=1) + "\n").encode("utf-8")
        except TypeError as exc:
            raise GraphInputError(f"{p}: cannot write node-link JSON: {exc}") from None
    else:
        sep = "," if _is_csv(p, fmt) else " "
        buf = _io.StringIO()
        buf.write(f"# rescon: directed={'true' if net.directed else 'false'}\n")
        if sep == ",":
            # explicit header, so that a first edge named like a header is never dropped
            buf.write("source,target\n")
        # CSV cells quoted where needed: "Paris, FR" was written bare and read back as
        # the two nodes Paris and FR
        writer = csv.writer(buf, lineterminator="\n") if sep == "," else None
        # a .tsv gets the tabs its name promises; its labels may hold spaces
        tabs = _tab_separated(p, sep)
        gap = "\t" if tabs else " "

        def row(cells: list[str]) -> None:
            if writer is None:
                buf.write(gap.join(cells) + "\n")
            else:
                writer.writerow(cells)

        touched: set[int] = set()
        for u, v in net.edge_list():
            row([_edgelist_token(net.labels[u], p, sep), _edgelist_token(net.labels[v], p, sep)])
            touched.update((u, v))
        for i, lab in enumerate(net.labels):
            if i not in touched:
                # a .tsv line without a tab is split at spaces: "node 1" alone would be
                # an edge; the trailing tab keeps the whole file split at tabs
                row([_edgelist_token(lab, p, sep)] + ([""] if tabs else []))
        payload = buf.getvalue().encode("utf-8")
    return payload


def write_colors(graph: Any, path: str | os.PathLike, *, color_attr: str = "color") -> None:
    """Write the coloring as a JSON object (``.json``) or a ``node,color`` CSV, atomically.

    JSON keys are ``str(label)``, which :func:`read_graph` matches back to the labels.
    """
    from rescon.network import as_network

    net = as_network(graph, color_attr=color_attr)
    p = Path(path)
    coloring = net.coloring()
    if p.suffix.lower() == ".json":

        def plain(v: Any) -> Any:
            import numpy as np

            # numpy scalars (np.int64 colors of an array) were a TypeError traceback
            if isinstance(v, np.generic):
                return v.item()
            raise GraphInputError(
                f"{p}: color {v!r} ({type(v).__name__}) cannot be written to JSON; use "
                "numbers or strings"
            )

        payload = json.dumps({str(k): v for k, v in coloring.items()}, indent=1, default=plain)
        payload += "\n"
    else:
        _check_csv_coloring(coloring, p)
        buf = _io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(["node", "color"])
        for k, v in coloring.items():
            w.writerow([str(k), str(v)])
        payload = buf.getvalue()
    atomic_write(p, payload.encode("utf-8"))


def _check_csv_coloring(coloring: dict, p: Path) -> None:
    """Refuse a coloring that a CSV file would not give back: :func:`read_colors` reads
    text cells, strips them and skips ``#`` comments, so colors that print alike (1 and
    "1") would merge, and outer spaces, empty cells or a label opening with '#' be lost."""

    def lost(cell: str) -> bool:
        return unstable_text(cell) or re.search(r"\s#", cell) is not None

    shown: dict[str, Any] = {}
    for k, v in coloring.items():
        key, text = str(k), str(v)
        if lost(key) or key.startswith("#"):
            raise GraphInputError(
                f"{p}: node label {k!r} cannot be written to a CSV colors file; use .json"
            )
        if lost(text):
            raise GraphInputError(
                f"{p}: color {v!r} of node {k!r} cannot be written to a CSV colors file "
                "(empty, outer spaces, a line break or a ' #' comment); use .json"
            )
        if shown.setdefault(text, v) != v:
            raise GraphInputError(
                f"{p}: colors {shown[text]!r} and {v!r} both print as {text!r} and would "
                "merge in a CSV colors file; use .json"
            )
