"""Location types Sayso reads a meaning from (θ_env), so the edge can say when it got one it cannot.

The paper's θ_env is open: any `location_type` is accepted. The reasoner reads a place by the words in
it ("kitchen", "Hospital Ward 3", "party_room"): food preparation, care, children, play, a home, a
staff-only room, a shared passage, a workplace, a public hub. A location type with none of those words
is still accepted; the observation document then carries a warning saying it was read as an ordinary
place, and the reasoner's rationale says the same. These are the words of the reasoner's place reading
(`services/reasoner/rules/data/places.yaml`, read by `services/reasoner/rules/context.py`);
`tests/reasoner/test_hints.py` checks that every one of them is read as a place there, so the two
cannot drift apart silently.
"""

from __future__ import annotations

import re

PLACE_WORDS = (
    # food is prepared or eaten
    r"kitchens?", r"kitchenette", r"restaurants?", r"cafeteria", r"canteen", r"dining", r"diner", r"bakery",
    r"deli", r"butcher(?:y|s)?", r"food ?court", r"galley", r"pantry", r"cafe", r"café", r"bistro", r"bar", r"pub",
    r"catering", r"buffet", r"snack bar", r"mess hall", r"food prep",
    # care
    r"hospital", r"ward", r"clinic", r"nursing", r"care home", r"icu", r"infirmary", r"patient", r"elderly",
    r"hospice", r"retirement", r"rehab", r"emergency room", r"surgery", r"pharmacy",
    # children and play
    r"school", r"classroom", r"daycare", r"day care", r"nursery", r"kindergarten", r"preschool", r"playroom",
    r"playground", r"play area", r"kids", r"children", r"creche", r"toy ?store", r"toy ?shop", r"party",
    r"arcade", r"theat(?:er|re)", r"stage", r"studio", r"museum", r"gallery", r"game room", r"games room",
    # homes and staff-only rooms
    r"bedroom", r"living room", r"lounge", r"home", r"apartment", r"flat", r"house", r"dorm(?:itory)?",
    r"hotel room", r"guest room", r"suite", r"offices?", r"staff ?rooms?", r"meeting rooms?", r"break ?rooms?",
    r"locker rooms?", r"changing rooms?", r"study", r"cubicles?", r"workstations?",
    # shared passages
    r"lobby", r"foyer", r"corridor", r"hallway", r"bathroom", r"toilets?", r"restroom", r"waiting (?:room|area)",
    r"concourse", r"platform", r"gate", r"entrance", r"car park", r"parking", r"stairwell", r"reception",
    r"atrium", r"mall", r"library", r"cinema",
    # work
    r"workshop", r"garage", r"factory", r"warehouse", r"construction", r"lab(?:oratory)?", r"plant",
    r"shop floor", r"loading dock", r"maintenance", r"boiler room", r"site",
    # public hubs
    r"airports?", r"terminals?", r"stations?", r"platforms?", r"subway", r"metro", r"underground", r"stadiums?",
    r"arenas?", r"concert", r"malls?", r"shopping cent(?:er|re)", r"departure", r"arrivals?", r"concourse",
    r"ticket hall", r"plaza", r"square", r"embassy", r"festival", r"market",
)
_PLACE = re.compile(r"\b(?:" + "|".join(PLACE_WORDS) + r")\b")


def words_of(location_type: str) -> str:
    """`Hospital_Ward-3` → `hospital ward 3`: how the reasoner reads a location type."""
    return re.sub(r"[_\-.]+", " ", location_type.lower())


def recognised(location_type: str) -> bool:
    return _PLACE.search(words_of(location_type)) is not None


def unrecognised_warning(location_type: str) -> str | None:
    """The observation document's warning for a location type with no known place word, else None."""
    if recognised(location_type):
        return None
    return (f"location_type {location_type!r} names no place type Sayso knows (such as kitchen, corridor, ward, "
            "classroom, warehouse or lobby); it was accepted and read as an ordinary place, with no food, care, "
            "child, work or shared-space context. Use a known word if one fits.")
