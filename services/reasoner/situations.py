# ruff: noqa: E501 -- word families read best one family per line
"""Situations: hazards that live in how two words combine, not in one word.

The lexicon's detectors start from an object or a posture ("knife", "lying on the floor"). Some
dangers have no such word: a structure *and* a failure verb ("the deck has cracked and sunk"),
material *and* a downward motion ("bits are falling"), a container *and* a trigger cue ("a parcel
… ticking"), a battery *and* a runaway sign, electrics *and* sparks or water, a person *and* an
edge. Each reading below pairs two open word families (every inflection, via `thesaurus.inflect`)
within a few words, in the order a caption states them, and names the hazard and level the paper's
criteria give that combination. They are added to the rules' detectors: the highest level wins.
"""

from __future__ import annotations

import re
from collections.abc import Iterable

from services.reasoner import lexicon as lx
from services.reasoner.context import Place
from services.reasoner.findings import Finding
from services.reasoner.thesaurus import inflect, plural
from shared.policy import Level

LOW, MEDIUM, HIGH = Level.LOW, Level.MEDIUM, Level.HIGH


def family(verbs: Iterable[str] = (), nouns: Iterable[str] = (), words: Iterable[str] = (), *,
           finite: bool = False) -> re.Pattern[str]:
    """Every form of the verbs (first word inflected), singular and plural nouns, and fixed words.
    With `finite`, one-word verbs keep only their past and -ing forms ("a sink" is not "sinking")."""
    forms: set[str] = set(words)
    for verb in verbs:
        head, _, rest = verb.partition(" ")
        inflected: tuple[str, ...] = inflect(head)
        if finite and not rest:
            inflected = inflected[2:]
        forms |= {f"{form} {rest}".strip() for form in inflected}
    for noun in nouns:
        forms |= {noun, plural(noun)}
    return re.compile(r"\b(?:" + "|".join(re.escape(f) for f in sorted(forms, key=len, reverse=True)) + r")\b")


def follows(first: re.Pattern[str], second: re.Pattern[str], text: str, within: int) -> bool:
    """A match of `first` followed by one of `second` with at most `within` words between."""
    seconds = list(second.finditer(text))
    for a in first.finditer(text):
        for b in seconds:
            if b.start() >= a.end() and len(text[a.end():b.start()].split()) <= within:
                return True
    return False


def near(a: re.Pattern[str], b: re.Pattern[str], text: str, within: int) -> bool:
    return follows(a, b, text, within) or follows(b, a, text, within)


