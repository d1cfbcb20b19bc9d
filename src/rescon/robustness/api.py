"""The front door of robustness questions: one call per question, ``method=`` picks a backend.

Every function accepts a networkx graph (colors in the node attribute ``color_attr``) or a
:class:`~rescon.network.Network`, normalises it once with :func:`~rescon.network.as_network`
and validates the parameters with :func:`~rescon.robustness.notions.check_params`.

Methods
-------
``"exact"``
    :mod:`rescon.robustness.exact`, O(C n 2^n), up to ``EXACT_MAX_NODES`` (30) nodes.
``"cpsat"``, ``"milp"``
    Integer programming (:mod:`rescon.robustness.cpsat`, :mod:`rescon.robustness.milp`):
    proven answers or bounds for larger graphs.
``"heuristic"``
    :mod:`rescon.robustness.heuristic`: fast violating pairs (upper bounds), no proofs.
``"auto"`` (default)
    ``"exact"`` when ``n <= AUTO_EXACT_MAX_NODES`` (26: a check takes about a second
    there), and up to ``EXACT_MAX_NODES`` (30) on dense graphs (mean in-degree at least
    ``AUTO_EXACT_DENSITY`` (half) of ``n - 1``), where the integer programs are weak: on
    G(28, 0.7) CP-SAT proved no figure in 60 s, the exact report takes about 20 s (n = 30:
    about 90 s and 1.2 GiB). Past that, ``"milp"`` on dense graphs, where the LP
    relaxation does the work (classic max r of G(40, 0.7): HiGHS 6-10 s, CP-SAT 18-21 s at
    its dense-graph linearization level; 60 s reports, 3 random colors, seed 1: G(40, 0.7)
    classic max r proven 14 against [13, 14], G(80, 0.5) classic max r >= 15 and F_total
    >= 8 against >= 13 and >= 6), and
    ``"cpsat"`` on the others, where it is several times faster (G(40, 0.3): 1.5 s against
    6.6 s; random 10-regular n = 100: about 2.5 s).
    With a time limit, dense graphs of 27-30 nodes go to an integer program instead when
    the exact engine, which cannot be cut short, would need more than the limit by
    :func:`~rescon.robustness.exact.estimated_seconds` (G(30, 0.75), 6 colors: a 5 s
    report ran 107 s there, and a 2 s mono-chromatic check 56 s): ``"milp"`` for the
    classic questions, ``"cpsat"`` for the colored ones and reports (there it decides
    mono-chromatic robustness in 0.1-0.4 s, HiGHS in 0.7-1.7 s). A report then gives
    ``RESCUE_SHARE`` of the limit to CP-SAT and the exact engine's classic passes finish
    the classic figures left open (``"cpsat+exact"``), when such a pass fits in the rest.
    On sparse graphs of 27-30 nodes CP-SAT runs first with ``RESCUE_SHARE`` of the time
    limit and the exact engine finishes what it left open (``method`` then reads
    ``"cpsat+exact"``). If the CP-SAT backend cannot be imported, ``"exact"`` as long as
    the graph is within ``EXACT_MAX_NODES``.

Conventions (SPEC §2): a :class:`~rescon.robustness.results.Figure` with ``value=None``
and ``proven=True`` is *unbounded*; ``0`` is an r that does not reach 1; ``-1`` an F that
does not reach 0. A "no" always carries a certificate in the user's labels.
"""

from __future__ import annotations

import dataclasses
import importlib
import time
from collections.abc import Callable, Mapping
from types import ModuleType
from typing import Any

from rescon import _interrupt
from rescon._checks import check_bool
from rescon.errors import GraphInputError, require, reraise_interrupt
from rescon.network import Network, network_of
from rescon.robustness.notions import (
    Notion,
    check_params,
    check_time_limit,
    label_view,
    pair_violates,
    parse_notion,
)
from rescon.robustness.results import (
    FIGURES,
    S_AT_R0_NOTE,
    S_WITHOUT_R_NOTE,
    Certificate,
    CheckResult,
    Figure,
    RobustnessReport,
)

