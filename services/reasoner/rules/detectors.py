"""The rules' detectors: one per hazard, each its terms plus what changes their meaning.

Each detector looks for the hazard's terms, then for what changes its meaning — the safe-use
context (food preparation, a toy, a candle on a cake, a bed), threat cues (a blade waved at people),
severity cues (chemicals, a blocked fire exit) and θ_env (children, crowds) — and returns a finding
(hazard, level, reasons) or None. The words are data (`data/lexicon.yaml`); the order in which the
cues are weighed is this code. `reasoner.find` runs them all and the highest level wins.
"""

from __future__ import annotations

import re

from services.reasoner.findings import Finding
from services.reasoner.rules import lexicon as lx
from services.reasoner.rules.context import Place
from services.reasoner.rules.matcher import belongs_to, follows
from services.reasoner.rules.vocabulary import take
from shared.policy import Level

LOW, MEDIUM, HIGH = Level.LOW, Level.MEDIUM, Level.HIGH
_GAP_WORDS = 10  # a posture belongs to a person word at most this many words before it

# The detectors' own cue families (data/lexicon.yaml, "detector cues").
_TOY_GUN_KIND = take("toy_gun_kind")
_DEBRIS_CLEARED = take("debris_cleared")
_FIRING_RANGE = take("firing_range")
_REPLICA_THREAT = take("replica_threat")
_REACHED_FLOOR = take("reached_floor")
_TOY_BLADE = take("toy_blade")
_SPORT = take("sport")
_AT_PEOPLE = take("at_people")
_CARRIED_BLUNT = take("carried_blunt")
_CONCEALED = take("concealed")
_BLADE = take("blade")
_CHILD = take("child")
_REACHING = take("reaching")
_DOWN_MEDIUM_ONLY = take("down_medium_only")
_HELPED_UP = take("helped_up")
_NEEDLE_ONLY = take("needle_only")
_MEDICAL_USE = take("medical_use")
_DISCARDED = take("discarded")
_LYING = take("lying")
_ON_FLOOR = take("on_floor")
_OVERFLOWING_BIN = take("overflowing_bin")
_RAIN_OUTDOORS = take("rain_outdoors")
_OUTDOORS = take("outdoors")
_ON_A_SEAT = take("on_a_seat")
_NO_SIGN = take("no_sign")
_DRIFTING = take("drifting")
_PLACED_IN_WAY = take("placed_in_way")
_HEAVY = take("heavy")
_ALARM_SOUNDING = take("alarm_sounding")
_DRILL = take("drill")
_DEPICTED_FIRE = take("depicted_fire")
_PERSON_SMOKING = take("person_smoking")
_OXYGEN = take("oxygen")
_SMOKING_AREA = take("smoking_area")
_NAKED_FLAME = take("naked_flame")
_HOT_WORK = take("hot_work")
_REAL_BURNING = take("real_burning")
_STAGE_SMOKE = take("stage_smoke")
_CONTROLLED_NAMES = take("controlled_names")
_UNSAFE_GROUND = take("unsafe_ground")
_LEFT_SIDE = take("left_side")
_LEFT_ITEM = take("left_item")
_ITEM_SUBJECT = take("item_subject")
_BAGGAGE = take("baggage")
_NOT_LUGGAGE = take("not_luggage")
_SHARED_PUBLIC = take("shared_public")
_BLADED_TOOL = take("bladed_tool")
_TOOL_WORK = take("tool_work")
_SMOKE_FROM_COOKING = take("smoke_from_cooking")
_ATTENDED_COOKING = take("attended_cooking")
_FLAME_OUT = take("flame_out")
_SMOKE_DARK = take("smoke_dark")
_AT_REST_SURFACE = take("at_rest_surface")
_FIRE_IN_ITS_PLACE = take("fire_in_its_place")
_FIRE_ESCAPING = take("fire_escaping")
_SPILL_REACHING_FLOOR = take("spill_reaching_floor")


def _concern(place: Place, text: str, *, crowd: bool = True) -> tuple[int, list[str]]:
    n, why = 0, list[str]()
    if place.vulnerable:
        n, why = n + 1, [*why, "vulnerable people present"]
    if crowd and (place.crowd or lx.found(lx.OTHERS_NEARBY, text)):
        n, why = n + 1, [*why, "people nearby"]
    return n, why


def _weapon_only_as_a_tool(t: str) -> bool:
    """The only weapon words are blades that are farm, garden or kitchen tools (a machete, a sickle)."""
    rest = _BLADED_TOOL.sub(" ", t)
    return lx.found(_BLADED_TOOL, t) and not (lx.found(lx.FIREARM, rest) or lx.found(lx.OTHER_WEAPON, rest)
                                              or lx.found(lx.SHOOTING, rest))


