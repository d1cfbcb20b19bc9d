"""numba kernels of :mod:`rescon.robustness.heuristic` (arrays only, ``cache=True``).

Graphs come as CSR of in-neighbours (``indptr``, ``indices``) and of out-neighbours
(``optr``, ``oidx``), int64. Sides are int64 labels: 0 = neither set, 1 = S1, 2 = S2.

Notion codes of :func:`peel` (which nodes are *invalid*, i.e. may stay):
0 classic (d <= r-1), 1 with coloring, Definition 5 (d <= r-1 and k <= 2),
2 mono-chromatic, Definition 6 (k <= 2), 3 Definition 4 with X empty (d <= r-1 and k <= 1).
"""

from __future__ import annotations

import numba as nb
import numpy as np


@nb.njit(cache=True)
def _is_invalid(code, d, k, r):
    if code == 0:
        return d <= r - 1
    if code == 1:
        return d <= r - 1 and k <= 2
    if code == 2:
        return k <= 2
    return d <= r - 1 and k <= 1


@nb.njit(cache=True)
def peel(indptr, indices, optr, oidx, colors, n_colors, side, code, r):
    """Largest subset of each side whose nodes are all invalid (a union-closed family).

    Removing a node only enlarges the outside of the others, so peeling valid nodes in any
    order ends at the unique largest all-invalid subset. Returns the new side labels.
    O(m + n C) per call.
    """
    n = side.shape[0]
    out = side.copy()
    d = np.zeros(n, np.int64)
    cnt = np.zeros((n, n_colors), np.int64)
    k = np.zeros(n, np.int64)
    for v in range(n):
        if out[v] == 0:
            continue
        for j in range(indptr[v], indptr[v + 1]):
            u = indices[j]
            if out[u] != out[v]:
                d[v] += 1
                c = colors[u]
                if cnt[v, c] == 0:
                    k[v] += 1
                cnt[v, c] += 1
    stack = np.empty(n, np.int64)
    top = 0
    queued = np.zeros(n, np.bool_)
    for v in range(n):
        if out[v] != 0 and not _is_invalid(code, d[v], k[v], r):
            stack[top] = v
            top += 1
            queued[v] = True
    while top > 0:
        top -= 1
        v = stack[top]
        s = out[v]
        out[v] = 0
        cv = colors[v]
        for j in range(optr[v], optr[v + 1]):
            w = oidx[j]
            if out[w] == s:
                d[w] += 1
                if cnt[w, cv] == 0:
                    k[w] += 1
                cnt[w, cv] += 1
                if not queued[w] and not _is_invalid(code, d[w], k[w], r):
                    queued[w] = True
                    stack[top] = w
                    top += 1
    return out


@nb.njit(cache=True)
def budget_peel(indptr, indices, optr, oidx, colors, n_colors, side, colored, r, s, color):
    """Shrink a pair until it violates the (r, s) notion, or fail.

    Valid nodes (classic: d >= r; ``colored``: d >= r or k >= 2) are removed one at a time
    -- first those whose color is not ``color`` (with coloring X must be one color), then
    the one with the most outside in-neighbours -- until at most s - 1 valid nodes remain
    and each side keeps an invalid node. Returns ``(ok, sides)``. O(n (n + m)).
    """
    n = side.shape[0]
    out = side.copy()
    d = np.zeros(n, np.int64)
    cnt = np.zeros((n, n_colors), np.int64)
    k = np.zeros(n, np.int64)
    for v in range(n):
        if out[v] == 0:
            continue
        for j in range(indptr[v], indptr[v + 1]):
            u = indices[j]
            if out[u] != out[v]:
                d[v] += 1
                c = colors[u]
                if cnt[v, c] == 0:
                    k[v] += 1
                cnt[v, c] += 1
    for _ in range(n + 1):
        n_valid = 0
        inv1 = 0
        inv2 = 0
        size1 = 0
        size2 = 0
        pick = -1
        pick_key = -1
        for v in range(n):
            if out[v] == 0:
                continue
            if out[v] == 1:
                size1 += 1
            else:
                size2 += 1
            valid = d[v] >= r or (colored and k[v] >= 2)
            if not valid:
                if out[v] == 1:
                    inv1 += 1
                else:
                    inv2 += 1
                continue
            n_valid += 1
            key = d[v]
            if colored and colors[v] != color:
                key += 1 << 40
            if key > pick_key:
                pick_key = key
                pick = v
        if size1 == 0 or size2 == 0:
            return False, out
        if inv1 > 0 and inv2 > 0 and n_valid <= s - 1 and pick_key < (1 << 40):
            return True, out
        if pick < 0:
            return False, out
        v = pick
        sv = out[v]
        out[v] = 0
        cv = colors[v]
        for j in range(optr[v], optr[v + 1]):
            w = oidx[j]
            if out[w] == sv:
                d[w] += 1
                if cnt[w, cv] == 0:
                    k[w] += 1
                cnt[w, cv] += 1
    return False, out


