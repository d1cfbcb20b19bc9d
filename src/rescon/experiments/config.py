"""Sweep configuration: the YAML schema, its validation (with line numbers) and the task grid.

A sweep config is a YAML mapping. Every list-valued entry is a grid axis; the sweep runs the
Cartesian product of all axes, times ``seeds`` replicates. A scalar where a list is allowed
means a one-value axis.

.. code-block:: yaml

    name: diversity              # optional, free text
    seed: 2026                   # root seed of the whole sweep (default 0)
    seeds: 8                     # replicates per grid cell: a count, or a list of ints
    graphs:                      # one entry per graph family (at least one)
      - family: random_geometric # k_circulant | random_geometric | knn_ring
        n: [20]                  #   | erdos_renyi | barabasi_albert
        avg_degree: [3, 4, 6]    # family parameters, each a grid axis (FAMILIES):
                                 #   k_circulant: k; knn_ring: k [, jitter, directed];
                                 #   random_geometric: avg_degree | radius;
                                 #   erdos_renyi: avg_degree | p [, directed];
                                 #   barabasi_albert: m
    colors: [1, 3]               # number of colors k >= 1
    strategies: [random, designed]   # random | proper | designed
    F: [1, 2]                    # F >= 0 given to the algorithm and size of the attack
    attacks: [worst_case, "constant:value=1000"]  # worst_case or an attack spec of
                                 # ``rescon simulate --attack``
    algorithms: [wmsr, rcpc]
    robustness:                  # settings, not axes
      method: auto               # auto | exact | cpsat | milp | heuristic (also for
                                 # the worst-case search)
      time_limit: null           # seconds per robustness report (all the figures of a
                                 # colored graph together) and per worst-case search;
                                 # null = none
    simulation:
      steps: 200                 # rounds per run
      tol: 1.0e-6                # agreement: spread of normal values <= tol
      model: total               # total | local (threat model checked by the simulator)
      allow_any_adversaries: false   # true: W-MSR's worst case may use several colors
    design:                      # used by strategy "designed"
      target: "max:F_total"      # any target of ``rescon design --target``
      method: auto               # auto | exact | heuristic
      time_limit: null           # seconds per coloring; null keeps sweeps reproducible
                                 # (a time limit makes the result depend on machine speed)

Meaning of one task (see :mod:`rescon.experiments.tasks`): build the graph of
``(family, n, params, seed)``, color it with ``colors`` colors by ``strategy``, compute its
robustness figures, then attack it with ``F`` adversaries (``attack``) and run ``algorithm``.
The graph depends only on ``(family, n, params, seed)``, so 1 color versus k colors and
W-MSR versus RCP-C are compared on the same graphs; the simulation seed leaves out the
algorithm, so W-MSR and RCP-C runs are paired: same adversaries and initial values,
except where ``worst_case`` builds its attack (adversaries and initial values) from a
certificate, which is found for each algorithm.

Anchors, aliases and merge keys (``- <<: *ring`` to reuse a ``graphs`` entry ``- &ring``)
are read as ``yaml.safe_load`` reads them; ``1e-6`` and ``1e3`` are numbers (as in YAML 1.2
and JSON; YAML 1.1 reads them as text). Every error is a
:class:`~rescon.errors.GraphInputError` naming the file, the key path and its line, e.g.
``sweep.yaml:7: graphs[0].family: unknown family 'ring' (valid: ...)``.
"""

from __future__ import annotations

import functools
import hashlib
import itertools
import json
import math
import re
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rescon.errors import GraphInputError, refuse_deep_nesting, require

__all__ = [
    "ALGORITHMS",
    "FAMILIES",
    "STRATEGIES",
    "GraphSpec",
    "SweepConfig",
    "Task",
    "load_config",
    "parse_config",
]

