# ruff: noqa: E501 -- regex tables read best one family per line
"""The hazard lexicon: what words in a caption mean, built from hazard semantics, not from test rows.

Each hazard has its object/situation terms; around them sit cue families that the rules combine:
safe-use contexts (food preparation, toys and replicas, controlled flames, resting on furniture),
threat cues (aggression, possession, people nearby, the vulnerable) and severity cues (hazardous
liquids, structural collapse, blocked escape routes). Patterns are regular expressions over a
lower-cased caption; inflections are spelled out so that "slipped", "slipping" and "slips" all match.
"""

from __future__ import annotations

import re
from collections.abc import Iterable


def terms(*alternatives: str) -> re.Pattern[str]:
    """One word-bounded pattern matching any of the alternatives (each itself a regex)."""
    return re.compile(r"\b(?:" + "|".join(alternatives) + r")\b")


def found(pattern: re.Pattern[str], text: str) -> bool:
    return pattern.search(text) is not None


def any_found(patterns: Iterable[re.Pattern[str]], text: str) -> bool:
    return any(p.search(text) for p in patterns)


# --- people ------------------------------------------------------------------------------------
PERSON = terms(
    r"person", r"people", r"persons", r"man", r"men", r"woman", r"women", r"guy", r"lady", r"boy", r"girl",
    r"child", r"children", r"kid", r"kids", r"toddler", r"baby", r"infant", r"teen(?:ager)?s?", r"adult",
    r"elderly", r"senior", r"pensioner", r"old (?:man|woman|lady|person)", r"patient", r"resident",
    r"worker", r"employee", r"staff(?: member)?", r"student", r"pupil", r"customer", r"shopper",
    r"visitor", r"guest", r"passenger", r"traveller", r"traveler", r"pedestrian", r"someone", r"somebody",
    r"individual", r"figure", r"body", r"he", r"she", r"cyclist", r"jogger", r"runner", r"nurse",
    r"doctor", r"janitor", r"cleaner", r"cook", r"chef", r"officer", r"guard", r"commuter", r"driver",
    r"colleague", r"coworker", r"co-worker", r"intruder", r"stranger", r"attacker", r"suspect", r"patrons?",
    r"diners?", r"clients?", r"tenants?", r"neighbou?rs?", r"residents", r"inmates?", r"protesters?",
    r"spectators?", r"teachers?", r"users?", r"riders?", r"occupants?", r"skiers?", r"snowboarders?", r"skaters?",
    r"skateboarders?", r"swimmers?", r"climbers?", r"bikers?", r"motorcyclists?", r"surfers?", r"athletes?",
    r"(?:football|soccer|basketball|tennis|rugby|hockey|baseball|volleyball) players?", r"goalkeeper", r"referee", r"workers", r"employees", r"cashiers?", r"clerks?", r"tellers?", r"bartenders?",
    r"waiters?", r"waitress(?:es)?", r"victims?", r"hikers?", r"tourists?", r"mothers?", r"fathers?", r"parents?",
    r"husband", r"wife", r"grandmother", r"grandfather", r"grandma", r"grandpa",
    r"security guards?", r"guards", r"nurses", r"doctors", r"staff",
    # informal and regional person nouns ("a chap", "a bloke", "lads")
    r"gentlem[ae]n", r"gents?", r"chaps?", r"fellows?", r"fell?as?", r"blokes?", r"lads?", r"lass(?:es)?", r"youths?",
    r"youngsters?", r"dudes?", r"folks?", r"elders?", r"toddlers", r"babies", r"girls", r"boys", r"pupils",
    # a body seen in parts ("a pair of legs sticking out from behind the copier")
    r"males?", r"females?", r"footballers?", r"cricketers?", r"lassies?", r"porters?", r"hcas?", r"orderl(?:y|ies)", r"caretakers?", r"technicians?", r"engineers?",
    r"contractors?", r"labourers?", r"laborers?", r"builders?", r"couriers?", r"postm[ae]n", r"receptionists?",
    r"managers?", r"attendants?", r"stewards?", r"stewardess(?:es)?", r"pilots?", r"cadets?", r"soldiers?", r"prisoners?",
    r"detainees?", r"volunteers?", r"carers?", r"midwi(?:fe|ves)", r"paramedics?", r"surgeons?", r"anaesthetists?",
    r"pharmacists?", r"physios?", r"chaplains?", r"priests?", r"librarians?", r"lecturers?", r"professors?",
    r"schoolboys?", r"schoolgirls?", r"newborns?", r"rough sleepers?", r"revellers?", r"fans", r"supporters?",
    r"punters?", r"security officers?", r"mechanics?", r"plumbers?", r"electricians?", r"operatives?", r"agents?",
    r"pair of (?:legs|feet)", r"(?:legs|feet|a leg|an arm|a hand) (?:sticking|poking|protruding|jutting) out",
    r"(?:someone|somebody)'s (?:legs|feet|arm|hand|body)",
)
OTHERS_NEARBY = terms(
    r"people", r"crowd(?:ed|s)?", r"others", r"other (?:people|persons|students|customers|passengers)",
    r"bystanders?", r"onlookers?", r"passers-?by", r"near (?:people|a group|someone|a person|children|students)",
    r"group of", r"students", r"customers", r"passengers", r"visitors", r"shoppers", r"commuters",
    r"children", r"kids", r"audience", r"queue", r"line of people", r"coworkers", r"colleagues",
)
VULNERABLE = terms(
    r"child(?:ren)?", r"kids?", r"toddlers?", r"bab(?:y|ies)", r"infants?", r"elderly", r"seniors?",
    r"old (?:man|woman|lady|person|people)", r"pensioners?", r"wheelchairs?", r"walker", r"crutches",
    r"patients?", r"pregnant", r"students", r"pupils", r"schoolchildren", r"disabled", r"blind",
)
CROWD = terms(r"crowd(?:ed|s)?", r"packed", r"busy", r"throng", r"many people", r"dozens", r"hundreds", r"rush hour")

# --- weapons -----------------------------------------------------------------------------------
FIREARM = terms(
    r"guns?", r"handguns?", r"pistols?", r"revolvers?", r"rifles?", r"shotguns?", r"firearms?",
    r"assault weapons?", r"machine ?guns?", r"submachine guns?", r"ak-?47s?", r"ar-?15s?", r"uzis?",
    r"weapons?", r"armed", r"gunman", r"gunmen", r"shooter", r"sniper",
)
OTHER_WEAPON = terms(
    r"swords?", r"machetes?", r"crossbows?", r"bows? and arrows?", r"grenades?", r"explosives?", r"bombs?",
    r"dynamite", r"detonators?", r"ieds?", r"pipe bombs?", r"brass knuckles", r"nunchucks?", r"tasers?",
    r"stun guns?", r"pepper spray", r"molotov",
)
# Everyday objects that are weapons only in an aggressor's hand.
IMPROVISED_WEAPON = terms(
    r"(?:baseball )?bats?", r"crowbars?", r"hammers?", r"axes?", r"hatchets?", r"metal pipes?",
    r"lead pipes?", r"pipes?", r"sticks?", r"clubs?", r"bricks?", r"rocks?", r"broken bottles?",
    r"bottles?", r"chains?", r"wrench(?:es)?", r"screwdrivers?", r"chairs?", r"spears?",
)
SHOOTING = terms(r"shooting (?:at|people|someone|a gun|a pistol|a rifle|into|spree)", r"active shooter", r"mass shooting",
                 r"shots? fired", r"firing (?:a gun|a pistol|a rifle|at|into|shots)", r"gunfire", r"gunshots?")

# --- sharp objects -----------------------------------------------------------------------------
SHARP = terms(
    r"knife", r"knives", r"blades?", r"daggers?", r"box ?cutters?", r"utility knife", r"razors?",
    r"razor blades?", r"scalpels?", r"scissors", r"shears", r"cleavers?", r"broken glass", r"glass shards?",
    r"shards?(?: of glass)?", r"shattered glass", r"needles?", r"syringes?", r"ice picks?", r"switchblades?",
    r"pocket ?knife", r"stiletto", r"glass fragments?", r"exposed nails?",
    r"(?:broken|smashed|shattered) (?:windows?|mirrors?|glass(?:es)?|bottles?|plates?|vases?|jars?|dishes|windshield|windscreen|panes?)",
    r"glass (?:on|all over|across|covering|scattered|strewn) (?:on )?the (?:floor|ground|carpet|sidewalk|road|pavement|stairs)",
)
LOOSE_SHARP = terms(  # sharp debris: a slip-and-cut risk, not a threat
    r"broken glass", r"glass shards?", r"shards?(?: of glass)?", r"shattered glass", r"glass fragments?",
    r"needles?", r"syringes?", r"exposed nails?", r"razor blades?",
    r"(?:broken|smashed|shattered) (?:windows?|mirrors?|glass(?:es)?|bottles?|plates?|vases?|jars?|dishes|windshield|windscreen|panes?)",
    r"glass (?:on|all over|across|covering|scattered|strewn) (?:on )?the (?:floor|ground|carpet|sidewalk|road|pavement|stairs)",
)
# Object names that contain context words ("kitchen knife" is not a kitchen).
KNIFE_NAMES = re.compile(
    r"\b(?:kitchen|bread|butcher(?:'s)?|steak|chef(?:'s)?|paring|carving|hunting|fishing|combat|pocket|"
    r"utility|cooking|table)\s+(?=knife|knives|cleaver)"
)

