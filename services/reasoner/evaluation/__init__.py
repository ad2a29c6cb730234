"""`sayso eval` (scores and message quality) and `sayso bench reasoner`."""