#: Graph families and the parameters each accepts (``n`` is always required).
#: ``avg_degree`` is the *expected* average degree the generator aims for.
FAMILIES: dict[str, tuple[str, ...]] = {
    "k_circulant": ("k",),
    "random_geometric": ("avg_degree", "radius"),
    "knn_ring": ("k", "jitter", "directed"),
    "erdos_renyi": ("avg_degree", "p", "directed"),
    "barabasi_albert": ("m",),
}
#: Parameters of which a family needs exactly one.
FAMILY_REQUIRED: dict[str, tuple[str, ...]] = {
    "k_circulant": ("k",),
    "random_geometric": ("avg_degree", "radius"),
    "knn_ring": ("k",),
    "erdos_renyi": ("avg_degree", "p"),
    "barabasi_albert": ("m",),
}
STRATEGIES = ("random", "proper", "designed")
#: the methods of :func:`rescon.design.design_coloring` (not imported: this module is light)
DESIGN_METHODS = ("auto", "exact", "heuristic")
#: integers of a config are stored as SQLite / numpy int64
INT_MAX = 2**63 - 1
#: largest graph a sweep builds (larger ones are far beyond any figure's reach anyway)
MAX_NODES = 10_000_000
#: most tasks one sweep may hold (planning keeps every task in memory, ~200 bytes each)
MAX_TASKS = 5_000_000
#: most values a config may expand to through YAML aliases
MAX_CONFIG_VALUES = 1_000_000
ALGORITHMS = ("wmsr", "rcpc")
ROBUSTNESS_METHODS = ("auto", "exact", "cpsat", "milp", "heuristic")
MODELS = ("total", "local")
_TOP_KEYS = (
    "name",
    "seed",
    "seeds",
    "graphs",
    "colors",
    "strategies",
    "F",
    "attacks",
    "algorithms",
    "robustness",
    "simulation",
    "design",
)
_SETTINGS: dict[str, dict[str, Any]] = {
    "robustness": {"method": "auto", "time_limit": None},
    "simulation": {"steps": 200, "tol": 1e-6, "model": "total", "allow_any_adversaries": False},
    "design": {"target": "max:F_total", "method": "auto", "time_limit": None},
}
_AXIS_DEFAULTS: dict[str, tuple] = {
    "colors": (1,),
    "strategies": ("random",),
    "F": (1,),
    "attacks": ("worst_case",),
    "algorithms": ("rcpc",),
}


# ---------------------------------------------------------------------------- YAML + lines
_MERGE_TAG = "tag:yaml.org,2002:merge"


class _Doc:
    """Plain Python data from a YAML document plus the line of every key path."""

    def __init__(self, source: str) -> None:
        self.source = source
        self.lines: dict[tuple, int] = {}

    def where(self, path: tuple) -> str:
        """``file:line`` of a path (or of its closest ancestor that has a line)."""
        p = path
        while p not in self.lines and p:
            p = p[:-1]
        line = self.lines.get(p)
        return f"{self.source}:{line}" if line is not None else self.source

    def error(self, path: tuple, message: str) -> GraphInputError:
        return GraphInputError(f"{self.where(path)}: {_fmt_path(path)}: {message}")


def _fmt_path(path: tuple) -> str:
    out = ""
    for p in path:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out or "<top>"


def _problem(exc: Exception, node: Any) -> str:
    """One line on a value that cannot be constructed: a YAML error's gist (its text goes on
    with the file's lines), or, for an explicit tag such as ``!!int x`` (whose constructor
    fails with whatever Python error), the value and its tag."""
    yaml = require("yaml", "sweep")
    if isinstance(exc, yaml.YAMLError):
        return " ".join(str(getattr(exc, "problem", None) or exc).split())
    tag = str(node.tag).replace("tag:yaml.org,2002:", "!!")
    return f"cannot read {node.value!r} as {tag}"


#: ``1e-6``, ``1e3``, ``1.0e3``: numbers in YAML 1.2 and JSON, but strings to YAML 1.1, whose
#: floats need a dot and a signed exponent (``1.0e-6``); ``tol: 1e-6`` was refused as "must
#: be a number, got '1e-6'"
_EXP_FLOAT = r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$"


