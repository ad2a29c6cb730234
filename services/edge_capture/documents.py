"""Observation documents: what `GET /v1/observations/{id}` shows, kept in memory, bounded.

Updated from the bus (scene, decision, delivery) for the observations this edge accepted.
Status: received → perceived → decided; failed when the hand-off gave up. A scene's revision 1 (the
salient crop's caption, sent when it can change the decision) updates the first one; a scene without a
caption carries `caption_error`, and a superseded frame's scene names the frame that took its place.
A decision always wins (a fallback decision may arrive while perception is still slow). `settled` wakes `?wait=true`;
`deliveries_settled` then tells it that the decision's deliveries have each reached `delivered`,
`dead_letter` or `retrying` (an attempt recorded).
"""

from __future__ import annotations

import asyncio
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass, field

from shared.contracts import (
    Decision,
    Delivery,
    DeliveryStatus,
    DeliveryView,
    HeatmapSummary,
    Latency,
    Observation,
    ObservationDocument,
    ObservationStatus,
    Scene,
    SceneView,
)


@dataclass
class Entry:
    observation_id: str
    robot_id: str
    zone: str
    status: ObservationStatus = ObservationStatus.RECEIVED
    heatmap_summary: HeatmapSummary | None = None
    scene: SceneView = field(default_factory=SceneView)
    decision: Decision | None = None
    deliveries: dict[str, Delivery] = field(default_factory=dict)
    latency: Latency = field(default_factory=Latency)
    error: str | None = None
    warnings: list[str] = field(default_factory=list)
    superseded_by: str | None = None
    scene_revision: int = -1  # the latest scene revision seen (-1: none yet)
    settled: asyncio.Event = field(default_factory=asyncio.Event)  # decided or failed
    # The decision's deliveries (its delivery_ids) are each delivered, dead-lettered or retrying.
    deliveries_settled: asyncio.Event = field(default_factory=asyncio.Event)
    scene_seen: asyncio.Event = field(default_factory=asyncio.Event)  # topics arrive in any order

    def document(self) -> ObservationDocument:
        latency = self.decision.latency if self.decision is not None else self.latency.with_total()
        if latency.comm_s is None and (comm := self.comm_s()) is not None:
            # Add T_comm to the decision's total rather than re-summing the stages: a T_max fallback's
            # total is the time waited since capture, which no stage accounts for.
            total = latency.total_s if latency.total_s is not None else latency.with_total().total_s
            latency = latency.model_copy(update={"comm_s": comm, "total_s": (total or 0.0) + comm})
        return ObservationDocument(
            observation_id=self.observation_id,
            robot_id=self.robot_id,
            zone=self.zone,
            status=self.status,
            heatmap_summary=self.heatmap_summary,
            scene=self.scene.model_copy(),
            decision=self.decision,
            deliveries=[
                DeliveryView(channel=d.channel, recipient=d.recipient, status=d.status, attempts=d.attempts)
                for d in sorted(self.deliveries.values(), key=lambda d: d.created_at)
            ],
            latency=latency,
            error=self.error,
            warnings=list(self.warnings),
            superseded_by=self.superseded_by,
            images_sent=list(self.decision.images_sent) if self.decision is not None else [],
        )

    def check_deliveries(self) -> None:
        """Set `deliveries_settled` once every delivery the decision names has left `pending`."""
        if self.decision is None:
            return
        known = self.deliveries
        if all(i in known and known[i].status is not DeliveryStatus.PENDING for i in self.decision.delivery_ids):
            self.deliveries_settled.set()
        else:
            self.deliveries_settled.clear()

    def comm_s(self) -> float | None:
        """T_comm: from the decision being stored to its first delivery, both stamps the dispatcher's own
        clock (a delivery is created when the decision is stored), so no clock skew between hosts."""
        delivered = [d for d in self.deliveries.values() if d.status is DeliveryStatus.DELIVERED]
        if not delivered:
            return None
        stored = min(d.created_at for d in self.deliveries.values())
        first = min(d.updated_at for d in delivered)
        return max(0.0, (first - stored).total_seconds())


