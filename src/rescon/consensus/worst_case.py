"""The worst-case attack built from a robustness certificate (Theorem 1a, necessity).

From a pair ``(S1, S2)`` violating ``(F+1, F+1)``-robustness with coloring (SPEC §3):

* the *valid* nodes ``X`` of ``S1 ∪ S2`` (``v`` with ``d >= F+1`` or ``k >= 2`` neighbours
  outside its own set) number at most ``F`` and share one color, so they may all be
  malicious under the F-total model;
* the adversaries hold their initial values (:class:`~rescon.consensus.attacks.Hold`), all of
  ``S1`` starts at ``a`` and all of ``S2`` at ``b > a``, everyone else strictly between;
* every normal node of ``S1`` has at most ``F`` in-neighbours outside ``S1``, all of one
  color and all above ``a``: RCP-C drops them all (one color group holding the maximum), so
  it stays at ``a`` forever; likewise ``S2`` stays at ``b``. The spread never drops below
  ``b - a``.

For W-MSR the same holds with a pair violating classic ``(F+1, F+1)``-robustness (valid =
``d >= F+1``); there the adversaries may span several colors (W-MSR's theorem allows any
adversaries), which :attr:`WorstCase.one_color` reports. A pair whose adversaries share one
color is preferred, since that attack also fits the paper's threat model: when the engine's
classic pair needs several colors, one with one color is searched for, exactly up to
:data:`~rescon.robustness.api.AUTO_EXACT_MAX_NODES` nodes and wherever ``method`` resolves
to the exact engine (``"exact"``, or ``"auto"`` on dense graphs up to 30 nodes); on larger
graphs through a pair
violating ``(F+1, F+1)``-robustness *with coloring* (its classic valid nodes are among its
valid nodes, hence of one color), which may miss some.

With ``a = 0`` and ``b = 1`` the blocking is exact in floating point too: every value stays
in ``[0, 1]`` and sums of non-negative numbers never drop below 0.
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import numpy as np

from rescon._checks import as_number
from rescon._labels import printed_twice
from rescon.consensus.algorithms import get_algorithm
from rescon.consensus.attacks import Hold
from rescon.consensus.threat import check_F
from rescon.errors import GraphInputError, SolverError
from rescon.network import Network, as_network, network_of

__all__ = ["WorstCase", "valid_nodes", "worst_case_attack"]


@dataclass(frozen=True)
class WorstCase:
    """An attack that keeps the normal nodes from consensus forever.

    Attributes
    ----------
    adversaries : tuple
        Labels of the malicious nodes (the valid nodes of ``S1 ∪ S2``; may be empty).
    init : mapping
        ``label -> initial value`` for every node (read-only; ``dict(wc.init)`` for a copy).
    attack : Hold
        Adversaries keep their initial values.
    S1, S2 : tuple
        The violating pair (the certificate).
    a, b : float
        Values of ``S1`` and ``S2``.
    F : int
    algorithm : str
    notion : str
        ``"colored_rs"`` (RCP-C) or ``"classic_rs"`` (W-MSR).
    one_color : bool
        Whether the adversaries share one color (always for RCP-C). When ``False``, run
        with ``allow_any_adversaries=True``.
    color_attr : str
        The node attribute the colors were read from; :meth:`simulate` reads the same one
        (a networkx graph read through another attribute has another coloring, under which
        the attack need not block).
    """

    adversaries: tuple
    init: Mapping[Hashable, float]
    attack: Hold
    S1: tuple
    S2: tuple
    a: float
    b: float
    F: int
    algorithm: str
    notion: str
    one_color: bool
    color_attr: str = "color"

    def __post_init__(self):
        # frozen fields, but a dict inside would still let a caller change the attack
        object.__setattr__(self, "init", MappingProxyType(dict(self.init)))

    def simulate(self, G: Any, *, steps: int = 500, model: str = "total", **kwargs):
        """Run :func:`rescon.consensus.simulate` with this attack on ``G``.

        The attack is built for the F-total model, but its at most ``F`` adversaries meet
        F-local too, so ``model="local"`` runs the same attack. The parameters that define
        the attack (``algorithm``, ``F``, ``adversaries``, ``attack``, ``init``) are fixed;
        the other keywords of :func:`~rescon.consensus.simulate` pass through.
        """
        from rescon.consensus.engine import simulate

        fixed = sorted(set(kwargs) & {"algorithm", "F", "adversaries", "attack", "init"})
        if fixed:
            raise GraphInputError(
                f"WorstCase.simulate: `{fixed[0]}` is fixed by the worst-case attack; call "
                f"rescon.simulate directly to change it"
            )
        kwargs.setdefault("allow_any_adversaries", not self.one_color)
        # the attribute the attack was built from, unless the caller names one (which a
        # Network, holding its colors already, cannot take: network_of refuses it)
        read = network_of if "color_attr" in kwargs else as_network
        kwargs.setdefault("color_attr", self.color_attr)
        from rescon.consensus.timevarying import TimeVaryingNetwork

        tv = isinstance(G, TimeVaryingNetwork)
        net = G.base if tv else read(G, color_attr=kwargs["color_attr"])
        if not tv:
            kwargs["color_attr"] = "color"  # net holds the colors read above
        if set(net.labels) != set(self.init):
            # simulate would draw random initial values for the nodes the attack does not
            # know and run an attack that need not block on another graph
            extra = sorted(map(str, set(net.labels) - set(self.init)))
            missing = sorted(map(str, set(self.init) - set(net.labels)))
            what = (
                f"it has node {extra[0]!r}, which the attack does not know"
                if extra
                else f"it lacks node {missing[0]!r}"
            )
            raise GraphInputError(
                f"WorstCase.simulate: not the graph the attack was built for ({what})"
            )
        return simulate(
            G if tv else net,
            algorithm=self.algorithm,
            F=self.F,
            adversaries=self.adversaries,
            model=model,
            attack=self.attack,
            init=self.init,
            steps=steps,
            **kwargs,
        )

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready description; ``init`` is keyed by the labels' text (JSON keys are
        text), so labels printing alike (the int 1 and the string "1") are refused."""
        twice = printed_twice(self.init)
        if twice is not None:
            # one key would silently hold the other node's value
            raise GraphInputError(
                f"WorstCase.to_dict: node {twice!r} prints as {str(twice)!r}, as another node "
                "does, so `init` cannot be a JSON object; relabel the nodes or read .init"
            )
        return {
            "adversaries": list(self.adversaries),
            "S1": list(self.S1),
            "S2": list(self.S2),
            "a": self.a,
            "b": self.b,
            "F": self.F,
            "algorithm": self.algorithm,
            "notion": self.notion,
            "one_color": self.one_color,
            "init": {str(k): v for k, v in self.init.items()},
        }


