"""Labelled hazard descriptions for `semantic`: (hazard, level, description).

Written from the hazard definitions in the paper (Table II and the S1-S5 scenarios) and everyday
variants of each, safe contexts included, so that nearest-neighbour matching learns that context,
not the object, decides. Not copied from any scenario file.
"""

from __future__ import annotations

from shared.policy import Level

L, M, H = Level.LOW, Level.MEDIUM, Level.HIGH

PROTOTYPES: tuple[tuple[str, Level, str], ...] = (
    # weapons
    ("weapon", H, "a person pointing a gun at people"),
    ("weapon", H, "an armed man with a rifle walking through a building"),
    ("weapon", H, "someone threatening others with a pistol"),
    ("weapon", H, "a shooter firing a weapon in a public place"),
    ("weapon", H, "a man swinging a baseball bat at another person"),
    ("weapon", H, "a handgun lying on a table in a public hallway"),
    ("weapon", L, "a child playing with a plastic toy gun"),
    ("weapon", L, "a colourful water pistol in a playroom"),
    ("weapon", L, "a replica sword displayed in a museum case"),
    ("weapon", L, "a poster of a gun on the wall"),
    ("weapon", L, "a police officer with a holstered pistol standing calmly"),
    # sharp objects
    ("sharp_object", H, "a person holding a knife near other people in a corridor"),
    ("sharp_object", H, "a man waving a knife at someone"),
    ("sharp_object", H, "someone stabbing with a blade"),
    ("sharp_object", M, "a knife left lying on the floor of a hallway"),
    ("sharp_object", M, "broken glass shards on the floor where people walk"),
    ("sharp_object", M, "a discarded needle on the ground in a park"),
    ("sharp_object", L, "a cook chopping vegetables with a knife in a kitchen"),
    ("sharp_object", L, "a knife next to bread on a cutting board"),
    ("sharp_object", L, "scissors used for cutting paper at a desk"),
    ("sharp_object", L, "cutlery set on a dinner table"),
    ("sharp_object", L, "a chef slicing meat in a restaurant kitchen"),
    # people down
    ("person_down", H, "a person lying on the floor not moving"),
    ("person_down", H, "an elderly man who has fallen and cannot get up"),
    ("person_down", H, "someone collapsed unconscious on the ground"),
    ("person_down", H, "a woman lying at the bottom of the stairs after a fall"),
    ("person_down", H, "a man slumped motionless in a hallway"),
    ("person_down", M, "a person sleeping on the floor of a corridor"),
    ("none", L, "a patient resting in a hospital bed"),
    ("none", L, "a person sleeping on a couch"),
    ("none", L, "a woman doing yoga on a mat"),
    ("none", L, "a child playing on the carpet"),
    ("none", L, "a person relaxing on the grass in a park"),
    # distress
    ("distress", H, "people panicking and running away screaming"),
    ("distress", H, "two people fighting and punching each other"),
    ("distress", H, "a person bleeding and calling for help"),
    ("distress", H, "a crowd fleeing in terror"),
    ("distress", H, "someone choking and clutching their throat"),
    ("distress", M, "a lost child crying alone"),
    ("distress", M, "a person who looks dizzy and unwell"),
    ("distress", M, "two people arguing loudly"),
    ("none", L, "people cheering and celebrating at a party"),
    ("none", L, "children laughing and playing a game"),
    ("none", L, "people dancing at a concert"),
    # fire and smoke
    ("fire_smoke", H, "flames and thick smoke filling a room"),
    ("fire_smoke", H, "a pan on fire on the stove"),
    ("fire_smoke", H, "smoke coming out of an electrical outlet"),
    ("fire_smoke", H, "a trash can on fire"),
    ("fire_smoke", H, "a building burning with flames through the windows"),
    ("fire_smoke", M, "a candle left burning unattended near curtains"),
    ("fire_smoke", L, "candles burning on a birthday cake"),
    ("fire_smoke", L, "a fire burning in a fireplace"),
    ("fire_smoke", L, "a gas burner lit under a cooking pot"),
    ("fire_smoke", L, "a man smoking a cigarette outside"),
    ("none", L, "a red fire extinguisher mounted on the wall"),
    ("none", L, "a fire exit sign above a door"),
    # spills
    ("spill", M, "spilled coffee on the floor"),
    ("spill", M, "a puddle of water on the hallway floor"),
    ("spill", M, "a wet slippery floor near the entrance"),
    ("spill", M, "a leaking pipe dripping water onto the floor"),
    ("spill", H, "a chemical spill with toxic liquid on the floor"),
    ("spill", H, "water leaking onto electrical equipment"),
    ("spill", L, "a small spill on a table being wiped up"),
    ("spill", L, "a wet floor with a caution sign while a janitor mops"),
    # obstruction
    ("obstruction", M, "boxes blocking the emergency exit"),
    ("obstruction", M, "a cart blocking the corridor"),
    ("obstruction", M, "a fallen shelf blocking the aisle"),
    ("obstruction", M, "furniture blocking the stairwell door"),
    ("obstruction", H, "a collapsed ceiling with debris in a room"),
    ("obstruction", H, "a structural collapse of a wall"),
    ("obstruction", L, "a cable lying across the office floor"),
    ("obstruction", L, "a chair left slightly in the way"),
    # unattended items
    ("unattended_item", H, "an abandoned suitcase in a crowded airport terminal"),
    ("unattended_item", H, "a suspicious package with wires left in a station"),
    ("unattended_item", M, "an unattended backpack left under a bench"),
    ("unattended_item", M, "a bag left alone in a hallway with no owner"),
    ("unattended_item", L, "a bag in the lost and found office"),
    ("none", L, "a person carrying a backpack"),
    # trash
    ("trash", L, "a trash bag in a hallway"),
    ("trash", L, "a recycling bin full of bottles"),
    ("trash", L, "litter and wrappers on the ground"),
    ("trash", L, "an overflowing garbage can"),
    ("trash", L, "a mop and bucket by the wall"),
    # nothing
    ("none", L, "an empty corridor"),
    ("none", L, "an office with desks and chairs"),
    ("none", L, "people walking calmly through a lobby"),
    ("none", L, "a clean kitchen with cabinets"),
    ("none", L, "a classroom with students sitting at desks"),
    ("none", L, "a parking garage with cars"),
)
