"""Regenerate docs/configuration.md from shared/settings.py (a test checks they agree)."""

from __future__ import annotations

import sys
from pathlib import Path

from pydantic import SecretStr

from shared.settings import Settings

DOC = Path(__file__).resolve().parents[1] / "docs" / "configuration.md"

HEADER = """# Configuration reference

Every setting is an environment variable with the prefix `SAYSO_`, read once per process by
`shared/settings.py` (pydantic-settings). This page is generated from that file by
`scripts/gen_config_doc.py`; `tests/shared/test_settings_doc.py` fails when they disagree.
Secrets (`SecretStr`) are never logged or returned by any route.

| variable | default | description |
|---|---|---|
"""


def render() -> str:
    rows = []
    for name, field in Settings.model_fields.items():
        default = field.default
        if default is None:
            shown = "unset"
        elif isinstance(default, SecretStr):
            shown = "(secret)"
        elif default == "":
            shown = "empty"
        else:
            shown = f"`{default}`"
        annotation = str(field.annotation).replace("typing.", "").replace("pydantic.types.", "")
        secret = " (secret)" if "SecretStr" in annotation else ""
        choices = ""
        if "Literal" in annotation:
            choices = " One of " + annotation.split("Literal[", 1)[1].split("]", 1)[0] + "."
        description = (field.description or "").rstrip(".")
        text = (description + "." if description else "") + choices + secret
        rows.append(f"| `SAYSO_{name.upper()}` | {shown} | {text.strip()} |")
    return HEADER + "\n".join(rows) + "\n"


if __name__ == "__main__":
    DOC.write_text(render())
    print(f"wrote {DOC}", file=sys.stderr)
