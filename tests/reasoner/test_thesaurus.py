"""The thesaurus: inflection, canonical rewrites that keep their tense, and compounds left alone."""

from __future__ import annotations

import pytest

from services.reasoner.rules.morphology import Morphology, plural
from services.reasoner.rules.thesaurus import canonical, pairs
from services.reasoner.rules.vocabulary import load_thesaurus, vocabulary

THESAURUS = load_thesaurus()
VERBS, NOUNS, PHRASES, PROTECTED = THESAURUS.verbs, THESAURUS.nouns, THESAURUS.phrases, THESAURUS.protected
PAIRS = pairs(THESAURUS)
inflect = Morphology(THESAURUS.irregular).inflect


@pytest.mark.parametrize(("verb", "forms"), [
    ("swoon", ("swoon", "swoons", "swooned", "swooned", "swooning")),
    ("sag", ("sag", "sags", "sagged", "sagged", "sagging")),
    ("topple", ("topple", "topples", "toppled", "toppled", "toppling")),
    ("bury", ("bury", "buries", "buried", "buried", "burying")),
    ("fall", ("fall", "falls", "fell", "fallen", "falling")),
    ("sink", ("sink", "sinks", "sank", "sunk", "sinking")),
])
def test_inflect(verb: str, forms: tuple[str, ...]) -> None:
    assert inflect(verb) == forms


def test_plural() -> None:
    assert [plural(n) for n in ("katana", "cutlass", "knife", "daypack", "melee")] == \
        ["katanas", "cutlasses", "knives", "daypacks", "melees"]


@pytest.mark.parametrize(("text", "expected"), [
    ("a commuter swooned on the escalator", "a commuter fainted on the escalator"),
    ("a man swooning by the lift", "a man fainting by the lift"),
    ("she lost her footing on the stairs", "she slipped on the stairs"),
    ("a lab technician having a fit", "a lab technician having a seizure"),
    ("two men trading blows", "two men scuffling"),
    ("a man brandishing a katana", "a man brandishing a sword"),
    ("two katanas on a rack", "two swords on a rack"),
    ("boxes dumped in the fire escape corridor", "boxes dumped in the fire exit"),
    ("bin bags against the fire exit door", "bin bags against the fire exit"),
    ("a man unconcious in the corrider", "a man unconscious in the corridor"),
])
def test_variants_become_canonical_in_the_same_form(text: str, expected: str) -> None:
    assert canonical(text) == expected


@pytest.mark.parametrize("text", [
    "towels in the tumble dryer", "a child fell asleep on the sofa", "blackout blinds in the nursery",
    "she laughed in a fit of giggles", "a swimming pool", "a jar of jam", "a bar counter", "a sink full of dishes",
])
def test_compounds_and_homographs_are_left_alone(text: str) -> None:
    assert canonical(text) == text


def _recognised(text: str) -> bool:
    v = vocabulary()
    return any(v.pattern(name).search(f" {text} ") for name in v.families)


def test_every_family_lands_on_words_the_lexicon_reasons_about() -> None:
    """A canonical word the detectors do not know would silently turn a synonym into nothing."""
    dead = [c for c in VERBS if not any(_recognised(f"{form} {c.partition(' ')[2]}".strip())
                                         for form in inflect(c.partition(" ")[0])[2:])]
    dead += [c for c in (*NOUNS, *PHRASES) if not _recognised(c)]  # TYPOS fix spelling only: not checked
    assert dead == []


def test_protected_compounds_map_to_themselves_and_nothing_maps_to_a_variant() -> None:
    assert all(PAIRS[p] == p for p in PROTECTED)
    variants = {v for family in (*VERBS.values(), *NOUNS.values(), *PHRASES.values()) for v in family}
    assert not variants & set(VERBS) - set(PROTECTED)
