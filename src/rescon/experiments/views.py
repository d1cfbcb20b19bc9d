"""Sweep results as pandas DataFrames, and the standard aggregated views.

* :func:`load_results` — one row per task of a results database (read-only).
* :func:`filter_results` — ``key=value`` filters as on the command line.
* :func:`aggregate` — mean, standard error and count of a column per ``x`` (and ``by``).
* the paper's standard views: :func:`tolerance_vs_density` (tolerance F versus density with
  1 versus k colors), :func:`agreement_vs_F` (agreement rate versus F, W-MSR versus RCP-C),
  :func:`design_gain` (robustness gained by designed colorings over random ones).

Rates: ``<column>_rate`` (e.g. ``agreement_rate``, ``safety_held_rate``) names the mean of a
yes/no column; ``agreement_rate`` is the share of runs that reached agreement.

Unbounded figures (SPEC §2: a colored figure can hold for every F) are stored as NULL with
``<figure>_unbounded`` set. :func:`load_results` replaces them by default
(``unbounded="cap"``) with ``largest_class`` for the colored F figures (an attacker of one
color can never exceed it, so the network then tolerates every one-color attack) and by
``nodes`` for the other figures, so that averages stay meaningful; ``unbounded="nan"`` keeps
them missing.

Examples
--------
>>> from rescon.experiments.views import load_results, tolerance_vs_density
>>> df = load_results("examples/diversity.sqlite")              # doctest: +SKIP
>>> tolerance_vs_density(df, x="k")                             # doctest: +SKIP
"""

from __future__ import annotations

import json
import numbers
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from rescon.errors import GraphInputError, refuse_deep_nesting, require
from rescon.experiments.db import DatabaseError
from rescon.robustness.results import FIGURES

__all__ = [
    "agreement_vs_F",
    "aggregate",
    "available_columns",
    "design_gain",
    "filter_results",
    "load_results",
    "tolerance_vs_density",
]

#: most bins a numeric x may be cut into (more only draws noise, and costs memory)
MAX_BINS = 1000

_BOOL = ("coloring_proven", "mono", "figures_proven", "agreement", "safety_held")
_FIGS = FIGURES
#: the robustness figures' columns
FIGURE_COLUMNS = _FIGS
_COLORED_F = ("colored_F_total", "colored_F_local")
#: columns fixed by the colored graph, not by F, attack or algorithm: :func:`aggregate`
#: counts each colored graph once per point for them, not once per task
COLORED_GRAPH_COLUMNS = frozenset(
    {
        "graph_seed",
        "coloring_seed",
        "nodes",
        "edges",
        "measured_avg_degree",
        "measured_density",
        "n_colors",
        "largest_class",
        "coloring_proven",
        "mono",
        "figures_proven",
        "t_graph",
        "t_coloring",
        "t_robustness",
        *_FIGS,
        *(f"{f}_{part}" for f in _FIGS for part in ("unbounded", "lower", "upper")),
    }
)


def _params(db: Any, task: Any, text: Any) -> dict:
    """The family parameters of one task (a JSON object written by the sweep); a database
    edited by hand gets a one-line error naming it and the task."""
    where = f"{db}: task {task}, column params"
    try:
        with refuse_deep_nesting(where):
            params = json.loads(text)
    except GraphInputError:
        raise
    except (TypeError, ValueError) as exc:
        raise GraphInputError(f"{where} is not JSON ({exc})") from None
    if not isinstance(params, dict):
        raise GraphInputError(f"{where} is not a JSON object")
    return params


