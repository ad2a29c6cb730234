"""docker-compose.yml, the Dockerfiles and the container healthcheck agree with the code they deploy.

No Docker engine is needed: the compose file is parsed with PyYAML and cross-checked against
`services.cli` (commands, ports), `shared.settings` (every SAYSO_* variable) and prometheus.yml; when the
`docker-compose` binary exists (CI installs it with apt), `docker-compose config` validates it too.
The healthcheck script runs for real against a Sayso app served on loopback.
"""

from __future__ import annotations

import importlib.metadata
import os
import re
import shutil
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
import uvicorn
import yaml
from fastapi import APIRouter

from services.cli import SERVICE_PORTS, SERVICES
from shared.http import Problem, build_app
from shared.settings import Settings

REPO = Path(__file__).resolve().parents[2]
COMPOSE_FILE = REPO / "docker-compose.yml"
CUDA_OVERLAY = REPO / "docker" / "compose.cuda.yml"
TLS_OVERLAY = REPO / "docker" / "compose.tls.yml"
HEALTHCHECK = REPO / "docker" / "healthcheck.py"
THIRD_PARTY = {"zenoh", "prometheus", "grafana", "mailpit", "ros2-bridge", "llm"}
ROS2_PROFILE = {"ros2-bridge", "edge-ros2"}  # started only with `--profile ros2`
LLM_PROFILE = {"llm"}  # started only with `--profile llm`
# Variables that are not Sayso settings but are meant for the libraries underneath.
NON_SAYSO_ENV = {"HF_HOME", "HF_HUB_OFFLINE"}
SECRETS = {"SAYSO_API_TOKEN", "SAYSO_LLM_API_KEY", "SAYSO_LLM_VISION_API_KEY", "SAYSO_SMTP_PASSWORD"}


def load_compose() -> dict[str, Any]:
    data: dict[str, Any] = yaml.safe_load(COMPOSE_FILE.read_text())
    return data


@pytest.fixture(scope="module")
def compose() -> dict[str, Any]:
    return load_compose()


def env_of(service: dict[str, Any]) -> dict[str, Any]:
    env = service.get("environment", {})
    assert isinstance(env, dict), "write environment as a mapping so anchors can merge"
    return env


def container_ports(service: dict[str, Any]) -> list[int]:
    """The container side of each `ports:` entry ("ADDR:HOST:CONTAINER[/proto]")."""
    return [int(str(p).split(":")[-1].split("/")[0]) for p in service.get("ports", [])]


# ---------------------------------------------------------------------------------------------------
# Structure
# ---------------------------------------------------------------------------------------------------


def test_the_stack_has_the_router_four_services_and_the_observability_parts(compose: dict[str, Any]) -> None:
    assert set(compose["services"]) == {*SERVICES, *THIRD_PARTY, *ROS2_PROFILE}
    assert {n for n, s in compose["services"].items() if s.get("profiles")} == ROS2_PROFILE | LLM_PROFILE
    # docker-compose v1 rejects a top-level `name:`; `version:` is obsolete in v2.
    assert "name" not in compose and "version" not in compose


def test_zenoh_router_image_is_pinned_to_the_python_package_version(compose: dict[str, Any]) -> None:
    image = compose["services"]["zenoh"]["image"]
    assert image == f"eclipse/zenoh:{importlib.metadata.version('eclipse-zenoh')}"
    assert compose["services"]["zenoh"]["command"] == ["-c", "/etc/zenoh/router.json5"]
    assert any(str(p).endswith(":7447:7447/tcp") for p in compose["services"]["zenoh"]["ports"])


def test_every_third_party_image_has_an_explicit_version(compose: dict[str, Any]) -> None:
    for name in THIRD_PARTY:
        image = compose["services"][name]["image"]
        repo, _, tag = image.rpartition(":")
        assert repo and tag and tag != "latest" and re.search(r"\d", tag), f"{name}: pin {image!r}"


@pytest.mark.parametrize("name", SERVICES)
def test_each_sayso_service_runs_its_command_on_its_port(compose: dict[str, Any], name: str) -> None:
    service = compose["services"][name]
    port = SERVICE_PORTS[name]
    assert service["command"] == ["serve", name, "--port", str(port)]
    env = env_of(service)
    # The healthcheck script reads SAYSO_PORT: it must be the port the command serves on.
    assert env["SAYSO_PORT"] == str(port)
    assert container_ports(service) == [port]
    assert env["SAYSO_HOST"] == "0.0.0.0"
    assert env["SAYSO_ZENOH_MODE"] == "client"
    assert env["SAYSO_ZENOH_CONNECT"] == "tcp/zenoh:7447"
    assert "zenoh" in service["depends_on"]
    assert service["healthcheck"]["test"] == ["CMD", "sayso-healthcheck", "/readyz"]
    assert service["build"]["dockerfile"] == "Dockerfile"


