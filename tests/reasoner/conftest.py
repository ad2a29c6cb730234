"""Reasoner fixtures: the fake OpenAI-compatible server, scenes, and an in-process bus."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from services.reasoner.scene import SceneInput
from shared.contracts import Context
from tests.reasoner.fake_llm import FakeLLM


@pytest.fixture(scope="session")
def llm_server() -> Iterator[FakeLLM]:
    server = FakeLLM()
    server.start()
    yield server
    server.stop()


@pytest.fixture
def fake_llm(llm_server: FakeLLM) -> FakeLLM:
    llm_server.reset()
    return llm_server


def scene(caption: str, location: str = "corridor", zone: str = "corridor-2f", people: int = 1,
          vulnerable: bool = False) -> SceneInput:
    return SceneInput.build(caption, Context(location_type=location, zone=zone, people_count=people,
                                             vulnerable_present=vulnerable))