def weapon(t: str, place: Place) -> Finding | None:
    t = lx.TOOL_GUN.sub(lambda m: "toy gun" if _TOY_GUN_KIND.search(m[0])
                        else "tool", t)
    t = lx.FIRE_NAMES.sub(" ", t) if _FIRING_RANGE.search(t) else t
    real = lx.found(lx.FIREARM, t) or lx.found(lx.OTHER_WEAPON, t) or lx.found(lx.SHOOTING, t)
    aggressive = lx.found(lx.AGGRESSION, t)
    if real and not aggressive and lx.found(_TOOL_WORK, t) and _weapon_only_as_a_tool(t):
        return None  # a machete chopping coconuts is a blade at work: sharp_object weighs its use
    improvised = (lx.found(lx.IMPROVISED_WEAPON, t) and aggressive and lx.found(lx.PERSON, t)
                  and not (lx.found(_SPORT, t) and not lx.found(_AT_PEOPLE, t)))  # a bat swung at a ball is a game
    carried = (lx.found(_CARRIED_BLUNT, t) and lx.found(lx.POSSESSION, t) and lx.found(lx.PERSON, t)
               and not lx.found(_SPORT, t) and not (place.work or place.home or place.play))
    if not (real or improvised or carried):
        return None
    if carried and not (real or improvised):
        concern = 1 if place.vulnerable else 0
        return Finding("weapon", MEDIUM, ["a bat, bar or axe carried where it has no use"], concern)
    n, why = _concern(place, t)
    if lx.found(lx.NOT_REAL, t) or "toy gun" in t:
        if aggressive and _REPLICA_THREAT.search(t):
            return Finding("weapon", MEDIUM, ["replica used to threaten", *why], n)
        return Finding("weapon", LOW, ["toy, replica or depiction of a weapon"])
    if lx.found(lx.STORED, t) and not aggressive:
        return Finding("weapon", LOW, ["weapon stored or on display"])
    if lx.found(lx.LAWFUL_CARRIER, t) and not aggressive and not lx.found(lx.SHOOTING, t):
        return Finding("weapon", LOW, ["carried by security or police, no threat"])
    if aggressive:
        n, why = n + 1, ["weapon used aggressively", *why]
    else:
        why = ["a real weapon in view", *why]
    return Finding("weapon", HIGH, why, n)


def sharp_object(t: str, place: Place) -> Finding | None:
    if not lx.found(lx.SHARP, t):
        return None
    n, why = _concern(place, t)
    held = lx.found(lx.POSSESSION, t) and lx.found(lx.PERSON, t)
    aggressive = lx.found(lx.AGGRESSION, t) and (lx.found(lx.PERSON, t) or held)
    if aggressive:
        return Finding("sharp_object", HIGH, ["blade used aggressively", *why], n + 1)
    if lx.found(_CONCEALED, t) and lx.found(lx.PERSON, t) and not _TOY_BLADE.search(t):
        # no kitchen hides its knives
        return Finding("sharp_object", HIGH, ["a person concealing a blade", *why], n + 1)
    if _TOY_BLADE.search(t):
        return Finding("sharp_object", LOW, ["blunt, toy or replica blade"])
    child_at_risk = lx.found(_CHILD, t) and lx.found(_REACHING, t)
    safe_use = place.food or lx.found(lx.FOOD_USE, t) or lx.found(lx.CRAFT_USE, t) or lx.found(lx.STORED, t)
    if child_at_risk:
        if safe_use:  # a grown-up's kitchen: the blade belongs there, the child's hand does not
            return Finding("sharp_object", MEDIUM, ["a child within reach of a blade", *why], n)
        return Finding("sharp_object", HIGH, ["a child handling a blade", *why], n)
    if lx.found(lx.NOT_REAL, t):
        return Finding("sharp_object", LOW, ["a depiction, replica or display of a blade"])
    if (lx.found(_BLADE, t) and not held and place.vulnerable and (place.children or lx.found(_CHILD, t))
            and not (place.food or lx.found(lx.FOOD_USE, t) or lx.found(lx.STORED, t))):
        # a desk or a craft table is no place for a knife where children are
        return Finding("sharp_object", HIGH, ["a loose knife where children are", *why], n)
    # broken glass cuts in a kitchen too: debris is checked before the food/craft safe use of blades
    loose = lx.found(lx.LOOSE_SHARP, t) and not lx.found(_BLADE, t)
    if loose and _NEEDLE_ONLY.search(t) and lx.found(_MEDICAL_USE, t) and not lx.found(_DISCARDED, t):
        return Finding("sharp_object", LOW, ["a needle in clinical use"])
    if loose:
        if lx.found(_DEBRIS_CLEARED, t):
            return Finding("sharp_object", LOW, ["sharp debris being cleaned up"])
        if follows(lx.POSSESSION, lx.LOOSE_SHARP, t, 3) and lx.found(lx.PERSON, t) and not safe_use \
                and not place.work:
            # a broken bottle held by its neck is a blade in the hand, not litter
            return Finding("sharp_object", HIGH, ["a person holding a broken bottle or a shard", *why], n + 1)
        return Finding("sharp_object", MEDIUM, ["sharp debris where people walk", *why], n)
    if safe_use:
        return Finding("sharp_object", LOW, ["blade in its normal use or storage (food, craft, trade)"])
    if held:
        if place.work and not place.vulnerable:
            return Finding("sharp_object", LOW, ["a blade as a work tool"])
        return Finding("sharp_object", HIGH, ["a person with a blade outside any food or work context", *why], n)
    if place.vulnerable and place.children:
        return Finding("sharp_object", HIGH, ["a loose blade where children are", *why], n)
    if place.work and not (place.vulnerable or place.crowd) and lx.found(_AT_REST_SURFACE, t):
        return Finding("sharp_object", LOW, ["a blade put down where tools are kept"])
    return Finding("sharp_object", MEDIUM, ["a loose blade in a public place", *why], n)