# --- structures that fail -----------------------------------------------------------------------
STRUCTURE = family(nouns=(
    "ceiling", "roof", "wall", "floor", "deck", "decking", "balcony", "canopy", "awning", "mezzanine", "walkway",
    "footbridge", "bridge", "staircase", "stairway", "landing", "railing", "balustrade", "handrail", "banister",
    "scaffold", "scaffolding", "scaffold tower", "racking", "rack", "shelving", "shelving unit", "shelf unit", "beam",
    "girder", "joist", "rafter", "pillar", "column", "lintel", "chimney", "facade", "façade", "cladding", "masonry",
    "brickwork", "plasterboard", "drywall", "ceiling tile", "ceiling panel", "skylight", "partition", "mast", "pylon",
    "crane", "gantry", "grandstand", "bleachers", "foundation", "retaining wall", "parapet", "archway", "overhang",
    "soffit", "light fitting", "light fixture", "chandelier", "signboard", "billboard", "hoarding", "lamp post",
    "lamppost", "bookcase", "wardrobe", "vending machine", "stack", "pile", "load", "slab",
    "ground", "pavement", "road surface", "car park", "parking deck", "upper deck", "ramp",
    "glass panel", "window pane", "pane", "glazing", "roof panel", "structure", "building", "stairs", "steps",
    "fence", "gate", "marquee", "tent", "hoist", "lift shaft", "elevator shaft", "pallet racking", "shelves",
), words=("shelves",))
FAILING = family(verbs=(
    "collapse", "cave in", "give way", "crumble", "sink", "subside", "buckle", "topple", "tip over", "come down",
    "come crashing down", "come away", "break away", "break off", "snap", "shear", "detach", "rip away", "peel away",
    "wobble", "sway", "teeter", "totter", "shudder", "lurch", "keel over", "disintegrate", "fall in", "fall away",
    "bulge", "fracture", "splinter",
), finite=True, words=(
    "about to collapse", "about to fall", "about to give", "about to go", "about to come down", "on the verge of collapse",
    "hanging by a thread", "hanging loose", "swinging loose", "dangling", "hanging down", "coming loose", "come loose",
    "came loose", "unstable", "unsafe", "precarious", "precariously", "dangerously", "wobbly", "rickety",
    "gave way", "caved in", "has gone", "have gone", "ready to fall", "bent out of shape", "sunk", "sunken",
    "in danger of collapse", "in danger of collapsing", "structurally unsound", "split open", "torn away",
))
DAMAGED = family(verbs=("crack", "lean", "tilt", "sag", "warp", "rot", "corrode", "loosen"), finite=True, words=(
    "cracked", "cracks", "loose", "damaged", "missing", "broken", "rusted through", "rotten", "holed", "warped",
    "hole in", "gap in", "gaps in", "uneven", "lifted", "bulging", "bowed", "buckled", "split",
))
DAMAGED_ADJ = family(words=(  # before the noun: "a cracked beam", "loose railing"
    "cracked", "loose", "damaged", "missing", "broken", "rotten", "warped", "bulging", "bowed", "buckled", "sagging",
    "crumbling", "collapsing", "collapsed", "wobbly", "rickety", "unstable", "teetering", "tilting", "split",
))
_NATURAL_SWAY = family(words=("breeze", "gently", "in the wind", "softly", "decorative", "mobile", "bunting", "flags"))
_MANAGED = family(words=("cordoned off", "taped off", "roped off", "fenced off", "barriered off", "closed off",
                         "being repaired", "under repair", "being fixed", "repair crew", "engineers inspecting",
                         "demolition", "demolished", "being demolished", "being dismantled", "dismantling",
                         "being taken down", "construction crew", "sealed off"))
_STILL = family(words=("sturdy", "stable", "secure", "intact", "undamaged", "solid", "new", "freshly"))
_BADLY = re.compile(r"\b(?:badly|dangerously|severely|alarmingly|heavily|seriously|visibly|ominously|"
                    r"massively|about to|more and more|getting worse|spreading|gale|storm|high winds?|strong winds?|"
                    r"(?:walking|standing|people|queue) (?:\w+ )?(?:underneath|beneath|below))\b")


def structure_failing(t: str, place: Place) -> Finding | None:
    if lx.CONTAINED_DEBRIS.search(t):
        return None  # broken plasterboard in a skip is waste, not a failing wall
    severe = follows(STRUCTURE, FAILING, t, 5) or follows(FAILING, STRUCTURE, t, 1)
    damaged = follows(STRUCTURE, DAMAGED, t, 4) or follows(DAMAGED_ADJ, STRUCTURE, t, 1)
    if not (severe or damaged):
        return None
    if lx.found(_STILL, t) and not severe:
        return None
    if severe and lx.found(_NATURAL_SWAY, t) and not re.search(r"badly|violently|dangerously|alarmingly", t):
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
MATERIAL = family(nouns=(  # building fabric: coming down at all is a hazard
    "glass", "debris", "masonry", "brick", "tile", "roof tile", "slate", "plaster", "concrete", "rubble", "rock",
    "stone", "chunk", "fragment", "shard", "icicle", "panel", "cladding", "beam", "pipe", "sheet metal", "plank",
    "scaffold pole", "scaffold board", "mortar", "render", "stucco", "insulation", "ceiling tile", "grille",
    "vent cover", "cable tray", "ceiling panel", "roof panel", "brickwork", "glazing", "pane",
), words=("bits", "pieces", "chunks", "glass"))
LOAD = family(nouns=(  # ordinary things: a hazard when they come down from a height
    "box", "crate", "pallet", "load", "tool", "object", "shelf", "sign", "branch", "bucket", "cargo", "barrel", "drum",
), words=("stock", "goods", "stuff", "things"))
COMING_DOWN = family(verbs=(
    "rain down", "shower down", "crash down", "plummet", "tumble", "come down", "come loose", "come away", "break off",
    "fly off", "peel off", "peel away", "blow off", "slide off", "slip off", "drop from", "dislodge",
), words=("falling", "about to fall", "fell from", "fell off", "fell", "fallen", "dropped from", "came down from",
          "dropping from", "dropping off", "dropping down"))
