"""The aggregated views on hand-made result frames (no sweep needed): counts, means,
standard errors, signs, filters and binning."""

from __future__ import annotations

import pandas as pd
import pytest

from rescon.experiments import views


def _frame():
    # two colored graphs (g1, g2), each with tasks at F = 1, 2 and both algorithms
    rows = []
    for ck, fig in (("g1", 2.0), ("g2", 4.0)):
        for F in (1, 2):
            for alg, agree in (("wmsr", F == 1), ("rcpc", True)):
                rows.append(
                    {
                        "coloring_key": ck,
                        "graph_key": ck,
                        "F": F,
                        "algorithm": alg,
                        "colors": 3,
                        "strategy": "random",
                        "colored_F_total": fig,
                        "agreement": agree,
                    }
                )
    df = pd.DataFrame(rows)
    df["colored_F_total"] = df["colored_F_total"].astype("Float64")
    df["agreement"] = df["agreement"].astype("boolean")
    return df


def test_figure_per_point_counts_each_colored_graph_once_at_every_point():
    """A figure aggregated per F (and per algorithm) counts each colored graph once at
    every point, not once overall: no point loses its graphs."""
    t = views.aggregate(_frame(), "F", "colored_F_total", "algorithm")
    assert len(t) == 4
    assert (t["count"] == 2).all()
    assert (t["colored_F_total"] == 3.0).all()
    assert t.attrs["counts"] == "colored graphs"


def test_rate_counts_every_run():
    """agreement_rate counts runs (tasks), not colored graphs."""
    t = views.aggregate(_frame(), "F", "agreement_rate", "algorithm").set_index(["algorithm", "F"])
    assert t.loc[("wmsr", 1), "agreement_rate"] == 1.0
    assert t.loc[("wmsr", 2), "agreement_rate"] == 0.0
    assert (t["count"] == 2).all()


def test_sem_is_the_standard_error():
    """The _sem column is the standard error of the mean (0 only for one value)."""
    df = _frame()
    t = views.aggregate(df, "algorithm", "colored_F_total")
    # per algorithm: the two graphs' figures 2 and 4 (each graph once) -> sem = 1
    assert (t["count"] == 2).all()
    assert t["colored_F_total_sem"].tolist() == pytest.approx([1.0, 1.0])


def test_design_gain_counts_each_graph_once():
    """design_gain pairs one designed and one random coloring per graph: each graph once,
    however many tasks (F, algorithm) each colored graph had."""
    base = _frame()
    des = base.copy()
    des["strategy"] = "designed"
    des["coloring_key"] = des["coloring_key"] + "-d"
    des["colored_F_total"] = des["colored_F_total"] + 1
    t = views.design_gain(pd.concat([base, des], ignore_index=True))
    assert t["count"].tolist() == [2]
    assert t["gain"].tolist() == [1.0]


def test_design_gain_keeps_the_sign_of_a_loss():
    """A designed coloring worse than the random one shows a negative gain."""
    base = _frame()
    des = base.copy()
    des["strategy"] = "designed"
    des["coloring_key"] = des["coloring_key"] + "-d"
    des["colored_F_total"] = des["colored_F_total"] - 1
    t = views.design_gain(pd.concat([base, des], ignore_index=True))
    assert t["gain"].tolist() == [-1.0]


def test_filters_on_several_keys_keep_only_rows_matching_all():
    """Filters on different columns are ANDed."""
    f = views.filter_results(_frame(), ["F=1", "algorithm=wmsr"])
    assert len(f) == 2
    assert set(f["F"]) == {1} and set(f["algorithm"]) == {"wmsr"}
    assert len(views.filter_results(_frame(), {"agreement": "false"})) == 2


def test_few_distinct_x_values_are_kept_not_binned():
    """An x with at most 30 distinct values (F = 0..5, a grid axis) is reported at those
    values, not cut into bins reported at bin centres."""
    df = pd.DataFrame(
        {
            "F": [0, 1, 2, 3, 4, 5] * 2,
            "agreement": pd.array([True, False] * 6, dtype="boolean"),
        }
    )
    t = views.aggregate(df, "F", "agreement_rate")
    assert t["F"].tolist() == [0, 1, 2, 3, 4, 5]
    assert (t["count"] == 2).all()


def test_binned_attr_says_whether_x_was_cut():
    """attrs["binned"] is True for a numeric x cut by bins, False for a text x, which bins
    cannot cut (so a caller can say that bins had no effect)."""
    df = _frame()
    assert views.aggregate(df, "F", "agreement_rate", bins=2).attrs["binned"] is True
    assert views.aggregate(df, "algorithm", "agreement_rate", bins=2).attrs["binned"] is False
    assert views.aggregate(df, "F", "agreement_rate").attrs["binned"] is False


def test_bins_are_reported_at_their_true_centres():
    """Equal-width bins over [min, max] are reported at their centres: x = 0..7 in 3 bins
    at 7/6, 3.5 and 35/6 (pandas pads its first edge by 0.1%, which put the first label
    at 1.1632 instead of 1.1667). One value only: reported at that value."""
    df = pd.DataFrame({"k": [float(v) for v in range(8)], "y": [1.0] * 8})
    t = views.aggregate(df, "k", "y", bins=3)
    assert t["k"].tolist() == pytest.approx([7 / 6, 3.5, 35 / 6], rel=1e-12)
    assert t["count"].tolist() == [3, 2, 3]
    one = views.aggregate(pd.DataFrame({"k": [2.5] * 4, "y": [1.0] * 4}), "k", "y", bins=3)
    assert one["k"].tolist() == [2.5] and one["count"].tolist() == [4]


def test_no_value_at_all_counts_colored_graphs_for_a_per_graph_column():
    """Eight task rows of two colored graphs, none with a proven figure: the error says
    2 colored graphs (each counted once, as everywhere for that column), not "2 rows"
    of a table that has 8."""
    df = _frame()
    df["colored_F_total"] = pd.array([pd.NA] * len(df), dtype="Float64")
    with pytest.raises(Exception, match=r"2 colored graphs without colored_F_total"):
        views.aggregate(df, "colors", "colored_F_total")
    with pytest.raises(Exception, match=r"8 rows without agreement"):
        df["agreement"] = pd.array([pd.NA] * len(df), dtype="boolean")
        views.aggregate(df, "colors", "agreement")