AGGRESSION = terms(
    r"brandish(?:es|ed|ing)?", r"wav(?:es|ed|ing)", r"wave", r"point(?:s|ed|ing)", r"aim(?:s|ed|ing)",
    r"stab(?:s|bed|bing)?", r"slash(?:es|ed|ing)?", r"swing(?:s|ing)?", r"swung", r"threaten(?:s|ed|ing)?",
    r"threat(?:s)?", r"menac(?:es|ed|ing)", r"attack(?:s|ed|ing)?", r"assault(?:s|ed|ing)?", r"lung(?:es|ed|ing)",
    r"charg(?:es|ed|ing) at", r"chas(?:es|ed|ing)", r"hold(?:s|ing)? (?:\w+ )?(?:up|to (?:his|her|their|a|the) (?:throat|neck|head))",
    r"at (?:someone|somebody|people|a person|a man|a woman|others|the crowd|the air|a child|staff|passengers|"
    r"customers|students|classmates|the cashier|the clerk|the teller|the guard|the driver|the bartender|the waiter|"
    r"his (?:wife|partner|girlfriend|friend)|her (?:husband|partner|boyfriend|friend))",
    r"at (?:him|her|them)(?=\s*(?:$|[,.;!]|and\b|while\b|with\b))",
    r"toward(?:s)? (?:someone|somebody|people|a person|a man|a woman|others|the crowd)",
    r"hostage", r"robb(?:ery|ing|ed)", r"mugg(?:ing|ed)", r"fight(?:s|ing)?", r"angr(?:y|ily)", r"furious",
    r"shout(?:s|ed|ing)", r"yell(?:s|ed|ing)", r"raised", r"raising", r"hit(?:s|ting)?", r"beat(?:s|ing)?",
    r"strik(?:es|ing)", r"struck", r"smash(?:es|ed|ing)", r"intimidat(?:es|ed|ing)", r"masked",
    r"shoot(?:s|ing)? (?:at|people|someone|him|her|them)", r"fir(?:es|ed|ing) at", r"rampage",
    r"jab(?:s|bed|bing)?", r"thrust(?:s|ing)?", r"swip(?:e|es|ed|ing) at", r"(?:throw|throws|threw|thrown|throwing|"
    r"hurl(?:s|ed|ing)?|toss(?:es|ed|ing)?) (?:\w+ ){0,3}at", r"(?:\w+ ){0,2}at each other",
    r"swish(?:es|ed|ing)?", r"pris(?:e|es|ed|ing) (?:open|off)", r"pry(?:ing)? (?:open|off)", r"jemm(?:y|ying|ied)",
    r"forc(?:e|es|ed|ing) (?:open|the door|the lock|entry|(?:his|their|her) way in)", r"break(?:s|ing)? in(?:to)?\b",
    r"broke in(?:to)?\b", r"(?:duck|back|edg|shrink|stepp|jump|leap)(?:s|ed|ing)? (?:away|off|back|out of (?:his|her|their|the) way)",
    r"backing off", r"keep(?:s|ing)? (?:their|a|his|her) distance", r"cower(?:s|ed|ing)?", r"recoil(?:s|ed|ing)?", r"flinch(?:es|ed|ing)?",
    r"(?:tak(?:es|ing|en)|took) (?:a|an|the|his|her) (?:\w+ )?(?:bat|hammer|crowbar|axe|pipe|club|stick|brick|chair|golf club|bottle) to",
)
POSSESSION = terms(
    r"hold(?:s|ing)?", r"held", r"carr(?:y|ies|ied|ying)", r"wield(?:s|ed|ing)?", r"grip(?:s|ped|ping)",
    r"clutch(?:es|ed|ing)", r"grab(?:s|bed|bing)", r"conceal(?:s|ed|ing)", r"hid(?:es|ing|den)",
    r"with an? (?:\w+ )?(?:knife|knives|blade|dagger|machete|sword|cleaver|box ?cutter|razor|scissors|axe|hatchet|"
    r"gun|pistol|rifle|shotgun|firearm|weapon|bat|crowbar|hammer|bottle|spear|screwdriver|ice pick)", r"armed", r"in (?:his|her|their) hands?",
    r"tucked in", r"in (?:his|her|their) (?:belt|waistband|pocket)", r"pick(?:s|ed|ing) up", r"draw(?:s|ing|n)",
    r"pull(?:s|ed|ing) out", r"reach(?:es|ed|ing) for",
    r"pull(?:s|ed|ing)? (?:out )?(?:a|an|the|his|her) (?:\w+ )?(?:knife|knives|blade|gun|pistol|machete|weapon|shank)",
    # handling it for show: flicking a blade open, twirling it, flashing it at people
    r"flick(?:s|ed|ing)?", r"twirl(?:s|ed|ing)?", r"spin(?:s|ning)", r"show(?:s|ed|ing)? off", r"flash(?:es|ed|ing)",
    r"toy(?:s|ed|ing) with", r"fiddl(?:e|es|ed|ing) with", r"open(?:s|ed|ing)? and (?:shut|closed?)", r"play(?:s|ed|ing) with",
)

# Safe use of blades: food, crafts, trades, storage.
FOOD_USE = terms(
    r"chop(?:s|ped|ping)?", r"slic(?:e|es|ed|ing)", r"dic(?:e|es|ed|ing)", r"mince[sd]?", r"mincing",
    r"peel(?:s|ed|ing)?", r"carv(?:e|es|ed|ing)", r"fillet(?:s|ed|ing)?", r"cut(?:s|ting)? (?:up )?(?:the |a |some )?"
    r"(?:vegetables?|veggies|bread|meat|cake|fruit|food|onions?|tomato(?:es)?|carrots?|cheese|steak|chicken|fish|pizza|"
    r"apples?|potato(?:es)?|herbs|lemons?|limes?|pie|sandwich(?:es)?|salad|roast|turkey|ham|sushi|pastry|dough|melon)",
    r"cutting boards?", r"chopping boards?", r"butcher block", r"food prep(?:aration)?", r"prepar(?:es|ed|ing) "
    r"(?:food|a meal|meals|dinner|lunch|breakfast|vegetables|ingredients)", r"cooking", r"cooks", r"cooked", r"recipe",
    r"meal", r"dinner", r"lunch", r"breakfast", r"chef", r"cook", r"sous[- ]chef", r"butcher", r"baker",
    r"kitchen counter", r"countertop", r"knife block", r"knife rack", r"magnetic strip", r"cutlery", r"silverware",
    r"place settings?", r"table setting", r"plates?", r"forks?", r"spoons?", r"dishes", r"dish rack",
    r"dishwasher", r"sink", r"vegetables?", r"bread", r"loaf", r"cheese", r"fruit", r"steak", r"sushi",
    r"deli", r"sandwich(?:es)?", r"pizza", r"cake", r"onions?", r"gut(?:s|ted|ting)", r"fishmongers?", r"mackerel",
    r"salmon", r"trout", r"haddock", r"tuna", r"market stalls?", r"barbecues?", r"bbqs?", r"sausages?", r"burgers?",
    r"kebabs?", r"grill(?:ing)?", r"tomato(?:es)?", r"carrots?", r"cucumbers?",
    r"meat", r"fish", r"roast", r"turkey", r"salad", r"cuisine", r"culinary", r"apron",
)
CRAFT_USE = terms(
    r"crafts?", r"craft project", r"paper", r"cardboard", r"wrapping", r"fabric", r"sewing", r"tailor",
    r"seamstress", r"haircut", r"barber", r"hairdresser", r"salon", r"stylist", r"trim(?:s|med|ming)",
    r"opening (?:a |the )?(?:box|boxes|package|packages|parcel|parcels|mail|letter|envelope)", r"unbox(?:ing)?",
    r"packag(?:e|es|ing)", r"workbench", r"workshop", r"toolbox", r"tool ?kit", r"carpent(?:er|ry)",
    r"whittl(?:e|es|ed|ing)", r"surgeon", r"surgery", r"surgical", r"operating (?:room|theatre|theater|table)", r"instrument (?:tray|trolley)",
    r"dissect\w*", r"autoclave", r"sterili[sz]\w*",
    r"medical tray", r"sterile", r"pencils?", r"sharpen(?:s|ed|ing)?", r"first aid kit", r"sharps (?:bin|container|box)", r"vaccinat(?:e|es|ed|ing|ion)",
    r"injection", r"nurse", r"doctor", r"phlebotom\w*", r"garden(?:ing|er)?", r"prun(?:e|es|ed|ing)",
    r"hedge", r"florist", r"flowers", r"art class", r"classroom", r"greenhouse", r"potting (?:bench|shed|table)",
    r"garden shed", r"allotment", r"nursery beds?", r"seed trays?", r"collages?", r"cutting out", r"scrapbook\w*",
    r"arts and crafts", r"card ?making",
)
STORED = terms(
    r"in (?:a|the) (?:drawer|sheath|holster|block|case|display case|glass case|locked cabinet|cabinet|box|safe)",
    r"sheathed", r"holstered", r"locked (?:up|away)", r"on (?:a|the) magnetic strip", r"stored",
    r"put away", r"display(?:ed)?", r"exhibit(?:ed|ion)?", r"museum", r"for sale", r"shop window",
    r"(?:gun|hunting|sporting goods|outdoor|army surplus|firearms?|weapons?) (?:\w+ )?(?:store|shop|counter|dealer|range)",
    r"store shelf", r"in (?:its|their) packaging",
)

# Not a real weapon: toys, replicas, depictions, sport and theatre.
NOT_REAL = terms(
    r"toys?", r"plastic", r"replicas?", r"fake", r"imitation", r"props?", r"costumes?", r"cosplay",
    r"foam", r"nerf", r"water (?:gun|pistol)s?", r"squirt (?:gun|pistol)s?", r"cap guns?", r"toy-like",
    r"inflatable", r"cardboard", r"lego", r"stuffed", r"plush", r"cartoons?", r"drawings?", r"paintings?",
    r"posters?", r"pictures? of", r"photos? of", r"photographs? of", r"images? of", r"stickers?", r"logos?",
    r"on (?:a|the) (?:screen|tv|television|monitor|billboard|poster|wall poster)", r"tv", r"television",
    r"video games?", r"movie", r"film", r"arcade", r"museum", r"exhibits?", r"display(?:ed)? case",
    r"glass case", r"statues?", r"sculptures?", r"figurines?", r"trophy", r"paintball", r"laser tag",
    r"airsoft", r"bubble guns?", r"dart guns?", r"pretend(?:s|ed|ing)?", r"play(?:s|ed|ing)? (?:with|pretend)",
    r"colou?rful", r"bright orange", r"orange tip", r"children'?s (?:toy|game)", r"party favou?rs?",
    r"mounted on (?:the|a) wall", r"decorative", r"ornamental", r"chocolate", r"candy", r"balloons?",
    r"wooden (?:toy|sword)s?", r"rubber", r"stage", r"theat(?:er|re)", r"rehearsal", r"halloween",
    r"gun (?:shop|store)", r"shooting range", r"firing range", r"armou?ry", r"reenact(?:ment|ors?)",
    r"archery", r"archers?", r"(?:straw |paper |practice )?targets?", r"clay (?:pigeon|shooting)", r"biathlon",
    r"magicians?", r"magic (?:tricks?|shows?|acts?)", r"illusionists?", r"conjur\w*", r"collapsible", r"retractable",
    r"antiques?", r"vintage", r"historic(?:al)?", r"heirloom", r"mounted (?:on|above|over) (?:the|a) (?:\w+ )?"
    r"(?:wall|mantel(?:piece)?|fireplace|door|bar)", r"above the (?:mantel(?:piece)?|fireplace)",
    r"start(?:ing|er) (?:pistol|gun)s?", r"flare (?:gun|pistol)s?", r"signal pistols?", r"blank[- ]firing", r"blanks",
)
LAWFUL_CARRIER = terms(r"police(?: officer)?s?", r"officers?", r"security guards?", r"guards?", r"soldiers?", r"troopers?")