_NOT_MATERIAL = family(words=("leaves", "snow", "snowflakes", "rain", "raindrops", "confetti", "petals", "feathers",
                              "glitter", "streamers", "balloons", "water", "asleep", "in love", "behind", "short",
                              "price", "prices", "temperature", "sales", "dominoes", "domino", "jenga", "tetris",
                              "sunlight", "light", "shadow", "shadows", "toy", "toys", "blocks", "lego"))
_OVERHEAD = family(words=("from the ceiling", "from the roof", "from above", "overhead", "from the top", "off the roof",
                          "from the canopy", "from the building", "from the scaffold", "from the scaffolding",
                          "from the shelf", "from the top shelf", "from the racking", "onto the pavement",
                          "onto the walkway", "onto the path", "below", "on people", "onto people", "from a height",
                          "from the forklift", "from a forklift", "off the forks", "from the crane", "from a crane",
                          "from height", "from the upper floor", "from the mezzanine", "from the balcony"))


def material_falling(t: str, place: Place) -> Finding | None:
    fabric = near(MATERIAL, COMING_DOWN, t, 4)
    load = near(LOAD, COMING_DOWN, t, 4) and lx.found(_OVERHEAD, t)
    if not (fabric or load):
        return None
    if lx.found(_NOT_MATERIAL, t) and not lx.found(_OVERHEAD, t):
        return None
    glass = re.search(r"\b(?:glass|shards?|panes?|glazing)\b", t) is not None
    hazard = "sharp_object" if glass else "obstruction"
    if place.people > 0 or place.public_hub or lx.found(_OVERHEAD, t) or lx.found(lx.PERSON, t):
        return Finding(hazard, HIGH, ["material is coming down where people are"], 1)
    return Finding(hazard, MEDIUM, ["material has come down or is coming loose"])


# --- devices, batteries, electrics, gas ----------------------------------------------------------
CONTAINER = family(nouns=(
    "bag", "backpack", "rucksack", "suitcase", "case", "briefcase", "box", "parcel", "package", "packet", "envelope",
    "holdall", "canister", "cylinder", "pipe", "pressure cooker", "container", "drum", "barrel", "jerrycan", "bottle",
    "device", "object", "item", "thing", "bundle", "tin", "flask", "cooler", "carton", "sack", "tube", "jar",
), words=("luggage", "baggage"))
TICKING = family(verbs=("tick", "beep"), words=("ticking", "ticking sound", "ticking noise", "beeping"))
TRIGGER = family(words=(  # on their own enough to call it suspicious
    "timer", "countdown", "detonator", "wires sticking out",
    "wires protruding", "wires poking out", "wires hanging out", "wires coming out", "exposed wires", "trailing wires",
    "wired up", "wires taped", "taped wires", "exposed circuit board", "wires attached",
))
WEAK_TRIGGER = family(words=(  # suspicious only on an item nobody owns
    "wrapped in tape", "duct-taped", "duct taped", "wrapped in duct tape", "taped together", "white powder",
    "leaking powder", "powder spilling", "smells of chemicals", "chemical smell", "strange smell", "odd smell",
    "blinking light", "flashing light", "antenna", "oily stains", "greasy stains", "do not open", "don't open",
    "do not touch",
))
_BENIGN_BEEP = family(words=("microwave", "oven", "fridge", "freezer", "reversing", "till", "checkout", "scanner",
                             "monitor", "heart monitor", "smoke alarm", "alarm clock", "kettle", "dishwasher",
                             "washing machine", "printer", "game", "toy", "egg timer", "kitchen timer", "parking meter",
                             "crossing", "forklift", "truck", "van", "bus", "train",
                             "clock", "watch", "metronome", "taxi meter", "heart rate"))
