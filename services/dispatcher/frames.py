"""What the robot saw: the frames of observations still waiting for their decision.

The dispatcher sees each observation as the edge publishes it (the T_max clock starts there), JPEG
included. It holds the newest frames here, bounded in bytes, until the observation's decision is
stored; a decision that is announced (a new incident, an escalation, a repeat after the cooldown)
keeps its frame in the store for the console. Frames of folded repeats and of "no hazard" reports are
never stored, so the store grows with announcements, not with the camera's frame rate.
"""

from __future__ import annotations

from collections import OrderedDict


class FrameCache:
    """The newest frames by observation id, at most `max_bytes` in all (oldest dropped first)."""

    def __init__(self, max_bytes: int = 64 * 1024 * 1024) -> None:
        self.max_bytes = max_bytes
        self.bytes = 0
        self._frames: OrderedDict[str, bytes] = OrderedDict()

    def __len__(self) -> int:
        return len(self._frames)

    def remember(self, observation_id: str, jpeg: bytes) -> None:
        if not jpeg or len(jpeg) > self.max_bytes:
            return
        old = self._frames.pop(observation_id, None)
        if old is not None:
            self.bytes -= len(old)
        self._frames[observation_id] = jpeg
        self.bytes += len(jpeg)
        while self.bytes > self.max_bytes:
            _, dropped = self._frames.popitem(last=False)
            self.bytes -= len(dropped)

    def get(self, observation_id: str) -> bytes | None:
        return self._frames.get(observation_id)
