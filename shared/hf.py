"""One lock around Hugging Face `from_pretrained` for the whole process.

transformers 5 builds models under a process-global "meta device" init context. In `sayso up` the edge
(Grad-CAM), perception (BLIP) and reasoner (MiniLM) load in parallel threads, and one thread's context
leaks into another's load: a parameter stays on the meta device and `.to(device)` fails with
"Cannot copy out of meta tensor". Loading one model at a time costs nothing that matters (startup only).
"""

from __future__ import annotations

import threading

MODEL_LOAD_LOCK = threading.RLock()