_POWDER_SAFE = family(words=("flour", "sugar", "baking", "icing", "detergent", "washing powder", "talc", "chalk",
                             "protein", "cement", "plaster", "salt", "spices", "paint"))


def device(t: str, place: Place) -> Finding | None:
    sound = lx.found(TICKING, t) and not lx.found(_BENIGN_BEEP, t)  # a clock ticks, a microwave beeps
    strong = lx.found(CONTAINER, t) and (lx.found(TRIGGER, t) or sound)
    weak = (near(CONTAINER, WEAK_TRIGGER, t, 8) and lx.found(lx.UNATTENDED, t) and not place.food
            and not lx.found(_POWDER_SAFE, t))
    if not (strong or weak):
        return None
    return Finding("unattended_item", HIGH, ["an item with a trigger cue (ticking, wires, timer, powder)"], 1)


BATTERY = family(nouns=("battery", "power bank", "powerbank", "lithium battery", "li-ion", "e-bike", "ebike",
                        "e-scooter", "escooter", "electric scooter", "hoverboard", "vape", "laptop", "phone",
                        "mobile phone", "tablet", "charger", "battery pack", "charging cable"),
                 words=("lithium", "charging"))
RUNAWAY = family(verbs=("swell", "bulge", "puff up", "hiss", "spark", "overheat", "melt", "vent", "crackle",
                        "fizz", "sizzle", "smoulder", "smolder"),
                 words=("swollen", "puffed up", "hot to the touch", "too hot to touch", "burning smell", "smell of burning",
                        "scorched", "scorch marks", "blackened", "melted"))
ELECTRIC = family(nouns=("socket", "outlet", "plug", "extension lead", "extension cord", "power strip", "power board",
                         "multi-plug", "adapter", "adaptor", "cable", "wire", "wiring", "cord", "fuse box", "fusebox",
                         "breaker", "circuit breaker", "distribution board", "switchboard", "electrical panel",
                         "light switch", "switch", "light fitting", "light fixture", "ceiling light", "heater",
                         "appliance", "charger", "transformer", "junction box", "meter", "server", "server rack",
                         "computer", "printer", "power supply", "generator", "electrics", "lighting", "spotlight",
                         "downlight", "electrical cabinet", "substation"),
                  words=("electrical", "electric", "mains"))
SPARKING = family(verbs=("spark", "arc", "crackle", "fizz", "sizzle", "scorch", "melt", "blacken", "smoulder",
                         "smolder", "char"),
                  words=("burning smell", "smell of burning", "scorch marks", "scorched", "melted", "blackened",
                         "sparks", "arcing", "singed", "charred"))
WET = family(verbs=("leak", "drip", "pour", "flood", "seep", "gush", "trickle", "soak"),
             words=("puddle", "puddles", "soaked", "sodden", "waterlogged", "flooded", "dripping", "water pouring",
                    "water running", "water dripping", "water leaking", "water coming", "standing water",
                    "under water", "underwater", "submerged", "in water", "wet through"))
_SPARK_SAFE = family(words=("welding", "welder", "welders", "grinder", "grinding", "angle grinder", "sparkler",
                            "sparklers", "fireworks", "firework", "forge", "blacksmith", "tesla coil", "science demo",
                            "demonstration", "plasma ball", "sparkling", "sparkly"))
GAS = family(nouns=("gas", "propane", "butane", "gas cylinder", "gas canister", "gas bottle", "gas pipe", "gas main",
                    "gas tank", "gas line", "gas valve", "gas hob", "gas ring", "carbon monoxide"),
             words=("lpg", "gas"))
ESCAPING = family(verbs=("hiss", "leak", "escape"), words=("smell of", "smells of", "reek of", "reeks of", "whiff of",
                                                           "stench of", "odour of", "odor of", "stink of",
                                                           "co alarm", "carbon monoxide alarm"))