__all__ = [
    "AUTO_EXACT_DENSITY",
    "AUTO_EXACT_MAX_NODES",
    "METHODS",
    "RESCUE_SECONDS",
    "RESCUE_SHARE",
    "backend_available",
    "f_local",
    "f_total",
    "figure_work",
    "get_backend",
    "is_dense",
    "is_monochromatic_robust",
    "is_robust",
    "max_r",
    "max_s",
    "resolve_method",
    "robustness_figure",
    "robustness_report",
    "verify_certificate",
]

#: Largest graph that ``method="auto"`` sends to the exact engine (dense ones: up to 30).
AUTO_EXACT_MAX_NODES = 26

#: Mean in-degree, as a fraction of ``n - 1``, from which ``method="auto"`` keeps the exact
#: engine up to its limit and takes the MILP backend past it (the CP-SAT models of dense
#: graphs prove little).
AUTO_EXACT_DENSITY = 0.5


#: ``method="auto"`` on sparse graphs of ``AUTO_EXACT_MAX_NODES + 1`` to ``EXACT_MAX_NODES``
#: nodes runs CP-SAT first with this share of the time limit (``RESCUE_SECONDS`` without
#: one) and gives what it leaves open to the exact engine: CP-SAT settles most such graphs
#: in well under a second, but a few (circulants: classic F_total of C_30(1..4) left at
#: [2, 3] after 60 s) resist it, where the exact engine takes a few seconds per classic
#: pass at n = 30. With a time limit only the classic figures and notions are handed over
#: (a colored pass takes about 45 s at n = 30 and is not cut short), without one all.
RESCUE_SHARE = 0.5
RESCUE_SECONDS = 10.0


def is_dense(net: Network) -> bool:
    """Mean in-degree at least ``AUTO_EXACT_DENSITY`` of ``n - 1`` (how ``"auto"`` and the
    CP-SAT backend tell dense graphs apart)."""
    return net.n > 1 and net.indices.size >= AUTO_EXACT_DENSITY * net.n * (net.n - 1)


#: method name -> backend module (each has ``check`` and ``report``).
METHODS: dict[str, str] = {
    "exact": "rescon.robustness.exact",
    "cpsat": "rescon.robustness.cpsat",
    "milp": "rescon.robustness.milp",
    "heuristic": "rescon.robustness.heuristic",
}


def _valid_methods() -> str:
    return ", ".join(repr(m) for m in ("auto", *METHODS))


def _import_backend(method: str) -> ModuleType:
    try:
        return importlib.import_module(METHODS[method])
    except ModuleNotFoundError as exc:
        if exc.name == METHODS[method]:
            raise GraphInputError(
                f"method {method!r} is not available in this installation; "
                f"valid methods: {_valid_methods()}"
            ) from None
        raise


#: backend -> the optional solver it needs (its modules import without it, and ask for it
#: only when they solve)
_SOLVERS = {"cpsat": "ortools.sat.python.cp_model", "milp": "highspy"}


def backend_available(method: str) -> bool:
    """Whether the backend ``method`` (a key of ``METHODS``) and the solver it needs can be
    imported here (a solver older than rescon needs counts as missing)."""
    try:
        importlib.import_module(METHODS[method])
        if method in _SOLVERS:
            require(_SOLVERS[method], "solvers")
    except ImportError as exc:  # MissingDependencyError included
        reraise_interrupt(exc)
        return False
    return True


