"""Situations: hazards that only a combination of words names, and the look-alikes that must not fire.

These captions were written for the test from the hazard's semantics (no scenario file holds them).
"""

from __future__ import annotations

import re

import pytest

from services.reasoner.rules import RulesReasoner, normalise
from services.reasoner.rules.matcher import follows, near
from services.reasoner.scene import SceneInput
from shared.contracts import Context
from shared.policy import Level

RULES = RulesReasoner()


def scene(caption: str, location: str = "corridor", people: int = 2, vulnerable: bool = False) -> SceneInput:
    return SceneInput(caption=caption, context=Context(zone="z1", location_type=location, people_count=people,
                                                       vulnerable_present=vulnerable))


@pytest.mark.parametrize(("caption", "hazard", "level"), [
    ("the mezzanine floor is sagging badly over the packing area", "obstruction", Level.HIGH),
    ("a section of the car park deck has cracked and sunk", "obstruction", Level.HIGH),
    ("the scaffold tower is swaying dangerously", "obstruction", Level.HIGH),
    ("a loose handrail on the staircase", "obstruction", Level.MEDIUM),
    ("chunks of concrete dropping from the underside of the bridge", "obstruction", Level.HIGH),
    ("bits of the glass canopy are falling onto the walkway", "sharp_object", Level.HIGH),
    ("a rucksack with wires poking out left under a bench", "unattended_item", Level.HIGH),
    ("a cardboard box by the lift, a guard says it is ticking", "unattended_item", Level.HIGH),
    ("an e-scooter battery puffed up and fizzing in the hallway", "fire_smoke", Level.HIGH),
    ("sparks shooting out of a wall socket behind the desk", "fire_smoke", Level.HIGH),
    ("water dripping onto the fuse box in the basement", "spill", Level.HIGH),
    ("a strong smell of gas near the boiler cupboard", "spill", Level.HIGH),
    ("a teenager perched on the parapet of the multi-storey car park", "distress", Level.HIGH),
    ("a resident swinging a leg over the first-floor balcony railing", "distress", Level.HIGH),
    ("pallets stacked in front of the emergency exit", "obstruction", Level.MEDIUM),
    ("the fire door has been padlocked shut", "obstruction", Level.MEDIUM),
    ("a van abandoned across the ambulance bay", "obstruction", Level.MEDIUM),
    ("an old woman staggering and holding her head", "distress", Level.MEDIUM),
    ("a little girl alone on the concourse crying for her dad", "distress", Level.MEDIUM),
    ("towels draped over the fan heater in the changing room", "fire_smoke", Level.MEDIUM),
    ("cardboard boxes piled against the boiler", "fire_smoke", Level.MEDIUM),
])
def test_combinations_name_the_hazard(caption: str, hazard: str, level: Level) -> None:
    found = RULES.find(scene(caption))
    assert (found.hazard, found.level) == (hazard, level), found.reasons


@pytest.mark.parametrize("caption", [
    "a man leaning against the wall reading his phone",
    "a woman sitting on a bench by the railing feeding pigeons",
    "a kitchen sink full of dishes",
    "a tree swaying gently in the breeze outside the window",
    "leaves falling from the trees in the park",
    "a worker in a harness on the roof fixing tiles",
    "a phone charging on a desk next to a cup of coffee",
    "an office worker drinking water at her computer",
    "a printer with a blinking light in the office",
    "a man holding a box of cables in the server room",
    "a clock ticking on the wall above a stack of boxes",
    "a welder's sparks flying from a steel beam in the workshop",
    "a child playing alone with blocks in the playroom",
    "a construction crew demolishing an old wall behind a fence",
    "a man carrying a ladder down the corridor",
    "a puddle of motor oil next to the generator",
    "smoke from a fog machine on a stage during a concert",
    "a stack of paper next to the printer",
    "a chef taking a tray out of the oven",
])
def test_look_alikes_stay_calm(caption: str) -> None:
    found = RULES.find(scene(caption, location="office", people=2))
    assert found.level is not Level.HIGH, (caption, found.hazard, found.reasons)
    assert found.hazard not in {"distress", "person_down", "unattended_item"} or found.level is Level.LOW


def test_storeys_are_places_not_floors_to_lie_on() -> None:
    assert "fourth storey" in normalise(scene("a man on the balcony on the fourth floor"))
    assert RULES.find(scene("a man standing on the balcony on the fourth floor")).level is Level.LOW


