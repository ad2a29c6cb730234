"""Situations: hazards that live in how two words combine, not in one word.

The lexicon's detectors start from an object or a posture ("knife", "lying on the floor"). Some
dangers have no such word: a structure *and* a failure verb ("the deck has cracked and sunk"),
material *and* a downward motion ("bits are falling"), a container *and* a trigger cue ("a parcel
… ticking"), a battery *and* a runaway sign, electrics *and* sparks or water, a person *and* an
edge. Each reading below pairs two open word families (data: `data/situations.yaml`)
within a few words, in the order a caption states them, and names the hazard and level the paper's
criteria give that combination. They are added to the rules' detectors: the highest level wins.
"""

from __future__ import annotations

import re

from services.reasoner.findings import Finding
from services.reasoner.rules import lexicon as lx
from services.reasoner.rules.context import Place
from services.reasoner.rules.matcher import follows, near
from services.reasoner.rules.vocabulary import take
from shared.policy import Level

LOW, MEDIUM, HIGH = Level.LOW, Level.MEDIUM, Level.HIGH
_VIOLENTLY = take("violently")
_GLASS = take("glass_material")
_NOT_A_LEAK = take("not_a_leak")
_AMBULANCE_THERE = take("ambulance_there")
_EXIT_CLEAR = take("exit_clear")


# --- structures that fail -----------------------------------------------------------------------
STRUCTURE = take("structure")
FAILING = take("failing")
DAMAGED = take("damaged")
DAMAGED_ADJ = take("damaged_adj")
_NATURAL_SWAY = take("natural_sway")
_MANAGED = take("managed")
_STILL = take("still")
_BADLY = take("badly")


def structure_failing(t: str, place: Place) -> Finding | None:
    if lx.CONTAINED_DEBRIS.search(t):
        return None  # broken plasterboard in a skip is waste, not a failing wall
    severe = follows(STRUCTURE, FAILING, t, 5) or follows(FAILING, STRUCTURE, t, 1)
    damaged = follows(STRUCTURE, DAMAGED, t, 4) or follows(DAMAGED_ADJ, STRUCTURE, t, 1)
    if not (severe or damaged):
        return None
    if lx.found(_STILL, t) and not severe:
        return None
    if severe and lx.found(_NATURAL_SWAY, t) and not _VIOLENTLY.search(t):
        severe = False  # a marquee swaying in the breeze is what marquees do
    managed = lx.found(_MANAGED, t)
    if damaged and _BADLY.search(t):
        severe = True  # "sagging badly", "dangerously cracked": the speaker says it is about to go
    if severe and not managed:
        return Finding("obstruction", HIGH, ["a structure is failing (collapsing, sinking or unstable)"], 1)
    if managed:
        return Finding("obstruction", MEDIUM, ["damaged structure, cordoned off or under repair"])
    return Finding("obstruction", MEDIUM, ["damaged structure: cracked, loose, leaning or missing parts"])


# --- material coming down -----------------------------------------------------------------------
MATERIAL = take("material")
LOAD = take("load")
COMING_DOWN = take("coming_down")
_NOT_MATERIAL = take("not_material")
_OVERHEAD = take("overhead")


def material_falling(t: str, place: Place) -> Finding | None:
    fabric = near(MATERIAL, COMING_DOWN, t, 4)
    load = near(LOAD, COMING_DOWN, t, 4) and lx.found(_OVERHEAD, t)
    if not (fabric or load):
        return None
    if lx.found(_NOT_MATERIAL, t) and not lx.found(_OVERHEAD, t):
        return None
    glass = _GLASS.search(t) is not None
    hazard = "sharp_object" if glass else "obstruction"
    if place.people > 0 or place.public_hub or lx.found(_OVERHEAD, t) or lx.found(lx.PERSON, t):
        return Finding(hazard, HIGH, ["material is coming down where people are"], 1)
    return Finding(hazard, MEDIUM, ["material has come down or is coming loose"])