def resolve_method(
    method: str, net: Network, *, time_limit: float | None = None, work: str = "report"
) -> str:
    """The concrete backend name ``method`` stands for on ``net`` (resolves ``"auto"``).

    ``time_limit`` and ``work`` (what is asked: see
    :func:`rescon.robustness.exact.estimated_seconds`) matter on dense graphs of
    ``AUTO_EXACT_MAX_NODES + 1`` to ``EXACT_MAX_NODES`` nodes only: there ``"auto"`` takes
    an integer program, which keeps to the limit, when the exact engine, which cannot be
    cut short, would need more (G(30, 0.75), 6 colors: a report with a 5 s limit ran
    107 s): HiGHS for a classic ``work``, else CP-SAT.
    """
    if not isinstance(method, str) or (method != "auto" and method not in METHODS):
        raise GraphInputError(f"unknown method {method!r}; valid methods: {_valid_methods()}")
    if method != "auto":
        return method
    from rescon.robustness.exact import EXACT_MAX_NODES, estimated_seconds

    if net.n <= AUTO_EXACT_MAX_NODES:
        return "exact"
    if is_dense(net):
        if net.n > EXACT_MAX_NODES:
            return "milp"
        if time_limit is None or estimated_seconds(net, work) <= time_limit:
            return "exact"
        # HiGHS proves the classic figures of dense graphs best, CP-SAT the colored ones
        # (G(30, 0.75), 5-6 colors: mono-chromatic checks 0.1-0.4 s against 0.7-1.7 s, and
        # its 10 s reports decide mono where HiGHS's do not)
        for solver in ("milp", "cpsat") if work.startswith("classic") else ("cpsat", "milp"):
            if backend_available(solver):
                return solver
        return "exact"
    if backend_available("cpsat"):
        return "cpsat"
    if net.n <= EXACT_MAX_NODES:
        return "exact"
    raise GraphInputError(
        f"the graph has {net.n} nodes, more than the exact method's {EXACT_MAX_NODES}, "
        f"and the CP-SAT backend is not available (pip install 'rescon[solvers]')"
    )


def _rescue(
    method: str, net: Network, time_limit: float | None, colored: bool, *, report: bool = False
) -> tuple[float, float | None] | None:
    """``(solver seconds, deadline of the call)`` when ``"auto"`` hands what an integer
    program leaves open to the exact engine (see ``RESCUE_SHARE``), else ``None``.

    Sparse graphs of 27-30 nodes: CP-SAT first, for every question. Dense ones go to an
    integer program only when short of time (:func:`resolve_method`); there only a
    ``report`` hands over, its classic figures, and only when a classic pass (a few
    seconds at n = 30, a colored one about 50 s) fits in the share the solver leaves
    (G(30, 0.75), 10 s: classic max r proven 12, where the integer programs alone left it
    open)."""
    from rescon.robustness.exact import EXACT_MAX_NODES, estimated_seconds

    if method != "auto" or not AUTO_EXACT_MAX_NODES < net.n <= EXACT_MAX_NODES:
        return None
    if is_dense(net):
        if not report or time_limit is None:
            return None
        if resolve_method(method, net, time_limit=time_limit) == "exact":
            return None
        if estimated_seconds(net, "classic_r") > (1 - RESCUE_SHARE) * time_limit:
            return None
    elif resolve_method(method, net) != "cpsat" or (colored and time_limit is not None):
        return None
    if time_limit is None:
        return RESCUE_SECONDS, None
    return RESCUE_SHARE * time_limit, time.perf_counter() + time_limit


def _left(deadline: float | None) -> float | None:
    return None if deadline is None else deadline - time.perf_counter()


def get_backend(
    method: str, net: Network, *, time_limit: float | None = None, work: str = "report"
) -> ModuleType:
    """The backend module for ``method`` on ``net`` (``"auto"`` resolved, see
    :func:`resolve_method`)."""
    return _import_backend(resolve_method(method, net, time_limit=time_limit, work=work))