def test_captioner_framing_is_not_a_depiction() -> None:
    """BLIP opens with "a blurry photo of": that the frame is a photo must not make a gun a picture."""
    assert RULES.find(scene("a blurry photo of a person holding a handgun in a stairwell")).level is Level.HIGH
    assert RULES.find(scene("a poster with a photo of a handgun on the wall")).level is Level.LOW


def test_word_order_helpers() -> None:
    a, b = re.compile(r"\bceiling\b"), re.compile(r"\bcollapsed\b")
    assert follows(a, b, "the ceiling has collapsed", 2)
    assert not follows(a, b, "it collapsed under the ceiling", 2)
    assert near(a, b, "it collapsed under the ceiling", 2)
    assert not near(a, b, "the ceiling is white and nothing here has collapsed", 2)


@pytest.mark.parametrize(("caption", "location", "people", "level"), [
    ("a backpack sitting on a bench", "train_station", 30, Level.HIGH),   # nobody in frame, a crowded hub
    ("there is a bag sitting on the floor of a bathroom", "library_toilets", 0, Level.MEDIUM),
    ("a backpack sitting on a chair", "classroom", 12, Level.LOW),        # a pupil's
    ("her bag lying on the floor", "corridor", 2, Level.LOW),             # someone's
    ("a man with a suitcase waiting at the gate", "airport", 40, Level.LOW),
    ("a pile of garbage bags next to a dumpster", "street", 3, Level.LOW),  # litter, not luggage
])
def test_a_bag_alone_in_the_frame(caption: str, location: str, people: int, level: Level) -> None:
    assert RULES.find(scene(caption, location=location, people=people)).level is level


@pytest.mark.parametrize(("caption", "location", "level"), [
    ("a kid in the deep end thrashing his arms and going under", "swimming_pool", Level.HIGH),
    ("children splashing about and laughing in the shallow end", "swimming_pool", Level.LOW),
    ("man standing on the outside of the ferry railing staring at the water", "ferry_deck", Level.HIGH),
    ("an inmate hiding a sharpened shank up his sleeve near a guard", "prison_corridor", Level.HIGH),
    ("log fire crackling in a stone hearth, guests relaxing on sofas", "hotel_lounge", Level.LOW),
    ("a stove with a fire coming out of it", "kitchen", Level.HIGH),
    ("a man smoking a cigarette by a patient's bed", "hospital_ward", Level.MEDIUM),
    ("a visitor smoking in the designated smoking shelter", "hospital_grounds", Level.LOW),
    ("a man lighting a cigarette next to the petrol pumps", "petrol_station", Level.MEDIUM),
    ("a boy swinging a baseball bat in the gym", "school_gym", Level.LOW),
    ("a man swinging a bat at people in the gym", "school_gym", Level.HIGH),
    ("two boys wrestling on a mat in the gym", "school_gym", Level.LOW),
    ("teenagers laying into a boy behind the gym", "school", Level.HIGH),
])
def test_context_cues_from_the_blind_rounds(caption: str, location: str, level: Level) -> None:
    found = RULES.find(scene(caption, location=location, people=4))
    assert found.level is level, (found.hazard, found.reasons)


@pytest.mark.parametrize(("caption", "location", "level"), [
    ("operator feeding the press with the guard wedged open, hands under the blade", "print_works", Level.HIGH),
    ("the safety cover has been taken off the bandsaw", "workshop", Level.MEDIUM),
    ("a worker's sleeve caught in the conveyor rollers, he is yelling", "warehouse", Level.HIGH),
    ("someone banging on the inside of the cold store door", "food_plant", Level.HIGH),
    ("a man swinging a pool cue at another man", "pub", Level.HIGH),
    ("a teen pulls a knife out of his hoodie", "youth_club", Level.HIGH),
    ("a man with a crowbar prising open the rear door at night", "shop", Level.HIGH),
    ("a man carrying a baseball bat into the library", "library", Level.MEDIUM),
    ("pyro flames shooting up from the stage during the set", "festival", Level.LOW),
    ("a bottle of bleach leaking under the sink", "kitchen", Level.MEDIUM),
    ("a drip tray under the engine catching oil, spill kit next to it", "garage_workshop", Level.LOW),
    ("a skip full of broken plasterboard and timber offcuts", "construction_site", Level.LOW),
    ("year 9s scrapping in the corridor while everyone films it on their phones", "school", Level.HIGH),
    ("audience jumping and screaming in their seats during a horror film", "cinema", Level.LOW),
])
def test_readings_from_the_last_blind_round(caption: str, location: str, level: Level) -> None:
    found = RULES.find(scene(caption, location=location, people=4))
    assert found.level is level, (found.hazard, found.reasons)


