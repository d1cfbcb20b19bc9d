"""The engine behind :func:`rescon.consensus.simulate` (the simulator's front door).

All input is checked here once (graph, algorithm, threat model, initial values, weights,
attack), turned into arrays, and handed to the numba kernels of
:mod:`rescon.consensus._kernels`. A static graph with a non-adaptive attack runs every
round inside one compiled call; adaptive attacks and time-varying graphs loop over rounds
in Python around the compiled round (no per-node Python in either case).
"""

from __future__ import annotations

import math
import os
from collections.abc import Hashable, Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from rescon._checks import as_number, check_bool, check_int
from rescon.consensus.algorithms import Algorithm, get_algorithm
from rescon.consensus.attacks import (
    Attack,
    AttackContext,
    attack_values,
    parse_attack,
)
from rescon.consensus.result import SimulationResult
from rescon.consensus.threat import (
    adversary_indices,
    check_F,
    check_threat_model,
    parse_model,
)
from rescon.consensus.timevarying import TimeVaryingNetwork
from rescon.errors import GraphInputError, ThreatModelError
from rescon.network import Network, network_of

__all__ = ["simulate"]

_EMPTY_I = np.zeros(0, dtype=np.int64)
_EMPTY_F = np.zeros(0, dtype=np.float64)


def _check_steps(steps: Any) -> int:
    if isinstance(steps, bool) or not isinstance(steps, int | np.integer) or steps < 1:
        raise GraphInputError(f"`steps` must be an integer >= 1, got {steps!r}")
    return int(steps)


def _check_tol(tol: Any) -> float:
    try:
        t = float(tol)
    except (TypeError, ValueError):
        raise GraphInputError(f"`tol` must be a number >= 0, got {tol!r}") from None
    if not (t >= 0 and math.isfinite(t)):
        raise GraphInputError(f"`tol` must be a finite number >= 0, got {tol!r}")
    return t


def _check_dim(dim: Any) -> int | None:
    if dim is None:
        return None
    return check_int("dim", dim, 1)


def _labelled_init(init: Any) -> dict | None:
    """A pandas Series / DataFrame given as ``init`` as ``label -> value``, else ``None``.

    Such objects carry node labels in their index; reading them by position would silently
    give each node the value meant for another when the index is not in node order."""
    if isinstance(init, np.ndarray) or not (hasattr(init, "index") and hasattr(init, "items")):
        return None
    index = list(init.index)
    seen: set = set()
    for lab in index:
        if lab in seen:
            raise GraphInputError(f"`init`: node {lab!r} appears twice in the index")
        seen.add(lab)
    if getattr(init, "ndim", 1) == 1:
        return dict(init.items())
    return dict(zip(index, np.asarray(init.to_numpy()), strict=True))


def _seed_sequence(seed: Any) -> np.random.SeedSequence:
    if isinstance(seed, np.random.SeedSequence):
        # a copy: the callers spawn from it, and spawning from the caller's own object
        # would advance it, so the same SeedSequence passed twice gave two different runs
        # (and run_trials' "child k of seed.spawn(n_trials)" named children it never used)
        return np.random.SeedSequence(
            seed.entropy,
            spawn_key=seed.spawn_key,
            pool_size=seed.pool_size,
            n_children_spawned=seed.n_children_spawned,
        )
    if isinstance(seed, np.random.Generator):
        return np.random.SeedSequence(int(seed.integers(2**63)))
    if isinstance(seed, bool | np.bool_):
        # SeedSequence(True) is the seed 1: a flag passed in the wrong place
        raise GraphInputError(f"`seed` must be None, an int or a SeedSequence, got {seed!r}")
    if isinstance(seed, int | np.integer) and seed < 0:
        raise GraphInputError(f"`seed` must be a non-negative integer, got {seed}")
    try:
        return np.random.SeedSequence(seed)
    except (TypeError, ValueError):
        raise GraphInputError(
            f"`seed` must be None, an int or a SeedSequence, got {seed!r}"
        ) from None


