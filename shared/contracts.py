"""The contracts every service speaks: pydantic v2 models, one source of truth.

Names and spellings follow ../shared/design/INTERFACES.md exactly. Models reject NaN, infinities,
out-of-range numbers, unknown enum values and unsafe ids with messages that name the field.
Binary data (images, overlays) is never put in JSON: fields listed in a model's `BLOBS` travel as
raw bytes beside the JSON (see `shared.codec`).
"""

from __future__ import annotations

import math
import os
from datetime import UTC, datetime
from enum import StrEnum
from functools import lru_cache
from typing import Annotated, ClassVar, Literal

from pydantic import (
    AfterValidator,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    JsonValue,
    StrictBool,
    StringConstraints,
    model_validator,
)
from pydantic_core import PydanticCustomError

from shared import policy
from shared.ids import SafeId, new_id
from shared.policy import Character, Feasibility, Level, Recipient, TimeSensitivity

__all__ = [
    "Assessment",
    "AssessmentEvent",
    "AssessmentRequest",
    "Channel",
    "Character",
    "Context",
    "Decision",
    "DecisionRecord",
    "Delivery",
    "DeliveryStatus",
    "Feasibility",
    "Hazard",
    "HeatmapSummary",
    "Incident",
    "IncidentEvent",
    "IncidentNote",
    "IncidentState",
    "Latency",
    "Level",
    "NoteKind",
    "NoteRequest",
    "ObjectHint",
    "Observation",
    "ObservationDocument",
    "ObservationStatus",
    "OperatorAction",
    "Recipient",
    "Scene",
    "SentImage",
    "Source",
    "Suppression",
    "SuppressionReason",
    "TestAlertRequest",
    "TimeSensitivity",
]


def utcnow() -> datetime:
    return datetime.now(UTC)


# ---------------------------------------------------------------------------------------------
# Enumerations (spelled exactly as INTERFACES.md)
# ---------------------------------------------------------------------------------------------


class Hazard(StrEnum):
    SHARP_OBJECT = "sharp_object"
    WEAPON = "weapon"
    PERSON_DOWN = "person_down"
    DISTRESS = "distress"
    FIRE_SMOKE = "fire_smoke"
    SPILL = "spill"
    OBSTRUCTION = "obstruction"
    UNATTENDED_ITEM = "unattended_item"
    TRASH = "trash"
    NONE = "none"


# Sayso's own site extension: `unknown` is used only by the T_max fallback when nothing about the
# scene is known yet (no caption, no triage, no history for the zone).
UNKNOWN_HAZARD = "unknown"


def known_hazards() -> frozenset[str]:
    """The built-in hazards, `unknown`, and any a site adds with SAYSO_SITE_HAZARDS (comma-separated)."""
    return _hazards(os.environ.get("SAYSO_SITE_HAZARDS", ""))


@lru_cache(maxsize=8)
def _hazards(site: str) -> frozenset[str]:
    # By the variable's value, so a changed SAYSO_SITE_HAZARDS still counts; every hazard field of every
    # message validates against this (a dozen times per High alert).
    extra = {h.strip() for h in site.split(",") if h.strip()}
    return frozenset(h.value for h in Hazard) | {UNKNOWN_HAZARD} | extra


def _check_hazard(value: str) -> str:
    if value not in known_hazards():
        raise ValueError(
            f"unknown hazard {value!r}; expected one of {sorted(known_hazards())} "
            "(a site adds its own with SAYSO_SITE_HAZARDS)"
        )
    return value


def _hazard_schema(schema: dict[str, JsonValue]) -> None:
    hazards: list[JsonValue] = [*sorted(known_hazards())]
    schema["enum"] = hazards  # read when the schema is built: a site's own hazards too


HazardName = Annotated[str, AfterValidator(_check_hazard), Field(json_schema_extra=_hazard_schema)]


class Source(StrEnum):
    """Which reasoner produced a decision."""

    LLM = "llm"
    SEMANTIC = "semantic"
    RULES = "rules"
    BASELINE = "baseline"
    FALLBACK = "fallback"
    VLM = "vlm"  # a multimodal model that saw the frame (and the salient crop) itself