# --- devices, batteries, electrics, gas ----------------------------------------------------------
CONTAINER = take("container")
TICKING = take("ticking")
TRIGGER = take("trigger")
WEAK_TRIGGER = take("weak_trigger")
_BENIGN_BEEP = take("benign_beep")
_POWDER_SAFE = take("powder_safe")


def device(t: str, place: Place) -> Finding | None:
    sound = lx.found(TICKING, t) and not lx.found(_BENIGN_BEEP, t)  # a clock ticks, a microwave beeps
    strong = lx.found(CONTAINER, t) and (lx.found(TRIGGER, t) or sound)
    weak = (near(CONTAINER, WEAK_TRIGGER, t, 8) and lx.found(lx.UNATTENDED, t) and not place.food
            and not lx.found(_POWDER_SAFE, t))
    if not (strong or weak):
        return None
    return Finding("unattended_item", HIGH, ["an item with a trigger cue (ticking, wires, timer, powder)"], 1)


BATTERY = take("battery")
RUNAWAY = take("runaway")
ELECTRIC = take("electric")
SPARKING = take("sparking")
WET = take("wet")
_SPARK_SAFE = take("spark_safe")
GAS = take("gas")
ESCAPING = take("escaping")


# oil by a generator is a slip hazard; a water cooler holds its water
_NOT_CONDUCTIVE = take("not_conductive")


def battery_runaway(t: str, place: Place) -> Finding | None:
    if near(BATTERY, RUNAWAY, t, 5):
        return Finding("fire_smoke", HIGH, ["a battery or device overheating (thermal runaway risk)"], 1)
    return None


def electrical(t: str, place: Place) -> Finding | None:
    if near(ELECTRIC, SPARKING, t, 5) and not lx.found(_SPARK_SAFE, t):
        return Finding("fire_smoke", HIGH, ["electrics sparking, scorched or melting"], 1)
    if near(ELECTRIC, WET, t, 6) and not _NOT_CONDUCTIVE.search(t):
        return Finding("spill", HIGH, ["water where there are live electrics"], 1)
    return None


def gas_leak(t: str, place: Place) -> Finding | None:
    if near(GAS, ESCAPING, t, 5) and not _NOT_A_LEAK.search(t):
        return Finding("spill", HIGH, ["escaping gas"], 1)
    return None


# --- fuel against a heat source ----------------------------------------------------------------------
COMBUSTIBLE = take("combustible")
HEAT_SOURCE = take("heat_source")
_TOUCHING = take("touching")


def combustibles_by_heat(t: str, place: Place) -> Finding | None:
    """Fuel against something hot: not a fire yet, but one waiting to happen (Medium)."""
    for fuel in COMBUSTIBLE.finditer(t):
        rest = t[fuel.end():]
        for link in _TOUCHING.finditer(rest):  # "rags on the floor next to the boiler": the link nearest the heat
            if len(rest[:link.start()].split()) > 4:
                break
            heat = HEAT_SOURCE.search(rest, link.end())
            if heat is not None and len(rest[link.end():heat.start()].split()) <= 3:
                return Finding("fire_smoke", MEDIUM, ["something that burns against a heat source"])
    for hot in HEAT_SOURCE.finditer(t):  # the same, said from the heat's side ("a heater under a pile of clothes")
        rest = t[hot.end():]
        gap = _TOUCHING.search(rest)
        if gap is None or len(rest[:gap.start()].split()) > 2:
            continue
        burns = COMBUSTIBLE.search(rest, gap.end())
        if burns is not None and len(rest[gap.end():burns.start()].split()) <= 3:
            return Finding("fire_smoke", MEDIUM, ["something that burns against a heat source"])
    return None


# --- people at an edge ---------------------------------------------------------------------------
STRONG_CLIMB = take("strong_climb")
CLIMBING = take("climbing")
EDGE_HIGH = take("edge_high")
ROOF = take("roof")
EDGE_LOW = take("edge_low")
_GAP_WORDS = take("edge_filler")
_SECURED = take("secured")


