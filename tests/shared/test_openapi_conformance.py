"""The OpenAPI document is what the API does (issue #10, finding 8): schemathesis (4.x, every check)
against a real `sayso up` process, seeded and bounded, must find no 5xx and no conformance failure.

`GET /v1/events` is left out of the run (a stream that never ends); its media type is checked here.
What the schema cannot express is listed, with the reason, in `schemathesis.toml` beside this file.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest

from tests.conftest import REPO, free_port, wait_for_port

pytestmark = pytest.mark.slow

ST = Path(sys.executable).with_name("st")
CONFIG = Path(__file__).with_name("schemathesis.toml")
MAX_EXAMPLES = "25"  # per operation and phase: about 700 requests, ≈ 15 s here
SEED = "1"


@pytest.fixture(scope="module")
def up(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    tmp = tmp_path_factory.mktemp("openapi")
    port = free_port()
    env = {k: v for k, v in os.environ.items() if not k.startswith("SAYSO_")}
    env.update({"HF_HUB_OFFLINE": "1", "SAYSO_DB_PATH": str(tmp / "sayso.db"), "SAYSO_TTS": "none",
                "SAYSO_REASONER": "rules", "SAYSO_LOG_LEVEL": "WARNING",
                "SAYSO_RATE_LIMIT_PER_S": "10000", "SAYSO_RATE_LIMIT_BURST": "10000"})
    log = (tmp / "up.log").open("wb")
    proc = subprocess.Popen([sys.executable, "-m", "services.cli", "up", "--port", str(port)], cwd=REPO, env=env,
                            stdout=log, stderr=subprocess.STDOUT)
    try:
        wait_for_port(port, timeout=60)
        yield f"http://127.0.0.1:{port}"
    finally:
        proc.terminate()
        proc.wait(20)
        log.close()


def test_sse_route_documents_its_media_type(up: str) -> None:
    schema = httpx.get(f"{up}/openapi.json").json()
    events = schema["paths"]["/v1/events"]["get"]["responses"]["200"]["content"]
    assert list(events) == ["text/event-stream"]
    for path, operations in schema["paths"].items():  # one error model, every status, every route
        for method, operation in operations.items():
            if path.startswith("/v1/"):
                for status in ("400", "401", "404", "413", "415", "422", "429", "503"):
                    ref = operation["responses"][status]["content"]["application/json"]["schema"]["$ref"]
                    assert ref.endswith("/ErrorBody"), (method, path, status)


def test_deeply_nested_json_gets_a_clear_422(up: str) -> None:
    body = "[" * 30_000 + "]" * 30_000
    r = httpx.post(f"{up}/v1/assessments", content=body, headers={"Content-Type": "application/json"})
    assert r.status_code == 422 and "nested too deeply" in r.json()["detail"] and "multipart" not in r.text


@pytest.mark.skipif(not ST.exists() and shutil.which("st") is None, reason="schemathesis (dev extra) not installed")
def test_schemathesis_finds_no_server_error_and_no_conformance_failure(up: str, tmp_path: Path) -> None:
    st = str(ST) if ST.exists() else "st"
    out = subprocess.run(
        [st, "--config-file", str(CONFIG), "run", f"{up}/openapi.json", "--checks", "all",
         "--exclude-path", "/v1/events", "--max-examples", MAX_EXAMPLES, "--seed", SEED, "--workers", "2",
         "--request-timeout", "25", "--no-color"],
        cwd=tmp_path, capture_output=True, text=True, timeout=300,
    )
    failures = [line.strip() for line in out.stdout.splitlines() if line.strip().startswith("- ST")]
    assert not failures, f"schemathesis found {len(failures)} failures:\n{out.stdout[-6000:]}"
    assert "generated" in out.stdout and "Server error" not in out.stdout, out.stdout[-3000:]
    # schemathesis 4.32 itself can crash generating one case ("Runtime Error": a SystemError in Python's
    # AST recursion check); that is the tool's error, not the API's, so it fails the run only with a failure.
    assert out.returncode == 0 or "Runtime Error" in out.stdout, out.stdout[-3000:]