def load_results(db: str | Path, *, errors: bool = False, unbounded: str = "cap"):
    """All rows of a sweep database as a :class:`pandas.DataFrame`.

    Parameters
    ----------
    db : path
        A rescon results database (refused, untouched, if it is anything else).
    errors : bool
        Include the rows of tasks that failed (``error`` not null); default only successes.
    unbounded : {"cap", "nan"}
        How unbounded figures appear (module docstring).

    Returns
    -------
    pandas.DataFrame
        The columns of :data:`rescon.experiments.db.COLUMNS`, the family parameters expanded
        into their own columns (``avg_degree``, ``k``, ...; ``param_<name>`` if the name is
        taken), yes/no columns as pandas booleans.
    """
    pd = require("pandas", "data")

    from rescon.experiments.db import COLUMN_NAMES, connect_readonly

    if unbounded not in ("cap", "nan"):
        raise GraphInputError(f"unbounded must be 'cap' or 'nan', got {unbounded!r}")
    con = connect_readonly(db)
    try:
        df = pd.read_sql_query("SELECT * FROM tasks ORDER BY rowid", con)
    finally:
        con.close()
    # a tasks table of another layout (meta edited, or written by some other tool) was a
    # KeyError traceback further down
    missing = [c for c in COLUMN_NAMES if c not in df.columns]
    if missing:
        raise DatabaseError(
            f"{db}: table tasks has no column {missing[0]!r}"
            + (f" (and {len(missing) - 1} more)" if len(missing) > 1 else "")
            + "; not a results database written by this rescon"
        )
    if not errors:
        df = df[df["error"].isna()].reset_index(drop=True)
    params = [_params(db, k, p) for k, p in zip(df["task_key"], df["params"], strict=True)]
    names: list[str] = sorted({k for p in params for k in p})
    for name in names:
        col = name if name not in df.columns else f"param_{name}"
        df[col] = _typed([p.get(name) for p in params])
    for col in _BOOL + tuple(f"{f}_unbounded" for f in _FIGS):
        df[col] = _converted(db, df, col, "boolean")
    for f in _FIGS:
        for part in ("lower", "upper"):
            df[f"{f}_{part}"] = _converted(db, df, f"{f}_{part}", "Float64")
        df[f] = _converted(db, df, f, "Float64")
        if unbounded == "cap":
            cap = df["largest_class"] if f in _COLORED_F else df["nodes"]
            mask = df[f"{f}_unbounded"].fillna(False).astype(bool)
            df.loc[mask, f] = cap[mask].astype("Float64")
    return df


def _converted(db: Any, df, col: str, dtype: str):
    """``df[col]`` as ``dtype``; a value of another type (a database edited by hand: text
    in a figure, 7 in a yes/no column) is a one-line error naming the task and the column,
    not a pandas traceback."""
    try:
        return df[col].astype(dtype)
    except (TypeError, ValueError):
        pass
    kind = "yes/no (0 or 1)" if dtype == "boolean" else "a number"
    for key, value in zip(df["task_key"], df[col], strict=True):
        if not _fits(value, dtype):
            raise DatabaseError(f"{db}: task {key}, column {col} holds {value!r}, not {kind}")
    raise DatabaseError(f"{db}: column {col} holds values that are not {kind}")


def _fits(value: Any, dtype: str) -> bool:
    if value is None or (isinstance(value, float) and value != value):
        return True  # NULL
    if isinstance(value, str | bytes):
        return False
    return value in (0, 1) if dtype == "boolean" else isinstance(value, numbers.Real)


def _typed(values: list):
    """A family parameter's column in a nullable dtype, so that rows of families without
    it (None) do not turn True/False or numbers into untyped objects."""
    pd = require("pandas", "data")

    present = [v for v in values if v is not None]
    if present and all(isinstance(v, bool) for v in present):
        return pd.array(values, dtype="boolean")
    if present and all(isinstance(v, int) and not isinstance(v, bool) for v in present):
        return pd.array(values, dtype="Int64")
    if present and all(isinstance(v, int | float) and not isinstance(v, bool) for v in present):
        return pd.array([None if v is None else float(v) for v in values], dtype="Float64")
    return values


def available_columns(df) -> list[str]:
    """Column names usable as ``x``/``by``/filters, plus the ``<yes/no column>_rate`` names."""
    rates = [f"{c}_rate" for c in df.columns if _is_bool(df[c])]
    return [*df.columns, *rates]


def _is_bool(series) -> bool:
    pd = require("pandas", "data")

    return pd.api.types.is_bool_dtype(series.dtype)


def _unknown(name: str, df, what: str) -> GraphInputError:
    return GraphInputError(
        f"unknown {what} column {name!r}; available: {', '.join(available_columns(df))}"
    )


def filter_results(df, filters: Mapping[str, Any] | Iterable[str] | None):
    """Keep the rows matching every filter.

    ``filters`` is a mapping ``column -> value`` (or a list of values: any of them), or
    strings ``"column=value"`` as given to ``rescon plot --filter`` (the same column twice
    means either value). Values are compared in the column's type.
    """
    pd = require("pandas", "data")

    if not filters:
        return df
    wanted: dict[str, list] = {}
    if isinstance(filters, str):
        filters = [filters]  # one "key=value", not its characters
    if isinstance(filters, Mapping):
        for k, v in filters.items():
            wanted.setdefault(k, []).extend(v if isinstance(v, list | tuple | set) else [v])
    else:
        for item in filters:
            key, eq, value = str(item).partition("=")
            key = key.strip()
            if not eq or not key:
                raise GraphInputError(f"--filter {item!r}: expected key=value")
            wanted.setdefault(key, []).append(value.strip())
    mask = pd.Series(True, index=df.index)
    for key, values in wanted.items():
        if key not in df.columns:
            raise _unknown(key, df, "filter")
        col = df[key]
        typed = [_as_type(col, key, v) for v in values]
        mask &= col.isin(typed).fillna(False).astype(bool)
    return df[mask]