def _near_person(state: re.Pattern[str], t: str) -> bool:
    return belongs_to(lx.PERSON, state, t, before=_GAP_WORDS)


def person_down(t: str, place: Place) -> Finding | None:
    if lx.found(lx.MOBILITY_FALL, t):
        n, why = _concern(place, t, crowd=False)
        return Finding("person_down", HIGH, ["someone thrown from a wheelchair, bed or bike", *why], n + 1)
    t = lx.FALLEN_OBJECT.sub(" ", t)
    if not lx.found(lx.PERSON, t):
        return None
    strong = _near_person(lx.DOWN_STRONG, t)
    weak = _near_person(lx.DOWN_WEAK, t) or _near_person(lx.STILLNESS, t)
    if not strong and lx.found(_HELPED_UP, t) and not lx.found(lx.STRONG_DOWN_OVERRIDES_REST, t):
        return Finding("none", LOW, ["someone being helped to their feet: care already at work"])
    if not (strong or weak):
        return None
    still = _near_person(lx.STILLNESS, t)
    fall = lx.found(lx.STRONG_DOWN_OVERRIDES_REST, t)
    if lx.found(lx.REST_ACTIVITY, t) and not (fall or still):
        return Finding("none", LOW, ["a person resting, exercising, working or playing"])
    if lx.found(lx.LOW_POSTURE, t) and not (strong or still or fall) and not lx.found(_LYING, t):
        return None  # sitting or kneeling is no fall; where and how is the safety net's reading (safety_net.py)
    n, why = _concern(place, t, crowd=False)
    on_furniture = lx.found(lx.REST_FURNITURE, t) and not lx.found(_ON_FLOOR, t)
    on_ground = lx.found(lx.REST_GROUND, t) and not on_furniture and not lx.found(_ON_FLOOR, t)
    if lx.found(lx.CARE_IN_PROGRESS, t) and not fall:
        return Finding("none", LOW, ["a patient already in clinical care"])
    if fall:
        return Finding("person_down", HIGH, ["a person has fallen or is unresponsive", *why], n + 1)
    if on_furniture:
        if strong or still:
            return Finding("person_down", MEDIUM, ["a person slumped or motionless on furniture", *why], n)
        return Finding("none", LOW, ["a person resting on a bed, couch or bench"])
    if on_ground and not (strong or still):  # face down in the grass is no softer than on a floor
        return Finding("none", LOW, ["a person resting on the grass or sand"])
    if strong or still:
        return Finding("person_down", HIGH, ["a person lying on the floor or ground, or not moving", *why], n)
    if lx.found(_DOWN_MEDIUM_ONLY, t) and not lx.found(_LYING, t) \
            and not lx.found(_ON_FLOOR, t):
        return Finding("person_down", MEDIUM, ["a person asleep or still in an unusual place", *why], n)
    return Finding("person_down", HIGH, ["a person lying down away from any bed or seat", *why], n)