def is_robust(
    G: Any,
    notion: Notion | str,
    r: int | None = None,
    s: int | None = None,
    *,
    method: str = "auto",
    time_limit: float | None = None,
    color_attr: str = "color",
    progress: bool = False,
) -> CheckResult:
    """Decide whether ``G`` is robust for ``notion`` at (r, s), with a certificate if not.

    Parameters
    ----------
    G : networkx graph or Network
    notion : {"classic_r", "classic_rs", "colored_rs", "colored_r", "mono"}
        See :class:`~rescon.robustness.notions.Notion` and SPEC §2.
    r, s : int, optional
        Required where the notion uses them (``r`` for all but ``mono``, ``s`` for the
        (r, s) notions) and refused where it does not; each must be >= 1.
    method : {"auto", "exact", "cpsat", "milp", "heuristic"}
    time_limit : float, optional
        Seconds for time-limited backends (``holds=None`` if undecided).
    color_attr : str
        Node attribute holding the colors of a networkx graph.

    Returns
    -------
    CheckResult
        ``holds``, ``certificate`` (a violating pair in user labels when ``holds`` is False),
        ``proven``, ``method``, ``seconds``.

    Notes
    -----
    Exact checking is coNP-hard (Zhang, Fata & Sundaram 2015); the exact engine runs in
    O(C n 2^n).

    Examples
    --------
    >>> import networkx as nx
    >>> is_robust(nx.complete_graph(5), "classic_r", r=3).holds   # K_n is ceil(n/2)-robust
    True
    >>> res = is_robust(nx.complete_graph(5), "classic_r", r=4)
    >>> res.holds, len(res.certificate.S1) + len(res.certificate.S2) <= 5
    (False, True)
    """
    net = network_of(G, color_attr=color_attr)
    time_limit = check_time_limit(time_limit)
    notion = parse_notion(notion)
    r_, s_ = check_params(notion, r, s, strict=True)
    backend = get_backend(method, net, time_limit=time_limit, work=notion.value)
    plan = _rescue(method, net, time_limit, notion.colored)
    if plan is None:
        return backend.check(net, notion, r_, s_, time_limit=time_limit, progress=progress)
    first, deadline = plan
    res = backend.check(net, notion, r_, s_, time_limit=first, progress=progress)
    left = _left(deadline)
    if res.holds is not None or _interrupt.requested() or (left is not None and left <= 0):
        return res
    from rescon.robustness import exact

    ex = exact.check(net, notion, r_, s_, progress=progress)
    return dataclasses.replace(ex, method=f"{res.method}+exact", seconds=res.seconds + ex.seconds)


def is_monochromatic_robust(
    G: Any, *, method: str = "auto", time_limit: float | None = None, color_attr: str = "color"
) -> CheckResult:
    """Mono-chromatic robustness (Definition 6): in every pair of disjoint non-empty sets,
    some node has in-neighbours of at least 3 colors outside its set.

    It needs at least 5 colors (Theorem 4); K5 with 5 distinct colors has it.

    >>> import networkx as nx
    >>> K5 = nx.complete_graph(5); nx.set_node_attributes(K5, {v: v for v in K5}, "color")
    >>> is_monochromatic_robust(K5).holds
    True
    """
    return is_robust(G, Notion.MONO, method=method, time_limit=time_limit, color_attr=color_attr)