class DocumentStore:
    """The last `capacity` observations' documents, oldest evicted first."""

    def __init__(self, capacity: int = 10_000) -> None:
        self.capacity = capacity
        self._entries: OrderedDict[str, Entry] = OrderedDict()
        self.added: list[Callable[[Entry], None]] = []  # told of each new document (catchup.py)

    def __len__(self) -> int:
        return len(self._entries)

    def __contains__(self, observation_id: object) -> bool:
        return observation_id in self._entries

    def add(self, obs: Observation, warnings: list[str] | None = None) -> Entry:
        entry = Entry(
            observation_id=obs.observation_id,
            robot_id=obs.robot_id,
            zone=obs.context.zone,
            heatmap_summary=obs.heatmap_summary,
            latency=obs.latency,
            warnings=list(warnings or []),
        )
        if obs.caption:
            entry.scene = SceneView(caption=obs.caption)
        self._entries[obs.observation_id] = entry
        for listener in self.added:
            listener(entry)
        while len(self._entries) > self.capacity:
            _, evicted = self._entries.popitem(last=False)
            evicted.settled.set()  # nobody may wait forever on a document that is gone
            evicted.deliveries_settled.set()
        return entry

    def get(self, observation_id: str) -> Entry | None:
        return self._entries.get(observation_id)

    # -- bus updates ------------------------------------------------------------------------------

    async def on_scene(self, scene: Scene, _key: str = "") -> None:
        entry = self._entries.get(scene.observation_id)
        if entry is None or scene.revision < entry.scene_revision:
            return  # an older revision arriving late changes nothing
        first = entry.scene_revision < 0
        entry.scene_revision = scene.revision
        entry.scene = SceneView(caption=scene.caption or None, region_caption=scene.region_caption,
                                caption_error=scene.caption_error)
        if first:  # T_caption is the time to the first scene: what the first decision waited for
            entry.latency = entry.latency.model_copy(update={"caption_s": scene.latency.caption_s})
        if scene.superseded_by and entry.superseded_by is None:
            entry.superseded_by = scene.superseded_by
            entry.warnings.append(
                f"perception was behind: the newer frame {scene.superseded_by} from the same robot and zone took "
                "this frame's place in the caption queue, so its captions (and decision) stand for this one")
        if entry.status is ObservationStatus.RECEIVED:
            entry.status = ObservationStatus.PERCEIVED
        entry.scene_seen.set()

    async def on_decision(self, decision: Decision, _key: str = "") -> None:
        entry = self._entries.get(decision.observation_id)
        if entry is None:
            return
        entry.decision = decision  # the latest wins: a late LLM answer supersedes a fallback
        entry.status = ObservationStatus.DECIDED
        entry.error = None
        entry.check_deliveries()
        entry.settled.set()

    async def on_delivery(self, delivery: Delivery, _key: str = "") -> None:
        entry = self._entries.get(delivery.observation_id)
        if entry is None:
            return
        known = entry.deliveries.get(delivery.delivery_id)
        if known is None or delivery.updated_at >= known.updated_at:
            entry.deliveries[delivery.delivery_id] = delivery
        entry.check_deliveries()

    # -- hand-off ---------------------------------------------------------------------------------

    def note_pending(self, observation_id: str, message: str) -> None:
        entry = self._entries.get(observation_id)
        if entry is not None and entry.status is ObservationStatus.RECEIVED:
            entry.error = message

    def note_acked(self, observation_id: str) -> None:
        entry = self._entries.get(observation_id)
        if entry is not None and entry.status is ObservationStatus.RECEIVED:
            entry.error = None

    def mark_failed(self, observation_id: str, message: str) -> None:
        entry = self._entries.get(observation_id)
        if entry is None or entry.status is ObservationStatus.DECIDED:
            return
        entry.status = ObservationStatus.FAILED
        entry.error = message
        entry.settled.set()
