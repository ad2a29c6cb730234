"""The vocabulary files: validated on load, every family read by code, nothing compiled from Python tables."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest

import services.reasoner.rules as rules_package
from services.reasoner.rules.vocabulary import DATA, VocabularyError, load, vocabulary

PACKAGE = Path(rules_package.__file__).parent


def copy_data(tmp_path: Path, extra: str = "", file: str = "lexicon.yaml") -> Path:
    data = tmp_path / "data"
    shutil.copytree(DATA, data)
    if extra:
        with (data / file).open("a", encoding="utf-8") as f:
            f.write("\n" + extra)
    return data


def test_the_shipped_data_loads_and_every_family_is_read() -> None:
    v = vocabulary()
    assert len(v.families) > 150
    v.check_all_taken()  # also done on import of the package


@pytest.mark.parametrize(("extra", "message"), [
    ("knives_extra:\n  terms: ['dirk']\n  colour: red\n", "knives_extra.colour: Extra inputs are not permitted"),
    ("knives_extra:\n  terms: ['dirk']\n  regex: 'dirk'\n", "exactly one of"),
    ("knives_extra:\n  terms: []\n", "terms is empty"),
    ("Knives:\n  terms: ['dirk']\n", "String should match pattern"),
    ("knives_extra:\n  terms: ['{{no_such_family}}']\n", "refers to unknown family 'no_such_family'"),
    ("knives_extra:\n  regex: '(unclosed'\n", "does not compile"),
    ("loop_a:\n  terms: ['{{loop_b}}']\nloop_b:\n  terms: ['{{loop_a}}']\n", "cycle"),
    ("person:\n  terms: ['someone else']\n", "already defined"),
])
def test_a_bad_family_fails_to_load_and_names_file_and_family(tmp_path: Path, extra: str, message: str) -> None:
    with pytest.raises(VocabularyError, match=re.escape(message)) as err:
        load(copy_data(tmp_path, extra, "situations.yaml" if extra.startswith("person") else "lexicon.yaml"))
    assert ".yaml" in str(err.value)


def test_a_family_nobody_reads_is_an_error(tmp_path: Path) -> None:
    v = load(copy_data(tmp_path, "unused_family:\n  words: ['quoit']\n"))
    v.taken = set(vocabulary().taken)
    with pytest.raises(VocabularyError, match="unused_family"):
        v.check_all_taken()


def test_reading_an_unknown_family_is_an_error() -> None:
    with pytest.raises(VocabularyError, match="no_such_family"):
        vocabulary().take("no_such_family")


def test_references_splice_alternatives_and_forms_inflect(tmp_path: Path) -> None:
    v = load(copy_data(tmp_path, "sway_test:\n  verbs: ['sag', 'fall']\n  finite: true\n"
                                 "ref_test:\n  terms: ['{{sway_test}} badly', 'quoit']\n"))
    assert v.pattern("ref_test").search("the shelf sagged badly")
    assert v.pattern("sway_test").search("it has fallen") and not v.pattern("sway_test").search("they sag")


def test_every_handle_the_code_takes_is_used() -> None:
    """A module-level `NAME = take(...)` that nothing reads would defeat the every-family-is-used check."""
    sources = {p: p.read_text(encoding="utf-8") for p in PACKAGE.rglob("*.py")}
    unused = []
    for path, text in sources.items():
        for name in re.findall(r"^(\w+) = take\(", text, re.M):
            uses = sum(len(re.findall(rf"\b{name}\b", t)) for t in sources.values())
            if uses < 2:
                unused.append(f"{path.name}:{name}")
    assert unused == []


def test_no_pattern_tables_left_in_python() -> None:
    """Word lists live in data files: no module of the reasoner builds a regex from a list of alternatives."""
    root = PACKAGE.parent
    offenders = [str(p.relative_to(root)) for p in root.rglob("*.py")
                 if re.search(r"re\.compile\(\s*r?\"\\\\b\(\?:\w+\|\w+\|", p.read_text(encoding="utf-8"))]
    assert offenders == []