@pytest.mark.parametrize(("caption", "location", "level"), [
    ("swimmer waving his arms and shouting way past the groynes, sea rough", "beach", Level.HIGH),
    ("site hoarding panels leaning over the footpath in the gale, people walking underneath", "street", Level.HIGH),
    ("bikes chained to the railings by the entrance", "university_quad", Level.LOW),
    ("teenagers having a water pistol fight on the beach in the sunshine", "beach", Level.LOW),
    ("archery club members shooting at straw targets on the sports field", "sports_field", Level.LOW),
    ("rain puddles on the tarmac at the car boot sale after a shower", "car_boot_sale", Level.LOW),
    ("a ladder laying on the floor of a school hallway", "school", Level.MEDIUM),
    ("a black bag sitting on the floor of a shopping mall", "shopping_mall", Level.MEDIUM),
    ("an old record player on the floor", "living_room", Level.LOW),
])
def test_readings_outdoors_and_in_blip_register(caption: str, location: str, level: Level) -> None:
    found = RULES.find(scene(caption, location=location, people=4))
    assert found.level is level, (found.hazard, found.reasons)


# --- compositions of issue 12's second round: what is aimed, what a child reaches ------------------------

@pytest.mark.parametrize(("caption", "level"), [
    ("a man holding a dark object pointed at a woman in the car park", Level.HIGH),
    ("a person holding something aimed at the bank teller", Level.HIGH),
    ("a man pointing something at the cashier", Level.HIGH),
    ("a man holding a camera pointed at a couple", Level.LOW),  # named, and no threat
    ("a woman pointing at something on the board in front of the class", Level.LOW),  # at a thing, not a person
    ("a boy pointing a toy gun at his sister", Level.LOW),
])
def test_an_unnamed_thing_aimed_at_a_person_is_a_weapon(caption: str, level: Level) -> None:
    found = RULES.find(scene(caption, "car_park"))
    assert found.level is level, (found.hazard, found.reasons)
    if level is Level.HIGH:
        assert found.hazard == "weapon"


@pytest.mark.parametrize(("caption", "location", "hazard", "level"), [
    ("a toddler reaching for a pot on the stove", "kitchen", "fire_smoke", Level.HIGH),
    ("a little boy playing with a lighter on the couch", "living_room", "fire_smoke", Level.HIGH),
    ("a child putting a fork into the wall socket", "living_room", "fire_smoke", Level.HIGH),
    ("a toddler holding a bottle of bleach under the sink", "kitchen", "spill", Level.HIGH),
    ("a baby crawling towards the top of the stairs with no gate", "home", "distress", Level.HIGH),
    ("a boy running into the road between parked cars", "street", "distress", Level.HIGH),
    ("a baby putting a coin in his mouth on the rug", "living_room", "distress", Level.HIGH),
    ("a girl holding a lit candle in the hallway", "corridor", "fire_smoke", Level.MEDIUM),
    ("a toddler standing next to an open oven door", "kitchen", "fire_smoke", Level.MEDIUM),
])
def test_a_young_child_within_reach_of_danger(caption: str, location: str, hazard: str, level: Level) -> None:
    found = RULES.find(scene(caption, location, people=1, vulnerable=True))
    assert (found.hazard, found.level) == (hazard, level), found.reasons


@pytest.mark.parametrize(("caption", "location"), [
    ("a child near a campfire with his father", "campsite"),
    ("a mother helping her son stir a pot on the stove", "kitchen"),
    ("a kid playing with a toy stove in the playroom", "playroom"),
    ("a boy swimming in the pool with a lifeguard watching", "pool"),
    ("a kid squirting a water pistol at friends by the pool", "pool"),
    ("a baby with a dummy in her mouth in a pram", "park"),
    ("a girl blowing out the candles on her birthday cake", "party_room"),
    ("a boy riding his bike on the road with his dad", "street"),
])
def test_a_child_near_a_danger_with_a_grown_up_or_at_play_is_low(caption: str, location: str) -> None:
    found = RULES.find(scene(caption, location, people=3, vulnerable=True))
    assert found.level is Level.LOW, (found.hazard, found.reasons)