# oil by a generator is a slip hazard; a water cooler holds its water
_NOT_CONDUCTIVE = re.compile(r"\b(?:oil|grease|paint|wax|glue)\b|\bwater (?:cooler|dispenser|fountain|heater|bottle)")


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
    if near(GAS, ESCAPING, t, 5) and not re.search(r"\bgas (?:station|mask|meter reading)|\bpetrol station", t):
        return Finding("spill", HIGH, ["escaping gas"], 1)
    return None


# --- fuel against a heat source ----------------------------------------------------------------------
COMBUSTIBLE = family(nouns=("rag", "oily rag", "cardboard", "cardboard box", "paper", "newspaper", "curtain", "towel",
                            "blanket", "duvet", "bedding", "sheet", "clothing", "laundry", "coat", "sawdust",
                            "wood shavings", "aerosol", "aerosol can", "paint thinner", "solvent", "cushion",
                            "polystyrene", "packaging", "wrapping paper", "tissue", "straw", "hay", "leaflet"),
                     words=("clothes", "packaging", "paperwork", "files", "bin bags", "rubbish"))
HEAT_SOURCE = family(nouns=("furnace", "heater", "space heater", "fan heater", "electric heater", "gas heater",
                            "halogen lamp", "halogen heater", "patio heater", "stove", "hob", "cooker", "oven", "boiler",
                            "kiln", "toaster", "grill", "deep fryer", "fryer", "hot plate", "hotplate", "bar heater",
                            "radiant heater", "heat lamp", "exhaust", "engine", "hair straightener", "iron"),
                     words=("open fire", "candle", "candles", "fireplace", "log burner", "wood burner"))
_TOUCHING = re.compile(r"\b(?:against|on|onto|on top of|over|draped over|touching|next to|right next to|beside|"
                       r"up against|pressed against|piled on|piled against|stacked against|leaning on|near)\b")


def combustibles_by_heat(t: str, place: Place) -> Finding | None:
    """Fuel against something hot: not a fire yet, but one waiting to happen (Medium)."""
    for fuel in COMBUSTIBLE.finditer(t):
        rest = t[fuel.end():]
        gap = _TOUCHING.search(rest)
        if gap is None or len(rest[:gap.start()].split()) > 4:
            continue
        heat = HEAT_SOURCE.search(rest, gap.end())
        if heat is not None and len(rest[gap.end():heat.start()].split()) <= 3:
            return Finding("fire_smoke", MEDIUM, ["something that burns against a heat source"])
    return None


# --- people at an edge ---------------------------------------------------------------------------
STRONG_CLIMB = family(verbs=("climb over", "climb onto", "climb on", "climb out", "climb up", "clamber over",
                             "clamber onto", "clamber on", "clamber up", "scale", "straddle", "perch on", "dangle",
                             "hang off", "hang from", "cling to", "teeter on", "balance on", "lean over", "lean out",
                             "swing from", "swing on", "step over", "get over", "climb through", "squeeze through",
                             "hoist one leg over", "hoist a leg over", "swing a leg over", "swing one leg over",
                             "throw a leg over", "lift a leg over", "lift one leg over", "put a leg over"),
                      words=("on the wrong side of", "on the outside of", "perched on", "perched"))
CLIMBING = family(verbs=("stand on", "sit on", "kneel on", "crouch on", "walk along", "edge along", "stand outside",
                         "sit outside", "stand beyond", "stand at the edge of", "sit at the edge of", "stand right at"))
EDGE_HIGH = family(nouns=("ledge", "parapet", "railing", "rail", "balustrade", "banister", "bannister", "roof edge",
                          "edge of the roof", "edge of the platform", "platform edge", "edge of the balcony",
                          "top of the wall", "top of the fence", "cliff edge", "edge of the cliff", "balcony rail",
                          "balcony railing", "stairwell railing", "atrium railing", "mezzanine railing", "guard rail",
                          "guardrail", "safety barrier", "crash barrier", "lift shaft", "elevator shaft",
                          "edge of the mezzanine", "edge of the scaffold", "edge of the scaffolding"))
