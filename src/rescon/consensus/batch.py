"""Monte-Carlo batches: many trials of W-MSR / RCP-C in one call.

Each trial draws its initial values (``Uniform[init_low, init_high)``) and an adversary set
from one color class within the threat model, from its own child seed
(``numpy.random.SeedSequence(seed).spawn(n_trials)``), so a trial's outcome does not depend on
how trials are scheduled. Trials run through the same compiled kernel as :func:`simulate`;
an optional ``concurrent.futures.Executor`` (e.g. Dask's ``Client.get_executor()``) spreads
chunks of trials over workers.
"""

from __future__ import annotations

import warnings
from collections.abc import Hashable, Sequence
from typing import Any

import numpy as np

from rescon._checks import check_bool, check_int
from rescon.consensus.attacks import Attack, parse_attack
from rescon.consensus.engine import (
    _check_model,
    _execute,
    _make_setup,
    _resolve_byzantine,
    _seed_sequence,
)
from rescon.consensus.result import VERDICT_KEYS
from rescon.consensus.threat import local_counts
from rescon.errors import GraphInputError, ThreatModelError
from rescon.network import Network

__all__ = ["draw_adversaries", "run_trials"]

COLUMNS = ("trial", "adversary_color", "n_adversaries", "adversaries", *VERDICT_KEYS, "steps_run")


def draw_adversaries(
    net: Network,
    F: int,
    model: str,
    rng: np.random.Generator,
    *,
    color: int | None = None,
    n_adversaries: int | None = None,
    rounds: Sequence[Network] | None = None,
) -> np.ndarray:
    """A random adversary set of one color class that meets the threat model.

    F-total: ``min(n_adversaries or F, class size)`` distinct nodes of the class. F-local: the
    class's nodes in random order, each added when every normal node keeps at most ``F``
    adversarial in-neighbours, until ``n_adversaries`` are taken or the pass ends (then
    fewer; default: as many as this one greedy pass takes; a node refused early is not
    tried again, so the set need not be maximal).
    ``color`` is a color id; ``None`` picks a class uniformly at random. ``rounds``: the
    graphs F-local must hold on (default ``[net]``; the periodic sequence of a time-varying
    network).
    """
    if color is None:
        color = int(rng.integers(net.n_colors))
    members = np.nonzero(net.colors == color)[0]
    order = rng.permutation(members)
    if model == "total":
        k = min(F if n_adversaries is None else n_adversaries, members.size, net.n - 1)
        return np.sort(order[:k]).astype(np.int64)
    limit = members.size if n_adversaries is None else n_adversaries
    graphs = [net] if not rounds else list(rounds)
    outs_of = [g.out_csr() for g in graphs]
    is_adv = np.zeros(net.n, dtype=bool)
    counts = [local_counts(g.indptr, g.indices, is_adv) for g in graphs]
    chosen: list[int] = []
    for u in order.tolist():
        if len(chosen) >= limit or len(chosen) >= net.n - 1:
            break
        receivers = []
        for out_ptr, out_idx in outs_of:
            outs = out_idx[out_ptr[u] : out_ptr[u + 1]]
            receivers.append(outs[~is_adv[outs]])
        if any(np.any(cnt[rec] + 1 > F) for cnt, rec in zip(counts, receivers, strict=True)):
            continue
        # u itself becomes an adversary, so its own count stops mattering
        for cnt, rec in zip(counts, receivers, strict=True):
            cnt[rec] += 1
        is_adv[u] = True
        chosen.append(u)
    return np.sort(np.array(chosen, dtype=np.int64))