@functools.cache
def _loader() -> type:
    """``yaml.SafeLoader`` that also reads exponent numbers as floats (:data:`_EXP_FLOAT`)."""
    yaml = require("yaml", "sweep")

    # a subclass, so that yaml.SafeLoader itself (used elsewhere) is left as it is
    Loader: Any = type("Loader", (yaml.SafeLoader,), {})
    Loader.add_implicit_resolver(
        "tag:yaml.org,2002:float", re.compile(_EXP_FLOAT), list("-+0123456789.")
    )
    return Loader


def _load_yaml(text: str, source: str) -> tuple[Any, _Doc]:
    yaml = require("yaml", "sweep")

    doc = _Doc(source)
    try:
        root = yaml.compose(text, Loader=_loader())
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = f":{mark.line + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc)
        raise GraphInputError(f"{source}{line}: invalid YAML: {problem}") from None
    if root is None:
        raise GraphInputError(f"{source}: the config is empty")
    constructor = yaml.SafeLoader("")
    # An alias is the same node object as its anchor: build each node once, and count the
    # values the aliases stand for, so that nested aliases ("billion laughs") are refused
    # instead of expanded.
    built: dict[int, tuple[Any, int]] = {}
    open_nodes: set[int] = set()

    def build(node: Any, path: tuple) -> Any:
        doc.lines.setdefault(path, node.start_mark.line + 1)
        if id(node) in built:
            return built[id(node)][0]
        if id(node) in open_nodes:
            raise GraphInputError(
                f"{source}:{node.start_mark.line + 1}: {_fmt_path(path)}: a YAML alias "
                "refers to a value that contains it"
            )
        open_nodes.add(id(node))
        value = build_new(node, path)
        open_nodes.discard(id(node))
        children = (
            [v for _, v in node.value]
            if isinstance(node, yaml.MappingNode)
            else node.value
            if isinstance(node, yaml.SequenceNode)
            else []
        )
        size = 1 + sum(built[id(c)][1] for c in children if id(c) in built)
        if size > MAX_CONFIG_VALUES:
            raise GraphInputError(
                f"{source}:{node.start_mark.line + 1}: {_fmt_path(path)}: the config "
                f"expands (through YAML aliases) to more than {MAX_CONFIG_VALUES:,} values"
            )
        built[id(node)] = (value, size)
        return value

    def build_new(node: Any, path: tuple) -> Any:
        if isinstance(node, yaml.MappingNode):
            out: dict = {}
            merged: dict | None = None
            for knode, vnode in node.value:
                if knode.tag == _MERGE_TAG:
                    if merged is not None:
                        raise GraphInputError(
                            f"{source}:{knode.start_mark.line + 1}: {_fmt_path(path)}: "
                            "duplicate merge key '<<'"
                        )
                    merged = _merge(vnode, path)
                    continue
                try:
                    key = constructor.construct_object(knode, deep=True)
                except Exception as exc:  # an unknown or failing tag: bad input
                    raise GraphInputError(
                        f"{source}:{knode.start_mark.line + 1}: {_fmt_path(path)}: "
                        f"{_problem(exc, knode)}"
                    ) from None
                if not isinstance(key, str):
                    raise GraphInputError(
                        f"{source}:{knode.start_mark.line + 1}: {_fmt_path(path)}: "
                        f"key {key!r} is not a string"
                    )
                if key in out:
                    raise GraphInputError(
                        f"{source}:{knode.start_mark.line + 1}: {_fmt_path((*path, key))}: "
                        "duplicate key"
                    )
                doc.lines[(*path, key)] = knode.start_mark.line + 1
                out[key] = build(vnode, (*path, key))
            if merged is None:
                return out
            # YAML merge keys: the mapping's own keys win over merged ones
            return {**{k: v for k, v in merged.items() if k not in out}, **out}
        if isinstance(node, yaml.SequenceNode):
            return [build(v, (*path, i)) for i, v in enumerate(node.value)]
        try:
            return constructor.construct_object(node, deep=True)
        except Exception as exc:  # an unknown or failing tag (!foo, !!int x): bad input
            raise GraphInputError(
                f"{source}:{node.start_mark.line + 1}: {_fmt_path(path)}: {_problem(exc, node)}"
            ) from None

    def _merge(vnode: Any, path: tuple) -> dict:
        """``<<: *defaults`` or ``<<: [*a, *b]`` (YAML 1.1 merge keys, as ``yaml.safe_load``
        reads them): earlier mappings win; their keys get their own lines."""
        # built as a value, so that aliases behind a merge are counted as well
        value = build(vnode, (*path, "<<"))
        seq = isinstance(vnode, yaml.SequenceNode)
        nodes, values = (vnode.value, value) if seq else ([vnode], [value])
        merged: dict = {}
        for src, got in zip(nodes, values, strict=True):
            if not isinstance(got, dict):
                raise GraphInputError(
                    f"{source}:{src.start_mark.line + 1}: {_fmt_path(path)}: a merge key '<<' "
                    "takes a mapping or a list of mappings"
                )
            for knode, _ in src.value:
                if knode.tag != _MERGE_TAG and isinstance(knode.value, str):
                    doc.lines.setdefault((*path, knode.value), knode.start_mark.line + 1)
            for k, v in got.items():
                merged.setdefault(k, v)
        return merged

    return build(root, ()), doc


