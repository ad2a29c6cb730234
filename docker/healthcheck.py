#!/usr/bin/env python3
"""Container healthcheck for a Sayso service: GET http://127.0.0.1:$SAYSO_PORT<path>, exit 0 on 200.

Installed in the image as `sayso-healthcheck`; compose runs `sayso-healthcheck /readyz`. Standard library
only, so it starts in milliseconds and needs no curl in the image. /readyz answers 200 when the service is
ready or degraded (a model still loading) and 503 when it cannot work at all (no zenoh router).
"""

from __future__ import annotations

import os
import sys
import urllib.error
import urllib.request


def check(port: int, path: str, timeout_s: float = 4.0) -> tuple[bool, str]:
    """(healthy, one line saying why)."""
    url = f"http://127.0.0.1:{port}{path}"
    try:
        with urllib.request.urlopen(url, timeout=timeout_s) as response:
            return response.status == 200, f"{url}: {response.status}"
    except urllib.error.HTTPError as exc:  # 503 from /readyz carries the reason in its body
        body = exc.read(500).decode("utf-8", "replace")
        return False, f"{url}: {exc.code} {body}"
    except (urllib.error.URLError, OSError) as exc:
        return False, f"{url}: {exc}"


def main(argv: list[str]) -> int:
    path = argv[0] if argv else "/healthz"
    if not path.startswith("/"):
        print(f"sayso-healthcheck: path must start with '/', got {path!r}", file=sys.stderr)
        return 2
    raw_port = os.environ.get("SAYSO_PORT", "8080")
    try:
        port = int(raw_port)
    except ValueError:
        print(f"sayso-healthcheck: SAYSO_PORT must be a port number, got {raw_port!r}", file=sys.stderr)
        return 2
    healthy, detail = check(port, path)
    print(detail)
    return 0 if healthy else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