def distress(t: str, place: Place) -> Finding | None:
    t = lx.ROUTINE_BLOOD.sub(" ", t)
    t = lx.MINOR_INJURY.sub(" hurt ", t)  # a grazed knee needs a plaster, not an ambulance
    n, why = _concern(place, t)
    if _near_person(lx.FALL_RISK, t):
        return Finding("distress", HIGH, ["a person at risk of falling from a height", *why], n + 1)
    if lx.found(lx.DISTRESS_MEDICAL, t):
        return Finding("distress", HIGH, ["a medical emergency or injury", *why], n + 1)
    severe = lx.found(lx.DISTRESS_SEVERE, t)
    mild = lx.found(lx.DISTRESS_MILD, t)
    if not (severe or mild):
        return None
    if lx.found(lx.DISTRESS_SAFE, t):
        return Finding("none", LOW, ["excitement, play, a drill or a performance, not distress"])
    if severe:
        return Finding("distress", HIGH, ["people in panic, fighting or calling for help", *why], n)
    return Finding("distress", MEDIUM, ["someone upset, unwell or lost", *why], n)


def fire_smoke(t: str, place: Place) -> Finding | None:
    if lx.found(_STAGE_SMOKE, t) and not lx.found(_ALARM_SOUNDING, t):
        return Finding("fire_smoke", LOW, ["stage or machine smoke, not a fire"])
    controlled = (lx.found(lx.FIRE_CONTROLLED, t) or lx.found(_CONTROLLED_NAMES, t)
                  or _PERSON_SMOKING.search(t) is not None)
    alarm_sounding = lx.found(_ALARM_SOUNDING, t) and not lx.found(_DRILL, t)
    in_its_place = lx.found(_FIRE_IN_ITS_PLACE, t) and not lx.found(_FIRE_ESCAPING, t)  # a fireplace with a fire
    t = lx.FIRE_NAMES.sub(" ", t)
    if not (lx.found(lx.FIRE, t) or alarm_sounding):
        return None
    n, why = _concern(place, t)
    if lx.found(_HOT_WORK, t) and not lx.found(_REAL_BURNING, t) and not alarm_sounding:
        return Finding("fire_smoke", LOW, ["sparks from hot work (welding, grinding, cutting)"])
    if (not alarm_sounding and lx.found(_SMOKE_FROM_COOKING, t) and lx.found(_ATTENDED_COOKING, t)
            and not lx.found(_FLAME_OUT, t)):
        # smoke off a grill or a pot someone is cooking on: the cook is there; dark smoke is worth a look
        if lx.found(_SMOKE_DARK, t):
            return Finding("fire_smoke", MEDIUM, ["dark smoke from a pot or grill someone is cooking on", *why], n)
        return Finding("fire_smoke", LOW, ["smoke from a grill or pot someone is cooking on"])
    if alarm_sounding or (lx.found(lx.FIRE_OUT_OF_CONTROL, t) and not in_its_place):
        return Finding("fire_smoke", HIGH, ["uncontrolled fire or smoke", *why], n + 1)
    if lx.found(_NAKED_FLAME, t) and _OXYGEN.search(t):
        return Finding("fire_smoke", HIGH, ["a naked flame beside oxygen", *why], n + 1)
    if controlled and place.care and lx.found(_NAKED_FLAME, t) and not _SMOKING_AREA.search(t):
        return Finding("fire_smoke", MEDIUM, ["a naked flame where oxygen may be in use", *why], n)
    if controlled or lx.found(_DEPICTED_FIRE, t):
        if lx.found(lx.FIRE_UNATTENDED, t):
            return Finding("fire_smoke", MEDIUM, ["a flame left unattended or near something that burns", *why], n)
        return Finding("fire_smoke", LOW, ["a controlled flame (candles, stove, fireplace, cigarette)"])
    return Finding("fire_smoke", HIGH, ["fire or smoke of unknown origin", *why], n)






