"""Annotated dependencies routes declare, as in the FastAPI project template: the settings, the
caller's token, and validated ids.

An id in a path or a query ends up in a zenoh key expression or a store lookup, so it is checked
against `shared.ids.ID_PATTERN` before a route sees it. The pattern is documented in the OpenAPI
document; the check itself is `check_id`'s, so a bad id is a 400 that names the bad characters.
"""

# No `from __future__ import annotations` here: FastAPI reads these dependencies' annotations at run time,
# and they name values local to the functions that build them.


from datetime import UTC, datetime
from typing import Annotated, Any

from fastapi import Depends, Path, Query

from shared.http.auth import SettingsDep, TokenDep
from shared.http.errors import ApiError
from shared.ids import ID_PATTERN, InvalidId, check_id
from shared.settings import Settings

__all__ = ["IncidentId", "ObservationId", "OptionalObservationId", "OptionalRobotId", "OptionalZone", "RobotId",
           "SettingsDep", "SilenceId", "TokenDep", "check_captured_at", "checked_id"]


def checked_id(value: str, name: str) -> str:
    try:
        return check_id(value, name)
    except InvalidId as exc:
        raise ApiError(400, f"{exc}. Nothing was changed.", field=name) from exc


def _path_id(name: str, what: str) -> Any:
    async def dependency(value: Annotated[str, Path(alias=name, description=what,
                                               json_schema_extra={"pattern": ID_PATTERN})]) -> str:
        return checked_id(value, name)

    return Annotated[str, Depends(dependency)]


def _query_id(name: str, what: str) -> Any:
    async def dependency(value: Annotated[str | None, Query(alias=name, description=what,
                                                      json_schema_extra={"pattern": ID_PATTERN})] = None) -> str | None:
        return checked_id(value, name) if value is not None else None

    return Annotated[str | None, Depends(dependency)]


ObservationId = _path_id("observation_id", "the id POST /v1/observations returned")
IncidentId = _path_id("incident_id", "an incident id, as GET /v1/incidents lists them")
RobotId = _path_id("robot_id", "the robot's id")
SilenceId = _path_id("silence_id", "a silence id, as GET /v1/silences lists them")
OptionalRobotId = _query_id("robot_id", "only this robot's")
OptionalZone = _query_id("zone", "only this zone's")
OptionalObservationId = _query_id("observation_id", "one of the incident's observations (its history lists them)")


def check_captured_at(value: datetime | None, settings: Settings, *, now: datetime | None = None) -> None:
    """A capture time must carry its offset and may not lie more than SAYSO_MAX_CLOCK_AHEAD_S ahead of
    this server's clock (a robot's clock a little fast is tolerated; a far-future time would make every
    deadline computed from it meaningless). A past one is kept: the dispatcher counts T_max from
    receipt when it is older than T_max."""
    if value is None:
        return
    if value.tzinfo is None:
        raise ApiError(400, "captured_at has no time-zone offset; send RFC 3339 such as 2026-05-01T12:00:00Z.",
                       field="captured_at")
    now = now or datetime.now(UTC)
    ahead = (value - now).total_seconds()
    if ahead > settings.max_clock_ahead_s:
        raise ApiError(400, f"captured_at {value.isoformat()} is {_span(ahead)} ahead of this server's clock (at most "
                            f"SAYSO_MAX_CLOCK_AHEAD_S={settings.max_clock_ahead_s:g} s is accepted); send the time "
                            "the frame was captured, with its offset, or leave captured_at out to use the time of "
                            "receipt. Nothing was recorded.", field="captured_at")


def _span(seconds: float) -> str:
    for unit, size in (("days", 86400.0), ("hours", 3600.0), ("minutes", 60.0)):
        if seconds >= 2 * size:
            return f"{seconds / size:.0f} {unit}"
    return f"{seconds:.0f} s"
