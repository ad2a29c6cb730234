"""Sayso's common code: contracts, policy, bus, settings, metrics and HTTP helpers.

Nothing in here imports a service; the policy imports nothing that does I/O.
"""
