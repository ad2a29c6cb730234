"""The vocabulary as data: word families in `data/*.yaml` (and the place words of `shared/data/places.yaml`),
validated on load, compiled once.

Every family is one entry of `Family` (pydantic, no unknown keys): regular-expression `terms`
matched as whole words, one `regex`, or plain `verbs` / `nouns` / `words` whose every inflection
`morphology` spells out. `{{name}}` inside an entry stands for another family. Loading fails, with
the file and family named, on an unknown key, an unknown family referred to, a reference cycle or a
pattern that does not compile. Code reads a family with `take(name)` at import time; once the rules
package is imported, `check_all_taken()` fails on any family that neither code nor another family reads.
"""

from __future__ import annotations

import re
from functools import cache
from pathlib import Path
from typing import Annotated, TypeVar

import yaml
from pydantic import BaseModel, ConfigDict, Field, RootModel, StringConstraints, ValidationError, model_validator

from services.reasoner.rules.morphology import Morphology
from shared.places import PLACES_FILE

DATA = Path(__file__).with_name("data")
FAMILY_FILES = ("lexicon.yaml", "situations.yaml", "captioner.yaml", "safety_net.yaml")
# The place words are shared with the edge's location-type warning (`shared.places`): one file, read here too.
SHARED_FAMILY_FILES = (PLACES_FILE,)
THESAURUS_FILE = "thesaurus.yaml"

FamilyName = Annotated[str, StringConstraints(pattern=r"^[a-z][a-z0-9_]*$")]
_REF = re.compile(r"\{\{([a-z][a-z0-9_]*)\}\}")


class VocabularyError(ValueError):
    """The data files are inconsistent; the message names the file and the family."""


class Family(BaseModel):
    """One word family: exactly one of `terms`, `regex`, or `verbs`/`nouns`/`words`."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    note: str = ""
    terms: list[Annotated[str, Field(min_length=1)]] | None = None
    regex: Annotated[str, Field(min_length=1)] | None = None
    verbs: list[Annotated[str, Field(min_length=1)]] = []
    nouns: list[Annotated[str, Field(min_length=1)]] = []
    words: list[Annotated[str, Field(min_length=1)]] = []
    finite: bool = False  # verbs: keep only the past and -ing forms of one-word verbs

    @model_validator(mode="after")
    def _one_kind(self) -> Family:
        kinds = [self.terms is not None, self.regex is not None, bool(self.verbs or self.nouns or self.words)]
        if sum(kinds) != 1:
            raise ValueError("a family has exactly one of: terms, regex, or verbs/nouns/words")
        if self.terms == []:
            raise ValueError("terms is empty")
        if self.finite and not self.verbs:
            raise ValueError("finite applies to verbs only")
        return self

    def references(self) -> set[str]:
        texts = [*(self.terms or ()), self.regex or ""]
        return {m for text in texts for m in _REF.findall(text)}


class FamilyFile(RootModel[dict[FamilyName, Family]]):
    pass


class Thesaurus(BaseModel):
    """`thesaurus.yaml`: canonical word → its rarer variants, and the irregular verbs."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    irregular: dict[str, tuple[str, str, str, str]]
    verbs: dict[str, list[str]]
    nouns: dict[str, list[str]]
    phrases: dict[str, list[str]]
    typos: dict[str, list[str]]
    protected: list[str]