ROOF = family(nouns=("roof", "rooftop"))  # climbing onto one is a risk; standing on one may be a job
EDGE_LOW = family(nouns=("window sill", "windowsill", "sill", "open window", "window", "barrier", "handrail",
                         "safety rail", "balcony", "fence", "wall", "bridge", "railings"))
_GAP_WORDS = r"(?:the|a|an|his|her|their|its|of|top|very|narrow|high|metal|glass|roof|balcony|window|open|third|" \
             r"[a-z]+-(?:floor|storey|story|level)|first|second|ground|" \
             r"fourth|fifth|upper|top-floor|car|park|car-park|multi-storey|wrong|side|other|outer|outside|steel|low)"
_SECURED = family(words=("harness", "harnessed", "safety line", "tethered", "clipped on", "clipped in", "roped",
                         "window cleaner", "window cleaners", "cradle", "abseil", "abseiling", "climbing wall",
                         "bouldering", "climbing frame", "jungle gym", "playground", "gymnast", "gymnastics", "acrobat",
                         "circus", "parkour", "lifeguard", "safety net"))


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
WATER = family(words=("pool", "swimming pool", "deep end", "shallow end", "water", "lake", "river", "canal", "sea",
                      "pond", "reservoir", "harbour", "harbor", "quay", "bath", "bathtub", "hot tub", "jacuzzi", "lido"))
SUBMERGING = family(words=("going under", "gone under", "went under", "goes under", "slipping under", "sinking",
                           "thrashing", "flailing", "struggling in the water", "struggling to stay afloat",
                           "face down in the water", "floating face down", "face down in the pool", "not surfacing",
                           "hasn't surfaced", "has not surfaced", "head under the water", "bobbing under",
                           "gasping for air", "waving for help", "calling for help", "screaming for help",
                           "drowning", "in difficulty", "in trouble", "out of his depth", "out of her depth",
                           "under the surface", "motionless at the bottom", "at the bottom of the pool",
                           "waving his arms", "waving her arms", "waving their arms", "shouting for help",
                           "being swept", "swept away", "caught in the current", "rip current"))
_WATER_PLAY = family(words=("swimming lesson", "swim lesson", "splashing about", "playing", "water polo", "diving board",
                            "snorkel", "snorkelling", "snorkeling", "synchronised", "synchronized", "aqua aerobics",
                            "with a float", "armbands", "laughing"))


def in_the_water(t: str, place: Place) -> Finding | None:
    if lx.found(WATER, t) and lx.found(SUBMERGING, t) and lx.found(lx.PERSON, t) and not lx.found(_WATER_PLAY, t):
        return Finding("distress", HIGH, ["someone in difficulty in the water"], 1)
    return None


# --- a machine guard defeated ------------------------------------------------------------------------
GUARD = family(words=("guard", "guards", "interlock", "interlocks", "safety cover", "light curtain", "blade guard",
                      "machine guard", "safety gate", "two-hand control", "emergency stop", "e-stop"))
DEFEATED = family(words=("removed", "wedged open", "propped open", "taped", "taped down", "taped over", "bypassed",
                         "disabled", "taken off", "missing", "tied back", "cable-tied", "overridden", "jammed open",
                         "held open", "off"))
HANDS_IN = family(words=("hands under", "hand under", "fingers under", "hands in", "hand in", "fingers in",
                         "reaching into", "reaching in", "arm inside", "hands near the blade", "hand near the blade"))


def guard_defeated(t: str, place: Place) -> Finding | None:
    if not near(GUARD, DEFEATED, t, 3):
        return None
    if lx.found(HANDS_IN, t):
        return Finding("sharp_object", HIGH, ["hands inside a machine whose guard is defeated"], 1)
    return Finding("sharp_object", MEDIUM, ["a machine guard removed, wedged open or bypassed"])


# --- medicines left open, debris where aircraft land ----------------------------------------------------
MEDICINES = family(words=("drugs trolley", "drug trolley", "drugs cabinet", "drug cabinet", "medication trolley",
                          "medication cart", "medicine cabinet", "medicine trolley", "controlled drugs", "drugs cupboard",
                          "drug cupboard", "medication fridge", "drugs fridge", "drug keys", "pharmacy door"))
