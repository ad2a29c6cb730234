"""An incident as an OASIS CAP 1.2 alert (Common Alerting Protocol).

Mapping (docs/dispatcher.md has the table): τ → urgency, k → severity, φ → responseType,
hazard → category and event, ρ (and k, γ, χ) as parameters, later announcements as msgType Update
whose `references` name every earlier message of the incident.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from datetime import UTC, datetime

from services.dispatcher.locale import words
from shared.contracts import Decision, Incident, IncidentState
from shared.languages import INFO
from shared.policy import Feasibility, Level, TimeSensitivity

NS = "urn:oasis:names:tc:emergency:cap:1.2"

URGENCY = {
    TimeSensitivity.IMMEDIATE: "Immediate",
    TimeSensitivity.SOON: "Expected",
    TimeSensitivity.NEAR_FUTURE: "Future",
}
SEVERITY = {Level.HIGH: "Severe", Level.MEDIUM: "Moderate", Level.LOW: "Minor"}
RESPONSE_TYPE = {
    Feasibility.ROBOT: "Monitor",  # the robot mitigates; watch it do so
    Feasibility.POC: "Assess",  # the person on site checks and handles it
    Feasibility.HELP_NEEDED: "Execute",  # carry out the response plan: send help
}
CATEGORY = {
    "sharp_object": "Safety",
    "weapon": "Security",
    "person_down": "Health",
    "distress": "Rescue",
    "fire_smoke": "Fire",
    "spill": "Safety",
    "obstruction": "Safety",
    "unattended_item": "Security",
    "trash": "Env",
}


def cap_time(value: datetime) -> str:
    """CAP's dateTime: seconds, explicit offset, no 'Z' (the schema's pattern)."""
    return value.astimezone(UTC).strftime("%Y-%m-%dT%H:%M:%S+00:00")


def identifier(incident_id: str, index: int) -> str:
    return f"sayso-{incident_id}-{index}"


def build_cap(incident: Incident, decision: Decision, *, sender: str, index: int | None = None) -> str:
    """The CAP message for history event `index` of the incident (default: the latest one)."""
    history = incident.history
    index = len(history) - 1 if index is None else index
    event = history[index] if history else None
    sent = event.at if event else incident.updated_at
    resolved = (event.kind == "resolved") if event else incident.state is IncidentState.RESOLVED
    earlier = [
        f"{sender},{identifier(incident.incident_id, i)},{cap_time(h.at)}"
        for i, h in enumerate(history[:index])
        if h.announced or i == 0
    ]

    root = ET.Element("alert", xmlns=NS)

    def sub(parent: ET.Element, tag: str, text: str) -> ET.Element:
        el = ET.SubElement(parent, tag)
        el.text = text
        return el

    sub(root, "identifier", identifier(incident.incident_id, index))
    sub(root, "sender", sender)
    sub(root, "sent", cap_time(sent))
    sub(root, "status", "Actual")
    sub(root, "msgType", "Update" if earlier else "Alert")
    sub(root, "source", f"robot {incident.robot_id} ({decision.source.value})")
    sub(root, "scope", "Restricted")
    sub(root, "restriction", "site safety and security staff")
    if earlier:
        sub(root, "references", " ".join(earlier))
    sub(root, "incidents", incident.incident_id)

    info = ET.SubElement(root, "info")
    says = words(decision.language)
    sub(info, "language", INFO[decision.language].cap)
    sub(info, "category", CATEGORY.get(incident.hazard, "Other"))
    sub(info, "event", incident.hazard.replace("_", " ") if decision.language == "en" else says.hazard(incident.hazard))
    sub(info, "responseType", "AllClear" if resolved else RESPONSE_TYPE[decision.feasibility])
    sub(info, "urgency", "Past" if resolved else URGENCY[decision.time_sensitivity])
    sub(info, "severity", SEVERITY[incident.criticality])
    sub(info, "certainty", "Possible" if decision.source.value == "fallback" else "Observed")
    sub(info, "senderName", "Sayso")
    where = f" {says.subject.split('{zone}')[0].split('{hazard}')[-1].strip()} "  # the subject's "in", "en", "dans"
    headline = f"[{says.level(incident.criticality)}] {says.hazard(incident.hazard)}{where}{incident.zone}"
    sub(info, "headline", headline + (f" — {says.labels['all_clear']}" if resolved else ""))
    sub(info, "description", event.message if event and event.message else decision.message)
    if not resolved:
        sub(info, "instruction", decision.message)
    for name, value in (
        ("risk_score", f"{decision.risk_score:g}"),
        ("criticality", incident.criticality.value),
        ("criticality_level", decision.criticality_level.value),
        ("tone", f"{decision.tone:g}"),
        ("character", decision.character.value),
        ("feasibility", decision.feasibility.value),
        ("robot_id", incident.robot_id),
        ("people_count", str(decision.people_count)),
        ("vulnerable_present", str(decision.vulnerable_present).lower()),
    ):
        param = ET.SubElement(info, "parameter")
        sub(param, "valueName", name)
        sub(param, "value", value)
    area = ET.SubElement(info, "area")
    sub(area, "areaDesc", f"zone {incident.zone} ({decision.location_type})")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode")
