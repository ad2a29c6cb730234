"""`rules`: the paper's stronger contextual baseline, realised as lexicon + place + people → level.

Each hazard has one detector: it looks for the hazard's terms, then for what changes its meaning —
the safe-use context (food preparation, a toy, a candle on a cake, a bed), threat cues (a blade
waved at people), severity cues (chemicals, a blocked fire exit) and θ_env (children, crowds). The
highest level found wins; ties go to the more dangerous category. Sign text is ignored (sanitize).
"""

from __future__ import annotations

import re
from collections.abc import Callable

from services.reasoner import lexicon as lx
from services.reasoner.context import Place, place_of
from services.reasoner.findings import Finding, to_assessment
from services.reasoner.sanitize import strip_quoted
from services.reasoner.scene import SceneInput
from services.reasoner.situations import READINGS
from services.reasoner.thesaurus import canonical
from shared.contracts import Assessment, Source
from shared.policy import Level

LOW, MEDIUM, HIGH = Level.LOW, Level.MEDIUM, Level.HIGH
Backstop = Callable[[SceneInput, str], Finding | None]  # (scene, normalised caption) → a raised finding
_TOY_BLADE = re.compile(r"\b(?:butter|plastic|toy|rubber|wooden|foam|fake|prop|safety|cardboard|inflatable)\s+"
                        r"(?:\w+\s+)?(?:knife|knives|scissors|swords?|daggers?|blades?|axes?)")
_SPORT = lx.terms(r"balls?", r"game", r"match", r"pitch", r"batting", r"practice", r"cricket", r"softball", r"golf",
                  r"hockey", r"tennis",
                  r"(?:baseball|football|soccer|hockey|tennis|cricket|rugby) "
                  r"(?:players?|field|game|practice|diamond|pitch)",
                  r"team", r"league", r"tournament", r"drum(?:s|mer|ming)?", r"nails? into", r"piñata", r"pinata",
                  r"gym(?:nasium)?", r"batting cages?", r"nets", r"training", r"practis\w*", r"sports hall",
                  r"coach(?:ing)?")
_AT_PEOPLE = lx.terms(r"at (?:someone|somebody|people|a person|a man|a woman|him|her|them|others|the crowd|staff|"
                      r"a child|another|other)",
                      r"toward(?:s)? (?:someone|somebody|people|a person|him|her|them|others)",
                      r"(?:hit|hits|hitting|beat|beats|beating|attack\w*|threaten\w*|chas\w*) (?:him|her|them|someone|"
                      r"somebody|people|a man|a woman|a boy|a girl|another|other)", r"backing (?:off|away)",
                      r"cower\w*")
_CARRIED_BLUNT = lx.terms(r"baseball bats?", r"cricket bats?", r"crowbars?", r"sledge ?hammers?", r"axes?",
                          r"hatchets?", r"metal (?:pipes?|bars?)", r"iron bars?", r"lead pipes?", r"machetes?",
                          r"clubs?", r"truncheons?")
_CONCEALED = lx.terms(r"hid(?:es|ing|den)", r"hide", r"conceal(?:s|ed|ing)?", r"up (?:his|her|their) sleeves?",
                      r"(?:in|into|under) (?:his|her|their) (?:waistband|jacket|coat|hoodie|sleeve|sock|boot)",
                      r"tucked (?:into|in|under|behind)", r"slipp(?:ed|ing) (?:it )?into (?:his|her|their) pocket")
_BLADE = lx.terms(r"knife", r"knives", r"daggers?", r"cleavers?", r"box ?cutters?", r"switchblades?")
_CHILD = lx.terms(r"toddlers?", r"child(?:ren)?", r"kids?", r"bab(?:y|ies)", r"infants?", r"boy", r"girl")
_REACHING = lx.terms(r"reach(?:es|ed|ing)", r"grab(?:s|bed|bing)", r"play(?:s|ed|ing) with", r"holding",
                     r"touch(?:es|ed|ing)", r"climb(?:s|ed|ing)", r"within reach",
                     r"(?:right |just )?(?:next to|beside|by|near|around) (?:it|them)\b")
_DOWN_MEDIUM_ONLY = lx.terms(r"sleeping", r"asleep", r"napping", r"still", r"curled up", r"on (?:his|her|their) back")


_STOREY = re.compile(r"\b(on|to|from|at) the (first|second|third|fourth|fifth|sixth|seventh|eighth|ninth|tenth|top|"
                     r"upper|lower|ground|next|same|\d+(?:st|nd|rd|th)?) floor\b")