def _as_type(col, key: str, value: Any) -> Any:
    pd = require("pandas", "data")

    if not isinstance(value, str):
        return value
    if _is_bool(col):
        low = value.lower()
        if low in ("1", "true", "yes"):
            return True
        if low in ("0", "false", "no"):
            return False
        raise GraphInputError(f"--filter {key}={value}: expected true or false")
    if pd.api.types.is_numeric_dtype(col.dtype):
        try:
            num = float(value)
        except ValueError:
            raise GraphInputError(f"--filter {key}={value}: {key} is numeric") from None
        return int(num) if pd.api.types.is_integer_dtype(col.dtype) and num.is_integer() else num
    return value


def aggregate(df, x: str, y: str, by: str | None = None, *, bins: int | None = None):
    """Mean, standard error and count of ``y`` per value of ``x`` (and of ``by``).

    Parameters
    ----------
    df : pandas.DataFrame
        From :func:`load_results` (possibly filtered).
    x, by : str
        Grouping columns. ``x`` with more than 30 distinct numeric values (a measured
        quantity) is cut into ``bins`` equal-width bins (default 10) and reported at the bin
        centres; ``bins`` given cuts any numeric x. A text or yes/no x is never cut
        (``result.attrs["binned"]`` says whether x was).
    y : str
        A numeric or yes/no column, or ``<yes/no column>_rate`` (the mean of that column).

    Returns
    -------
    pandas.DataFrame
        Columns ``[by,] x, y, y + "_sem", "count"``, sorted by ``by`` then ``x``. For a
        ``y`` of :data:`COLORED_GRAPH_COLUMNS` (a robustness figure, a size...), each colored
        graph counts once per point, however many tasks (F, attack, algorithm) it had.
        Rows without a ``y`` (e.g. a figure not proven within a time limit: NULL, with its
        bounds in ``<figure>_lower`` / ``_upper``) or without an ``x`` or ``by`` (a parameter
        of another family) are left out; ``result.attrs["left_out"]`` says how many
        for each reason, counted as ``result.attrs["counts"]`` says (``"rows"`` or
        ``"colored graphs"``).

    Raises
    ------
    GraphInputError
        Unknown column (the message lists the available ones), non-numeric ``y``, or no rows.
    """
    pd = require("pandas", "data")

    named = [c for c in (x, y, by) if c is not None]
    if len(set(named)) < len(named):
        raise GraphInputError(f"x, y and by must be different columns, got {named}")
    for name, what in ((x, "x"), (by, "by")):
        if name is not None and name not in df.columns:
            raise _unknown(name, df, what)
    source = y
    if y not in df.columns:
        if y.endswith("_rate") and y[:-5] in df.columns and _is_bool(df[y[:-5]]):
            source = y[:-5]
        else:
            raise _unknown(y, df, "y")
    values = df[source]
    if _is_bool(values):
        values = values.astype("Float64")
    if not pd.api.types.is_numeric_dtype(values.dtype):
        raise GraphInputError(f"y column {y!r} is not numeric (it holds {values.dtype})")
    if df.empty:
        raise GraphInputError("no rows to aggregate (check the filters and the error column)")
    if bins is not None and (
        isinstance(bins, bool)
        or not isinstance(bins, numbers.Integral)
        or not 1 <= bins <= MAX_BINS
    ):
        raise GraphInputError(f"`bins` must be an integer in 1..{MAX_BINS}, got {bins!r}")
    per_graph = source in COLORED_GRAPH_COLUMNS and "coloring_key" in df.columns
    if per_graph:
        keep = ~df.duplicated(subset=["coloring_key", *(c for c in (x, by) if c is not None)])
        df, values = df[keep], values[keep]
    # rows without y, x or by first, so that binning sees only values
    left_out = {}
    for name in (y, x, by):
        if name is not None:
            col = values if name == y else df[name]
            missing = col.isna().to_numpy(dtype=bool)
            left_out[name] = int(missing.sum())
            df, values = df[~missing], values[~missing]
    if df.empty:
        # a per-graph column counts each colored graph once (the rows repeat it per
        # attack and algorithm): say graphs, or the count reads as too few rows
        unit = "colored graphs" if per_graph else "rows"
        why = ", ".join(f"{n} {unit} without {c}" for c, n in left_out.items() if n)
        if source in _FIGS:
            why += f"; a figure not proven is NULL, its bounds are in {y}_lower / {y}_upper"
        raise GraphInputError(f"no row has both {y!r} and {x!r} to aggregate ({why})")
    work = pd.DataFrame({"_y": values.astype(float).to_numpy()})
    xs = df[x]
    binned = (
        pd.api.types.is_numeric_dtype(xs.dtype)
        and not _is_bool(xs)
        and (bins is not None or xs.nunique() > 30)
    )
    if binned:
        import numpy as np

        # bins by their index, reported at the true centres of equal-width bins over
        # [min, max]: pandas pads its edges by 0.1%, which put the labels at 2.3325 for 2.3333
        fx = xs.astype(float)
        k = bins or 10
        codes = pd.cut(fx, bins=k, labels=False)
        lo, hi = float(fx.min()), float(fx.max())
        if hi > lo:
            edges = np.linspace(lo, hi, k + 1)
            centres = (edges[:-1] + edges[1:]) / 2
        else:  # one value: every row falls in the middle bin, which is centred on it
            centres = np.full(k, lo)
        xs = pd.Series(centres[codes.to_numpy(dtype=int)], index=fx.index)
    work["_x"] = xs.to_numpy()
    keys = ["_x"]
    if by is not None:
        work["_by"] = df[by].to_numpy()
        keys = ["_by", "_x"]
    grouped = work.groupby(keys, observed=True)["_y"]
    out = grouped.agg(["mean", "sem", "count"]).reset_index()
    out = out.rename(columns={"_x": x, "_by": by, "mean": y, "sem": f"{y}_sem"})
    out[f"{y}_sem"] = out[f"{y}_sem"].fillna(0.0)
    out = out.sort_values([c for c in (by, x) if c is not None]).reset_index(drop=True)
    out.attrs["left_out"] = {c: n for c, n in left_out.items() if n}
    out.attrs["counts"] = "colored graphs" if per_graph else "rows"
    out.attrs["binned"] = bool(binned)
    return out