@nb.njit(cache=True)
def tabu_partition(indptr, indices, optr, oidx, side, t, iters, seed, tenure):
    """Tabu search over two-sided partitions minimising sum_v max(0, d(v, own side) - t).

    ``side`` holds 1/2 for every node. A partition whose cost is small peels (at r = t+1)
    into two non-empty sets with max d <= t: a classic violating pair. Returns
    ``(best cost, best sides)``. O(iters * (n + m)).
    """
    np.random.seed(seed)
    n = side.shape[0]
    cur = side.copy()
    deg = np.zeros(n, np.int64)
    cin = np.zeros(n, np.int64)
    for v in range(n):
        deg[v] = indptr[v + 1] - indptr[v]
        c = 0
        for j in range(indptr[v], indptr[v + 1]):
            if cur[indices[j]] == cur[v]:
                c += 1
        cin[v] = c
    cost = 0
    size1 = 0
    for v in range(n):
        e = deg[v] - cin[v] - t
        if e > 0:
            cost += e
        if cur[v] == 1:
            size1 += 1
    best = cost
    bestside = cur.copy()
    tabu_until = np.zeros(n, np.int64)
    for it in range(iters):
        bd = 1 << 60
        bv = -1
        ties = 0
        for v in range(n):
            if (cur[v] == 1 and size1 <= 1) or (cur[v] == 2 and n - size1 <= 1):
                continue
            s = cur[v]
            e_old = deg[v] - cin[v] - t
            e_new = cin[v] - t  # after the flip, the old side is outside
            dl = (e_new if e_new > 0 else 0) - (e_old if e_old > 0 else 0)
            for j in range(optr[v], optr[v + 1]):
                w = oidx[j]
                ew = deg[w] - cin[w] - t
                if cur[w] == s:
                    dl += (ew + 1 if ew + 1 > 0 else 0) - (ew if ew > 0 else 0)
                else:
                    dl += (ew - 1 if ew - 1 > 0 else 0) - (ew if ew > 0 else 0)
            if tabu_until[v] > it and cost + dl >= best:
                continue
            if dl < bd:
                bd = dl
                bv = v
                ties = 1
            elif dl == bd:
                ties += 1
                if np.random.randint(ties) == 0:
                    bv = v
        if bv < 0:
            break
        v = bv
        s = cur[v]
        for j in range(optr[v], optr[v + 1]):
            w = oidx[j]
            if cur[w] == s:
                cin[w] -= 1
            else:
                cin[w] += 1
        cin[v] = deg[v] - cin[v]
        cur[v] = 3 - s
        size1 += -1 if s == 1 else 1
        cost += bd
        tabu_until[v] = it + tenure + np.random.randint(tenure + 1)
        if cost < best:
            best = cost
            bestside[:] = cur
            if best == 0:
                break
    return best, bestside


@nb.njit(cache=True)
def _relabel(optr, oidx, cin, cur, size, v, b):
    """Move node v to side b, updating its out-neighbours' side counts and the sizes."""
    a = cur[v]
    for j in range(optr[v], optr[v + 1]):
        w = oidx[j]
        cin[a, w] -= 1
        cin[b, w] += 1
    cur[v] = b
    size[a] -= 1
    size[b] += 1


@nb.njit(cache=True)
def _three_state(indptr, indices, cur, t):
    """State of the three-label searches: in-degrees, ``cin[side, v]`` (in-neighbours of v
    in side 1 / 2; row 0 unused), side sizes and the excess
    ``sum_{v in S1 ∪ S2} max(0, d(v, own side) - t)``."""
    n = cur.shape[0]
    deg = np.zeros(n, np.int64)
    cin = np.zeros((3, n), np.int64)
    size = np.zeros(3, np.int64)
    for v in range(n):
        deg[v] = indptr[v + 1] - indptr[v]
        size[cur[v]] += 1
        for j in range(indptr[v], indptr[v + 1]):
            cin[cur[indices[j]], v] += 1
    exc = 0
    for v in range(n):
        if cur[v] != 0:
            exc += max(0, deg[v] - cin[cur[v], v] - t)
    return deg, cin, size, exc


@nb.njit(cache=True)
def _move_delta(optr, oidx, cur, deg, cin, wt, t, v, a, b):
    """Change of the excess when v moves from side a to side b, weighted by ``wt`` and
    plain: v's own term, and +-1 for each out-neighbour w on side a (it loses an inside
    in-neighbour) or side b (it gains one) whose excess term changes."""
    dl = 0
    du = 0
    if a != 0:
        e = deg[v] - cin[a, v] - t
        if e > 0:
            dl -= wt[v] * e
            du -= e
    if b != 0:
        e = deg[v] - cin[b, v] - t
        if e > 0:
            dl += wt[v] * e
            du += e
    for j in range(optr[v], optr[v + 1]):
        w = oidx[j]
        zw = cur[w]
        if zw == 0:
            continue
        ew = deg[w] - cin[zw, w] - t
        if zw == a:
            if ew + 1 > 0:
                dl += wt[w]
                du += 1
        elif zw == b and ew > 0:
            dl -= wt[w]
            du -= 1
    return dl, du