class ObservationStatus(StrEnum):
    RECEIVED = "received"
    PERCEIVED = "perceived"
    DECIDED = "decided"
    FAILED = "failed"


class IncidentState(StrEnum):
    OPEN = "open"
    ACKNOWLEDGED = "acknowledged"
    RESOLVED = "resolved"


class SuppressionReason(StrEnum):
    COOLDOWN = "cooldown"
    INHIBITED = "inhibited"
    SILENCED = "silenced"
    SHED = "shed"
    NOT_CONFIGURED = "not_configured"  # a recipient the decision names has no configured channel


class Channel(StrEnum):
    """Delivery channels, grouped by recipient in `CHANNELS_BY_RECIPIENT`."""

    SPEECH = "speech"
    VISUAL = "visual"
    ALARM = "alarm"
    EMAIL = "email"
    WEBHOOK = "webhook"
    API = "api"
    CAP = "cap"  # the CAP 1.2 document POSTed to the coordination endpoint
    CAP_EMAIL = "cap_email"  # the CAP 1.2 document mailed to the coordination address
    NAV = "nav"  # nav/hazard to the robot's navigation stack (Algorithm 1); not a message


CHANNELS_BY_RECIPIENT: dict[Recipient, tuple[Channel, ...]] = {
    Recipient.NEARBY: (Channel.SPEECH, Channel.VISUAL, Channel.ALARM),
    Recipient.REMOTE: (Channel.EMAIL, Channel.WEBHOOK),
    Recipient.COORDINATION: (Channel.API, Channel.CAP, Channel.CAP_EMAIL),
}


class DeliveryStatus(StrEnum):
    PENDING = "pending"
    RETRYING = "retrying"
    DELIVERED = "delivered"
    DEAD_LETTER = "dead_letter"


# ---------------------------------------------------------------------------------------------
# Field types
# ---------------------------------------------------------------------------------------------


def _finite(value: float) -> float:
    if math.isnan(value) or math.isinf(value):
        raise ValueError("must be a finite number, not NaN or infinity")
    return value


Seconds = Annotated[float, Field(ge=0), AfterValidator(_finite)]
RiskScore = Annotated[float, Field(ge=0, le=10), AfterValidator(_finite)]
Share = Annotated[float, Field(ge=0, le=1), AfterValidator(_finite)]
LOCATION_TYPE_PATTERN = r"^[A-Za-z0-9 _.-]{1,64}$"
LocationType = Annotated[
    str,
    Field(min_length=1, max_length=64, pattern=r"^[A-Za-z0-9 _.-]+$"),
]
Text = Annotated[str, Field(max_length=2000)]
MessageText = Annotated[str, Field(min_length=1, max_length=600)]


class Strict(BaseModel):
    """Base for every contract: unknown fields are errors, NaN never passes."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, frozen=False)
    BLOBS: ClassVar[tuple[str, ...]] = ()


# ---------------------------------------------------------------------------------------------
# Observation → Scene
# ---------------------------------------------------------------------------------------------


class Context(Strict):
    """θ_env: where the robot is and who is around."""

    location_type: LocationType
    zone: SafeId
    people_count: Annotated[int, Field(ge=0, le=100_000)] = 0
    vulnerable_present: bool = False


class Latency(Strict):
    """Seconds per stage (Eq. 14). None where a stage did not run."""

    camera_s: Seconds | None = None
    heatmap_s: Seconds | None = None
    caption_s: Seconds | None = None
    llm_s: Seconds | None = None
    comm_s: Seconds | None = None
    total_s: Seconds | None = None

    def with_total(self) -> Latency:
        """Sum of the stages that ran: durations measured where they happened, never clock skew."""
        parts = [self.camera_s, self.heatmap_s, self.caption_s, self.llm_s, self.comm_s]
        ran = [p for p in parts if p is not None]
        return self.model_copy(update={"total_s": sum(ran) if ran else None})


class Box(Strict):
    """A box in normalised image coordinates, 0..1, x to the right and y down."""

    x0: Share
    y0: Share
    x1: Share
    y1: Share

    @model_validator(mode="after")
    def _ordered(self) -> Box:
        if self.x1 < self.x0 or self.y1 < self.y0:
            raise ValueError("box corners must satisfy x0 <= x1 and y0 <= y1")
        return self


class LabelScore(Strict):
    label: Annotated[str, Field(min_length=1, max_length=200)]
    probability: Share


class ObjectHint(Strict):
    """One of the CAM classifier's top classes: an object hint for the reasoner (turn 2)."""

    label: Annotated[str, Field(min_length=1, max_length=200)]
    p: Share


