"""`semantic`: MiniLM sentence embeddings against labelled hazard descriptions (data), and the
raise-only backstop of the default reasoner."""

from services.reasoner.semantic.reasoner import ModelNotReady, SemanticReasoner, resolve_model_path

__all__ = ["ModelNotReady", "SemanticReasoner", "resolve_model_path"]
