"""Colored network drawings used by ``rescon reproduce`` (rescon.plotting.graphs)."""

from __future__ import annotations

import subprocess
import sys

import networkx as nx
import pytest

from rescon.plotting.graphs import draw_network, new_figure, palette


def _square():
    g = nx.cycle_graph([1, 2, 3, 4])
    nx.set_node_attributes(g, {1: "C1", 2: "C2", 3: "C1", 4: "C3"}, "color")
    return g


def test_nodes_filled_by_color_with_legend_and_labels():
    """Each node is filled with its color's palette entry; the legend names every color with
    its class size; every label is drawn."""
    ax = draw_network(_square(), title="sq")
    fills = ax.collections[-1].get_facecolors()
    from matplotlib.colors import to_rgba

    p = palette()
    assert [tuple(f) for f in fills] == [to_rgba(p[i]) for i in (0, 1, 0, 2)]
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert legend == ["C1 (2)", "C2 (1)", "C3 (1)"]
    assert sorted(t.get_text() for t in ax.texts) == ["1", "2", "3", "4"]
    assert ax.get_title() == "sq"


def test_highlighted_edges_and_adversaries():
    """Highlighted edges are drawn as their own collection and named in the legend;
    adversaries get a thick ring and a legend entry."""
    fig, ax = new_figure()
    draw_network(_square(), ax, highlight_edges=[(1, 3), (2, 4)], adversaries=[2])
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert legend[0] == "added edges (2)" and legend[-1] == "adversary"
    segs = ax.collections[1].get_segments()
    assert len(segs) == 2
    widths = ax.collections[-1].get_linewidths()
    assert list(widths) == [1.0, 3.0, 1.0, 1.0]


def test_certificate_sides_drawn_as_squares_and_diamonds():
    """A certificate puts S1's nodes in a square-marker collection and S2's in a diamond
    one, each with its fills, and names both in the legend with their sizes; the other
    nodes stay circles."""
    from matplotlib.colors import to_rgba

    from rescon.robustness.results import Certificate

    ax = draw_network(_square(), certificate=Certificate.from_labels([1, 2], [4]))
    circles, squares, diamonds = ax.collections[-3:]
    p = palette()
    assert [tuple(f) for f in circles.get_facecolors()] == [to_rgba(p[0])]  # node 3
    assert [tuple(f) for f in squares.get_facecolors()] == [to_rgba(p[0]), to_rgba(p[1])]
    assert [tuple(f) for f in diamonds.get_facecolors()] == [to_rgba(p[2])]
    assert [len(c.get_offsets()) for c in (circles, squares, diamonds)] == [1, 2, 1]
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert legend[-2:] == ["S1 of the violating pair (2)", "S2 of the violating pair (1)"]


def test_certificate_in_its_json_form_is_drawn_like_the_object():
    """{"S1": [...], "S2": [...]} (what --json prints and verify_certificate takes) marks
    the same nodes as the Certificate."""
    from rescon.robustness.results import Certificate

    a = draw_network(_square(), certificate={"S1": [1, 2], "S2": [4]})
    b = draw_network(_square(), certificate=Certificate.from_labels([1, 2], [4]))

    def marks(ax):
        return [[tuple(o) for o in c.get_offsets()] for c in ax.collections[-3:]]

    assert marks(a) == marks(b) and [len(m) for m in marks(a)] == [1, 2, 1]


@pytest.mark.parametrize(
    "cert,must",
    [
        (([1, 9], [2]), "S1 names 9, not a node"),
        (([1], [1, 2]), "disjoint; both hold 1"),
        (([1],), "a pair"),
        (5, "a pair"),
        (([1], 2), "a pair"),
        ("ab", "a pair"),
        (([1], []), "S2 is empty"),
        (([[1]], [2]), r"S1 names \[1\], not a node"),
        ({"S1": [1]}, "a pair"),
    ],
)
def test_bad_certificate_is_an_input_error(cert, must):
    """A pair naming an unknown node, overlapping sets or a non-pair: a one-line error."""
    with pytest.raises(ValueError, match=must):
        draw_network(_square(), certificate=cert)


def test_directed_edges_are_arrows_and_reciprocal_ones_bend_apart():
    """A directed network gets one arrow per edge, pointing u -> v (v hears u), and the
    two edges of a reciprocal pair bend (they used to be one undirected-looking line)."""
    from matplotlib.patches import FancyArrowPatch

    G = nx.DiGraph([(0, 1), (1, 2), (2, 0), (0, 2)])
    ax = draw_network(G)
    arrows = [p for p in ax.patches if isinstance(p, FancyArrowPatch)]
    assert len(arrows) == 4
    bends = sorted(a.get_connectionstyle().rad for a in arrows)
    assert bends == [0.0, 0.0, 0.18, 0.18]
    ends = {(a._posA_posB[0], a._posA_posB[1]) for a in arrows}
    from rescon.network import as_network
    from rescon.plotting.graphs import circular_positions

    pos = circular_positions(as_network(G))
    assert (pos[0], pos[1]) in ends and (pos[1], pos[0]) not in ends


