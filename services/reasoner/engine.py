"""Which reasoner answers, and how: the modes of SAYSO_REASONER as one async stream of verdicts.

- `rules`, `semantic`, `baseline`: one final verdict from that local reasoner (`semantic` answers
  with `rules` until its model has loaded, and says so in the rationale).
- `llm`: the LLM within the budget; if it fails for good, the best local reasoner's answer, with
  that reasoner's source (`rules`), as the live pipeline labels it (`fallback` is the T_max fallback's
  alone). The verdict carries `llm_error`, so `sayso eval` can count the failures. The injection
  rule (`llm.guard`) keeps it from going below the triage on instruction-like captions.
- `hybrid` (the default when an LLM is configured): never worse than `rules`, with any LLM. Where a
  rule cue decided the triage, that is the answer and the LLM is not asked. Where no rule could
  read the caption, the triage goes out at once (final=False) and the LLM is asked; its answer may
  only raise the level, and only when the semantic model independently finds the caption close to
  a description of the LLM's hazard at Medium or High (`hybrid_gate`). Otherwise, or if the LLM
  fails, the triage again with final=True, so nobody waits for T_max.
- `vlm`: a multimodal model alone (the paper's Gemini configuration): it sees the frame and the
  salient crop (`llm.vision`), with the caption, when there is one, as a hint. Failure: the local
  answer, as in `llm`. A scene that carries no images is `llm` (text) with the same model.
- Vision in `hybrid` and `llm` (SAYSO_LLM_VISION, or SAYSO_LLM_VISION_MODEL for a separate model): on
  a scene with images, the local triage goes out at once (hybrid, final=False; from the hints when
  there is no caption), and the multimodal model's answer is the final one (source `vlm`), checked by
  the injection guard and the register rule, and may lower the triage (a toy, not a gun): that is the
  disambiguation the paper's hybrid asks of it. `llm` with vision is `vlm`.
The best local reasoner is `rules` (measured: docs/reasoner.md), with the semantic backstop: on a
caption where no rule fired, MiniLM may raise it to Medium once the model has loaded (never lower).
"""

from __future__ import annotations

import asyncio
import logging
import time
from collections.abc import AsyncIterator
from dataclasses import dataclass
from typing import Protocol

from services.reasoner.findings import to_assessment
from services.reasoner.hints import review, without_caption
from services.reasoner.llm.client import LLMClient, LLMError
from services.reasoner.llm.guard import guard, k_of, keep_register
from services.reasoner.llm.local import LocalModel, LocalModelClient
from services.reasoner.llm.vision import ImagePart
from services.reasoner.messages import spoken_zone
from services.reasoner.rules import RulesReasoner, find, normalise
from services.reasoner.rules.baseline import BaselineReasoner
from services.reasoner.scene import SceneInput
from services.reasoner.semantic import SemanticReasoner
from services.reasoner.semantic.reasoner import SUPPORT_FLOOR
from shared import metrics
from shared.contracts import UNKNOWN_HAZARD, Assessment, SentImage, Source
from shared.policy import Feasibility, Level, TimeSensitivity
from shared.settings import Settings

log = logging.getLogger("sayso.reasoner")

BEST_LOCAL = "rules"
MODES = ("hybrid", "llm", "vlm", "semantic", "rules", "baseline")
LLM_MODES = ("hybrid", "llm", "vlm")  # the modes that ask a model over HTTP


class LocalReasoner(Protocol):
    name: str
    source: Source

    def assess(self, scene: SceneInput) -> Assessment: ...


@dataclass(frozen=True)
class Verdict:
    assessment: Assessment
    source: Source
    final: bool
    elapsed_s: float  # reasoning time from the start of this scene's assessment
    llm_error: str | None = None  # set when the LLM was asked and failed for good (a local answer instead)
    triage_level: Level | None = None  # k of the local triage, where there was one
    llm_level: Level | None = None  # k the LLM proposed (None: not asked, or it failed)
    images_sent: tuple[SentImage, ...] = ()  # what a multimodal model was sent (also when it then failed)


@dataclass(frozen=True)
class Triage:
    assessment: Assessment
    source: Source
    cue: bool  # a rule cue decided it (False: no rule read the caption; only the backstop, if anything)


def cautious(scene: SceneInput) -> Assessment:
    """What to say when no reasoner could read the scene: Medium, so someone looks."""
    where = spoken_zone(scene.context.zone)
    return Assessment(hazard=UNKNOWN_HAZARD, criticality_level=Level.MEDIUM, time_sensitivity=TimeSensitivity.SOON,
                      feasibility=Feasibility.POC, risk_score=6.0,
                      message=f"Caution: I could not assess the scene in {where}. Please check it and keep "
                              "clear until someone has.",
                      rationale="the local reasoner failed on this caption; a cautious Medium instead")