class HeatmapSummary(Strict):
    """The paper's visual attention summary: what the reasoner reads of H = g(X)."""

    peak: Annotated[str, Field(min_length=1, max_length=40)]  # e.g. "lower left"
    salient_share: Share  # share of the frame above the attention threshold
    box: Box  # the salient region ψ crops
    top_labels: Annotated[list[LabelScore], Field(max_length=10)] = []
    # The same top-3 as `{"label", "p"}` (INTERFACES turn 2); `top_labels` stays for older readers.
    objects: Annotated[list[ObjectHint], Field(max_length=10)] = []

    def describe(self) -> str:
        """One line for a prompt or a rule: where attention sits and what the classifier saw."""
        labels = ", ".join(f"{x.label} ({x.probability:.2f})" for x in self.top_labels)
        return (
            f"attention peaks {self.peak}, covering {self.salient_share:.0%} of the frame"
            + (f"; classifier top labels: {labels}" if labels else "")
        )


class SentImage(Strict):
    """One image a multimodal model was sent: which, and how big (never the bytes)."""

    role: Literal["frame", "crop"]  # the whole frame, or the salient crop ψ(H, X)
    width: Annotated[int, Field(ge=1)]
    height: Annotated[int, Field(ge=1)]
    bytes: Annotated[int, Field(ge=1)]  # the JPEG's size as sent (before base64)
    format: Literal["jpeg"] = "jpeg"


ImagesSent = Annotated[list[SentImage], Field(max_length=4)]


class Observation(Strict):
    """What the edge publishes on `sayso/<robot>/observation`. `image` travels as raw bytes."""

    BLOBS: ClassVar[tuple[str, ...]] = ("image", "overlay_jpeg")

    observation_id: SafeId = Field(default_factory=new_id)
    robot_id: SafeId
    context: Context
    captured_at: datetime = Field(default_factory=utcnow)
    image: bytes = Field(default=b"", exclude=True, repr=False)
    image_format: Literal["jpeg", "png"] = "jpeg"
    width: Annotated[int, Field(ge=0)] = 0
    height: Annotated[int, Field(ge=0)] = 0
    caption: Text | None = None  # supplied by the client: skips captioning
    heatmap_summary: HeatmapSummary | None = None
    overlay_jpeg: bytes | None = Field(default=None, exclude=True, repr=False)
    latency: Latency = Field(default_factory=Latency)