def valid_nodes(net: Network, S: set[int], r: int, colored: bool) -> list[int]:
    """Nodes of ``S`` (internal indices) that count at ``r``: ``d >= r``, or ``k >= 2`` when
    ``colored`` (Definition 4's validity; classic validity otherwise)."""
    out = []
    for v in sorted(S):
        outside = [int(u) for u in net.in_neighbors(v) if int(u) not in S]
        k = len({int(net.colors[u]) for u in outside})
        if len(outside) >= r or (colored and k >= 2):
            out.append(v)
    return out


def _one_color_wmsr_pair(
    net: Network, r: int, method: str, time_limit: float | None
) -> tuple[set[int], set[int]] | None:
    """A pair blocking W-MSR with adversaries of one color (classic (r, r) violated, valid
    nodes of one color), or None if none was found (proven none where the exact pass ran:
    up to AUTO_EXACT_MAX_NODES, and wherever ``method`` resolves to the exact engine)."""
    from rescon.robustness.api import AUTO_EXACT_MAX_NODES, is_robust, resolve_method

    # the exact pass: one classic (r, s) channel per color, as a colored (r, s) check
    exact = resolve_method(method, net, time_limit=time_limit, work="colored_rs") == "exact"
    if net.n <= AUTO_EXACT_MAX_NODES or exact:
        from rescon.robustness.exact import one_color_classic_pair

        pair = one_color_classic_pair(net, r, r)
        return None if pair is None else (set(pair[0].tolist()), set(pair[1].tolist()))
    try:
        res = is_robust(net, "colored_rs", r, r, method=method, time_limit=time_limit)
    except SolverError:
        return None
    if res.certificate is None:
        return None
    return {net.index_of(x) for x in res.certificate.S1}, {
        net.index_of(x) for x in res.certificate.S2
    }


