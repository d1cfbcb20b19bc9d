"""The result of one consensus run (python-control ``TimeResponseData`` style)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from rescon.errors import GraphInputError

__all__ = ["SimulationResult"]

_NO_TRAJECTORIES = (
    "the run kept no trajectories: simulate again with keep_trajectories=True "
    "(CLI: --save or --plot)"
)


def _num(v: Any) -> Any:
    if isinstance(v, np.ndarray):
        return [_num(x) for x in v.tolist()]
    if isinstance(v, list):
        return [_num(x) for x in v]
    if isinstance(v, float | np.floating):
        f = float(v)
        return f if np.isfinite(f) else None
    if isinstance(v, np.integer):
        return int(v)
    return v


#: The verdict fields of a run: ``rescon simulate --json`` always prints them (issue #3),
#: and :func:`~rescon.consensus.run_trials` has a column for each.
VERDICT_KEYS = (
    "agreement",
    "agreement_step",
    "final_spread",
    "safety_held",
    "normal_min",
    "normal_max",
)


def check_csv_labels(labels, *, remedy: str = "relabel the node or use to_pandas()") -> None:
    """Refuse node labels that would make the CSV's header ambiguous: one printing as
    ``step`` (the step column) or two printing alike (the int 1 and the string "1");
    ``remedy`` ends the message (the CLI has no to_pandas())."""
    from rescon._labels import printed_twice

    lab = printed_twice(["step", *labels])
    if lab is not None:
        name = str(lab)
        what = "the step column" if name == "step" else "another node's column"
        raise GraphInputError(
            f"CSV export: node {lab!r} would share its column name {name!r} with {what}; {remedy}"
        )


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """Trajectories and verdicts of one run of W-MSR or RCP-C.

    Attributes
    ----------
    trajectories : ndarray or None
        Shape ``(T+1, n)`` (scalar states) or ``(T+1, n, d)`` (vector states), where ``T`` is
        :attr:`steps_run`; row ``t`` holds the states after ``t`` rounds (row 0 = initial).
        Columns follow :attr:`labels`. For a **malicious** adversary the column holds the
        value it sent in that round (as sent: possibly huge, ``inf`` or ``NaN``); for a
        **Byzantine** one it is ``NaN`` (it sent several values). ``None`` when the run was
        made with ``keep_trajectories=False``.
    labels : tuple
        Node labels, column order.
    colors : tuple
        Color label of each node.
    normal_mask : bool ndarray (n,)
    adversaries : tuple
        Labels of the adversaries.
    spread : ndarray (T+1,)
        ``max_c (max_i x_i,c - min_i x_i,c)`` over normal nodes ``i`` per step.
    agreement : bool
        ``final_spread <= tol``.
    agreement_step : int or None
        First step from which the spread stays ``<= tol`` up to the end of the run.
    final_spread : float
    safety_held : bool
        ``m[0] <= x_i(t) <= M[0]`` for every normal ``i`` and step ``t`` (per coordinate).
    first_violation : dict or None
        ``{"step": t, "node": label}`` of the first safety violation.
    normal_min, normal_max : float or ndarray (d,)
        Min / max over normal nodes at the final step.
    initial_min, initial_max : float or ndarray (d,)
        ``m[0]`` and ``M[0]``.
    steps, steps_run : int
        Rounds requested and rounds run (fewer with ``early_stop``; then the trajectories
        are truncated after the first step whose spread is ``<= tol``).

    Every array attribute is read-only (``.copy()`` for a writable one), so a result cannot
    be changed behind the verdicts computed from it.
    """

    trajectories: np.ndarray | None
    labels: tuple
    colors: tuple
    normal_mask: np.ndarray
    adversaries: tuple
    spread: np.ndarray
    agreement: bool
    agreement_step: int | None
    final_spread: float
    safety_held: bool
    first_violation: dict | None
    normal_min: Any
    normal_max: Any
    initial_min: Any
    initial_max: Any
    steps: int
    steps_run: int
    algorithm: str
    F: int
    model: str
    byzantine: bool
    attack: str
    tol: float
    dim: int = 1
    notes: tuple[str, ...] = field(default=())

    def __post_init__(self):
        for name, value in vars(self).items():
            if isinstance(value, np.ndarray):
                # a view, so an array handed in by the caller keeps its own flags
                ro = value.view()
                ro.setflags(write=False)
                object.__setattr__(self, name, ro)

    def _trajectories(self) -> np.ndarray:
        if self.trajectories is None:
            raise GraphInputError(_NO_TRAJECTORIES)
        return self.trajectories

    # ------------------------------------------------------------------ exports
    def to_dict(self, *, trajectories: bool = False) -> dict[str, Any]:
        """JSON-ready summary (``rescon simulate --json``); non-finite floats become null."""
        out: dict[str, Any] = {
            "agreement": bool(self.agreement),
            "agreement_step": self.agreement_step,
            "final_spread": _num(self.final_spread),
            "safety_held": bool(self.safety_held),
            "first_violation": self.first_violation,
            "normal_min": _num(self.normal_min),
            "normal_max": _num(self.normal_max),
            "initial_min": _num(self.initial_min),
            "initial_max": _num(self.initial_max),
            "algorithm": self.algorithm,
            "F": self.F,
            "model": self.model,
            "byzantine": self.byzantine,
            "attack": self.attack,
            "adversaries": list(self.adversaries),
            "steps": self.steps,
            "steps_run": self.steps_run,
            "tol": self.tol,
            "n": len(self.labels),
            "dim": self.dim,
            "notes": list(self.notes),
        }
        if trajectories and self.trajectories is not None:
            out["trajectories"] = _num(self.trajectories)
        return out

    def to_pandas(self):
        """Trajectories as a DataFrame: index ``step``, one column per node label.

        Vector states give a column MultiIndex ``(label, coordinate)``.
        """
        from rescon.errors import require

        self._trajectories()
        pd = require("pandas", "data")
        steps = np.arange(self.trajectories.shape[0])
        if self.trajectories.ndim == 2:
            # copy: the DataFrame is the caller's to edit, the result's array is read-only
            df = pd.DataFrame(self.trajectories, columns=list(self.labels), copy=True)
        else:
            T, n, d = self.trajectories.shape
            cols = pd.MultiIndex.from_tuples(
                [(lab, c) for lab in self.labels for c in range(d)], names=["node", "coordinate"]
            )
            df = pd.DataFrame(self.trajectories.reshape(T, n * d), columns=cols, copy=True)
        df.index = pd.Index(steps, name="step")
        return df

    def to_csv(self, path, *, sep: str | None = None) -> None:
        """Write the trajectories as CSV, atomically: a header ``step,<label>,...``, then one
        row per step (step 0 = the initial values); an empty field is NaN (a Byzantine
        adversary's column). Scalar states only.

        ``sep`` defaults to a tab for a ``.tsv`` path (what its name promises to a reader
        such as ``pandas.read_table``) and to a comma otherwise.
        """
        from pathlib import Path

        from rescon.io import atomic_write

        if sep is None:
            sep = "\t" if Path(path).suffix.lower() == ".tsv" else ","
        if sep not in (",", ";", "\t"):
            raise GraphInputError(f"sep must be ',', ';' or a tab, got {sep!r}")

        traj = self._trajectories()
        if traj.ndim != 2:
            raise GraphInputError("CSV export handles scalar states only; use to_pandas()")
        check_csv_labels(self.labels)
        lines = [sep.join(["step", *(_csv_field(str(lab), sep) for lab in self.labels)])]
        for t in range(traj.shape[0]):
            row = [str(t)] + ["" if np.isnan(v) else repr(float(v)) for v in traj[t]]
            lines.append(sep.join(row))
        atomic_write(path, ("\n".join(lines) + "\n").encode("utf-8"))

    def plot(self, ax=None, **kwargs):
        """Plot the trajectories (see :func:`rescon.plotting.trajectories.plot_trajectories`)."""
        from rescon.plotting.trajectories import plot_trajectories

        self._trajectories()
        return plot_trajectories(self, ax=ax, **kwargs)

    def __repr__(self) -> str:
        return (
            f"SimulationResult(algorithm={self.algorithm!r}, F={self.F}, model={self.model!r}, "
            f"n={len(self.labels)}, adversaries={len(self.adversaries)}, "
            f"steps_run={self.steps_run}, agreement={self.agreement}, "
            f"final_spread={self.final_spread:.3g}, safety_held={self.safety_held})"
        )


def _csv_field(text: str, sep: str = ",") -> str:
    if any(ch in text for ch in (sep, '"', "\n", "\r")):
        return '"' + text.replace('"', '""') + '"'
    return text