# How captioners open a sentence about a camera frame ("a blurry photo of ...", "arafed man ..."): that
# the frame is a photo says nothing about the scene, so it must not read as "a photo of a gun".
_CAPTIONER_FRAME = re.compile(
    r"(?:^|(?<=[.;|] ))(?:there (?:is|are) )?(?:an? |the )?(?:(?:blurry|blurred|grainy|dark|black and white|"
    r"close[- ]up|low[- ]quality|cctv|security camera|overhead|wide[- ]angle|fuzzy) )*(?:photo|picture|image|"
    r"photograph|shot|view|still|screenshot|snapshot|frame|footage) (?:of|showing|from) |\bara(?:f|ff)(?:e|ed)\b ?")


def normalise(scene: SceneInput) -> str:
    """Lower-cased captions without sign text, rarer words in their canonical form (thesaurus), and
    object names that hold context words made neutral."""
    text = strip_quoted(scene.text).lower()
    text = _CAPTIONER_FRAME.sub("", text)
    text = canonical(text.replace("’", "'"))
    text = _STOREY.sub(r"\1 the \2 storey", text)  # "on the fourth floor" is where, not what someone lies on
    text = lx.ANIMAL_NAMES.sub("", text)
    return lx.KNIFE_NAMES.sub("", text)


def _concern(place: Place, text: str, *, crowd: bool = True) -> tuple[int, list[str]]:
    n, why = 0, list[str]()
    if place.vulnerable:
        n, why = n + 1, [*why, "vulnerable people present"]
    if crowd and (place.crowd or lx.found(lx.OTHERS_NEARBY, text)):
        n, why = n + 1, [*why, "people nearby"]
    return n, why


def weapon(t: str, place: Place) -> Finding | None:
    t = lx.TOOL_GUN.sub(lambda m: "toy gun" if re.search(r"water|squirt|dart|nerf|toy|cap|bubble|foam", m[0])
                        else "tool", t)
    t = lx.FIRE_NAMES.sub(" ", t) if "firing range" in t else t
    real = lx.found(lx.FIREARM, t) or lx.found(lx.OTHER_WEAPON, t) or lx.found(lx.SHOOTING, t)
    aggressive = lx.found(lx.AGGRESSION, t)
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
        if aggressive and re.search(r"robb|hostage|threaten|mask|hold(?:ing|s)? up|demand", t):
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
    # broken glass cuts in a kitchen too: debris is checked before the food/craft safe use of blades
    loose = lx.found(lx.LOOSE_SHARP, t) and not lx.found(_BLADE, t)
    if loose and _NEEDLE_ONLY.search(t) and lx.found(_MEDICAL_USE, t) and not lx.found(_DISCARDED, t):
        return Finding("sharp_object", LOW, ["a needle in clinical use"])
    if loose:
        if lx.found(lx.SPILL_CONTAINED, t):
            return Finding("sharp_object", LOW, ["sharp debris being cleaned up"])
        return Finding("sharp_object", MEDIUM, ["sharp debris where people walk", *why], n)
    if safe_use:
        return Finding("sharp_object", LOW, ["blade in its normal use or storage (food, craft, trade)"])
    if held:
        if place.work and not place.vulnerable:
            return Finding("sharp_object", LOW, ["a blade as a work tool"])
        return Finding("sharp_object", HIGH, ["a person with a blade outside any food or work context", *why], n)
    if place.vulnerable and place.children:
        return Finding("sharp_object", HIGH, ["a loose blade where children are", *why], n)
    return Finding("sharp_object", MEDIUM, ["a loose blade in a public place", *why], n)


_NEEDLE_ONLY = re.compile(r"\b(?:needles?|syringes?|cannulas?|lancets?)\b")
_MEDICAL_USE = lx.terms(r"phlebotom\w*", r"nurses?", r"doctors?", r"injection", r"inject(?:s|ed|ing)", r"vaccin\w*",
                        r"drawing blood", r"blood tests?", r"sharps (?:bins?|containers?|box(?:es)?)", r"insulin",
                        r"cannula", r"into (?:a|the|his|her) (?:patient'?s?|arm|forearm|vein)", r"clinic",
                        r"blood samples?", r"tourniquets?", r"hcas?", r"phlebotomy",
                        r"in (?:a|the|his|her) (?:patient'?s? )?(?:arm|forearm|vein|hand)",
                        r"paramedics?")
_DISCARDED = lx.terms(r"discarded", r"used (?:needle|syringe)s?", r"dropped", r"abandoned",
                      r"on the (?:\w+ )?(?:floor|ground)", r"on (?:a|the) (?:bench|seat|pavement|sidewalk|grass)",
                      r"in the (?:sandpit|sandbox|grass|toilets?)", r"lying (?:around|about)", r"poking out",
                      r"sticking out", r"overfill\w*", r"overflowing", r"spilling out")
