"""The four Sayso services and the composition root (`services.cli`)."""