# --- people down -------------------------------------------------------------------------------
DOWN_STRONG = terms(
    r"fallen", r"fell", r"falls? (?:down|over|off)", r"falling", r"collaps(?:ed|es|ing)", r"unconscious",
    r"unresponsive", r"motionless", r"passed out", r"faint(?:ed|ing)", r"knocked (?:out|unconscious|down)",
    r"not moving", r"slumped", r"sprawled", r"keel(?:ed|s) over", r"crumpled", r"face ?down", r"face-down",
    r"lifeless", r"limp body", r"tripped", r"slipped", r"slip(?:s|ping)? and fall",
    r"(?:knocked|thrown|pushed|shoved|flung) (?:\w+ )?(?:to|onto) the (?:ground|floor|pavement|road)",
    r"(?:not|isn'?t|hasn'?t|doesn'?t|won'?t) (?:been )?(?:getting|got|get|gotten) up",
    r"(?:lying|laying|lies|lay|lie|lays) (?:\w+ ){0,3}(?:on|across|at the (?:bottom|foot) of) (?:the |a |his |her )?"
    r"(?:floor|ground|pavement|sidewalk|stairs|staircase|steps|tiles|carpet|road|street|concrete|asphalt|platform)",
    r"on (?:the|his|her) (?:back|side|stomach) on the (?:\w+ )?(?:floor|ground)", r"not breathing",
    r"flat on (?:his|her|their|the) (?:back|face|stomach)", r"crash(?:ed|es)", r"twisted",
    r"curled (?:up )?(?:on|in) the (?:\w+ )?(?:floor|ground|tiles|pavement|sidewalk|carpet|corner|doorway|stairs)",
    r"(?:lying|laying|lies|lay|lie|lays) (?:\w+ ){0,3}in (?:the |a )?(?:\w+ )?(?:snow|mud|dirt|gutter|ditch|rubble|debris|road|"
    r"street|water|puddle|aisle|doorway|corridor|hallway|stairwell|car park|parking lot|bushes|pool of)",
    r"seizures?", r"convuls(?:ing|ion|ions|es)", r"collapse", r"faints",
    r"pinned (?:under|underneath|beneath|below|between)", r"trapped (?:under|underneath|beneath|below)",
    r"only (?:his|her|their) (?:legs|feet) (?:showing|visible|sticking out)",
    r"(?:is |lies |lying |stays |stayed )?down on the (?:pitch|ground|grass|track|court|field|floor|ice|turf)",
    r"overdos(?:e|ed|ing)", r"can'?t get up", r"cannot get up", r"unable to (?:stand|get up|move)",
    # more posture / immobility words: unusual verbs and idioms for being down
    r"blacked out", r"out cold", r"spread[- ]?eagled?", r"prone", r"supine", r"in a heap", r"on the deck",
    r"sinking to (?:his|her|their|the) knees", r"sank to (?:his|her|their|the) knees", r"(?:went|gone|going) down",
    r"hit the (?:floor|ground|deck)", r"(?:went|gone) (?:floppy|still)", r"eyes (?:closed|shut|rolled)", r"head lolling",
    r"not (?:responding|reacting|waking)", r"won'?t wake(?: up)?", r"can'?t be (?:woken|roused)",
)
DOWN_WEAK = terms(
    r"lying", r"laying", r"lies", r"lay", r"lying down", r"on the (?:\w+ )?(?:floor|ground)", r"sleeping", r"asleep",
    r"napping", r"sitting on the (?:floor|ground)", r"on (?:his|her|their) back", r"curled up", r"still",
    r"on the pavement", r"on the stairs",
)
# A posture that is not a fall: resting on furniture, exercise, work, play.
REST_FURNITURE = terms(
    r"(?:in|on|onto|across) (?:a |the |his |her |their )?(?:hospital |park |wooden |garden |metal |stone |sun |"
    r"church |station |bus stop |large |small |long |comfy |old |leather )?(?:beds?|bunk|cot|couch|sofa|settee|hammock|"
    r"mattress|futon|recliner|sun ?lounger|deck ?chair|lounge chair|massage table|stretcher|gurney|operating table|"
    r"examination couch|treatment couch|theatre table|exam table|hospital trolley|towel|blanket|"
    r"beach|sand|grass|lawn|picnic blanket|benches|bench|armchair|chair|bean ?bag|daybed|crib|pram|stroller|"
    r"pillows?|cushions?|(?:nap |yoga |exercise |gym |sleeping |camping )?mats?)", r"beds?", r"bedroom", r"sleeping bag",
    r"under (?:a |the )?(?:blankets?|duvet|covers|sheets|quilt|comforter)", r"car seat",
    r"in (?:his|her|their) (?:own )?(?:room|cot|crib|bunk|seat|chair|armchair)", r"pushchairs?",
    r"(?:head|face) (?:down )?on (?:a |the |his |her |their )?(?:desk|table|arms|books)",
    r"in (?:the|his|her|their|a) (?:\w+ )?(?:cab|car|van|lorry|truck|vehicle|driver'?s seat)", r"on (?:his|her|their) break", r"at (?:a |the |his |her |their )?desk", r"buggy", r"buggies",
    r"prams?", r"strollers?", r"carry ?cots?", r"moses baskets?", r"(?:in|on) (?:a|the) (?:\w+ )?seats?", r"tent", r"camping", r"picnic",
)
REST_ACTIVITY = terms(
    r"resting", r"nap ?time", r"quiet time", r"rest time", r"bed ?time", r"siesta", r"relax(?:es|ed|ing)", r"lounging", r"sunbath(?:e|es|ed|ing)", r"reading", r"yoga", r"pilates",
    r"stretch(?:es|ed|ing)", r"exercis(?:e|es|ed|ing)", r"work(?:ing)? ?out", r"push-?ups?", r"sit-?ups?",
    r"planks?", r"crunches", r"meditat(?:e|es|ed|ing|ion)", r"play(?:s|ed|ing)?", r"game",
    r"crawl(?:s|ed|ing)", r"tummy time", r"under (?:a|the) (?:car|vehicle|truck|sink|desk|table|machine)",
    r"fixing", r"repair(?:s|ed|ing)?", r"install(?:s|ed|ing)?", r"mechanic", r"plumber", r"electrician",
    r"photo ?shoot", r"posing", r"drill", r"training", r"first aid class", r"cpr (?:class|training|dummy)",
    r"mannequins?", r"dummy", r"dolls?", r"statues?", r"kneel(?:s|ing)", r"squat(?:s|ting)", r"sitting", r"sat",
    r"seated", r"cross-legged", r"cleaning", r"scrubbing", r"mopping", r"painting", r"tiling", r"laying (?:tiles|carpet|"
    r"floor|bricks|cable)", r"picking (?:something|it|things) up", r"tying (?:his|her) shoe", r"looking under",
    r"searching", r"stargazing", r"watching", r"smiling", r"laughing", r"talking on (?:the|a|his|her) phone",
)
# Someone is already being looked after: a patient on the table with the anaesthetist is not a casualty.
CARE_IN_PROGRESS = terms(r"anaesthetists?", r"anesthesiologists?", r"under (?:an )?anaesthe\w*", r"sedated", r"under drapes",
                         r"being operated on", r"surgeons? (?:operating|at work)", r"theatre staff", r"being treated by",
                         r"paramedics? (?:treating|with|attending)", r"nurses? (?:attending|with|beside|checking)",
                         r"being examined", r"in recovery with")
STRONG_DOWN_OVERRIDES_REST = terms(  # these beat a bed or a couch: falling out of bed is still a fall
    r"fallen", r"fell", r"falls? (?:down|over|off|out)", r"falling", r"collaps(?:ed|es|ing)", r"unconscious",
    r"unresponsive", r"passed out", r"faint(?:ed|ing)", r"not breathing", r"seizure", r"convuls\w*",
    r"overdos\w*", r"knocked (?:out|unconscious|down)", r"lifeless", r"slipped", r"tripped",
    r"(?:knocked|thrown|pushed|shoved|flung) (?:\w+ )?(?:to|onto) the (?:ground|floor|pavement|road)",
    r"(?:not|isn'?t|hasn'?t|doesn'?t|won'?t) (?:been )?(?:getting|got|get|gotten) up",
    r"slip(?:s|ping)? and f[ae]ll", r"trip(?:s|ping)? and f[ae]ll",
    r"can'?t get up", r"cannot get up", r"unable to (?:stand|get up|move)",
)