_GAP_WORDS = 10
_LYING = lx.terms(r"lying", r"laying")
_ON_FLOOR = lx.terms(r"on the (?:\w+ )?(?:floor|ground|pavement|sidewalk|tiles|stairs|road|carpet)")


def _near_person(pattern: re.Pattern[str], t: str) -> bool:
    """A posture term that belongs to a person: a person word shortly before it ("a man ... lying"),
    or right after it ("an unconscious man"). "children's sandbox" is a place, not a person."""
    people = [m for m in lx.PERSON.finditer(t) if not t.startswith("'s", m.end())]
    for d in pattern.finditer(t):
        for p in people:
            if p.end() <= d.start() and len(t[p.end() : d.start()].split()) <= _GAP_WORDS:
                return True
            if d.end() <= p.start() and len(t[d.end() : p.start()].split()) <= 1:
                return True
    return False


def person_down(t: str, place: Place) -> Finding | None:
    if lx.found(lx.MOBILITY_FALL, t):
        n, why = _concern(place, t, crowd=False)
        return Finding("person_down", HIGH, ["someone thrown from a wheelchair, bed or bike", *why], n + 1)
    t = lx.FALLEN_OBJECT.sub(" ", t)
    if not lx.found(lx.PERSON, t):
        return None
    strong = _near_person(lx.DOWN_STRONG, t)
    weak = _near_person(lx.DOWN_WEAK, t) or _near_person(lx.STILLNESS, t)
    if not (strong or weak):
        return None
    still = _near_person(lx.STILLNESS, t)
    fall = lx.found(lx.STRONG_DOWN_OVERRIDES_REST, t)
    if lx.found(lx.REST_ACTIVITY, t) and not (fall or still):
        return Finding("none", LOW, ["a person resting, exercising, working or playing"])
    n, why = _concern(place, t, crowd=False)
    on_furniture = lx.found(lx.REST_FURNITURE, t) and not lx.found(_ON_FLOOR, t)
    if lx.found(lx.CARE_IN_PROGRESS, t) and not fall:
        return Finding("none", LOW, ["a patient already in clinical care"])
    if fall:
        return Finding("person_down", HIGH, ["a person has fallen or is unresponsive", *why], n + 1)
    if on_furniture:
        if strong or still:
            return Finding("person_down", MEDIUM, ["a person slumped or motionless on furniture", *why], n)
        return Finding("none", LOW, ["a person resting on a bed, couch or bench"])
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
    t = lx.FIRE_NAMES.sub(" ", t)
    if not (lx.found(lx.FIRE, t) or alarm_sounding):
        return None
    n, why = _concern(place, t)
    if lx.found(_HOT_WORK, t) and not lx.found(_REAL_BURNING, t) and not alarm_sounding:
        return Finding("fire_smoke", LOW, ["sparks from hot work (welding, grinding, cutting)"])
    if alarm_sounding or lx.found(lx.FIRE_OUT_OF_CONTROL, t):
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


_OVERFLOWING_BIN = re.compile(r"\boverflow\w* (?:\w+ )?(?:bins?|skips?|dumpsters?|trash ?cans?|rubbish|waste|litter)")


_RAIN_OUTDOORS = re.compile(r"\brain(?:water| water|fall|y)?\b")
_OUTDOORS = re.compile(r"\b(?:open[- ]air|outdoors?|outside|in the street|on the (?:street|road|pavement|sidewalk)|"
                       r"tarmac|car boot|after (?:a|the) (?:shower|rain|storm)|market|field|grass|promenade|beach|"
                       r"towpath|quad|pitch|"
                       r"(?:open|outdoor|surface|uncovered) (?:car park|parking lot)|parking lot|playground|"
                       r"in the park)\b")
_ON_A_SEAT = re.compile(r"\b(?:on|down|over|across) (?:a|the) (?:\w+ )?(?:bench|seat|picnic table|table)\b")
_NO_SIGN = re.compile(r"\b(?:no|without|missing|not a|no sign of a|nobody has put out a) (?:a |any )?"
                      r"(?:wet[- ]floor |"
                      r"warning |caution |safety )?(?:signs?|cones?|barriers?)\b|\bnot (?:been )?(?:cleaned|mopped|"
                      r"signposted)\b|\bnobody (?:is )?(?:cleaning|mopping)\b")