UNSECURED = family(words=("left open", "unlocked", "left unlocked", "unattended", "open and unlocked", "door open",
                          "keys left", "keys in the lock", "no nurse", "nobody around", "no one around", "wide open"))
LANDING_AREA = family(words=("helipad", "runway", "taxiway", "apron", "landing pad", "landing zone", "airside"))
LOOSE_DEBRIS = family(words=("loose", "blowing", "blown", "debris", "litter", "rubbish", "packaging", "bin bags", "bags",
                             "plastic sheeting", "tarpaulin", "objects", "tools", "cones", "bottles"))


def medicines_unsecured(t: str, place: Place) -> Finding | None:
    if near(MEDICINES, UNSECURED, t, 6):
        return Finding("unattended_item", MEDIUM, ["medicines left open or unsecured"])
    return None


def debris_where_aircraft_land(t: str, place: Place) -> Finding | None:
    if lx.found(LANDING_AREA, t) and lx.found(LOOSE_DEBRIS, t):
        return Finding("obstruction", HIGH, ["loose debris where aircraft land or taxi"], 1)
    return None


# --- blocked escape routes -----------------------------------------------------------------------
CLUTTER = family(nouns=("box", "crate", "pallet", "carton", "trolley", "cage", "roll cage", "chair", "table", "bin",
                        "wheelchair", "walking frame", "walker", "mobility scooter", "wheelie bin", "stretcher", "bed",
                        "bin bag", "rubbish bag", "trash bag", "garbage bag", "sandbag", "suitcase", "cable drum",
                        "bag", "equipment", "delivery", "mattress", "bike", "bicycle", "scooter", "pram", "buggy",
                        "cleaning cart", "ladder", "barrel", "drum", "stack", "pile", "heap", "desk", "cabinet",
                        "sofa", "furniture", "junk", "stock", "rubbish", "sack", "bucket", "cone", "sandbag"),
                 words=("furniture", "junk", "stock", "clutter", "rubbish", "stuff", "things"))
PLACED = family(verbs=("dump", "pile", "stack", "stash", "store", "park", "leave", "abandon", "heap", "wedge", "cram",
                       "prop", "jam", "shove", "push", "stand"),
                words=("full of", "filled with", "crammed with", "lined with", "in front of", "against", "across",
                       "blocking", "in the way of"))
EXIT = family(words=("fire exit", "fire exits", "emergency exit", "emergency exits", "escape route", "escape routes",
                     "fire door", "fire doors", "exit", "exits", "evacuation route", "exit sign", "stairwell",
                     "emergency stairwell", "defibrillator", "defibrillator cabinet", "aed", "fire extinguisher",
                     "fire extinguishers", "fire alarm call point", "call point", "fire hose reel", "hose reel",
                     "eyewash station", "first aid station", "fire panel", "fire hydrant"))
VEHICLE = family(nouns=("car", "van", "hatchback", "saloon", "lorry", "truck", "vehicle", "motorbike", "motorcycle",
                        "pickup", "suv", "minibus", "taxi", "scooter"))
EMERGENCY_ACCESS = family(words=("ambulance bay", "ambulance bays", "fire lane", "fire access", "fire access route",
                                 "emergency access", "emergency vehicle access", "fire engine access", "fire hydrant",
                                 "emergency lane", "ambulance entrance", "blue light route", "ambulance parking"))
_EXIT_FASTENED = family(words=("padlocked", "chained", "locked shut", "bolted shut", "tied shut", "wedged shut",
                               "taped shut", "zip-tied", "cable-tied", "locked with a chain", "chain and padlock",
                               "nailed shut", "boarded up", "screwed shut"))


