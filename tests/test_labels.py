"""Tests of rescon._labels: new labels never print like existing ones."""

from __future__ import annotations

import itertools

from hypothesis import given
from hypothesis import strategies as st

from rescon._labels import fresh_labels


def test_follows_string_labels_and_skips_taken_ones():
    """All-string labels get string labels after the largest number among them."""
    assert list(itertools.islice(fresh_labels(["0", "1", "x"]), 3)) == ["2", "3", "4"]
    assert list(itertools.islice(fresh_labels([]), 2)) == [0, 1]
    assert list(itertools.islice(fresh_labels([0, 1, "3"]), 3)) == [2, 4, 5]


@given(st.lists(st.one_of(st.integers(-5, 30), st.text(max_size=3)), max_size=15))
def test_never_prints_like_an_existing_or_earlier_label(existing):
    """No new label prints like an existing one or like another new one."""
    new = list(itertools.islice(fresh_labels(existing), 10))
    printed = [str(x) for x in new]
    assert len(set(printed)) == 10
    assert not set(printed) & {str(x) for x in existing}