def test_missing_position_is_an_input_error():
    """A `pos` without some node is a one-line error naming the node."""
    with pytest.raises(ValueError, match="node 4"):
        draw_network(_square(), pos={1: (0, 0), 2: (1, 0), 3: (1, 1)})


@pytest.mark.parametrize(
    ("kwargs", "must"),
    [
        ({"adversaries": [7]}, "`adversaries` names 7, not a node"),
        ({"highlight_edges": [(1, 9)]}, "`highlight_edges` names 9, not a node"),
        ({"highlight_edges": [(1,)]}, "not a pair"),
        ({"pos": {1: (0, 0), 2: (1, float("nan")), 3: (1, 1), 4: (0, 1)}}, "`pos` of node 2"),
        ({"pos": {1: (0, 0), 2: "ab", 3: (1, 1), 4: (0, 1)}}, "`pos` of node 2"),
        ({"node_size": -1}, "`node_size` must be a finite number > 0"),
    ],
)
def test_drawing_arguments_naming_no_node_or_no_place_are_input_errors(kwargs, must):
    """An adversary or highlighted edge end that is no node was drawn as nothing (or was a
    KeyError), a NaN or text position or a negative node size drew nodes nowhere with
    matplotlib warnings: each is a one-line error naming the argument."""
    from rescon.errors import GraphInputError

    with pytest.raises(GraphInputError, match=must):
        draw_network(_square(), **kwargs)


def test_drawing_takes_iterators_and_3d_positions():
    """Edges and adversaries may come as iterators (read once), positions as (x, y, z)."""
    pos = {1: (0, 0, 5), 2: (1, 0, 5), 3: (1, 1, 5), 4: (0, 1, 5)}
    fig, ax = new_figure()
    draw_network(_square(), ax, highlight_edges=iter([(1, 3)]), adversaries=iter([2]), pos=pos)
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert legend[0] == "added edges (1)" and legend[-1] == "adversary"
    assert ax.texts[1].get_fontweight() == "bold"  # node 2, the adversary
    fig.savefig(__import__("io").BytesIO(), format="png")


def test_drawing_does_not_touch_pyplot():
    """draw_network works on an Agg canvas without importing matplotlib.pyplot (so an
    interactive session's backend is never switched)."""
    code = (
        "import sys, networkx as nx; from rescon.plotting.graphs import draw_network; "
        "ax = draw_network(nx.path_graph(3)); ax.figure.savefig(sys.argv[1]); "
        "print('matplotlib.pyplot' in sys.modules)"
    )
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        out = subprocess.run(
            [sys.executable, "-c", code, f"{d}/x.png"], capture_output=True, text=True, check=True
        )
    assert out.stdout.strip() == "False"


def test_fills_follow_sorted_color_labels():
    """Fills depend on the sorted color labels, not on node order, so C2 looks the same in
    every drawing (Fig. 3(b) meets C3 before C2 in its node order)."""
    from matplotlib.colors import to_rgba

    g = nx.path_graph([1, 2, 3])
    nx.set_node_attributes(g, {1: "C3", 2: "C1", 3: "C2"}, "color")
    ax = draw_network(g)
    p = palette()
    assert [tuple(f) for f in ax.collections[-1].get_facecolors()] == [
        to_rgba(p[2]),
        to_rgba(p[0]),
        to_rgba(p[1]),
    ]
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["C1 (1)", "C2 (1)", "C3 (1)"]


def test_trajectories_use_the_fills_of_the_network_drawing():
    """A Fig. 6-style pair (network + trajectories) shares one key: a color has the same
    fill in both, whatever the node order."""
    import rescon

    g = nx.complete_graph(4)
    nx.set_node_attributes(g, {0: "b", 1: "a", 2: "a", 3: "b"}, "color")
    traj = rescon.simulate(g, F=0, steps=5, seed=1).plot()
    drawn = {ln.get_label(): ln.get_color() for ln in traj.get_lines() if ln.get_label()[0] != "_"}
    legend = draw_network(g).get_legend()
    net_fills = {
        t.get_text().split(" ")[0]: h.get_markerfacecolor()
        for t, h in zip(legend.get_texts(), legend.legend_handles, strict=True)
    }
    assert drawn == {f"color {c}": net_fills[c] for c in ("a", "b")}
    assert list(drawn) == ["color a", "color b"]