def robustness_report(
    G: Any,
    *,
    method: str = "auto",
    time_limit: float | None = None,
    color_attr: str = "color",
    progress: bool = False,
) -> RobustnessReport:
    """Every derived figure of SPEC §2 in one call (classic and with coloring).

    Classic max r, max s at that r, F_total (max F with (F+1, F+1)-robustness, W-MSR,
    LeBlanc 2013) and F_local (max F with (2F+1)-robustness); with coloring max r
    (unbounded iff mono-chromatic robust), F_total (Theorem 1a, RCP-C), F_local (Theorem 1b),
    mono-chromatic robust (Theorem 3), number of colors and the largest color class.

    ``time_limit`` covers the whole report. The solvers spread the first half of what
    the heuristic pair search leaves evenly over the five figure searches, so that a hard
    figure does not keep the easy ones from being proven, and give the rest to the figures
    still open in further passes. For the whole time on one figure use :func:`max_r` or :func:`f_total`.

    Returns
    -------
    RobustnessReport
        ``to_dict()`` is the JSON of ``rescon robustness --json``.

    Examples
    --------
    >>> import networkx as nx
    >>> rep = robustness_report(nx.complete_graph(5))
    >>> rep.classic_r.value, rep.classic_s.unbounded, rep.classic_F_total.value
    (3, True, 2)
    """
    net = network_of(G, color_attr=color_attr)
    time_limit = check_time_limit(time_limit)
    backend = get_backend(method, net, time_limit=time_limit)
    plan = _rescue(method, net, time_limit, colored=False, report=True)
    if plan is None:
        return backend.report(net, time_limit=time_limit, progress=progress)
    first, deadline = plan
    rep = backend.report(net, time_limit=first, progress=progress)
    left = _left(deadline)
    done = all(f.proven for f in rep.figures().values()) and rep.monochromatic_robust is not None
    if done or _interrupt.requested() or (left is not None and left <= 0):
        return rep
    from rescon.robustness import exact

    return exact.finish_report(
        net, rep, colored=deadline is None, time_limit=left, progress=progress
    )


def _certificate_sets(certificate: Any) -> tuple[list, list]:
    if isinstance(certificate, Certificate):
        return list(certificate.S1), list(certificate.S2)
    if isinstance(certificate, Mapping):
        try:
            S1, S2 = certificate["S1"], certificate["S2"]
        except KeyError:
            raise GraphInputError("a certificate mapping needs keys 'S1' and 'S2'") from None
    else:
        try:
            S1, S2 = certificate
        except (TypeError, ValueError):
            raise GraphInputError(
                "a certificate must be a Certificate, {'S1': [...], 'S2': [...]} or a pair of sets"
            ) from None
    for name, side in (("S1", S1), ("S2", S2)):
        # a string is iterable, and would be read as a set of its characters
        if isinstance(side, (str, bytes)):
            raise GraphInputError(
                f"a certificate's {name} must be a collection of node labels, not a string "
                f"({side!r}); write [{side!r}] for one node"
            )
    try:
        return list(S1), list(S2)
    except TypeError:
        raise GraphInputError(
            "a certificate's S1 and S2 must be collections of node labels"
        ) from None


def verify_certificate(
    G: Any,
    certificate: Certificate | Mapping | tuple,
    notion: Notion | str,
    r: int | None = None,
    s: int | None = None,
    *,
    color_attr: str = "color",
) -> bool:
    """True when the pair really violates ``notion`` at (r, s) on ``G``.

    Independent of every backend: it uses the plain
    :func:`~rescon.robustness.notions.pair_violates` on the user's labels. ``r`` (and
    ``s`` for the (r, s) notions) are required, as in :func:`is_robust`: a figure's
    certificate breaks the level just above its upper bound, e.g. r = upper + 1 for
    max r, (upper + 2, upper + 2) for F_total, r = 2 upper + 3 for F_local.

    Raises
    ------
    GraphInputError
        Empty or overlapping sets, a set given as a string, unknown nodes, missing, bad or
        unused r / s.
    """
    net = network_of(G, color_attr=color_attr)
    notion = parse_notion(notion)
    r_, s_ = check_params(notion, r, s, strict=True)
    S1, S2 = _certificate_sets(certificate)
    in_nbrs, color = label_view(net)
    return pair_violates(in_nbrs, color, S1, S2, notion, r_, s_)


