"""Choosing node colors: reach a robustness target, maximise colored F_total, minimise k.

The paper leaves this open ("computationally challenging"). The exact method is
counterexample-guided (CEGAR) CP-SAT over the coloring:

1. variables ``x[v, c]`` (node v gets color c), one color per node, fixed nodes, capacities,
   and color symmetry broken by first-use order within groups of interchangeable colors;
2. solve; give the coloring to the exact robustness engine; if it holds, done;
3. otherwise the engine returns a violating pair (S1, S2); add the constraint "this pair is
   fine" and go to 2.

The constraint for a pair depends only on the graph, so each one is a *necessary* condition
of every coloring that meets the target. Hence ``INFEASIBLE`` from CP-SAT proves that no
coloring with k colors meets it, and (with costs) the first optimal solution the engine
accepts is optimal. For a pair and v in S with ``O = N(v) \\ S``: v is valid iff
``|O| >= r`` (a constant) or the colors on O number >= 2 ((r,s) notion) / >= 3 (r notion and
mono-chromatic). (r,s) pair fine iff all of S1 valid, or all of S2 valid, or the valid set X
has >= 2 colors, or ``|X| >= s``; r-type pair fine iff some node of S1 ∪ S2 is valid.

Maximising F_total raises F while the CEGAR finds a coloring, reusing every learned pair
(a pair's constraint at a higher level implies the lower one). Beyond the exact size a
local search (recoloring moves minimising the number of violated learned pairs, with the
engine in the loop) is used; its answers are never reported as proven optimal.
"""

from __future__ import annotations

import math
import time
from collections.abc import Hashable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import Any

import numpy as np

from rescon._checks import as_rng, check_int
from rescon._interrupt import solve_cpsat
from rescon._labels import fresh_labels
from rescon.design import _engine
from rescon.design._cegar import post_pair_fine
from rescon.design.targets import Target, parse_target
from rescon.errors import GraphInputError, SolverError, require
from rescon.io import LabelMatcher
from rescon.network import Network, as_network
from rescon.robustness.notions import Notion, check_time_limit
from rescon.robustness.results import Certificate

__all__ = ["EXACT_DESIGN_MAX_NODES", "ColoringResult", "design_coloring", "min_colors"]

#: ``method="auto"`` uses the exact CEGAR up to this many nodes, the local search beyond.
EXACT_DESIGN_MAX_NODES = 24

_METHODS = ("auto", "exact", "heuristic")
_EXTEND = True


@dataclass(frozen=True)
class ColoringResult:
    """Outcome of :func:`design_coloring` / :func:`min_colors`.

    Attributes
    ----------
    coloring : mapping (read-only) or None
        ``node label -> color label`` (None when infeasible or nothing was found; with
        ``feasible`` None it may be a candidate whose check did not finish).
    network : Network or None
        The graph with that coloring.
    figures : mapping (read-only)
        What the coloring reaches: ``"colored.F_total"`` (int, ``None`` = unbounded when
        ``"colored.F_total_proven"`` is true, not computed past the exact engine's size when
        it is false; an int with ``"colored.F_total_proven"`` false is a proven lower bound,
        the time limit having ended the figure; -1 = not even F = 0), ``"target_met"``,
        ``"largest_class"``, ``"colors_used"``, ``"cost"`` when costs were given; for an
        ``r=R`` (or ``F_local=F``) target up to the exact engine's size also
        ``"colored.r"`` and ``"colored.F_local"`` (``None`` = unbounded, i.e. mono-chromatic
        robust, when ``"colored.r_proven"`` is true; not proven within the time limit when
        it is false).
    feasible : bool or None
        True: a coloring meeting the target was found and verified; False: proven that none
        exists (``reason`` says why, ``certificate`` may hold a pair violated under every
        coloring); None: undecided (time limit, or a heuristic failed).
    proven_optimal : bool
        For ``max:F_total``: F_total proven maximal; with costs: cost proven minimal; for a
        plain target: the exact search settled the answer (feasible or not). A heuristic
        reports False even for a verified coloring: there ``feasible=True`` is what says
        the target is met.
    bound : int, float or None
        ``max:F_total``: proven upper bound on F_total (``None`` if none is known or it is
        unbounded); costs: proven lower bound on the cost; otherwise ``None``.
    method : str
        ``"exact"`` (CEGAR CP-SAT), ``"heuristic"`` (local search) or ``"theorem"``.
    iterations : int
        Engine calls (counterexamples learned + the final check).
    k : int
        Number of colors allowed.
    """

    coloring: Mapping | None
    network: Network | None
    figures: Mapping
    feasible: bool | None
    proven_optimal: bool
    bound: int | float | None
    method: str
    seconds: float
    iterations: int
    target: str
    k: int
    reason: str | None = None
    certificate: Certificate | None = None
    notes: tuple[str, ...] = field(default=())

    def __post_init__(self) -> None:
        # frozen fields, read-only contents: a caller cannot edit a returned result
        if self.coloring is not None:
            object.__setattr__(self, "coloring", MappingProxyType(dict(self.coloring)))
        object.__setattr__(self, "figures", MappingProxyType(dict(self.figures)))

    def to_dict(self) -> dict[str, Any]:
        """JSON form used by ``rescon design --json``."""
        return {
            "target": self.target,
            "k": self.k,
            "feasible": self.feasible,
            "proven_optimal": self.proven_optimal,
            "bound": self.bound,
            "figures": dict(self.figures),
            "coloring": None
            if self.coloring is None
            else [[v, c] for v, c in self.coloring.items()],
            "reason": self.reason,
            "certificate": None if self.certificate is None else self.certificate.to_dict(),
            "method": self.method,
            "iterations": self.iterations,
            "seconds": self.seconds,
            "notes": list(self.notes),
        }