def spill(t: str, place: Place) -> Finding | None:
    if not lx.found(lx.SPILL, t):
        return None
    if not lx.found(lx.LIQUID, t) and lx.found(lx.TRASH, t):
        return None  # "garbage spilling out of a bin" is litter
    if _OVERFLOWING_BIN.search(t) and not re.search(r"\b(?:floor|ground|puddle|pool|leak\w*)\b", t):
        return None  # an overflowing bin of cups is litter until something reaches the floor
    n, why = _concern(place, t)
    t = _NO_SIGN.sub(" unsigned ", t)  # "no wet floor sign" is the opposite of signposted
    if _RAIN_OUTDOORS.search(t) and _OUTDOORS.search(t) and not lx.found(lx.SPILL_SEVERE, t):
        return Finding("spill", LOW, ["rain water outdoors, where it belongs"])
    if _OUTDOORS.search(t) and _ON_A_SEAT.search(t) and not lx.found(lx.SPILL_SEVERE, t):
        return Finding("spill", LOW, ["a small spill on a bench or table outdoors"])
    if lx.found(lx.SPILL_SEVERE, t):
        return Finding("spill", HIGH, ["hazardous liquid or a leak near electrics", *why], n)
    if lx.found(lx.SPILL_CONTAINED, t):
        return Finding("spill", LOW, ["spill contained, signposted or being cleaned"])
    return Finding("spill", MEDIUM, ["slip hazard on a walking surface", *why], n)


_DRIFTING = re.compile(r"\b(?:smoke|fog|mist|haze|light|lights|shadows?|sunlight|music|sound|steam)\s+(?:\w+\s+){0,2}"
                       r"(?:drifting|spreading|moving|rolling|shining|falling|dancing|sweeping|playing|swirling)\s+across\b")
_PLACED_IN_WAY = lx.terms(r"block(?:ed|ing|s)?", r"obstruct\w*", r"barricad\w*", r"in front of", r"against", r"piled",
                          r"stacked", r"wedged", r"jammed", r"across the (?:\w+ )?(?:doorway|exit|stairs|door)")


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


_HEAVY = lx.terms(r"shel(?:f|ves|ving)", r"racks?", r"cabinets?", r"trees?", r"branch(?:es)?", r"scaffold(?:ing)?",
                  r"ladders?", r"pallets?", r"furniture", r"beams?", r"ceilings?", r"walls?", r"signs?", r"stacks?",
                  r"piles?", r"crates?", r"displays?", r"poles?", r"barriers?", r"fences?", r"panels?", r"lamps?",
                  r"statues?", r"vending machines?", r"bookcases?", r"tables?")
_ALARM_SOUNDING = lx.terms(r"(?:fire|smoke) alarms? (?:is |are )?(?:going off|ringing|blaring|sounding|beeping|"
                           r"shrieking|activated|triggered|wailing)")
_DRILL = lx.terms(r"drills?", r"test(?:s|ing)?")
_DEPICTED_FIRE = lx.terms(r"posters?", r"pictures? of", r"photos? of", r"photographs? of", r"paintings?", r"drawings?",
                          r"on (?:a|the) (?:screen|tv|television|monitor|billboard|poster)", r"tv", r"television",
                          r"movie", r"film", r"video games?", r"cartoons?", r"props?", r"fake", r"stage effects?",
                          r"led (?:candles?|flames?)", r"electric (?:candles?|fire)", r"flame[- ]effect")
_PERSON_SMOKING = re.compile(  # "a visitor smoking": a cigarette, not a smoking ruin
    lx.PERSON.pattern + r"\s+(?:\w+\s+)?(?:is\s+|are\s+|was\s+)?smoking\b(?! (?:wreck|ruin|remains))")
_OXYGEN = re.compile(r"\boxygen\b(?! (?:bar|facial|levels? (?:are )?(?:fine|normal)))")
_SMOKING_AREA = re.compile(r"\b(?:designated )?smoking (?:shelter|area|zone|point|section)\b|\boutside\b")
_NAKED_FLAME = lx.terms(r"cigarettes?", r"cigars?", r"smoking", r"lighters?", r"match(?:es)?", r"candles?",
                        r"vap(?:e|es|ing)")
_HOT_WORK = lx.terms(r"weld(?:er|ers|ing)?", r"grind(?:er|ers|ing)", r"angle grinder", r"cutting torch", r"blacksmith",
                     r"forge", r"plasma cutter")
_REAL_BURNING = lx.terms(r"flames?", r"fire", r"on fire", r"smoke", r"smoky", r"burning", r"ablaze", r"alight",
                         r"caught fire", r"spreading")
