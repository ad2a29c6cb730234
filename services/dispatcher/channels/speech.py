"""Text to speech with espeak-ng: the message m_t as WAV bytes, rate and volume from the tone γ."""

from __future__ import annotations

import asyncio
import shutil
import subprocess
from collections import OrderedDict

from services.dispatcher.channels.base import NotifyError


def rate_wpm(tone: float) -> int:
    """Calm and slow for an inquiry (γ 0 → 150 wpm), brisk for urgent (γ 10 → 230 wpm)."""
    return round(150 + 8 * tone)


def volume(tone: float) -> int:
    """espeak-ng amplitude (100 = normal): γ 0 → 80, γ 10 → 180."""
    return round(80 + 10 * tone)


class EspeakSynth:
    """espeak-ng as a subprocess, with a small cache: pre-formulated alerts (the T_max fallback's)
    are rendered once, ahead of time, so the fallback never waits for synthesis."""

    def __init__(self, voice: str = "en", binary: str = "espeak-ng", timeout_s: float = 10.0,
                 cache_size: int = 64) -> None:
        self.voice = voice
        self.binary = binary
        self.timeout_s = timeout_s
        self.cache_size = cache_size
        self._cache: OrderedDict[tuple[str, int, int, str], bytes] = OrderedDict()

    async def warm(self, phrases: list[tuple[str, float, str | None]]) -> None:
        """Render (text, tone, voice) triples into the cache."""
        for text, tone, voice in phrases:
            await self.synth(text, rate=rate_wpm(tone), amplitude=volume(tone), voice=voice)

    def available(self) -> bool:
        return shutil.which(self.binary) is not None

    async def synth(self, text: str, *, rate: int, amplitude: int, voice: str | None = None) -> bytes:
        """WAV bytes for `text`, in `voice` (default: this synth's). The text goes in on stdin, so it can
        never be read as an option."""
        voice = voice or self.voice
        key = (text, rate, amplitude, voice)
        cached = self._cache.get(key)
        if cached is not None:
            self._cache.move_to_end(key)
            return cached
        wav = await self._run(text, rate, amplitude, voice)
        self._cache[key] = wav
        if len(self._cache) > self.cache_size:
            self._cache.popitem(last=False)
        return wav

    async def _run(self, text: str, rate: int, amplitude: int, voice: str) -> bytes:
        # A thread, not an asyncio subprocess: a cancelled delivery then never leaves a child process
        # or its pipes half-closed; espeak-ng takes ~15-30 ms and subprocess.run kills it on timeout.
        return await asyncio.to_thread(self._run_blocking, text, rate, amplitude, voice)

    def command(self, rate: int, amplitude: int, voice: str) -> list[str]:
        return [self.binary, "--stdin", "--stdout", "-v", voice, "-s", str(rate), "-a", str(amplitude)]

    def _run_blocking(self, text: str, rate: int, amplitude: int, voice: str) -> bytes:
        cmd = self.command(rate, amplitude, voice)
        try:
            done = subprocess.run(cmd, input=text.encode(), capture_output=True, timeout=self.timeout_s, check=False)
        except FileNotFoundError as exc:
            raise NotifyError(f"{self.binary} is not installed", recoverable=False) from exc
        except subprocess.TimeoutExpired as exc:
            raise NotifyError(f"{self.binary} took longer than {self.timeout_s}s", recoverable=True) from exc
        if done.returncode != 0 or not done.stdout.startswith(b"RIFF"):
            raise NotifyError(f"{self.binary} failed: {done.stderr.decode(errors='replace')[:200]}",
                              recoverable=False)
        return done.stdout