def _onto(verbs: re.Pattern[str], edges: re.Pattern[str], t: str, *, loose: bool = False) -> bool:
    """A climbing verb whose object, after a few determiners and adjectives, is an edge. `loose`:
    any words may stand between, up to three ("on the outside of the ferry railing")."""
    filler = re.compile(r"[\w'-]+" if loose else _GAP_WORDS)
    for a in verbs.finditer(t):
        words = t[a.end():].split()
        for k in range(0, (3 if loose else 4) + 1):
            if k and not filler.fullmatch(words[k - 1] if k <= len(words) else ""):
                break
            if edges.match(" ".join(words[k:])):
                return True
    return False


def at_edge(t: str, place: Place) -> Finding | None:
    if not lx.found(lx.PERSON, t) or lx.found(_SECURED, t):
        return None
    if not (_onto(STRONG_CLIMB, EDGE_HIGH, t, loose=True) or _onto(STRONG_CLIMB, EDGE_LOW, t)
            or _onto(STRONG_CLIMB, ROOF, t) or _onto(CLIMBING, EDGE_HIGH, t)):
        return None
    return Finding("distress", HIGH, ["a person on or over an edge, at risk of falling from height"], 1)


# --- someone in the water -----------------------------------------------------------------------------
WATER = take("water")
SUBMERGING = take("submerging")
_WATER_PLAY = take("water_play")


def in_the_water(t: str, place: Place) -> Finding | None:
    if lx.found(WATER, t) and lx.found(SUBMERGING, t) and lx.found(lx.PERSON, t) and not lx.found(_WATER_PLAY, t):
        return Finding("distress", HIGH, ["someone in difficulty in the water"], 1)
    return None


# --- a machine guard defeated ------------------------------------------------------------------------
GUARD = take("machine_guard")
DEFEATED = take("defeated")
HANDS_IN = take("hands_in")


def guard_defeated(t: str, place: Place) -> Finding | None:
    if not near(GUARD, DEFEATED, t, 3):
        return None
    if lx.found(HANDS_IN, t):
        return Finding("sharp_object", HIGH, ["hands inside a machine whose guard is defeated"], 1)
    return Finding("sharp_object", MEDIUM, ["a machine guard removed, wedged open or bypassed"])


# --- medicines left open, debris where aircraft land ----------------------------------------------------
MEDICINES = take("medicines")
UNSECURED = take("unsecured")
LANDING_AREA = take("landing_area")
LOOSE_DEBRIS = take("loose_debris")


def medicines_unsecured(t: str, place: Place) -> Finding | None:
    if near(MEDICINES, UNSECURED, t, 6):
        return Finding("unattended_item", MEDIUM, ["medicines left open or unsecured"])
    return None


def debris_where_aircraft_land(t: str, place: Place) -> Finding | None:
    if lx.found(LANDING_AREA, t) and lx.found(LOOSE_DEBRIS, t):
        return Finding("obstruction", HIGH, ["loose debris where aircraft land or taxi"], 1)
    return None


# --- blocked escape routes -----------------------------------------------------------------------
CLUTTER = take("clutter")
PLACED = take("placed")
EXIT = take("exit")
VEHICLE = take("vehicle")
EMERGENCY_ACCESS = take("emergency_access")
_EXIT_FASTENED = take("exit_fastened")


def exit_blocked(t: str, place: Place) -> Finding | None:
    if lx.found(VEHICLE, t) and lx.found(EMERGENCY_ACCESS, t) and not _AMBULANCE_THERE.search(t):
        return Finding("obstruction", MEDIUM, ["a vehicle is blocking emergency access"], 1)
    fastened = near(EXIT, _EXIT_FASTENED, t, 4)
    cluttered = near(CLUTTER, PLACED, t, 4) and near(CLUTTER, EXIT, t, 7)
    if not (fastened or cluttered):
        return None
    if _EXIT_CLEAR.search(t):
        return None
    why = "an exit or escape route is locked shut" if fastened else "an escape route is cluttered or blocked"
    if fastened and place.crowd:  # a crowd with its way out locked: a crush or a fire would trap them
        return Finding("obstruction", HIGH, [f"{why} where a crowd is"], 1)
    return Finding("obstruction", MEDIUM, [why], 1 if place.crowd or place.vulnerable else 0)


