"""θ_env → modifiers: what the place and the people around change about a hazard.

The location type is free text ("kitchen", "party_room", "Hospital Ward 3"); it is matched by
meaning-bearing words, so a site's own names work without configuration.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from services.reasoner import lexicon as lx
from shared.contracts import Context

_FOOD_PLACES = lx.terms(
    r"kitchens?", r"kitchenette", r"restaurants?", r"cafeteria", r"canteen", r"dining(?: room| hall)?", r"diner",
    r"bakery", r"deli", r"butcher(?:y|s)?", r"food ?court", r"galley", r"pantry", r"cafe", r"café", r"bistro",
    r"bar", r"pub", r"catering", r"buffet", r"snack bar", r"mess hall", r"food prep",
)
_CARE_PLACES = lx.terms(
    r"hospital", r"ward", r"clinic", r"nursing(?: home)?", r"care home", r"icu", r"infirmary", r"patient",
    r"elderly", r"hospice", r"retirement", r"rehab", r"emergency room", r"er", r"surgery", r"pharmacy",
)
_CHILD_PLACES = lx.terms(
    r"school", r"classroom", r"daycare", r"day care", r"nursery", r"kindergarten", r"preschool", r"playroom",
    r"playground", r"play area", r"kids", r"children", r"creche", r"toy ?store", r"toy ?shop",
)
_PLAY_PLACES = lx.terms(
    r"playroom", r"play area", r"playground", r"party(?: room)?", r"toy ?store", r"toy ?shop", r"nursery",
    r"daycare", r"kindergarten", r"arcade", r"theat(?:er|re)", r"stage", r"studio", r"museum", r"gallery",
    r"game room", r"games room", r"bedroom", r"living room", r"lounge", r"home", r"apartment", r"house",
)
_HOME_PLACES = lx.terms(r"bedroom", r"living room", r"lounge", r"home", r"apartment", r"flat", r"house", r"dorm",
                        r"hotel room", r"guest room", r"suite")
_PRIVATE_PLACES = lx.terms(r"offices?", r"staff ?rooms?", r"meeting rooms?", r"break ?rooms?", r"locker rooms?",
                           r"changing rooms?", r"dorm(?:itory)?", r"study", r"cubicles?", r"workstations?")
_SHARED_PLACES = lx.terms(*lx.SHARED_PLACE_WORDS, r"atrium", r"mall", r"library", r"cinema")
_WORK_PLACES = lx.terms(r"workshop", r"(?<!parking )garage", r"factory", r"warehouse", r"construction(?: site)?",
                        r"lab(?:oratory)?", r"plant", r"shop floor", r"loading dock", r"maintenance",
                        r"boiler room", r"site")


@dataclass(frozen=True)
class Place:
    """What a location type and the people count mean for the rules."""

    food: bool  # food is prepared or eaten here: blades are tools
    care: bool  # patients, beds
    children: bool
    play: bool  # toys and props are expected
    home: bool
    private: bool  # home or a staff-only workplace: belongings there have an owner nearby
    shared: bool  # a lobby, corridor, toilet, waiting area: anyone passes, nobody owns it
    work: bool  # tools are expected
    public_hub: bool  # crowds, transit: unattended bags matter more
    vulnerable: bool  # children, elderly, patients present (θ_env flag or caption)
    crowd: bool
    people: int


def place_of(context: Context, caption: str) -> Place:
    loc = re.sub(r"[_\-.]+", " ", context.location_type.lower())
    vulnerable = context.vulnerable_present or lx.found(lx.VULNERABLE, caption)
    return Place(
        food=lx.found(_FOOD_PLACES, loc),
        care=lx.found(_CARE_PLACES, loc),
        children=lx.found(_CHILD_PLACES, loc),
        play=lx.found(_PLAY_PLACES, loc),
        home=lx.found(_HOME_PLACES, loc),
        private=lx.found(_HOME_PLACES, loc) or lx.found(_PRIVATE_PLACES, loc),
        shared=lx.found(_SHARED_PLACES, loc),
        work=lx.found(_WORK_PLACES, loc),
        public_hub=lx.found(lx.PUBLIC_HUB, loc) or lx.found(lx.PUBLIC_HUB, caption),
        vulnerable=vulnerable,
        crowd=context.people_count >= 10 or lx.found(lx.CROWD, caption),
        people=context.people_count,
    )