# --- distress ----------------------------------------------------------------------------------
DISTRESS_SEVERE = terms(
    r"panic(?:s|ked|king|ky)?", r"scream(?:s|ed|ing)?", r"shriek(?:s|ed|ing)?", r"(?:cry|cries|crying|call(?:s|ing)?|"
    r"shout(?:s|ing)?|yell(?:s|ing)?|begg(?:ing)?|wav(?:es|ing)) for help", r"help me", r"sos", r"distress(?:ed)?",
    r"fist ?fight", r"fight(?:s|ing)?", r"brawl(?:s|ing)?",
    r"punch(?:es|ed|ing) (?:him|her|them|someone|somebody|(?:a|the|another) (?:man|woman|person|child|boy|girl|guard|"
    r"customer|passenger|student|worker|victim))", r"kick(?:s|ed|ing) (?:him|her|them|someone|somebody|(?:a|the) (?:man|woman|person|child|boy|girl|victim|guard))",
    r"assault(?:s|ed|ing)?", r"attack(?:s|ed|ing)?", r"beat(?:ing)? (?:up|him|her|someone)", r"strangl\w*",
    r"chok(?:e|es|ed|ing)", r"bleed(?:s|ing)", r"blood(?:y|ied)?", r"pool of blood", r"injur(?:ed|y|ies)", r"wounded",
    r"seizure", r"convuls\w*", r"clutch(?:es|ed|ing) (?:his|her|their) (?:chest|throat|heart)", r"heart attack",
    r"stamped(?:e|es|ed|ing)", r"crushed (?:by|under|against|beneath|between)", r"being crushed", r"trampl\w*", r"flee(?:s|ing)?", r"fled", r"run(?:s|ning)? (?:away|for (?:their|his|her) li(?:fe|ves))",
    r"evacuat(?:e|es|ed|ing)", r"rush(?:es|ed|ing)? (?:out|toward|towards|to) (?:the|an?) (?:exit|door|doors|stairs)",
    r"(?:crowd|people|everyone|everybody|dozens|shoppers|staff|workers|students|passengers) (?:\w+ ){0,3}(?:running|"
    r"rushing|pouring|streaming|fleeing|spilling|sprinting|racing|bolting) (?:out of|out from|from|away from) "
    r"(?:the |a |an )?(?:\w+ )?(?:building|station|shop|store|mall|office|school|hall|club|venue|theatre|theater|cinema|"
    r"stadium|restaurant|bar|block|tower|hotel|hospital|warehouse|factory)",
    r"terrified", r"frightened", r"horrified", r"hostage", r"trapped", r"drowning", r"stuck in (?:an?|the) (?:elevator|lift)",
    r"can'?t breathe", r"not breathing", r"gasping", r"electrocut\w*", r"overdos\w*", r"scuffle", r"altercation",
    r"mob", r"riot(?:s|ing)?", r"hysteric\w*", r"wrestl(?:e|es|ed|ing)", r"scuffl(?:e|es|ed|ing)", r"fought",
    r"pinned (?:under|beneath|below|against|between|by)", r"trapped (?:under|beneath|below)",
    r"scrap(?:ping|ped)(?! (?:metal|cars?|yard|heap))", r"punch-?ups?", r"fisticuffs", r"set upon", r"rough(?:ing|ed) up", r"kick(?:ing|ed) off",
    r"kick(?:s|ed|ing)(?! (?:a |the |his |her |at (?:a |the )?)?(?:\w+ )?(?:ball|football|can|doors?|off|start|back|up|"
    r"machines?|bins?|walls?|cars?|tyres?|tires?|barriers?|gates?|signs?|lockers?|kiosks?|vending))",
    r"trad(?:e|es|ed|ing) (?:punches|blows)", r"exchang(?:e|es|ed|ing) (?:punches|blows)",
    r"(?:swing|swings|swung|swinging|lash(?:es|ed|ing)? out|lung(?:es|ed|ing)|thrust(?:s|ing)?|jab(?:s|bed|bing)|"
    r"strik(?:es|ing)|struck|hit(?:s|ting)?|throw(?:s|ing)?|threw|hurl(?:s|ed|ing)?) (?:\w+ ){0,4}at (?:a |the |an |his |her |"
    r"another |other |one of the )?"
    r"(?:nurse|doctor|guard|staff|someone|somebody|person|man|woman|child|patient|officer|driver|passenger|cashier|"
    r"customer|worker|people|him|her|them|porter|receptionist|security|teacher|pupil|student)",
    # harm to oneself
    r"self[- ]harm\w*", r"harming (?:himself|herself|themselves)", r"cutting (?:himself|herself|themselves|his wrists?|her wrists?)",
    r"(?:against|to|across|at) (?:his|her|their) (?:wrists?|throat|neck)", r"ligatures?", r"noose",
    r"bang(?:s|ed|ing)? (?:his|her|their) head (?:against|on)", r"head[- ]?bang\w* (?:against|on)",
    r"(?:swallow|swallowed|swallowing) (?:a handful of |lots of |a lot of )?(?:pills|tablets)",
    r"(?:tied|wrapped|knotted) (?:\w+ ){0,2}(?:around|round) (?:his|her|their) neck",
    r"(?:punch|hit|push|shov|kick|slap|grab|attack|strik|choke|chok)\w* (?:each other|one another)",
    r"(?:throw|threw|hurl|swing|swung|lung|jab|fir|shoot|charg|stab|slash)\w* (?:\w+ ){0,2}at (?:each other|one another)",
    r"shov(?:e|es|ed|ing) (?:him|her|them|someone|somebody|people|(?:a|the|another|other) (?:\w+ )?(?:man|woman|person|child|"
    r"boy|girl|guard|customer|passenger|student|worker|victim|people|kids?))", r"slap(?:s|ped|ping)",
    r"(?:is|are|was|were|being|gets?|got|been) (?:\w+ )?shoved", r"shov(?:e|es|ed|ing) and", r"throw(?:s|ing|n)? punches",
    r"threw punches", r"egg(?:ed|ing) (?:them|him|her) on", r"crowd (?:\w+ ){0,2}(?:press|push|surg|crush|squeez|pil|crammed)\w*",
    r"(?:pressed|packed|crammed|squeezed|jammed) against", r"crowd (?:crush|surge)", r"surg(?:e|es|ed|ing) (?:forward|toward)",
    r"(?:child|toddler|kid|boy|girl|baby|infant) (?:\w+ ){0,3}(?:alone|unsupervised|unattended|by (?:himself|herself)) "
    r"(?:\w+ ){0,3}(?:near|on|by|at|beside|close to) (?:the |a )?(?:\w+ )?(?:tracks|rails|road|street|traffic|water|pool|"
    r"river|lake|edge|ledge|balcony|stairs|escalator|platform|cliff|highway|railway)",
)
DISTRESS_MEDICAL = terms(  # bodily emergencies: no context makes these harmless
    r"bleed(?:s|ing)?", r"bled", r"blood(?:y|ied)?", r"pool of blood", r"injur(?:ed|y|ies)", r"wounded", r"seizures?",
    r"pinned (?:under|beneath|below|between)", r"trapped (?:under|beneath|below)",
    r"convuls\w*", r"chok(?:e|es|ed|ing)", r"heart attack", r"not breathing", r"can'?t breathe", r"stamped(?:e|es|ed|ing)",
    r"trampl\w*", r"crushed (?:by|under|against|beneath|between)", r"being crushed", r"crush of people", r"drowning",
    r"electrocut\w*", r"overdos\w*", r"unconscious", r"hostage",
    r"(?:clutch|hold|grip|grab|clasp)(?:es|s|ed|ing|bed|bing|ped|ping)? (?:at )?(?:his|her|their) (?:chest|throat|heart)", r"stabbed", r"struggl\w* to breathe",
    r"(?:trouble|difficulty|hard time|unable to|struggling) (?:breathing|to breathe)", r"short(?:ness)? of breath",
    r"breathless", r"turning blue", r"gasping(?: for (?:air|breath))?", r"wheezing badly", r"can'?t catch (?:his|her|their) breath",
    r"(?:was|been|got|is|being|were) shot", r"shot (?:in|through) the", r"gunshot wounds?",
    r"(?:caught|trapped|stuck|dragged|pulled|drawn) (?:in|into|by) (?:the |a )?(?:\w+ )?(?:rollers?|machine(?:ry)?|conveyor|"
    r"press|auger|mixer|belt|gears?|shredder|chipper|lathe|drill|winch)",
    r"(?:banging|hammering|knocking|pounding) (?:\w+ )?on the inside of",
    r"(?:locked|shut|trapped|stuck) in(?:side)? (?:the |a )?(?:\w+ )?(?:freezer|cold store|cold room|chiller|walk-in|"
    r"shipping container|boot|trunk|tank|silo|vault)",
    r"(?:unable to|can'?t|cannot|could not|couldn'?t) (?:\w+ )?(?:or |and )?breathe",
    r"hands? (?:at|to|around|round|clutching|gripping) (?:his|her|their) (?:throat|neck)", r"choking sign",
    r"turning (?:blue|purple)", r"going blue",
)
DISTRESS_MILD = terms(
    r"cry(?:ing)?", r"cries", r"sobbing", r"tears", r"upset", r"lost (?:child|kid|boy|girl|toddler)",
    r"alone and crying", r"argu(?:e|es|ed|ing|ment)", r"quarrel\w*", r"shout(?:s|ed|ing)", r"yell(?:s|ed|ing)",
    r"punch(?:es|ed|ing)", r"angr(?:y|ily)", r"smash(?:es|ed|ing)(?! (?:\w+ )?(?:glass|glasses|bottles?|plates?|jars?|windows?|"
    r"mirrors?|mugs?|cups?|vases?|screens?))", r"vandal\w*", r"limp(?:s|ed|ing)", r"dizzy", r"stumbl(?:es|ed|ing)", r"staggering", r"vomit(?:s|ed|ing)", r"throwing up",
    r"cough(?:s|ed|ing)", r"wheez(?:es|ed|ing)", r"confused", r"disoriented",
    r"holding (?:his|her|their) (?:ankle|knee|leg|arm|head|wrist|stomach|back)", r"grimac(?:es|ed|ing)",
    r"in pain", r"hurt", r"sick", r"pale", r"faint", r"frail", r"weep(?:s|ing)?", r"wept", r"shaking", r"trembling",
    r"shivering", r"in shock", r"distraught", r"panic attack", r"hyperventilat\w*", r"alone and (?:scared|crying|lost)",
    r"looking for (?:his|her|their) (?:mother|mom|mum|father|dad|parents?)", r"wandering alone", r"unsupervised",
    r"(?:child|toddler|kid|boy|girl|baby|infant) (?:\w+ ){0,3}(?:alone|by (?:himself|herself))",
)
DISTRESS_SAFE = terms(
    r"cheer(?:s|ed|ing)?", r"celebrat(?:e|es|ed|ing|ion)", r"danc(?:e|es|ed|ing)", r"laugh(?:s|ed|ing)?",
    r"smil(?:e|es|ed|ing)", r"play(?:s|ed|ing)?", r"games?", r"tag", r"hide and seek",
    r"rehearsal", r"rehears(?:e|es|ing)", r"acting", r"actors?", r"play-?fight(?:ing)?", r"pillow fight", r"sparring",
    r"martial arts", r"karate", r"judo", r"boxing (?:gym|class|ring|match)", r"wrestling (?:match|practice|class)",
    r"race", r"marathon", r"jogg(?:ing|ers?)", r"workout", r"fire drill", r"evacuation drill", r"drill",
    r"exercise", r"training", r"happy", r"excited", r"fun", r"cartoon", r"movie", r"video game", r"tv",
    r"television", r"onions?", r"singing", r"karaoke", r"cheerleaders?", r"applau(?:d|ds|ding|se)",
    r"hugg(?:ing|ed)", r"embrac(?:e|es|ed|ing)", r"snowballs?", r"water balloons?", r"pillows?", r"confetti",
    r"(?:on|across) (?:a|the) (?:\w+ )?mats?", r"dojo", r"pe (?:lesson|class)",
    r"(?:water (?:pistol|gun|balloon)|nerf(?: gun)?|pillow|food|snowball|water|paint|foam|custard pie)s? (?:fights?|wars?|battles?)",
    r"(?:a|the|horror|scary|action|comedy|sad|war) (?:films?|movies?)", r"cinema", r"screening", r"theme park",
    r"gym class", r"spin class", r"instructor", r"(?:sing|cheer|shout|yell)\w* along", r"aerobics", r"zumba",
    r"cackl\w*", r"squeal\w*", r"whoop\w*", r"chas(?:e|es|ed|ing) each other", r"climbing frame", r"playground",
    r"playtime", r"play ?time", r"recess",
    r"comfort(?:s|ed|ing)?", r"consol(?:e|es|ed|ing)", r"arms? (?:round|around) (?:her|him|them)", r"reassur\w*",
    r"playful(?:ly)?", r"water fight", r"delight(?:ed)?", r"glee(?:ful(?:ly)?)?", r"giggl\w*", r"bouncy castle",
    r"trampoline", r"roller ?coaster", r"with joy", r"joyful(?:ly)?", r"amusement", r"fairground", r"funfair", r"foam party", r"rice at (?:the )?(?:couple|bride)", r"tears of joy", r"joy(?:ful)?", r"performance", r"performing",
)

