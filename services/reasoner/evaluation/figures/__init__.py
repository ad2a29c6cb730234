"""The report's figures (matplotlib, Agg; no pyplot state): one module per figure, one shared style.

Each module's `draw(runs, ...)` returns a `matplotlib.figure.Figure`; `style.png` renders it. Every
figure compares the runs (one per reasoner) on the same rows, and stays readable without colour:
levels and reasoners each have a marker and a hatch besides their colour.
"""