class Scene(Strict):
    """What perception publishes on `sayso/<robot>/scene`: the caption(s) and what came with them.

    Revision 0 is the first scene (the frame's caption); revision 1 adds the salient crop's caption
    when it can change the decision. With no captioner, `caption` is empty and `caption_error` says
    why: the reasoner then decides on the object hints and the context.

    `frame_jpeg` and `crop_jpeg` are attached only where a multimodal model will read them
    (SAYSO_LLM_VISION): the frame and the salient crop, re-encoded by perception as bounded JPEGs
    with no metadata (`shared.images`). They travel in the acknowledged hand-off to the reasoner only;
    the put that observers (the edge's documents) receive carries neither."""

    BLOBS: ClassVar[tuple[str, ...]] = ("overlay_jpeg", "frame_jpeg", "crop_jpeg")

    observation_id: SafeId
    robot_id: SafeId
    context: Context
    captured_at: datetime
    caption: Text
    region_caption: Text | None = None
    caption_source: Literal["model", "client", "none"] = "model"
    caption_error: Annotated[str, Field(max_length=500)] | None = None
    revision: Annotated[int, Field(ge=0, le=1)] = 0
    # Set when a newer frame from the same robot and zone took this one's place in perception's queue:
    # the captions are that frame's, so this observation's decision is the newer frame's reading.
    superseded_by: SafeId | None = None
    heatmap_summary: HeatmapSummary | None = None
    overlay_jpeg: bytes | None = Field(default=None, exclude=True, repr=False)
    frame_jpeg: bytes | None = Field(default=None, exclude=True, repr=False)
    crop_jpeg: bytes | None = Field(default=None, exclude=True, repr=False)
    latency: Latency = Field(default_factory=Latency)

    def without_images(self) -> Scene:
        """The scene as observers get it: the frame and crop stay on the reasoner's hand-off."""
        if self.frame_jpeg is None and self.crop_jpeg is None:
            return self
        return self.model_copy(update={"frame_jpeg": None, "crop_jpeg": None})


# ---------------------------------------------------------------------------------------------
# Assessment (what a reasoner returns) → Decision (what the policy makes of it)
# ---------------------------------------------------------------------------------------------


class Assessment(Strict):
    """a_t, θ_t = (d, τ, φ), ρ and m_t: exactly the names an LLM is asked to answer with."""

    hazard: HazardName
    criticality_level: Level
    time_sensitivity: TimeSensitivity
    feasibility: Feasibility
    risk_score: RiskScore
    message: MessageText
    rationale: Annotated[str, Field(max_length=1000)] = ""

    @model_validator(mode="after")
    def _consistent(self) -> Assessment:
        # "No hazard" with a dangerous score is a contradiction, not something to average away:
        # the reasoner must repair or fall back instead of silently picking one side.
        if self.hazard == Hazard.NONE and (self.risk_score >= 5 or self.criticality_level == Level.HIGH):
            raise ValueError(
                "hazard 'none' contradicts risk_score >= 5 or criticality_level High; "
                "name the hazard or lower the score"
            )
        return self


class AssessmentEvent(Strict):
    """What the reasoner publishes on `sayso/<robot>/assessment`."""

    BLOBS: ClassVar[tuple[str, ...]] = ("overlay_jpeg",)

    observation_id: SafeId
    robot_id: SafeId
    context: Context
    captured_at: datetime
    assessment: Assessment
    source: Source
    caption: Text = ""
    region_caption: Text | None = None  # the salient crop's caption, when perception made one
    dispatch: bool = True
    final: bool = True  # False for a hybrid triage answer that an LLM answer may still refine
    overlay_jpeg: bytes | None = Field(default=None, exclude=True, repr=False)
    latency: Latency = Field(default_factory=Latency)
    images_sent: ImagesSent = []  # what a multimodal model was sent for this answer (sizes only)


def _rfc3339_text(value: object) -> object:
    """A time in a JSON request is RFC 3339 text (as the schema says), not a number read as a Unix time."""
    if value is not None and not isinstance(value, str | datetime):
        raise PydanticCustomError("datetime_type", "must be RFC 3339 text such as 2026-05-01T12:00:00Z")
    return value


def _json_integer(value: object) -> object:
    """A JSON integer (160 or 160.0, as JSON Schema reads them), never text or a boolean."""
    if isinstance(value, str | bool):
        raise PydanticCustomError("int_type", "must be a JSON integer, not text or a boolean")
    return value


