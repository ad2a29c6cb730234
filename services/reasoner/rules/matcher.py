"""The one small matcher: whether a family occurs in a caption, and where two occur together.

The families themselves are data (`vocabulary`); this is all the code that reads them: one family
found anywhere, one followed by another within a few words (in the order a caption states them),
either order, and a posture or state that belongs to a person word.
"""

from __future__ import annotations

import re


def found(pattern: re.Pattern[str], text: str) -> bool:
    return pattern.search(text) is not None


def follows(first: re.Pattern[str], second: re.Pattern[str], text: str, within: int) -> bool:
    """A match of `first` followed by one of `second` with at most `within` words between."""
    seconds = list(second.finditer(text))
    for a in first.finditer(text):
        for b in seconds:
            if b.start() >= a.end() and len(text[a.end():b.start()].split()) <= within:
                return True
    return False


def near(a: re.Pattern[str], b: re.Pattern[str], text: str, within: int) -> bool:
    return follows(a, b, text, within) or follows(b, a, text, within)


def belongs_to(person: re.Pattern[str], state: re.Pattern[str], text: str, *, before: int = 10,
               after: int = 1) -> bool:
    """A state term that belongs to a person: a person word shortly before it ("a man ... lying"),
    or right after it ("an unconscious man"). "children's sandbox" is a place, not a person."""
    people = [m for m in person.finditer(text) if not text.startswith("'s", m.end())]
    for d in state.finditer(text):
        for p in people:
            if p.end() <= d.start() and len(text[p.end() : d.start()].split()) <= before:
                return True
            if d.end() <= p.start() and len(text[d.end() : p.start()].split()) <= after:
                return True
    return False