def resolve_init(net: Network, init: Any, dim: int | None, rng: np.random.Generator) -> np.ndarray:
    """Initial values as a float64 ``(n, d)`` array.

    ``init`` is ``None``, a mapping ``label -> value`` (a pandas Series or DataFrame counts as
    one, by its index), or an ``(n,)`` / ``(n, d)`` array in node order. Nodes without a
    value draw ``Uniform[0, 1)`` from ``rng``; all values must be finite.
    """
    n = net.n
    dim = _check_dim(dim)
    labelled = _labelled_init(init)
    if labelled is not None:
        init = labelled
    if init is not None and not isinstance(init, Mapping):
        arr = _init_array(init)
        if arr.shape[0] != n:
            raise GraphInputError(f"`init` has {arr.shape[0]} values for a graph of {n} nodes")
        arr = arr.reshape(n, -1)
        if arr.shape[1] == 0:
            raise GraphInputError("`init` has 0 columns; each node needs at least one value")
        if dim is not None and arr.shape[1] != dim:
            raise GraphInputError(f"`init` has dimension {arr.shape[1]} but dim={dim}")
        bad = np.nonzero(~np.isfinite(arr).all(axis=1))[0]
        if bad.size:
            i = int(bad[0])
            raise GraphInputError(
                f"`init` value for node {net.labels[i]!r} is not finite ({arr[i].tolist()})"
            )
        return np.ascontiguousarray(arr, dtype=np.float64)
    d = 1 if dim is None else dim
    if init and dim is None:
        lab, first = next(iter(init.items()))
        d = int(np.size(first))
        if d < 1:
            raise GraphInputError(f"`init` value for node {lab!r} is empty")
    x = rng.uniform(0.0, 1.0, size=(n, d))
    for lab, val in (init or {}).items():
        try:
            i = net.index_of(lab)
        except GraphInputError as exc:
            raise GraphInputError(f"`init`: {exc}") from None
        try:
            v = np.asarray(val, dtype=float).reshape(-1)
            if np.asarray(val).dtype.kind in "USO":
                # text ("1.5") parses, but the array form and --init refuse it: almost
                # always a misplaced argument
                raise ValueError
        except OverflowError:
            # a Python int past the float range: a bare OverflowError naming no node
            raise GraphInputError(
                f"`init` value for node {lab!r} is too large for a float"
            ) from None
        except (TypeError, ValueError):
            raise GraphInputError(
                f"`init` value for node {lab!r} is not a number: {val!r}"
            ) from None
        if v.size != d:
            raise GraphInputError(f"`init` value for node {lab!r} has {v.size} entries, not {d}")
        if not np.isfinite(v).all():
            raise GraphInputError(f"`init` value for node {lab!r} is not finite ({val!r})")
        x[i] = v
    return x


def _init_array(init: Any) -> np.ndarray:
    """``init`` given in node order as a float array of 1 or 2 dimensions."""
    shape_msg = (
        "`init` must be a mapping node -> value or an (n,) / (n, d) array of numbers in node order"
    )
    # a set has no order, so there is no node order to read it in
    if isinstance(init, str | bytes | set | frozenset):
        raise GraphInputError(f"{shape_msg}, got {type(init).__name__}")
    try:
        raw = np.asarray(init)
    except ValueError:
        raise GraphInputError(f"{shape_msg}; rows of different lengths") from None
    if raw.dtype.kind not in "biuf":
        raise GraphInputError(f"{shape_msg}, got values of type {raw.dtype}")
    if raw.ndim not in (1, 2):
        raise GraphInputError(f"{shape_msg}, got {raw.ndim} dimensions")
    return raw.astype(np.float64)