# ============================================================================ the problem
@dataclass
class _Problem:
    net: Network
    k: int
    palette: list
    fixed: dict[int, int]  # node index -> color index
    cap: list[int] | None
    cost: list[float] | None
    nbrs: list[list[int]]
    # the costs as CP-SAT integers: cost_int[c] = cost[c] * cost_scale, exactly when
    # cost_exact (always, unless the costs span more than 2**53 of their finest decimal)
    cost_int: list[int] | None = None
    cost_scale: int | float = 1
    cost_exact: bool = True

    def __post_init__(self) -> None:
        if self.cost is not None:
            self.cost_int, self.cost_scale, self.cost_exact = _integer_costs(self.cost, self.net.n)

    def coloring_network(self, cols: np.ndarray) -> Network:
        return self.net.with_coloring(np.asarray(cols, dtype=np.int64))

    def labelled(self, cols: np.ndarray) -> dict:
        return {lab: self.palette[int(c)] for lab, c in zip(self.net.labels, cols, strict=True)}

    def groups(self) -> list[list[int]]:
        """Groups of interchangeable colors (same cost and capacity, no fixed node)."""
        used = set(self.fixed.values())
        groups: dict = {}
        for c in range(self.k):
            if c in used:
                continue
            key = (
                None if self.cap is None else self.cap[c],
                None if self.cost is None else self.cost[c],
            )
            groups.setdefault(key, []).append(c)
        return [g for g in groups.values() if len(g) > 1]


def _per_color(
    name: str, value: Any, palette_hint: list | None, k: int
) -> tuple[list, list | None]:
    """Normalise a per-color list/dict; returns (values by palette order, palette or None)."""
    if value is None:
        return [], None
    if isinstance(value, Mapping):
        keys = list(value)
        if len(keys) != k:
            raise GraphInputError(f"`{name}` names {len(keys)} colors, k={k}")
        return [value[c] for c in keys], keys
    if isinstance(value, str | bytes) or not isinstance(value, Sequence | np.ndarray):
        raise GraphInputError(f"`{name}` must be a list of {k} numbers or a dict color -> number")
    vals = list(value)
    if len(vals) != k:
        raise GraphInputError(f"`{name}` has {len(vals)} entries, k={k}")
    return vals, None


#: largest total cost CP-SAT sees: its objective is a 64-bit integer, and this leaves
#: headroom for its own sums
_COST_INT_MAX = 2**62