def _check_init_range(low: Any, high: Any) -> tuple[float, float]:
    """``(init_low, init_high)`` as floats with ``low <= high`` and a finite width."""
    out = []
    for name, v in (("init_low", low), ("init_high", high)):
        try:
            if isinstance(v, str | bytes):
                raise TypeError
            f = float(v)
        except (TypeError, ValueError):
            raise GraphInputError(f"`{name}` must be a number, got {v!r}") from None
        if not np.isfinite(f):
            raise GraphInputError(f"`{name}` must be finite, got {v!r}")
        out.append(f)
    lo, hi = out
    # numpy draws low + (high - low) * u, which needs a finite, non-negative width
    if not np.isfinite(hi - lo):
        raise GraphInputError(
            f"`init_high - init_low` must be finite, got init_low={low!r}, init_high={high!r}"
        )
    if lo > hi:
        raise GraphInputError(
            f"`init_low` must be <= `init_high`, got init_low={low!r}, init_high={high!r}"
        )
    return lo, hi


def _trial_rows(S, trials, attack, byz, color, n_adv, init_low, init_high, allow_any):
    rows = []
    # F-local on a periodic time-varying network must hold in every round's graph
    rounds = S.tv.graphs() if S.tv is not None and S.model == "local" else None
    for k, child in trials:
        rng_adv, rng_init, rng_attack = (np.random.default_rng(s) for s in child.spawn(3))
        adv = draw_adversaries(
            S.net, S.F, S.model, rng_adv, color=color, n_adversaries=n_adv, rounds=rounds
        )
        _check_model(S, adv, allow_any)
        x0 = rng_init.uniform(init_low, init_high, size=(S.net.n, 1))
        res = _execute(S, adv, x0, attack, byz, rng_attack, allow_any)
        rows.append(
            {
                "trial": k,
                "adversary_color": S.net.color_labels[int(S.net.colors[adv[0]])]
                if adv.size
                else None,
                "n_adversaries": int(adv.size),
                "adversaries": tuple(S.net.labels[int(i)] for i in adv),
                "agreement": res.agreement,
                "agreement_step": res.agreement_step,
                "final_spread": res.final_spread,
                "safety_held": res.safety_held,
                "normal_min": res.normal_min,
                "normal_max": res.normal_max,
                "steps_run": res.steps_run,
            }
        )
    return rows