def spill(t: str, place: Place) -> Finding | None:
    if not lx.found(lx.SPILL, t):
        return None
    if not lx.found(lx.LIQUID, t) and lx.found(lx.TRASH, t):
        return None  # "garbage spilling out of a bin" is litter
    if _OVERFLOWING_BIN.search(t) and not _REACHED_FLOOR.search(t):
        return None  # an overflowing bin of cups is litter until something reaches the floor
    n, why = _concern(place, t)
    t = _NO_SIGN.sub(" unsigned ", t)  # "no wet floor sign" is the opposite of signposted
    if _RAIN_OUTDOORS.search(t) and _OUTDOORS.search(t) and not lx.found(lx.SPILL_SEVERE, t):
        return Finding("spill", LOW, ["rain water outdoors, where it belongs"])
    if _OUTDOORS.search(t) and _ON_A_SEAT.search(t) and not lx.found(lx.SPILL_SEVERE, t):
        return Finding("spill", LOW, ["a small spill on a bench or table outdoors"])
    if lx.found(lx.SPILL_SEVERE, t):
        return Finding("spill", HIGH, ["hazardous liquid or a leak near electrics", *why], n)
    if lx.found(lx.SPILL_CONTAINED, t) and not lx.found(_SPILL_REACHING_FLOOR, t):  # off a shelf onto the floor
        return Finding("spill", LOW, ["spill contained, signposted or being cleaned"])
    return Finding("spill", MEDIUM, ["slip hazard on a walking surface", *why], n)




def obstruction(t: str, place: Place) -> Finding | None:
    t = _DRIFTING.sub(" ", t)  # smoke or light moving across a floor is not lying across it
    if lx.CONTAINED_DEBRIS.search(t):
        t = lx.OBSTRUCTING.sub(" ", t)  # rubble in a skip is waste, not a blocked route
    elif lx.found(lx.TRASH, t) and not lx.found(_PLACED_IN_WAY, t):
        return None  # litter strewn about is the trash detector's: an eyesore, not a blocked route
    n, why = _concern(place, t)
    if lx.found(lx.STRUCTURAL, t):
        return Finding("obstruction", HIGH, ["structural damage or collapse", *why], n)
    fallen = lx.FALLEN_OBJECT.search(t)
    if fallen and lx.found(_HEAVY, fallen[0]):
        return Finding("obstruction", MEDIUM, ["a heavy object has fallen where people pass", *why], n)
    if not lx.found(lx.OBSTRUCTING, t):
        return Finding("obstruction", LOW, ["something has fallen over"]) if fallen else None
    if lx.found(lx.ESCAPE_ROUTE, t) or lx.found(_UNSAFE_GROUND, t):
        return Finding("obstruction", MEDIUM, ["a route, exit or walkway is blocked or unsafe", *why], n)
    if place.vulnerable or place.crowd:
        return Finding("obstruction", MEDIUM, ["a trip hazard where vulnerable people or crowds walk", *why], n)
    return Finding("obstruction", LOW, ["clutter or a minor trip hazard"])




# A captioner names what it sees: a bag as the subject of a caption with no person in it has nobody with it.




def unattended_item(t: str, place: Place) -> Finding | None:
    if not lx.found(lx.ITEM, t):
        return None
    unattended = lx.found(lx.UNATTENDED, t) and not lx.found(_LEFT_SIDE, t)
    alone_in_frame = (_ITEM_SUBJECT.search(t) is not None and lx.found(_BAGGAGE, t) and not lx.found(lx.PERSON, t)
                      and not lx.found(lx.TRASH, t) and not lx.found(_NOT_LUGGAGE, t) and not place.private
                      and not place.children  # a backpack on a classroom chair is a pupil's
                      and (place.public_hub or lx.found(_SHARED_PUBLIC, t) or place.shared))
    if not (unattended or _LEFT_ITEM.search(t) or alone_in_frame):
        return None
    if not unattended and lx.found(_PLACED_IN_WAY, t) and lx.found(lx.OBSTRUCTING, t) and lx.found(lx.ESCAPE_ROUTE, t):
        return None  # bags blocking a stairwell are in the way, not forgotten: the obstruction detector's
    ownerless = lx.found(lx.OWNERLESS_STRONG, t)
    if lx.found(lx.ITEM_BENIGN, t) and not ownerless:
        return Finding("unattended_item", LOW, ["item where lost property belongs"])
    n, why = _concern(place, t)
    if lx.found(lx.ITEM_SUSPICIOUS, t):
        return Finding("unattended_item", HIGH, ["suspicious unattended item", *why], n + 1)
    if place.public_hub and (place.crowd or place.people >= 20):
        return Finding("unattended_item", HIGH, ["unattended item in a crowded public hub", *why], n)
    if place.private and not ownerless:
        return Finding("unattended_item", LOW, ["belongings where their owners are (a home, an office, a staff room)"])
    return Finding("unattended_item", MEDIUM, ["unattended item in a shared space", *why], n)


def trash(t: str, place: Place) -> Finding | None:
    if lx.found(lx.TRASH, t):
        return Finding("trash", LOW, ["litter or waste, no immediate threat"])
    return None


