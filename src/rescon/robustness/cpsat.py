"""CP-SAT backend (OR-Tools): proven robustness answers and bounds beyond exact reach.

Every notion of SPEC §2 is the exact 0/1 model of :func:`~rescon.robustness._ip_common.
violation_model` ("a violating pair exists"), solved by CP-SAT with the S1/S2 swap broken,
``NUM_WORKERS`` workers and a hint (warm start) from the heuristic pairs of
:mod:`rescon.robustness.heuristic`, grown by :func:`~rescon.robustness._ip_common.close_pair`
to fit the models' maximality rows. A decision is

* *violated* -- with a pair, re-checked by :func:`~rescon.robustness.notions.pair_violates`;
* *holds* -- the model is proven infeasible;
* *unknown* -- the time limit came first (``holds=None``, never a guess).

The figures are searched as in :func:`~rescon.robustness._ip_common.build_report`:
heuristic pairs give the starting upper bound (usually tight), CP-SAT proves the lower
bound by infeasibility one step below, or returns a better pair. Cheap bounds first:
1-robustness is decided by the condensation (source components), classic max r <= min
in-degree (pairs ``({v}, V - {v})``), colored figures start at the classic ones, and at most
four colors rule out mono-chromatic robustness (SPEC §2).

Reference: the first MILP for r- and (r, s)-robustness is Usevitch & Panagou,
arXiv:1810.01784 (see :mod:`rescon.robustness.milp`); the colored models are new here.
"""

from __future__ import annotations

import functools
import itertools

from rescon._interrupt import solve_cpsat
from rescon.errors import SolverError, require
from rescon.network import Network
from rescon.robustness import _ip_common as ipc
from rescon.robustness.api import is_dense
from rescon.robustness.notions import Notion
from rescon.robustness.results import CheckResult, RobustnessReport

__all__ = ["DENSE_CLASSIC_LINEARIZATION", "NUM_WORKERS", "check", "decide", "figure", "report"]

#: CP-SAT search workers. Most decisions here end in an infeasibility proof, where one
#: sequential worker beat two on the 2-core machine this was tuned on (random 10-regular
#: graph, n = 150, proof of 4-robustness: 14 s with 1 worker, 46 s with 2); set it to 2 or
#: more on an idle multi-core machine to let CP-SAT run its portfolio.
NUM_WORKERS = 1

#: CP-SAT ``linearization_level`` per notion (others: the solver default, 1). The LP
#: relaxation of the classic-r model is useless (x = y = 1/2 satisfies every row), so pure
#: clause learning is faster: random 10-regular graph, n = 150, proof of 4-robustness,
#: 35 s at level 1, 11 s at level 0, undecided after 60 s at level 2 (one worker). The
#: colored (r, s) model is the opposite: its color indicators give the LP something to
#: bite on (colored F_total of a 3-colored G(70, 12/69): 0.82 s at level 1, 0.27 s at
#: level 2; circulant n = 80, offsets 1..4, proof of (3, 3): open after 15 s at levels 0
#: and 1, 3.8 s at level 2).
LINEARIZATION = {Notion.CLASSIC_R: 0, Notion.COLORED_RS: 2}

#: ``linearization_level`` of the classic-r model on dense graphs (:func:`~rescon.robustness.
#: api.is_dense`), where the LP does bite: proof of classic max r, one worker, 60 s limit,
#: G(40, 0.7): 23 s at level 2, open at levels 0 and 1; G(40, 0.5): 21 s at level 2, 43 s at
#: level 0.
DENSE_CLASSIC_LINEARIZATION = 2

#: Notions whose models CP-SAT solves faster without its presolve (one worker, level-0
#: linearization): classic r proofs of 4-robustness took 6.8 s instead of 11 s on a random
#: 10-regular graph with n = 150, 0.25 s instead of 0.49 s at n = 100, 0.003 s instead of
#: 0.018 s on the circulant n = 80 (offsets 1..4), where presolve dominated the run.
NO_PRESOLVE = frozenset({Notion.CLASSIC_R})


def _cp():
    return require("ortools.sat.python.cp_model", "solvers")


