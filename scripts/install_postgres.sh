#!/usr/bin/env bash
# PostgreSQL from the Debian packages, for the tests that run the dispatcher's store on it
# (tests/postgres.py starts a throwaway server of its own; the package's default cluster is not used).
# As root with apt: installed when missing. Otherwise those tests are skipped, with the reason.
set -euo pipefail
if ls /usr/lib/postgresql/*/bin/initdb >/dev/null 2>&1; then
  exit 0
fi
if [ "$(id -u)" = "0" ] && command -v apt-get >/dev/null 2>&1; then
  echo "setup: installing postgresql (apt)"
  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq postgresql) >/dev/null
else
  echo "setup: PostgreSQL is not installed; its tests are skipped (apt-get install postgresql)"
fi