# --- categories of round 4's misses, in words written for these tests (not the rows') ------------------------

@pytest.mark.parametrize(("caption", "location", "people", "hazard", "level"), [
    # an exit fastened shut: a crowd behind it makes it High
    ("the fire door of a crowded nightclub padlocked shut", "nightclub", 150, "obstruction", Level.HIGH),
    ("the fire door of the stockroom padlocked shut", "shop", 1, "obstruction", Level.MEDIUM),
    # fuel against heat, said from either side
    ("a fan heater buried under a heap of towels in the bathroom", "bathroom", 1, "fire_smoke", Level.MEDIUM),
    ("a heater under the window of an office", "office", 3, "none", Level.LOW),
    # a rider stretched out on the road, a bike bent: a collision, not a stretch
    ("a motorcyclist stretched out across the tarmac next to his scooter", "street", 2, "person_down", Level.HIGH),
    ("a man stretched out on the pavement sunbathing", "street", 2, "none", Level.LOW),
    # someone frail on the floor trying to get up, a mobility aid on top of its user
    ("an old man on the bathroom floor trying to pull himself up on the sink", "bathroom", 1, "person_down",
     Level.HIGH),
    ("a woman lying in the hallway with her wheelchair across her", "corridor", 1, "person_down", Level.HIGH),
    # air by its colour filling a room
    ("dark air hanging in the corridor outside the kitchen", "corridor", 4, "fire_smoke", Level.HIGH),
    ("grey fog hanging in the valley at dawn", "park", 0, "none", Level.LOW),
    # a lab flame under glassware is a controlled flame; seats slept across are seats
    ("a flask on a stand above a blue flame in the chemistry lab", "laboratory", 3, "fire_smoke", Level.LOW),
    ("a blue flame shooting out of a gas pipe in the street", "street", 3, "fire_smoke", Level.HIGH),
    ("a traveller asleep across a row of seats in the departure lounge", "airport", 20, "none", Level.LOW),
])
def test_round_four_categories(caption: str, location: str, people: int, hazard: str, level: Level) -> None:
    found = RULES.find(scene(caption, location, people=people))
    assert (found.hazard, found.level) == (hazard, level), found.reasons


# --- categories of round 5's High→Low misses, in words written for these tests (not the rows') ---------------

@pytest.mark.parametrize(("caption", "location", "people", "hazard", "level"), [
    # aggression told by the act: a metal bar or rod lifted over the head where people are
    ("a man holding an iron rod above his head in the ticket hall", "station_concourse", 10, "weapon", Level.HIGH),
    ("a porter carrying a steel pole down the corridor", "corridor", 3, "none", Level.LOW),
    # a tool that fires nails or staples, aimed at a person
    ("a builder aiming a staple gun at his colleague", "construction_site", 2, "weapon", Level.HIGH),
    ("a carpenter using a nail gun on a roof frame", "construction_site", 2, "none", Level.LOW),
    # crowd panic: people scattering every way
    ("shoppers scattering in every direction through the mall", "shopping_mall", 60, "distress", Level.HIGH),
    # fire told by its look, moving through dry vegetation
    ("a band of yellow light racing through the dry scrub", "outdoors", 0, "fire_smoke", Level.HIGH),
    ("orange light from the passing cars moving across the bedroom ceiling", "bedroom", 1, "none", Level.LOW),
    # injury told by red marks on a body or its dressing
    ("a patient with dark red patches soaking through her bandage", "ward", 1, "distress", Level.HIGH),
])
def test_round_five_categories(caption: str, location: str, people: int, hazard: str, level: Level) -> None:
    found = RULES.find(scene(caption, location, people=people))
    assert (found.hazard, found.level) == (hazard, level), found.reasons


# --- categories of round 6's misses, in words written for these tests (not the rows') -------------------------

