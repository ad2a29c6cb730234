"""What a person on duty does to incidents — acknowledge, resolve, add a note, look at what the robot
saw, send a test alert — checked once here for both the JSON API and the console, which only differ in
how they say no (`Refused`: a status and a sentence; JSON for the API, a page for the console)."""

from __future__ import annotations

from dataclasses import dataclass
from datetime import timedelta
from typing import Literal

from services.dispatcher.drill import TestAlertResult, send_test_alert
from services.dispatcher.engine import Dispatcher
from services.dispatcher.records import IncidentRow
from services.dispatcher.store import StoredDecision
from shared.contracts import (
    Channel,
    IncidentState,
    NoteRequest,
    OperatorAction,
    Silence,
    SilenceRequest,
    TestAlertRequest,
)
from shared.ids import new_id

ImageKind = Literal["frame", "overlay"]


class Refused(Exception):
    """The action cannot be done: the HTTP status, a sentence that says why, and the field it is about."""

    def __init__(self, status: int, message: str, field: str | None = None) -> None:
        super().__init__(message)
        self.status, self.message, self.field = status, message, field


def incident(d: Dispatcher, incident_id: str) -> IncidentRow:
    row = d.store.incident(incident_id)
    if row is None:
        raise Refused(404, f"No incident {incident_id!r}; list them with GET /v1/incidents.", "incident_id")
    return row


def acknowledge(d: Dispatcher, incident_id: str, action: OperatorAction) -> IncidentRow:
    row = incident(d, incident_id)
    if row.incident.state is IncidentState.RESOLVED:
        raise Refused(409, f"Incident {incident_id} is already resolved; there is nothing to acknowledge.",
                      "incident_id")
    if row.incident.state is IncidentState.ACKNOWLEDGED:
        return row  # a repeat ack changes nothing and announces nothing
    return d.acknowledge(row, action.author, action.comment)


def resolve(d: Dispatcher, incident_id: str, action: OperatorAction) -> IncidentRow:
    row = incident(d, incident_id)
    if row.incident.state is IncidentState.RESOLVED:
        return row  # already closed: nothing changes, nothing is announced
    return d.resolve(row, action.author, action.comment)


def add_note(d: Dispatcher, incident_id: str, note: NoteRequest) -> IncidentRow:
    return d.add_note(incident(d, incident_id), note.author, note.comment)


def add_silence(d: Dispatcher, body: SilenceRequest) -> Silence:
    """Mute what matches every given matcher until an expiry; checked as `POST /v1/silences` documents."""
    if body.robot_id is None and body.zone is None and body.hazard is None:
        raise Refused(400, "A silence needs at least one matcher: robot_id, zone or hazard.")
    if (body.ends_at is None) == (body.duration_s is None):
        raise Refused(400, "Give exactly one of ends_at (RFC 3339) or duration_s (seconds).", "ends_at")
    now = d.clock.now()
    if body.ends_at is not None:
        if body.ends_at.tzinfo is None:
            raise Refused(400, "ends_at needs a time zone offset, e.g. 2026-01-01T12:00:00Z.", "ends_at")
        if body.ends_at <= now:  # a duration > 0 always ends after now
            raise Refused(400, "ends_at is in the past; a silence must end in the future.", "ends_at")
        ends_at = body.ends_at
    else:
        assert body.duration_s is not None
        ends_at = now + timedelta(seconds=body.duration_s)
    silence = Silence(silence_id=new_id(), robot_id=body.robot_id, zone=body.zone, hazard=body.hazard,
                      starts_at=now, ends_at=ends_at, comment=body.comment)
    d.add_silence(silence)
    return silence


async def send_test(d: Dispatcher, request: TestAlertRequest) -> TestAlertResult:
    if Channel.SPEECH not in d.notifiers:
        raise Refused(409, "The speech channel is not configured here, so there is no robot speaker to test "
                           "(see GET /readyz).")
    return await send_test_alert(d.bus, d.synth, request.robot_id, request.zone,
                                 deadline_s=d.settings.delivery_timeout_s, author=request.author)


@dataclass(frozen=True)
class Pictures:
    """What the robot saw for an incident: the observations with a frame or an overlay, newest first."""

    decisions: list[StoredDecision]
    frames: set[str]  # observation ids with a stored frame

    @property
    def overlays(self) -> set[str]:
        return {s.decision.observation_id for s in self.decisions if s.has_overlay}

    def observations(self) -> list[str]:
        """Observation ids with a picture of either kind, newest first, each once."""
        seen: list[str] = []
        for s in reversed(self.decisions):
            oid = s.decision.observation_id
            if oid not in seen and (oid in self.frames or s.has_overlay):
                seen.append(oid)
        return seen

    def default(self) -> str | None:
        """The newest observation with both pictures, else the newest with either."""
        found = self.observations()
        both = [o for o in found if o in self.frames and o in self.overlays]
        return (both or found)[0] if found else None


def pictures(d: Dispatcher, incident_id: str) -> Pictures:
    decisions = d.store.incident_decisions(incident_id)
    seen = d.store.observations({s.decision.observation_id for s in decisions})
    return Pictures(decisions, {oid for oid, o in seen.items() if o.has_frame})


def image(d: Dispatcher, incident_id: str, kind: ImageKind, observation_id: str | None) -> tuple[bytes, str]:
    """(JPEG, observation id) of the frame or the Grad-CAM overlay of one of the incident's observations
    (by default the newest with a picture)."""
    incident(d, incident_id)
    found = pictures(d, incident_id)
    if observation_id is None:
        observation_id = found.default()
        if observation_id is None:
            raise Refused(404, f"Incident {incident_id} has no stored picture: its decisions came without a frame "
                               "or a Grad-CAM overlay (a caption-only assessment, or no CAM model loaded).")
    elif observation_id not in {s.decision.observation_id for s in found.decisions}:
        raise Refused(404, f"Observation {observation_id!r} is not one of incident {incident_id}'s; its "
                           "history lists them.", "observation_id")
    data = d.store.frame(observation_id) if kind == "frame" else d.store.overlay(observation_id)
    if data is None:
        what = ("frame (frames are kept for the observations that opened or announced the incident)"
                if kind == "frame" else "Grad-CAM overlay (the edge had no CAM model, or Grad-CAM failed)")
        raise Refused(404, f"Observation {observation_id} of incident {incident_id} has no stored {what}.",
                      "observation_id")
    return data, observation_id