# ---------------------------------------------------------------------------- the model
@dataclass(frozen=True)
class GraphSpec:
    """One ``graphs:`` entry: a family, the ``n`` axis and one axis per parameter."""

    family: str
    n: tuple[int, ...]
    params: tuple[tuple[str, tuple], ...]

    def points(self) -> Iterator[tuple[int, dict[str, Any]]]:
        """Every ``(n, params)`` of this entry, in a fixed order."""
        names = [k for k, _ in self.params]
        for n in self.n:
            for values in itertools.product(*(v for _, v in self.params)):
                yield n, dict(zip(names, values, strict=True))


@dataclass(frozen=True)
class Task:
    """One grid point: what a row of the results database describes."""

    family: str
    n: int
    params: tuple[tuple[str, Any], ...]
    seed: int
    colors: int
    strategy: str
    F: int
    attack: str
    algorithm: str

    def graph_part(self) -> dict[str, Any]:
        """The parameters that fix the graph (not its coloring nor the attack)."""
        return {"family": self.family, "n": self.n, "params": dict(self.params), "seed": self.seed}

    def coloring_part(self) -> dict[str, Any]:
        """The parameters that fix the colored graph. With one color every strategy gives
        the same network, so the strategy is left out there."""
        strategy = self.strategy if self.colors > 1 else None
        return {**self.graph_part(), "colors": self.colors, "strategy": strategy}

    def to_dict(self) -> dict[str, Any]:
        """All parameters as a JSON-able dict."""
        return {
            **self.graph_part(),
            "colors": self.colors,
            "strategy": self.strategy,
            "F": self.F,
            "attack": self.attack,
            "algorithm": self.algorithm,
        }

    @property
    def key(self) -> str:
        """Stable hash of the parameters and the seed (the database's UNIQUE task key)."""
        return stable_hash(self.to_dict())

    @property
    def graph_key(self) -> str:
        """Hash of :meth:`graph_part`: tasks on the same graph share it."""
        return stable_hash(self.graph_part())

    @property
    def coloring_key(self) -> str:
        """Hash of :meth:`coloring_part`: tasks on the same colored graph share it."""
        return stable_hash(self.coloring_part())

    @property
    def simulation_key(self) -> str:
        """Hash of the parameters but the algorithm: the seed of the simulation, so that
        W-MSR and RCP-C face the same adversaries and initial values (paired runs; a
        certificate attack of ``worst_case`` is the exception, built for each)."""
        d = self.to_dict()
        del d["algorithm"]
        return stable_hash(d)