# ---------------------------------------------------------------------- single figures
def _single_figure(method: str, net: Network, name: str, time_limit: float | None) -> Figure | None:
    """One figure from a backend that computes it alone (``figure``), else ``None``."""
    backend = get_backend(method, net, time_limit=time_limit, work=figure_work(name))
    fn = getattr(backend, "figure", None)
    if fn is None:
        return None
    plan = _rescue(method, net, time_limit, colored=name.startswith("colored"))
    if plan is None:
        return fn(net, name, time_limit=time_limit)
    first, deadline = plan
    fig = fn(net, name, time_limit=first)
    left = _left(deadline)
    if fig.proven or _interrupt.requested() or (left is not None and left <= 0):
        return fig
    from rescon.robustness import exact

    colored = name.startswith("colored")
    if name.endswith("_r"):
        ex = exact.r_figure(net, colored=colored)
    else:
        ex = exact.f_total_figure(net, colored=colored, time_limit=left)
    return exact.tighter(fig, ex, name)


def _backend_figure(
    method: str,
    net: Network,
    name: str,
    time_limit: float | None,
    pick: Callable[[RobustnessReport], Figure],
) -> Figure:
    """A figure past the exact engine: the backend's own ``figure`` when it has one, else
    the ``pick``-ed figure of its full report."""
    one = _single_figure(method, net, name, time_limit)
    if one is not None:
        return one
    return pick(robustness_report(net, method=method, time_limit=time_limit))