def resolve_weights(net: Network, weights: Any) -> tuple[np.ndarray, np.ndarray]:
    """User weights as ``(w_edge aligned with the CSR, w_self)``; empty arrays = uniform.

    ``weights`` is an ``(n, n)`` array (dense or scipy sparse; row ``i`` = the weights node
    ``i`` gives, ``W[i, i]`` its self weight), a pandas DataFrame (read by its index and
    columns labels) or a mapping ``node -> {node: weight}``. Every row must give a weight
    ``> 0`` to the node itself and to each in-neighbour, none to other nodes, and sum to 1
    (within 1e-9).
    """
    if weights is None or (isinstance(weights, str) and weights == "uniform"):
        return _EMPTY_F, _EMPTY_F
    n = net.n
    weights = _labelled_weights(net, weights)
    rows = np.repeat(np.arange(n), np.diff(net.indptr))
    cols = net.indices.astype(np.int64)
    if isinstance(weights, Mapping):
        w_edge = np.zeros(rows.size)
        w_self = np.zeros(n)
        for lab in net.labels:
            if lab not in weights:
                raise GraphInputError(
                    f"weights: no row for node {lab!r} (a mapping is node -> {{in-neighbour: "
                    "weight}, with the node itself for its self weight)"
                )
        for lab, row in weights.items():
            try:
                i = net.index_of(lab)
            except GraphInputError as exc:
                raise GraphInputError(f"weights: {exc}") from None
            if not isinstance(row, Mapping):
                raise GraphInputError(
                    f"weights: row of node {lab!r} must be a mapping node -> weight, "
                    f"got {type(row).__name__}"
                )
            nb = {int(j): k for k, j in enumerate(net.in_neighbors(i))}
            base = int(net.indptr[i])
            for lab2, w in row.items():
                try:
                    j = net.index_of(lab2)
                except GraphInputError:
                    raise GraphInputError(
                        f"weights: row of {lab!r} names unknown node {lab2!r}"
                    ) from None
                w = as_number(
                    w, f"weights: node {lab!r} gives a non-numeric weight {w!r} to {lab2!r}"
                )
                if j == i:
                    w_self[i] = w
                elif j in nb:
                    w_edge[base + nb[j]] = w
                elif w != 0.0:
                    raise GraphInputError(
                        f"weights: node {lab!r} gives weight {w} to {lab2!r}, which is not an "
                        f"in-neighbour"
                    )
    else:
        try:
            import scipy.sparse as sp

            W = weights.toarray() if sp.issparse(weights) else np.asarray(weights, dtype=float)
        except (TypeError, ValueError):
            raise GraphInputError("weights: expected an (n, n) array or a mapping") from None
        if W.shape != (n, n):
            raise GraphInputError(f"weights: expected shape ({n}, {n}), got {W.shape}")
        w_edge = W[rows, cols].astype(float)
        w_self = np.diag(W).astype(float).copy()
        on_edge = np.zeros((n, n), dtype=bool)
        on_edge[rows, cols] = True
        np.fill_diagonal(on_edge, True)
        off = np.argwhere((W != 0) & ~on_edge)
        if off.size:
            i, j = map(int, off[0])
            raise GraphInputError(
                f"weights: node {net.labels[i]!r} gives weight {W[i, j]} to {net.labels[j]!r}, "
                f"which is not an in-neighbour"
            )
    for i in range(n):
        if not (w_self[i] > 0 and math.isfinite(w_self[i])):
            raise GraphInputError(
                f"weights: node {net.labels[i]!r} needs a self weight > 0, got {w_self[i]}"
            )
    bad = np.nonzero(~(w_edge > 0) | ~np.isfinite(w_edge))[0]
    if bad.size:
        e = int(bad[0])
        raise GraphInputError(
            f"weights: node {net.labels[int(rows[e])]!r} gives weight {w_edge[e]} to in-neighbour "
            f"{net.labels[int(cols[e])]!r}; every weight must be >= alpha > 0"
        )
    sums = w_self + np.bincount(rows, weights=w_edge, minlength=n)
    off_one = np.nonzero(np.abs(sums - 1.0) > 1e-9)[0]
    if off_one.size:
        i = int(off_one[0])
        raise GraphInputError(f"weights: row of node {net.labels[i]!r} sums to {sums[i]}, not 1")
    return np.ascontiguousarray(w_edge), np.ascontiguousarray(w_self)


def _labelled_weights(net: Network, weights: Any) -> Any:
    """A pandas DataFrame given as ``weights`` as an ``(n, n)`` array in node order, read by
    its index (rows) and columns labels; anything else as it is.

    Read by position, a DataFrame whose labels are not in node order silently gave each
    node the weights meant for another (as ``init`` by a Series would)."""
    if not all(hasattr(weights, a) for a in ("index", "columns", "to_numpy")):
        return weights
    for what, axis in (("index", weights.index), ("columns", weights.columns)):
        seen: set = set()
        for lab in axis:
            if lab in seen:
                raise GraphInputError(f"weights: node {lab!r} appears twice in the {what}")
            seen.add(lab)
            try:
                net.index_of(lab)
            except GraphInputError as exc:
                raise GraphInputError(f"weights ({what}): {exc}") from None
        for lab in net.labels:
            if lab not in seen:
                raise GraphInputError(f"weights: node {lab!r} is missing from the {what}")
    labels = list(net.labels)
    try:
        return weights.loc[labels, labels].to_numpy(dtype=float)
    except (TypeError, ValueError):
        raise GraphInputError("weights: the DataFrame must hold numbers") from None