def _per_coloring(df):
    """One row per colored graph (figures do not depend on F, attack or algorithm)."""
    return df.drop_duplicates(subset=["coloring_key"])


def tolerance_vs_density(
    df,
    *,
    x: str | None = None,
    figure: str = "colored_F_total",
    by: str = "colors",
    bins: int | None = None,
):
    """Tolerance F versus density, one line per number of colors.

    ``x`` defaults to the nominal ``avg_degree`` parameter when the sweep has one, else to
    the measured average degree.

    With 1 color the colored figure is the classic one (SPEC §2), so the 1-color line is the
    classic W-MSR tolerance and the k-color lines show what diversity adds on the same
    graphs. Each colored graph counts once.
    """
    if x is None:
        x = "avg_degree" if "avg_degree" in df.columns else "measured_avg_degree"
    # aggregate counts a figure once per colored graph and point (a one-color graph is
    # one network, whatever the strategy)
    return aggregate(df, x, figure, by, bins=bins)


def agreement_vs_F(df, *, by: str = "algorithm", x: str = "F"):
    """Share of runs reaching agreement versus F, one line per algorithm (W-MSR, RCP-C)."""
    return aggregate(df, x, "agreement_rate", by)


def design_gain(
    df,
    *,
    figure: str = "colored_F_total",
    baseline: str = "random",
    against: str = "designed",
    x: str = "colors",
    by: str | None = None,
):
    """Robustness gained by ``against`` colorings over ``baseline`` ones on the same graphs.

    Pairs the two strategies on the same graph and number of colors; ``gain`` is the
    difference of ``figure``. One-color rows are left out (every strategy gives the same
    one-color network there). Returns :func:`aggregate` of ``gain`` per ``x`` (and ``by``).
    """
    pd = require("pandas", "data")

    for name in (figure, x, *([by] if by else [])):
        if name not in df.columns:
            raise _unknown(name, df, "design_gain")
    per = _per_coloring(df)
    per = per[per["colors"] > 1]
    keep = ["graph_key", "colors", *(c for c in (x, by) if c and c not in ("colors",))]
    keep = list(dict.fromkeys(keep))
    a = per[per["strategy"] == against][[*keep, figure]]
    b = per[per["strategy"] == baseline][["graph_key", "colors", figure]]
    both = a.merge(b, on=["graph_key", "colors"], suffixes=("", "_baseline"))
    if both.empty:
        raise GraphInputError(
            f"no graph was colored both {against!r} and {baseline!r}; "
            f"strategies present: {sorted(per['strategy'].unique())}"
        )
    both["gain"] = pd.to_numeric(both[figure], errors="coerce") - pd.to_numeric(
        both[f"{figure}_baseline"], errors="coerce"
    )
    return aggregate(both, x, "gain", by)


def summarize_errors(df) -> Sequence[dict[str, Any]]:
    """The failed tasks of :func:`load_results` ``(errors=True)`` as plain dicts."""
    bad = df[df["error"].notna()]
    cols = [
        "task_key",
        "family",
        "n",
        "params",
        "seed",
        "colors",
        "strategy",
        "F",
        "attack",
        "algorithm",
        "error",
    ]
    return bad[cols].to_dict("records")
