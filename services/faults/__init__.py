"""The fault kit: real receivers, real processes and the faults done to them, shared by the fault
suite (`tests/faults/`) and the benchmarks (`sayso bench faults`, `sayso bench notify`).

- `receivers`: what alerts arrive at — an HTTP receiver (webhook, coordination API and CAP), an SMTP
  server (aiosmtpd) and a robot on the bus — each recording, per idempotency key, what it accepted
  and when, and each able to go down, fail, and come back on the same address.
- `stack`: `sayso router` and `sayso serve NAME` as processes (SIGKILL, restart on the same port).
- `ledger`: the count of one fault: sent, delivered, lost, duplicated, stuck.
- `scenarios`: the faults themselves, sized by the caller (a few seconds in CI, a minute in the bench).

Nothing here is imported by a service; the kit drives them from outside, as a user would.
"""