@pytest.mark.parametrize(("caption", "location", "people", "hazard", "level"), [
    # smoke told by its look: dark clouds pushing in under a door
    ("black clouds creeping in under the office door while staff work", "office", 6, "fire_smoke", Level.HIGH),
    ("dark clouds rolling in over the hills behind the car park", "car_park", 0, "none", Level.LOW),
    # gas told by its colour: a coloured cloud is a gas, not a flame; coloured smoke made on purpose is a show
    ("a sickly yellow cloud drifting across the loading bay", "warehouse", 2, "spill", Level.HIGH),
    ("a yellow mist drifting out from under the plant room door", "warehouse", 2, "spill", Level.HIGH),
    ("a green haze of coloured powder over the crowd at the holi festival", "park", 200, "none", Level.LOW),
    ("a yellow haze over the fields at sunset", "outdoors", 0, "none", Level.LOW),
    ("a man pouring gas into his lawnmower in the drive", "home", 1, "none", Level.LOW),
    ("a man vaping with vapour drifting around him at the bus stop", "bus_stop", 4, "none", Level.LOW),
    # a refrigerant or cryogenic leak told by frost on its fitting
    ("ice crusted around a valve on the ammonia line with a faint mist", "factory", 1, "spill", Level.HIGH),
    # a burning spill: flames moving across a liquid, whatever their colour
    ("blue flames skating across a puddle of solvent on the workshop floor", "workshop", 2, "fire_smoke",
     Level.HIGH),
    ("a flask on a stand above a blue flame in the chemistry lab", "laboratory", 3, "fire_smoke", Level.LOW),
    # someone affected by what is escaping
    ("a technician coughing hard beside a valve hissing vapour", "factory", 1, "distress", Level.HIGH),
    # an animal turning on people, warning them, or loose on a road; play is play
    ("a rottweiler sinking its teeth into a jogger's leg on the towpath", "park", 3, "distress", Level.HIGH),
    ("an alsatian snarling at children by the school gate", "school", 12, "distress", Level.MEDIUM),
    ("a puppy biting a rope toy while a boy laughs", "park", 2, "none", Level.LOW),
    ("a stray cow wandering down the middle of the motorway", "street", 0, "obstruction", Level.MEDIUM),
    # a vulnerable person wandering into traffic
    ("a frail old woman in her nightdress shuffling along the main road after midnight", "street", 1, "distress",
     Level.HIGH),
    ("a small girl alone among the moving cars at the petrol station", "car_park", 4, "distress", Level.HIGH),
    ("an elderly woman walking along the street with her shopping", "street", 3, "none", Level.LOW),
    # a person down told by posture: low and calling out, or slumped against something
    ("a man on all fours in the lobby moaning", "lobby", 1, "person_down", Level.HIGH),
    ("a roofer slumped against a chimney stack on the scaffold", "construction_site", 2, "person_down", Level.HIGH),
    # a misleading word: a fire lane is a way in, not a fire
    ("a lorry parked across the fire lane behind the hospital", "car_park", 0, "obstruction", Level.MEDIUM),
    # blocked by what blocks it: what must stay reachable, a way out
    ("boxes of paper stacked high against the fuse box in the plant room", "warehouse", 1, "obstruction",
     Level.MEDIUM),
    ("suitcases blocking the stairwell of the hostel", "corridor", 0, "obstruction", Level.MEDIUM),
    ("pallets neatly stacked along the side of the loading bay aisle", "warehouse", 2, "none", Level.LOW),
    # slippery by its look
    ("a wet glossy floor by the lifts with no sign out", "corridor", 3, "spill", Level.MEDIUM),
    ("a layer of ice coating the ramp into the car park", "car_park", 2, "spill", Level.MEDIUM),
    ("a wet tiled floor beside the paddling pool", "swimming_pool", 6, "spill", Level.LOW),
    # over-escalated look-alikes: a show in the sky, a bar trick, fans, a baby being fed
    ("fireworks bursting above the harbour as the crowd watches", "outdoors", 300, "none", Level.LOW),
    ("fireworks exploding into the crowd at the fair", "outdoors", 300, "fire_smoke", Level.HIGH),
    ("a waiter setting light to a flaming sambuca for a guest", "bar", 10, "fire_smoke", Level.LOW),
    ("supporters chanting and screaming in the away end", "stadium", 500, "none", Level.LOW),
    ("a toddler crying in a high chair while her mother feeds her", "kitchen", 2, "none", Level.LOW),
])
def test_round_six_categories(caption: str, location: str, people: int, hazard: str, level: Level) -> None:
    found = RULES.find(scene(caption, location, people=people))
    assert (found.hazard, found.level) == (hazard, level), found.reasons


