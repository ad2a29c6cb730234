"""The LLM path: one OpenAI-compatible client (remote endpoint or local llama.cpp), the prompt and
schema, tolerant parsing with strict validation, and the guard."""

from services.reasoner.llm.client import LLMClient, LLMError, safe_url

__all__ = ["LLMClient", "LLMError", "safe_url"]