def _read_only(a: np.ndarray) -> np.ndarray:
    """A read-only view of ``a``: attacks get the live states as ``ctx.x`` (and the
    initial ones as ``ctx.init``), and a user attack writing into them would have changed
    the normal nodes' states, outside every rule of the algorithm."""
    view = a.view()
    view.flags.writeable = False
    return view


def _sanitize(a: np.ndarray) -> np.ndarray:
    # NaN ranks as +inf (SPEC §3 rule, see algorithms.py); the kernel never sees a NaN
    a = np.asarray(a, dtype=np.float64)
    return np.ascontiguousarray(np.where(np.isnan(a), np.inf, a))


def _byz_edges(indptr, indices, is_adv, active, adv):
    """CSR positions whose sender is an adversary and receiver normal, and the ov map."""
    n = indptr.size - 1
    rows = np.repeat(np.arange(n, dtype=np.int64), np.diff(indptr))
    pos = np.nonzero(is_adv[indices] & active[rows])[0]
    ov = np.full(indices.size, -1, dtype=np.int64)
    ov[pos] = np.arange(pos.size)
    senders = indices[pos].astype(np.int64)
    return ov, senders, rows[pos], np.searchsorted(adv, senders).astype(np.int64)


@dataclass
class _Setup:
    """Everything about a run that does not depend on the adversaries / init / attack."""

    net: Network
    tv: TimeVaryingNetwork | None
    alg: Algorithm
    F: int
    model: str
    steps: int
    tol: float
    w_edge: np.ndarray
    w_self: np.ndarray
    early_stop: bool
    keep: bool


def _make_setup(G, algorithm, F, model, steps, tol, weights, early_stop, keep, color_attr):
    tv = G if isinstance(G, TimeVaryingNetwork) else None
    if tv is not None and color_attr != "color" and color_attr != tv.color_attr:
        # the colors were read when the network was built: another color_attr here was
        # silently ignored, and a graph colored by it ran (and was checked) as another
        raise GraphInputError(
            f"`color_attr`={color_attr!r}, but the time-varying network read its colors from "
            f"{tv.color_attr!r}; pass color_attr to TimeVaryingNetwork instead"
        )
    net = tv.base if tv is not None else network_of(G, color_attr=color_attr)
    alg = get_algorithm(algorithm)
    F = check_F(F)
    model = parse_model(model)
    steps = _check_steps(steps)
    tol = _check_tol(tol)
    if tv is not None and weights is not None:
        raise GraphInputError("`weights` are not supported with time-varying networks")
    w_edge, w_self = resolve_weights(net, weights)
    # bools, not truthiness: early_stop="no" stopped early
    early_stop = check_bool("early_stop", early_stop)
    keep = check_bool("keep_trajectories", keep)
    return _Setup(net, tv, alg, F, model, steps, tol, w_edge, w_self, early_stop, keep)


def _check_model(S: _Setup, adv: np.ndarray, allow_any: bool) -> None:
    if S.tv is None or S.model != "local":
        check_threat_model(S.net, adv, S.F, S.model, allow_any_adversaries=allow_any)
        return
    # F-local on a time-varying network is a rule about each round's graph, not the base
    # (a callable's base only gives the nodes: its rounds are checked as they come)
    for k, g in enumerate(S.tv.graphs()):
        try:
            check_threat_model(
                S.net, adv, S.F, S.model, allow_any_adversaries=allow_any, csr=(g.indptr, g.indices)
            )
        except ThreatModelError as exc:
            raise ThreatModelError(f"graph {k} of the time-varying network: {exc}") from None


def _physical_memory() -> int | None:
    try:
        return int(os.sysconf("SC_PAGE_SIZE")) * int(os.sysconf("SC_PHYS_PAGES"))
    except (AttributeError, ValueError, OSError):
        return None


