"""English inflection for word families: a verb's five forms and a noun's plural.

Regular morphology plus the irregular verbs of `data/thesaurus.yaml`, so "sag" gives sagged and
sagging, "fall" gives fell and fallen, "box" gives boxes.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

_VOWELS = "aeiou"


def plural(noun: str) -> str:
    if noun.endswith(("s", "sh", "ch", "x", "z")):
        return noun + "es"
    if noun.endswith("y") and noun[-2] not in _VOWELS:
        return noun[:-1] + "ies"
    if noun.endswith("fe"):
        return noun[:-2] + "ves"
    return noun + "s"


def _double_final(verb: str) -> bool:
    """Short consonant-vowel-consonant verbs double the last letter: sag → sagged, sagging."""
    return (len(verb) >= 3 and verb[-1] not in _VOWELS + "wxy" and verb[-2] in _VOWELS
            and verb[-3] not in _VOWELS and len(verb) <= 4)


class Morphology:
    def __init__(self, irregular: Mapping[str, tuple[str, str, str, str]]) -> None:
        self.irregular = dict(irregular)

    def inflect(self, verb: str) -> tuple[str, str, str, str, str]:
        """(base, 3rd person, past, participle, -ing) of a verb."""
        if verb in self.irregular:
            return (verb, *self.irregular[verb])
        if verb.endswith("e") and not verb.endswith("ee"):
            return verb, verb + "s", verb + "d", verb + "d", verb[:-1] + "ing"
        if verb.endswith("y") and verb[-2] not in _VOWELS:
            return verb, verb[:-1] + "ies", verb[:-1] + "ied", verb[:-1] + "ied", verb + "ing"
        third = verb + "es" if verb.endswith(("s", "sh", "ch", "x", "z")) else verb + "s"
        if _double_final(verb):
            return verb, third, verb + verb[-1] + "ed", verb + verb[-1] + "ed", verb + verb[-1] + "ing"
        return verb, third, verb + "ed", verb + "ed", verb + "ing"

    def forms(self, verbs: Iterable[str], nouns: Iterable[str], words: Iterable[str], *,
              finite: bool = False) -> set[str]:
        """Every form of the verbs (first word inflected), singular and plural nouns, and the words.
        With `finite`, one-word verbs keep only their past and -ing forms ("a sink" is not "sinking")."""
        out: set[str] = set(words)
        for verb in verbs:
            head, _, rest = verb.partition(" ")
            inflected: tuple[str, ...] = self.inflect(head)
            if finite and not rest:
                inflected = inflected[2:]
            out |= {f"{form} {rest}".strip() for form in inflected}
        for noun in nouns:
            out |= {noun, plural(noun)}
        return out