def _read(path: Path) -> object:
    try:
        return yaml.load(path.read_text(encoding="utf-8"), Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
    except (OSError, yaml.YAMLError) as exc:
        raise VocabularyError(f"{path}: cannot read it as YAML ({exc})") from None


M = TypeVar("M", bound=BaseModel)


def _validate(model: type[M], path: Path) -> M:
    try:
        return model.model_validate(_read(path))
    except ValidationError as exc:
        problems = "; ".join(f"{'.'.join(str(x) for x in e['loc'])}: {e['msg']}" for e in exc.errors()[:5])
        raise VocabularyError(f"{path}: {problems}") from None


class Vocabulary:
    """The families of every data file, compiled; `take` hands them to the code and records it."""

    def __init__(self, families: dict[str, tuple[Path, Family]], morphology: Morphology) -> None:
        self.families = families
        self.morphology = morphology
        self._compiled: dict[str, re.Pattern[str]] = {}
        self.taken: set[str] = set()
        for name, (path, fam) in families.items():
            for ref in sorted(fam.references() - families.keys()):
                raise VocabularyError(f"{path}: family {name!r} refers to unknown family {ref!r}")
        for name in families:
            self.pattern(name)

    def alternatives(self, name: str, stack: tuple[str, ...] = ()) -> list[str]:
        """A terms family's alternatives, `{{family}}` items spliced or substituted."""
        self._no_cycle(name, stack)
        fam = self.families[name][1]
        assert fam.terms is not None
        out: list[str] = []
        for item in fam.terms:
            whole = _REF.fullmatch(item)
            if whole and self.families[whole[1]][1].terms is not None:
                out.extend(self.alternatives(whole[1], (*stack, name)))
            else:
                out.append(self._substitute(item, (*stack, name)))
        return out

    def _no_cycle(self, name: str, stack: tuple[str, ...]) -> None:
        if name in stack:
            raise VocabularyError(f"{self.families[name][0]}: families refer to each other in a cycle: "
                                  f"{' -> '.join((*stack, name))}")

    def _substitute(self, text: str, stack: tuple[str, ...]) -> str:
        return _REF.sub(lambda m: self.source(m[1], stack), text)

    def source(self, name: str, stack: tuple[str, ...] = ()) -> str:
        """The regular expression a family compiles to."""
        self._no_cycle(name, stack)
        fam = self.families[name][1]
        if fam.terms is not None:
            return r"\b(?:" + "|".join(self.alternatives(name, stack)) + r")\b"
        if fam.regex is not None:
            return self._substitute(fam.regex, (*stack, name))
        forms = self.morphology.forms(fam.verbs, fam.nouns, fam.words, finite=fam.finite)
        return r"\b(?:" + "|".join(re.escape(f) for f in sorted(forms, key=lambda f: (-len(f), f))) + r")\b"

    def pattern(self, name: str) -> re.Pattern[str]:
        if name not in self._compiled:
            try:
                self._compiled[name] = re.compile(self.source(name))
            except re.error as exc:
                raise VocabularyError(f"{self.families[name][0]}: family {name!r} does not compile ({exc})") from None
        return self._compiled[name]

    def take(self, name: str) -> re.Pattern[str]:
        if name not in self.families:
            raise VocabularyError(f"the code reads family {name!r}, which no file in {DATA} defines")
        self.taken.add(name)
        return self.pattern(name)

    def check_all_taken(self) -> None:
        referred = {ref for _, fam in self.families.values() for ref in fam.references()}
        unread = sorted(self.families.keys() - self.taken - referred)
        if unread:
            where = sorted({self.families[n][0].name for n in unread})
            raise VocabularyError(f"families defined but read by no code: {', '.join(unread)} ({', '.join(where)}); "
                                  "remove them or use them")


def load_thesaurus(data: Path = DATA) -> Thesaurus:
    return _validate(Thesaurus, data / THESAURUS_FILE)


def load(data: Path = DATA, files: tuple[str, ...] = FAMILY_FILES,
         shared: tuple[Path, ...] = SHARED_FAMILY_FILES) -> Vocabulary:
    families: dict[str, tuple[Path, Family]] = {}
    for path in (*(data / file for file in files), *shared):
        for name, fam in _validate(FamilyFile, path).root.items():
            if name in families:
                raise VocabularyError(f"{path}: family {name!r} is already defined in {families[name][0].name}")
            families[name] = (path, fam)
    return Vocabulary(families, Morphology(load_thesaurus(data).irregular))


@cache
def vocabulary() -> Vocabulary:
    return load()


def take(name: str) -> re.Pattern[str]:
    """The compiled family `name` (for a module-level handle: an unknown name fails at import)."""
    return vocabulary().take(name)