class AssessmentRequest(Strict):
    """Body of `POST /v1/assessments`: a client that brings its own caption."""

    robot_id: SafeId
    zone: SafeId
    location_type: LocationType
    caption: Annotated[str, Field(min_length=1, max_length=2000)]
    # Strict: JSON numbers and booleans as the schema says (0 is not false, "3" is not 3).
    people_count: Annotated[int, BeforeValidator(_json_integer), Field(ge=0, le=100_000)] = 0
    vulnerable_present: StrictBool = False
    dispatch: StrictBool = False  # true or false only: "yes" must not dispatch by accident (422)
    # When the scene was seen (RFC 3339 with offset); default: when the request arrives. More than
    # SAYSO_MAX_CLOCK_AHEAD_S in the future is refused (400).
    captured_at: Annotated[datetime | None, BeforeValidator(_rfc3339_text)] = None

    def context(self) -> Context:
        return Context(
            location_type=self.location_type,
            zone=self.zone,
            people_count=self.people_count,
            vulnerable_present=self.vulnerable_present,
        )


class Decision(Strict):
    """The decision document of INTERFACES.md. The policy fields are checked on every construction,
    so a Decision that breaks Eq. 11-13 cannot exist, whatever produced it."""

    observation_id: SafeId
    robot_id: SafeId
    zone: SafeId
    location_type: LocationType
    people_count: Annotated[int, Field(ge=0)]
    vulnerable_present: bool
    hazard: HazardName
    hazard_detected: bool
    criticality_level: Level
    time_sensitivity: TimeSensitivity
    feasibility: Feasibility
    risk_score: RiskScore
    criticality: Level
    tone: Annotated[float, Field(ge=0, le=10), AfterValidator(_finite)]
    character: Character
    alarm: bool
    recipients: list[Recipient]
    message: MessageText
    rationale: Annotated[str, Field(max_length=1000)] = ""
    source: Source
    latency: Latency = Field(default_factory=Latency)
    captured_at: datetime = Field(default_factory=utcnow)
    decided_at: datetime = Field(default_factory=utcnow)
    incident_id: SafeId | None = None
    # The deliveries the dispatcher created with this decision (set by the dispatcher; empty when
    # nothing was sent): what `?wait=true` waits for before it returns the observation document.
    delivery_ids: Annotated[list[SafeId], Field(max_length=64)] = []
    # What this decision did not send, and why (cooldown, inhibited, silenced, not_configured): set by
    # the dispatcher, so a caller sees that e.g. no remote channel is configured.
    suppressed: Annotated[list[Suppression], Field(max_length=64)] = []
    # The images a multimodal model was sent to reach this decision (sizes, never bytes); empty when
    # no model saw a pixel.
    images_sent: ImagesSent = []

    @model_validator(mode="after")
    def _policy_holds(self) -> Decision:
        expected = policy.outcome_for(self.criticality, self.risk_score)
        problems = []
        if self.alarm != expected.alarm:
            problems.append(f"alarm must be {expected.alarm} for criticality {self.criticality}")
        if self.recipients != expected.recipients:
            problems.append(f"recipients must be {[r.value for r in expected.recipients]}")
        if self.character != expected.character:
            problems.append(f"character must be {expected.character.value}")
        if not policy.tone_in_band(self.tone, self.criticality):
            problems.append(f"tone {self.tone} is outside the {self.criticality} band")
        if policy.criticality_from_risk(self.risk_score) > self.criticality:
            problems.append("criticality may not be below the band of risk_score")
        if self.hazard_detected != (self.hazard != Hazard.NONE):
            problems.append("hazard_detected must be false exactly when hazard is 'none'")
        if problems:
            raise ValueError("decision breaks the policy: " + "; ".join(problems))
        return self


# ---------------------------------------------------------------------------------------------
# Deliveries and incidents
# ---------------------------------------------------------------------------------------------


class Delivery(Strict):
    delivery_id: SafeId = Field(default_factory=new_id)
    observation_id: SafeId
    incident_id: SafeId | None = None
    channel: Channel
    recipient: Recipient
    target: Annotated[str, Field(max_length=500)] = ""  # address or URL, never a secret
    status: DeliveryStatus = DeliveryStatus.PENDING
    attempts: Annotated[int, Field(ge=0)] = 0
    # `<incident or zone-robot-zone>:<observation>:e<n>:<channel>[:renotify:<k>]`: up to ~240 characters
    # with 64-character ids, so the bound leaves room (a longer key must never make a handler raise).
    idempotency_key: Annotated[str, Field(min_length=1, max_length=400)]
    last_error: Annotated[str, Field(max_length=1000)] | None = None
    created_at: datetime = Field(default_factory=utcnow)
    updated_at: datetime = Field(default_factory=utcnow)