def _integer_costs(costs: list[float], n: int) -> tuple[list[int], int | float, bool]:
    """CP-SAT's integer costs: each cost times a common scale, with ``exact`` True when
    the scaling is exact for the decimals the costs print as (1.0000002, 1e-9, 1/3 and
    0.1 + 0.2 included, on graphs of up to hundreds of nodes), False when those decimals
    need more than 64-bit totals and the costs had to be rounded."""
    from fractions import Fraction
    from math import lcm

    n = max(n, 1)
    exact = [Fraction(repr(c)) for c in costs]  # the shortest decimal of each float
    den = lcm(*(f.denominator for f in exact))
    ints = [int(f * den) for f in exact]
    # CP-SAT refuses an objective whose coefficients could sum past int64: n x sum(ints)
    if n * sum(ints) <= _COST_INT_MAX:
        return ints, den, True
    factor = ((_COST_INT_MAX - n * len(costs)) // (n * len(costs))) / max(costs)
    return [round(c * factor) for c in costs], factor, False


def _cost_below(total: int, scale: int | float) -> float:
    """``total / scale`` as a float no larger than the exact quotient (a lower bound must
    not round up past the cost it bounds)."""
    from fractions import Fraction
    from math import inf, nextafter

    exact = Fraction(total) / Fraction(scale)
    out = float(exact)
    return nextafter(out, -inf) if out > exact else out


def _hashable(x: Any) -> bool:
    try:
        hash(x)
    except TypeError:
        return False
    return True


def _problem(G: Any, k: Any, fixed: Any, capacity: Any, cost: Any) -> _Problem:
    net = as_network(G, color_attr=None)  # its own colors play no part (even partial ones)
    if isinstance(k, bool) or not isinstance(k, int | np.integer):
        raise GraphInputError(f"`k` must be an integer >= 1, got {k!r}")
    k = int(k)
    if k < 1:
        raise GraphInputError(f"`k` must be >= 1, got {k}")
    caps, pal_c = _per_color("capacity", capacity, None, k)
    costs, pal_k = _per_color("cost", cost, None, k)
    if pal_c is not None and pal_k is not None and set(pal_c) != set(pal_k):
        raise GraphInputError("`capacity` and `cost` name different colors")
    palette: list | None = pal_c if pal_c is not None else pal_k
    if pal_c is not None and pal_k is not None:
        costs = [cost[c] for c in pal_c]
    # keys as in colors files: the label itself, else the one label printing as the key
    match = LabelMatcher(net.labels)
    if fixed is not None and not hasattr(fixed, "items"):
        # dict() would also take a list of pairs, or fail on a string with a ValueError
        raise GraphInputError(
            f"`fixed` must be a mapping node -> color, got {type(fixed).__name__}"
        )
    fixed = {match.find(v, "`fixed`"): c for v, c in dict(fixed or {}).items()}
    for v, c in fixed.items():
        if not _hashable(c):
            raise GraphInputError(f"`fixed` gives node {v!r} the color {c!r}, not hashable")
    listed = "capacity" if caps else "cost" if costs else None
    if palette is None and listed is not None:
        # a list gives entry i to color i: the palette is 0..k-1 (as text when the fixed
        # colors are text, as read from files). Ordering it by the fixed colors put the
        # first entry on the first fixed color, whatever its name
        as_text = bool(fixed) and all(isinstance(c, str) for c in fixed.values())
        palette = [str(i) if as_text else i for i in range(k)]
        names = {str(c) for c in palette}
        for v, c in fixed.items():
            if c not in palette and str(c) not in names:
                raise GraphInputError(
                    f"`fixed` gives node {v!r} color {c!r}, but a list `{listed}` names the "
                    f"colors 0..{k - 1} by position; give `{listed}` as a dict color -> value"
                )
    if palette is None:
        palette = list(dict.fromkeys(fixed.values()))
        if len(palette) > k:
            raise GraphInputError(f"`fixed` uses {len(palette)} colors, more than k={k}")
        # unnamed colors without a cost or capacity of their own are interchangeable, and
        # a coloring uses at most n of them (fixed colors number at most n: they still fit)
        if not caps and not costs:
            k = min(k, net.n)
        fresh = fresh_labels(palette)
        while len(palette) < k:
            palette.append(next(fresh))
    pindex = {c: i for i, c in enumerate(palette)}
    # a color read from a file is text: "2" names the palette color 2 when no other
    # palette color prints as "2"
    by_str: dict[str, int | None] = {}
    for i, c in enumerate(palette):
        by_str[str(c)] = i if str(c) not in by_str else None
    fixed_idx: dict[int, int] = {}
    for v, c in fixed.items():
        ci = pindex.get(c)
        if ci is None:
            ci = by_str.get(str(c))
        if ci is None:
            raise GraphInputError(f"`fixed` gives node {v!r} color {c!r}, not one of the k colors")
        fixed_idx[net.index_of(v)] = ci
    cap_list = None
    if caps:
        cap_list = []
        for c, x in zip(palette, caps, strict=True):
            if isinstance(x, bool) or not isinstance(x, int | np.integer) or x < 0:
                raise GraphInputError(f"capacity of color {c!r} must be an integer >= 0, got {x!r}")
            # a color never holds more than the n nodes: a larger capacity means the
            # same, and CP-SAT refuses bounds past 64-bit integers
            cap_list.append(min(int(x), net.n))
        if sum(cap_list) < net.n:
            raise GraphInputError(f"`capacity` covers only {sum(cap_list)} of the {net.n} nodes")
        counts = np.bincount(list(fixed_idx.values()), minlength=k) if fixed_idx else np.zeros(k)
        for c in range(k):
            if counts[c] > cap_list[c]:
                raise GraphInputError(
                    f"`fixed` puts {int(counts[c])} nodes in color {palette[c]!r}, "
                    f"over its capacity {cap_list[c]}"
                )
    cost_list = None
    if costs:
        cost_list = []
        for c, x in zip(palette, costs, strict=True):
            try:
                xf = float(x)
            except (TypeError, ValueError):
                raise GraphInputError(f"cost of color {c!r} must be a number, got {x!r}") from None
            if not np.isfinite(xf) or xf < 0:
                raise GraphInputError(f"cost of color {c!r} must be finite and >= 0, got {x!r}")
            cost_list.append(xf)
        if not np.isfinite(max(cost_list) * net.n):
            # the total of a coloring would overflow to inf, and inf ties every coloring
            raise GraphInputError(
                f"costs up to {max(cost_list):g} on {net.n} nodes: a coloring's total cost "
                "would overflow; scale the costs down"
            )
    nbrs = [[int(u) for u in net.in_neighbors(v)] for v in range(net.n)]
    return _Problem(net, k, palette, fixed_idx, cap_list, cost_list, nbrs)


def _need(notion: Notion) -> int:
    return 2 if notion in (Notion.COLORED_RS, Notion.CLASSIC_RS) else 3


# ============================================================================ CEGAR model
class _Cegar:
    """CP-SAT model over the coloring, refined by violating pairs."""

    def __init__(
        self, prob: _Problem, notion: Notion, r: int, s: int, *, workers: int = 1, seed: int = 0
    ):
        self.cp = require("ortools.sat.python.cp_model", "solvers")
        self.prob, self.notion, self.r, self.s = prob, notion, r, s
        self.need = _need(notion)
        m = self.cp.CpModel()
        n, k = prob.net.n, prob.k
        self.x = [[m.new_bool_var(f"x{v}_{c}") for c in range(k)] for v in range(n)]
        for v in range(n):
            m.add_exactly_one(self.x[v])
        for v, c in prob.fixed.items():
            m.add(self.x[v][c] == 1)
        if prob.cap is not None:
            for c in range(k):
                m.add(sum(self.x[v][c] for v in range(n)) <= prob.cap[c])
        for grp in prob.groups():
            for j in range(1, len(grp)):
                a, b = grp[j - 1], grp[j]
                for v in range(n):
                    m.add_bool_or([self.x[v][b].Not()] + [self.x[u][a] for u in range(v)])
        if prob.cost_int is not None:
            cost_int = prob.cost_int
            m.minimize(sum(cost_int[c] * self.x[v][c] for v in range(n) for c in range(k)))
        self.model = m
        self.solver = self.cp.CpSolver()
        self.solver.parameters.num_workers = workers
        self.solver.parameters.random_seed = seed
        # the model is re-solved after every learned pair; presolve costs more per round
        # than it saves on these small models (measured: about 6x faster at n = 16)
        self.solver.parameters.cp_model_presolve = False
        self._z: dict = {}
        self._atleast: dict = {}
        self.impossible: tuple[list[int], list[int]] | None = None
        self.n_pairs = 0

    # -- literals ---------------------------------------------------------------------------
    def _colors_at_least(self, outside: tuple[int, ...], need: int):
        """Literal implying ">= need distinct colors on outside" (False if |outside| < need)."""
        if len(outside) < need:
            return False
        key = (outside, need)
        lit = self._atleast.get(key)
        if lit is not None:
            return lit
        m, k = self.model, self.prob.k
        zs = []
        for c in range(k):
            z = self._z.get((outside, c))
            if z is None:
                z = m.new_bool_var("")
                m.add_bool_or([z.Not()] + [self.x[u][c] for u in outside])
                self._z[(outside, c)] = z
            zs.append(z)
        lit = m.new_bool_var("")
        m.add(sum(zs) >= need).only_enforce_if(lit)
        self._atleast[key] = lit
        return lit

    def _valid(self, v: int, S: set[int]):
        outside = tuple(u for u in self.prob.nbrs[v] if u not in S)
        if self.notion is not Notion.MONO and len(outside) >= self.r:
            return True
        return self._colors_at_least(outside, self.need)

    # -- one pair -------------------------------------------------------------------------
    def add_pair(self, S1: Sequence[int], S2: Sequence[int]) -> None:
        """Add "the pair (S1, S2) is fine" (a necessary condition of every good coloring)."""
        m = self.model
        A, B = {int(v) for v in S1}, {int(v) for v in S2}
        lits1 = [(v, self._valid(v, A)) for v in sorted(A)]
        lits2 = [(v, self._valid(v, B)) for v in sorted(B)]
        self.n_pairs += 1
        if not post_pair_fine(
            m,
            [lit for _, lit in lits1],
            [lit for _, lit in lits2],
            self.s,
            r_type=self.notion is not Notion.COLORED_RS,
            more_options=lambda: self._two_colors(lits1 + lits2),
        ):
            self.impossible = (sorted(A), sorted(B))

    def _two_colors(self, lits: list) -> list:
        """[literal implying "the valid nodes have >= 2 colors"], or [] when too few can be
        valid."""
        m = self.model
        both = [(v, lit) for v, lit in lits if lit is not False]
        options = []
        if len(both) >= 2:
            poly = m.new_bool_var("")
            qs = []
            for c in range(self.prob.k):
                q = m.new_bool_var("")
                supports = []
                for v, lit in both:
                    if lit is True:
                        supports.append(self.x[v][c])
                    else:
                        p = m.new_bool_var("")
                        m.add_implication(p, lit)
                        m.add_implication(p, self.x[v][c])
                        supports.append(p)
                m.add_bool_or([q.Not()] + supports)
                qs.append(q)
            m.add(sum(qs) >= 2).only_enforce_if(poly)
            options.append(poly)
        return options

    # -- solving --------------------------------------------------------------------------
    def solve(self, time_limit: float | None, hint: np.ndarray | None = None):
        """Returns ``(status_name, colors or None, objective_bound)``."""
        cp = self.cp
        if self.impossible is not None:
            return "infeasible", None, None
        if time_limit is not None:
            if time_limit <= 0:
                return "unknown", None, None
            self.solver.parameters.max_time_in_seconds = float(time_limit)
        self.model.clear_hints()
        if hint is not None:
            for v, c in enumerate(hint):
                for cc in range(self.prob.k):
                    self.model.add_hint(self.x[v][cc], int(cc == c))
        status = solve_cpsat(self.solver, self.model)
        if status == cp.INFEASIBLE:
            return "infeasible", None, None
        if status == cp.MODEL_INVALID:
            raise SolverError("CP-SAT rejected the coloring model: " + self.model.validate())
        if status not in (cp.OPTIMAL, cp.FEASIBLE):
            return "unknown", None, None
        cols = np.array(
            [
                next(c for c in range(self.prob.k) if self.solver.value(self.x[v][c]))
                for v in range(self.prob.net.n)
            ],
            dtype=np.int64,
        )
        # optimal for rounded costs is not optimal for the costs given
        optimal = status == cp.OPTIMAL and self.prob.cost_exact
        bound = None
        if self.prob.cost is not None and optimal:
            # the optimum itself, summed as the reported cost is
            bound = float(sum(self.prob.cost[int(c)] for c in cols))
        elif self.prob.cost is not None and self.prob.cost_exact:
            # CP-SAT's bound is a double, perhaps rounded up past the integer it stands for
            b = self.solver.best_objective_bound
            bound = _cost_below(max(0, math.floor(b - math.ulp(b))), self.prob.cost_scale)
        return ("optimal" if optimal else "feasible"), cols, bound


def _cegar(
    prob: _Problem,
    notion: Notion,
    r: int,
    s: int,
    learned: list,
    deadline,
    hint=None,
    seed: int = 0,
):
    """Run the CEGAR loop at one level.

    Returns ``(status, colors, optimal, bound, iterations, impossible_pair)`` with status
    ``"feasible" | "infeasible" | "unknown"``. ``learned`` (pairs) is extended in place.
    """
    cg = _Cegar(prob, notion, r, s, seed=seed)
    for S1, S2 in learned:
        cg.add_pair(S1, S2)
    its = 0
    while True:
        status, cols, bound = cg.solve(_engine.remaining(deadline), hint)
        if status == "infeasible":
            return "infeasible", None, True, None, its, cg.impossible
        if status == "unknown":
            return "unknown", None, False, None, its, None
        its += 1
        holds, pair, _ = _engine.check(
            prob.coloring_network(cols), notion, r, s, time_limit=_engine.remaining(deadline)
        )
        if holds is None:  # the check ran out of time: the candidate is not verified
            return "unknown", None, False, None, its, None
        if holds:
            return "feasible", cols, status == "optimal", bound, its, None
        if pair is None:
            raise SolverError("the engine gave no violating pair for a failing check")
        S1, S2 = pair[0].tolist(), pair[1].tolist()
        learned.append((S1, S2))
        cg.add_pair(S1, S2)
        if _EXTEND:
            # each set against everything else is a necessary condition too; it often
            # cuts colorings the original pair does not
            everyone = set(range(prob.net.n))
            rest1, rest2 = sorted(everyone - set(S1)), sorted(everyone - set(S2))
            if rest1 != sorted(S2):
                learned.append((S1, rest1))
                cg.add_pair(S1, rest1)
            if rest2 != sorted(S1):
                learned.append((rest2, S2))
                cg.add_pair(rest2, S2)
        hint = cols


# ============================================================================ local search
class _PairEval:
    """Fast re-evaluation of learned pairs under a changing coloring (pure Python)."""

    def __init__(self, prob: _Problem, notion: Notion, r: int, s: int):
        self.prob, self.notion, self.r, self.s = prob, notion, r, s
        self.need = _need(notion)
        self.pairs: list = []
        self.touch: list[set[int]] = []

    def add(self, S1, S2) -> None:
        entry = []
        touch: set[int] = set()
        for S in (set(S1), set(S2)):
            side = []
            for v in sorted(S):
                outside = tuple(u for u in self.prob.nbrs[v] if u not in S)
                const = self.notion is not Notion.MONO and len(outside) >= self.r
                side.append((v, outside, const))
                touch.add(v)
                touch.update(outside)
            entry.append(side)
        self.pairs.append(entry)
        self.touch.append(touch)

    def violated(self, idx: int, col: np.ndarray) -> bool:
        valid_sets = []
        for side in self.pairs[idx]:
            valid_sets.append(
                [
                    v
                    for v, outside, const in side
                    if const or len({int(col[u]) for u in outside}) >= self.need
                ]
            )
        if self.notion is not Notion.COLORED_RS:
            return not valid_sets[0] and not valid_sets[1]
        s1, s2 = self.pairs[idx]
        if len(valid_sets[0]) == len(s1) or len(valid_sets[1]) == len(s2):
            return False
        X = valid_sets[0] + valid_sets[1]
        if len({int(col[v]) for v in X}) >= 2:
            return False
        return len(X) < self.s

    def count(self, col: np.ndarray) -> int:
        return sum(self.violated(i, col) for i in range(len(self.pairs)))


def _random_coloring(prob: _Problem, rng: np.random.Generator) -> np.ndarray:
    n, k = prob.net.n, prob.k
    cols = np.full(n, -1, dtype=np.int64)
    for v, c in prob.fixed.items():
        cols[v] = c
    free = [v for v in range(n) if cols[v] < 0]
    rng.shuffle(free)
    if prob.cap is None:
        cols[free] = rng.integers(k, size=len(free))
        return cols
    left = list(prob.cap)
    for c in prob.fixed.values():
        left[c] -= 1
    for v in free:
        opts = [c for c in range(k) if left[c] > 0]
        c = opts[int(rng.integers(len(opts)))]
        cols[v] = c
        left[c] -= 1
    return cols


def _local_search(
    prob: _Problem, ev: _PairEval, col: np.ndarray, rng, deadline, max_steps: int
) -> np.ndarray:
    """Min-conflicts recoloring over the learned pairs (capacities and fixed kept)."""
    col = col.copy()
    counts = np.bincount(col, minlength=prob.k)
    viol = [i for i in range(len(ev.pairs)) if ev.violated(i, col)]
    best, best_col = len(viol), col.copy()
    for _ in range(max_steps):
        if not viol or (deadline is not None and time.perf_counter() > deadline):
            break
        i = viol[int(rng.integers(len(viol)))]
        movable = [v for v in ev.touch[i] if v not in prob.fixed]
        if not movable:
            break
        moves = []
        for v in movable:
            for c in range(prob.k):
                if c == col[v] or (prob.cap is not None and counts[c] >= prob.cap[c]):
                    continue
                moves.append((v, c))
        if not moves:
            break
        if rng.random() < 0.1:
            v, c = moves[int(rng.integers(len(moves)))]
        else:
            scored = []
            for v, c in moves:
                old = col[v]
                col[v] = c
                scored.append((ev.count(col), v, c))
                col[v] = old
            lo = min(t[0] for t in scored)
            ties = [t for t in scored if t[0] == lo]
            _, v, c = ties[int(rng.integers(len(ties)))]
        counts[col[v]] -= 1
        counts[c] += 1
        col[v] = c
        viol = [j for j in range(len(ev.pairs)) if ev.violated(j, col)]
        if len(viol) < best:
            best, best_col = len(viol), col.copy()
    return best_col if best < len(viol) else col


def _heuristic(
    prob: _Problem,
    notion: Notion,
    r: int,
    s: int,
    deadline,
    rng,
    init: np.ndarray | None = None,
    max_rounds: int = 200,
):
    """Local search with the engine in the loop. Returns ``(colors|None, proven, its)``."""
    ev = _PairEval(prob, notion, r, s)
    col = init.copy() if init is not None else _random_coloring(prob, rng)
    its = 0
    seen: set[bytes] = set()
    for _ in range(max_rounds):
        if deadline is not None and time.perf_counter() > deadline:
            break
        # a coloring already checked fails again: restart at random instead, and stop when
        # that is not new either (e.g. k = 1 or everything fixed: one coloring exists)
        if col.tobytes() in seen:
            col = _random_coloring(prob, rng)
            if col.tobytes() in seen:
                break
        seen.add(col.tobytes())
        holds, pair, proven = _engine.check(
            prob.coloring_network(col), notion, r, s, time_limit=_engine.remaining(deadline)
        )
        its += 1
        if holds:
            return col, proven, its
        if holds is None:
            # the check ran out of time (it had all that was left): the candidate is
            # returned unverified rather than thrown away
            return col, False, its
        if pair is None:
            break
        ev.add(pair[0].tolist(), pair[1].tolist())
        col = _local_search(prob, ev, col, rng, deadline, max_steps=50 + 5 * prob.net.n)
    return None, False, its


# ============================================================================ front door
def _cheap_infeasible(
    prob: _Problem, notion: Notion, r: int
) -> tuple[str, Certificate | None] | None:
    """Necessary conditions no coloring can fix (proof-backed)."""
    net = prob.net
    # one node has no pair at all, so it meets every target; from two nodes on Theorem 4
    # holds (no coloring with fewer than five colors is mono-chromatic robust)
    if notion is Notion.MONO and net.n >= 2 and (prob.k < 5 or net.n < 5):
        # five colors take five nodes: with fewer nodes, say so (k is capped at n, so
        # "k=4" would answer a user who asked for six colors)
        short = (
            f"the graph has only {net.n} nodes, so a coloring has at most {net.n} colors"
            if net.n < 5
            else f"k={prob.k}"
        )
        return (f"Theorem 4: mono-chromatic robustness needs at least five colors ({short})", None)
    # a node of in-degree below min(r, need) is never valid; two such singletons violate
    need = _need(notion)
    lim = need if notion is Notion.MONO else min(r, need)
    weak = [v for v in range(net.n) if len(prob.nbrs[v]) < lim]
    if len(weak) >= 2:
        a, b = net.labels[weak[0]], net.labels[weak[1]]
        return (
            f"nodes {a!r} and {b!r} have in-degree < {lim}: neither can ever be valid, so "
            f"the pair ({{{a!r}}}, {{{b!r}}}) violates the target under every coloring",
            Certificate.from_labels([a], [b]),
        )
    return None


#: share of a time limit, at most FIGURE_GRACE seconds, kept for the result's figures
#: after the search (exact figures at n = 30 took a minute or more past a 15 s limit)
FIGURE_SHARE = 0.2
FIGURE_GRACE = 5.0

#: seconds the figures get at least, even when the search ran late
FIGURE_MIN_SECONDS = 0.5


def _figures(
    prob: _Problem,
    cols: np.ndarray,
    target: Target | None,
    feasible: bool | None,
    deadline: float | None = None,
    known_F: tuple[int | None, bool] | None = None,
) -> dict:
    """The figures of a result. ``known_F``: the search's colored F_total of ``cols``,
    ``(value, proven)`` as :func:`_engine.f_total` gives it, kept when proven and else the
    start of a new try (the figures get less time than the search had)."""
    net = prob.coloring_network(cols)
    fig: dict[str, Any] = {}
    # ``deadline`` is the call's: the search left the figures their share of the limit;
    # checks the exact engine cannot finish in that time go to an integer program
    late = None if deadline is None else max(deadline, time.perf_counter() + FIGURE_MIN_SECONDS)
    if known_F is None and feasible and target is not None and target.kind == "F_total":
        known_F = (target.F, False)  # a verified coloring meets (F+1, F+1) with coloring
    if known_F is not None and known_F[1]:
        fig.update({"colored.F_total": known_F[0], "colored.F_total_proven": True})
    elif net.n <= _engine.exact_limit():
        start = -1 if known_F is None or known_F[0] is None else known_F[0]
        F, proven = _engine.f_total(net, colored=True, start=start, deadline=late)
        fig.update({"colored.F_total": F, "colored.F_total_proven": proven})
    else:
        # past the exact engine F_total is not computed here (it would need many
        # time-consuming bound computations); "null" with proven false = not computed
        fig.update({"colored.F_total": None, "colored.F_total_proven": False})
    if target is not None and not target.maximize:
        notion, r, s = target.params
        # the search's time limit covers this check too, give or take a second
        left = _engine.remaining(late)
        tl = 30.0 if left is None else min(30.0, max(1.0, left))
        holds, _, _ = _engine.check(net, notion, r, s, time_limit=tl)
        fig["target_met"] = holds
        if target.kind == "r" and net.n <= _engine.exact_limit():
            # an r (or F_local) target: say what r the coloring reaches, not only F_total
            r_col, proven = _engine.colored_r(net, deadline=late)
            fig["colored.r"] = r_col  # None = unbounded (mono-chromatic robust) when proven
            fig["colored.F_local"] = None if r_col is None else (r_col - 1) // 2
            fig["colored.r_proven"] = proven
    fig["colors_used"] = int(len(np.unique(cols)))
    fig["largest_class"] = int(np.bincount(cols).max())
    if prob.cost is not None:
        fig["cost"] = float(sum(prob.cost[int(c)] for c in cols))
    return fig


def _result(
    prob,
    cols,
    target,
    feasible,
    proven,
    bound,
    method,
    t0,
    its,
    reason=None,
    cert=None,
    notes=(),
    deadline=None,
    known_F=None,
) -> ColoringResult:
    lab = None if cols is None else prob.labelled(cols)
    if cols is not None and not prob.cost_exact and method == "exact":
        notes = (
            *notes,
            "the costs need more digits (or orders of magnitude) than CP-SAT's 64-bit "
            "integers hold and were rounded: the cost is minimal for the rounded costs, "
            f"within {prob.net.n / prob.cost_scale:.3g} of the least for these",
        )
    return ColoringResult(
        lab,
        None if lab is None else prob.net.with_coloring(lab),
        {} if cols is None else _figures(prob, cols, target, feasible, deadline, known_F),
        feasible,
        proven,
        bound,
        method,
        time.perf_counter() - t0,
        its,
        str(target),
        prob.k,
        reason,
        cert,
        tuple(notes),
    )


def design_coloring(
    G: Any,
    k: int,
    target: str | Target,
    *,
    fixed: Mapping[Hashable, Hashable] | None = None,
    capacity: Sequence[int] | Mapping[Hashable, int] | None = None,
    cost: Sequence[float] | Mapping[Hashable, float] | None = None,
    method: str = "auto",
    time_limit: float | None = None,
    seed: int | None = None,
) -> ColoringResult:
    """Choose node colors (at most k) that reach a robustness target or maximise F_total.

    Parameters
    ----------
    G : networkx graph or Network
        Its own colors are ignored (except through ``fixed``).
    k : int
        Number of colors available (>= 1). Colors that ``capacity`` / ``cost`` do not name
        are interchangeable and a coloring uses at most n of them, so such a k is capped
        at n (the result's ``k``).
    target : str or Target
        ``F_total=F``, ``F_local=F`` (= ``r=2F+1``), ``rs=R,S``, ``r=R``, ``mono`` (colored
        notions) or ``max:F_total``.
    fixed : mapping, optional
        ``node -> color`` for nodes whose color is given.
    capacity : list of k ints or dict color -> int, optional
        Maximum number of nodes per color. A dict also names the colors; entry i of a
        list is the color i (the colors are then 0..k-1, or "0".."k-1" when the
        ``fixed`` colors are strings, and ``fixed`` must use them).
    cost : list of k numbers or dict color -> number, optional
        Cost per node of each color (a list as for ``capacity``); the cheapest coloring
        reaching the target is returned (for ``max:F_total``: the cheapest at the maximal
        F).
    method : {"auto", "exact", "heuristic"}
        ``"auto"``: exact CEGAR CP-SAT up to :data:`EXACT_DESIGN_MAX_NODES` nodes, local
        search beyond.
    time_limit : float, optional
        Seconds for the whole call (the search stops early enough to leave the result's
        figures ``FIGURE_SHARE`` of it, at most ``FIGURE_GRACE`` seconds); an unfinished
        exact run returns its best with ``proven_optimal=False``. The heuristic defaults to
        60 s.
    seed : int, optional
        Seeds random initial colorings and the local search.

    Returns
    -------
    ColoringResult

    Raises
    ------
    GraphInputError
        k < 1, a capacity that cannot cover all nodes, unknown fixed nodes, fixed colors
        outside the palette, bad target or method.

    Notes
    -----
    Cost: each CEGAR round is one CP-SAT solve plus one exact engine check
    (outside(C n 2^n)); the number of rounds is the number of violating pairs learned
    (typically tens to a few hundred at n <= 20).

    Examples
    --------
    >>> import networkx as nx
    >>> res = design_coloring(nx.complete_graph(5), 5, "mono")
    >>> res.feasible, res.figures["colors_used"]
    (True, 5)
    """
    t0 = time.perf_counter()
    tgt = parse_target(target)
    if tgt.classic:
        raise GraphInputError("design_coloring takes colored targets; drop classic=True")
    if method not in _METHODS:
        raise GraphInputError(f"unknown method {method!r}; valid methods: {', '.join(_METHODS)}")
    time_limit = check_time_limit(time_limit)
    prob = _problem(G, k, fixed, capacity, cost)
    if method == "auto":
        method = (
            "exact"
            if prob.net.n <= min(EXACT_DESIGN_MAX_NODES, _engine.exact_limit())
            else "heuristic"
        )
    if method == "exact" and prob.net.n > _engine.exact_limit():
        raise GraphInputError(
            f"method 'exact' needs n <= {_engine.exact_limit()} (the exact engine), the graph "
            f"has {prob.net.n} nodes; use method='heuristic' (CLI: --method heuristic)"
        )
    end = None if time_limit is None else t0 + float(time_limit)
    if method == "heuristic" and end is None:
        end = t0 + 60.0
    # the search stops early enough to leave the result's figures their share of the limit
    deadline = None if end is None else end - min(FIGURE_GRACE, FIGURE_SHARE * (end - t0))
    rng = as_rng(seed)
    if tgt.maximize:
        return _maximize(prob, tgt, method, deadline, rng, t0, end)
    notion, r, s = tgt.params
    cheap = _cheap_infeasible(prob, notion, r)
    if cheap is not None:
        return _result(prob, None, tgt, False, True, None, "theorem", t0, 0, cheap[0], cheap[1])
    if method == "exact":
        learned: list = []
        status, cols, optimal, bound, its, imp = _cegar(
            prob, notion, r, s, learned, deadline, seed=int(rng.integers(2**31 - 1))
        )
        if status == "infeasible":
            cert = None
            reason = (
                f"no coloring with {prob.k} colors meets {tgt.describe()}: CP-SAT proved "
                f"the {len(learned)} necessary pair conditions learned unsatisfiable"
            )
            if imp is not None:
                cert = Certificate.from_labels(
                    prob.net.label_list(imp[0]), prob.net.label_list(imp[1])
                )
                reason = (
                    f"no coloring with {prob.k} colors meets {tgt.describe()}: the pair "
                    f"S1={list(cert.S1)}, S2={list(cert.S2)} violates it under every "
                    "coloring"
                )
            return _result(prob, None, tgt, False, True, None, "exact", t0, its, reason, cert)
        if status == "unknown":
            return _result(
                prob,
                None,
                tgt,
                None,
                False,
                None,
                "exact",
                t0,
                its,
                "time limit reached before a coloring was found or ruled out",
            )
        proven = prob.cost is None or optimal
        return _result(prob, cols, tgt, True, proven, bound, "exact", t0, its, deadline=end)
    cols, proven, its = _heuristic(prob, notion, r, s, deadline, rng)
    if cols is None:
        return _result(
            prob,
            None,
            tgt,
            None,
            False,
            None,
            "heuristic",
            t0,
            its,
            "local search found no coloring meeting the target (not a proof)",
        )
    return _result(
        prob,
        cols,
        tgt,
        True if proven else None,
        False,
        None,
        "heuristic",
        t0,
        its,
        None
        if proven
        else "a candidate coloring was found, but checking it did not finish "
        "within the time limit (not verified)",
        deadline=end,
    )


def _maximize(prob: _Problem, tgt: Target, method: str, deadline, rng, t0, end) -> ColoringResult:
    n = prob.net.n
    # incumbent from cheap colorings: random ones and, when it fits in k colors, DSATUR
    starts = [_random_coloring(prob, rng) for _ in range(3)]
    if not prob.fixed and prob.cap is None:
        import networkx as nx

        und = prob.net.to_networkx()
        und = und.to_undirected() if prob.net.directed else und
        ds = nx.greedy_color(und, strategy="DSATUR")
        if max(ds.values()) + 1 <= prob.k:
            starts.append(np.array([ds[lab] for lab in prob.net.labels], dtype=np.int64))
    best_F: int | None = -1
    best_proven = False
    best = starts[0]
    for c in starts:
        F, F_proven = _engine.f_total(prob.coloring_network(c), colored=True, deadline=deadline)
        if F is None or (best_F is not None and best_F < F):
            best_F, best, best_proven = F, c, F_proven
        if best_F is None:
            break
    its = len(starts)
    learned: list = []
    level_of_best, level_optimal = None, False
    proven, bound = False, None
    notes: list[str] = []
    stopped_at: int | None = None
    while True:
        if best_F is None:  # unbounded: nothing above it
            proven, bound = True, None
            break
        F = best_F + 1
        if n < F + 1:
            proven, bound = True, best_F
            break
        if method == "exact":
            status, cols, optimal, _, k_its, _ = _cegar(
                prob,
                Notion.COLORED_RS,
                F + 1,
                F + 1,
                learned,
                deadline,
                hint=best,
                seed=int(rng.integers(2**31 - 1)),
            )
        else:
            cols, ok, k_its = _heuristic(
                prob, Notion.COLORED_RS, F + 1, F + 1, deadline, rng, init=best
            )
            status = "feasible" if cols is not None and ok else "unknown"
        its += k_its
        if status == "infeasible":
            proven, bound = True, best_F
            break
        if status == "unknown":
            stopped_at = F
            break
        best = cols
        best_F, best_proven = _engine.f_total(
            prob.coloring_network(cols), colored=True, start=F, deadline=deadline
        )
        level_of_best = F
        # whether CP-SAT proved that level's cost minimal (not when the costs were rounded
        # or its time ran out)
        level_optimal = method == "exact" and optimal
    # the last CEGAR level already gave the cheapest coloring at best_F (levels are >= 0)
    cheapest_known = level_of_best is not None and level_of_best == best_F
    if prob.cost is not None and cheapest_known:
        proven = proven and level_optimal
    if prob.cost is not None and method == "exact" and not cheapest_known:
        if best_F == -1:
            # every coloring is at F_total = -1: the cheapest one, with no pair to respect
            status, cols, _ = _Cegar(prob, Notion.COLORED_RS, 1, 1).solve(
                _engine.remaining(deadline), best
            )
            optimal = status == "optimal"
            its += 1
        else:
            # the cheapest coloring at the best level, (F+1, F+1) with coloring; unbounded
            # is (n+1, n+1): no node counts by degree there, so no larger pair differs
            level = n + 1 if best_F is None else best_F + 1
            status, cols, optimal, _, k_its, _ = _cegar(
                prob, Notion.COLORED_RS, level, level, learned, deadline, hint=best
            )
            its += k_its
        if cols is not None:
            best = cols
            proven = proven and optimal
            # the cheaper coloring meets the level: best_F is a lower bound of its F_total
            # (unbounded stays so: the level is (n+1, n+1))
            best_proven = best_proven and best_F is None
        else:
            proven = False
    if prob.cost is not None and method != "exact":
        proven = False  # the local search never minimises the cost
    res = _result(
        prob,
        best,
        tgt,
        True,
        proven,
        bound,
        method,
        t0,
        its,
        notes=notes,
        deadline=end,
        known_F=(best_F, best_proven),
    )
    if stopped_at is None:
        return res
    # the result's figures, with their share of the time, can know more than the search did
    figF, figF_proven = res.figures["colored.F_total"], res.figures["colored.F_total_proven"]
    if figF is None and figF_proven and prob.cost is None:
        # unbounded is the maximum: nothing is left to search
        return replace(res, proven_optimal=True, bound=None)
    note = f"stopped at F={stopped_at}: time limit or heuristic gave up"
    if figF is not None and figF >= stopped_at:
        exact = "" if figF_proven else "at least "
        note += f" (the coloring kept reaches colored F_total {exact}{figF})"
    return replace(res, notes=(*res.notes, note))


def min_colors(
    G: Any,
    target: str | Target,
    *,
    max_k: int | None = None,
    fixed: Mapping[Hashable, Hashable] | None = None,
    method: str = "auto",
    time_limit: float | None = None,
    seed: int | None = None,
) -> ColoringResult:
    """Smallest number of colors k for which some coloring meets ``target``.

    Tries k = 1, 2, ... (mono-chromatic robustness starts at 5, Theorem 4) up to ``max_k``
    (default n). ``proven_optimal`` is True when every smaller k was proven infeasible and
    the found coloring is verified. Returns the :class:`ColoringResult` of the smallest
    feasible k (``feasible=False`` if even ``max_k`` colors cannot do it).
    """
    t0 = time.perf_counter()
    tgt = parse_target(target)
    if tgt.maximize:
        raise GraphInputError(
            "the fewest colors need a yes/no target (e.g. F_total=F), not 'max:F_total'"
        )
    time_limit = check_time_limit(time_limit)
    # its own colors play no part (partial ones included), as in design_coloring
    net = as_network(G, color_attr=None)
    max_k = net.n if max_k is None else check_int("max_k", max_k, 1)
    n_fixed = len(set((fixed or {}).values()))
    all_proven = True
    last = None
    start = max(1, n_fixed)
    if tgt.kind == "mono":
        start = max(start, 5)
    if start > max_k:
        res = design_coloring(
            net, max_k, tgt, fixed=fixed, method=method, time_limit=time_limit, seed=seed
        )
        # feasible here only on one node (no pair at all): one color is the least
        if res.feasible and res.proven_optimal:
            return replace(res, bound=1, k=1)
        return res
    deadline = None if time_limit is None else t0 + time_limit
    for k in range(start, max_k + 1):
        left = _engine.remaining(deadline)
        if left is not None and left <= 0:
            break
        if left is not None:
            # an undecided small k must not eat the time of the next ones
            left /= min(3, max_k - k + 1)
        res = design_coloring(net, k, tgt, fixed=fixed, method=method, time_limit=left, seed=seed)
        last = res
        if res.feasible:
            proven = all_proven and res.feasible is True
            return ColoringResult(
                res.coloring,
                res.network,
                res.figures,
                True,
                proven,
                k if proven else None,
                res.method,
                time.perf_counter() - t0,
                res.iterations,
                res.target,
                k,
                res.reason,
                res.certificate,
                res.notes,
            )
        if res.feasible is None:
            all_proven = False
    if last is None:  # the time limit was gone before the first k: undecided, as in design
        return ColoringResult(
            None,
            None,
            {},
            None,
            False,
            None,
            method,
            time.perf_counter() - t0,
            0,
            str(tgt),
            start,
            "time limit reached before any number of colors was tried",
        )
    return ColoringResult(
        None,
        None,
        {},
        False if all_proven else None,
        all_proven,
        None,
        last.method,
        time.perf_counter() - t0,
        last.iterations,
        last.target,
        last.k,
        last.reason,
        last.certificate,
        last.notes,
    )