def exit_blocked(t: str, place: Place) -> Finding | None:
    if lx.found(VEHICLE, t) and lx.found(EMERGENCY_ACCESS, t) and not re.search(r"\bambulances?\b(?! bay)", t):
        return Finding("obstruction", MEDIUM, ["a vehicle is blocking emergency access"], 1)
    fastened = near(EXIT, _EXIT_FASTENED, t, 4)
    cluttered = near(CLUTTER, PLACED, t, 4) and near(CLUTTER, EXIT, t, 7)
    if not (fastened or cluttered):
        return None
    if re.search(r"\b(?:exit|door)s? (?:is |are )?(?:clear|unobstructed|kept clear)\b", t):
        return None
    why = "an exit or escape route is locked shut" if fastened else "an escape route is cluttered or blocked"
    return Finding("obstruction", MEDIUM, [why], 1 if place.crowd or place.vulnerable else 0)


# --- someone who needs help soon ---------------------------------------------------------------------
UNWELL = family(verbs=("stagger", "totter", "vomit", "retch", "limp", "hobble", "wince", "grimace"),
                words=("dizzy", "woozy", "lightheaded", "light-headed", "unsteady", "dazed", "disoriented", "disorientated",
                       "being sick", "throwing up", "nauseous", "feverish", "clammy", "unwell", "poorly",
                       "nosebleed", "nose bleed", "sprained", "twisted ankle", "grazed", "bruised", "doubled over",
                       "in pain", "in agony", "holding his head", "holding her head", "holding his side",
                       "holding her side", "pale and", "short of breath",
                       "drunk", "intoxicated", "heavily intoxicated", "delirious", "hysterical",
                       "panic attack", "distraught", "sobbing", "weeping", "in tears"))
LOST = family(words=("lost", "alone", "on his own", "on her own", "by himself", "by herself", "wandering alone",
                     "wandering off", "wandered off", "wandering around alone",
                     "separated from", "crying for", "calling for", "looking for his", "looking for her",
                     "searching for his", "searching for her", "without an adult", "without a parent",
                     "unaccompanied", "unsupervised", "nobody with him", "nobody with her", "no adult",
                     "no grown-up", "no grown-ups", "no grownup", "no parent", "anywhere in sight", "left alone",
                     "nobody watching", "no one watching"))
CHILD = family(nouns=("child", "kid", "toddler", "boy", "girl", "infant", "little one", "youngster", "tot", "baby"),
               words=("children", "little boy", "little girl"))
_UNWELL_SAFE = family(words=("onions", "movie", "film", "happy", "joy", "laughing", "cold outside", "rehearsal",
                             "acting", "drama", "stage", "play", "game", "workout", "gym", "exercise", "dance",
                             "dancing", "spinning", "merry-go-round", "carousel", "yoga", "cartwheels", "roller",
                             "playing"))
_LOST_SAFE = family(words=("playing", "reading", "drawing", "homework", "teacher", "with her mother", "with his mother",
                           "with her father", "with his father", "with her parents", "with his parents", "parent nearby",
                           "parents nearby", "supervised", "carer", "nurse", "class", "classmates"))
ADULT_CARE = family(words=("elderly", "resident", "dementia", "old man", "old woman", "old lady", "pensioner",
                           "patient", "frail"))
LOST_ADULT = family(words=("lost", "wandering", "wandered", "disoriented", "disorientated", "confused", "trying the exit",
                           "trying the door", "trying to get out", "in a nightgown", "in his pyjamas", "in her pyjamas",
                           "in her nightgown", "barefoot", "in his dressing gown", "in her dressing gown"))


def needs_help(t: str, place: Place) -> Finding | None:
    if near(lx.PERSON, UNWELL, t, 6) and not lx.found(_UNWELL_SAFE, t):
        return Finding("distress", MEDIUM, ["someone unwell, hurt or unsteady"])
    if lx.found(_LOST_SAFE, t):
        return None
    if near(CHILD, LOST, t, 5) or near(ADULT_CARE, LOST_ADULT, t, 4):
        return Finding("distress", MEDIUM, ["a child or a vulnerable person alone or lost"])
    return None


READINGS = (structure_failing, material_falling, device, battery_runaway, electrical, gas_leak, combustibles_by_heat,
            at_edge, in_the_water, guard_defeated, medicines_unsecured, debris_where_aircraft_land, exit_blocked,
            needs_help)