def run_trials(
    G: Any,
    *,
    algorithm: str = "rcpc",
    F: int,
    model: str = "total",
    attack: str | Attack = "constant:value=1000",
    n_trials: int = 100,
    steps: int = 200,
    seed: Any = None,
    adversary_color: Hashable | None = None,
    n_adversaries: int | None = None,
    byzantine: bool | None = None,
    tol: float = 1e-9,
    early_stop: bool = True,
    init_low: float = 0.0,
    init_high: float = 1.0,
    weights: Any = None,
    executor: Any = None,
    chunk_size: int = 100,
    as_frame: bool | None = None,
    color_attr: str = "color",
):
    """Run ``n_trials`` random trials and return a table of outcomes.

    Parameters
    ----------
    G : graph, Network or TimeVaryingNetwork
        With ``model="local"`` a time-varying network must be a periodic sequence: each
        draw meets the F-local rule in every graph of it.
    algorithm, F, model, attack, steps, tol, weights, byzantine
        As in :func:`rescon.consensus.simulate`.
    n_trials : int
    seed : int or SeedSequence
        Parent seed; trial ``k`` uses child ``k`` of ``SeedSequence(seed).spawn(n_trials)``,
        split again into three streams (adversaries, initial values, attack). To rerun a
        trial with :func:`rescon.consensus.simulate`, pass its row's ``adversaries`` and
        the initial values from ``default_rng(child_k.spawn(3)[1]).uniform(init_low,
        init_high, size=(n, 1))[:, 0]``. A random attack draws from the third stream,
        which ``simulate(seed=...)`` reaches only through a fresh ``child_k`` that has
        spawned one child already (``simulate`` spawns two more, so its attack stream is
        ``child_k``'s child 2); an integer seed gives other draws.
    adversary_color : color label, optional
        The class adversaries are drawn from; default: a uniformly random class per trial.
    n_adversaries : int, optional
        How many adversaries (F-total default ``F``; F-local default: as many as one greedy
        pass over the class fits, see :func:`draw_adversaries`). A trial whose class is
        smaller, or whose F-local pass fits fewer, runs with fewer, without an error: its
        row's ``n_adversaries`` says how many.
    early_stop : bool
        Stop each trial once the spread is ``<= tol`` (default ``True``).
    init_low, init_high : float
        Initial values are ``Uniform[init_low, init_high)``; finite, ``init_low <= init_high``.
    executor : concurrent.futures.Executor, optional
        Runs chunks of ``chunk_size >= 1`` trials in parallel; results keep trial order.
    as_frame : bool, optional
        ``True``: a pandas DataFrame (error if pandas is missing); ``False``: a list of
        dicts; ``None``: a DataFrame when pandas is installed.

    Returns
    -------
    pandas.DataFrame or list of dict
        One row per trial with the columns of :data:`COLUMNS`. The network's notes (a
        ``color_attr`` no node has, ignored self-loops or duplicate edges) are each
        issued as a ``UserWarning`` and kept in a DataFrame's ``attrs["notes"]``.

    Notes
    -----
    Cost ``O(n_trials * steps * nnz)``; each trial is one compiled call for non-adaptive
    attacks on static graphs.

    Examples
    --------
    >>> import networkx as nx
    >>> rows = run_trials(nx.complete_graph(8), algorithm="wmsr", F=2, n_trials=3, steps=50,
    ...                   seed=0, as_frame=False)
    >>> [r["agreement"] for r in rows]
    [True, True, True]
    """
    n_trials = check_int("n_trials", n_trials, 1)
    if as_frame is not None:
        as_frame = check_bool("as_frame", as_frame)
    chunk_size = check_int("chunk_size", chunk_size, 1)
    init_low, init_high = _check_init_range(init_low, init_high)
    if executor is not None and not callable(getattr(executor, "submit", None)):
        raise GraphInputError(
            f"`executor` must be a concurrent.futures.Executor (with .submit), got {executor!r}"
        )
    S = _make_setup(G, algorithm, F, model, steps, tol, weights, early_stop, False, color_attr)
    if S.tv is not None and S.model == "local" and S.tv.period is None:
        raise ThreatModelError(
            "run_trials: F-local adversaries cannot be drawn for a time-varying network given "
            "as a callable (its rounds are unknown in advance); pass a periodic sequence of "
            "graphs, or use model='total'"
        )
    for note in S.net.notes:
        # a table of trials has no place for the network's notes (a misspelt color_attr
        # read as one color, ignored self-loops), which simulate() keeps on its result
        warnings.warn(f"run_trials: {note}", UserWarning, stacklevel=2)
    att = parse_attack(attack)
    byz = _resolve_byzantine(att, byzantine)
    color = None
    if adversary_color is not None:
        if adversary_color not in S.net.color_labels:
            raise GraphInputError(f"`adversary_color`: no node has color {adversary_color!r}")
        color = S.net.color_labels.index(adversary_color)
    if n_adversaries is not None:
        n_adversaries = check_int("n_adversaries", n_adversaries, 0)
    if n_adversaries is not None and S.model == "total" and n_adversaries > S.F:
        raise ThreatModelError(
            f"F-total model allows at most F={S.F} adversaries, got n_adversaries={n_adversaries}"
        )
    children = list(enumerate(_seed_sequence(seed).spawn(int(n_trials))))
    args = (S, att, byz, color, n_adversaries, init_low, init_high, False)
    if executor is None:
        rows = _trial_rows(S, children, *args[1:])
    else:
        chunks = [children[i : i + chunk_size] for i in range(0, len(children), chunk_size)]
        futures = [executor.submit(_trial_rows, S, ch, *args[1:]) for ch in chunks]
        rows = [row for fut in futures for row in fut.result()]
    if as_frame is False:
        return rows
    try:
        import pandas as pd
    except ImportError:
        if as_frame:
            from rescon.errors import require

            require("pandas", "data")
        return rows
    df = pd.DataFrame(rows, columns=list(COLUMNS))
    df.attrs["notes"] = list(S.net.notes)
    return df