def stable_hash(obj: Any) -> str:
    """sha256 (32 hex digits) of the canonical JSON of ``obj``: stable across runs/machines."""
    text = json.dumps(obj, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest()[:32]


@dataclass(frozen=True)
class SweepConfig:
    """A validated sweep configuration (see the module docstring for the schema)."""

    name: str | None
    seed: int
    seeds: tuple[int, ...]
    graphs: tuple[GraphSpec, ...]
    colors: tuple[int, ...]
    strategies: tuple[str, ...]
    F: tuple[int, ...]
    attacks: tuple[str, ...]
    algorithms: tuple[str, ...]
    robustness: dict[str, Any] = field(default_factory=dict)
    simulation: dict[str, Any] = field(default_factory=dict)
    design: dict[str, Any] = field(default_factory=dict)
    source: str = "<config>"

    def to_dict(self) -> dict[str, Any]:
        """The normalised config (what the hash covers); ``name`` and the source excluded."""
        return {
            "seed": self.seed,
            "seeds": list(self.seeds),
            "graphs": [
                {"family": g.family, "n": list(g.n), **{k: list(v) for k, v in g.params}}
                for g in self.graphs
            ],
            "colors": list(self.colors),
            "strategies": list(self.strategies),
            "F": list(self.F),
            "attacks": list(self.attacks),
            "algorithms": list(self.algorithms),
            "robustness": dict(self.robustness),
            "simulation": dict(self.simulation),
            "design": dict(self.design),
        }

    @property
    def hash(self) -> str:
        """Hash of :meth:`to_dict`: two configs with the same hash compute the same rows."""
        return stable_hash(self.to_dict())

    def tasks(self) -> list[Task]:
        """Every task of the grid, in a fixed order (graphs outermost, so that tasks on
        the same graph are neighbours)."""
        out = []
        for g in self.graphs:
            for n, params in g.points():
                p = tuple(sorted(params.items()))
                for seed in self.seeds:
                    for colors, strategy, F, attack, algorithm in itertools.product(
                        self.colors, self.strategies, self.F, self.attacks, self.algorithms
                    ):
                        out.append(
                            Task(g.family, n, p, seed, colors, strategy, F, attack, algorithm)
                        )
        return out


# ---------------------------------------------------------------------------- validation
def load_config(path: str | Path) -> SweepConfig:
    """Read and validate a sweep config file.

    Raises
    ------
    GraphInputError
        Unreadable file, invalid YAML, or a schema violation; the message names the file,
        the key and its line.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise GraphInputError(f"{path}: cannot read the config: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise GraphInputError(f"{path}: the config is not UTF-8 text") from None
    return parse_config(text, source=str(path))


def parse_config(text: str, *, source: str = "<config>") -> SweepConfig:
    """Validate a sweep config given as YAML text (see :func:`load_config`)."""
    # composing and building the document both recurse once per level of nesting
    with refuse_deep_nesting(source):
        data, doc = _load_yaml(text, source)
    if not isinstance(data, dict):
        raise doc.error((), "the config must be a mapping of keys to values")
    _unknown_keys(doc, (), data, _TOP_KEYS)

    name = data.get("name")
    if name is not None and not isinstance(name, str):
        raise doc.error(("name",), "must be a string")
    seed = _int(doc, ("seed",), data.get("seed", 0), minimum=0)

    raw_seeds = data.get("seeds", 1)
    if isinstance(raw_seeds, int) and not isinstance(raw_seeds, bool):
        if raw_seeds < 1:
            raise doc.error(("seeds",), f"must be >= 1 replicates, got {raw_seeds}")
        if raw_seeds > MAX_TASKS:
            raise doc.error(("seeds",), f"must be <= {MAX_TASKS:,} replicates, got {raw_seeds:,}")
        seeds = tuple(range(raw_seeds))
    else:
        seeds = _axis(doc, ("seeds",), raw_seeds, lambda p, v: _int(doc, p, v, minimum=0))
        if len(set(seeds)) != len(seeds):
            raise doc.error(("seeds",), "seeds must be distinct")

    if "graphs" not in data:
        raise doc.error((), "missing key 'graphs' (a list of graph families)")
    graphs_raw = data["graphs"]
    if not isinstance(graphs_raw, list) or not graphs_raw:
        raise doc.error(("graphs",), "must be a non-empty list of graph families")
    graphs = tuple(_graph_spec(doc, ("graphs", i), g) for i, g in enumerate(graphs_raw))
    _no_repeated_graphs(doc, graphs)

    def axis(key: str, check) -> tuple:
        if key not in data:
            return _AXIS_DEFAULTS[key]
        return _axis(doc, (key,), data[key], check)

    colors = axis("colors", lambda p, v: _int(doc, p, v, minimum=1))
    strategies = axis("strategies", lambda p, v: _choice(doc, p, v, STRATEGIES, "strategy"))
    from rescon.consensus.threat import MAX_F

    Fs = axis("F", lambda p, v: _int(doc, p, v, minimum=0, maximum=MAX_F))
    attacks = axis("attacks", lambda p, v: _attack(doc, p, v))
    _no_repeated_attacks(doc, attacks)
    algorithms = axis("algorithms", lambda p, v: _choice(doc, p, v, ALGORITHMS, "algorithm"))

    settings = {}
    for section, defaults in _SETTINGS.items():
        raw = data.get(section, {})
        if raw is None:
            raw = {}
        if not isinstance(raw, dict):
            raise doc.error((section,), "must be a mapping")
        _unknown_keys(doc, (section,), raw, tuple(defaults))
        settings[section] = {**defaults, **raw}
    rob = settings["robustness"]
    rob["method"] = _choice(
        doc, ("robustness", "method"), rob["method"], ROBUSTNESS_METHODS, "method"
    )
    rob["time_limit"] = _time_limit(doc, ("robustness", "time_limit"), rob["time_limit"])
    sim = settings["simulation"]
    sim["steps"] = _int(doc, ("simulation", "steps"), sim["steps"], minimum=1)
    # >= 0 as in simulate() and `rescon simulate --tol` (0 = exact agreement)
    sim["tol"] = _float(doc, ("simulation", "tol"), sim["tol"], nonneg=True)
    sim["model"] = _choice(doc, ("simulation", "model"), sim["model"], MODELS, "model")
    sim["allow_any_adversaries"] = _bool(
        doc, ("simulation", "allow_any_adversaries"), sim["allow_any_adversaries"]
    )
    des = settings["design"]
    if not isinstance(des["target"], str):
        raise doc.error(("design", "target"), "must be a target string such as 'max:F_total'")
    _target(doc, ("design", "target"), des["target"])
    des["method"] = _choice(
        doc, ("design", "method"), des["method"], DESIGN_METHODS, "design method"
    )
    des["time_limit"] = _time_limit(doc, ("design", "time_limit"), des["time_limit"])

    n_tasks = (
        len(seeds)
        * sum(len(g.n) * math.prod(len(v) for _, v in g.params) for g in graphs)
        * math.prod(len(a) for a in (colors, strategies, Fs, attacks, algorithms))
    )
    if n_tasks > MAX_TASKS:
        raise GraphInputError(
            f"{source}: the grid has {n_tasks:,} tasks, more than the {MAX_TASKS:,} one sweep "
            "accepts; split it into several configs (each with its own --db)"
        )

    return SweepConfig(
        name=name,
        seed=seed,
        seeds=seeds,
        graphs=graphs,
        colors=colors,
        strategies=strategies,
        F=Fs,
        attacks=attacks,
        algorithms=algorithms,
        robustness=rob,
        simulation=sim,
        design=des,
        source=source,
    )


def _no_repeated_graphs(doc: _Doc, graphs: tuple[GraphSpec, ...]) -> None:
    """Two entries of one family with the same parameters and overlapping axes would give
    the same tasks twice."""
    seen: dict[tuple, list[int]] = {}
    for i, g in enumerate(graphs):
        kind = (g.family, tuple(k for k, _ in g.params))
        for j in seen.setdefault(kind, []):
            h = graphs[j]
            hn = set(h.n)
            ns = [n for n in g.n if n in hn]
            common = []
            for (_, a), (_, b) in zip(g.params, h.params, strict=True):
                bs = set(b)
                common.append([v for v in a if v in bs])
            if ns and all(common):
                point = ", ".join(
                    [
                        f"n={ns[0]}",
                        *(f"{k}={c[0]}" for (k, _), c in zip(g.params, common, strict=True)),
                    ]
                )
                raise doc.error(
                    ("graphs", i),
                    f"repeats graph points of graphs[{j}] (at {doc.where(('graphs', j))}), "
                    f"e.g. {g.family} {point}",
                )
        seen[kind].append(i)


def _unknown_keys(doc: _Doc, path: tuple, data: dict, valid: tuple[str, ...]) -> None:
    for key in data:
        if key not in valid:
            where = f"in '{_fmt_path(path)}' " if path else ""
            raise GraphInputError(
                f"{doc.where((*path, key))}: unknown key {key!r} {where}(valid: {', '.join(valid)})"
            )


def _axis(doc: _Doc, path: tuple, value: Any, check) -> tuple:
    values = value if isinstance(value, list) else [value]
    if not values:
        raise doc.error(path, "must not be an empty list")
    if isinstance(value, list):
        out = tuple(check((*path, i), v) for i, v in enumerate(values))
    else:
        out = (check(path, value),)
    if len(set(out)) != len(out):
        raise doc.error(path, f"repeated values in {list(out)}")
    return out


def _int(
    doc: _Doc, path: tuple, value: Any, *, minimum: int | None = None, maximum: int = INT_MAX
) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise doc.error(path, f"must be an integer, got {value!r}")
    if minimum is not None and value < minimum:
        raise doc.error(path, f"must be >= {minimum}, got {value}")
    if value > maximum:
        raise doc.error(path, f"must be <= {maximum}, got {value}")
    return int(value)


def _float(
    doc: _Doc, path: tuple, value: Any, *, positive: bool = False, nonneg: bool = False
) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise doc.error(path, f"must be a number, got {value!r}")
    v = float(value)
    if v != v or v in (float("inf"), float("-inf")):
        raise doc.error(path, f"must be finite, got {value!r}")
    if positive and v <= 0:
        raise doc.error(path, f"must be > 0, got {value!r}")
    if nonneg and v < 0:
        raise doc.error(path, f"must be >= 0, got {value!r}")
    return v


def _time_limit(doc: _Doc, path: tuple, value: Any) -> float | None:
    return None if value is None else _float(doc, path, value, positive=True)


def _choice(doc: _Doc, path: tuple, value: Any, valid: tuple[str, ...], what: str) -> str:
    if not isinstance(value, str) or value not in valid:
        raise doc.error(path, f"unknown {what} {value!r} (valid: {', '.join(valid)})")
    return value


def _attack(doc: _Doc, path: tuple, value: Any) -> str:
    if not isinstance(value, str) or not value.strip():
        raise doc.error(path, f"an attack must be a string such as 'worst_case', got {value!r}")
    spec = value.strip()
    if spec == "worst_case":
        return spec
    from rescon.consensus.attacks import parse_attack

    try:
        parse_attack(spec)
    except (ValueError, TypeError) as exc:
        raise doc.error(path, f"unknown or invalid attack {spec!r}: {exc}") from None
    return spec


def _no_repeated_attacks(doc: _Doc, attacks: tuple[str, ...]) -> None:
    """Refuse two spellings of one attack ("constant", "constant:value=1e3"): each would
    be a task of its own, the same runs under other seeds, and a line of its own in every
    view. The specs are kept as written (they are part of the config's hash)."""
    from rescon.consensus.attacks import parse_attack

    seen: dict[str, str] = {}
    for i, spec in enumerate(attacks):
        key = spec if spec == "worst_case" else parse_attack(spec).spec()
        if key in seen:
            raise doc.error(
                ("attacks", i), f"{spec!r} is the attack {seen[key]!r} again (both are {key!r})"
            )
        seen[key] = spec


def _target(doc: _Doc, path: tuple, value: str) -> None:
    try:
        from rescon.design.targets import parse_target
    except ImportError:
        return
    try:
        parse_target(value)
    except (ValueError, TypeError) as exc:
        raise doc.error(path, f"invalid target {value!r}: {exc}") from None


def _graph_spec(doc: _Doc, path: tuple, raw: Any) -> GraphSpec:
    if not isinstance(raw, dict):
        raise doc.error(path, "each graph entry must be a mapping with 'family' and 'n'")
    if "family" not in raw:
        raise doc.error(path, "missing key 'family'")
    family = raw["family"]
    if not isinstance(family, str) or family not in FAMILIES:
        raise doc.error(
            (*path, "family"), f"unknown family {family!r} (valid: {', '.join(FAMILIES)})"
        )
    allowed = FAMILIES[family]
    _unknown_keys(doc, path, raw, ("family", "n", *allowed))
    if "n" not in raw:
        raise doc.error(path, f"missing key 'n' for family {family!r}")
    n = _axis(
        doc, (*path, "n"), raw["n"], lambda p, v: _int(doc, p, v, minimum=2, maximum=MAX_NODES)
    )
    given = [k for k in allowed if k in raw]
    need = FAMILY_REQUIRED[family]
    chosen = [k for k in given if k in need]
    if len(chosen) != 1:
        what = " or ".join(repr(k) for k in need)
        msg = "give exactly one of" if chosen else "missing parameter"
        raise doc.error(path, f"{msg} {what} for family {family!r}")
    params = []
    for key in given:
        if key in ("jitter", "directed"):
            vals = _axis(doc, (*path, key), raw[key], lambda p, v: _bool(doc, p, v))
        elif key in ("k", "m"):
            vals = _axis(doc, (*path, key), raw[key], lambda p, v: _int(doc, p, v, minimum=1))
        elif key == "p":
            vals = _axis(doc, (*path, key), raw[key], lambda p, v: _prob(doc, p, v))
        else:
            vals = _axis(doc, (*path, key), raw[key], lambda p, v: _float(doc, p, v, positive=True))
        params.append((key, vals))
    _feasible_sizes(doc, path, family, n, dict(params))
    return GraphSpec(family=family, n=n, params=tuple(params))


#: (parameter, the smallest n it allows, how to say it) per family
_SIZE_RULES: dict[str, tuple[str, Any, str]] = {
    "k_circulant": ("k", lambda k: 2 * k + 1, "n > 2k"),
    "knn_ring": ("k", lambda k: k + 1, "n > k"),
    "barabasi_albert": ("m", lambda m: m + 1, "n > m"),
    "erdos_renyi": ("avg_degree", lambda d: math.ceil(d) + 1, "n > avg_degree"),
    # no n-node graph has a mean degree past n - 1: the radius for it just gives K_n
    "random_geometric": ("avg_degree", lambda d: math.ceil(d) + 1, "n > avg_degree"),
}


def _feasible_sizes(doc: _Doc, path: tuple, family: str, ns: tuple, params: dict) -> None:
    """Refuse a parameter that no graph of some n of the grid can have (the task would only
    fail later, as an error row)."""
    rule = _SIZE_RULES.get(family)
    if rule is None or rule[0] not in params:
        return
    key, smallest, text = rule
    for value in params[key]:
        too_small = [n for n in ns if n < smallest(value)]
        if too_small:
            raise doc.error(
                (*path, key),
                f"{family} needs {text}: {key}={value} is impossible with n={too_small[0]}",
            )


def _bool(doc: _Doc, path: tuple, value: Any) -> bool:
    if not isinstance(value, bool):
        raise doc.error(path, f"must be true or false, got {value!r}")
    return value


def _prob(doc: _Doc, path: tuple, value: Any) -> float:
    v = _float(doc, path, value)
    if not 0.0 <= v <= 1.0:
        raise doc.error(path, f"must be a probability in [0, 1], got {value!r}")
    return v
