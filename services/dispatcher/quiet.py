"""Quiet hours (Alertmanager's time intervals, frigate-notify's quiet hours by weekday): schedules of
weekdays and times in a time zone, per zone, that mute chosen channels for chosen levels. Data, from a
YAML file (`SAYSO_QUIET_HOURS_FILE`), checked at start: a schedule may never mute High on a nearby
channel (the people next to the hazard), nor navigation (not a message: the robot keeps avoiding it).

    timezone: Europe/Madrid          # for schedules that name none (default UTC)
    schedules:
      - name: nights
        zones: [lobby]               # omitted: every zone
        days: [mon, tue, wed, thu, fri]
        from: "22:00"                # a range past midnight belongs to the day it starts
        to: "06:00"
        mute: {channels: [email, remote], levels: [Low, Medium]}   # a recipient group = its channels
"""

from __future__ import annotations

from dataclasses import dataclass
from datetime import datetime, time
from typing import Annotated, Self
from zoneinfo import ZoneInfo, ZoneInfoNotFoundError

from pydantic import AfterValidator, Field, model_validator

from services.dispatcher.config_files import ConfigError, FileModel, load
from shared.contracts import CHANNELS_BY_RECIPIENT, Channel, Recipient
from shared.ids import ID_PATTERN
from shared.policy import Level
from shared.settings import Settings

SETTING = "SAYSO_QUIET_HOURS_FILE"
DAYS = ("mon", "tue", "wed", "thu", "fri", "sat", "sun")
NEARBY = frozenset(CHANNELS_BY_RECIPIENT[Recipient.NEARBY])


def _zone_info(name: str) -> str:
    try:
        ZoneInfo(name)
    except (ZoneInfoNotFoundError, ValueError):
        raise ValueError(f"unknown time zone {name!r}; use an IANA name such as Europe/Madrid or UTC") from None
    return name


def _clock(text: str) -> str:
    parts = text.split(":")
    ok = len(parts) == 2 and all(p.isdigit() and len(p) == 2 for p in parts)
    if not ok or not ((int(parts[0]) < 24 and int(parts[1]) < 60) or text == "24:00"):
        raise ValueError(f"{text!r} is not a time of day; write HH:MM, 00:00 to 24:00")
    return text


def _day(text: str) -> str:
    day = text.strip().lower()[:3]
    if day not in DAYS:
        raise ValueError(f"{text!r} is not a weekday; use {', '.join(DAYS)}")
    return day


def _channels(names: list[str]) -> list[str]:
    out: list[str] = []
    for name in names:
        if name in Recipient.__members__.values():
            out += [c.value for c in CHANNELS_BY_RECIPIENT[Recipient(name)]]
        elif name in Channel.__members__.values():
            out.append(name)
        else:
            raise ValueError(f"{name!r} is neither a channel ({', '.join(c.value for c in Channel)}) nor a "
                             f"recipient group ({', '.join(r.value for r in Recipient)})")
    return out


Clock = Annotated[str, AfterValidator(_clock)]
ZoneName = Annotated[str, Field(pattern=ID_PATTERN)]


class MuteEntry(FileModel):
    channels: Annotated[list[str], Field(min_length=1), AfterValidator(_channels)]
    levels: Annotated[list[Level], Field(min_length=1)]


class ScheduleEntry(FileModel):
    model_config = FileModel.model_config | {"populate_by_name": True}

    name: Annotated[str, Field(min_length=1, max_length=64)]
    zones: list[ZoneName] = Field(default_factory=list)  # empty: every zone
    timezone: Annotated[str, AfterValidator(_zone_info)] | None = None
    days: Annotated[list[Annotated[str, AfterValidator(_day)]], Field(min_length=1)] = Field(
        default_factory=lambda: list(DAYS))
    start: Clock = Field(alias="from")
    end: Clock = Field(alias="to")
    mute: MuteEntry

    @model_validator(mode="after")
    def _safe(self) -> Self:
        channels = set(self.mute.channels)
        if Channel.NAV.value in channels:
            raise ValueError(f"schedule {self.name!r} mutes nav; navigation is never muted (it is not a "
                             "message: the robot must keep avoiding the hazard), take nav out of its channels")
        near = sorted(channels & {c.value for c in NEARBY})
        if Level.HIGH in self.mute.levels and near:
            raise ValueError(f"schedule {self.name!r} mutes {', '.join(near)} for High; High is never muted on "
                             "nearby channels (the people next to the hazard must hear it): take High out of "
                             "its levels or the nearby channels out of its channels")
        if self.start == self.end:
            raise ValueError(f"schedule {self.name!r} starts and ends at {self.start}; for the whole day write "
                             "from: \"00:00\" to: \"24:00\"")
        return self


class QuietFile(FileModel):
    timezone: Annotated[str, AfterValidator(_zone_info)] = "UTC"
    schedules: list[ScheduleEntry] = Field(default_factory=list)


def _time(text: str) -> time:
    return time.max if text == "24:00" else time.fromisoformat(text)


@dataclass(frozen=True)
class Schedule:
    name: str
    zones: frozenset[str]
    tz: ZoneInfo
    days: frozenset[int]  # Monday = 0
    start: time
    end: time
    channels: frozenset[Channel]
    levels: frozenset[Level]

    def active(self, zone: str, at: datetime) -> bool:
        if self.zones and zone not in self.zones:
            return False
        local = at.astimezone(self.tz)
        now, day = local.time().replace(tzinfo=None), local.weekday()
        if self.start < self.end:
            return day in self.days and self.start <= now < self.end
        # Past midnight: from the start on its own day, and until the end on the next day.
        return (day in self.days and now >= self.start) or ((day - 1) % 7 in self.days and now < self.end)

    def mutes(self, channel: Channel, level: Level) -> bool:
        return channel in self.channels and level in self.levels

    def describe(self) -> str:
        return (f"quiet hours {self.name!r} ({','.join(DAYS[d] for d in sorted(self.days))} "
                f"{self.start.strftime('%H:%M')}-{'24:00' if self.end == time.max else self.end.strftime('%H:%M')} "
                f"{self.tz.key})")


@dataclass(frozen=True)
class QuietHours:
    schedules: tuple[Schedule, ...] = ()

    def muting(self, zone: str, channel: Channel, level: Level, at: datetime) -> Schedule | None:
        """The first schedule that mutes this channel for this level in this zone at this time."""
        if channel is Channel.NAV or (level is Level.HIGH and channel in NEARBY):
            return None  # never, whatever a schedule says (the file is checked for this too)
        return next((s for s in self.schedules if s.mutes(channel, level) and s.active(zone, at)), None)

    def active(self, at: datetime) -> list[Schedule]:
        """The schedules in force now (in any of their zones): for /readyz."""
        return [s for s in self.schedules if s.active(next(iter(s.zones), ""), at)]


def load_quiet_hours(settings: Settings) -> QuietHours:
    if settings.quiet_hours_file is None:
        return QuietHours()
    spec = load(settings.quiet_hours_file, QuietFile, SETTING)
    names = [s.name for s in spec.schedules]
    if len(set(names)) != len(names):
        raise ConfigError(f"{SETTING}={settings.quiet_hours_file}: schedule names must be unique; "
                          f"{sorted({n for n in names if names.count(n) > 1})} appear more than once")
    return QuietHours(tuple(
        Schedule(s.name, frozenset(s.zones), ZoneInfo(s.timezone or spec.timezone),
                 frozenset(DAYS.index(d) for d in s.days), _time(s.start), _time(s.end),
                 frozenset(Channel(c) for c in s.mute.channels), frozenset(s.mute.levels))
        for s in spec.schedules))