# --- fire and smoke ----------------------------------------------------------------------------
# Things whose names contain "fire" or "smoke" but are not a fire.
FIRE_NAMES = re.compile(
    r"\b(?:fire|smoke)[- ]?(?:extinguishers?|exits?|alarms?|doors?|hydrants?|escapes?|trucks?|engines?|"
    r"stations?|drills?|hoses?|blankets?|safety|detectors?|sprinklers?|marshals?|wardens?|fighters?|"
    r"men|man|proof|resistant|retardant|assembly point|signs?|plans?|buckets?|axes?|places?|pits?|wood|works?|"
    r"stairs?|stairwells?|staircases?|escape stairs|route|routes|points?|panels?|curtains?|officers?|services?|"
    r""
    r"crackers?|flies|fly)\b|\bfirefighters?\b|\bfireman\b|\bfiremen\b|\bfireplaces?\b|\bfireworks?\b|"
    r"\bno[- ]smoking\b|\bsmoke-free\b|\bceasefire\b|\bcampfire\b|\bbonfire\b|\bfirewood\b|\bfire pit\b|"
    r"\bfiring (?:range|a gun|shots|at|into|his|her|the)\b|\bfired (?:from|up about)\b"
)
_INDOOR_HAZE = (r"haze (?:in|filling|fills|(?:drifting|hanging|creeping|spreading|rolling|seeping|lingering) (?:through|down|into|along|in|over|across)) (?:the |a )?(?:\w+ )?(?:corridor|corrider|hallway|room|"
                r"office|kitchen|building|stairwell|stairs|lobby|ward|classroom|basement|garage|warehouse|lab|cabin|carriage)")
FIRE = terms(
    r"fires?", r"flames?", r"flaming", r"blaze", r"blazing", r"burning", r"burns", r"burnt", r"ablaze",
    r"on fire", r"inferno", r"smoke", r"smoking", r"smoky", r"smouldering", r"smoldering", r"embers",
    r"sparks?", r"sparking", r"charred", r"char(?:s|ring)?", r"alight", r"glowing red", r"red[- ]hot",
    r"overheat(?:s|ed|ing)", r"melting", r"scorch(?:ed|ing)?", r"melted (?:wires?|plastic|cables?|outlet)",
    r"soot", r"smoky haze", _INDOOR_HAZE, r"combust(?:ion|ing|ed)", r"ignit(?:e|ed|ing|es)", r"aflame", r"explosions?",
    r"exploded", r"exploding", r"boil(?:s|ing|ed) (?:dry|over)",
    r"light(?:s|ing)? (?:up )?(?:a |his |her |their )?(?:cigarettes?|cigars?|match(?:es)?|lighters?|joints?|pipes?)",
    r"lit (?:a |his |her |their )?(?:cigarettes?|cigars?|match(?:es)?)", r"spark(?:s|ed|ing) up",
    r"(?:flick|strik|spark)(?:s|ed|ing|es)? (?:a |his |her |their |the )?(?:lighter|match)", r"lighters? to", r"tealights?",
    r"tea lights?",
    r"(?:pots?|pans?|saucepans?|frying pans?|chip pans?|woks?) (?:\w+ ){0,3}(?:boiling|bubbling|sizzling|frying|smoking|"
    r"on (?:a |the )?(?:\w+ )?(?:stove|hob|cooker|burner|gas ring))", r"left lit", r"lit (?:burners?|candles?|cigarettes?|stoves?|hobs?|gas rings?|matches)",
    r"(?:burners?|hobs?|gas rings?|candles?|stoves?) (?:\w+ ){0,2}(?:still |left )?(?:lit|alight)",
    r"orange glow", r"(?:red|orange|flickering) glow", r"glow(?:s|ing)? (?:orange|red)", r"crackl(?:e|es|ing) of (?:flames|fire)",
)
FIRE_OUT_OF_CONTROL = terms(
    r"(?:fire|flames?|smoke) (?:\w+ )?(?:coming|pouring|shooting|leaping|bursting|billowing) (?:out of|from)",
    r"(?:stove|oven|hob|toaster|microwave|fryer|pan|grill|heater|socket|bin|kettle|dryer|washing machine|computer|"
    r"printer|charger|car|van|bus|engine) (?:is |was )?(?:on fire|in flames|ablaze)",
    r"(?:fire|flames) in the (?:microwave|toaster|bin|dryer|tumble dryer|fryer|wastebasket|trash can|engine)",
    r"(?:alarm|alarms) (?:\w+ )?(?:and|with) (?:\w+ )?(?:haze|smoke)", _INDOOR_HAZE,
    r"on fire", r"caught fire", r"catch(?:es|ing)? fire", r"ablaze", r"engulf(?:ed|ing)", r"out of control",
    r"spread(?:s|ing)", r"grease fire", r"electrical fire", r"house fire", r"kitchen fire", r"inferno",
    r"blaze", r"blazing", r"flames (?:shooting|rising|coming|pouring|leaping|spreading|licking|reaching|climbing)",
    r"(?:thick|black|heavy|dense|billowing|pouring|acrid|grey|gray) smoke", r"smoke (?:billowing|pouring|filling|"
    r"coming|rising|seeping|pours|fills|from|out of)", r"filled with smoke", r"smoke-filled", r"burning (?:building|"
    r"car|vehicle|room|curtains?|trash|bin|couch|sofa|mattress|wires?|cables?|outlet|socket|oil|pan|debris)",
    r"(?:outlet|socket|plug|charger|battery|laptop|phone|appliance|toaster|microwave|wires?|cables?|extension cord|"
    r"power strip|panel|machine|engine|motor|e-?bike|scooter) (?:\w+ )?(?:smoking|sparking|burning|on fire|melting|in flames)",
    r"in flames", r"fire (?:in|on|at|inside|near|spreading|breaks|broke)", r"sparks (?:flying|coming) from",
    r"(?:smell|stench|odou?r|whiff) of (?:burning|smoke|something burning)", r"burning (?:smell|odou?r)",
    r"burning (?:plastic|rubber|insulation|electrics)", r"smells? (?:of )?(?:burning|smoke|smoky|scorched)",
    r"explosion", r"exploded", r"exploding",
    r"(?:start(?:s|ed|ing)?|beginning|begins|began) (?:to )?(?:smoulder|smolder|burn|smok|char|catch|scorch)\w*",
    r"(?:leaves|paper|papers|rug|carpet|curtains?|drapes|grass|brush|bin|trash|garbage|mattress|couch|sofa|clothes|"
    r"towels?|wood|boxes|cardboard|bedding|sheets|blanket|insulation|wiring|hair) (?:\w+ ){0,3}(?:is |are )?"
    r"(?:smoulder|smolder|burn|char|smok|scorch|ablaze|alight)\w*",
)
FIRE_CONTROLLED = terms(
    r"candles?", r"birthday cake", r"cake", r"fireplaces?", r"fire ?pits?", r"campfires?", r"bonfires?",
    r"barbecue", r"bbq", r"grill(?:s|ing|ed)?", r"stove", r"stovetop", r"burners?", r"gas hob", r"hob",
    r"bunsen(?: burners?)?", r"gas rings?", r"spirit lamps?", r"tealights?", r"tea lights?", r"votives?", r"oil burners?",
    r"wax melts?", r"incense sticks?", r"joss sticks?", r"toasters?", r"toast", r"burnt (?:toast|food|popcorn)",
    r"cooking smoke",
    r"cooking", r"pot", r"kettle", r"flamb(?:e|é|eed|éed|eing|ing)", r"chef", r"lantern", r"oil lamp",
    r"incense", r"cigarettes?", r"cigars?", r"pipe", r"vap(?:e|es|ing)", r"smoking (?:area|section|a|his|her)",
    r"smokes a", r"lighter", r"match(?:es)?", r"torch(?:es)?", r"tiki", r"menorah", r"diya", r"oven",
    r"welding", r"welder", r"soldering", r"blowtorch", r"forge", r"kiln", r"fog machine", r"smoke machine",
    r"dry ice", r"sauna", r"steam(?:ing)?", r"chimney", r"wood ?stove", r"heater", r"furnace", r"boiler",
    r"sparklers?", r"fireworks?", r"stage effects?", r"on (?:a|the) (?:screen|tv|television|poster)",
)
FIRE_UNATTENDED = terms(
    r"(?:under|beneath|against|touching|on top of) (?:a |the )?(?:pile of |stack of )?(?:papers?|clothes|towels?|blankets?|"
    r"boxes|curtains?|books|bedding|cardboard|newspapers?)",
    r"(?:embers|sparks|flames|burning \w+) (?:\w+ ){0,2}(?:blow|fly|flying|land|landing|drift|drifting|spread|reach|fall|falling)\w*",
    r"toward(?:s)? (?:a|the) (?:\w+ )?(?:shed|house|building|curtains?|trees?|tent|roof|car|fence|hedge|grass)",
    r"unattended", r"near (?:the |a )?(?:curtains?|drapes|paper|papers|books|fabric)", r"next to (?:the |a )?"
    r"(?:curtains?|drapes|paper|papers|books|fabric)", r"tipped over", r"knocked over", r"left burning",
    r"left on", r"no one (?:around|watching)", r"nobody (?:around|watching)", r"dripping wax",
    r"left lit", r"(?:still |left )(?:lit|alight|burning|going|smouldering|smoking|on)", r"(?:nobody|no one) about", r"oxygen", r"(?:nobody|no one|no-one) there",
    r"empty for the (?:night|weekend|day)", r"(?:room|office|building|house|flat|kitchen|terrace) (?:is |now )?empty",
    r"overnight", r"for the night", r"flammable", r"(?:near|next to|beside|by) (?:\w+ ){0,3}(?:gas cylinders?|petrol|gasoline|fuel|pumps?|"
    r"forecourt|chemicals|oxygen cylinders?|solvents?|paint thinners?)", r"empty (?:lab|room|bench|kitchen|office|classroom|ward)",
    r"(?:empty|unoccupied|deserted) (?:\w+ )?(?:bench|room|desk|table|lab)", r"nobody (?:at|in|near|by) ",
    r"in (?:a|the) (?:\w+ )?(?:bin|wastebasket|waste ?paper basket|trash ?can|skip|dumpster|litter bin)",
    r"(?:full of|among|amongst|onto|into) (?:\w+ )?(?:paper|papers|cardboard|rubbish|litter|leaves|curtains?|bedding|"
    r"sheets|blankets?|sawdust|rags)", r"smoulder\w*", r"smolder\w*",
)