def _to_cpsat(m: ipc.LinModel):
    cp = _cp()
    model = cp.CpModel()
    v = [model.NewBoolVar(f"b{i}") for i in range(m.n_vars)]
    wsum = cp.LinearExpr.weighted_sum
    for terms, lo, hi, enf in m.cons:
        # weighted_sum builds one flat expression (Python's sum nests one node per term)
        expr = wsum([v[i] for i, _ in terms], [c for _, c in terms]) if terms else 0
        lo_i = int(lo) if lo != float("-inf") else -(1 << 40)
        hi_i = int(hi) if hi != float("inf") else (1 << 40)
        ct = model.AddLinearConstraint(expr, lo_i, hi_i)
        if enf is not None:
            lit = v[enf[0]] if enf[1] == 1 else v[enf[0]].Not()
            ct.OnlyEnforceIf(lit)
    if m.objective:
        model.Minimize(sum(c * v[i] for i, c in m.objective))
    return model, v


def _solve(
    m: ipc.LinModel,
    gd: ipc.GraphData,
    time_limit: float | None,
    hint: ipc.Pair | None,
    progress: bool,
    notion: Notion | None = None,
):
    cp = _cp()
    model, v = _to_cpsat(m)
    if hint is not None:
        A, B = ipc.swapped_hint(gd, hint, colored=notion is None or notion.colored)
        for i in range(gd.n):
            # int, not bool: OR-Tools 9.9 refused a Python bool as a hint value
            model.AddHint(v[m.x[i]], int(A[i]))
            model.AddHint(v[m.y[i]], int(B[i]))
    solver = cp.CpSolver()
    solver.parameters.num_workers = NUM_WORKERS
    if notion is Notion.CLASSIC_R and is_dense(gd.net):
        solver.parameters.linearization_level = DENSE_CLASSIC_LINEARIZATION
    elif notion in LINEARIZATION:
        solver.parameters.linearization_level = LINEARIZATION[notion]
    if notion in NO_PRESOLVE:
        solver.parameters.cp_model_presolve = False
    if time_limit is not None:
        solver.parameters.max_time_in_seconds = max(0.01, float(time_limit))
    solver.parameters.log_search_progress = bool(progress)
    if progress:
        solver.log_callback = lambda line: ipc.say(True, "cpsat", line)
    status = solve_cpsat(solver, model)
    return cp, solver, status, v


def _budget(gd: ipc.GraphData, time_limit: float | None, left: float | None = None) -> float:
    """Seconds for the pair search once a quick proof failed: the heuristic's own budget,
    or up to a quarter of a generous time limit (at most 0.15 s per node, so small graphs
    go back to CP-SAT soon), never more than the ``left`` seconds of the time limit. On a
    random 10-regular graph with n = 200 the pair breaking r = 5 took the annealer 10-40 s
    or more, where the proof of the next step takes about 15 minutes anyway."""
    from rescon.robustness import heuristic

    base = heuristic.budget_for(gd)
    if time_limit is not None:
        base = max(base, min(0.25 * time_limit, 0.15 * gd.n))
    return base if left is None else min(base, left)


def decide(
    gd: ipc.GraphData,
    notion: Notion,
    r: int,
    s: int,
    time_limit: float | None = None,
    hint: ipc.Pair | None = None,
    *,
    progress: bool = False,
) -> tuple[str, ipc.Pair | None]:
    """One CP-SAT decision: ``(status, pair)`` with status ``"holds"``, ``"violated"`` or
    ``"unknown"``; the pair (internal masks) violates ``notion`` at (r, s)."""
    if gd.n < 2 or ipc.fiedler_refutes(gd, notion, r, s):
        # the Fiedler size bound alone asks for two disjoint sets of more than n nodes
        return ipc.HOLDS, None
    m = ipc.violation_model(gd, notion, r, s)
    if hint is not None:
        hint = ipc.close_pair(gd, hint, notion, r)
    cp, solver, status, v = _solve(m, gd, time_limit, hint, progress, notion)
    if status in (cp.OPTIMAL, cp.FEASIBLE):
        pair = ipc.decode(gd, m, [solver.Value(b) for b in v])
        if not ipc.pair_violates_idx(gd, pair, notion, r, s):
            raise SolverError(f"internal error: CP-SAT pair does not violate {notion.value}")
        return ipc.VIOLATED, pair
    if status == cp.INFEASIBLE:
        return ipc.HOLDS, None
    if status == cp.MODEL_INVALID:
        raise SolverError("internal error: CP-SAT rejected the robustness model")
    return ipc.UNKNOWN, None