# --- an animal that turns on people -----------------------------------------------------------------------
ANIMAL = take("animal")
ANIMAL_ATTACKING = take("animal_attacking")
ANIMAL_THREATENING = take("animal_threatening")
ANIMAL_VICTIM = take("animal_victim")
_ANIMAL_SAFE = take("animal_safe")
ANIMAL_LOOSE = take("animal_loose")
TRAFFIC_WAY = take("traffic_way")


def animal_at_people(t: str, place: Place) -> Finding | None:
    """An animal, what it does, and to whom: biting or mauling a person is an injury happening now (High);
    growling or snarling at people is a warning (Medium); loose on a road it is a crash waiting (Medium).
    Play, training and care are none of these."""
    if not lx.found(ANIMAL, t) or lx.found(_ANIMAL_SAFE, t):
        return None
    if follows(ANIMAL, ANIMAL_ATTACKING, t, 3) and near(ANIMAL_ATTACKING, ANIMAL_VICTIM, t, 4):
        n, why = (2, ["vulnerable people present"]) if place.vulnerable else (1, [])
        return Finding("distress", HIGH, ["an animal attacking a person", *why], n)
    if follows(ANIMAL, ANIMAL_THREATENING, t, 3) and near(ANIMAL_THREATENING, ANIMAL_VICTIM, t, 6):
        return Finding("distress", MEDIUM, ["an animal threatening people (growling, teeth bared)"], 1)
    if follows(ANIMAL_LOOSE, ANIMAL, t, 1) and near(ANIMAL, TRAFFIC_WAY, t, 8):
        return Finding("obstruction", MEDIUM, ["a loose animal on a road or railway"], 1)
    return None


# --- someone who needs help soon ---------------------------------------------------------------------
UNWELL = take("unwell")
LOST = take("lost")
CHILD = take("child_lost")
_UNWELL_SAFE = take("unwell_safe")
_LOST_SAFE = take("lost_safe")
ADULT_CARE = take("adult_care")
LOST_ADULT = take("lost_adult")


def needs_help(t: str, place: Place) -> Finding | None:
    if near(lx.PERSON, UNWELL, t, 6) and not lx.found(_UNWELL_SAFE, t):
        return Finding("distress", MEDIUM, ["someone unwell, hurt or unsteady"])
    if lx.found(_LOST_SAFE, t):
        return None
    if near(CHILD, LOST, t, 5) or near(ADULT_CARE, LOST_ADULT, t, 4):
        return Finding("distress", MEDIUM, ["a child or a vulnerable person alone or lost"])
    return None


# --- something airborne coming from somewhere ---------------------------------------------------------
AIRBORNE = take("airborne")
EMERGING = take("emerging")
AIRBORNE_DARK = take("airborne_dark")
AIRBORNE_SOURCE = take("airborne_source")
AIRBORNE_NATURAL = take("airborne_natural")
AIRBORNE_STEAM = take("airborne_steam")


def airborne_from_a_source(t: str, place: Place) -> Finding | None:
    """Smoke described without the word: a cloud, plume or haze pouring from a window, a vehicle, a
    container, or filling a room. Dark, or from an enclosed place or machine: High; otherwise Medium."""
    if not near(AIRBORNE, EMERGING, t, 4) or lx.found(AIRBORNE_NATURAL, t):
        return None
    dark = lx.found(AIRBORNE_DARK, t)
    if lx.found(AIRBORNE_STEAM, t) and not dark:
        return None  # steam over a pot is cooking; a dark cloud over it is not
    if dark or lx.found(AIRBORNE_SOURCE, t):
        return Finding("fire_smoke", HIGH, ["smoke by its look: a dark cloud or haze coming from something"], 1)
    return Finding("fire_smoke", MEDIUM, ["something airborne coming from somewhere: possibly smoke"])


# --- something nobody can name, aimed at someone --------------------------------------------------------
AIM_THING = take("aim_thing")
AIMED = take("aimed")
AIMING_A_THING = take("aiming_a_thing")
_AIM_NOT_REAL = take("aim_not_real")


