"""Message templates m_t per hazard and criticality, for when no LLM writes them.

Character follows k (Eq. 11): Low is a calm inquiry (a question, no alarm words), Medium an alert
("Caution", what to avoid), High urgent ("Warning", act now, help is coming). One to three
sentences, each telling someone what to do. The zone is spoken in words ("corridor 2f").
"""

from __future__ import annotations

from shared.policy import Level

# hazard → (what it is, Low inquiry, Medium instruction, High instruction)
_TEXT: dict[str, tuple[str, str, str, str]] = {
    "sharp_object": (
        "a sharp object",
        "Is it in use for food preparation or work? Please store it safely when you are done.",
        "Please keep clear of it and do not handle it; staff have been notified.",
        "Move away now and keep your distance. Security has been called.",
    ),
    "weapon": (
        "what looks like a weapon",
        "Is it a toy or a prop? Please let staff know if it is not.",
        "Please keep your distance; security has been notified.",
        "Leave the area now and get to safety. Security and responders have been called.",
    ),
    "person_down": (
        "someone lying down",
        "Are you all right? Tell me if you need help.",
        "Please check on the person and stay with them; help has been notified.",
        "Someone needs help right now. Stay with them, do not move them, and wait for responders.",
    ),
    "distress": (
        "someone who may need help",
        "Is everything all right? I can call someone if you need help.",
        "Please stay calm and keep back; staff have been notified and are coming.",
        "Move to safety now and follow staff directions. Responders have been called.",
    ),
    "fire_smoke": (
        "fire or smoke",
        "Is the flame supervised? Please keep it away from anything that can burn.",
        "Please keep clear and do not leave it unattended; staff have been notified.",
        "Leave the area now by the nearest safe exit. Responders have been called.",
    ),
    "spill": (
        "a spill",
        "Could someone wipe this up when convenient? Please watch your step.",
        "Please avoid the wet area and watch your step; cleaning staff have been notified.",
        "Keep away from the spill now and do not touch it. Responders have been called.",
    ),
    "obstruction": (
        "an obstruction",
        "Could this be moved when convenient? Please watch your step.",
        "Please keep the way clear and use another route; staff have been notified.",
        "Do not use this route; use another exit now. Responders have been called.",
    ),
    "unattended_item": (
        "an unattended item",
        "Does this belong to anyone nearby? Please take it with you.",
        "Please do not touch it and keep your distance; security has been notified.",
        "Move away from it now and do not touch it. Security has been called.",
    ),
    "trash": (
        "litter or waste",
        "Could this be collected when convenient? Maintenance will be informed.",
        "Please keep clear of it; maintenance has been notified.",
        "Keep clear of it now. Responders have been called.",
    ),
}
_GENERIC = ("a possible hazard", "Is everything all right here?",
            "Please keep clear; staff have been notified.",
            "Move to safety now. Responders have been called.")


def spoken_zone(zone: str) -> str:
    return zone.replace("_", " ").replace("-", " ")


def message_for(hazard: str, k: Level, zone: str) -> str:
    """The template m_t for a hazard at criticality k in a zone (1-3 sentences, instructive)."""
    where = spoken_zone(zone)
    if hazard == "none":
        return f"All clear in {where}. Is there anything you would like me to check?"
    what, low, medium, high = _TEXT.get(hazard, _GENERIC)
    if k is Level.HIGH:
        return f"Warning: {what} in {where}. {high}"
    if k is Level.MEDIUM:
        return f"Caution: {what} in {where}. {medium}"
    return f"I noticed {what} in {where}. {low}"