def test_all_four_services_share_one_image(compose: dict[str, Any]) -> None:
    images = {compose["services"][name]["image"] for name in SERVICES}
    assert len(images) == 1


@pytest.mark.parametrize("name", SERVICES)
def test_every_sayso_variable_is_a_real_setting(compose: dict[str, Any], name: str) -> None:
    fields = set(Settings.model_fields)
    for var in env_of(compose["services"][name]):
        if var in NON_SAYSO_ENV:
            continue
        assert var.startswith("SAYSO_"), f"{name}: {var} is neither a Sayso setting nor a known library variable"
        assert var.removeprefix("SAYSO_").lower() in fields, f"{name}: {var} is not in shared/settings.py"


@pytest.mark.parametrize("name", SERVICES)
def test_secrets_are_passed_through_never_written_down(compose: dict[str, Any], name: str) -> None:
    env = env_of(compose["services"][name])
    for var in SECRETS & set(env):
        # `VAR:` with no value: taken from the shell or .env when set there, otherwise left unset.
        assert env[var] is None, f"{name}: {var} must not carry a value in the compose file"


def test_host_ports_bind_to_loopback_unless_told_otherwise(compose: dict[str, Any]) -> None:
    for name, service in compose["services"].items():
        for entry in service.get("ports", []):
            assert str(entry).startswith("${SAYSO_PUBLISH_ADDR:-127.0.0.1}:"), f"{name}: {entry}"


def test_dispatcher_keeps_its_database_on_a_volume_and_mails_mailpit(compose: dict[str, Any]) -> None:
    dispatcher = compose["services"]["dispatcher"]
    env = env_of(dispatcher)
    db_path = Path(env["SAYSO_DB_PATH"])
    mounts = {m.split(":")[1]: m.split(":")[0] for m in dispatcher["volumes"]}
    assert str(db_path.parent) in mounts and mounts[str(db_path.parent)] in compose["volumes"]
    assert env["SAYSO_SMTP_HOST"] == "${SAYSO_SMTP_HOST:-mailpit}"
    assert env["SAYSO_SMTP_PORT"] == "${SAYSO_SMTP_PORT:-1025}"
    assert "mailpit" in dispatcher["depends_on"]
    assert compose["services"]["mailpit"]["image"].startswith("axllent/mailpit:")


@pytest.mark.parametrize("name", ["edge", "perception"])
def test_model_services_cache_weights_on_a_volume_at_hf_home(compose: dict[str, Any], name: str) -> None:
    service = compose["services"][name]
    hf_home = env_of(service)["HF_HOME"]
    assert f"model-cache:{hf_home}" in service["volumes"]
    assert "model-cache" in compose["volumes"]


def test_every_long_running_part_but_the_router_has_a_healthcheck(compose: dict[str, Any]) -> None:
    for name, service in compose["services"].items():
        if name in ("zenoh", "ros2-bridge"):
            continue  # these images have no HTTP client; the services' /readyz report what is missing
        check = service.get("healthcheck")
        assert check and check["test"][0] in ("CMD", "CMD-SHELL"), f"{name} has no healthcheck"


def test_bind_mounted_files_exist_in_the_repository(compose: dict[str, Any]) -> None:
    for name, service in compose["services"].items():
        for mount in service.get("volumes", []):
            source = mount.split(":")[0]
            if source.startswith("./"):
                assert (REPO / source).exists(), f"{name} mounts {source}, which is missing"


def test_the_ros2_profile_bridges_the_robot_and_feeds_an_edge_from_its_camera(compose: dict[str, Any]) -> None:
    bridge, edge = compose["services"]["ros2-bridge"], compose["services"]["edge-ros2"]
    assert all(s["profiles"] == ["ros2"] for s in (bridge, edge))
    # The bridge follows the router's zenoh release line (1.10.x).
    zenoh_minor = ".".join(importlib.metadata.version("eclipse-zenoh").split(".")[:2])
    assert bridge["image"].startswith(f"eclipse/zenoh-bridge-ros2dds:{zenoh_minor}.")
    command = bridge["command"]
    assert command[command.index("--connect") + 1] == "tcp/127.0.0.1:7447" and bridge["network_mode"] == "host"
    assert command[command.index("--namespace") + 1] == "${SAYSO_ROS2_NAMESPACE:-/robot1}"
    assert edge["command"][:4] == ["serve", "edge", "--port", "8005"]
    assert edge["command"][edge["command"].index("--source") + 1].startswith("ros2:")
    env = env_of(edge)
    assert env["SAYSO_PORT"] == "8005" and env["SAYSO_ZENOH_CONNECT"] == "tcp/zenoh:7447"
    assert env["SAYSO_ROS2_NAMESPACE"] == "${SAYSO_ROS2_NAMESPACE:-/robot1}"
    fields = set(Settings.model_fields)
    assert all(v.removeprefix("SAYSO_").lower() in fields for v in env if v.startswith("SAYSO_"))
    assert (REPO / "deploy/ros2/robot1.yaml").is_file()
    from services.edge_capture.ros2.site import load

    assert load(REPO / "deploy/ros2/robot1.yaml").namespace == "/robot1"  # the example config is valid