def worst_case_attack(
    G: Any,
    F: int,
    *,
    algorithm: str = "rcpc",
    a: float = 0.0,
    b: float = 1.0,
    certificate: Any = None,
    method: str = "auto",
    time_limit: float | None = None,
    color_attr: str = "color",
) -> WorstCase | None:
    """Build the attack of Theorem 1a's necessity proof, or ``None`` if none exists.

    Parameters
    ----------
    G : graph or Network
    F : int
        Number of malicious nodes allowed (F-total).
    algorithm : {"rcpc", "wmsr"}
        RCP-C uses ``(F+1, F+1)``-robustness with coloring, W-MSR the classic notion.
    a, b : float
        Values held by ``S1`` and ``S2`` (``a < b``); the others start evenly spaced in
        ``(a, b)``.
    certificate : (S1, S2), {"S1": [...], "S2": [...]} or Certificate, optional
        A violating pair in user labels (the forms ``rescon.verify_certificate`` accepts); by
        default the robustness engine finds one (``rescon.robustness.api.is_robust``).
    method, time_limit
        Passed to the engine.

    Returns
    -------
    WorstCase or None
        ``None`` when the graph is proven ``(F+1, F+1)``-robust (with coloring for RCP-C):
        then no attack of ``<= F`` malicious nodes of one color prevents consensus.

    Raises
    ------
    GraphInputError
        A given ``certificate`` is malformed, names unknown nodes, or does not violate the
        notion.
    SolverError
        The engine could not decide within the time limit, or returned a pair that does not
        violate the notion.

    Complexity: the engine's (exact checking is coNP-hard) plus ``O(n + nnz)``.

    Examples
    --------
    >>> import networkx as nx
    >>> G = nx.complete_graph(4)
    >>> G.add_edge(4, 0)                       # a pendant node hanging off node 0
    >>> wc = worst_case_attack(G, 1, certificate=([4, 0], [1, 2, 3]))
    >>> wc.adversaries, wc.init[4], wc.init[1]
    ((0,), 0.0, 1.0)
    >>> wc.simulate(G, steps=100).agreement
    False
    """
    net = network_of(G, color_attr=color_attr)
    F = check_F(F)
    alg = get_algorithm(algorithm)
    a = as_number(a, f"worst-case attack: `a` must be a number, got {a!r}")
    b = as_number(b, f"worst-case attack: `b` must be a number, got {b!r}")
    # b - a must be finite too: the other nodes start at a + (b - a) * k / (m + 1)
    if not (np.isfinite(a) and np.isfinite(b) and a < b and np.isfinite(b - a)):
        raise GraphInputError(
            f"worst-case attack needs finite a < b with a finite b - a, got a={a}, b={b}"
        )
    colored = alg.name != "wmsr"
    notion = "colored_rs" if colored else "classic_rs"
    r = F + 1
    if certificate is None:
        from rescon.robustness.api import is_robust

        res = is_robust(net, notion, r, r, method=method, time_limit=time_limit)
        if res.holds:
            return None
        if res.certificate is None:
            why = "within the time limit" if time_limit is not None else f"by method {method!r}"
            raise SolverError(f"could not decide ({r},{r})-robustness ({notion}) {why}")
        S1l: Iterable[Hashable] = res.certificate.S1
        S2l: Iterable[Hashable] = res.certificate.S2
    else:
        from rescon.robustness.api import _certificate_sets

        S1l, S2l = _certificate_sets(certificate)
    S1: set[int] = set()
    S2: set[int] = set()
    for side, labels in ((S1, S1l), (S2, S2l)):
        for x in labels:
            try:
                side.add(net.index_of(x))
            except GraphInputError as exc:
                raise GraphInputError(f"certificate: {exc}") from None
    if not S1 or not S2 or S1 & S2:
        raise GraphInputError("certificate: S1 and S2 must be non-empty and disjoint")
    X = valid_nodes(net, S1, r, colored) + valid_nodes(net, S2, r, colored)
    one_color = len({int(net.colors[v]) for v in X}) <= 1
    if certificate is None and not one_color:
        alt = _one_color_wmsr_pair(net, r, method, time_limit)
        if alt is not None:
            S1, S2 = alt
            S1l, S2l = net.label_list(sorted(S1)), net.label_list(sorted(S2))
            X = valid_nodes(net, S1, r, colored) + valid_nodes(net, S2, r, colored)
            one_color = len({int(net.colors[v]) for v in X}) <= 1
    # the pair violates iff neither side is all valid and (|X| <= F, one color for colored)
    if (
        len(X) > F
        or (colored and not one_color)
        or all(v in X for v in S1)
        or all(v in X for v in S2)
    ):
        # a pair the user gave is their input; one from the engine is the engine's fault
        err = SolverError if certificate is None else GraphInputError
        where = "" if certificate is None else "certificate: "
        raise err(
            f"{where}the pair S1={sorted(map(str, S1l))}, S2={sorted(map(str, S2l))} does not violate "
            f"({r},{r})-robustness ({notion})"
        )
    init: dict[Hashable, float] = {}
    others = [i for i in range(net.n) if i not in S1 and i not in S2]
    for k, i in enumerate(others):
        init[net.labels[i]] = a + (b - a) * (k + 1) / (len(others) + 1)
    for i in S1:
        init[net.labels[i]] = a
    for i in S2:
        init[net.labels[i]] = b
    init = {lab: init[lab] for lab in net.labels}
    return WorstCase(
        adversaries=tuple(net.labels[v] for v in sorted(X)),
        init=init,
        attack=Hold(),
        S1=tuple(net.labels[v] for v in sorted(S1)),
        S2=tuple(net.labels[v] for v in sorted(S2)),
        a=a,
        b=b,
        F=F,
        algorithm=alg.name,
        notion=notion,
        one_color=one_color,
        color_attr=color_attr,
    )
