"""The offline rules reasoner: vocabulary as data (`data/*.yaml`), one matcher, detectors as code.

Public entry points: `RulesReasoner` (what the engine runs), `triage(caption, context)` (the rules
triage of one caption, for callers that need an answer without the engine), `find`/`detect`/`best`
and `normalise` (for the other local reasoners). Importing the package checks that every family in
the data files is read by some code.
"""

from __future__ import annotations

from services.reasoner.rules import baseline, context, detectors, lexicon, situations
from services.reasoner.rules.reasoner import NO_CUE, RulesReasoner, best, detect, find, triage
from services.reasoner.rules.text import normalise
from services.reasoner.rules.vocabulary import vocabulary

vocabulary().check_all_taken()

__all__ = ["NO_CUE", "RulesReasoner", "baseline", "best", "context", "detect", "detectors", "find", "lexicon",
           "normalise", "situations", "triage"]
