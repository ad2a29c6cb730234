"""Evidence beside the caption: the CAM classifier's object hints, and how θ_env was read.

Pure: objects + caption + context in, an assessment out; no I/O, no model. The engine calls it where
a verdict is built (`engine.py`: `review` on every local or LLM verdict, `without_caption` when
perception could make no caption).

- **No caption** (`without_caption`): the paper's object-level baseline, made cautious. A dangerous
  object hint (a weapon or a blade, `shared.objects.DANGEROUS`) in a shared place (a corridor, a lobby, a
  station) is a Medium "please verify"; anything else is Low, with the hints named in the rationale.
- **With a caption** (`review`): the hints are a cue beside it. When the caption leaves an object
  unnamed ("a man holding something", BLIP's "a black l shaped object": `rules.captioner.leaves_unnamed`)
  and a dangerous hint names one, the verdict is raised to a
  Medium "please verify" (unless blades are tools there: a kitchen, a workshop; or toys are: a
  playroom). Relevant hints are always named in the rationale.
- **Never a High from a hint**: a hint raises at most to Medium, and never lowers what the caption says.
- **An unknown location type** (`shared.places`): the rationale says it was read as an ordinary place.
"""

from __future__ import annotations

from services.reasoner.messages import spoken_zone
from services.reasoner.rules.captioner import leaves_unnamed
from services.reasoner.rules.context import Place, place_of
from services.reasoner.scene import SceneInput
from shared.contracts import UNKNOWN_HAZARD, Assessment, ObjectHint
from shared.objects import Hint, hints
from shared.places import recognised
from shared.policy import Feasibility, Level, TimeSensitivity

_RISK = {Level.LOW: 2.5, Level.MEDIUM: 5.5}  # inside the bands of Eq. 8, low in each: a hint is weak evidence
_RATIONALE_MAX = 1000


def top_classes(objects: tuple[ObjectHint, ...]) -> str:
    return ", ".join(f"{o.label} ({o.p:.2f})" for o in objects) or "none"


def _article(word: str) -> str:
    return "an" if word[:1].lower() in "aeiou" else "a"


def _shared(place: Place) -> bool:
    return place.shared or place.public_hub


def _tool_here(hint: Hint, place: Place) -> bool:
    """Where the hinted object is expected: blades in kitchens and workshops, toy guns where children play."""
    if hint.hazard == "sharp_object":
        return place.food or place.work
    return place.play or place.children


def location_note(scene: SceneInput) -> str | None:
    """How the reasoner read a location type it does not know (INTERFACES: θ_env is open)."""
    if recognised(scene.context.location_type):
        return None
    return (f"location type {scene.context.location_type!r} is not one I know: read as an ordinary place "
            "(no food, care, child, work or shared-space context)")


def _with_notes(rationale: str, *notes: str | None) -> str:
    text = "; ".join([rationale, *(n for n in notes if n)])
    return text[:_RATIONALE_MAX]


def _verify(hazard: str, level: Level, message: str, rationale: str) -> Assessment:
    tau, phi = ((TimeSensitivity.SOON, Feasibility.POC) if level is Level.MEDIUM
                else (TimeSensitivity.NEAR_FUTURE, Feasibility.POC))
    return Assessment(hazard=hazard, criticality_level=level, time_sensitivity=tau, feasibility=phi,
                      risk_score=_RISK[level], message=message, rationale=rationale[:_RATIONALE_MAX])


def without_caption(scene: SceneInput) -> Assessment:
    """The decision for a frame perception could not caption: object hints and context only."""
    where = spoken_zone(scene.context.zone)
    place = place_of(scene.context, "")
    found = hints(scene.objects)
    dangerous = [h for h in found if h.dangerous]
    why = (scene.caption_error or "no caption").removeprefix("No caption: ").split(". The reasoner")[0]
    base = f"object hints only (no caption: {why[:300]}); classifier top classes: {top_classes(scene.objects)}"
    note = location_note(scene)
    if dangerous and _shared(place) and not _tool_here(dangerous[0], place):
        hint = dangerous[0]
        thing = f"{_article(hint.spoken)} {hint.spoken}"
        return _verify(
            hint.hazard, Level.MEDIUM,
            f"Caution: the camera may show {thing} in {where}, but I could not describe the scene. "
            "Please check it and keep your distance until it has been checked.",
            _with_notes(base, f"{hint.words()} in a shared place ({scene.context.location_type}) → Medium, "
                              "please verify; a hint alone never makes a High", note),
        )
    if dangerous:
        hint = dangerous[0]
        thing = f"{_article(hint.spoken)} {hint.spoken}"
        return _verify(
            hint.hazard, Level.LOW,
            f"I may have seen {thing} in {where}, but I could not describe the scene. Is everything all right here?",
            _with_notes(base, f"{hint.words()}, not in a shared place ({scene.context.location_type}) → Low", note),
        )
    named = f"hint {found[0].words()} ({found[0].hazard}) is not a dangerous object → Low" if found else \
        "no object hint → Low"
    return _verify(
        UNKNOWN_HAZARD, Level.LOW,
        f"I could not describe the scene in {where}. Is everything all right here?",
        _with_notes(base, named, note),
    )


def review(assessment: Assessment, scene: SceneInput) -> Assessment:
    """A verdict on a caption, with the hints beside it: named in the rationale, a Medium "please verify"
    when the caption leaves a dangerous object unnamed, and the reading of an unknown location type."""
    found = hints(scene.objects)
    cue = f"object hints: {', '.join(h.words() for h in found)}" if found else None
    note = location_note(scene)
    dangerous = [h for h in found if h.dangerous]
    place = place_of(scene.context, scene.text)
    if dangerous and assessment.criticality_level < Level.MEDIUM and leaves_unnamed(scene.text.lower()) \
            and not _tool_here(dangerous[0], place):
        hint = dangerous[0]
        thing = f"{_article(hint.spoken)} {hint.spoken}"
        return _verify(
            hint.hazard, Level.MEDIUM,
            f"Caution: the camera may show {thing} in {spoken_zone(scene.context.zone)}. "
            "Please check it and keep your distance until it has been checked.",
            _with_notes(f"{assessment.rationale} (was {assessment.criticality_level.value}, {assessment.hazard})",
                        f"the caption leaves an object unnamed and the classifier suggests {hint.words()} → Medium, "
                        "please verify; a hint alone never makes a High", cue, note),
        )
    if cue is None and note is None:
        return assessment
    return assessment.model_copy(update={"rationale": _with_notes(assessment.rationale, cue, note)})
