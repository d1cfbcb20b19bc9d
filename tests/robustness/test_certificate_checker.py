"""The independent certificate checker (``pair_violates`` / ``verify_certificate``) must
reject pairs that do NOT violate, not only accept the engines' genuine pairs.

Every engine pair is a real violation, so a checker that says "violates" too often is never
caught by re-checking engine output; but ``verify_certificate`` is a user-facing door
("anyone can re-check a 'no' by hand", SPEC §2) and the backends rely on it to refuse bad
solver pairs. Here it meets arbitrary pairs and is compared with the 3^n brute force's
plain reading of the table of SPEC §2.
"""

from __future__ import annotations

import networkx as nx
from brute3n import NOTIONS, BruteGraph, brute_violates, params_of
from graph_strategies import colored_graphs
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rescon.robustness.api import verify_certificate
from rescon.robustness.notions import pair_violates

SETTINGS = dict(deadline=None, suppress_health_check=[HealthCheck.too_slow])


@settings(max_examples=400, **SETTINGS)
@given(data=st.data())
def test_pair_violates_equals_the_brute_force_reading_on_arbitrary_pairs(data):
    G = data.draw(colored_graphs(min_nodes=2, max_nodes=7))
    n = G.number_of_nodes()
    side = data.draw(st.lists(st.integers(0, 2), min_size=n, max_size=n))
    side[0], side[-1] = 1, 2  # both sets non-empty
    S1 = [v for v in G if side[v] == 1]
    S2 = [v for v in G if side[v] == 2]
    bg = BruteGraph(G)
    in_nbrs = {v: sorted(bg.nodes[u] for u in bg.in_nbrs[bg.index[v]]) for v in G}
    color = {v: G.nodes[v]["color"] for v in G}
    for notion in NOTIONS:
        for r in range(1, n + 1):
            for s in range(1, n + 2):
                want = brute_violates(bg, bg.mask(S1), bg.mask(S2), notion, r, s)
                assert pair_violates(in_nbrs, color, S1, S2, notion, r, s) == want, (notion, r, s)
                assert verify_certificate(G, (S1, S2), notion, *params_of(notion, r, s)) == want


def _path4():
    G = nx.path_graph(4)  # 0 - 1 - 2 - 3
    nx.set_node_attributes(G, {0: "a", 1: "b", 2: "a", 3: "b"}, "color")
    return G


def test_a_pair_with_a_fully_valid_second_set_is_no_certificate():
    """({0, 1}, {2}) at classic (1, s): node 2 sees 1 outside, so S2 is entirely valid
    and the pair is fine for every s (the S2 side of "all of S1 or all of S2")."""
    G = _path4()
    for notion in ("classic_rs", "colored_rs"):
        for s in (1, 2, 3, 5):
            assert not verify_certificate(G, ([0, 1], [2]), notion, r=1, s=s)


def test_a_pair_with_a_two_colored_valid_set_is_no_colored_certificate():
    """({0, 1}, {2, 3}) at (1, 3): the valid nodes 1 and 2 have colors b and a, so with
    coloring the pair is fine (X has two colors); classic (1, 3) it violates (|X| = 2)."""
    G = _path4()
    assert verify_certificate(G, ([0, 1], [2, 3]), "classic_rs", r=1, s=3)
    assert not verify_certificate(G, ([0, 1], [2, 3]), "colored_rs", r=1, s=3)