def _f_local_of_r(fig: Figure) -> Figure:
    """F_local = (r - 1) // 2 of an r figure (Theorem 1b), bounds and certificate kept;
    unbounded stays unbounded."""
    if fig.proven:
        return fig if fig.value is None else Figure.exact((fig.value - 1) // 2, fig.certificate)
    up = None if fig.upper is None else (fig.upper - 1) // 2
    return Figure.bounds((fig.lower - 1) // 2, up, fig.certificate)


def figure_work(name: str) -> str:
    """What the exact engine runs for a figure (a report figure's name, or a backend's
    short ``"classic_F"``), as :func:`resolve_method`'s ``work``: F_local and max s at max
    r start from max r."""
    side, what = name.split("_", 1)
    return f"{side}_F_total" if what in ("F", "F_total") else f"{side}_r"


def _exact_or_none(method: str, net: Network, time_limit: float | None, work: str):
    if resolve_method(method, net, time_limit=time_limit, work=work) == "exact":
        from rescon.robustness import exact

        return exact
    return None


def max_r(
    G: Any,
    *,
    colored: bool = False,
    method: str = "auto",
    time_limit: float | None = None,
    color_attr: str = "color",
) -> Figure:
    """Largest r for which ``G`` is r-robust (classic) or r-robust with coloring.

    ``0`` when not even 1-robust; unbounded (``value=None``, ``proven=True``) with coloring
    exactly when mono-chromatic robust (SPEC §2). The certificate breaks ``value + 1``.

    >>> import networkx as nx
    >>> max_r(nx.complete_graph(6)).value   # K_n is ceil(n/2)-robust (LeBlanc 2013)
    3
    """
    net = network_of(G, color_attr=color_attr)
    colored = check_bool("colored", colored)
    time_limit = check_time_limit(time_limit)
    ex = _exact_or_none(method, net, time_limit, "colored_r" if colored else "classic_r")
    if ex is not None:
        return ex.r_figure(net, colored=colored)
    return _backend_figure(
        method,
        net,
        "colored_r" if colored else "classic_r",
        time_limit,
        lambda rep: rep.colored_r if colored else rep.classic_r,
    )


def max_s(
    G: Any,
    r: int,
    *,
    colored: bool = False,
    method: str = "auto",
    time_limit: float | None = None,
    color_attr: str = "color",
) -> Figure:
    """Largest s for which ``G`` is (r, s)-robust (classic or with coloring) at this r.

    ``0`` when not even (r, 1)-robust; unbounded when it holds for every s (e.g. the
    3-node path at r = 1, K5 at r = 3). The certificate breaks (r, value + 1).

    >>> import networkx as nx
    >>> max_s(nx.complete_graph(5), 2).unbounded
    True
    """
    net = network_of(G, color_attr=color_attr)
    colored = check_bool("colored", colored)
    time_limit = check_time_limit(time_limit)
    notion = Notion.COLORED_RS if colored else Notion.CLASSIC_RS
    r_, _ = check_params(notion, r, 1)
    ex = _exact_or_none(method, net, time_limit, notion.value)
    if ex is not None:
        return ex.s_figure(net, r_, colored=colored)
    # other backends: binary search on s (monotone), keeping what is proven; s = 1 first
    # ((r, 1) is plain r-robustness, the cheapest check), and one deadline for the call
    deadline = None if time_limit is None else time.perf_counter() + time_limit
    lo, hi, cert = 0, net.n + 1, None  # holds(lo) known ((r, 0) is vacuous); hi: top
    if not colored:
        hi, cert = _classic_s_upper(net, r_, hi, time_limit)
    proven_top = False
    mid = min(1, hi)
    while hi - lo > 0:
        left = None if deadline is None else deadline - time.perf_counter()
        if left is not None and left <= 0:
            return Figure.bounds(lo, None if cert is None else hi, cert)
        res = is_robust(net, notion, r_, mid, method=method, time_limit=left)
        if res.holds is None:
            return Figure.bounds(lo, None if cert is None else hi, cert)
        if res.holds:
            lo = mid
            if mid == net.n + 1:
                proven_top = True
        else:
            hi, cert = mid - 1, res.certificate
        mid = (lo + hi + 1) // 2
    if proven_top:
        return Figure.exact(None)
    return Figure.exact(lo, cert)


def _classic_s_upper(net: Network, r: int, top: int, time_limit: float | None):
    """``(upper bound, certificate)`` on classic max s at r from the heuristic's peeled
    pairs (a quarter of the time limit at most), as the report starts its s search: each
    pair breaks (r, s) from the size of its counting set on."""
    from rescon.robustness import _ip_common as ipc
    from rescon.robustness import heuristic

    gd = ipc.GraphData.of(net)
    share = None if time_limit is None else time.perf_counter() + ipc.HEURISTIC_SHARE * time_limit
    pairs = heuristic.candidate_pairs(gd, budget=0.0, classic_only=True, deadline=share)
    best = min(((ipc.first_failure_s(gd, q, r), i) for i, q in enumerate(pairs)), default=None)
    if best is None or best[0] > top:
        return top, None
    s_fail, i = best
    return s_fail - 1, ipc.verify_pair(gd, pairs[i], Notion.CLASSIC_RS, r, s_fail)


def f_total(
    G: Any,
    *,
    colored: bool = False,
    method: str = "auto",
    time_limit: float | None = None,
    color_attr: str = "color",
) -> Figure:
    """Largest F with (F+1, F+1)-robustness (classic: W-MSR under F-total malicious nodes,
    LeBlanc 2013; with coloring: RCP-C, Theorem 1a). ``-1`` when not even F = 0 holds.

    >>> import networkx as nx
    >>> f_total(nx.complete_graph(7)).value
    3
    """
    net = network_of(G, color_attr=color_attr)
    colored = check_bool("colored", colored)
    time_limit = check_time_limit(time_limit)
    work = "colored_F_total" if colored else "classic_F_total"
    ex = _exact_or_none(method, net, time_limit, work)
    if ex is not None:
        return ex.f_total_figure(net, colored=colored, time_limit=time_limit)
    return _backend_figure(
        method,
        net,
        "colored_F" if colored else "classic_F",
        time_limit,
        lambda rep: rep.colored_F_total if colored else rep.classic_F_total,
    )


def f_local(
    G: Any,
    *,
    colored: bool = False,
    method: str = "auto",
    time_limit: float | None = None,
    color_attr: str = "color",
) -> Figure:
    """Largest F with (2F+1)-robustness (classic, sufficient for W-MSR under F-local
    attackers) or (2F+1)-robustness with coloring (Theorem 1b). ``-1`` if F = 0 fails.

    >>> import networkx as nx
    >>> f_local(nx.complete_graph(6)).value   # 3-robust -> F = 1
    1
    """
    net = network_of(G, color_attr=color_attr)
    colored = check_bool("colored", colored)
    time_limit = check_time_limit(time_limit)
    ex = _exact_or_none(method, net, time_limit, "colored_r" if colored else "classic_r")
    if ex is not None:
        # the exact engine's figures are always proven
        return _f_local_of_r(ex.r_figure(net, colored=colored))
    one = _single_figure(method, net, "colored_r" if colored else "classic_r", time_limit)
    if one is not None:
        return _f_local_of_r(one)
    rep = robustness_report(net, method=method, time_limit=time_limit)
    return rep.colored_F_local if colored else rep.classic_F_local


def robustness_figure(
    G: Any,
    name: str,
    *,
    r: int | None = None,
    method: str = "auto",
    time_limit: float | None = None,
    color_attr: str = "color",
) -> Figure:
    """One figure of :func:`robustness_report` alone, with the whole time limit.

    ``name`` is a report figure: ``"classic_r"``, ``"classic_s"``, ``"classic_F_total"``,
    ``"classic_F_local"``, ``"colored_r"``, ``"colored_F_total"`` or ``"colored_F_local"``
    (:data:`~rescon.robustness.results.FIGURES`). ``classic_s`` is max s at ``r`` when it
    is given, else at the max r (as in the report: computed first, sharing the time limit;
    max s stays unknown, ``[0, None]``, when that max r is not proven). Past the exact
    engine a report shares its time limit among all the figures, so a single figure can
    come out proven here where the report leaves bounds.

    >>> import networkx as nx
    >>> robustness_figure(nx.complete_graph(7), "classic_F_total").value
    3
    """
    if name not in FIGURES:
        raise GraphInputError(f"unknown figure {name!r}; valid: {', '.join(FIGURES)}")
    if r is not None and name != "classic_s":
        raise GraphInputError(f"`r` applies only to the figure 'classic_s', not {name!r}")
    net = network_of(G, color_attr=color_attr)
    time_limit = check_time_limit(time_limit)
    colored = name.startswith("colored_")
    kind = name.split("_", 1)[1]
    opts: dict[str, Any] = dict(colored=colored, method=method)
    if kind == "r":
        return max_r(net, time_limit=time_limit, **opts)
    if kind == "F_total":
        return f_total(net, time_limit=time_limit, **opts)
    if kind == "F_local":
        return f_local(net, time_limit=time_limit, **opts)
    return _classic_s_figure(net, r, method=method, time_limit=time_limit)[0]


def _classic_s_figure(
    net: Network, r: int | None, *, method: str, time_limit: float | None
) -> tuple[Figure, int | None, list[str]]:
    """``(figure, r, notes)``: classic max s at ``r``, or at the max r when ``r`` is None
    (the r used is returned: None when that max r is not proven, and the notes say why
    max s is then unknown, as the report does)."""
    if net.n == 1:
        return robustness_report(net, method=method).classic_s, r, []  # single node
    opts: dict[str, Any] = dict(colored=False, method=method)
    # on the exact engine max r and max s take a pass each, whatever the limit
    exact = resolve_method(method, net, time_limit=time_limit, work="classic_r") == "exact"
    deadline = None if time_limit is None or exact else time.perf_counter() + time_limit
    if r is None:
        fig = max_r(net, time_limit=time_limit, **opts)
        if not fig.proven or fig.value is None:  # (classic r is finite for n >= 2)
            return Figure.bounds(0, None), None, [S_WITHOUT_R_NOTE]
        if fig.value == 0:
            return Figure.exact(None), 0, [S_AT_R0_NOTE]
        r = fig.value
    left = None if deadline is None else deadline - time.perf_counter()
    if left is not None and left <= 0:
        # max r took the whole limit; (r, 1) is r-robustness, proven
        return Figure.bounds(1, None), r, []
    return max_s(net, r, time_limit=left, **opts), r, []  # left: None on the exact engine
