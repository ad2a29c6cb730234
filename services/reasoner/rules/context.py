"""θ_env → modifiers: what the place and the people around change about a hazard.

The location type is free text ("kitchen", "party_room", "Hospital Ward 3"); it is matched by
meaning-bearing words, so a site's own names work without configuration. The place words are
`shared/data/places.yaml`, the file the edge's location-type warning reads too (`shared.places`).
"""

from __future__ import annotations

from dataclasses import dataclass

from services.reasoner.rules import lexicon as lx
from services.reasoner.rules.vocabulary import take
from shared.contracts import Context
from shared.places import words_of

_FOOD_PLACES = take("food_places")
_CARE_PLACES = take("care_places")
_CHILD_PLACES = take("child_places")
_PLAY_PLACES = take("play_places")
_HOME_PLACES = take("home_places")
_PRIVATE_PLACES = take("private_places")
_SHARED_PLACES = take("shared_places")
_WORK_PLACES = take("work_places")
_PUBLIC_HUB = take("public_hub")
_TRANSIT_PLACES = take("transit_places")
_OUTDOOR_PLACES = take("outdoor_places")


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
    outdoors: bool  # the open air: rain, a barbecue's smoke and people on the grass belong here
    vulnerable: bool  # children, elderly, patients present (θ_env flag or caption)
    crowd: bool
    people: int


def place_of(context: Context, caption: str) -> Place:
    loc = words_of(context.location_type)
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
        public_hub=(lx.found(_PUBLIC_HUB, loc) or lx.found(_TRANSIT_PLACES, loc)
                    or lx.found(_PUBLIC_HUB, caption)),
        outdoors=lx.found(_OUTDOOR_PLACES, loc),
        vulnerable=vulnerable,
        crowd=context.people_count >= 10 or lx.found(lx.CROWD, caption),
        people=context.people_count,
    )
