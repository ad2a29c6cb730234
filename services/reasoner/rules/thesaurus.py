"""Canonical wording: rarer words rewritten to the ones the lexicon reasons about.

The detectors carry the contextual logic (a blade in a kitchen, a person on a bed); they should not
each have to know every synonym. `data/thesaurus.yaml` maps whole word families onto one canonical
word — "swooned" → "fainted", "a katana" → "a sword", "tussling" → "scuffling" — and `canonical`
rewrites a caption with them *before* the detectors run, keeping the inflection, so
"swoons/swooned/swooning" become "faints/fainted/fainting". Compounds that contain a variant but
mean something else ("tumble dryer", "fell asleep") are protected and left as they are.
"""

from __future__ import annotations

import re
from functools import cache

from services.reasoner.rules.morphology import Morphology, plural
from services.reasoner.rules.vocabulary import Thesaurus, load_thesaurus


def pairs(thesaurus: Thesaurus) -> dict[str, str]:
    """variant → canonical, for every form of every variant (the first word of a verb inflected)."""
    morph = Morphology(thesaurus.irregular)
    out: dict[str, str] = {}
    for canonical_verb, variants in thesaurus.verbs.items():
        head, _, rest = canonical_verb.partition(" ")
        targets = morph.inflect(head)
        for variant in variants:
            vhead, _, vrest = variant.partition(" ")
            for form, target in zip(morph.inflect(vhead), targets, strict=True):
                out.setdefault(f"{form} {vrest}".strip(), f"{target} {rest}".strip())
    for canonical_noun, variants in thesaurus.nouns.items():
        for variant in variants:
            out.setdefault(variant, canonical_noun)
            out.setdefault(plural(variant), plural(canonical_noun))
    for table in (thesaurus.phrases, thesaurus.typos):
        for canonical_phrase, variants in table.items():
            for variant in variants:
                out.setdefault(variant, canonical_phrase)
    kept = {source: target for source, target in out.items() if source != target}
    return kept | {phrase: phrase for phrase in thesaurus.protected}


@cache
def _compiled() -> tuple[dict[str, str], re.Pattern[str]]:
    table = pairs(load_thesaurus())
    return table, re.compile(r"\b(?:" + "|".join(re.escape(s) for s in sorted(table, key=len, reverse=True)) + r")\b")


def canonical(text: str) -> str:
    """`text` (lower case) with every known variant replaced by its family's canonical word."""
    table, pattern = _compiled()
    return pattern.sub(lambda m: table[m[0]], text)
