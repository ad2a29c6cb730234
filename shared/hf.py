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
from collections.abc import Callable, Mapping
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


# ---------------------------------------------------------------------------------------------
# `sayso models pull`: the configured models into one directory an air-gapped site can copy
# ---------------------------------------------------------------------------------------------

# What `sayso models pull` leaves out of a repository: other frameworks' copies of the same weights.
PULL_IGNORE = ["*.h5", "*.msgpack", "*.onnx", "*.ot", "tf_model*", "flax_model*", "rust_model*", "coreml/*"]
MANIFEST = "sayso-models.json"


class PullError(RuntimeError):
    """`sayso models pull` cannot do what was asked: one sentence saying why and what to do."""


def cached_snapshot(source_dir: Path, repo_id: str) -> Path | None:
    """Where `repo_id` lies in `source_dir`: a directory `sayso models pull` wrote (DIR/<org>--<name>),
    or a Hugging Face cache (DIR/models--<org>--<name>/snapshots/<revision>, newest first; DIR may be
    the cache root or its `hub/`)."""
    pulled = source_dir / slug(repo_id)
    if (pulled / "config.json").is_file():
        return pulled
    for root in (source_dir, source_dir / "hub"):
        snapshots = root / f"models--{slug(repo_id)}" / "snapshots"
        if snapshots.is_dir():
            found = sorted((p for p in snapshots.iterdir() if (p / "config.json").is_file()),
                           key=lambda p: p.stat().st_mtime, reverse=True)
            if found:
                return found[0]
    return None


def copy_tree(source: Path, target: Path, what: str) -> int:
    """Copy `source` into `target` (symlinks of a HF cache followed), with a progress bar; the bytes."""
    import shutil

    from tqdm import tqdm

    files = [p for p in sorted(source.rglob("*")) if p.is_file() and not p.name.startswith(".")]
    total = sum(p.stat().st_size for p in files)
    target.mkdir(parents=True, exist_ok=True)
    with tqdm(total=total, unit="B", unit_scale=True, desc=what) as bar:
        for path in files:
            dest = target / path.relative_to(source)
            dest.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(path.resolve(), dest)
            bar.update(path.stat().st_size)
    return total


def pull_models(models: list[tuple[str, str]], dest: Path, *, source_dir: Path | None = None,
                say: Callable[[str], None] = print) -> list[tuple[str, str, Path]]:
    """Put each configured `(role, hub id)` under `dest/<org>--<name>`: from `source_dir` (another pull,
    or a Hugging Face cache) when given, else from the hub, which must answer. Returns what was written.
    Raises PullError (one sentence) when a model cannot be had."""
    import json

    wanted = [(role, repo) for role, repo in models if not looks_like_path(repo) and not Path(repo).exists()]
    if source_dir is None and wanted:
        if hub_offline():
            raise PullError("HF_HUB_OFFLINE is set, so the Hugging Face hub will not be contacted; unset it on a "
                            "machine with network, or pass --from DIR with a copy of the models")
        if (failure := probe_hub()) is not None:
            raise PullError(f"the Hugging Face hub ({hub_endpoint()}) is not reachable from this machine "
                            f"({failure}); run `sayso models pull --dir DIR` where it is and copy DIR here, or pass "
                            "--from DIR with a copy of the models (a pulled DIR or a Hugging Face cache)")
    dest.mkdir(parents=True, exist_ok=True)
    written: list[tuple[str, str, Path]] = []
    for role, repo in wanted:
        target = dest / slug(repo)
        if source_dir is not None:
            found = cached_snapshot(source_dir, repo)
            if found is None:
                raise PullError(f"{repo} ({role}) is not in {source_dir}: it holds neither {slug(repo)}/ (from "
                                f"`sayso models pull`) nor models--{slug(repo)}/snapshots/ (a Hugging Face cache)")
            copy_tree(found, target, f"{role}: {repo}")
        else:
            from huggingface_hub import snapshot_download

            say(f"{role}: downloading {repo} into {target}")
            try:
                snapshot_download(repo, local_dir=target, ignore_patterns=PULL_IGNORE)
            except Exception as exc:  # no such repository, gated, or the network went away mid-way
                first = str(exc).strip().splitlines()[0][:200] if str(exc).strip() else ""
                raise PullError(f"downloading {repo} ({role}) failed ({type(exc).__name__}: {first}); check the id "
                                "(SAYSO_CAPTIONER / SAYSO_CAM_MODEL) and the network, then run it again (finished "
                                "files are kept)") from exc
        if not (target / "config.json").is_file():
            raise PullError(f"{repo} ({role}) arrived without a config.json in {target}; it is not a model repository")
        written.append((role, repo, target))
    manifest = dest / MANIFEST
    known = json.loads(manifest.read_text()) if manifest.is_file() else {}
    known.update({repo: {"role": role, "dir": target.name} for role, repo, target in written})
    manifest.write_text(json.dumps(known, indent=2, sort_keys=True) + "\n")
    return written
