"""Hugging Face access, decided once per process.

- `HF_HUB_OFFLINE` has one parser here (`hub_offline`), the same one huggingface_hub uses, so every
  service reads `off` or `0` the same way.
- Whether the hub can be reached is decided by one short probe (`HubAccess.local_only`), run the first
  time a loader needs a hub id and shared by every loader after it. A host without network then loads
  from local files only: no loader sits through huggingface_hub's ≈ 24 s of retries per file, and the
  log says so in one line, with what to run.
- Where a configured id lives on disk: `SAYSO_MODELS_DIR/<org>--<name>` as `sayso models pull` writes
  it (`resolve_source`), else the id itself (the HF cache, or the hub).
- One lock around `from_pretrained` for the whole process (`MODEL_LOAD_LOCK`): transformers 5 builds
  models under a process-global "meta device" init context; in `sayso up` the edge (Grad-CAM),
  perception (BLIP) and reasoner (MiniLM) load in parallel threads, and one thread's context leaked
  into another's load ("Cannot copy out of meta tensor"). One load at a time costs only start-up time.
"""

from __future__ import annotations

import logging
import os
import threading
from collections.abc import Mapping
from pathlib import Path

log = logging.getLogger("sayso.models")

MODEL_LOAD_LOCK = threading.RLock()

# huggingface_hub.constants.ENV_VARS_TRUE_VALUES: what it takes for "on". Anything else ("0", "off",
# "false", "") is off, for huggingface_hub and for Sayso alike.
_TRUE = frozenset({"1", "ON", "YES", "TRUE"})
DEFAULT_ENDPOINT = "https://huggingface.co"
PROBE_TIMEOUT_S = 2.0
PULL_HINT = ("on a machine with network run `sayso models pull --dir DIR`, copy DIR here and set "
             "SAYSO_MODELS_DIR=DIR (README: \"Models on an offline machine\")")


def hub_offline(environ: Mapping[str, str] | None = None) -> bool:
    """HF_HUB_OFFLINE as huggingface_hub reads it: 1 / on / yes / true (any case) mean offline."""
    env = os.environ if environ is None else environ
    return env.get("HF_HUB_OFFLINE", "").strip().upper() in _TRUE


def hub_endpoint(environ: Mapping[str, str] | None = None) -> str:
    env = os.environ if environ is None else environ
    return (env.get("HF_ENDPOINT") or DEFAULT_ENDPOINT).rstrip("/")


def looks_like_path(source: str) -> bool:
    """A local path rather than a hub id such as `Salesforce/blip-image-captioning-base`."""
    return source.startswith(("/", ".", "~")) or "\\" in source or source.count("/") > 1


def slug(repo_id: str) -> str:
    """The directory name `sayso models pull` gives a hub id: `Salesforce/blip` → `Salesforce--blip`."""
    return repo_id.strip().strip("/").replace("/", "--")


def resolve_source(source: str, models_dir: Path | str | None) -> str:
    """A configured model → what to load: a local path as given; a hub id from `models_dir/<slug>` when
    `sayso models pull` put it there; otherwise the id (the local HF cache, or the hub)."""
    if looks_like_path(source) or Path(source).expanduser().exists() or not models_dir:
        return source
    pulled = Path(models_dir).expanduser() / slug(source)
    return str(pulled) if (pulled / "config.json").is_file() else source


def probe_hub(timeout_s: float = PROBE_TIMEOUT_S, endpoint: str | None = None) -> str | None:
    """None when the hub answers an HTTP request within `timeout_s`, else why not (one short sentence).
    One request, no retries: any HTTP status counts as reachable (a proxy's 403 is still a network)."""
    import httpx

    url = endpoint or hub_endpoint()
    try:
        httpx.head(f"{url}/api/models", timeout=timeout_s, follow_redirects=False)
    except httpx.HTTPError as exc:
        return f"{type(exc).__name__}: {str(exc).splitlines()[0][:120] if str(exc) else 'no answer'}"
    return None


class HubAccess:
    """The process's one decision about the hub: offline by HF_HUB_OFFLINE, else by one probe."""

    def __init__(self, timeout_s: float = PROBE_TIMEOUT_S) -> None:
        self.timeout_s = timeout_s
        self._lock = threading.Lock()
        self._decided = False
        self._local_only = False
        self.reason: str | None = None  # why models load from local files only

    def local_only(self) -> bool:
        """True when loaders must not contact the hub. Probes once, on first use; logs once."""
        with self._lock:
            if not self._decided:
                self._decide()
            return self._local_only

    def _decide(self) -> None:
        self._decided = True
        if hub_offline():
            self._local_only, self.reason = True, "HF_HUB_OFFLINE is set"
        elif (failure := probe_hub(self.timeout_s)) is not None:
            self._local_only = True
            self.reason = (f"the Hugging Face hub ({hub_endpoint()}) did not answer within {self.timeout_s:g} s "
                           f"({failure})")
        if self._local_only:
            log.warning("Models load from local files only: %s. To get weights %s.", self.reason, PULL_HINT)

    def reset(self, *, local_only: bool | None = None, reason: str | None = None) -> None:
        """For tests: forget the decision, or fix it."""
        with self._lock:
            self._decided = local_only is not None
            self._local_only = bool(local_only)
            self.reason = reason


HUB = HubAccess()


def local_files_only(source: str) -> bool:
    """What `from_pretrained(..., local_files_only=...)` should get for `source`: always for a local
    directory (nothing to fetch), else the process's hub decision (which may run the probe)."""
    if Path(source).expanduser().exists():
        return True
    return HUB.local_only()