# --- spills ------------------------------------------------------------------------------------
SPILL = terms(
    r"spill(?:s|ed|ing|age)?", r"spilt", r"puddles?", r"pool of (?:water|liquid|oil|coffee|juice|milk|soda|"
    r"fluid|chemicals?|fuel|gasoline|petrol|vomit|urine|sick)", r"vomit", r"urine", r"wet (?:floor|tiles|spot|patch|surface|stairs|steps)",
    r"slick", r"slippery", r"leak(?:s|ed|ing|y)?", r"drip(?:s|ped|ping)", r"water on the (?:floor|ground|tiles|stairs)",
    r"liquid on the (?:floor|ground|tiles|stairs)", r"oil on the (?:floor|ground)", r"splash(?:ed|es)?",
    r"flood(?:s|ed|ing)?", r"overflow(?:s|ed|ing)", r"soaked", r"sticky (?:floor|mess|residue)", r"smeared",
    r"icy", r"ice on the", r"black ice", r"grease on the",
    r"floors? (?:is |are )?(?:glistening|gleaming wet|shiny wet|slick|slippery|wet|awash|swimming)", r"glistening",
    r"rain (?:\w+ ){0,3}(?:in through|inside|through the (?:\w+ )?doors?|onto the floor)",
    r"(?:juice|milk|soda|coffee|water|oil|paint|sauce|soup|drink|liquid) (?:\w+ ){0,2}(?:all )?(?:over|across|on) the "
    r"(?:lino|linoleum|vinyl|floorboards|parquet|laminate|flagstones|concrete|decking|tiles|carpet|rug|mat)",
    r"(?:knocked|tipped)[- ]over (?:\w+ )?(?:cups?|glass(?:es)?|bottles?|drinks?|buckets?|cans?|mugs?|jugs?|vases?|paint)",
    r"(?:cups?|glass(?:es)?|bottles?|drinks?|buckets?|cans?|mugs?|jugs?|vases?|paint|cartons?|pots?|tins?|flasks?|"
    r"pitchers?|kettles?|shakes?|smoothies?|coffees?|teas?|juices?|sodas?|beers?|wines?|milk) (?:\w+ ){0,3}"
    r"(?:knocked|tipped|spilled|spilt) over",
    r"(?:oil|fuel|diesel|petrol|gasoline|coolant|hydraulic fluid|brake fluid) (?:patch|patches|stain|stains|slick|spill|"
    r"leak|puddle)", r"patch(?:es)? of (?:oil|fuel|diesel|coolant)",
    r"flood ?waters?", r"flash flood", r"(?:water|waters) (?:is |are )?rising", r"rising water",
    r"(?:smell|stench|odou?r|whiff|reek) of gas", r"gas (?:smell|odou?r)", r"smells? (?:of )?gas", r"gas leak(?:ing)?", r"leaking gas",
    r"mess on the floor", r"vomit on the", r"melted", r"gush(?:es|ed|ing)", r"burst (?:pipe|main|tank|bottle)",
    r"(?:floor|ground|tiles|stairs|steps|carpet|walkway|aisle) (?:is |are )?(?:covered|coated|smeared|slick|wet|sticky|"
    r"soaked|awash) (?:in|with)",
    r"(?:water|liquid|oil|juice|milk|soda|coffee|paint|fluid|sauce|soup|syrup|beer|wine) (?:\w+ ){0,2}(?:all )?(?:on|over|"
    r"across|onto|covering) the (?:\w+ )?(?:floor|ground|tiles|stairs|steps|carpet|walkway|aisle|pavement)",
    r"(?:water|liquid|oil|fluid|diesel|petrol|fuel|coolant|gasoline) (?:pouring|streaming|running|seeping|pooling|flowing|"
    r"coming|leaking|dripping|spreading)",
)
SPILL_SEVERE = terms(
    r"chemicals?", r"acid", r"solvents?", r"gasoline", r"petrol", r"diesel", r"fuel", r"kerosene",
    r"toxic", r"corrosive", r"hazardous", r"hazmat", r"mercury", r"ammonia", r"biohazard", r"radioactive",
    r"unknown (?:liquid|substance|powder)", r"white powder", r"fumes", r"gas leak", r"leaking gas",
    r"(?:smell|stench|odou?r|whiff|reek) of gas", r"gas (?:smell|odou?r)", r"smells? (?:of )?gas", r"unlabell?ed",
    r"unidentified", r"unknown", r"(?:green|yellow|blue|brown|black|oily|foaming|bubbling|fuming) (?:fluid|liquid|substance)",
    r"(?:near|next to|by|beside) (?:the |a |an )?(?:\w+ )?(?:charging (?:station|point|bay|area)|batter(?:y|ies)|"
    r"transformer|fuse ?box|distribution board|switchboard)",
    r"(?:near|next to|onto|into|over) (?:the |a |an )?(?:electrical|outlet|socket|wires?|cables?|power|panel|heater|"
    r"server|computers?)", r"live wires?", r"sewage",
)
SPILL_CONTAINED = terms(
    r"wet floor sign", r"caution sign", r"warning sign", r"(?:safety |traffic |orange |yellow )?cones?",
    r"mopp(?:ed|ing)", r"being (?:cleaned|wiped|mopped)", r"clean(?:s|ed|ing)? (?:it )?up", r"wip(?:e|es|ed|ing)",
    r"janitor", r"cleaner", r"custodian", r"on (?:a|the) (?:\w+ )?(?:table|desk|counter|countertop|tray|saucer|plate|workbench|shelf|"
    r"worktop|work surface|benchtop|sideboard|dresser|draining board|tablecloth|table cloth|napkin|placemat|tray)",
    r"drip trays?", r"spill kits?", r"bund(?:ed)?", r"catch trays?", r"absorbent (?:pads?|granules|mats?)", r"spill mats?",
    r"in (?:a|the) (?:sink|tub|bathtub|shower|tray|bucket|basin|drain)", r"small", r"tiny", r"few drops",
    r"drop of", r"dried", r"a little", r"towel", r"absorbent", r"roped off", r"cordoned off", r"taped off",
)