def _check_memory(S: _Setup, n: int, d: int, adv: np.ndarray, byz: bool) -> None:
    """Refuse a run whose per-round arrays cannot fit in this machine's memory.

    Without this, a huge ``steps`` ends in a MemoryError traceback or, with overcommit, in
    the process being killed half-way; the message says what to change instead."""
    per_round = (1 + 2 * d) + 2 * adv.size * d  # spread, min, max; attack values (+ clean copy)
    if S.keep:
        per_round += n * d
    if byz and adv.size:
        per_round += 2 * d * int(np.isin(S.net.indices, adv).sum())
    need = 8 * (S.steps + 1) * per_round
    have = _physical_memory()
    if have is not None and need > 0.8 * have:
        hint = (
            " or keep no trajectories (keep_trajectories=False; CLI: no --save/--plot)"
            if S.keep
            else ""
        )
        raise GraphInputError(
            f"steps={S.steps} needs about {need / 2**30:.1f} GiB for the run's per-round arrays, "
            f"more than this machine's {have / 2**30:.1f} GiB: use fewer steps{hint}"
        )


def _execute(
    S: _Setup,
    adv: np.ndarray,
    x0: np.ndarray,
    attack: Attack,
    byz: bool,
    rng: np.random.Generator,
    allow_any: bool,
    notes: tuple[str, ...] = (),
) -> SimulationResult:
    from rescon.consensus import _kernels as K

    net = S.net
    n, d = x0.shape
    active = np.ones(n, dtype=bool)
    active[adv] = False
    if not active.any():
        raise GraphInputError("every node is an adversary: nothing to simulate")
    m0 = np.ascontiguousarray(x0[active].min(axis=0))
    M0 = np.ascontiguousarray(x0[active].max(axis=0))
    is_adv = ~active
    ctx = AttackContext(
        labels=net.labels, adv=adv, normal=active, init=_read_only(x0), rng=rng, byzantine=byz
    )
    _check_memory(S, n, d, adv, byz)
    steps = S.steps
    colors = net.colors
    traj = np.empty((steps + 1 if S.keep else 0, n, d))
    spread = np.empty(steps + 1)
    nmin = np.empty((steps + 1, d))
    nmax = np.empty((steps + 1, d))
    adaptive = bool(attack.adaptive)

    if S.tv is None and not adaptive:
        indptr, indices = net.indptr, net.indices
        if byz and adv.size:
            ov, ctx.edge_sender, ctx.edge_receiver, ctx.edge_adv_pos = _byz_edges(
                indptr, indices, is_adv, active, adv
            )
            edge_sched = _sanitize(
                attack_values(
                    attack.edge_schedule(steps, ctx),
                    (steps + 1, ctx.edge_sender.size, d),
                    attack,
                    "edge_schedule()",
                )
            )
        else:
            ov, edge_sched = _EMPTY_I, np.zeros((steps + 1, 0, d))
        raw = attack_values(
            attack.schedule(steps, ctx), (steps + 1, adv.size, d), attack, "schedule()"
        )
        last, vstep, vnode = K.msr_run(
            x0,
            adv,
            _sanitize(raw),
            edge_sched,
            ov,
            indptr,
            indices,
            colors[indices],
            active,
            S.F,
            S.alg.code,
            S.w_edge,
            S.w_self,
            steps,
            m0,
            M0,
            S.tol,
            S.early_stop,
            traj,
            spread,
            nmin,
            nmax,
        )
    else:
        x = x0.copy()
        nxt = np.empty_like(x)
        raw = np.empty((steps + 1, adv.size, d))
        vstep = vnode = -1
        last = 0
        static_byz = None
        # sender colors per CSR position, once per distinct graph rather than once a round
        # (an O(nnz) gather); keyed by identity, few graphs at a time
        ecol_cache: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        for t in range(steps + 1):
            s, viol = K.normal_stats(x, active, m0, M0, nmin[t], nmax[t])
            spread[t] = s
            if viol >= 0 and vstep < 0:
                vstep, vnode = t, viol
            if S.keep:
                traj[t] = x
            last = t
            ctx.x = _read_only(x)
            raw[t] = attack_values(attack.values(t, ctx), (adv.size, d), attack, "values()")
            if t == steps or (S.early_stop and s <= S.tol):
                break
            if S.tv is not None:
                indptr, indices = S.tv.csr(t)
                if S.tv.period is None and S.model == "local":
                    try:
                        check_threat_model(
                            net,
                            adv,
                            S.F,
                            S.model,
                            allow_any_adversaries=allow_any,
                            csr=(indptr, indices),
                        )
                    except ThreatModelError as exc:
                        raise ThreatModelError(f"the graph of step {t}: {exc}") from None
            else:
                indptr, indices = net.indptr, net.indices
            send = x.copy()
            send[adv] = _sanitize(raw[t])
            if byz and adv.size:
                if S.tv is not None or static_byz is None:
                    static_byz = _byz_edges(indptr, indices, is_adv, active, adv)
                ov, ctx.edge_sender, ctx.edge_receiver, ctx.edge_adv_pos = static_byz
                ev = _sanitize(
                    attack_values(
                        attack.edge_values(t, ctx),
                        (ctx.edge_sender.size, d),
                        attack,
                        "edge_values()",
                    )
                )
            else:
                ov, ev = _EMPTY_I, np.zeros((0, d))
            hit = ecol_cache.get(id(indices))
            if hit is None or hit[0] is not indices:
                if len(ecol_cache) > 8:
                    ecol_cache.clear()
                hit = ecol_cache[id(indices)] = (indices, colors[indices])
            K.msr_round(
                x,
                _sanitize(send),
                indptr,
                indices,
                hit[1],
                active,
                ov,
                ev,
                S.F,
                S.alg.code,
                S.w_edge,
                S.w_self,
                nxt,
            )
            x, nxt = nxt, x

    T = int(last)
    spread = spread[: T + 1].copy()
    trajectories = None
    if S.keep:
        tr = traj[: T + 1]
        if adv.size:
            tr[:, adv, :] = np.nan if byz else raw[: T + 1]
        trajectories = tr[:, :, 0] if d == 1 else tr
    ok = spread <= S.tol
    if ok[-1]:
        bad = np.nonzero(~ok)[0]
        agreement_step: int | None = int(bad[-1]) + 1 if bad.size else 0
    else:
        agreement_step = None

    def scal(a):
        return float(a[0]) if d == 1 else a.copy()

    return SimulationResult(
        trajectories=trajectories,
        labels=net.labels,
        colors=tuple(map(net.color_labels.__getitem__, net.colors.tolist())),
        normal_mask=active,
        adversaries=tuple(net.labels[int(i)] for i in adv),
        spread=spread,
        agreement=bool(ok[-1]),
        agreement_step=agreement_step,
        final_spread=float(spread[-1]),
        safety_held=bool(vstep < 0),
        first_violation=None if vstep < 0 else {"step": int(vstep), "node": net.labels[int(vnode)]},
        normal_min=scal(nmin[T]),
        normal_max=scal(nmax[T]),
        initial_min=scal(m0),
        initial_max=scal(M0),
        steps=steps,
        steps_run=T,
        algorithm=S.alg.name,
        F=S.F,
        model=S.model,
        byzantine=byz,
        attack=attack.spec(),
        tol=S.tol,
        dim=d,
        notes=tuple(net.notes) + tuple(notes),
    )