class IncidentEvent(Strict):
    """One decision that touched an incident (Frigate's review item new / update / end)."""

    at: datetime
    kind: Literal["new", "update", "resolved"]
    observation_id: SafeId
    source: Source
    criticality: Level
    risk_score: RiskScore
    message: Annotated[str, Field(max_length=600)] = ""
    announced: bool = True  # False when the update was recorded but not re-announced


class Suppression(Strict):
    at: datetime
    reason: SuppressionReason
    observation_id: SafeId
    channel: Channel | None = None
    recipient: Recipient | None = None  # set for `not_configured`: the recipient nothing was routed to
    detail: Annotated[str, Field(max_length=500)] = ""


# An operator's name as the console and the API record it: printable text, no control characters.
AUTHOR_PATTERN = r"^[^\x00-\x1f\x7f]+$"
Author = Annotated[str, StringConstraints(strip_whitespace=True, min_length=1, max_length=64, pattern=AUTHOR_PATTERN)]
Comment = Annotated[str, Field(max_length=2000)]


class NoteKind(StrEnum):
    """What an operator did to an incident (the incident's `notes`)."""

    ACKNOWLEDGED = "acknowledged"
    RESOLVED = "resolved"
    NOTE = "note"


class IncidentNote(Strict):
    """One operator action on an incident, with who did it and what they said."""

    at: datetime
    kind: NoteKind
    author: str | None = None  # None: acknowledged through the API without a name
    comment: str = ""


class Incident(Strict):
    incident_id: SafeId
    robot_id: SafeId
    zone: SafeId
    hazard: HazardName
    criticality: Level  # the highest so far
    state: IncidentState
    opened_at: datetime
    updated_at: datetime
    history: list[IncidentEvent] = []
    deliveries: list[Delivery] = []
    suppressed: list[Suppression] = []
    notes: list[IncidentNote] = []  # acknowledgements, resolutions and notes, each with author and comment
    last_seen_at: datetime | None = None  # the latest sighting folded in (set in documents; None in events)


class OperatorAction(Strict):
    """Body of `POST /v1/incidents/{id}/ack` and `.../resolve` (both optional): who, and why."""

    author: Author | None = None
    comment: Comment = ""


class NoteRequest(Strict):
    """Body of `POST /v1/incidents/{id}/notes`."""

    author: Author
    comment: Annotated[str, StringConstraints(strip_whitespace=True, min_length=1, max_length=2000)]


class TestAlertRequest(Strict):
    """Body of `POST /v1/test-alerts`: the robot serving a zone says a test sentence on its speaker."""

    __test__ = False  # not a pytest test class, whatever its name

    robot_id: SafeId
    zone: SafeId
    author: Author | None = None


class DecisionRecord(Strict):
    """What the dispatcher answers to a zenoh get on `sayso/<robot>/decision?observation_id=ID[|ID...]`:
    the latest decision it stored for the observation, with that observation's deliveries as they
    stand. The edge and `POST /v1/assessments` ask for it when the broadcast did not reach them."""

    decision: Decision
    deliveries: Annotated[list[Delivery], Field(max_length=256)] = []


class SceneView(Strict):
    caption: str | None = None
    region_caption: str | None = None
    caption_error: str | None = None  # why no caption could be made (turn 2)


class DeliveryView(Strict):
    channel: Channel
    recipient: Recipient
    status: DeliveryStatus
    attempts: int