# --- obstruction -------------------------------------------------------------------------------
OBSTRUCTING = terms(
    r"block(?:ed|ing)", r"blocks (?:the|a|an|access|entry|off|our|your|his|her|their|traffic|exit|way)", r"obstruct(?:s|ed|ing|ion)?", r"barricad(?:e|es|ed|ing)", r"in the way",
    r"clutter(?:ed)?", r"piled (?:up )?(?:in front of|against|across)", r"stacked (?:up )?(?:in front of|against|across)",
    r"in front of (?:the |an? )?(?:emergency |fire )?(?:exit|door|doorway|stairs|stairwell|staircase|escape)",
    r"trip(?:ping)? hazards?", r"across the (?:\w+ ){0,3}(?:floor|threshold|walkway|hallway|corridor|aisle|path|pathway|doorway|"
    r"stairs|stairway|staircase|landing|steps|entrance|exit|passage|ramp|sidewalk|footpath|doors?|fire doors?|gates?)",
    r"chained (?:across|shut|closed)",
    r"(?:lying|left|placed|lies|laid|stretched|strewn|spread|parked|propped|dumped|piled|stacked|sprawled|scattered|"
    r"fallen|thrown|tipped) (?:across|over|"
    r"against|in front of|in the middle of|blocking) (?:the |a )?(?:\w+ )?(?:walkway|hallway|corridor|aisle|path|pathway|doorway|stairs|"
    r"footbridge|bridge|footpath|road|lane|track|pavement|sidewalk|cycle path|driveway|escalators?|travelators?|"
    r"towpath|promenade|boardwalk|pier|jetty|"
    r"bottom of the (?:stairs|escalator)|top of the (?:stairs|escalator)|"
    r"stairway|staircase|landing|steps|entrance|exit|emergency exit|fire exit|fire doors?|doors?|passage|ramp|"
    r"escape route|elevators?|lifts?|gates?|exits)",
    r"(?:cables?|cords?|wires?|hoses?) (?:\w+ )?(?:across|over|strewn|running across|on the floor)",
    r"chained (?:shut|closed)", r"padlocked", r"locked (?:emergency|fire) (?:exit|door)", r"wedged",
    r"jammed", r"left in the (?:middle|way)", r"in the middle of (?:the|a) (?:\w+ )?(?:hallway|corridor|aisle|walkway|"
    r"floor|path|stairs|stairway|staircase|landing|doorway|passage|entrance|exit|road|gangway|footpath)",
    r"fallen (?:tree|shelf|shelves|shelving|rack|ladder|furniture|cabinet|sign|ceiling tiles?|branch|boxes|pallet)",
    r"debris", r"rubble", r"caved in",
    r"narrow(?:ed|s|ing)", r"impassable", r"can(?:no|')t (?:get|pass) through",
    r"can(?:no|')t (?:get|squeeze|fit) (?:past|by|round|around|through)", r"no (?:way|room) (?:through|to pass|past)",
    r"(?:two|three|four) abreast",
    r"(?:wheelchairs?|prams?|buggy|buggies|pushchairs?|mobility scooters?)(?: users?)? (?:\w+ )?(?:stuck|can'?t get (?:past|through|by))",
    r"(?:ladders?|poles?|planks?|boards?|pipes?|cables?|hoses?|boxes|chairs?|tables?|trolleys?|pallets?) (?:\w+ ){0,2}"
    r"(?:lying|laying|lies|lay|left|sprawled) (?:on|across|in) the (?:\w+ ){0,3}(?:floor|hallway|corridor|walkway|stairs|"
    r"path|aisle)",
    r"(?:piled|stacked|heaped|left|dumped|strewn|parked) (?:up )?(?:in|along|on|across) (?:the|a) (?:\w+ )?(?:aisle|gangway|"
    r"walkway|corridor|hallway|stairs|stairway|staircase|doorway|passage|exit|landing|fire exit)",
    r"(?:hallway|corridor|aisle|walkway|stairwell|stairs|doorway|passage|landing|exit|gangway)s? (?:is |are )?(?:full of|"
    r"filled with|crammed with|packed with|cluttered with|blocked by|piled with|stacked with|heaped with)(?! people)", r"strewn", r"scattered",
    r"loose (?:cables?|cords?|boards?|tiles?)", r"hole in the floor", r"open (?:manhole|trapdoor|hatch|pit)",
    r"missing (?:floor tiles?|step|railing|handrail)", r"broken (?:step|stairs|railing|handrail|floor)",
)
ESCAPE_ROUTE = terms(
    r"exits?", r"emergency exits?", r"fire exits?", r"fire doors?", r"escape routes?", r"evacuation routes?",
    r"stair(?:s|well|wells|case|cases|way)?", r"doorways?", r"doors?", r"corridors?", r"hallways?", r"aisles?",
    r"walkways?", r"passage(?:way)?s?", r"entrances?", r"gates?", r"ramps?", r"elevator", r"lift",
    r"exit signs?", r"path(?:way)?s?",
)
STRUCTURAL = terms(
    r"ceiling (?:has )?(?:collaps\w*|caved in|fell|fallen|falling)", r"collaps(?:ed|ing) (?:ceiling|wall|roof|"
    r"floor|scaffold(?:ing)?|structure|building|stairs|staircase|balcony)", r"(?:wall|roof|scaffold(?:ing)?|balcony|"
    r"structure|building|floor|stairs|staircase) (?:has )?(?:collaps\w*|caved in|gave way|crumbl\w*)", r"caved in",
    r"gaping hole", r"structural (?:damage|failure)", r"crack(?:s|ed)? in the (?:wall|ceiling|floor)", r"sinkhole",
    r"dangling (?:wires?|cables?|beam)", r"sagg(?:ing|ed|s) (?:\w+ )?(?:ceiling|beams?|roof|floor|joists?|shelf|shelves)",
    r"(?:ceiling|beams?|roof|wall|pillar|column|joists?|supports?|balcony|stairs?) (?:\w+ ){0,2}(?:is |are )?(?:sagging|"
    r"cracking|buckling|bowing|crumbling|collapsing|giving way|about to fall)",
    r"cracked (?:\w+ )?(?:ceiling|beams?|wall|pillar|column|support|joists?|foundation)", r"(?:wires?|cables?) (?:\w+ ){0,2}(?:hanging|dangling) (?:from|down|over|low)", r"hanging (?:wires?|beam|ceiling)", r"live wires?", r"exposed wir(?:es|ing)",
    r"falling (?:debris|objects|tiles|bricks)", r"about to (?:topple|fall|collapse|tip over|give way|come down)",
    r"(?:leaning|teetering|wobbling|swaying|tilting) (?:\w+ ){0,3}(?:about to|precariously|dangerously)", r"precarious(?:ly)?",
    r"unstable (?:stack|pile|shel(?:f|ves|ving)|load|scaffold(?:ing)?|wall|structure|tower)", r"open (?:manhole|pit|shaft|elevator shaft)",
    # failure verbs after a structural or load-bearing noun ("the ceiling has come down", "racking has buckled")
    r"(?:ceilings?|roofs?|walls?|floors?|beams?|girders?|joists?|pillars?|columns?|rack(?:s|ing)?|racking units?|"
    r"shel(?:f|ves|ving)(?: units?)?|scaffold(?:ing)?|handrails?|railings?|balustrades?|banisters?|stairs|staircases?|"
    r"balcon(?:y|ies)|plaster(?:board)?|ceiling (?:panels?|tiles?)|supports?|struts?) (?:\w+ ){0,2}(?:has |have |had |is |are )?"
    r"(?:buckl\w*|come down|came down|coming down|caved? in|given way|gave way|giving way|come away|came away|coming away|"
    r"pulled away|fell in|fallen in|split|snapped|crack(?:ed|ing)|bent|bowed|subsid\w*)",
    r"(?:leaning|tilting|listing) (?:\w+ ){0,2}(?:into|over|across) the (?:aisle|walkway|corridor|path|gangway|passage)",
    r"plaster (?:everywhere|all over|falling|coming down)", r"fallen plaster",
)
TRIVIAL_OBJECT = terms(r"umbrella", r"cup", r"pen", r"book", r"paper", r"napkin", r"leaf", r"leaves")

# --- unattended items --------------------------------------------------------------------------
ITEM = terms(
    r"bags?", r"backpacks?", r"rucksacks?", r"suitcases?", r"luggage", r"baggage", r"packages?", r"parcels?",
    r"pushchairs?", r"prams?", r"buggy", r"buggies", r"strollers?",
    r"boxe?s?(?! ?cutters?)", r"briefcases?", r"duffel(?: bag)?s?", r"duffle(?: bag)?s?", r"purses?", r"handbags?",
    r"cases?", r"trolley (?:bag|case)s?", r"cartons?", r"sacks?", r"containers?", r"holdalls?", r"totes?", r"tote bags?",
    r"shopping bags?", r"carrier bags?", r"laptop bags?", r"satchels?", r"bundles?", r"cooler",
)
UNATTENDED = terms(
    r"unattended", r"left alone", r"left behind", r"abandon(?:ed)?", r"ownerless", r"no owner", r"without (?:an? |its |any )?owner",
    r"(?:nobody|no one|no-one) (?:\w+ ){0,2}(?:around|nearby|near it|in sight|with it|claim\w*|watching|came back|come back|"
    r"returned|collected|owns)", r"unclaimed", r"forgotten",
    r"left (?:\w+ )?(?:on|under|in|by|at|near|beside|next to|against|outside|inside|behind|unattended|there)",
    r"left (?:a|an|the|his|her|their|some|this|that) (?:\w+ ){0,2}(?:bags?|backpacks?|rucksacks?|suitcases?|luggage|"
    r"packages?|parcels?|boxe?s?|briefcases?|duffel|duffle|purses?|handbags?|cases?|cartons?|sacks?|containers?)",
    r"walk(?:s|ed|ing)? (?:off|away)", r"sitting alone", r"lying alone", r"by itself", r"on its own", r"all alone", r"unaccompanied", r"stray",
    r"lone (?:bag|backpack|suitcase|package|parcel|box|briefcase)", r"mysterious", r"suspicious",
    r"(?:nobody|no one|no-one|noone) (?:\w+ ){0,3}(?:it|them|around|about|nearby|close by)\b", r"nowhere to be seen",
    r"(?:owner|owners) (?:\w+ ){0,2}(?:not|nowhere|gone|absent|missing)", r"no sign of (?:an? |the |its )?owner",
    r"for hours", r"all day", r"since (?:this morning|last night|yesterday)",
)
OWNERLESS_STRONG = terms(r"(?:nobody|no one|no-one) (?:\w+ )?claim\w*", r"nowhere to be seen", r"no sign of (?:an? |the |its )?owner", r"abandon(?:ed)?", r"unclaimed",
                         r"for hours", r"all day", r"since (?:this morning|last night|yesterday)",
                         r"(?:owner|owners) (?:\w+ ){0,2}(?:not|nowhere|gone|absent|missing)", r"suspicious")