def test_trajectory_coordinate_is_checked_and_named():
    """plot(coordinate=k) names the coordinate in the title of a vector run and refuses
    one the states do not have."""
    import rescon
    from rescon.errors import GraphInputError

    res = rescon.simulate(nx.complete_graph(4), F=0, steps=5, seed=1, dim=2)
    assert res.plot(coordinate=1).get_title().endswith("coordinate 1")
    with pytest.raises(GraphInputError, match=r"`coordinate` must be in 0..1"):
        res.plot(coordinate=5)


def test_large_drawings_use_the_graph_positions_and_smaller_unlabelled_nodes():
    """A random geometric graph is drawn at its own positions; past 40 nodes labels are
    left out and nodes shrink."""
    g = nx.random_geometric_graph(60, 0.2, seed=1)
    ax = draw_network(g)
    xy = ax.collections[-1].get_offsets()
    assert tuple(xy[0]) == pytest.approx(tuple(g.nodes[0]["pos"]))
    assert not ax.texts and ax.collections[-1].get_sizes()[0] < 420


def test_trajectory_legend_lists_colors_in_label_order_then_adversaries():
    """The legend reads the colors in label order and the adversaries last, whatever the
    node order."""
    import rescon

    g = nx.complete_graph(6)
    nx.set_node_attributes(g, {0: "a", 1: "c", 2: "b", 3: "b", 4: "c", 5: "a"}, "color")
    ax = rescon.simulate(g, F=1, adversaries=[0], steps=5, seed=1).plot()
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    assert texts == ["color a", "color b", "color c", "adversary"]


def test_labels_with_dollar_signs_are_drawn_as_written(tmp_path):
    """Node, color and column values come from files: matplotlib took "$x^$" for math and
    failed at the save with a parse traceback (and drew "$b$" as an italic b). Drawings,
    trajectories and sweep plots show them as written."""
    import pandas as pd

    import rescon
    from rescon.plotting import save_figure
    from rescon.plotting.sweeps import plot_table

    g = nx.relabel_nodes(nx.complete_graph(3), {0: "$x^$", 1: "$b$", 2: "c"})
    nx.set_node_attributes(g, {"$x^$": "$y^$", "$b$": "q", "c": "q"}, "color")
    ax = draw_network(g, title="plain")
    texts = [t.get_text() for t in ax.texts] + [t.get_text() for t in ax.get_legend().get_texts()]
    assert "$x^$" in texts and "$b$" in texts and "$y^$ (1)" in texts
    save_figure(ax.figure, tmp_path / "net.png")
    ax = rescon.simulate(g, F=0, steps=3, seed=1).plot()
    assert "color $y^$" in [t.get_text() for t in ax.get_legend().get_texts()]
    save_figure(ax.figure, tmp_path / "traj.png")
    table = pd.DataFrame(
        {"x": ["$a^$", "b"], "y": [1.0, 2.0], "y_sem": [0.1, 0.1], "g": ["$c^$", "$c^$"]}
    )
    ax = plot_table(table, "x", "y", "g")
    save_figure(ax.figure, tmp_path / "sweep.png")
    assert all((tmp_path / f).stat().st_size > 0 for f in ("net.png", "traj.png", "sweep.png"))


def test_many_colors_get_distinct_fills_and_a_legend_in_columns():
    """Ten fills were cycled, so colors 1 and 11 looked alike, and a 36-entry legend ran
    off the figure: every color now has its own fill, the same in the network drawing and
    the trajectories, and long legends stand beside the axes in columns."""
    import rescon

    assert len(set(palette(60))) == 60 and palette(60)[:10] == palette()
    g = nx.random_regular_graph(4, 40, seed=1)
    nx.set_node_attributes(g, {v: f"c{v % 36}" for v in g}, "color")
    ax = draw_network(g)
    legend = ax.get_legend()
    fills = {h.get_markerfacecolor() for h in legend.legend_handles}
    assert len(fills) == 36 and _beside_and_within(ax)
    traj = rescon.simulate(g, F=0, steps=3, seed=1).plot()
    lines = {ln.get_label(): ln.get_color() for ln in traj.get_lines() if ln.get_label()[0] != "_"}
    assert len(set(lines.values())) == 36 and _beside_and_within(traj)


def _beside_and_within(ax) -> bool:
    """The legend stands right of the axes and no taller than the figure."""
    ax.figure.canvas.draw()
    box, frame = ax.get_legend().get_window_extent(), ax.get_window_extent()
    return box.x0 >= frame.x1 - 1 and box.height <= ax.figure.bbox.height