class ObservationDocument(Strict):
    """What `GET /v1/observations/{id}` returns."""

    observation_id: SafeId
    robot_id: SafeId
    zone: SafeId
    status: ObservationStatus
    heatmap_summary: HeatmapSummary | None = None
    scene: SceneView = Field(default_factory=SceneView)
    decision: Decision | None = None
    deliveries: list[DeliveryView] = []
    latency: Latency = Field(default_factory=Latency)
    error: str | None = None
    warnings: list[str] = []  # sentences: an unrecognised location_type, a superseded frame (turn 2)
    superseded_by: SafeId | None = None  # the newer frame whose captions decided this one
    images_sent: ImagesSent = []  # the images a multimodal model was sent for the decision (sizes only)


# ---------------------------------------------------------------------------------------------
# Nearby channels: what the dispatcher delivers to the robot (the edge serves and acks these)
# on `alert/speech`, `alert/visual`, `alarm` and `nav/hazard`. Added by the dispatcher.
# ---------------------------------------------------------------------------------------------


class SpeechAlert(Strict):
    """Spoken message m_t: the text and its espeak-ng WAV, rate and volume from the tone γ."""

    BLOBS: ClassVar[tuple[str, ...]] = ("wav",)

    observation_id: SafeId
    robot_id: SafeId
    zone: SafeId
    text: MessageText
    character: Character
    tone: Annotated[float, Field(ge=0, le=10), AfterValidator(_finite)]
    rate_wpm: Annotated[int, Field(ge=80, le=450)]
    volume: Annotated[int, Field(ge=0, le=200)]  # espeak-ng amplitude, 100 = normal
    wav: bytes = Field(default=b"", exclude=True, repr=False)  # empty when TTS is off
    format: Literal["wav"] = "wav"


class VisualAlert(Strict):
    """The robot's light / screen state for a zone; `active: false` clears it."""

    observation_id: SafeId | None = None
    robot_id: SafeId
    zone: SafeId
    criticality: Level
    character: Character
    color: Literal["green", "amber", "orange", "red"]
    pattern: Literal["off", "steady", "slow_blink", "fast_blink"]
    text: Annotated[str, Field(max_length=600)] = ""
    active: bool = True


class AlarmState(Strict):
    """The zone's alarm (Eq. 12): on for Medium and High, off when the zone reports no hazard."""

    observation_id: SafeId | None = None
    robot_id: SafeId
    zone: SafeId
    on: bool
    criticality: Level | None = None
    reason: Annotated[str, Field(max_length=300)] = ""


class NavHazard(Strict):
    """Tells the navigation stack to avoid a zone until a time (Algorithm 1), or that it may return."""

    observation_id: SafeId | None = None
    robot_id: SafeId
    zone: SafeId
    hazard: HazardName
    criticality: Level
    avoid_until: datetime
    active: bool = True


def _one_of_each(*names: str) -> list[JsonValue]:
    return [{"required": [n], "properties": {n: {"not": {"type": "null"}}}} for n in names]


class SilenceRequest(Strict):
    """Body of `POST /v1/silences`: mute deliveries matching all given matchers until an expiry.
    The schema says what the route checks: at least one matcher, and exactly one of ends_at or
    duration_s."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, json_schema_extra={"allOf": [
        {"anyOf": _one_of_each("robot_id", "zone", "hazard")},
        {"oneOf": _one_of_each("ends_at", "duration_s")},
    ]})

    robot_id: SafeId | None = None
    zone: SafeId | None = None
    hazard: HazardName | None = None
    ends_at: datetime | None = None  # give ends_at or duration_s
    duration_s: Annotated[float, Field(gt=0, le=30 * 86400), AfterValidator(_finite)] | None = None
    comment: Annotated[str, Field(max_length=500)] = ""


class Silence(Strict):
    silence_id: SafeId
    robot_id: SafeId | None = None
    zone: SafeId | None = None
    hazard: HazardName | None = None
    starts_at: datetime
    ends_at: datetime
    comment: str = ""

    def matches(self, robot_id: str, zone: str, hazard: str) -> bool:
        return (
            (self.robot_id is None or self.robot_id == robot_id)
            and (self.zone is None or self.zone == zone)
            and (self.hazard is None or self.hazard == hazard)
        )