class ConfigError(ValueError):
    pass


def default_mode(settings: Settings) -> str:
    if settings.reasoner is not None:
        return settings.reasoner
    return "hybrid" if (settings.llm_base_url or settings.llm_gguf or settings.llm_vision_base_url) else BEST_LOCAL


def _remote(settings: Settings, base_url: str, model: str, key: str | None) -> LLMClient:
    return LLMClient(base_url, model, api_key=key, request_timeout_s=settings.llm_timeout_s,
                     max_retries=settings.llm_max_retries, structured=settings.llm_structured_output,
                     image_max_side=settings.llm_image_max_side, image_max_bytes=settings.llm_image_max_bytes)


def make_llm(settings: Settings) -> LLMClient | None:
    """The LLM client: a remote OpenAI-compatible endpoint, else a local GGUF served by llama.cpp
    in this process (same client, prompt, schema, repair and guard either way)."""
    if settings.llm_base_url:
        key = settings.llm_api_key.get_secret_value() if settings.llm_api_key else None
        return _remote(settings, settings.llm_base_url, settings.llm_model, key)
    if settings.llm_gguf:
        return LocalModel(settings.llm_gguf, threads=settings.llm_threads).client(
            request_timeout_s=settings.llm_timeout_s, max_retries=settings.llm_max_retries)
    return None


def make_vision(settings: Settings, llm: LLMClient | None, mode: str) -> tuple[LLMClient | None, str | None]:
    """(the client that is sent images, or None; a sentence when vision was asked for and cannot be had).
    SAYSO_LLM_VISION_MODEL / _BASE_URL: a model of its own (text requests keep SAYSO_LLM_MODEL); else
    SAYSO_LLM_VISION (or mode vlm): the LLM itself reads the images."""
    separate = settings.llm_vision_model is not None or settings.llm_vision_base_url is not None
    if not (separate or settings.llm_vision or mode == "vlm"):
        return None, None
    if separate:
        base = settings.llm_vision_base_url or settings.llm_base_url
        if not base:
            return None, ("SAYSO_LLM_VISION_MODEL needs an OpenAI-compatible endpoint: set SAYSO_LLM_VISION_BASE_URL "
                          "(or SAYSO_LLM_BASE_URL)")
        secret = settings.llm_vision_api_key or settings.llm_api_key
        model = settings.llm_vision_model or settings.llm_model
        return _remote(settings, base, model, secret.get_secret_value() if secret else None), None
    if llm is None:
        return None, ("vision needs an OpenAI-compatible endpoint whose model reads images: set SAYSO_LLM_BASE_URL "
                      "(or SAYSO_LLM_VISION_BASE_URL and SAYSO_LLM_VISION_MODEL)")
    if isinstance(llm, LocalModelClient):
        return None, ("the local GGUF model (SAYSO_LLM_GGUF) reads text only here: serve a vision model with "
                      "llama.cpp's llama-server --mmproj and set SAYSO_LLM_VISION_BASE_URL and SAYSO_LLM_VISION_MODEL")
    return llm, None