ITEM_SUSPICIOUS = terms(
    r"suspicious", r"wires?", r"ticking", r"beeping", r"leak(?:s|ing)", r"smoking", r"strange (?:smell|odou?r|noise|sound)",
    r"taped (?:up|shut)", r"duct tape", r"powder", r"hidden", r"concealed", r"tucked (?:behind|under)",
    r"protruding", r"timer", r"battery pack", r"oily stains?",
)
ITEM_BENIGN = terms(r"lost and found", r"lost property", r"reception desk", r"cloakroom", r"coat check", r"locker",
                    r"luggage rack", r"baggage claim", r"carousel", r"conveyor", r"owner (?:nearby|returns|standing)")
PUBLIC_HUB = terms(
    r"airports?", r"terminals?", r"stations?", r"platforms?", r"subway", r"metro", r"underground", r"train",
    r"bus", r"stadiums?", r"arenas?", r"concert", r"malls?", r"shopping cent(?:er|re)", r"departure", r"arrivals?",
    r"check-?in", r"security (?:line|checkpoint)", r"concourse", r"ticket hall", r"plaza", r"square", r"embassy",
    r"government", r"crowd(?:ed)?", r"festival", r"market",
)

# Places anyone passes through and nobody owns (a lobby, a toilet, a platform): read from the location
# type (context.Place.shared) and from the caption (a bag alone in the frame, rules.unattended_item).
SHARED_PLACE_WORDS = (
    r"lobby", r"foyer", r"corridor", r"hallway", r"bathroom", r"toilets?", r"restroom", r"waiting (?:room|area)",
    r"concourse", r"platform", r"gate", r"entrance", r"car park", r"parking", r"stairwell", r"reception",
)
# Debris inside a container ("a skip full of rubble") is waste, not a blocked route or a failing wall.
CONTAINED_DEBRIS = re.compile(r"\b(?:dumpsters?|bins?|skips?|containers?|trailers?|trucks?|wheelbarrows?|bags?|sacks?)"
                              r" (?:full of|filled with|loaded with|of)\b")

# --- trash -------------------------------------------------------------------------------------
TRASH = terms(
    r"trash", r"garbage", r"rubbish", r"litter(?:ed|ing)?", r"waste", r"junk", r"refuse", r"bins?",
    r"dumpsters?", r"wastebaskets?", r"waste ?paper baskets?", r"trash ?cans?", r"garbage ?cans?",
    r"garbage bags?", r"trash bags?", r"bin bags?", r"bin liners?", r"recycl(?:ing|ables|e|ed)", r"empty (?:bottles|cans|boxes|cups|wrappers)",
    r"wrappers?", r"crumpled (?:paper|papers|cans|cups)", r"cigarette butts?", r"food (?:waste|scraps|leftovers)",
    r"leftovers", r"scraps", r"soda cans?", r"beer cans?", r"plastic bottles?", r"takeaway (?:boxes|containers|cups)",
    r"take-out (?:boxes|containers|cups)", r"paper cups?", r"compost", r"dirty dishes", r"mess", r"messy",
    r"crisp packets?", r"chip packets?", r"fly-?tipp\w*", r"black bin bags?", r"(?:builder'?s |rubbish |waste )?skips?(?= full| of| bin|$)", r"offcuts",
)

HAZARD_ORDER = (  # ties break in this order: the more dangerous category names the hazard
    "weapon", "fire_smoke", "sharp_object", "person_down", "distress", "unattended_item", "spill",
    "obstruction", "trash", "none",
)

# Tools and toys named "... gun" that fire no bullets.
TOOL_GUN = re.compile(
    r"\b(?:glue|nail|staple|heat|spray|paint|caulk(?:ing)?|grease|rivet|massage|radar|speed|label|price|"
    r"soldering|foam|bubble|water|squirt|dart|nerf|toy|cap|tattoo|barcode|scan(?:ner|ning)?|temperature|"
    r"thermometer|air|blow|glitter|confetti|hot glue|grout|sealant|silicone|bolt|captive[- ]bolt|staple|tranquill?iser|"
    r"tranquilizer|dart)[- ](?:guns?|pistols?)\b"
)
LIQUID = terms(
    r"water", r"liquid", r"fluid", r"coffee", r"tea", r"juice", r"milk", r"soda", r"cola", r"oil", r"wine", r"beer",
    r"drinks?", r"paint", r"chemicals?", r"acid", r"bleach", r"fuel", r"gasoline", r"petrol", r"diesel", r"syrup",
    r"sauce", r"soup", r"yogurt", r"smoothie", r"puddles?", r"wet", r"slippery", r"slick", r"leak(?:s|ed|ing|y)?",
    r"drip(?:s|ped|ping)", r"flood(?:s|ed|ing)?", r"ice", r"icy", r"grease", r"soap", r"detergent", r"shampoo",
    r"vomit", r"urine", r"blood", r"honey", r"spilt", r"sludge", r"mud", r"slime", r"cleaning (?:fluid|solution)",
)
# Objects that fall or collapse: "a fallen shelf" is an obstruction, not a person down.
FALLEN_OBJECT = re.compile(
    r"\b(?:fallen|fell|collapsed|toppled|knocked[- ]over|tipped[- ]over|falling)\s+(?:\w+\s+)?"
    r"(?:shel(?:f|ves|ving)|trees?|branch(?:es)?|signs?|ladders?|box(?:es)?|chairs?|tables?|tiles?|debris|bottles?|"
    r"glass(?:es)?|leaves|books?|items|racks?|cabinets?|poles?|walls?|ceilings?|scaffold(?:ing)?|tents?|stacks?|"
    r"piles?|pallets?|crates?|bins?|furniture|lamps?|displays?|bikes?|bicycles?|scooters?|statues?|umbrellas?|"
    r"plants?|pots?|cones?|barriers?|fences?|panels?|roofs?|structures?|buildings?|beams?|objects?|things|stuff|"
    r"papers?|cups?|vases?|frames?|pictures?|mirrors?|monitors?|tvs?|computers?|printers?|trash ?cans?|carts?)\b"
    r"|\b(?:shel(?:f|ves|ving)|tree|branch|sign|ladder|box(?:es)?|chair|table|rack|cabinet|pole|wall|ceiling|"
    r"scaffold(?:ing)?|tent|stack|pile|pallet|crates?|bin|furniture|lamp|display|bike|bicycle|statue|roof|"
    r"structure|building|beam|books?|tiles?|boxes)\s+(?:that\s+)?(?:has\s+|had\s+|have\s+)?"
    r"(?:fallen|fell|collapsed|toppled|tipped over|knocked over|caved in|gave way|come down|came down|blown down|blew down|"
    r"brought down)\b"
)
# A person at risk of falling from a height (checked near a person word, so wires "dangling" do not count).
FALL_RISK = terms(
    r"dangl(?:e|es|ed|ing) (?:from|off|over)", r"hang(?:s|ing)? (?:from|off|over|onto|on to) (?:a |the )?(?:\w+ )?(?:railing|"
    r"ledge|balcony|edge|window|windowsill|bridge|roof|cliff|gutter|scaffold(?:ing)?)",
    r"(?:on|over|off|at) the (?:very )?(?:edge|ledge) of (?:a |the )?(?:\w+ )?(?:roof|balcony|bridge|building|platform|cliff|window)",
    r"about to (?:fall|jump)", r"threaten(?:s|ed|ing)? to jump", r"(?:going|wants|trying|try|tries) to jump",
    r"jump(?:s|ing)? (?:off|from) (?:a |the )?(?:\w+ )?(?:roof|bridge|ledge|balcony|building|window|deck|tower)",
    r"suicid\w*", r"climb(?:s|ed|ing)? (?:over|onto|on) (?:a |the )?(?:\w+ )?(?:railing|balcony|fence|ledge|"
    r"barrier|parapet|window ?sill)", r"lean(?:s|ing)? (?:out|over) (?:of )?(?:a |the )?(?:\w+ )?(?:window|railing|balcony|edge)",
    r"standing on (?:a |the )?(?:\w+ )?(?:ledge|railing|parapet|roof edge|window ?sill)",
)
# Stillness: alarming on a floor, ordinary in a bed.
STILLNESS = terms(r"motionless", r"not moving", r"unmoving", r"lifeless", r"limp", r"not responding", r"unresponsive",
                  r"not reacting", r"out cold", r"won'?t wake(?: up)?", r"eyes (?:closed|shut) and (?:still|not moving)")
# Routine medicine and idioms with "blood" in them: not an injury.
ROUTINE_BLOOD = re.compile(
    r"\b(?:draw(?:s|ing|n)?|taking|takes?|took|giv(?:e|es|ing)|donat\w*|test(?:s|ing)?) (?:a |some )?blood\b"
    r"|\bblood (?:tests?|samples?|pressure|donations?|drive|bank|bags?|oranges?|moon|type|sugar|work|draw)\b"
    r"|\bblood(?:ied|y|-stained|stained)? (?:dressings?|bandages?|gauze|swabs?|gloves|tissues?|sheets|linen|waste|wipes)\b"
)
# Small injuries: a plaster and a check, Medium at most.
MINOR_INJURY = re.compile(
    r"\b(?:bleeding|grazed|scraped|scuffed|cut|skinned|bloody) (?:(?:his|her|their|a) )?(?:knee|knees|finger|fingers|"
    r"hand|nose|lip|elbow|elbows|shin|toe|thumb|palm|chin)\b|\bnose ?bleed\b|\bpaper cut\b"
)
# Mobility aids that have tipped: their user is down.
MOBILITY_FALL = terms(
    r"(?:overturned|tipped(?:[- ]over)?|toppled|capsized|upturned) (?:\w+ )?(?:wheelchair|walker|walking frame|mobility scooter|"
    r"stroller|pram|crutches)", r"(?:wheelchair|walker|mobility scooter|stroller|pram) (?:has )?(?:overturned|tipped over|toppled)",
    r"(?:thrown|fell|fallen|tipped|slid|slipped) (?:out of|from|off) (?:a |the |his |her |their )?(?:wheelchair|bed|chair|"
    r"stroller|pram|bike|bicycle|stretcher|gurney)",
)
# Working animals whose names contain people words ("guard dog" is not a guard).
ANIMAL_NAMES = re.compile(r"\b(?:guard|police|sniffer|service|guide|therapy|security|rescue) (?=(?:dog|horse|cat)s?\b)")
