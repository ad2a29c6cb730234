#!/usr/bin/env bash
# Validate the deployment artifacts without a Docker engine:
#   - docker-compose.yml (the CUDA and TLS overlays, the ros2 profile) with `docker-compose config`
#   - deploy/prometheus/prometheus.yml with `promtool check config`
#   - deploy/prometheus/rules.yml with `promtool check rules` and its unit tests (`promtool test rules`)
#
# Tools: docker-compose from apt (or `docker compose` v2 when present); promtool extracted from the Debian
# `prometheus` package into .tmp/promtool (override with SAYSO_PROMTOOL_DIR), so nothing runs a daemon.
# Installing needs root and a reachable apt mirror; a second run finds both tools and takes about a second.
# Usage: bash scripts/check_deploy.sh        (exit 0 = all valid)
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
PROMTOOL_DIR="${SAYSO_PROMTOOL_DIR:-$ROOT/.tmp/promtool}"

say() { printf 'check_deploy: %s\n' "$*"; }
die() { printf 'check_deploy: ERROR: %s\n' "$*" >&2; exit 1; }

APT_UPDATED=0
apt_ready() {
  [ "$(id -u)" = 0 ] || die "$1 is missing and installing it needs root (apt). Install it, or run as root."
  command -v apt-get >/dev/null || die "$1 is missing and there is no apt-get to install it with."
  if [ "$APT_UPDATED" = 0 ]; then
    say "apt-get update"
    apt-get update -qq
    APT_UPDATED=1
  fi
}

# --- docker-compose ------------------------------------------------------------------------------
if command -v docker-compose >/dev/null 2>&1; then
  COMPOSE=(docker-compose)
elif command -v docker >/dev/null 2>&1 && docker compose version >/dev/null 2>&1; then
  COMPOSE=(docker compose)
else
  apt_ready docker-compose
  say "installing docker-compose (apt)"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends docker-compose >/dev/null
  COMPOSE=(docker-compose)
fi

# --- promtool --------------------------------------------------------------------------------------
if [ -x "$PROMTOOL_DIR/usr/bin/promtool" ]; then
  PROMTOOL="$PROMTOOL_DIR/usr/bin/promtool"
elif command -v promtool >/dev/null 2>&1; then
  PROMTOOL="$(command -v promtool)"
else
  apt_ready promtool
  say "fetching promtool from the Debian prometheus package into $PROMTOOL_DIR"
  work="$(mktemp -d)"
  trap 'rm -rf "$work"' EXIT
  # Download only (no install, no daemon); the sandbox user cannot write to a root-owned temp dir.
  (cd "$work" && apt-get -o APT::Sandbox::User=root download -qq prometheus)
  dpkg-deb -x "$work"/prometheus_*.deb "$work/root"
  mkdir -p "$PROMTOOL_DIR/usr/bin"
  cp "$work/root/usr/bin/promtool" "$PROMTOOL_DIR/usr/bin/promtool"
  PROMTOOL="$PROMTOOL_DIR/usr/bin/promtool"
fi

say "$("${COMPOSE[@]}" version --short 2>/dev/null || "${COMPOSE[@]}" version | head -1); $("$PROMTOOL" --version 2>&1 | head -1)"

# --- checks ----------------------------------------------------------------------------------------
say "compose: docker-compose.yml"
"${COMPOSE[@]}" -f docker-compose.yml config -q
say "compose: docker-compose.yml + docker/compose.cuda.yml"
"${COMPOSE[@]}" -f docker-compose.yml -f docker/compose.cuda.yml config -q
say "compose: docker-compose.yml + docker/compose.tls.yml"
"${COMPOSE[@]}" -f docker-compose.yml -f docker/compose.tls.yml config -q
say "compose: docker-compose.yml --profile ros2"
"${COMPOSE[@]}" --profile ros2 -f docker-compose.yml config -q

say "promtool check config"
"$PROMTOOL" check config deploy/prometheus/prometheus.yml
say "promtool check rules"
"$PROMTOOL" check rules deploy/prometheus/rules.yml
say "promtool test rules"
(cd deploy/prometheus && "$PROMTOOL" test rules rules_test.yml)

say "all deployment checks passed"
