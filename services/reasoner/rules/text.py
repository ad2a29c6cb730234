"""The one text module: a caption as every local reasoner reads it (`normalise`).

Lower case; text read off signs removed (`sanitize.strip_quoted`; an exit sign keeps its kind); the
captioner's framing dropped ("a blurry photo of …" says nothing about the scene, and must not make "a
photo of a gun" a depiction) and its register read back (`captioner`: repetitions, dropped words,
things named by their look); rarer words in their canonical form (`thesaurus`); and object names that contain
context words made neutral ("kitchen knife" is not a kitchen, "guard dog" is not a guard, "on the
fourth floor" is where, not what someone lies on).
"""

from __future__ import annotations

from services.reasoner.rules import lexicon as lx
from services.reasoner.rules.captioner import read_register, read_signs
from services.reasoner.rules.thesaurus import canonical
from services.reasoner.rules.vocabulary import take
from services.reasoner.sanitize import strip_quoted
from services.reasoner.scene import SceneInput

_CAPTIONER_FRAME = take("captioner_frame")
_STOREY = take("storey")


def normalise_text(text: str) -> str:
    text = strip_quoted(read_signs(text.lower()))
    text = _CAPTIONER_FRAME.sub("", text)
    text = read_register(text)
    text = canonical(text.replace("’", "'"))
    text = _STOREY.sub(r"\1 the \2 storey", text)
    text = lx.ANIMAL_NAMES.sub("", text)
    return lx.KNIFE_NAMES.sub("", text)


def normalise(scene: SceneInput) -> str:
    """The scene's captions (frame, then salient crop), normalised."""
    return normalise_text(scene.text)