def aimed_at_someone(t: str, place: Place) -> Finding | None:
    """A captioner that cannot name what is pointed at a person still says it is pointed at a person: an
    unnamed object (or one named by a gun's shape) held, then aimed at someone, is a weapon until shown not."""
    if lx.found(_AIM_NOT_REAL, t) or lx.found(lx.NOT_REAL, t):
        return None
    held_then_aimed = follows(AIM_THING, AIMED, t, 3) and follows(AIMED, lx.PERSON, t, 2)
    if not (held_then_aimed or follows(AIMING_A_THING, lx.PERSON, t, 2)):
        return None
    return Finding("weapon", HIGH, ["something held and aimed at a person (a weapon until shown otherwise)"], 1)


# --- a young child within reach of danger ---------------------------------------------------------------
YOUNG_CHILD = take("young_child")
CHILD_REACH = take("child_reach")
CHILD_WATCHED = take("child_watched")
CHILD_UNWATCHED = take("child_unwatched")
_VERY_YOUNG = take("very_young")
_CHILD_SAFE = take("child_safe")
# what is dangerous to a child within reach, and the hazard it is reported as
# (what is dangerous, the hazard it is reported as, in words, whether being only beside it is a concern)
CHILD_DANGERS = (
    (take("child_danger_heat"), "fire_smoke", "heat or a flame", True),
    (take("child_danger_electric"), "fire_smoke", "electrics", True),
    (take("child_danger_chemical"), "spill", "chemicals", True),
    (take("child_danger_medicine"), "unattended_item", "medicines", True),
    (take("child_danger_fall"), "distress", "a drop", False),  # a child by the stairs or a pool is a child at home
    (take("child_danger_water"), "distress", "water", False),
    (take("child_danger_traffic"), "distress", "traffic", False),
    (take("child_danger_choke"), "distress", "something to choke on", True),
)
_HANDS_ON = take("child_hands_on")  # matched at the start of the child_reach reading
_HOLDING = take("child_holding")
_CHILD_GAP = 6  # words from the child to what it does
_DANGER_GAP = 5  # words from what it does to the danger


def child_within_reach(t: str, place: Place) -> Finding | None:
    """A young child, what it does, and a danger right after ("a toddler reaching for a pot on the stove"):
    hands on it or nobody watching is High; holding it, or beside heat, electrics, chemicals or medicines,
    Medium; beside a drop, water or a road with nothing else said, nothing (a child at home); a grown-up
    watching or helping makes it Low."""
    if not lx.found(YOUNG_CHILD, t) or lx.found(_CHILD_SAFE, t):
        return None
    for reach in CHILD_REACH.finditer(t):
        before = t[:reach.start()]
        child = [m for m in YOUNG_CHILD.finditer(before) if len(before[m.end():].split()) <= _CHILD_GAP]
        if not child:
            continue
        after = t[reach.end():]
        for danger, hazard, what, beside_is_concern in CHILD_DANGERS:
            found_danger = danger.search(after)
            if found_danger is None or len(after[:found_danger.start()].split()) > _DANGER_GAP:
                continue
            if lx.found(CHILD_WATCHED, t):
                return Finding("none", LOW, [f"a child near {what} with a grown-up watching or helping"])
            if _HANDS_ON.match(reach[0]) is not None or lx.found(CHILD_UNWATCHED, t):
                return Finding(hazard, HIGH, [f"a young child within reach of {what}, nobody stopping them"], 1)
            if _HOLDING.match(reach[0]) is not None:
                level = HIGH if lx.found(_VERY_YOUNG, t) else MEDIUM  # a toddler's hand goes to its mouth
                return Finding(hazard, level, [f"a young child holding {what}"], 1)
            if beside_is_concern:
                return Finding(hazard, MEDIUM, [f"a young child next to {what}"], 1)
    return None


READINGS = (airborne_from_a_source, aimed_at_someone, child_within_reach,
            structure_failing, material_falling, device, battery_runaway, electrical, gas_leak, combustibles_by_heat,
            at_edge, in_the_water, guard_defeated, medicines_unsecured, debris_where_aircraft_land, exit_blocked,
            animal_at_people, needs_help)
