# Words the message-quality figures read (services/reasoner/evaluation/quality.py).
# instruction_verbs: an urgent message should open with one of these (after an optional "please"),
# telling people what to do before anything else.
instruction_verbs: [move, leave, get, go, keep, stay, step, stand, stop, check, call, use, avoid, follow, help,
                    wait, back, clear, evacuate, exit, put, take, hold, cover, turn, close, open, warn, tell,
                    report, do, don't, never, run, hide, lock, shut, switch, unplug, remove, mind, watch, look,
                    listen, come, head, make, let, lie, sit, press, apply, send, find, bring, alert]
# openers that are not instructions: "warning:", "caution:" are registers, not what to do
labels: [warning, caution, attention, alert, danger, notice]
