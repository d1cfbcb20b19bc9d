"""Attack parameters that cannot mean what they say are refused at parse time with one
line naming them; deliberate non-finite attacks stay allowed."""

from __future__ import annotations

import warnings

import networkx as nx
import numpy as np
import pytest

import rescon
from rescon.consensus.attacks import parse_attack
from rescon.errors import GraphInputError


def test_extremes_with_low_above_high_is_refused_naming_both():
    """extremes:high=-5,low=5 (mode both) is an error naming low and high."""
    with pytest.raises(
        GraphInputError, match=r"extremes attack: needs low <= high, got low=5, high=-5"
    ):
        parse_attack("extremes:high=-5,low=5")


def test_extremes_one_sided_modes_and_nan_are_still_accepted():
    """mode high / low sends one value only, so the other is not compared; a NaN extreme
    is a non-finite attack and is not refused."""
    assert parse_attack("extremes:high=-5,low=5,mode=high").high == -5.0
    assert parse_attack("extremes:high=-5,low=5,mode=low").low == 5.0
    assert np.isnan(parse_attack("extremes:high=nan").high)
    assert parse_attack("extremes:high=5,low=5").low == 5.0


@pytest.mark.parametrize("rate", ["1e400", "-1e400", "inf", "nan"])
def test_ramp_with_a_non_finite_rate_is_refused(rate):
    """ramp:rate=1e400 parses to inf; it is refused like random:low=-inf, naming `rate`."""
    with pytest.raises(GraphInputError, match=r"ramp attack: `rate` must be finite"):
        parse_attack(f"ramp:rate={rate}")


def test_a_ramp_past_the_float_range_runs_without_numpy_warnings():
    """A finite rate that overflows over the rounds saturates at inf with no RuntimeWarning,
    and the normal nodes stay finite; an infinite start is still a deliberate attack."""
    for spec in ("ramp:rate=1e308", "ramp:start=inf,rate=-1e308"):
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            res = rescon.simulate(
                nx.complete_graph(6), F=1, adversaries=[0], attack=spec, steps=5, seed=1
            )
        assert np.isfinite(res.normal_min) and np.isfinite(res.normal_max)


def test_constant_non_finite_values_stay_allowed():
    """constant:value=inf and nan remain valid attacks (the engine ignores non-finite
    values that survive filtering)."""
    assert parse_attack("constant:value=inf").value == float("inf")
    assert np.isnan(parse_attack("constant:value=nan").value)