class Engine:
    def __init__(self, mode: str, *, llm: LLMClient | None = None, vlm: LLMClient | None = None,
                 semantic: SemanticReasoner | None = None, vision_problem: str | None = None) -> None:
        if mode not in MODES:
            raise ConfigError(f"unknown reasoner {mode!r}; choose one of {', '.join(MODES)}")
        if mode == "vlm" and vlm is None:
            raise ConfigError("reasoner 'vlm' needs a multimodal model: "
                              + (vision_problem or "set SAYSO_LLM_BASE_URL to an OpenAI-compatible endpoint whose "
                                                   "SAYSO_LLM_MODEL reads images")
                              + "; or choose hybrid, llm, rules, semantic or baseline")
        if mode in LLM_MODES and llm is None and vlm is None:
            raise ConfigError(f"reasoner {mode!r} needs an LLM: set SAYSO_LLM_BASE_URL "
                              "(any OpenAI-compatible /v1 endpoint) or SAYSO_LLM_GGUF (a local model file), "
                              "or choose rules, semantic or baseline")
        self.mode = mode
        # the text model (a scene without images), and the multimodal one (may be the same client)
        self.llm = llm if llm is not None else vlm
        self.vlm = vlm
        self.vision_problem = vision_problem  # vision was asked for and cannot be had: /readyz says why
        self.baseline = BaselineReasoner()
        self.semantic = semantic if semantic is not None else SemanticReasoner()
        # the default reasoner is rules with the semantic backstop (rules-only until the model loads)
        self.rules = RulesReasoner(backstop=self.semantic.backstop if self.uses_backstop else None)

    @classmethod
    def from_settings(cls, settings: Settings, mode: str | None = None) -> Engine:
        chosen = mode or default_mode(settings)
        llm = make_llm(settings) if chosen in LLM_MODES else None
        vlm, problem = make_vision(settings, llm, chosen) if chosen in LLM_MODES else (None, None)
        return cls(chosen, llm=llm, vlm=vlm, semantic=SemanticReasoner(settings.embedder), vision_problem=problem)

    def clients(self) -> list[LLMClient]:
        """The distinct model clients (the vision model may be the LLM itself)."""
        return [c for i, c in enumerate((self.llm, self.vlm)) if c is not None and (i == 0 or c is not self.llm)]

    @property
    def uses_semantic(self) -> bool:
        return self.mode == "semantic"

    @property
    def uses_backstop(self) -> bool:
        """`rules` (and the triage of hybrid/llm) consult the semantic backstop once it has loaded."""
        return self.mode in ("rules", *LLM_MODES)

    def local(self, name: str) -> LocalReasoner:
        if name == "semantic":
            return self.semantic if self.semantic.ready else self.rules
        if name == "baseline":
            return self.baseline
        return self.rules

    async def triage_async(self, scene: SceneInput) -> Triage:
        """`read` off the event loop when it runs a model: the semantic reasoner, or the backstop for a
        caption in which no rule found a cue. Inline when the rules decide alone (about a millisecond):
        a thread hop would cost more than the reading."""
        if self.semantic.ready and (self.mode == "semantic" or (self.uses_backstop and not find(scene).cue)):
            return await asyncio.get_running_loop().run_in_executor(None, self.read, scene)
        return self.read(scene)

    def triage(self, scene: SceneInput) -> tuple[Assessment, Source]:
        """The local answer for a scene at once: the stable entry point for callers outside the engine."""
        t = self.read(scene)
        return t.assessment, t.source

    def read(self, scene: SceneInput) -> Triage:
        reasoner = self.local(BEST_LOCAL if self.mode in LLM_MODES else self.mode)
        try:
            if reasoner is self.rules:
                finding = self.rules.find(scene)
                assessment, cue = to_assessment(finding, scene.context.zone, reasoner="rules"), finding.cue
            else:
                assessment, cue = reasoner.assess(scene), True
            assessment = review(assessment, scene)  # object hints beside the caption (hints.py)
        except Exception:  # a local reasoner must never leave a scene without an answer
            log.exception("%s failed on a scene; answering with a cautious Medium", reasoner.name)
            return Triage(cautious(scene), Source.FALLBACK, True)
        if self.mode == "semantic" and reasoner is self.rules:
            assessment = assessment.model_copy(
                update={"rationale": ("semantic model not loaded yet; " + assessment.rationale)[:1000]})
        return Triage(assessment, reasoner.source, cue)

    def hybrid_gate(self, answer: Assessment, triage: Assessment, scene: SceneInput) -> tuple[Assessment, str | None]:
        """(what hybrid delivers, why the LLM's answer was not taken — None when it was)."""
        if k_of(answer) <= k_of(triage):
            return triage, "hybrid never lowers the triage"
        support = self.semantic.support(scene, normalise(scene), answer.hazard)
        if support is None or support < SUPPORT_FLOOR:
            seen = "no second opinion" if support is None else f"semantic support {support:.2f}"
            return triage, f"LLM raise to {answer.hazard} not confirmed ({seen})"
        note = f"LLM raised it, confirmed by the semantic model ({support:.2f}); "
        return answer.model_copy(update={"rationale": (note + answer.rationale)[:1000]}), None

    async def run(self, scene: SceneInput, budget_s: float) -> AsyncIterator[Verdict]:
        """The verdicts for one scene, in order; the last one has final=True."""
        started = time.perf_counter()
        if self.vlm is not None and scene.images and self.mode in LLM_MODES:
            # off the loop: an image that is not already bounded is re-encoded (tens of ms for a big one)
            parts = await asyncio.to_thread(self.vlm.images_for, scene)
            if parts:  # none decodes: read the scene as if it had come without images
                async for verdict in self._with_images(scene, parts, budget_s, started):
                    yield verdict
                return
        if not scene.caption:  # perception could make no caption: object hints and context decide
            metrics.ASSESSMENTS.labels(source=Source.BASELINE.value).inc()
            yield Verdict(without_caption(scene), Source.BASELINE, True, time.perf_counter() - started)
            return
        t = await self.triage_async(scene)
        triage, source = t.assessment, t.source
        level = k_of(triage)
        mode = "llm" if self.mode == "vlm" else self.mode  # vlm without images: the same model on the text
        if mode not in LLM_MODES or (mode == "hybrid" and t.cue):
            metrics.ASSESSMENTS.labels(source=source.value).inc()
            yield Verdict(triage, source, True, time.perf_counter() - started, triage_level=level)
            return
        if mode == "hybrid":
            yield Verdict(triage, source, False, time.perf_counter() - started, triage_level=level)
        assert self.llm is not None
        left = budget_s - (time.perf_counter() - started)
        try:
            answer = await self.llm.assess(scene, left)
        except Exception as exc:  # LLMError, or a bug: either way the robot must still speak
            yield self._unanswered(exc, t, started)
            return
        proposed = k_of(answer)
        if mode == "hybrid":
            checked, refused = self.hybrid_gate(answer, triage, scene)
            overruled = refused is not None
            if overruled and proposed != level:
                checked = checked.model_copy(update={"rationale": (f"{refused}; " + checked.rationale)[:1000]})
        else:
            checked, overruled = guard(answer, triage, scene)
        yield self._answered(checked, overruled, Source.LLM, t, scene, proposed, started)

    async def _with_images(self, scene: SceneInput, parts: list[ImagePart], budget_s: float,
                           started: float) -> AsyncIterator[Verdict]:
        """A multimodal model on the frame and crop: the local triage first (hybrid), its answer as the final."""
        if scene.caption:
            t = await self.triage_async(scene)
        else:  # no caption (none could be made, or BLIP was skipped for the model): the hints' answer
            t = Triage(without_caption(scene), Source.BASELINE, False)
        if self.mode == "hybrid":
            yield Verdict(t.assessment, t.source, False, time.perf_counter() - started,
                          triage_level=k_of(t.assessment))
        assert self.vlm is not None
        sent = tuple(p.sent() for p in parts)
        left = budget_s - (time.perf_counter() - started)
        try:
            answer = await self.vlm.assess(scene, left, parts)
        except Exception as exc:
            yield self._unanswered(exc, t, started, sent)
            return
        checked, overruled = guard(answer, t.assessment, scene)
        yield self._answered(checked, overruled, Source.VLM, t, scene, k_of(answer), started, sent)

    def _unanswered(self, exc: Exception, t: Triage, started: float, sent: tuple[SentImage, ...] = ()) -> Verdict:
        """The model failed for good: the local answer is the final one, and says why."""
        if not isinstance(exc, LLMError):
            log.exception("LLM call crashed; using the local answer")
        log.warning("LLM failed for good (%s); using the local answer", exc)
        note = f"LLM unavailable ({str(exc)[:200]}); "
        fallback = t.assessment.model_copy(update={"rationale": (note + t.assessment.rationale)[:1000]})
        metrics.ASSESSMENTS.labels(source=t.source.value).inc()
        return Verdict(fallback, t.source, True, time.perf_counter() - started,
                       llm_error=str(exc)[:200] or type(exc).__name__, triage_level=k_of(t.assessment),
                       images_sent=sent)

    def _answered(self, checked: Assessment, overruled: bool, source: Source, t: Triage, scene: SceneInput,
                  proposed: Level, started: float, sent: tuple[SentImage, ...] = ()) -> Verdict:
        """The model's answer after the guard or gate: its register checked, the hints beside it."""
        if not overruled:
            checked = keep_register(checked, scene)
        checked = review(checked, scene)
        final_source = t.source if overruled else source
        metrics.ASSESSMENTS.labels(source=final_source.value).inc()
        return Verdict(checked, final_source, True, time.perf_counter() - started,
                       triage_level=k_of(t.assessment), llm_level=proposed, images_sent=sent)

    async def final(self, scene: SceneInput, budget_s: float) -> Verdict:
        last: Verdict | None = None
        async for verdict in self.run(scene, budget_s):
            last = verdict
        assert last is not None and last.final
        return last

    async def start(self) -> None:
        """Start what loads in the background: a local LLM's model."""
        if isinstance(self.llm, LocalModelClient):
            await self.llm.start()

    async def aclose(self) -> None:
        for client in self.clients():
            await client.aclose()
