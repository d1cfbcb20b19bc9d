"""Threat models (SPEC §3): F-total / F-local, malicious / Byzantine, one adversary color.

* **F-total**: at most ``F`` adversaries in the whole network.
* **F-local**: at most ``F`` adversaries among the in-neighbours of every *normal* node
  (LeBlanc et al. 2013, Def. 3).
* In both, all adversaries share one color (the paper's Section 2: an attacker exploits the
  vulnerabilities of one node type).

:func:`check_threat_model` says which rule a set breaks; ``allow_any_adversaries=True`` skips
the check for experiments outside the theorems.
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable

import numpy as np

from rescon.errors import GraphInputError, ThreatModelError
from rescon.network import Network

__all__ = ["MODELS", "adversary_indices", "check_F", "check_threat_model", "parse_model"]

MODELS = ("total", "local")


def parse_model(model: str) -> str:
    """``"total"`` or ``"local"`` (also accepts ``"F-total"``, ``"f_local"``)."""
    key = str(model).lower().replace("-", "_")
    key = key[2:] if key.startswith("f_") else key
    if key not in MODELS:
        raise GraphInputError(f"unknown threat model {model!r}; valid models: 'total', 'local'")
    return key


#: Largest F accepted (far beyond any network's size).
MAX_F = 2**31 - 1


def check_F(F) -> int:
    """``F`` as a non-negative int or ``GraphInputError`` naming it.

    Python and numpy integers only: ``"2"`` or ``2.0`` are refused rather than converted, and
    so are bools (``True`` would otherwise pass as ``F = 1``)."""
    if isinstance(F, bool) or not isinstance(F, int | np.integer):
        raise GraphInputError(f"`F` must be a non-negative integer, got {F!r}")
    if F < 0:
        raise GraphInputError(f"`F` must be >= 0, got {F}")
    if F > MAX_F:
        # the kernels count in 64-bit integers; no network has this many nodes anyway
        raise GraphInputError(f"`F` must be at most {MAX_F}, got {F}")
    return int(F)


def adversary_indices(net: Network, adversaries: Iterable[Hashable] | None) -> np.ndarray:
    """Sorted internal indices of the adversary labels; errors name the label at fault."""
    if adversaries is None:
        return np.zeros(0, dtype=np.int64)
    if isinstance(adversaries, str | bytes) or not isinstance(adversaries, Iterable):
        adversaries = [adversaries]
    if isinstance(adversaries, np.ndarray) and adversaries.dtype == bool:
        raise GraphInputError(
            "adversaries: a boolean mask is not a list of nodes; pass the labels "
            "(for nodes in order: [labels[i] for i in np.flatnonzero(mask)])"
        )
    idx = []
    for lab in adversaries:
        try:
            idx.append(net.index_of(lab))
        except GraphInputError as exc:
            raise GraphInputError(f"adversaries: {exc}") from None
    arr = np.array(idx, dtype=np.int64)
    uniq = np.unique(arr)
    if uniq.size != arr.size:
        seen: set[int] = set()
        for i in arr.tolist():
            if i in seen:
                raise GraphInputError(f"adversaries: node {net.labels[i]!r} is listed twice")
            seen.add(i)
    return uniq


def local_counts(indptr: np.ndarray, indices: np.ndarray, is_adv: np.ndarray) -> np.ndarray:
    """Number of adversaries among the in-neighbours of each node."""
    n = indptr.size - 1
    rows = np.repeat(np.arange(n), np.diff(indptr))
    return np.bincount(rows, weights=is_adv[indices].astype(np.float64), minlength=n).astype(
        np.int64
    )


def check_threat_model(
    net: Network,
    adv: np.ndarray,
    F: int,
    model: str,
    *,
    allow_any_adversaries: bool = False,
    csr: tuple[np.ndarray, np.ndarray] | None = None,
) -> None:
    """Raise :class:`ThreatModelError` naming the rule that ``adv`` breaks.

    Parameters
    ----------
    net : Network
    adv : int array
        Internal indices of the adversaries.
    F : int
    model : {"total", "local"}
    allow_any_adversaries : bool
        Skip every check (experiments outside the theorems).
    csr : (indptr, indices), optional
        Check F-local against this graph instead of ``net`` (time-varying networks).

    Complexity ``O(n + nnz)``.
    """
    if allow_any_adversaries or adv.size == 0:
        return
    hint = (
        " (pass allow_any_adversaries=True, CLI --allow-any-adversaries, to run outside the "
        "threat model)"
    )
    cols = net.colors[adv]
    if np.any(cols != cols[0]):
        other = int(adv[np.nonzero(cols != cols[0])[0][0]])
        first = int(adv[0])
        raise ThreatModelError(
            f"adversaries must share one color: {net.labels[first]!r} has color "
            f"{net.color_labels[int(cols[0])]!r} but {net.labels[other]!r} has color "
            f"{net.color_labels[int(net.colors[other])]!r}{hint}"
        )
    if model == "total":
        if adv.size > F:
            raise ThreatModelError(
                f"F-total model allows at most F={F} adversaries, got {adv.size}{hint}"
            )
        return
    indptr, indices = (net.indptr, net.indices) if csr is None else csr
    is_adv = np.zeros(net.n, dtype=bool)
    is_adv[adv] = True
    counts = local_counts(indptr, indices, is_adv)
    counts[is_adv] = 0
    worst = int(np.argmax(counts))
    if counts[worst] > F:
        nb = indices[indptr[worst] : indptr[worst + 1]]
        names = ", ".join(repr(net.labels[int(j)]) for j in nb if is_adv[j])
        raise ThreatModelError(
            f"F-local model allows at most F={F} adversaries among the in-neighbours of each "
            f"normal node; node {net.labels[worst]!r} has {int(counts[worst])} ({names}){hint}"
        )
