"""The one target syntax (issue 5): parsing, errors, and checking with the engine."""

from __future__ import annotations

import networkx as nx
import pytest

from rescon.design import parse_target
from rescon.errors import GraphInputError
from rescon.robustness.notions import Notion


@pytest.mark.parametrize(
    ("text", "notion", "r", "s"),
    [
        ("F_total=3", Notion.COLORED_RS, 4, 4),
        ("rs=3,2", Notion.COLORED_RS, 3, 2),
        ("r=5", Notion.COLORED_R, 5, 1),
        ("F_local=2", Notion.COLORED_R, 5, 1),
        ("f_local = 0", Notion.COLORED_R, 1, 1),
        ("mono", Notion.MONO, 1, 1),
        (" RS = 4 , 4 ", Notion.COLORED_RS, 4, 4),
    ],
)
def test_parse_colored_forms(text, notion, r, s):
    """Each colored form maps to its notion and (r, s); F_total=F means (F+1, F+1) and
    F_local=F means (2F+1)-robustness (Theorem 1b)."""
    assert parse_target(text).params == (notion, r, s)


def test_parse_classic_forms():
    """classic=True turns every form into the classic twin; mono has none."""
    assert parse_target("F_total=2", classic=True).params == (Notion.CLASSIC_RS, 3, 3)
    assert parse_target("r=2", classic=True).params == (Notion.CLASSIC_R, 2, 1)
    assert parse_target("F_local=1", classic=True).params == (Notion.CLASSIC_R, 3, 1)
    with pytest.raises(GraphInputError, match="classic"):
        parse_target("mono", classic=True)


def test_max_target_is_objective():
    """max:F_total parses but has no yes/no parameters."""
    t = parse_target("max:F_total")
    assert t.maximize
    with pytest.raises(GraphInputError, match="objective"):
        _ = t.params


@pytest.mark.parametrize(
    "bad", ["F_total=-1", "F_local=-1", "F_local=", "rs=0,2", "r=0", "rs=3", "foo", "max:r", ""]
)
def test_bad_syntax_lists_forms(bad):
    """A malformed target is a GraphInputError; unknown forms list the valid ones."""
    with pytest.raises(GraphInputError) as exc:
        parse_target(bad)
    assert "F_total" in str(exc.value) or "must be" in str(exc.value)


def test_is_met_with_certificate():
    """is_met answers with the engine: K5 with 5 colors is mono-chromatic robust (Theorem 4
    sharp), with 4 colors it is not and a violating pair comes back."""
    g = nx.complete_graph(5)
    nx.set_node_attributes(g, {v: v for v in g}, "color")
    assert parse_target("mono").is_met(g) == (True, None)
    nx.set_node_attributes(g, {v: min(v, 3) for v in g}, "color")
    holds, cert = parse_target("mono").is_met(g)
    assert holds is False and cert is not None and cert.S1 and cert.S2


def test_F_local_target_designs_a_coloring_with_that_F_local():
    """design_coloring with F_local=F returns a coloring whose colored F_local (exact
    engine) is at least F, reports the r and F_local it reaches, and reports the target as
    r=2F+1 with its F."""
    from rescon.design import design_coloring
    from rescon.robustness.api import f_local, max_r

    g = nx.circulant_graph(10, [1, 2, 3])
    res = design_coloring(g, 3, "F_local=1")
    assert res.feasible is True
    colored = g.copy()
    nx.set_node_attributes(colored, res.coloring, "color")
    assert f_local(colored, colored=True).value >= 1
    # the result says what r and F_local the coloring reaches (not only F_total)
    assert res.figures["colored.r"] == max_r(colored, colored=True).value
    assert res.figures["colored.F_local"] == f_local(colored, colored=True).value
    assert parse_target("F_local=1").to_dict() == {
        "target": "r=3",
        "kind": "r",
        "classic": False,
        "r": 3,
        "s": None,
        "F": 1,
    }
