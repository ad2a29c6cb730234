"""Issue #16 end to end, in `sayso up`'s composition (the four services on one bus): a caption with a
fire and a person down opens two incidents and is answered with one combined message; a Spanish site
answers in Spanish; a reply over HTTP escalates the robot's question."""

from __future__ import annotations

from typing import Any

CAPTION = "flames and thick smoke rising from a bin while a man lies unconscious on the floor"


def body(caption: str, zone: str = "corridor-2") -> dict[str, Any]:
    return {"robot_id": "r1", "zone": zone, "location_type": "corridor", "caption": caption, "people_count": 2,
            "dispatch": True}


async def test_fire_and_a_person_down_end_to_end(in_process: Any) -> None:
    _, client = await in_process()
    r = await client.post("/v1/assessments", json=body(CAPTION))
    assert r.status_code == 200, r.text
    d = r.json()
    assert d["hazard"] == "fire_smoke" and d["message"].startswith("Warning: fire and a person on the floor")
    assert [f["hazard"] for f in d["findings"]] == ["fire_smoke", "person_down"]
    assert all(f["incident_id"] for f in d["findings"])
    incidents = (await client.get("/v1/incidents")).json()["incidents"]
    assert sorted(i["hazard"] for i in incidents) == ["fire_smoke", "person_down"]
    speech = [x for i in incidents for x in i["deliveries"] if x["channel"] == "speech"]
    assert len(speech) == 1  # one combined message on the robot's speaker


async def test_a_spanish_site_and_a_reply(in_process: Any) -> None:
    _, client = await in_process(language="es")
    r = await client.post("/v1/assessments", json=body("an old man lying on a bench, not moving much", "banco"))
    assert r.status_code == 200, r.text
    d = r.json()
    assert d["language"] == "es" and d["hazard"] == "person_down" and d["criticality"] == "Medium"
    assert d["message"].startswith("Precaución: alguien en banco puede necesitar ayuda") and "Diga sí o ayuda" in \
        d["message"]
    r = await client.post(f"/v1/incidents/{d['incident_id']}/reply", json={"text": "¡ayuda!", "source": "speech"})
    assert r.status_code == 200 and r.headers["x-sayso-reply"] == "help"
    assert r.json()["criticality"] == "High"  # escalated through the policy before the route answered
    latest = (await client.get(f"/v1/incidents/{d['incident_id']}")).json()["history"][-1]
    assert latest["criticality"] == "High" and latest["message"].startswith("Vaya ahora a banco")
    cap = (await client.get(f"/v1/incidents/{d['incident_id']}/cap")).text
    assert "<language>es-ES</language>" in cap