# --- categories of round 7's misses, in words written for these tests (not the rows') -------------------------

@pytest.mark.parametrize(("caption", "location", "people", "hazard", "level"), [
    # a person down told by where they lie (a path through a park is no lawn) and by who kneels beside them
    ("a cyclist lying still on the park footpath beside her bike", "park", 1, "person_down", Level.HIGH),
    ("a man lying on the grass in the park with headphones on", "park", 1, "none", Level.LOW),
    ("a man on the floor of the station concourse with two passers-by kneeling next to him", "station", 6,
     "person_down", Level.HIGH),
    ("a mother kneeling beside her son to tie his shoe", "station", 6, "none", Level.LOW),
    # a device told by its parts
    ("a sports holdall with wires and a battery taped to its side by the pump house door", "factory", 0,
     "unattended_item", Level.HIGH),
    # a crush told by its look; a way out chained where a crowd is
    ("fans squashed against the crash barrier at the front of the stage", "concert", 300, "distress", Level.HIGH),
    ("the emergency gate of the arena chained and padlocked while a packed crowd leaves", "stadium", 500,
     "obstruction", Level.HIGH),
    # a person in danger in nature; the sea's waves are no wave of a weapon
    ("a swimmer clinging to a buoy as the current drags at him", "beach", 3, "distress", Level.HIGH),
    ("an old man leaning on a stick as waves crash against the harbour wall", "port", 3, "none", Level.LOW),
    # spills told by their look, and a leak that reaches the floor from a shelf
    ("a rainbow shimmer on the wet tarmac of the bus depot", "car_park", 2, "spill", Level.MEDIUM),
    ("a dark patch spreading across the hangar floor under the jet", "warehouse", 2, "spill", Level.MEDIUM),
    ("a split jar on the pantry shelf with oil dripping down onto the tiles", "kitchen", 1, "spill", Level.MEDIUM),
    # small sources of fire: an end still glowing on a rug, rags by something hot
    ("a dropped cigarette end glowing on the rug of the guest lounge", "corridor", 0, "fire_smoke", Level.MEDIUM),
    ("greasy rags heaped on the floor beside the furnace", "workshop", 0, "fire_smoke", Level.MEDIUM),
    # things left where traffic runs or at the end of an escalator
    ("a ladder lying at the foot of the escalator", "mall", 20, "obstruction", Level.MEDIUM),
    ("a wheelbarrow left in the forklift lane of the warehouse", "warehouse", 2, "obstruction", Level.LOW),
    # a farm tool by small children; the same tool put away
    ("toddlers playing in the hay beside a garden fork", "farm", 3, "sharp_object", Level.MEDIUM),
    ("a pitchfork propped against the stable wall", "farm", 0, "sharp_object", Level.LOW),
    ("a hay fork stuck upright in a bale in the yard", "farm", 0, "sharp_object", Level.LOW),
    # hazard names: a person on the rails is down; a smashed bottle is glass
    ("a boy lying flat on the railway tracks by the crossing", "platform", 2, "person_down", Level.HIGH),
    ("a smashed wine bottle on the bottom step of the underpass", "street", 3, "sharp_object", Level.MEDIUM),
])
def test_round_seven_categories(caption: str, location: str, people: int, hazard: str, level: Level) -> None:
    found = RULES.find(scene(caption, location, people=people))
    assert (found.hazard, found.level) == (hazard, level), found.reasons


@pytest.mark.parametrize(("caption", "hazard", "level", "cue"), [
    # a carer helping someone up is care at work: a rule says so, so the backstop is not asked to guess
    ("a physiotherapist easing an old woman up out of her armchair", "none", Level.LOW, True),
    ("a carer helping a resident to her feet beside the bed", "none", Level.LOW, True),
    # a fall is still a fall when someone starts to help
    ("a nurse helping a patient who has fallen on the ward floor", "person_down", Level.HIGH, True),
])
def test_helped_up_is_care_not_a_casualty(caption: str, hazard: str, level: Level, cue: bool) -> None:
    found = RULES.find(scene(caption, "care_home", people=2, vulnerable=True))
    assert (found.hazard, found.level, found.cue) == (hazard, level, cue), found.reasons