def test_prometheus_scrapes_exactly_the_four_services_on_their_ports() -> None:
    config = yaml.safe_load((REPO / "deploy/prometheus/prometheus.yml").read_text())
    job = next(j for j in config["scrape_configs"] if j["job_name"] == "sayso")
    scraped = {g["labels"]["service"]: g["targets"] for g in job["static_configs"]}
    assert scraped == {name: [f"{name}:{SERVICE_PORTS[name]}"] for name in SERVICES}
    assert job["metrics_path"] == "/metrics"


def test_zenoh_router_config_is_valid_for_zenoh() -> None:
    zenoh = pytest.importorskip("zenoh")
    for path in sorted((REPO / "deploy/zenoh").glob("router*.json5")):
        config = zenoh.Config.from_file(str(path))  # raises on anything zenoh 1.10 does not accept
        assert config.get_json("mode") == '"router"', path.name
        assert config.get_json("scouting/multicast/enabled") == "false", path.name


# ---------------------------------------------------------------------------------------------------
# Dockerfiles
# ---------------------------------------------------------------------------------------------------


def test_cpu_dockerfile_builds_the_tested_torch_as_a_non_root_user() -> None:
    text = (REPO / "Dockerfile").read_text()
    assert re.search(r"^FROM python:3\.11-slim$", text, re.M)
    assert "ARG TORCH_INDEX_URL=https://download.pytorch.org/whl/cpu" in text
    # The image installs the torch release this repository is tested with.
    tested = importlib.metadata.version("torch").split("+")[0]
    assert f"ARG TORCH_VERSION={tested}" in text
    assert '".[ml,semantic,ros2,cam]"' in text and "espeak-ng" in text
    assert "COPY docker/healthcheck.py /usr/local/bin/sayso-healthcheck" in text
    users = re.findall(r"^USER (\S+)$", text, re.M)
    assert users and users[-1] not in ("root", "0")
    assert re.search(r"^HEALTHCHECK .*sayso-healthcheck", text, re.M)
    assert re.search(r'^ENTRYPOINT \["sayso"\]$', text, re.M)


@pytest.mark.parametrize(("path", "service"), [("docker/Dockerfile.jetson", "edge"),
                                               ("docker/Dockerfile.cuda", "perception")])
def test_gpu_variants_keep_their_base_torch_and_run_their_service(path: str, service: str) -> None:
    text = (REPO / path).read_text()
    assert re.search(r"^ARG BASE_IMAGE=\S+:\S+$", text, re.M)
    assert "torch-constraint.txt" in text  # pip may not swap the base image's CUDA torch for another
    assert f'CMD ["serve", "{service}", "--port", "{SERVICE_PORTS[service]}"]' in text
    users = re.findall(r"^USER (\S+)$", text, re.M)
    assert users and users[-1] not in ("root", "0")


def test_dockerignore_keeps_the_venv_out_of_the_build_context() -> None:
    ignored = (REPO / ".dockerignore").read_text().split()
    assert ".venv" in ignored and ".git" in ignored


# ---------------------------------------------------------------------------------------------------
# docker-compose config (CI installs docker-compose with apt; skip elsewhere)
# ---------------------------------------------------------------------------------------------------


def compose_binary() -> list[str] | None:
    if shutil.which("docker-compose"):
        return ["docker-compose"]
    return None


@pytest.mark.parametrize(("files", "profile"), [([COMPOSE_FILE], None), ([COMPOSE_FILE, CUDA_OVERLAY], None),
                                               ([COMPOSE_FILE, TLS_OVERLAY], None), ([COMPOSE_FILE], "ros2")],
                         ids=["base", "cuda", "tls", "ros2"])
