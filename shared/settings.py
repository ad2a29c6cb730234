"""All configuration, in one place: environment variables with the prefix `SAYSO_`.

Every service reads the same `Settings`; `docs/configuration.md` lists them. Secrets are `SecretStr`
so they never appear in logs, reprs or responses.
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import lru_cache
from pathlib import Path
from types import MappingProxyType
from typing import Literal

from pydantic import Field, SecretStr, field_validator
from pydantic_settings import BaseSettings, SettingsConfigDict

from shared.contracts import Channel, Language
from shared.keyvalues import parse_key_values
from shared.languages import Languages, check_language, parse_zone_languages

ZenohMode = Literal["peer", "client", "router"]
ReasonerName = Literal["hybrid", "llm", "vlm", "semantic", "rules", "baseline"]


class Settings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="SAYSO_", extra="ignore", env_nested_delimiter=None)

    # --- latency budget (Eq. 14) ----------------------------------------------------------------
    t_max_s: float = Field(20.0, gt=0, le=86400, description="Latency budget T_max from capture to delivery")

    # --- HTTP ------------------------------------------------------------------------------------
    host: str = "127.0.0.1"
    port: int = Field(8080, ge=0, le=65535)
    api_token: SecretStr | None = None
    rate_limit_per_s: float = Field(20.0, gt=0, description="Requests per second per client address")
    rate_limit_burst: int = Field(40, ge=1)
    max_inflight: int = Field(32, ge=1, description="Requests in progress before 503")
    inflight_reserved: int = Field(
        8, ge=0, description="Slots beyond SAYSO_MAX_INFLIGHT that only Medium and High assessments may take"
    )
    auth_failures_burst: int = Field(10, ge=1, description="Failed authentications per client address before 429")
    auth_failures_per_s: float = Field(
        0.1, gt=0, description="After the burst, one more failed authentication allowed per 1/this seconds"
    )
    max_clock_ahead_s: float = Field(
        300.0, ge=0, description="A captured_at further than this in the future is refused (400)"
    )
    max_event_streams: int = Field(
        64, ge=1, description="Open GET /v1/events streams before 503 (they do not count against max_inflight)"
    )
    max_body_bytes: int = Field(
        64 * 1024, ge=1024, description="Largest JSON request body, counted as it streams in (413 beyond)"
    )

    # --- Zenoh -----------------------------------------------------------------------------------
    zenoh_mode: ZenohMode = "peer"
    zenoh_connect: str = Field("", description="Comma-separated endpoints, e.g. tcp/zenoh:7447")
    zenoh_listen: str = Field("", description="Comma-separated endpoints to listen on")
    zenoh_multicast_scouting: bool = False
    zenoh_retry_ms: int = Field(100, ge=10, description="First reconnect delay (zenoh default 1000)")
    zenoh_retry_max_ms: int = Field(500, ge=10, description="Longest reconnect delay (zenoh: 4000)")
    zenoh_config_file: Path | None = None
    ack_timeout_s: float = Field(1.0, gt=0, description="Wait for one acknowledgement before retrying")
    bus_handler_attempts: int = Field(
        3, ge=1, le=100, description="A bus handler that fails this often for one message: it is stored as dead"
    )
    bus_handler_timeout_s: float = Field(
        5.0, gt=0, description="One bus handler run past this counts as a failed attempt"
    )
    replica_id: str = Field(
        "", pattern=r"^[A-Za-z0-9_-]{0,64}$",
        description="This process as a replica of its stage (liveliness token sayso/@replicas/<stage>/<id>); empty: "
        "<host>-<pid>-<random>, new at every start",
    )
    bus_custody_s: float = Field(
        300.0, gt=0, description="Keep an acknowledged hand-off this long, to re-send it if its replica dies first"
    )
    bus_dead_path: Path | None = Field(
        None, description="SQLite file of this process's dead bus messages; default: sayso-bus-dead.db beside "
        "SAYSO_DB_PATH"
    )

    # --- models ----------------------------------------------------------------------------------
    captioner: str = "Salesforce/blip-image-captioning-base"
    cam_model: str | None = Field(
        None,
        description="Image classifier for Grad-CAM: efficientnet-lite0 (the packaged ImageNet weights), an HF id or a "
        "local path; unset: efficientnet-lite0 when the cam extra is installed, else microsoft/resnet-18",
    )
    models_dir: Path | None = Field(
        None, description="Where `sayso models pull` put the models: a configured hub id loads from DIR/<org>--<name>"
    )
    embedder: str = "all-MiniLM-L6-v2"
    device: Literal["auto", "cpu", "cuda"] = "auto"
    caption_max_tokens: int = Field(30, ge=1, le=200)
    caption_batch_size: int = Field(8, ge=1, le=64)
    caption_batch_wait_ms: float = Field(20.0, ge=0)
    caption_queue_max: int = Field(
        64, ge=1, description="Observations perception holds (acked, not yet published) before refusing"
    )
    caption_threads: int = Field(0, ge=0, description="torch threads for BLIP (its own worker thread); 0: default")
    caption_grace_s: float = Field(
        0.5, ge=0, le=10,
        description="How long a frame without a client caption waits for a captioner still loading before "
        "its scene goes out with caption_error (the reasoner then decides on object hints)",
    )
    caption_region: Literal["update", "with_frame"] = Field(
        "update",
        description="update: the frame's caption decides first and the salient crop's caption follows as an update "
        "when it can change the decision; with_frame: both captions before the first scene (one decision, later)",
    )
    caption_skip_for_vlm: bool | None = Field(
        None,
        description="Skip BLIP for a frame whose images go to a multimodal model (the paper's 5 s path); unset: "
        "skip only when SAYSO_REASONER=vlm (hybrid's rules triage reads the caption)",
    )
    caption_quantize: Literal["int8-bf16", "int8", "none"] = Field(
        "int8-bf16",
        description="BLIP on a CPU: int8-bf16 (decoder linear layers int8, vision encoder bf16 where the CPU has "
        "native bf16, else int8), int8 (every linear layer, dynamic quantisation), or none (fp32); docs/perception.md",
    )
    perception_robots: str = Field(
        "", description="Robot ids or id patterns (ward3-$*) this perception serves, comma-separated; empty: all"
    )
    cam_threshold: float = Field(0.5, gt=0, lt=1, description="Attention share threshold")
    cam_threads: int = Field(0, ge=0, description="torch threads (process-wide) for the edge; 0: default")

    # --- edge intake -----------------------------------------------------------------------------
    max_image_bytes: int = Field(10 * 1024 * 1024, ge=1)
    max_image_pixels: int = Field(40_000_000, ge=1)
    min_image_side: int = Field(16, ge=1)
    model_image_side: int = Field(224, ge=32)
    edge_max_side: int = Field(1280, ge=32, description="Longest side of the JPEG the edge publishes")
    edge_robots: str = Field("", description="Robots whose nearby alerts this edge serves; empty: all")
    edge_documents_max: int = Field(10_000, ge=1, description="Observation documents kept in memory")
    edge_pending_max: int = Field(256, ge=1, description="Observations awaiting a bus ack before 503")
    edge_handoff_s: float = Field(300.0, gt=0, description="Retry an unacknowledged observation this long")
    edge_catchup_s: float = Field(
        600.0, ge=0, description="Ask the dispatcher for a decision or delivery outcome the edge missed, this long"
    )
    edge_wait_deliveries_s: float = Field(
        2.0, ge=0, description="?wait=true: after the decision, wait this long for its deliveries to settle"
    )

    # --- ROS 2 (`sayso serve edge --source ros2:/TOPIC`; docs/ros2.md) -------------------------
    ros2_transport: Literal["bridge", "rmw_zenoh"] = Field(
        "bridge", description="How ROS 2 reaches Zenoh: zenoh-bridge-ros2dds key mapping, or rmw_zenoh's own keys"
    )
    ros2_namespace: str = Field(
        "", description="The robot's ROS 2 namespace (the bridge's --namespace); empty: the ROS 2 config's, else /"
    )
    ros2_domain_id: int = Field(0, ge=0, le=232, description="ROS_DOMAIN_ID, the first chunk of rmw_zenoh keys")
    ros2_distro: Literal["humble", "jazzy", "kilted"] = Field(
        "humble", description="Message definitions, and rmw_zenoh type hashes (none on humble)"
    )
    ros2_config: Path | None = Field(
        None, description="The robot's ROS 2 config (YAML or JSON): namespace, zone, location type, site map"
    )
    ros2_zenoh_connect: str = Field(
        "", description="Endpoints of the bridge or rmw_zenoh router; empty (and no listen): SAYSO_ZENOH_CONNECT"
    )
    ros2_zenoh_listen: str = Field("", description="Endpoints the ROS 2 session listens on (a bridge connects here)")

    # --- reasoner --------------------------------------------------------------------------------
    reasoner: ReasonerName | None = Field(
        None, description="Default: hybrid when an LLM is configured, else the best local reasoner"
    )
    llm_base_url: str | None = None
    llm_model: str = "gpt-4o-mini"
    llm_api_key: SecretStr | None = None
    llm_timeout_s: float = Field(15.0, gt=0)
    llm_max_retries: int = Field(3, ge=0)
    llm_structured_output: bool = True
    llm_gguf: str | None = Field(None, description="A local GGUF model run in-process by llama.cpp (xllamacpp)")
    llm_threads: int = Field(0, ge=0, description="CPU threads for the local GGUF model; 0: all cores but one")
    llm_vision: bool = Field(
        False,
        description="The LLM sees the frame and the salient crop as images (OpenAI-compatible image_url parts, "
        "base64 JPEG data URLs); perception attaches them to the scene. Set it for perception and the reasoner",
    )
    llm_vision_model: str | None = Field(
        None, description="A separate multimodal model for the image requests (turns vision on); unset: SAYSO_LLM_MODEL"
    )
    llm_vision_base_url: str | None = Field(
        None, description="Its OpenAI-compatible base URL (with /v1); unset: SAYSO_LLM_BASE_URL"
    )
    llm_vision_api_key: SecretStr | None = Field(None, description="Its API key; unset: SAYSO_LLM_API_KEY")
    llm_image_max_side: int = Field(
        768, ge=64, le=4096, description="Longest side, in pixels, of each image sent to a multimodal model"
    )
    llm_image_max_bytes: int = Field(
        256 * 1024, ge=8 * 1024, le=20 * 1024 * 1024,
        description="Largest JPEG, in bytes before base64, of each image sent to a multimodal model",
    )

    # --- dispatcher ------------------------------------------------------------------------------
    db_path: Path = Path("sayso.db")
    db_url: SecretStr | None = Field(
        None, description="postgresql://user:password@host:5432/db: incidents, decisions and the outbox in "
        "PostgreSQL, shared by several dispatchers; unset: SQLite at SAYSO_DB_PATH",
    )
    db_lease_s: float = Field(
        10.0, gt=0, le=3600, description="A dispatcher's lease on the deliveries it sends; a killed dispatcher's "
        "are taken over by another once it runs out",
    )
    cooldown_s: float = Field(120.0, ge=0, le=30 * 86400, description="Repeats inside this fold into the incident")
    renotify_s: float = Field(300.0, gt=0, le=30 * 86400, description="Re-notify an unacknowledged High after this")
    resolve_after_s: float = Field(
        600.0, gt=0, le=30 * 86400, description="Resolve an incident not seen for this long"
    )
    persistence_file: Path | None = Field(
        None, description="YAML: per-hazard windows (seen again past it: escalate one level; not seen for it: "
                          "resolve), what counts as worsening, who hears 'resolved' (docs/incidents.md); "
                          "unset: the packaged default")
    oncall_file: Path | None = Field(
        None, description="YAML: on-call escalation chains per recipient group, steps by minutes "
                          "unacknowledged (docs/incidents.md); unset: no chains")
    quiet_hours_file: Path | None = Field(
        None, description="YAML: quiet-hours schedules (weekdays, times, time zone, zones) muting chosen "
                          "channels for chosen levels (docs/incidents.md); unset: none")
    queue_max: int = Field(1000, ge=1, description="Due deliveries waiting for a worker before Low is shed")
    delivery_attempts: int | None = Field(
        None, ge=1, description="Give up after this many attempts; unset: retry until the retry window ends"
    )
    delivery_backoff_s: float = Field(
        0.5, gt=0, le=3600, description="First retry delay; doubled per failed attempt, with jitter"
    )
    delivery_backoff_max_s: float = Field(60.0, gt=0, le=86400, description="Longest delay between two attempts")
    delivery_retry_window_s: float = Field(
        86400.0, gt=0, le=30 * 86400,
        description="How long a delivery is retried after it was created (its incident resolving by a "
                    "no-hazard report ends it sooner)",
    )
    delivery_retry_windows: str = Field(
        "", description="Per-channel retry windows in seconds, e.g. speech=600,email=172800; "
                        "channels not named use SAYSO_DELIVERY_RETRY_WINDOW_S",
    )
    nav_avoid_s: float = Field(300.0, gt=0, le=30 * 86400, description="How long navigation avoids a hazard zone")
    smtp_host: str | None = None
    smtp_port: int = 25
    smtp_username: str | None = None
    smtp_password: SecretStr | None = None
    smtp_starttls: bool = False
    email_from: str = "sayso@localhost"
    email_remote_to: str = ""
    email_coordination_to: str = ""
    webhook_remote_url: str | None = None
    webhook_secret: SecretStr | None = Field(
        None, description="Sign each webhook body with HMAC-SHA256 (X-Sayso-Signature); unset: unsigned"
    )
    coordination_url: str | None = None
    cap_sender: str = "sayso@localhost"
    tts: Literal["espeak-ng", "none"] = "espeak-ng"
    tts_voice: str = "en"
    delivery_timeout_s: float = Field(5.0, gt=0, le=3600, description="One delivery attempt's time limit")
    dispatch_workers: int = Field(2, ge=1, le=64, description="Concurrent sends per channel")
    db_sync_full: bool = Field(False, description="fsync every outbox commit (power-loss safe)")

    # --- languages and replies (docs/incidents.md) --------------------------------------------
    language: Language = Field(
        "en", description="The site's language for messages, speech (espeak-ng voice), mail and CAP: en, es, fr or de"
    )
    zone_languages: str = Field(
        "", description="Zones that speak another language, e.g. lobby=es,kitchen=fr; zones not named use "
                        "SAYSO_LANGUAGE"
    )
    reply_timeout_s: float = Field(
        60.0, gt=0, le=86400,
        description="How long the robot waits for an answer to its question before the silence escalates",
    )
    reply_silence_hazards: str = Field(
        "person_down,distress",
        description="Hazards whose unanswered question escalates (comma-separated); for other asking incidents "
                    "silence changes nothing",
    )

    # --- operator console (GET /console; docs/console.md) ------------------------------------
    console_readonly: bool = Field(
        False, description="Show the console without any action (acknowledge, resolve, notes, silences, tests): "
                           "for a wall screen"
    )
    console_session_s: float = Field(
        43200.0, gt=0, le=30 * 86400,
        description="How long a console login lasts (with SAYSO_API_TOKEN), in seconds; the cookie also ends "
                    "with the browser session",
    )

    # --- logging ---------------------------------------------------------------------------------
    log_level: str = "INFO"

    @property
    def vision(self) -> bool:
        """Whether a multimodal model reads the frames: perception then attaches them to the scenes (not
        for a reasoner that reads no pixels: rules, semantic, baseline)."""
        if self.reasoner in ("rules", "semantic", "baseline"):
            return False
        return self.llm_vision or self.llm_vision_model is not None or self.llm_vision_base_url is not None \
            or self.reasoner == "vlm"

    @property
    def skip_caption_for_vision(self) -> bool:
        """Whether perception skips BLIP for frames a multimodal model reads."""
        if not self.vision:
            return False
        return self.caption_skip_for_vlm if self.caption_skip_for_vlm is not None else self.reasoner == "vlm"

    @field_validator("language", mode="before")
    @classmethod
    def _check_language(cls, value: object) -> object:
        return check_language(value) if isinstance(value, str) else value

    @field_validator("zone_languages")
    @classmethod
    def _check_zone_languages(cls, value: str) -> str:
        parse_zone_languages(value)
        return value

    @property
    def languages(self) -> Languages:
        """Which language each zone speaks."""
        return Languages.of(self.language, self.zone_languages)

    @property
    def silence_hazards(self) -> frozenset[str]:
        return frozenset(h.strip() for h in self.reply_silence_hazards.split(",") if h.strip())

    @field_validator("delivery_retry_windows")
    @classmethod
    def _check_retry_windows(cls, value: str) -> str:
        parse_retry_windows(value)
        return value

    @field_validator("db_url")
    @classmethod
    def _check_db_url(cls, value: SecretStr | None) -> SecretStr | None:
        # Anything else would be taken for a SQLite path by the store; say so instead.
        if value is None or not value.get_secret_value():
            return None  # SAYSO_DB_URL= (empty): unset
        if not value.get_secret_value().startswith(("postgresql://", "postgres://")):
            raise ValueError("SAYSO_DB_URL must be a PostgreSQL URL, postgresql://user:password@host:5432/db "
                             "(for SQLite, leave it unset and set SAYSO_DB_PATH)")
        return value

    @property
    def retry_windows(self) -> Mapping[str, float]:
        """SAYSO_DELIVERY_RETRY_WINDOWS by channel name, parsed once per value (checked at start-up)."""
        return _retry_windows(self.delivery_retry_windows)

    def retry_window_s(self, channel: str) -> float:
        """The retry window of one channel: its entry in SAYSO_DELIVERY_RETRY_WINDOWS, else the default."""
        return self.retry_windows.get(channel, self.delivery_retry_window_s)


CHANNEL_NAMES = tuple(c.value for c in Channel)
MAX_RETRY_WINDOW_S = 30 * 86400


def _retry_window(channel: str, seconds: str) -> tuple[str, float]:
    if channel not in CHANNEL_NAMES:
        raise ValueError(f"{channel!r} is not a channel; CHANNEL is one of {', '.join(CHANNEL_NAMES)}")
    try:
        window = float(seconds)
    except ValueError:
        raise ValueError(f"{seconds!r} is not a number of seconds") from None
    if not 0 < window <= MAX_RETRY_WINDOW_S:  # also refuses NaN and infinity
        raise ValueError(f"a retry window is more than 0 and at most {MAX_RETRY_WINDOW_S} s")
    return channel, window


def parse_retry_windows(value: str) -> dict[str, float]:
    """`speech=600,email=172800` → {"speech": 600.0, "email": 172800.0}; a sentence for anything else."""
    return parse_key_values(value, "SAYSO_DELIVERY_RETRY_WINDOWS",
                            "CHANNEL=SECONDS (e.g. speech=600,email=172800)", _retry_window)


@lru_cache(maxsize=16)
def _retry_windows(value: str) -> Mapping[str, float]:
    # Keyed by the value, not kept on the Settings: `model_copy(update=...)` copies an instance's cache
    # without validating again, so a cached_property would go on answering for the old value.
    return MappingProxyType(parse_retry_windows(value))


@lru_cache(maxsize=1)
def get_settings() -> Settings:
    """The process-wide settings, read once from the environment."""
    return Settings()