def _resolve_byzantine(attack: Attack, byzantine: bool | None) -> bool:
    # None or a bool: by truthiness byzantine="False" ran (and reported) a Byzantine run
    if byzantine is not None:
        byzantine = check_bool("byzantine", byzantine)
    if attack.byzantine_only:
        if byzantine is False:
            raise GraphInputError(
                f"attack {attack.name!r} sends per-receiver values and needs byzantine=True"
            )
        return True
    return bool(byzantine)


def simulate(
    G: Any,
    *,
    algorithm: str = "rcpc",
    F: int,
    adversaries: Iterable[Hashable] | None = (),
    model: str = "total",
    attack: str | Attack | None = "constant:value=1000",
    steps: int = 500,
    seed: Any = None,
    init: Mapping | np.ndarray | None = None,
    tol: float = 1e-9,
    weights: Any = None,
    byzantine: bool | None = None,
    allow_any_adversaries: bool = False,
    early_stop: bool = False,
    dim: int | None = None,
    keep_trajectories: bool = True,
    color_attr: str = "color",
) -> SimulationResult:
    """Simulate W-MSR or RCP-C with adversaries (SPEC §3).

    Parameters
    ----------
    G : networkx graph, Network or TimeVaryingNetwork
        The network; ``N(v)`` is the set of in-neighbours; colors from ``color_attr``.
    algorithm : {"rcpc", "wmsr"}
        The update rule of the normal nodes (see :mod:`rescon.consensus.algorithms` for
        the exact semantics and tie-breaking).
    F : int
        The filter parameter (and the threat model's bound), ``>= 0``.
    adversaries : iterable of node labels
        The adversaries; they must meet the threat model unless
        ``allow_any_adversaries=True``.
    model : {"total", "local"}
        F-total (at most ``F`` adversaries) or F-local (at most ``F`` among the
        in-neighbours of each normal node); both require one adversary color.
    attack : str or Attack
        ``"name:key=value,..."`` (see :func:`rescon.consensus.attacks.parse_attack`) or an
        :class:`~rescon.consensus.attacks.Attack`; a plain callable ``fn(t, ctx)`` is wrapped.
    steps : int
        Number of rounds, ``>= 1``.
    seed : int, SeedSequence or None
        Seeds the initial values that ``init`` leaves out and random attacks.
    init : mapping, pandas Series / DataFrame, or array, optional
        ``node -> value`` (others ``Uniform[0, 1)`` from the seed; a Series or DataFrame is
        read by its index labels, like a mapping) or an ``(n,)`` / ``(n, d)`` array in node
        order; values must be finite.
    tol : float
        Agreement threshold on the spread of the normal values.
    weights : array (n, n), scipy sparse, pandas DataFrame, mapping, or None
        ``None`` = uniform. Otherwise ``W[i, j]`` is the weight node ``i`` gives to
        in-neighbour ``j`` (a DataFrame: the entry at row label ``i``, column label ``j``,
        whatever their order; a mapping: ``{i: {j: W[i, j], ...}, ...}`` by node labels,
        one row per node) and ``W[i, i]`` its self weight; each must be ``> 0``, rows must
        sum to 1, and each round weights are renormalised over the kept set (so every used
        weight is ``>= alpha = min W > 0``). Not supported with a time-varying network.
    byzantine : bool or None
        Byzantine adversaries (a value per receiver); ``None`` = malicious unless the attack
        is Byzantine-only (``split``, or a ``CallableAttack(per_edge=True)``). The guarantees behind F_total and F_local (Theorem
        1) are for malicious adversaries, which send one value to all; Byzantine ones can
        defeat RCP-C on graphs those figures call safe.
    allow_any_adversaries : bool
        Skip the threat-model check (experiments outside the theorems).
    early_stop : bool
        Stop at the first step whose spread is ``<= tol``; trajectories are then truncated.
        Inside the threat model the normal nodes' range never widens, so this changes no
        verdict. With ``allow_any_adversaries=True`` it can widen again: an early-stopped
        run then reports agreement and safety as of the step where it stopped.
    dim : int, optional
        State dimension ``d >= 1`` when ``init`` does not fix it (vector states are filtered
        coordinate-wise).
    keep_trajectories : bool
        Store the ``(steps+1, n[, d])`` trajectories (disable for very large runs).
    color_attr : str
        Node attribute holding the colors of a networkx graph (a time-varying network
        has read its colors already: give it to :class:`TimeVaryingNetwork`).

    Returns
    -------
    SimulationResult

    Raises
    ------
    GraphInputError
        Bad parameter, unknown node, bad initial values or weights (message names it).
    ThreatModelError
        The adversaries break the threat model (message names the rule).

    Notes
    -----
    Cost per round ``O(nnz * d * F)`` (a branch-free selection network of ``F+1`` slots per
    received value; ``F`` is small in practice).
    With a static graph and a non-adaptive attack all rounds run in one numba call.

    References
    ----------
    LeBlanc et al., "Resilient asymptotic consensus in robust networks", IEEE JSAC 2013
    (W-MSR); Ghawash & Abbas, Section 4 and Theorem 1 (RCP-C).

    Examples
    --------
    >>> import networkx as nx
    >>> r = simulate(nx.complete_graph(7), algorithm="wmsr", F=2, adversaries=[0, 1],
    ...              attack="extremes", steps=60, seed=1)
    >>> r.agreement, r.safety_held
    (True, True)
    """
    S = _make_setup(
        G, algorithm, F, model, steps, tol, weights, early_stop, keep_trajectories, color_attr
    )
    adv = adversary_indices(S.net, adversaries)
    att = parse_attack(attack)
    byz = _resolve_byzantine(att, byzantine)
    # by truthiness allow_any_adversaries="no" skipped the threat-model check
    allow_any_adversaries = check_bool("allow_any_adversaries", allow_any_adversaries)
    _check_model(S, adv, allow_any_adversaries)
    ss_init, ss_attack = _seed_sequence(seed).spawn(2)
    x0 = resolve_init(S.net, init, dim, np.random.default_rng(ss_init))
    return _execute(S, adv, x0, att, byz, np.random.default_rng(ss_attack), allow_any_adversaries)