def test_docker_compose_accepts_the_file(files: list[Path], profile: str | None, tmp_path: Path) -> None:
    binary = compose_binary()
    if binary is None:
        pytest.skip("docker-compose is not installed (CI: scripts/check_deploy.sh installs it with apt)")
    args = [a for f in files for a in ("-f", str(f))]
    # The defaults, not this machine's: no SAYSO_* from the environment, no .env file.
    env = {k: v for k, v in os.environ.items() if not k.startswith(("SAYSO_", "GRAFANA_", "HF_"))}
    empty = tmp_path / "empty.env"
    empty.write_text("")
    profiles = ["--profile", profile] if profile else []
    done = subprocess.run([*binary, "--env-file", str(empty), *profiles, *args, "config"], cwd=REPO, env=env,
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    resolved = yaml.safe_load(done.stdout)
    # Interpolation resolved the defaults: loopback publishing, the 20 s budget.
    assert resolved["services"]["edge"]["environment"]["SAYSO_T_MAX_S"] == "20"
    published = resolved["services"]["edge"]["ports"][0]
    assert "127.0.0.1" in str(published)
    # `config` lists the profiled services too (docker-compose 1.28+ knows profiles), each with its profile.
    assert resolved["services"]["edge-ros2"]["profiles"] == ["ros2"]
    if profile == "ros2":
        assert resolved["services"]["edge-ros2"]["command"][5:8] == [
            "ros2:/camera/image_raw/compressed", "--robot", "robot1"]


# ---------------------------------------------------------------------------------------------------
# The healthcheck script, against a real Sayso app on loopback
# ---------------------------------------------------------------------------------------------------


class Switchable:
    """A component whose readiness the test flips: fatal → /readyz 503."""

    name = "probe"

    def __init__(self) -> None:
        self.fatal = False

    def router(self) -> APIRouter:
        return APIRouter()

    async def start(self) -> None:
        return None

    async def stop(self) -> None:
        return None

    def problems(self) -> list[Problem]:
        return [Problem("probe", "no zenoh router reachable at tcp/zenoh:7447", fatal=True)] if self.fatal else []


@pytest.fixture(scope="module")
def served_app() -> Iterator[tuple[int, Switchable]]:
    component = Switchable()
    app = build_app([component], Settings())
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    port = int(sock.getsockname()[1])
    server = uvicorn.Server(uvicorn.Config(app, log_level="error", lifespan="on"))
    thread = threading.Thread(target=server.run, kwargs={"sockets": [sock]}, daemon=True)
    thread.start()
    deadline = time.monotonic() + 20
    while not server.started:  # uvicorn offers no start event
        assert thread.is_alive() and time.monotonic() < deadline, "the app did not start"
        time.sleep(0.02)
    yield port, component
    server.should_exit = True
    thread.join(10)
    sock.close()


def run_healthcheck(port: int | str, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, str(HEALTHCHECK), *args], env={"SAYSO_PORT": str(port)},
                          capture_output=True, text=True, timeout=30)


def test_healthcheck_passes_on_a_ready_service(served_app: tuple[int, Switchable]) -> None:
    port, component = served_app
    component.fatal = False
    done = run_healthcheck(port, "/readyz")
    assert done.returncode == 0, done.stdout + done.stderr
    assert f"127.0.0.1:{port}/readyz: 200" in done.stdout


def test_healthcheck_fails_and_says_why_when_readyz_is_503(served_app: tuple[int, Switchable]) -> None:
    port, component = served_app
    component.fatal = True
    try:
        done = run_healthcheck(port, "/readyz")
        assert done.returncode == 1
        assert "503" in done.stdout and "no zenoh router reachable" in done.stdout
        # Liveness is unaffected: the process still answers.
        assert run_healthcheck(port, "/healthz").returncode == 0
    finally:
        component.fatal = False


def test_healthcheck_fails_when_nothing_listens() -> None:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]  # bound, not listening: connections are refused
        done = run_healthcheck(port, "/readyz")
    assert done.returncode == 1 and "refused" in done.stdout.lower()


def test_healthcheck_rejects_bad_arguments() -> None:
    assert run_healthcheck("not-a-port", "/readyz").returncode == 2
    assert run_healthcheck(8001, "readyz").returncode == 2


def test_tls_overlay_points_every_service_at_the_tls_router_and_its_client_config() -> None:
    overlay = yaml.safe_load(TLS_OVERLAY.read_text())["services"]
    assert overlay["zenoh"]["command"] == ["-c", "/etc/zenoh/router-tls-acl.json5"]
    assert (REPO / "deploy/zenoh/router-tls-acl.json5").is_file()
    for name in SERVICES:
        env = overlay[name]["environment"]
        assert env["SAYSO_ZENOH_CONNECT"] == "tls/zenoh:7447"
        mounted = {m.split(":")[1]: m.split(":")[0] for m in overlay[name]["volumes"]}
        assert mounted[env["SAYSO_ZENOH_CONFIG_FILE"]] == "./deploy/zenoh/client-tls.json5"