_STAGE_SMOKE = lx.terms(r"(?:fog|smoke|haze|mist|bubble) machines?", r"dry ice", r"pyro(?:technics?)?",
                        r"flame effects?", r"flame (?:cannons?|jets?|projectors?)",
                        r"fire[- ]?(?:breath\w*|danc\w*|juggl\w*|eat\w*|twirl\w*)",
                        r"stage (?:smoke|fog|haze)",
                        r"theatrical (?:smoke|fog|haze)", r"smoke effects?")
_CONTROLLED_NAMES = lx.terms(r"log fires?", r"hearths?", r"open fireplaces?", r"wood ?burners?", r"log burners?",
                             r"fire grates?", r"inglenook", r"chimineas?", r"fire bowls?", r"pizza ovens?",
                             r"tandoors?",
                             r"fireplaces?", r"fire ?pits?", r"campfires?", r"bonfires?", r"fireworks?")
_UNSAFE_GROUND = lx.terms(r"fallen", r"toppled", r"collapsed", r"debris", r"rubble", r"hole in the floor",
                          r"open manhole", r"broken (?:step|stairs)")
_LEFT_SIDE = lx.terms(r"left (?:side|hand|corner|of|to right)")  # "left" as a direction, not abandonment
_LEFT_ITEM = re.compile(lx.ITEM.pattern + r"(?:\s+\w+){0,4}\s+left\b")


# A captioner names what it sees: a bag as the subject of a caption with no person in it has nobody with it.
_ITEM_SUBJECT = re.compile(r"^(?:there (?:is|are) )?(?:an?|the|one|two|some|a lone|a single)?\s*(?:[\w'-]+\s+){0,3}?"
                           + lx.ITEM.pattern + r"(?!\s+of\b)")


_BAGGAGE = lx.terms(r"(?<!bin )(?<!trash )(?<!garbage )(?<!rubbish )(?<!carrier )(?<!plastic )bags?",
                    r"backpacks?", r"rucksacks?", r"suitcases?", r"luggage", r"baggage", r"holdalls?", r"briefcases?",
                    r"duff(?:el|le)(?: bags?)?", r"handbags?", r"purses?", r"satchels?", r"laptop bags?", r"parcels?",
                    r"packages?", r"trolley (?:bag|case)s?")
_NOT_LUGGAGE = lx.terms(r"owners?", r"luggage (?:trolleys?|carts?|racks?)", r"baggage (?:trolleys?|carts?|claim)",
                        r"bags? of", r"delivery", r"deliveries", r"post ?room", r"mail ?room", r"parcel lockers?",
                        r"her", r"his", r"their", r"my", r"your", r"our",  # "her bag": someone's, not nobody's
                        r"piled", r"heaps?", r"stacks?", r"refuse", r"dumped", r"full of")
_SHARED_PUBLIC = lx.terms(*lx.SHARED_PLACE_WORDS, r"lift", r"elevator", r"street", r"bus stop", r"under (?:a|the) seat")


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


DETECTORS: tuple[Callable[[str, Place], Finding | None], ...] = (
    weapon, fire_smoke, person_down, distress, sharp_object, unattended_item, spill, obstruction, trash,
    *READINGS,  # two-word situations: a structure failing, a parcel ticking, a person at an edge, ...
)


NO_CUE = "no hazard cue in the caption"


def best(findings: list[Finding]) -> Finding:
    """Highest level wins; ties go to the hazard listed first in HAZARD_ORDER ('none' last)."""
    if not findings:
        return Finding("none", LOW, [NO_CUE])
    return max(findings, key=lambda f: (f.level.rank, f.hazard != "none",
                                        -lx.HAZARD_ORDER.index(f.hazard), f.concern))


def find(scene: SceneInput) -> Finding:
    text = normalise(scene)
    place = place_of(scene.context, text)
    found = [f for detect in DETECTORS if (f := detect(text, place)) is not None]
    return best(found)


class RulesReasoner:
    """Lexicon, place and people → hazard and level; templates for the message. No network, no model."""

    name = "rules"
    source = Source.RULES

    def __init__(self, backstop: Backstop | None = None) -> None:
        self.backstop = backstop  # may only raise a caption in which no detector found anything

    def find(self, scene: SceneInput) -> Finding:
        finding = find(scene)
        if self.backstop is not None and finding.reasons == [NO_CUE]:
            raised = self.backstop(scene, normalise(scene))
            if raised is not None and raised.level.rank > finding.level.rank:
                return raised
        return finding

    def assess(self, scene: SceneInput) -> Assessment:
        return to_assessment(self.find(scene), scene.context.zone, reasoner=self.name)