def check(
    net: Network,
    notion: Notion | str,
    r: int | None = None,
    s: int | None = None,
    *,
    time_limit: float | None = None,
    progress: bool = False,
) -> CheckResult:
    """Backend protocol: decide ``notion`` at (r, s); heuristic pairs first, then CP-SAT.

    ``holds=None`` (and ``proven=False``) only when the time limit stops CP-SAT before a
    proof or a pair.
    """
    _cp()

    def solve(gd, notion, r, s, left, pairs):
        hint = min(pairs, key=lambda p: ipc.first_failure(gd, p, "classic_r"), default=None)
        return decide(gd, notion, r, s, left, hint, progress=progress)

    return ipc.check_with_solver(
        net,
        notion,
        r,
        s,
        method="cpsat",
        decide=solve,
        time_limit=time_limit,
        progress=progress,
    )


def report(
    net: Network, *, time_limit: float | None = None, progress: bool = False
) -> RobustnessReport:
    """Backend protocol: every figure of SPEC §2, proven where the time allows.

    Figures the time limit leaves open are :meth:`Figure.bounds` (proven lower and upper
    bounds with the pair behind the upper one), never unproven values.
    """
    from rescon.robustness import heuristic

    _cp()
    clock = ipc.Clock(time_limit)
    gd = ipc.GraphData.of(net)
    pairs = heuristic.all_pairs(gd, effort=2, budget=0.0, deadline=clock.at(ipc.HEURISTIC_SHARE))

    def dec(notion, r, s, tl, hint):
        return decide(gd, notion, r, s, tl, hint, progress=False)

    seeds = itertools.count()  # a repeated pair search starts afresh

    def more(known, left):
        return heuristic.intensify_classic_r(
            gd, known, budget=_budget(gd, time_limit, left), first=True, seed=next(seeds)
        )

    def mono(tl):
        return decide(gd, Notion.MONO, 1, 1, tl, None)

    return ipc.build_report(
        net,
        method="cpsat",
        decide=dec,
        pairs=pairs,
        clock=clock,
        progress=progress,
        mono_decide=mono,
        intensify=more,
    )


def figure(net: Network, name: str, *, time_limit: float | None = None, progress: bool = False):
    """One figure alone (``"classic_r"``, ``"colored_r"``, ``"classic_F"``, ``"colored_F"``
    = F_total): heuristic upper bound, then CP-SAT proofs. Used by the benchmark."""
    from rescon.robustness import heuristic

    _cp()
    clock = ipc.Clock(time_limit)
    gd = ipc.GraphData.of(net)
    # cheap pairs first (peeled cuts, no tabu): when their bound is tight, a quick proof
    # ends the search; the tabu searches only run when that quick proof fails
    classic = name == "classic_r"
    pairs = heuristic.figure_pairs(
        gd,
        name,
        effort=0 if classic else 2,
        budget=0.0,
        classic_only=classic,
        deadline=clock.at(ipc.HEURISTIC_SHARE),
    )

    def dec(notion, r, s, tl, hint):
        return decide(gd, notion, r, s, tl, hint)

    @functools.cache
    def tabu_pairs() -> list:
        # the tabu-refined cuts: computed once, however often the search intensifies; they
        # run when the quick proof has failed, so they may take up to half the time limit
        return heuristic.candidate_pairs(
            gd, effort=2, budget=0.0, classic_only=classic, deadline=clock.at(0.5)
        )

    seeds = itertools.count()  # a repeated pair search starts afresh

    def more(known, left):
        return tabu_pairs() + heuristic.intensify_classic_r(
            gd,
            known + tabu_pairs(),
            budget=_budget(gd, time_limit, left),
            first=True,
            seed=next(seeds),
        )

    return ipc.single_figure(
        net,
        name,
        method="cpsat",
        decide=dec,
        pairs=pairs,
        clock=clock,
        progress=progress,
        intensify=more if name == "classic_r" else None,
    )