@nb.njit(cache=True)
def tabu_three(indptr, indices, optr, oidx, side, t, iters, seed, tenure):
    """Weighted tabu search over (S1, S2, neither) labels for a classic violating pair.

    Minimises the excess ``sum_{v in S1 ∪ S2} w_v max(0, d(v, own side) - t)``, both sides
    kept non-empty; at a local minimum the weights of the nodes still in excess grow by one
    (breakout), which walks the search out of the many cost-1 minima. A state of excess 0
    is a classic pair breaking r = t + 1. Returns ``(best unweighted excess, labels)``.
    O(iters * (n + m)).
    """
    np.random.seed(seed)
    n = side.shape[0]
    cur = side.copy()
    deg, cin, size, cost = _three_state(indptr, indices, cur, t)
    wt = np.ones(n, np.int64)
    best = cost
    bestside = cur.copy()
    tabu_until = np.zeros(n, np.int64)
    for it in range(iters):
        bd = 1 << 60
        bdu = 0
        bv = -1
        bb = -1
        ties = 0
        for v in range(n):
            a = cur[v]
            if a != 0 and size[a] <= 1:
                continue
            for b in range(3):
                if b == a:
                    continue
                dl, du = _move_delta(optr, oidx, cur, deg, cin, wt, t, v, a, b)
                if tabu_until[v] > it and cost + du >= best:
                    continue
                if dl < bd:
                    bd = dl
                    bdu = du
                    bv = v
                    bb = b
                    ties = 1
                elif dl == bd:
                    ties += 1
                    if np.random.randint(ties) == 0:
                        bv = v
                        bb = b
                        bdu = du
        if bv < 0:
            break
        if bd >= 0:
            for v in range(n):
                if cur[v] != 0 and deg[v] - cin[cur[v], v] - t > 0:
                    wt[v] += 1
        v = bv
        _relabel(optr, oidx, cin, cur, size, v, bb)
        cost += bdu
        tabu_until[v] = it + tenure + np.random.randint(tenure + 1)
        if cost < best and size[1] > 0 and size[2] > 0:
            best = cost
            bestside[:] = cur
            if best == 0:
                break
    return best, bestside


@nb.njit(cache=True)
def anneal_three(indptr, indices, optr, oidx, side, t, iters, seed, temp, idle, min_side):
    """Simulated annealing over (S1, S2, neither) labels for a classic violating pair.

    Minimises ``sum_{v in S1 ∪ S2} max(0, d(v, own side) - t) + idle * |neither|`` with
    single-node relabellings, the temperature falling linearly from ``temp`` + 0.05 to 0.05.
    Unlike the tabu searches, one move costs O(deg) instead of a scan of all n nodes, so
    millions of moves fit in a second; on random 10-regular graphs (n = 200) it finds
    pairs breaking r = 5 that neither tabu search finds in a minute (about one run of
    10^7 moves in 12 there, with ``temp`` 0.6-0.8 and ``idle`` 0.02-0.05; a larger
    ``idle`` did worse). The small ``idle`` price keeps the sides from emptying, and no
    move shrinks a side below ``min_side`` nodes (otherwise a lone node, excess deg - t,
    is a deep trap when t is small; small sets are the peeling's job). Returns
    ``(best excess, labels)``, best ``1 << 60`` when no state had both sides non-empty;
    excess 0 is a pair breaking r = t + 1.
    O(iters * deg).
    """
    np.random.seed(seed)
    n = side.shape[0]
    cur = side.copy()
    deg, cin, size, exc = _three_state(indptr, indices, cur, t)
    ones = np.ones(n, np.int64)
    best = exc if size[1] > 0 and size[2] > 0 else 1 << 60
    bestside = cur.copy()
    for it in range(iters):
        T = temp * (1.0 - it / iters) + 0.05
        v = np.random.randint(n)
        a = cur[v]
        b = (a + 1 + np.random.randint(2)) % 3
        if a != 0 and size[a] <= max(1, min_side):
            continue
        _, du = _move_delta(optr, oidx, cur, deg, cin, ones, t, v, a, b)
        dl = du + idle * ((b == 0) - (a == 0))
        if dl > 0 and np.random.random() >= np.exp(-dl / T):
            continue
        _relabel(optr, oidx, cin, cur, size, v, b)
        exc += du
        if exc < best and size[1] > 0 and size[2] > 0:
            best = exc
            bestside[:] = cur
            if best == 0:
                break
    return best, bestside
