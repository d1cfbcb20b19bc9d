"""New node or color labels that cannot be confused with existing ones.

Graph files store labels as text (GraphML ids, colors read from a CSV), so a new int label
``0`` next to an existing string ``"0"`` would print alike and merge, or be refused, when
the result is written. New labels therefore avoid the printed form of every existing
label, and follow the existing labels' type when all of them are strings.
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Iterator


def fresh_labels(existing: Iterable[Hashable]) -> Iterator[Hashable]:
    """Yield an endless run of new labels: ints 0, 1, 2, ... (or their strings when every
    existing label is a string), skipping any whose printed form is already taken.

    Labels yielded earlier count as taken too. Each step is O(1) amortised.
    """
    existing = list(existing)
    as_text = bool(existing) and all(isinstance(x, str) for x in existing)
    taken = {str(x) for x in existing}
    ints = [x for x in existing if isinstance(x, int) and not isinstance(x, bool)]
    # continue after the largest int label, as a grown graph's new nodes are read
    nxt = max(ints) + 1 if ints else 0
    if as_text:
        digits = [int(x) for x in existing if isinstance(x, str) and x.isascii() and x.isdigit()]
        nxt = max(digits) + 1 if digits else 0
    while True:
        while str(nxt) in taken:
            nxt += 1
        taken.add(str(nxt))
        yield str(nxt) if as_text else nxt
        nxt += 1


def printed_twice(labels: Iterable[Hashable]) -> Hashable | None:
    """The first label that prints like an earlier one (the string "1" after the int 1),
    or ``None``: such labels cannot be told apart wherever they are written as text (JSON
    keys, CSV columns, a printed set)."""
    seen: set[str] = set()
    for lab in labels:
        s = str(lab)
        if s in seen:
            return lab
        seen.add(s)
    return None


def unstable_text(text: str) -> bool:
    """True when ``text`` would not come back as itself from a reader that splits lines
    and strips cells (edge lists, CSV colors), or would not stand out in a printed list:
    it is empty, has outer whitespace or holds a line break."""
    return not text or text != text.strip() or text.splitlines() != [text]
