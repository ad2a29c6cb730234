"""Every Prometheus metric Sayso exports, in one module: prefix `sayso_`, seconds, histograms.

Services import the objects from here; nobody declares a metric anywhere else, so names, labels
and buckets stay consistent across the four services and the Grafana dashboard.
"""

from __future__ import annotations

from prometheus_client import Counter, Gauge, Histogram

# Stage latency of Eq. 14. Buckets span a tiny model on a CPU (ms) to a cloud LLM near T_max (20 s).
LATENCY_BUCKETS = (0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 5.0, 10.0, 15.0, 20.0, 30.0, 60.0)
STAGES = ("camera", "heatmap", "caption", "llm", "comm")

STAGE_SECONDS = Histogram(
    "sayso_stage_seconds",
    "Duration of one pipeline stage (Eq. 14): camera, heatmap, caption, llm, comm",
    ["stage"],
    buckets=LATENCY_BUCKETS,
)
TOTAL_SECONDS = Histogram(
    "sayso_total_seconds",
    "T_total: capture to first delivery of a decision (Eq. 14)",
    buckets=LATENCY_BUCKETS,
)
DECISIONS = Counter(
    "sayso_decisions_total", "Decisions made, by final criticality and reasoner", ["criticality", "source"]
)
FALLBACKS = Counter("sayso_fallbacks_total", "Decisions made by the T_max fallback", ["reason"])
DELIVERIES = Counter(
    "sayso_deliveries_total", "Delivery attempts, by channel and outcome", ["channel", "status"]
)
SUPPRESSIONS = Counter(
    "sayso_suppressions_total",
    "Deliveries not sent, by reason (cooldown, inhibited, silenced, shed, not_configured)",
    ["reason"],
)
QUEUE_DEPTH = Gauge("sayso_queue_depth", "Items waiting, by queue", ["queue"])
DEAD_LETTERS = Counter(
    "sayso_dead_letters_total",
    "Deliveries given up, by channel and reason (refused, window, attempts, resolved, superseded, shed, "
    "unroutable)",
    ["channel", "reason"],
)
RETRY_WAITING = Gauge(
    "sayso_delivery_retry_waiting", "Deliveries waiting for their next attempt time (backoff), by channel",
    ["channel"],
)
REDRIVES = Counter("sayso_delivery_redrives_total", "Dead letters re-driven with POST /v1/deliveries/{id}/retry",
                   ["channel"])
MODEL_READY = Gauge("sayso_model_ready", "1 when a model is loaded and serving, else 0", ["model"])
OBSERVATIONS = Counter("sayso_observations_total", "Observations by outcome at the edge", ["status"])
REJECTED = Counter("sayso_rejected_total", "Requests rejected, by HTTP status", ["status"])
ADMISSION = Counter(
    "sayso_admission_total",
    "HTTP admission by criticality (unknown: routes without one): admitted, shed_rate (429), shed_inflight (503), "
    "over_rate_admitted (a Medium or High past its client's rate limit, let in)",
    ["level", "outcome"],
)
AUTH_FAILURES = Counter(
    "sayso_auth_failures_total", "Failed authentications: missing, wrong, locked_out (429)", ["outcome"]
)
LLM_REQUESTS = Counter(
    "sayso_llm_requests_total",
    "LLM calls, by outcome and mode (llm: text only; vlm: with the frame and crop as images)",
    ["outcome", "mode"],
)
ASSESSMENTS = Counter("sayso_assessments_total", "Assessments produced, by reasoner", ["source"])
CAPTION_BATCH = Histogram(
    "sayso_caption_batch_size", "Images per captioning batch", buckets=(1, 2, 4, 8, 16, 32, 64)
)
PERCEPTION_DROPPED = Counter(
    "sayso_perception_dropped_total",
    "Observations perception acknowledged but published no scene for, by reason", ["reason"],
)
PERCEPTION_NO_CAPTION = Counter(
    "sayso_perception_no_caption_total",
    "Scenes published without a caption (scene.caption_error), by reason", ["reason"],
)
PERCEPTION_SUPERSEDED = Counter(
    "sayso_perception_superseded_total",
    "Queued captions given up for a newer frame from the same robot and zone (frame: its scene carries the "
    "newer frame's captions; region: its crop caption update is skipped)", ["what"],
)
PERCEPTION_REGION = Counter(
    "sayso_perception_region_total",
    "Salient-crop captions by outcome: sent as an update, or not sent (adds nothing to the frame's caption)",
    ["outcome"],
)
BUS_CONNECTED = Gauge("sayso_bus_connected", "1 while the zenoh session is open")
BUS_MESSAGES = Counter("sayso_bus_messages_total", "Bus messages, by topic and direction", ["topic", "direction"])
BUS_RETRIES = Counter("sayso_bus_retries_total", "Acknowledged publishes that had to be retried", ["topic"])
BUS_INVALID = Counter("sayso_bus_invalid_total", "Bus messages dropped as invalid", ["topic"])
BUS_DEAD = Counter(
    "sayso_bus_dead_messages_total",
    "Acked bus messages this receiver gave up on and stored as dead (handler_failed) or refused (invalid)",
    ["topic", "reason"],
)
BUS_REFUSED = Counter(
    "sayso_bus_refused_total",
    "Acked sends a receiver answered for good without handling them (dead, invalid): not sent again",
    ["topic", "reason"],
)
INCIDENTS = Counter("sayso_incidents_total", "Incident transitions", ["kind"])
ROS2_FRAMES = Counter(
    "sayso_ros2_frames_total",
    "ROS 2 camera samples at the edge, by outcome: accepted, superseded (a newer one arrived before the patrol "
    "rate allowed another), invalid (skipped: wrong encoding, truncated, too large), overloaded",
    ["outcome"],
)
ROS2_MESSAGES = Counter("sayso_ros2_messages_total", "ROS 2 messages the edge published, by topic", ["topic"])


def observe_stages(latency: object) -> None:
    """Record every stage of a `Latency` that ran (None stages are skipped)."""
    for stage in STAGES:
        value = getattr(latency, f"{stage}_s", None)
        if value is not None:
            STAGE_SECONDS.labels(stage=stage).observe(value)
