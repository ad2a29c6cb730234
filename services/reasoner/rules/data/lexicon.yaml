# The hazard lexicon: what words in a caption mean, written from hazard semantics, never from test rows.
#
# Each entry is one word family, read by the rules (services/reasoner/rules/). Kinds:
#   terms: regular-expression alternatives, matched as whole words (lower-cased caption)
#   regex: one regular expression, as it is
#   verbs / nouns / words: plain words; every inflection of the verbs (first word of a phrase),
#     singular and plural of the nouns, the words as written; finite: true keeps a one-word verb's
#     past and -ing forms only ("a sink" is not "sinking")
#   {{name}} inside an entry stands for another family (alone in a terms list: its alternatives).
# Validated on load (services/reasoner/rules/vocabulary.py): an unknown key or family is an error,
# and every family here must be read by the code.


# --- people ----------------------------------------------------------------------------------------------
person:
  terms: ['farmers?', 'farm ?hands?', 'shepherds?', 'gardeners?', 'groundskeepers?', 'person', 'people', 'persons', 'man', 'men', 'woman', 'women', 'guy', 'lady', 'boy', 'girl', 'child',
          'children', 'kid', 'kids', 'toddler', 'baby', 'infant', 'teen(?:ager)?s?', 'adult', 'elderly', 'senior',
          'pensioner', 'old (?:man|woman|lady|person)', 'patient', 'resident', 'worker', 'employee',
          'staff(?: member)?', 'student', 'pupil', 'customer', 'shopper', 'visitor', 'guest', 'passenger',
          'traveller', 'traveler', 'pedestrian', 'someone', 'somebody', 'individual', 'figure', 'body', 'he', 'she',
          'cyclist', 'jogger', 'runner', 'nurse', 'doctor', 'janitor', 'cleaner', 'cook', 'chef', 'officer', 'guard',
          'commuter', 'driver', 'colleague', 'coworker', 'co-worker', 'intruder', 'stranger', 'attacker', 'suspect',
          'patrons?', 'diners?', 'clients?', 'tenants?', 'neighbou?rs?', 'residents', 'inmates?', 'protesters?',
          'spectators?', 'teachers?', 'users?', 'riders?', 'occupants?', 'skiers?', 'snowboarders?', 'skaters?',
          'skateboarders?', 'swimmers?', 'climbers?', 'bikers?', 'motorcyclists?', 'surfers?', 'athletes?',
          '(?:football|soccer|basketball|tennis|rugby|hockey|baseball|volleyball) players?', 'goalkeeper', 'referee',
          'workers', 'employees', 'cashiers?', 'clerks?', 'tellers?', 'bartenders?', 'waiters?', 'waitress(?:es)?',
          'victims?', 'hikers?', 'tourists?', 'mothers?', 'fathers?', 'parents?', 'husband', 'wife', 'grandmother',
          'grandfather', 'grandma', 'grandpa', 'security guards?', 'guards', 'nurses', 'doctors', 'staff',
          'gentlem[ae]n', 'gents?', 'chaps?', 'fellows?', 'fell?as?', 'blokes?', 'lads?', 'lass(?:es)?', 'youths?',
          'youngsters?', 'dudes?', 'folks?', 'elders?', 'toddlers', 'babies', 'girls', 'boys', 'pupils', 'males?',
          'females?', 'footballers?', 'cricketers?', 'lassies?', 'porters?', 'hcas?', 'orderl(?:y|ies)',
          'caretakers?', 'technicians?', 'engineers?', 'contractors?', 'labourers?', 'laborers?', 'builders?',
          'couriers?', 'postm[ae]n', 'receptionists?', 'managers?', 'attendants?', 'stewards?', 'stewardess(?:es)?',
          'pilots?', 'cadets?', 'soldiers?', 'prisoners?', 'detainees?', 'volunteers?', 'carers?', 'midwi(?:fe|ves)',
          'paramedics?', 'surgeons?', 'anaesthetists?', 'pharmacists?', 'physios?', '(?:physio|occupational )?therapists?', 'chaplains?', 'priests?',
          'librarians?', 'lecturers?', 'professors?', 'schoolboys?', 'schoolgirls?', 'newborns?', 'rough sleepers?',
          'revellers?', 'fans', 'supporters?', 'punters?', 'security officers?', 'mechanics?', 'plumbers?',
          'electricians?', 'operatives?', 'agents?', 'pair of (?:legs|feet)', 'welders?', 'fitters?', 'machinists?',
          'operators?', 'loaders?', 'packers?', 'pickers?', 'roofers?', 'painters?', 'decorators?', 'scaffolders?',
          'bricklayers?', 'joiners?', 'carpenters?', 'miners?', 'riggers?', 'drivers', 'chemists?', 'scientists?',
          'researchers?', 'lab techs?', 'farm ?workers?', 'warehousem[ae]n', 'storem[ae]n', 'dockers?', 'deckhands?',
          '(?:legs|feet|a leg|an arm|a hand) (?:sticking|poking|protruding|jutting) out',
          '(?:someone|somebody)''s (?:legs|feet|arm|hand|body)']
others_nearby:
  terms: ['people', 'crowd(?:ed|s)?', 'others', 'other (?:people|persons|students|customers|passengers)',
          'bystanders?', 'onlookers?', 'passers-?by', 'near (?:people|a group|someone|a person|children|students)',
          'group of', 'students', 'customers', 'passengers', 'visitors', 'shoppers', 'commuters', 'children', 'kids',
          'audience', 'queue', 'line of people', 'coworkers', 'colleagues']
vulnerable:
  terms: ['child(?:ren)?', 'kids?', 'toddlers?', 'bab(?:y|ies)', 'infants?', 'elderly', 'seniors?',
          'old (?:man|woman|lady|person|people)', 'pensioners?', 'wheelchairs?', 'walker', 'crutches', 'patients?',
          'pregnant', 'students', 'pupils', 'schoolchildren', 'disabled', 'blind']
crowd:
  terms: ['crowd(?:ed|s)?', 'packed', 'busy', 'throng', 'many people', 'dozens', 'hundreds', 'rush hour']

# --- weapons ---------------------------------------------------------------------------------------------
firearm:
  terms: ['(?:pointing|aiming|levell?ing) (?:a|an|the) (?:\w+ ){0,3}(?:object|barrel|thing|device|muzzle) at (?:people|a |the |him|her|them|someone|staff|customers|passengers)', '(?:ski mask|balaclava)s? (?:\w+ ){0,4}(?:pointing|aiming)', 'guns?', 'handguns?', 'pistols?', 'revolvers?', 'rifles?', 'shotguns?', 'firearms?', 'assault weapons?',
          'machine ?guns?', 'submachine guns?', 'ak-?47s?', 'ar-?15s?', 'uzis?', 'weapons?', 'armed', 'gunman',
          'gunmen', 'shooter', 'sniper']
other_weapon:
  terms: ['swords?', 'machetes?', 'crossbows?', 'bows? and arrows?', 'grenades?', 'explosives?', 'bombs?', 'dynamite',
          'detonators?', 'ieds?', 'pipe bombs?', 'brass knuckles', 'nunchucks?', 'tasers?', 'stun guns?',
          'pepper spray', 'molotov']
improvised_weapon:
  note: 'Everyday objects that are weapons only in an aggressor''s hand.'
  terms: ['(?:baseball )?bats?', 'crowbars?', 'hammers?', 'axes?', 'hatchets?', 'metal pipes?', 'lead pipes?',
          'pipes?', 'sticks?', 'clubs?', 'bricks?', 'rocks?', 'broken bottles?', 'bottles?', 'chains?',
          'wrench(?:es)?', 'screwdrivers?', 'chairs?', 'spears?', '(?:metal|iron|steel) (?:bars?|rods?|poles?)']
shooting:
  terms: ['shooting (?:at|people|someone|a gun|a pistol|a rifle|into|spree)', 'active shooter', 'mass shooting',
          'shots? fired', 'firing (?:a gun|a pistol|a rifle|at|into|shots)', 'gunfire', 'gunshots?']

# --- sharp objects ---------------------------------------------------------------------------------------
sharp:
  terms: ['sharp objects?', 'pitchforks?', 'hay ?forks?', 'garden forks?', 'axes?', 'hatchets?', 'machetes?', 'sickles?', 'scythes?', 'chainsaws?', 'jagged (?:glass|bottles?|edges?|shards?|necks? of (?:a |the )?bottles?)', '(?:exposed |protruding )?rebar', 'nails? (?:sticking|pointing|poking) (?:up|out)', 'knife', 'knives', 'blades?', 'daggers?', 'box ?cutters?', 'utility knife', 'razors?', 'razor blades?',
          'scalpels?', 'scissors', 'shears', 'cleavers?', 'broken glass', 'glass shards?', 'shards?(?: of glass)?',
          'shattered glass', 'needles?', 'syringes?', 'ice picks?', 'switchblades?', 'pocket ?knife', 'stiletto',
          'glass fragments?', 'exposed nails?',
          '(?:broken|smashed|shattered) (?:\w+ )?(?:windows?|mirrors?|glass(?:es)?|bottles?|plates?|vases?|jars?|dishes|windshield|windscreen|panes?)',
          'glass (?:on|all over|across|covering|scattered|strewn) (?:on )?the (?:floor|ground|carpet|sidewalk|road|pavement|stairs)']
loose_sharp:
  note: 'sharp debris: a slip-and-cut risk, not a threat'
  terms: ['sharp objects?', '(?:exposed |protruding )?rebar', 'nails? (?:sticking|pointing|poking) (?:up|out)', 'broken glass', 'glass shards?', 'shards?(?: of glass)?', 'shattered glass', 'glass fragments?', 'needles?',
          'syringes?', 'exposed nails?', 'razor blades?',
          '(?:broken|smashed|shattered) (?:\w+ )?(?:windows?|mirrors?|glass(?:es)?|bottles?|plates?|vases?|jars?|dishes|windshield|windscreen|panes?)',
          'glass (?:on|all over|across|covering|scattered|strewn) (?:on )?the (?:floor|ground|carpet|sidewalk|road|pavement|stairs)']
knife_names:
  note: 'Object names that contain context words ("kitchen knife" is not a kitchen).'
  regex: '\b(?:kitchen|meat|bread|butcher(?:''s)?|steak|chef(?:''s)?|paring|carving|hunting|fishing|combat|pocket|utility|cooking|table)\s+(?=knife|knives|cleaver)'
aggression:
  terms: ['(?:against|at|to) (?:a |the |his |her |their |another |the other |someone''s |somebody''s )?(?:\w+ )?(?:\w+''s )?(?:throat|neck)', '(?:above|over) (?:his|her|their) heads?(?! (?:to|while|and) (?:hang|fix|reach|put|stretch|cheer|celebrat))', '(?:pointing|aiming|levell?ing|brandishing) (?:a|an|the) (?:\w+ ){0,3}(?:object|barrel|thing|device|item|tube|muzzle) (?:at|toward|towards)', 'toward(?:s)? (?:another|the other) (?:man|woman|person|boy|girl)', '(?:facing|confronting|squaring up to|squared up to|advancing on|standing over) (?:another|the other|a|the) (?:\w+ )?(?:man|woman|person|boy|girl|guy|bloke|customer|guard|driver|passenger|bouncer)', 'squar(?:e|es|ed|ing) up', 'confront(?:s|ed|ing)', '(?:over|above) (?:a|the) (?:nurse|child|man|woman|person|guard|doctor|customer|passenger)', 'brandish(?:es|ed|ing)?', 'wav(?:ed|ing)', 'waves(?! (?:\w+ )?(?:crash\w*|break\w*|lap\w*|roll\w*|wash\w*|pound\w*|surg\w*|batter\w*|swe[ep]\w*|over|against|around|round|of))(?<!the waves)', 'wave', 'point(?:s|ed|ing)', 'aim(?:s|ed|ing)',
          'stab(?:s|bed|bing)?', 'slash(?:es|ed|ing)?', 'swing(?:s|ing)?', 'swung', 'threaten(?:s|ed|ing)?',
          'threat(?:s)?', 'menac(?:es|ed|ing)', 'attack(?:s|ed|ing)?', 'assault(?:s|ed|ing)?', 'lung(?:es|ed|ing)',
          'charg(?:es|ed|ing) at', 'chas(?:es|ed|ing)',
          'hold(?:s|ing)? (?:\w+ )?(?:up|to (?:his|her|their|a|the) (?:throat|neck|head))',
          'at (?:someone|somebody|people|a person|a man|a woman|others|the crowd|the air|a child|staff|passengers|customers|students|classmates|the cashier|the clerk|the teller|the guard|the driver|the bartender|the waiter|his (?:wife|partner|girlfriend|friend)|her (?:husband|partner|boyfriend|friend))',
          'at (?:him|her|them)(?=\s*(?:$|[,.;!]|and\b|while\b|with\b))',
          'toward(?:s)? (?:someone|somebody|people|a person|a man|a woman|others|the crowd)', 'hostage',
          'robb(?:ery|ing|ed)', 'mugg(?:ing|ed)', 'fight(?:s|ing)?', 'angr(?:y|ily)', 'furious', 'shout(?:s|ed|ing)',
          'yell(?:s|ed|ing)', 'raised', 'raising', 'hit(?:s|ting)?', 'beat(?:s|ing)?', 'strik(?:es|ing)', 'struck',
          'smash(?:es|ed|ing)', 'intimidat(?:es|ed|ing)', 'masked',
          'shoot(?:s|ing)? (?:at|people|someone|him|her|them)', 'fir(?:es|ed|ing) at', 'rampage',
          'jab(?:s|bed|bing)?', 'thrust(?:s|ing)?', 'swip(?:e|es|ed|ing) at',
          '(?:throw|throws|threw|thrown|throwing|hurl(?:s|ed|ing)?|toss(?:es|ed|ing)?) (?:\w+ ){0,3}at',
          '(?:\w+ ){0,2}at each other', 'swish(?:es|ed|ing)?', 'pris(?:e|es|ed|ing) (?:open|off)',
          'pry(?:ing)? (?:open|off)', 'jemm(?:y|ying|ied)',
          'forc(?:e|es|ed|ing) (?:open|the door|the lock|entry|(?:his|their|her) way in)',
          'break(?:s|ing)? in(?:to)?\b', 'broke in(?:to)?\b',
          '(?:duck|back|edg|shrink|stepp|jump|leap)(?:s|ed|ing)? (?:away|off|back|out of (?:his|her|their|the) way)',
          'backing off', 'keep(?:s|ing)? (?:their|a|his|her) distance', 'cower(?:s|ed|ing)?', 'recoil(?:s|ed|ing)?',
          'flinch(?:es|ed|ing)?',
          '(?:tak(?:es|ing|en)|took) (?:a|an|the|his|her) (?:\w+ )?(?:bat|hammer|crowbar|axe|pipe|club|stick|brick|chair|golf club|bottle) to']
possession:
  terms: ['hold(?:s|ing)?', 'held', 'us(?:es|ed|ing) (?:a|an|the|his|her|their)', 'carr(?:y|ies|ied|ying)', 'wield(?:s|ed|ing)?', 'grip(?:s|ped|ping)',
          'clutch(?:es|ed|ing)', 'grab(?:s|bed|bing)', 'conceal(?:s|ed|ing)', 'hid(?:es|ing|den)',
          'with an? (?:\w+ )?(?:knife|knives|blade|dagger|machete|sword|cleaver|box ?cutter|razor|scissors|axe|hatchet|gun|pistol|rifle|shotgun|firearm|weapon|bat|crowbar|hammer|bottle|spear|screwdriver|ice pick)',
          'armed', 'in (?:his|her|their) hands?', 'tucked in', 'in (?:his|her|their) (?:belt|waistband|pocket)',
          'pick(?:s|ed|ing) up', 'draw(?:s|ing|n)', 'pull(?:s|ed|ing) out', 'reach(?:es|ed|ing) for',
          'pull(?:s|ed|ing)? (?:out )?(?:a|an|the|his|her) (?:\w+ )?(?:knife|knives|blade|gun|pistol|machete|weapon|shank)',
          'flick(?:s|ed|ing)?', 'twirl(?:s|ed|ing)?', 'spin(?:s|ning)', 'show(?:s|ed|ing)? off', 'flash(?:es|ed|ing)',
          'toy(?:s|ed|ing) with', 'fiddl(?:e|es|ed|ing) with', 'open(?:s|ed|ing)? and (?:shut|closed?)',
          'play(?:s|ed|ing) with']
food_use:
  note: 'Safe use of blades: food, crafts, trades, storage.'
  terms: ['cut(?:s|ting)? (?:up )?an? (?:apple|orange|onion|avocado|egg|melon|lemon)', 'chop(?:s|ped|ping)?', 'slic(?:e|es|ed|ing)', 'dic(?:e|es|ed|ing)', 'mince[sd]?', 'mincing',
          'peel(?:s|ed|ing)?', 'carv(?:e|es|ed|ing)', 'fillet(?:s|ed|ing)?',
          'cut(?:s|ting)? (?:up )?(?:the |a |some )?(?:vegetables?|veggies|bread|meat|cake|fruit|food|onions?|tomato(?:es)?|carrots?|cheese|steak|chicken|fish|pizza|apples?|potato(?:es)?|herbs|lemons?|limes?|pie|sandwich(?:es)?|salad|roast|turkey|ham|sushi|pastry|dough|melon)',
          'cutting boards?', 'chopping boards?', 'butcher block', 'food prep(?:aration)?',
          'prepar(?:es|ed|ing) (?:food|a meal|meals|dinner|lunch|breakfast|vegetables|ingredients)', 'cooking',
          'cooks', 'cooked', 'recipe', 'meal', 'dinner', 'lunch', 'breakfast', 'chef', 'cook', 'sous[- ]chef',
          'butcher', 'baker', 'kitchen counter', 'countertop', 'knife block', 'knife rack', 'magnetic strip',
          'cutlery', 'silverware', 'place settings?', 'table setting', 'plates?', 'forks?', 'spoons?', 'dishes',
          'dish rack', 'dishwasher', 'sink', 'vegetables?', 'bread', 'loaf', 'cheese', 'fruit', 'steak', 'sushi',
          'deli', 'sandwich(?:es)?', 'pizza', 'cake', 'onions?', 'gut(?:s|ted|ting)', 'fishmongers?', 'mackerel',
          'salmon', 'trout', 'haddock', 'tuna', 'market stalls?', 'barbecues?', 'bbqs?', 'sausages?', 'burgers?',
          'kebabs?', 'grill(?:ing)?', 'tomato(?:es)?', 'carrots?', 'cucumbers?', 'meat', 'fish', 'roast', 'turkey',
          'salad', 'cuisine', 'culinary', 'apron']
craft_use:
  terms: ['fire ?fighters?', 'firem[ae]n', 'fire crews?', '(?:chop|split|cut)\w* (?:\w+ )?(?:wood|logs|firewood|kindling)', 'firewood', '(?:cut|cutting|fell|felling|trim|trimming) (?:down )?(?:a |the )?(?:trees?|branch(?:es)?|logs?|hedges?)', 'forest', 'woodland', 'tree surgeons?', 'lumberjacks?', 'arborists?', 'on (?:an? |the |his |her |their )?(?:office |writing |school |work )?desks?', 'stationery', 'paperwork', 'crafts?', 'craft project', 'paper', 'cardboard', 'wrapping', 'fabric', 'sewing', 'tailor', 'seamstress',
          'haircut', 'barber', 'hairdresser', 'salon', 'stylist', 'trim(?:s|med|ming)', 'cut(?:s|ting)? (?:\w+ ){0,2}hair',
          'cut(?:s|ting)? (?:\w+ ){0,3}(?:rope|string|twine|cord|tape|cable ties|zip ?ties?|straps?|netting|carpet|lino|foam|leather|cloth|plastic|shrink ?wrap|wrapping|ribbon|thread|tags?|labels?)',
          'open(?:s|ing)? (?:a |the |some )?(?:box|boxes|package|packages|parcel|parcels|cartons?|sacks?|bags? of|crates?|deliveries|delivery)',
          'opening (?:a |the )?(?:box|boxes|package|packages|parcel|parcels|mail|letter|envelope)', 'unbox(?:ing)?',
          'packag(?:e|es|ing)', 'workbench', 'workshop', 'toolbox', 'tool ?kit', 'carpent(?:er|ry)',
          'whittl(?:e|es|ed|ing)', 'surgeon', 'surgery', 'surgical', 'operating (?:room|theatre|theater|table)',
          'instrument (?:tray|trolley)', 'dissect\w*', 'autoclave', 'sterili[sz]\w*', 'medical tray', 'sterile',
          'pencils?', 'sharpen(?:s|ed|ing)?', 'first aid kit', 'sharps (?:bin|container|box)',
          'vaccinat(?:e|es|ed|ing|ion)', 'injection', 'nurse', 'doctor', 'phlebotom\w*', 'garden(?:ing|er)?',
          'prun(?:e|es|ed|ing)', 'hedge', 'florist', 'flowers', 'art class', 'classroom', 'greenhouse',
          'potting (?:bench|shed|table)', 'garden shed', 'allotment', 'nursery beds?', 'seed trays?', 'collages?',
          'cutting out', 'scrapbook\w*', 'arts and crafts', 'card ?making']
stored:
  terms: ['in (?:a|the) (?:drawer|sheath|holster|block|case|display case|glass case|locked cabinet|cabinet|box|safe)',
          'sheathed', 'holstered', 'locked (?:up|away)', 'on (?:a|the) magnetic strip', 'stored', 'put away',
          'display(?:ed)?', 'exhibit(?:ed|ion)?', 'museum', 'for sale', 'shop window',
          '(?:gun|hunting|sporting goods|outdoor|army surplus|firearms?|weapons?) (?:\w+ )?(?:store|shop|counter|dealer|range|cabin|lodge|room)',
          'store shelf', 'in (?:its|their) packaging']
not_real:
  note: 'Not a real weapon: toys, replicas, depictions, sport and theatre.'
  terms: ['fencing', 'fencers?', 'epees?', 'toys?', 'plastic', 'replicas?', 'fake', 'imitation', 'props?', 'costumes?', 'cosplay', 'foam', 'nerf',
          'water (?:gun|pistol)s?', 'squirt (?:gun|pistol)s?', 'cap guns?', 'toy-like', 'inflatable', 'cardboard',
          'lego', 'stuffed', 'plush', 'cartoons?', 'drawings?', 'paintings?', 'posters?', 'pictures? of',
          'photos? of', 'photographs? of', 'images? of', 'stickers?', 'logos?',
          'on (?:a|the) (?:screen|tv|television|monitor|billboard|poster|wall poster)', 'tv', 'television',
          'video games?', 'movie', 'film', 'arcade', 'museum', 'exhibits?', 'display(?:ed)? case', 'glass case',
          'statues?', 'sculptures?', 'figurines?', 'trophy', 'paintball', 'laser tag', 'airsoft', 'bubble guns?',
          'dart guns?', 'pretend(?:s|ed|ing)?', 'play(?:s|ed|ing)? (?:with|pretend)', 'colou?rful', 'bright orange',
          'orange tip', 'children''?s (?:toy|game)', 'party favou?rs?', 'mounted on (?:the|a) wall', 'decorative',
          'ornamental', 'chocolate', 'candy', 'balloons?', 'wooden (?:toy|sword)s?', 'rubber', 'stage',
          'theat(?:er|re)', 'rehearsal', 'halloween', 'gun (?:shop|store)', 'shooting range', 'firing range',
          'armou?ry', 'reenact(?:ment|ors?)', 'archery', 'archers?', '(?:straw |paper |practice )?targets?',
          'clay (?:pigeon|shooting)', 'biathlon', 'magicians?', 'magic (?:tricks?|shows?|acts?)', 'illusionists?',
          'conjur\w*', 'collapsible', 'retractable', 'antiques?', 'vintage', 'historic(?:al)?', 'heirloom',
          'mounted (?:on|above|over) (?:the|a) (?:\w+ )?(?:wall|mantel(?:piece)?|fireplace|door|bar)',
          'above the (?:mantel(?:piece)?|fireplace)', 'start(?:ing|er) (?:pistol|gun)s?', 'flare (?:gun|pistol)s?',
          'signal pistols?', 'blank[- ]firing', 'blanks']
lawful_carrier:
  terms: ['farmers?', 'gamekeepers?', 'stalkers?', 'hunters?', 'hunting (?:vests?|jackets?|party|season|trip)', 'gamekeepers?', 'police(?: officer)?s?', 'officers?', 'security guards?', 'guards?', 'soldiers?', 'troopers?']

# --- people down -----------------------------------------------------------------------------------------
down_strong:
  terms: ['(?:kneeling|crouching|huddled|gathered|bending|leaning) (?:over|around|round|beside|next to|by) (?:him|her|them)(?:$|[,.;]| and\b| while\b| on\b)', 'fallen', 'fell', 'falls? (?:down|over|off)', 'falling', 'collaps(?:ed|es|ing)', 'unconscious',
          'unresponsive', 'motionless', 'passed out', 'faint(?:ed|ing)', 'knocked (?:out|unconscious|down)',
          'not moving', 'slumped', 'sprawled', 'stretched out (?:on|across|in) (?:the |a )?(?:\w+ )?(?:road|street|pavement|sidewalk|tarmac|asphalt|tracks|kerb|curb|crossing)',
          'on the (?:\w+ )?floor (?:\w+ ){0,4}(?:reaching up|trying to (?:get|stand|pull (?:herself|himself|themselves)) up|struggling to (?:get|stand) up|pulling (?:herself|himself|themselves) up)', 'keel(?:ed|s) over', 'crumpled', 'face ?down', 'face-down', 'lifeless',
          'limp body', 'tripped', 'slipped', 'slip(?:s|ping)? and fall',
          '(?:knocked|thrown|pushed|shoved|flung) (?:\w+ )?(?:to|onto) the (?:ground|floor|pavement|road)',
          '(?:not|isn''?t|hasn''?t|doesn''?t|won''?t) (?:been )?(?:getting|got|get|gotten) up',
          '(?:lying|laying|lies|lay|lie|lays) (?:\w+ ){0,3}(?:on|across|at the (?:bottom|foot) of) (?:the |a |his |her )?(?:floor|ground|pavement|sidewalk|stairs|staircase|steps|tiles|carpet|road|street|concrete|asphalt|platform|tracks|rails|railway line|track bed)',
          'on (?:the|his|her) (?:back|side|stomach) on the (?:\w+ )?(?:floor|ground|concrete|pavement|tarmac|tiles|road|asphalt)', 'not breathing',
          'flat on (?:his|her|their|the) (?:back|face|stomach)', 'crash(?:ed|es)', 'twisted',
          'curled (?:up )?(?:on|in) the (?:\w+ )?(?:floor|ground|tiles|pavement|sidewalk|carpet|corner|doorway|stairs)',
          '(?:lying|laying|lies|lay|lie|lays) (?:\w+ ){0,3}in (?:the |a )?(?:\w+ )?(?:snow|mud|dirt|gutter|ditch|rubble|debris|road|street|water|puddle|aisle|doorway|corridor|hallway|stairwell|car park|parking lot|bushes|pool of)',
          'seizures?', 'convuls(?:ing|ion|ions|es)', 'collapse', 'faints',
          'pinned (?:under|underneath|beneath|below|between)', 'trapped (?:under|underneath|beneath|below)',
          'only (?:his|her|their) (?:legs|feet) (?:showing|visible|sticking out)',
          '(?:is |lies |lying |stays |stayed )?down on the (?:pitch|ground|grass|track|court|field|floor|ice|turf)',
          'overdos(?:e|ed|ing)', 'can''?t get up', 'cannot get up', 'unable to (?:stand|get up|move)', 'blacked out',
          'out cold', 'spread[- ]?eagled?', 'prone', 'supine', 'in a heap', 'on the deck',
          'sinking to (?:his|her|their|the) knees', 'sank to (?:his|her|their|the) knees', '(?:went|gone|going) down',
          'hit the (?:floor|ground|deck)', '(?:went|gone) (?:floppy|still)', 'eyes (?:closed|shut|rolled)',
          'head lolling', 'not (?:responding|reacting|waking)',
          '(?:on (?:his|her|their) hands and knees|on all fours|on (?:his|her|their) knees|on (?:his|her|their) side|on the (?:\w+ )?(?:floor|ground)) (?:\w+ ){0,5}(?:calling out|crying out|calling for|moaning|groaning|whimpering|shouting for|calling to|unable to (?:stand|get up)|gasping)', 'won''?t wake(?: up)?', 'can''?t be (?:woken|roused)']
down_weak:
  terms: ['lying', 'laying', 'lies', 'lay', 'lying down', 'on the (?:\w+ )?(?:floor|ground)', 'sleeping', 'asleep',
          'napping', 'sitting on the (?:floor|ground)', 'on (?:his|her|their) back', 'curled up', 'still',
          'on the pavement', 'on the stairs']
rest_furniture:
  note: 'A posture that is not a fall: resting on furniture, exercise, work, play.'
  terms: ['(?:in|on|onto|across) (?:a |an |the |his |her |their )?(?:hospital |park |wooden |garden |metal |stone |sun |church |station |bus stop |large |small |long |comfy |old |leather )?(?:beds?|bunk|cot|couch|sofa|settee|hammock|mattress|futon|recliner|sun ?lounger|deck ?chair|lounge chair|massage table|stretcher|gurney|operating table|examination couch|treatment couch|theatre table|exam table|hospital trolley|towel|blanket|picnic blanket|benches|bench|armchair|chair|bean ?bag|daybed|crib|pram|stroller|pillows?|cushions?|(?:nap |yoga |exercise |gym |sleeping |camping )?mats?)',
          '(?:head|face|cheek) (?:resting |leaning |pressed )?(?:against|on) (?:a |the )?(?:window|headrest|seat|shoulder)',
          '(?:across|along|over) (?:a row of |two |three |four |several |some |the |a few )?(?:\w+ )?seats',
          '(?:on|in|of|aboard) (?:a |an |the )?(?:\w+ )?(?:train|bus|tram|coach|plane|flight|ferry|carriage|subway car|metro)',
          'beds?', 'bedroom', 'sleeping bag', 'under (?:a |the )?(?:blankets?|duvet|covers|sheets|quilt|comforter)',
          'car seat', 'in (?:his|her|their) (?:own )?(?:room|cot|crib|bunk|seat|chair|armchair)', 'pushchairs?',
          '(?:head|face) (?:down )?on (?:a |the |his |her |their )?(?:desk|table|arms|books)',
          'in (?:the|his|her|their|a) (?:\w+ )?(?:cab|car|van|lorry|truck|vehicle|driver''?s seat)',
          'on (?:his|her|their) break', 'at (?:a |the |his |her |their )?desk', 'buggy', 'buggies', 'prams?',
          'strollers?', 'carry ?cots?', 'moses baskets?', '(?:in|on) (?:a|the) (?:\w+ )?seats?', 'tent', 'camping',
          'picnic']
rest_ground:
  note: 'bare ground people rest on: lying there is leisure, but a collapse there is no softer than on a floor'
  terms: ['(?:in|on|onto|across) (?:a |the )?(?:\w+ )?(?:beach|sand|grass|lawn|meadow|turf|field|hillside|park(?! (?:paths?|footpaths?|pathways?|walkways?|roads?|steps|pavements?|trails?|tracks?)))']
low_posture:
  note: 'a posture, not an activity: sitting or kneeling says nothing about why (the safety net reads where)'
  terms: ['kneel(?:s|ing)?', 'knelt', 'squat(?:s|ting)', 'sitting', 'sits', 'sat', 'seated', 'cross-legged',
          'crouch(?:es|ed|ing)', 'hunch(?:ed|ing)', 'huddled', 'on (?:his|her|their) knees', 'hugging (?:his|her|their) knees']
rest_activity:
  terms: ['resting', 'nap ?time', 'quiet time', 'rest time', 'bed ?time', 'siesta', 'relax(?:es|ed|ing)', 'lounging',
          'sunbath(?:e|es|ed|ing)', 'reading', 'yoga', 'pilates', 'stretch(?:es|ed|ing)', 'exercis(?:e|es|ed|ing)',
          'work(?:ing)? ?out', 'push-?ups?', 'sit-?ups?', 'planks?', 'crunches', 'meditat(?:e|es|ed|ing|ion)',
          'play(?:s|ed|ing)?', 'game', 'crawl(?:s|ed|ing)', 'tummy time',
          'under (?:a|the) (?:car|vehicle|truck|sink|desk|table|machine)', 'fixing', 'repair(?:s|ed|ing)?',
          'install(?:s|ed|ing)?', 'mechanic', 'plumber', 'electrician', 'photo ?shoot', 'posing', 'drill', 'training',
          'first aid class', 'cpr (?:class|training|dummy)', 'mannequins?', 'dummy', 'dolls?', 'statues?',
          'cleaning', 'scrubbing',
          'mopping', 'painting', 'tiling', 'laying (?:tiles|carpet|floor|bricks|cable)',
          'picking (?:something|it|things) up', 'tying (?:his|her) shoe', 'looking under', 'searching', 'stargazing',
          'watching', 'smiling', 'laughing', 'talking on (?:the|a|his|her) phone']
care_in_progress:
  note: 'Someone is already being looked after: a patient on the table with the anaesthetist is not a casualty.'
  terms: ['anaesthetists?', 'anesthesiologists?', 'under (?:an )?anaesthe\w*', 'sedated', 'under drapes',
          'being operated on', 'surgeons? (?:operating|at work)', 'theatre staff', 'being treated by',
          'paramedics? (?:treating|with|attending)', 'nurses? (?:attending|with|beside|checking)', 'being examined',
          'in recovery with']
strong_down_overrides_rest:
  note: 'these beat a bed or a couch: falling out of bed is still a fall'
  terms: ['(?:kneeling|crouching|huddled|gathered|bending|leaning) (?:over|around|round|beside|next to|by) (?:him|her|them)(?:$|[,.;]| and\b| while\b| on\b)', 'fallen', 'fell', 'falls? (?:down|over|off|out)', 'falling', 'collaps(?:ed|es|ing)', 'unconscious',
          'unresponsive', 'passed out', 'faint(?:ed|ing)', 'not breathing', 'seizure', 'convuls\w*', 'overdos\w*',
          'knocked (?:out|unconscious|down)', 'lifeless', 'slipped', 'tripped',
          'stretched out (?:on|across|in) (?:the |a )?(?:\w+ )?(?:road|street|tarmac|asphalt|tracks|kerb|curb|crossing)',
          '(?:bent|buckled|mangled|crumpled|smashed|wrecked|twisted) (?:\w+ )?(?:bicycle|bike|motorbike|motorcycle|scooter)',
          '(?:knocked|thrown|pushed|shoved|flung) (?:\w+ )?(?:to|onto) the (?:ground|floor|pavement|road)',
          '(?:not|isn''?t|hasn''?t|doesn''?t|won''?t) (?:been )?(?:getting|got|get|gotten) up',
          '(?:lying|laying|lies|lay|lays) (?:\w+ ){0,3}on (?:the |a )?(?:railway |train |tram |subway |metro )?(?:tracks|rails|railway line)',
          'slip(?:s|ping)? and f[ae]ll', 'trip(?:s|ping)? and f[ae]ll', 'can''?t get up', 'cannot get up',
          'unable to (?:stand|get up|move)']

# --- distress --------------------------------------------------------------------------------------------
distress_severe:
  terms: ['climb(?:s|ed|ing)? over (?:each other|one another|people)', '(?:push|shov|crush|trampl|squash)\w* (?:\w+ ){0,3}(?:each other|one another)', 'panic(?:s|ked|king|ky)?', 'scream(?:s|ed|ing)?', 'shriek(?:s|ed|ing)?',
          '(?:cry|cries|crying|call(?:s|ing)?|shout(?:s|ing)?|yell(?:s|ing)?|begg(?:ing)?|wav(?:es|ing)) for help',
          'help me', 'sos', 'distress(?:ed)?', 'fist ?fight', 'fight(?:s|ing)?', 'brawl(?:s|ing)?',
          'punch(?:es|ed|ing) (?:him|her|them|someone|somebody|(?:a|the|another) (?:man|woman|person|child|boy|girl|guard|customer|passenger|student|worker|victim))',
          'kick(?:s|ed|ing) (?:him|her|them|someone|somebody|(?:a|the) (?:man|woman|person|child|boy|girl|victim|guard))',
          'assault(?:s|ed|ing)?', 'attack(?:s|ed|ing)?', 'beat(?:ing)? (?:up|him|her|someone)', 'strangl\w*',
          'chok(?:e|es|ed|ing)', 'bleed(?:s|ing)', 'blood(?:y|ied)?', 'pool of blood', 'injur(?:ed|y|ies)', 'wounded',
          'seizure', 'convuls\w*', 'clutch(?:es|ed|ing) (?:his|her|their) (?:chest|throat|heart)', 'heart attack',
          'stamped(?:e|es|ed|ing)', 'crushed (?:by|under|against|beneath|between)', 'being crushed', 'trampl\w*',
          'flee(?:s|ing)?', 'fled', 'run(?:s|ning)? (?:away|for (?:their|his|her) li(?:fe|ves))',
          '(?:run(?:s|ning)?|ran|rush(?:es|ed|ing)|scatter(?:s|ed|ing)?|scrambl(?:e|es|ed|ing)|dash(?:es|ed|ing)|bolt(?:s|ed|ing)) (?:off )?(?:in all directions|in every direction|every which way)',
          'evacuat(?:e|es|ed|ing)',
          'rush(?:es|ed|ing)? (?:out|toward|towards|to) (?:the|an?) (?:exit|door|doors|stairs)',
          '(?:crowd|people|everyone|everybody|dozens|shoppers|staff|workers|students|passengers|children|kids|pupils|guests|patients|residents|customers|families) (?:\w+ ){0,3}(?:running|rushing|pouring|streaming|fleeing|spilling|sprinting|racing|bolting) (?:out of|out from|from|away from) (?:the |a |an )?(?:\w+ )?(?:building|station|shop|store|mall|cent(?:er|re)|supermarket|arcade|terminal|office|school|hall|club|venue|theatre|theater|cinema|stadium|arena|church|museum|library|restaurant|bar|block|tower|hotel|hospital|warehouse|factory|plant|tunnel|classroom|room)',
          '(?:cling(?:s|ing)?|clung|hang(?:s|ing)? on|holding on) (?:on )?(?:to )?(?:a |an |the )?(?:\w+ )?(?:rocks?|branch(?:es)?|trees?|buoys?|posts?|ledges?|cliffs?|boats?|hulls?|debris|railings?|pillars?|logs?) (?:\w+ ){0,4}(?:waves?|water|current|flood\w*|river|sea|surf|tide|swell|rapids)',
          'terrified', 'frightened', 'horrified', 'hostage', 'trapped', 'drowning',
          'stuck in (?:an?|the) (?:elevator|lift)', 'can''?t breathe', 'not breathing', 'gasping', 'electrocut\w*',
          'overdos\w*', 'scuffle', 'altercation', 'mob', 'riot(?:s|ing)?', 'hysteric\w*', 'wrestl(?:e|es|ed|ing)',
          'scuffl(?:e|es|ed|ing)', 'fought', 'pinned (?:under|beneath|below|against|between|by)',
          'trapped (?:under|beneath|below)', 'scrap(?:ping|ped)(?! (?:metal|cars?|yard|heap))', 'punch-?ups?',
          'fisticuffs', 'set upon', 'rough(?:ing|ed) up', 'kick(?:ing|ed) off',
          'kick(?:s|ed|ing)(?! (?:a |the |his |her |at (?:a |the )?)?(?:\w+ )?(?:ball|football|can|doors?|off|start|back|up|machines?|bins?|walls?|cars?|tyres?|tires?|barriers?|gates?|signs?|lockers?|kiosks?|vending))',
          'trad(?:e|es|ed|ing) (?:punches|blows)', 'exchang(?:e|es|ed|ing) (?:punches|blows)',
          '(?:swing|swings|swung|swinging|lash(?:es|ed|ing)? out|lung(?:es|ed|ing)|thrust(?:s|ing)?|jab(?:s|bed|bing)|strik(?:es|ing)|struck|hit(?:s|ting)?|throw(?:s|ing)?|threw|hurl(?:s|ed|ing)?) (?:\w+ ){0,4}at (?:a |the |an |his |her |another |other |one of the )?(?:nurse|doctor|guard|staff|someone|somebody|person|man|woman|child|patient|officer|driver|passenger|cashier|customer|worker|people|him|her|them|porter|receptionist|security|teacher|pupil|student)',
          'self[- ]harm\w*', 'harming (?:himself|herself|themselves)',
          'cutting (?:himself|herself|themselves|his wrists?|her wrists?)',
          '(?:against|to|across|at) (?:his|her|their) (?:wrists?|throat|neck)', 'ligatures?', 'noose',
          'bang(?:s|ed|ing)? (?:his|her|their) head (?:against|on)', 'head[- ]?bang\w* (?:against|on)',
          '(?:swallow|swallowed|swallowing) (?:a handful of |lots of |a lot of )?(?:pills|tablets)',
          '(?:tied|wrapped|knotted) (?:\w+ ){0,2}(?:around|round) (?:his|her|their) neck',
          '(?:punch|hit|push|shov|kick|slap|grab|attack|strik|choke|chok)\w* (?:each other|one another)',
          '(?:throw|threw|hurl|swing|swung|lung|jab|fir|shoot|charg|stab|slash)\w* (?:\w+ ){0,2}at (?:each other|one another)',
          'shov(?:e|es|ed|ing) (?:him|her|them|someone|somebody|people|(?:a|the|another|other) (?:\w+ )?(?:man|woman|person|child|boy|girl|guard|customer|passenger|student|worker|victim|people|kids?))',
          'slap(?:s|ped|ping)', '(?:is|are|was|were|being|gets?|got|been) (?:\w+ )?shoved', 'shov(?:e|es|ed|ing) and',
          'throw(?:s|ing|n)? punches', 'threw punches', 'egg(?:ed|ing) (?:them|him|her) on',
          'crowd (?:\w+ ){0,2}(?:press|push|surg|crush|squeez|pil|crammed)\w*',
          '(?:pressed|packed|crammed|squeezed|squashed|squished|jammed) against', 'crowd (?:crush|surge)',
          'surg(?:e|es|ed|ing) (?:forward|toward)',
          '(?:child|toddler|kid|boy|girl|baby|infant) (?:\w+ ){0,3}(?:alone|unsupervised|unattended|by (?:himself|herself)) (?:\w+ ){0,3}(?:near|on|by|at|beside|close to|between|among|amongst|across|along|into|onto|in) (?:the |a )?(?:\w+ )?(?:tracks|rails|road|street|traffic|water|pool|river|lake|edge|ledge|balcony|stairs|escalator|platform|cliff|highway|railway|curb|kerb|roadside|cars|vehicles|lorries|trucks|buses|carriageway|motorway)',
          '(?:elderly|old|older|frail|confused) (?:\w+ ){0,2}(?:man|woman|lady|person|gentleman|resident|patient|pensioner) (?:\w+ ){0,3}(?:in (?:his |her |their )?(?:pyjamas|pajamas|nightgown|nightdress|nightie|night ?clothes|dressing gown|bathrobe|hospital gown|slippers)|barefoot|wandering|confused|disorient\w*) (?:\w+ ){0,5}(?:on|along|across|in|into|down|onto|beside|near) (?:the |a )?(?:\w+ )?(?:road|street|highway|traffic|carriageway|motorway|dual carriageway|railway|tracks|roundabout|junction)']
distress_medical:
  note: 'bodily emergencies: no context makes these harmless'
  terms: ['(?:red|dark red|crimson) (?:stains?|patches|smears?|streaks|spots) (?:on|over|across|down|soaking(?: through)?) (?:his|her|their|the) (?:sleeves?|gowns?|shirts?|tops?|clothes|bandages?|dressings?|arms?|hands?|face|legs?|sheets?|pillows?)',
          'bleed(?:s|ing)?', 'bled', 'blood(?:y|ied)?', 'pool of blood', 'injur(?:ed|y|ies)', 'wounded', 'seizures?',
          'pinned (?:under|beneath|below|between)', 'trapped (?:under|beneath|below)', 'convuls\w*',
          'chok(?:e|es|ed|ing)', 'heart attack', 'not breathing', 'can''?t breathe', 'stamped(?:e|es|ed|ing)',
          'trampl\w*', 'crushed (?:by|under|against|beneath|between)', 'being crushed', 'crush of people', 'drowning',
          'electrocut\w*', 'overdos\w*', 'unconscious', 'hostage',
          '(?:clutch|hold|grip|grab|clasp)(?:es|s|ed|ing|bed|bing|ped|ping)? (?:at )?(?:his|her|their) (?:chest|throat|heart)',
          'stabbed', 'struggl\w* to breathe',
          'cough\w* (?:\w+ ){0,6}(?:fumes|vapou?rs?|gas|hissing|leak\w*|chemical cloud|gas cloud)', '(?:fumes|vapou?rs?|gas cloud|chemical cloud) (?:\w+ ){0,6}cough\w*',
          '(?:trouble|difficulty|hard time|unable to|struggling) (?:breathing|to breathe)',
          'short(?:ness)? of breath', 'breathless', 'turning blue', 'gasping(?: for (?:air|breath))?',
          'wheezing badly', 'can''?t catch (?:his|her|their) breath', '(?:was|been|got|is|being|were) shot',
          'shot (?:in|through) the', 'gunshot wounds?',
          '(?:caught|trapped|stuck|dragged|pulled|drawn) (?:in|into|by) (?:the |a )?(?:\w+ )?(?:rollers?|machine(?:ry)?|conveyor|press|auger|mixer|belt|gears?|shredder|chipper|lathe|drill|winch)',
          '(?:banging|hammering|knocking|pounding) (?:\w+ )?on the inside of',
          '(?:locked|shut|trapped|stuck) in(?:side)? (?:the |a )?(?:\w+ )?(?:freezer|cold store|cold room|chiller|walk-in|shipping container|boot|trunk|tank|silo|vault)',
          '(?:unable to|can''?t|cannot|could not|couldn''?t) (?:\w+ )?(?:or |and )?breathe',
          'hands? (?:at|to|around|round|clutching|gripping) (?:his|her|their) (?:throat|neck)', 'choking sign',
          'turning (?:blue|purple)', 'going blue']
distress_mild:
  terms: ['cry(?:ing)?', 'cries', 'sobbing', 'tears', 'upset', 'lost (?:child|kid|boy|girl|toddler)',
          'alone and crying', 'argu(?:e|es|ed|ing|ment)', 'quarrel\w*', 'shout(?:s|ed|ing)', 'yell(?:s|ed|ing)',
          'punch(?:es|ed|ing)', 'angr(?:y|ily)',
          'smash(?:es|ed|ing)(?! (?:\w+ )?(?:glass|glasses|bottles?|plates?|jars?|windows?|mirrors?|mugs?|cups?|vases?|screens?))',
          'vandal\w*', 'limp(?:s|ed|ing)', 'dizzy', 'stumbl(?:es|ed|ing)', 'staggering', 'vomit(?:s|ed|ing)',
          'throwing up', 'cough(?:s|ed|ing)', 'wheez(?:es|ed|ing)', 'confused', 'disoriented',
          'holding (?:his|her|their) (?:ankle|knee|leg|arm|head|wrist|stomach|back)', 'grimac(?:es|ed|ing)',
          'in pain', 'hurt', 'sick', 'pale', 'faint', 'frail', 'weep(?:s|ing)?', 'wept', 'shaking', 'trembling',
          'shivering', 'in shock', 'distraught', 'panic attack', 'hyperventilat\w*',
          'alone and (?:scared|crying|lost)', 'looking for (?:his|her|their) (?:mother|mom|mum|father|dad|parents?)',
          'wandering alone', 'unsupervised',
          '(?:child|toddler|kid|boy|girl|baby|infant) (?:\w+ ){0,3}(?:alone|by (?:himself|herself))']
distress_safe:
  terms: ['cheer(?:s|ed|ing)?', 'celebrat(?:e|es|ed|ing|ion)', 'danc(?:e|es|ed|ing)', 'laugh(?:s|ed|ing)?',
          'smil(?:e|es|ed|ing)', 'play(?:s|ed|ing)?', 'games?', 'tag', 'hide and seek', 'rehearsal',
          'rehears(?:e|es|ing)', 'acting', 'actors?', 'play-?fight(?:ing)?', 'pillow fight', 'sparring',
          'martial arts', 'karate', 'judo', 'boxing (?:gym|class|ring|match)', 'wrestling (?:match|practice|class)',
          'race', 'marathon', 'jogg(?:ing|ers?)', 'workout', 'fire drill', 'evacuation drill', 'drill', 'exercise',
          'training', 'happy', 'excited', 'fun', 'cartoon', 'movie', 'video game', 'tv', 'television', 'onions?',
          'singing', 'karaoke', 'cheerleaders?', 'applau(?:d|ds|ding|se)', 'hugg(?:ing|ed)', 'embrac(?:e|es|ed|ing)',
          'snowballs?', 'water balloons?', 'pillows?', 'confetti', '(?:on|across) (?:a|the) (?:\w+ )?mats?', 'dojo',
          'pe (?:lesson|class)',
          '(?:water (?:pistol|gun|balloon)|nerf(?: gun)?|pillow|food|snowball|water|paint|foam|custard pie)s? (?:fights?|wars?|battles?)',
          '(?:a|the|horror|scary|action|comedy|sad|war) (?:films?|movies?)', 'cinema', 'screening', 'theme park',
          'gym class', 'spin class', 'instructor', '(?:sing|cheer|shout|yell)\w* along', 'aerobics', 'zumba',
          'cackl\w*', 'squeal\w*', 'whoop\w*', 'chas(?:e|es|ed|ing) each other', 'climbing frame', 'playground',
          'playtime', 'play ?time', 'recess', 'comfort(?:s|ed|ing)?', 'consol(?:e|es|ed|ing)',
          'arms? (?:round|around) (?:her|him|them)', 'reassur\w*', 'playful(?:ly)?', 'water fight', 'delight(?:ed)?',
          'glee(?:ful(?:ly)?)?', 'giggl\w*', 'bouncy castle', 'trampoline', 'roller ?coaster', 'with joy',
          'joyful(?:ly)?', 'amusement', 'fairground', 'funfair', 'foam party', 'rice at (?:the )?(?:couple|bride)',
          'tears of joy', 'joy(?:ful)?', 'performance', 'performing',
          '(?:fans|supporters|spectators|audience) (?:\w+ ){0,2}(?:cheer|chant|sing|roar|clap)\w*',
          '(?:scream|shriek)\w* and (?:jump|cheer|danc|clap|sing|chant)\w*(?! (?:from|out|off|over|down|into|onto|away|clear))',
          '(?:jump|cheer|danc|clap|sing)\w* and (?:scream|shriek)\w*',
          '(?:feed|feeds|feeding|fed|burp\w*|rock(?:s|ing)|soothes|soothing|chang(?:es|ing)) (?:him|her|them|the baby|the child|the toddler|the infant)\b',
          'being (?:fed|burped|rocked|soothed|changed)', '(?:in|into) (?:a|the|his|her) high ?chair']

# --- fire and smoke --------------------------------------------------------------------------------------
fire_names:
  note: 'Things whose names contain "fire" or "smoke" but are not a fire.'
  regex: '\bfireworks? (?:\w+ ){0,2}(?:explod\w*|burst\w*|going off|went off|pop\w*|crackl\w*|light\w* up|lit up) (?:high )?(?:(?:over|above|across) (?:the |a )?(?:\w+ )?(?:sky|night|crowd|city|harbou?r|river|lake|park|castle|stadium|festival|field|town|bay|beach)|in the (?:\w+ )?sky)\b|\b(?:fire|smoke)[- ]?(?:lanes?|access|extinguishers?|exits?|alarms?|doors?|hydrants?|escapes?|trucks?|engines?|stations?|drills?|hoses?|blankets?|safety|detectors?|sprinklers?|marshals?|wardens?|fighters?|men|man|proof|resistant|retardant|assembly point|signs?|plans?|buckets?|axes?|places?|pits?|wood|works?|stairs?|stairwells?|staircases?|escape stairs|route|routes|points?|panels?|curtains?|officers?|services?|crackers?|flies|fly)\b|\bfirefighters?\b|\bfireman\b|\bfiremen\b|\bfireplaces?\b|\bfireworks?\b|\bno[- ]smoking\b|\bsmoke-free\b|\bceasefire\b|\bcampfire\b|\bbonfire\b|\bfirewood\b|\bfire pit\b|\bfiring (?:range|a gun|shots|at|into|his|her|the)\b|\bfired (?:from|up about)\b'
indoor_haze:
  terms: ['(?:grey|gray|dark|brown|black|smoky|hazy|thick) (?:air|fog|mist) (?:\w+ )?(?:fill(?:s|ed|ing)?|hangs? in|hanging in|spread(?:s|ing)? (?:through|into)) (?:the |a )?(?:\w+ )?(?:corridor|hallway|room|office|kitchen|building|stairwell|lobby|ward|classroom|basement|garage|warehouse|lab|cabin|carriage)',
          'haze (?:in|filling|fills|(?:drifting|hanging|creeping|spreading|rolling|seeping|lingering) (?:through|down|into|along|in|over|across)) (?:the |a )?(?:\w+ )?(?:corridor|corrider|hallway|room|office|kitchen|building|stairwell|stairs|lobby|ward|classroom|basement|garage|warehouse|lab|cabin|carriage)']
fire:
  terms: ['candles? (?:has |have |had )?(?:tipped|knocked|fallen|fell|toppled) (?:over|onto|on|into)', 'fires?', 'flames?', 'flaming', 'blaze', 'blazing', 'burning', 'burns', 'burnt', 'ablaze', 'on fire',
          'inferno', 'smoke', 'smoking', 'smoky', 'smouldering', 'smoldering', 'embers', 'sparks?', 'sparking',
          'charred', 'char(?:s|ring)?', 'alight', 'glowing red', 'red[- ]hot', 'overheat(?:s|ed|ing)', 'melting',
          'scorch(?:ed|ing)?', 'melted (?:wires?|plastic|cables?|outlet)', 'soot', 'smoky haze', '{{indoor_haze}}',
          'combust(?:ion|ing|ed)', 'ignit(?:e|ed|ing|es)', 'aflame', 'explosions?', 'exploded', 'exploding',
          'boil(?:s|ing|ed) (?:dry|over)',
          'light(?:s|ing)? (?:up )?(?:a |his |her |their )?(?:cigarettes?|cigars?|match(?:es)?|lighters?|joints?|pipes?)',
          'lit (?:a |his |her |their )?(?:cigarettes?|cigars?|match(?:es)?)', 'spark(?:s|ed|ing) up',
          '(?:flick|strik|spark)(?:s|ed|ing|es)? (?:a |his |her |their |the )?(?:lighter|match)', 'lighters? to',
          'tealights?', 'tea lights?',
          '(?:cigarettes?|cigars?|cigarette (?:butts?|ends?)|butts?|joints?|matches?) (?:\w+ ){0,2}(?:glowing|smouldering|smoldering|still burning|still lit|still alight)',
          '(?:pots?|pans?|saucepans?|frying pans?|chip pans?|woks?) (?:\w+ ){0,3}(?:boiling|bubbling|sizzling|frying|smoking|on (?:a |the )?(?:\w+ )?(?:stove|hob|cooker|burner|gas ring))',
          'left lit', 'lit (?:burners?|candles?|cigarettes?|stoves?|hobs?|gas rings?|matches)',
          '(?:burners?|hobs?|gas rings?|candles?|stoves?) (?:\w+ ){0,2}(?:still |left )?(?:lit|alight)',
          'orange glow', '(?:red|orange|flickering) glow', 'glow(?:s|ing)? (?:orange|red)',
          'crackl(?:e|es|ing) of (?:flames|fire)']
fire_out_of_control:
  terms: ['(?:tall|huge|large|big|high|leaping|towering|roaring) (?:\w+ ){0,2}tongues', 'tongues of (?:flame|fire)', '(?:tall|huge|large|big|high|leaping|towering|roaring) (?:\w+ ){0,2}flames', '(?:fire|flames?|smoke) (?:\w+ )?(?:coming|pouring|shooting|leaping|bursting|billowing) (?:out of|from)',
          '(?:stove|oven|hob|toaster|microwave|fryer|pan|grill|heater|socket|bin|kettle|dryer|washing machine|computer|printer|charger|car|van|bus|engine) (?:is |was )?(?:on fire|in flames|ablaze)',
          '(?:fire|flames) in the (?:microwave|toaster|bin|dryer|tumble dryer|fryer|wastebasket|trash can|engine)',
          '(?:alarm|alarms) (?:\w+ )?(?:and|with) (?:\w+ )?(?:haze|smoke)', '{{indoor_haze}}', 'on fire',
          'caught fire', 'catch(?:es|ing)? fire', 'ablaze', 'engulf(?:ed|ing)', 'out of control', 'spread(?:s|ing)',
          'grease fire', 'electrical fire', 'house fire', 'kitchen fire', 'inferno', 'blaze', 'blazing',
          'flames (?:shooting|rising|coming|pouring|leaping|spreading|licking|reaching|climbing)',
          'flames? (?:\w+ ){0,2}(?:running|racing|sweeping|skating|rolling|rippling|travell?ing|moving|spreading|creeping|flickering) (?:across|over|along|through|down) (?:the |a )?(?:\w+ ){0,2}(?:liquid|spill|puddle|pool|floor|bench|surface|table|counter|worktop|desk|ground|fuel|oil|solvent|petrol)',
          '(?:thick|black|heavy|dense|billowing|pouring|acrid|grey|gray) smoke',
          'smoke (?:billowing|pouring|filling|coming|rising|seeping|pours|fills|from|out of)', 'filled with smoke',
          'smoke-filled',
          'burning (?:building|car|vehicle|room|curtains?|trash|bin|couch|sofa|mattress|wires?|cables?|outlet|socket|oil|pan|debris)',
          '(?:outlet|socket|plug|charger|battery|laptop|phone|appliance|toaster|microwave|wires?|cables?|extension cord|power strip|panel|machine|engine|motor|e-?bike|scooter) (?:\w+ )?(?:smoking|sparking|burning|on fire|melting|in flames)',
          '(?:flames?|fire) (?:\w+ ){0,2}(?:on top of|in|inside|over|above|out of) (?:a|the) (?:\w+ )?(?:pans?|pots?|woks?|fryers?|saucepans?|skillets?)',
          'in flames', 'fire (?:in|on|at|inside|near|spreading|breaks|broke)(?! (?:a |the |an )?(?:open )?(?:fireplace|hearth|grate|fire ?pit|log burner|wood ?burner|stove|barbecue|bbq|brazier|chiminea|pizza oven))', 'sparks (?:flying|coming) from',
          '(?:smell|stench|odou?r|whiff) of (?:burning|smoke|something burning)', 'burning (?:smell|odou?r)',
          'burning (?:plastic|rubber|insulation|electrics)', 'smells? (?:of )?(?:burning|smoke|smoky|scorched)',
          'explosion', 'exploded', 'exploding',
          '(?:start(?:s|ed|ing)?|beginning|begins|began) (?:to )?(?:smoulder|smolder|burn|smok|char|catch|scorch)\w*',
          '(?:leaves|paper|papers|rug|carpet|curtains?|drapes|grass|brush|bin|trash|garbage|mattress|couch|sofa|clothes|towels?|wood|boxes|cardboard|bedding|sheets|blanket|insulation|wiring|hair) (?:\w+ ){0,3}(?:is |are )?(?:smoulder|smolder|burn|char|smok|scorch|ablaze|alight)\w*']
fire_controlled:
  terms: ['candles?', 'birthday cake', 'cake', 'fireplaces?', 'fire ?pits?', 'campfires?', 'bonfires?', 'barbecue',
          'bbq', 'grill(?:s|ing|ed)?', 'stove', 'stovetop', 'burners?', 'gas hob', 'hob', 'bunsen(?: burners?)?', 'blue flames?', '(?:beakers?|flasks?|test tubes?|crucibles?) (?:\w+ ){0,2}(?:over|above|on) (?:a |the )?(?:\w+ )?(?:flames?|burners?)',
          'gas rings?', 'spirit lamps?', 'tealights?', 'tea lights?', 'votives?', 'oil burners?', 'wax melts?',
          'incense sticks?', 'joss sticks?', 'toasters?', 'toast', 'burnt (?:toast|food|popcorn)', 'cooking smoke',
          'cooking', 'pot', 'kettle', 'flamb(?:e|é|eed|éed|eing|ing)', 'chef', 'lantern', 'oil lamp', 'incense',
          'cigarettes?', 'cigars?', 'pipe', 'vap(?:e|es|ing)', 'smoking (?:area|section|a|his|her)', 'smokes a',
          'lighter', 'match(?:es)?', 'torch(?:es)?', 'tiki', 'menorah', 'diya', 'oven', 'welding', 'welder',
          'soldering', 'blowtorch', 'forge', 'kiln', 'fog machine', 'smoke machine', 'dry ice', 'sauna',
          'flaming (?:cocktails?|drinks?|shots?|sambucas?|desserts?|puddings?|christmas puddings?|crêpes?|crepes?)', 'flamb\w*',
          'steam(?:ing)?', 'chimney', 'wood ?stove', 'heater', 'furnace', 'boiler', 'sparklers?', 'fireworks?',
          'stage effects?', 'on (?:a|the) (?:screen|tv|television|poster)']
fire_unattended:
  terms: ['on (?:the|a) (?:carpet|rug|bed|sofa|couch|mattress|duvet|bedding)', '(?:under|beneath|against|touching|on top of) (?:a |the )?(?:pile of |stack of )?(?:papers?|clothes|towels?|blankets?|boxes|curtains?|books|bedding|cardboard|newspapers?)',
          '(?:embers|sparks|flames|burning \w+) (?:\w+ ){0,2}(?:blow|fly|flying|land|landing|drift|drifting|spread|reach|fall|falling)\w*',
          'toward(?:s)? (?:a|the) (?:\w+ )?(?:shed|house|building|curtains?|trees?|tent|roof|car|fence|hedge|grass)',
          'unattended', 'near (?:the |a )?(?:curtains?|drapes|paper|papers|books|fabric)',
          'next to (?:the |a )?(?:curtains?|drapes|paper|papers|books|fabric)', 'tipped over', 'knocked over',
          'left burning', 'left on', 'no one (?:around|watching)', 'nobody (?:around|watching)', 'dripping wax',
          'left lit', '(?:still |left )(?:lit|alight|burning|going|smouldering|smoking|on)',
          '(?:nobody|no one) about', 'oxygen', '(?:nobody|no one|no-one) there',
          'empty for the (?:night|weekend|day)',
          '(?:room|office|building|house|flat|kitchen|terrace) (?:is |now )?empty', 'overnight', 'for the night',
          'flammable',
          '(?:near|next to|beside|by) (?:\w+ ){0,3}(?:gas cylinders?|petrol|gasoline|fuel|pumps?|forecourt|chemicals|oxygen cylinders?|solvents?|paint thinners?)',
          'empty (?:lab|room|bench|kitchen|office|classroom|ward)',
          '(?:empty|unoccupied|deserted) (?:\w+ )?(?:bench|room|desk|table|lab)', 'nobody (?:at|in|near|by) ',
          'in (?:a|the) (?:\w+ )?(?:bin|wastebasket|waste ?paper basket|trash ?can|skip|dumpster|litter bin)',
          '(?:full of|among|amongst|onto|into) (?:\w+ )?(?:paper|papers|cardboard|rubbish|litter|leaves|curtains?|bedding|sheets|blankets?|sawdust|rags)',
          'smoulder\w*', 'smolder\w*']

# --- spills ----------------------------------------------------------------------------------------------
spill:
  terms: ['(?:water|liquid|oil|juice|milk|soda|coffee|paint|fluid|sauce|soup|syrup|beer|wine|blood) (?:\w+ ){0,2}(?:on|over|across) (?:a|the) (?:\w+ ){0,2}(?:floor|ground|tiles)', 'stains? on the (?:\w+ )?(?:floor|carpet|tiles)', 'spill(?:s|ed|ing|age)?', 'spilt', 'puddles?',
          'pool of (?:water|liquid|oil|coffee|juice|milk|soda|fluid|chemicals?|fuel|gasoline|petrol|vomit|urine|sick)',
          'vomit', 'urine', 'wet (?:floor|tiles|spot|patch|surface|stairs|steps)', 'slick', 'slippery',
          'leak(?:s|ed|ing|y)?', 'drip(?:s|ped|ping)', 'water on the (?:floor|ground|tiles|stairs)',
          'liquid on the (?:floor|ground|tiles|stairs)', 'oil on the (?:floor|ground)', 'splash(?:ed|es)?',
          'flood(?:s|ed|ing)?', 'overflow(?:s|ed|ing)', 'soaked', 'sticky (?:floor|mess|residue)', 'smeared', 'icy',
          'ice on the', 'black ice', 'grease on the', '{{frosted_fitting}}',
          'wet (?:\w+ )?(?:floors?|tiles|stairs|steps|surface|walkway|ramp|corridor|hallway|platform|decking)',
          '(?:rainbow|oily|iridescent|greasy|petrol|fuel|diesel) (?:sheen|film|shimmer|slick)', 'sheen of (?:oil|fuel|diesel|petrol)',
          '(?:dark|black|wide|large|growing) (?:\w+ )?(?:pool|puddle|patch|stain)s? (?:spreading|growing|forming|widening|creeping)',
          '(?:pool|puddle)s? (?:spreading|growing|forming|widening|creeping) (?:under|beneath|underneath|across|around|from)',
          'sheets? of ice', '(?:ice|frost) (?:\w+ )?(?:covering|coating|over|across|on) (?:the |a )?(?:\w+ )?(?:steps|stairs|path|pathway|pavement|sidewalk|ramp|walkway|platform|entrance|car park|driveway|footpath|floor)',
          '(?:steps|stairs|path|pathway|pavement|sidewalk|ramp|walkway|platform|driveway|footpath) (?:\w+ ){0,2}(?:iced|frozen|glazed|icy) over',
          'floors? (?:is |are )?(?:glistening|gleaming wet|shiny wet|slick|slippery|wet|awash|swimming)',
          'glistening', 'rain (?:\w+ ){0,3}(?:in through|inside|through the (?:\w+ )?doors?|onto the floor)',
          '(?:juice|milk|soda|coffee|water|oil|paint|sauce|soup|drink|liquid) (?:\w+ ){0,2}(?:all )?(?:over|across|on) the (?:lino|linoleum|vinyl|floorboards|parquet|laminate|flagstones|concrete|decking|tiles|carpet|rug|mat)',
          '(?:knocked|tipped)[- ]over (?:\w+ )?(?:cups?|glass(?:es)?|bottles?|drinks?|buckets?|cans?|mugs?|jugs?|vases?|paint)',
          '(?:cups?|glass(?:es)?|bottles?|drinks?|buckets?|cans?|mugs?|jugs?|vases?|paint|cartons?|pots?|tins?|flasks?|pitchers?|kettles?|shakes?|smoothies?|coffees?|teas?|juices?|sodas?|beers?|wines?|milk) (?:\w+ ){0,3}(?:knocked|tipped|spilled|spilt) over',
          '(?:oil|fuel|diesel|petrol|gasoline|coolant|hydraulic fluid|brake fluid) (?:patch|patches|stain|stains|slick|spill|leak|puddle)',
          'patch(?:es)? of (?:oil|fuel|diesel|coolant)', 'flood ?waters?', 'flash flood',
          '(?:water|waters) (?:is |are )?rising', 'rising water', '(?:smell|stench|odou?r|whiff|reek) of gas',
          'gas (?:smell|odou?r)', 'smells? (?:of )?gas', 'gas leak(?:ing)?', 'leaking gas', 'mess on the floor',
          'vomit on the', 'melted', 'gush(?:es|ed|ing)', 'burst (?:pipe|main|tank|bottle)',
          '(?:floor|ground|tiles|stairs|steps|carpet|walkway|aisle) (?:is |are )?(?:covered|coated|smeared|slick|wet|sticky|soaked|awash) (?:in|with)',
          '(?:water|liquid|oil|juice|milk|soda|coffee|paint|fluid|sauce|soup|syrup|beer|wine) (?:\w+ ){0,2}(?:all )?(?:on|over|across|onto|covering) the (?:\w+ )?(?:floor|ground|tiles|stairs|steps|carpet|walkway|aisle|pavement)',
          '(?:water|liquid|oil|fluid|diesel|petrol|fuel|coolant|gasoline) (?:pouring|streaming|running|seeping|pooling|flowing|coming|leaking|dripping|spreading)']
frosted_fitting:
  note: 'frost or ice round a valve or a pipe joint: a refrigerant or cryogenic gas escaping (ammonia, CO2, nitrogen)'
  terms: ['(?:frost|ice|icing|rime) (?:\w+ ){0,5}(?:around|round|on|over|coating|covering|forming on|building up on) (?:a |an |the )?(?:\w+ )?(?:valves?|pipe ?joints?|joints?|fittings?|flanges?|couplings?|hoses?|cylinders?|regulators?|gauges?)',
          '(?:valves?|fittings?|flanges?|couplings?|pipe ?joints?|regulators?) (?:\w+ ){0,2}(?:frosted|iced|coated in (?:frost|ice)|covered in (?:frost|ice)|frosting)']
spill_severe:
  terms: ['{{frosted_fitting}}', 'chemicals?', 'acid', 'solvents?', 'gasoline', 'petrol', 'diesel', 'fuel', 'kerosene', 'toxic', 'corrosive',
          'hazardous', 'hazmat', 'mercury', 'ammonia', 'biohazard', 'radioactive',
          'unknown (?:liquid|substance|powder)', 'white powder', 'fumes', 'gas leak', 'leaking gas',
          '(?:smell|stench|odou?r|whiff|reek) of gas', 'gas (?:smell|odou?r)', 'smells? (?:of )?gas', 'unlabell?ed',
          'unidentified', 'unknown',
          '(?:oily|foaming|bubbling|fuming|smoking|steaming) (?:\w+ )?(?:fluid|liquid|substance)',
          '(?:drums?|barrels?|jerry ?cans?|canisters?|tanks?|ibcs?|vats?) (?:\w+ ){0,2}(?:leak|seep|drip|ooz|spill|pour)\w*',
          '(?:leak|seep|drip|ooz|spill|pour)\w* (?:\w+ ){0,3}(?:from|out of) (?:a|an|the) (?:\w+ )?(?:drums?|barrels?|jerry ?cans?|canisters?|tanks?|ibcs?|vats?)',
          '(?:near|next to|by|beside) (?:the |a |an )?(?:\w+ )?(?:charging (?:station|point|bay|area)|batter(?:y|ies)|transformer|fuse ?box|distribution board|switchboard)',
          '(?:near|next to|onto|into|over) (?:the |a |an )?(?:electrical|outlet|socket|wires?|cables?|power|panel|heater|server|computers?)',
          'live wires?', 'sewage']
spill_reaching_floor:
  note: 'a leak that has reached the floor: a shelf or a bench it came from contains nothing'
  terms: ['(?:running|dripping|pouring|trickling|leaking|seeping|spreading|dribbling|streaming|flowing|spilling) (?:\w+ )?(?:onto|down onto|down to|to|across|over) the (?:\w+ )?(?:floor|ground|tiles|carpet|lino)']
spill_contained:
  terms: ['wet floor sign', 'caution sign', 'warning sign', '(?:safety |traffic |orange |yellow )?cones?',
          '(?:yellow|orange) (?:\w+ )?(?:signs?|boards?|stands?|a-frames?)', 'mops?(?: and (?:a )?buckets?)?', 'mop buckets?',
          '(?:buckets?|jugs?|bottles?|glass(?:es)?|cups?|mugs?|bowls?|tanks?|jerry ?cans?|basins?|troughs?) (?:full )?of (?:water|liquid|juice|milk|soda|coffee|tea|soapy water|oil)',
          'mopp(?:ed|ing)', 'being (?:cleaned|wiped|mopped)', 'clean(?:s|ed|ing)? (?:it )?up', 'wip(?:e|es|ed|ing)',
          'janitor', 'cleaner', 'custodian',
          'on (?:a|the) (?:\w+ )?(?:table|desk|counter|countertop|tray|saucer|plate|workbench|shelf|worktop|work surface|benchtop|sideboard|dresser|draining board|tablecloth|table cloth|napkin|placemat|tray)',
          '(?:around|round|beside|by) (?:a |the )?(?:swimming |paddling )?pool', 'pool ?side', 'pool deck', 'swimmers?',
          'drip trays?', 'spill kits?', 'bund(?:ed)?', 'catch trays?', 'absorbent (?:pads?|granules|mats?)',
          'spill mats?', 'in (?:a|the) (?:sink|tub|bathtub|shower|tray|bucket|basin|drain)', 'small', 'tiny',
          'few drops', 'drop of', 'dried', 'a little', 'towel', 'absorbent', 'roped off', 'cordoned off', 'taped off']

# --- obstruction -----------------------------------------------------------------------------------------
obstructing:
  terms: ['in the middle of (?:the|a) (?:\w+ )?(?:loading (?:dock|bay)|warehouse aisle|goods yard)', 'block(?:ed|ing)', 'blocks (?:the|a|an|access|entry|off|our|your|his|her|their|traffic|exit|way)',
          'obstruct(?:s|ed|ing|ion)?', 'barricad(?:e|es|ed|ing)', 'in the way', 'clutter(?:ed)?',
          'piled (?:up |high )?(?:in front of|against|across)', 'stacked (?:up |high )?(?:in front of|against|across)',
          'in front of (?:the |an? )?(?:emergency |fire )?(?:exit|door|doorway|stairs|stairwell|staircase|escape)',
          'trip(?:ping)? hazards?',
          'across the (?:\w+ ){0,3}(?:floor|threshold|walkway|hallway|corridor|aisle|path|pathway|doorway|stairs|stairway|staircase|landing|steps|entrance|exit|passage|ramp|sidewalk|footpath|doors?|fire doors?|gates?)',
          'chained (?:across|shut|closed)',
          '(?:lying|left|placed|lies|laid|stretched|strewn|spread|parked|propped|dumped|piled|stacked|sprawled|scattered|fallen|thrown|tipped|sitting|standing) (?:across|over|against|in front of|in the middle of|blocking) (?:the |a )?(?:\w+ ){0,2}(?:walkway|hallway|corridor|aisle|path|pathway|doorway|stairs|footbridge|bridge|footpath|road|lane|track|pavement|sidewalk|cycle path|driveway|escalators?|travelators?|towpath|promenade|boardwalk|pier|jetty|bottom of the (?:stairs|escalator)|top of the (?:stairs|escalator)|stairway|staircase|landing|steps|entrance|exit|emergency exit|fire exit|fire doors?|doors?|passage|ramp|escape route|elevators?|lifts?|gates?|exits)',
          '(?:cables?|cords?|wires?|hoses?) (?:\w+ )?(?:across|over|strewn|running across|on the floor)',
          '(?:left|parked|abandoned|dumped|lying|stopped|standing|sitting) (?:\w+ ){0,3}in (?:the|a) (?:\w+ )?(?:driving|traffic|fire|bus|cycle|bike|forklift|loading|vehicle|drive|through) lanes?',
          '(?:lying|left|placed|lies|parked|dumped|fallen|tipped|standing|sitting|stuck) (?:\w+ ){0,4}at the (?:top|bottom|foot|head|end) of (?:the |an? )?(?:\w+ )?(?:escalators?|travelators?|stairs|staircase|steps|ramp)',
          'chained (?:shut|closed)', 'padlocked', 'locked (?:emergency|fire) (?:exit|door)', 'wedged', 'jammed',
          'left in the (?:middle|way)',
          'in the middle of (?:the|a) (?:\w+ )?(?:hallway|corridor|aisle|walkway|floor|path|stairs|stairway|staircase|landing|doorway|passage|entrance|exit|road|gangway|footpath)',
          'fallen (?:tree|shelf|shelves|shelving|rack|ladder|furniture|cabinet|sign|ceiling tiles?|branch|boxes|pallet)',
          'debris', 'rubble', 'caved in', 'narrow(?:ed|s|ing)', 'impassable', 'can(?:no|'')t (?:get|pass) through',
          'can(?:no|'')t (?:get|squeeze|fit) (?:past|by|round|around|through)',
          'no (?:way|room) (?:through|to pass|past)', '(?:two|three|four) abreast',
          '(?:wheelchairs?|prams?|buggy|buggies|pushchairs?|mobility scooters?)(?: users?)? (?:\w+ )?(?:stuck|can''?t get (?:past|through|by))',
          '(?:ladders?|poles?|planks?|boards?|pipes?|cables?|hoses?|boxes|chairs?|tables?|trolleys?|pallets?) (?:\w+ ){0,2}(?:lying|laying|lies|lay|left|sprawled) (?:on|across|in) the (?:\w+ ){0,3}(?:floor|hallway|corridor|walkway|stairs|path|aisle)',
          '(?<!neatly )(?<!tidily )(?:piled|stacked|heaped|left|dumped|strewn|parked) (?:up )?(?:in|along|on|across) (?:the|a) (?:\w+ )?(?:aisle|gangway|walkway|corridor|hallway|stairs|stairway|staircase|doorway|passage|exit|landing|fire exit)',
          '(?:hallway|corridor|aisle|walkway|stairwell|stairs|doorway|passage|landing|exit|gangway)s? (?:is |are )?(?:full of|filled with|crammed with|packed with|cluttered with|blocked by|piled with|stacked with|heaped with)(?! people)',
          'strewn', 'scattered', 'loose (?:cables?|cords?|boards?|tiles?)', 'hole in the floor',
          'open (?:manhole|trapdoor|hatch|pit)', 'missing (?:floor tiles?|step|railing|handrail)',
          'broken (?:step|stairs|railing|handrail|floor)']
escape_route:
  terms: ['exits?', 'emergency exits?', 'fire exits?', 'fire doors?', 'escape routes?', 'evacuation routes?',
          'stair(?:s|well|wells|case|cases|way)?', 'doorways?', 'doors?', 'corridors?', 'hallways?', 'aisles?',
          'walkways?', 'escalators?', 'travelators?', 'passage(?:way)?s?', 'entrances?', 'gates?', 'ramps?', 'elevator', 'lift', 'exit signs?',
          'path(?:way)?s?', 'electrical (?:panels?|cabinets?|boards?)', 'fuse ?box(?:es)?', 'distribution boards?',
          'switchboards?', 'breaker (?:panels?|box(?:es)?)', 'fire extinguishers?', 'fire hose reels?', 'call points?',
          'eye ?wash stations?', 'sprinkler valves?', 'defibrillators?']
structural:
  terms: ['ceiling (?:has )?(?:collaps\w*|caved in|fell|fallen|falling)',
          'collaps(?:ed|ing) (?:ceiling|wall|roof|floor|scaffold(?:ing)?|structure|building|stairs|staircase|balcony)',
          '(?:wall|roof|scaffold(?:ing)?|balcony|structure|building|floor|stairs|staircase) (?:has )?(?:collaps\w*|caved in|gave way|crumbl\w*)',
          'caved in', 'gaping hole', 'structural (?:damage|failure)', 'crack(?:s|ed)? in the (?:wall|ceiling|floor)',
          'sinkhole', 'dangling (?:wires?|cables?|beam)',
          'sagg(?:ing|ed|s) (?:\w+ )?(?:ceiling|beams?|roof|floor|joists?|shelf|shelves)',
          '(?:ceiling|beams?|roof|wall|pillar|column|joists?|supports?|balcony|stairs?) (?:\w+ ){0,2}(?:is |are )?(?:sagging|cracking|buckling|bowing|crumbling|collapsing|giving way|about to fall)',
          'cracked (?:\w+ )?(?:ceiling|beams?|wall|pillar|column|support|joists?|foundation)',
          '(?:wires?|cables?) (?:\w+ ){0,2}(?:hanging|dangling) (?:from|down|over|low)',
          'hanging (?:wires?|beam|ceiling)', 'live wires?', 'exposed wir(?:es|ing)',
          'falling (?:debris|objects|tiles|bricks)', 'about to (?:topple|fall|collapse|tip over|give way|come down)',
          '(?:leaning|teetering|wobbling|swaying|tilting) (?:\w+ ){0,3}(?:about to|precariously|dangerously)',
          'precarious(?:ly)?',
          'unstable (?:stack|pile|shel(?:f|ves|ving)|load|scaffold(?:ing)?|wall|structure|tower)',
          'open (?:manhole|pit|shaft|elevator shaft)',
          '(?:ceilings?|roofs?|walls?|floors?|beams?|girders?|joists?|pillars?|columns?|rack(?:s|ing)?|racking units?|shel(?:f|ves|ving)(?: units?)?|scaffold(?:ing)?|handrails?|railings?|balustrades?|banisters?|stairs|staircases?|balcon(?:y|ies)|plaster(?:board)?|ceiling (?:panels?|tiles?)|supports?|struts?) (?:\w+ ){0,2}(?:has |have |had |is |are )?(?:buckl\w*|come down|came down|coming down|caved? in|given way|gave way|giving way|come away|came away|coming away|pulled away|fell in|fallen in|split|snapped|crack(?:ed|ing)|bent|bowed|subsid\w*)',
          '(?:leaning|tilting|listing) (?:\w+ ){0,2}(?:into|over|across) the (?:aisle|walkway|corridor|path|gangway|passage)',
          'plaster (?:everywhere|all over|falling|coming down)', 'fallen plaster']

# --- unattended items ------------------------------------------------------------------------------------
item:
  terms: ['bags?', 'backpacks?', 'rucksacks?', 'suitcases?', 'luggage', 'baggage', 'packages?', 'parcels?',
          'pushchairs?', 'prams?', 'buggy', 'buggies', 'strollers?', 'boxe?s?(?! ?cutters?)', 'briefcases?',
          'duffel(?: bag)?s?', 'duffle(?: bag)?s?', 'purses?', 'handbags?', 'cases?', 'trolley (?:bag|case)s?',
          'cartons?', 'sacks?', 'containers?', 'holdalls?', 'totes?', 'tote bags?', 'shopping bags?', 'carrier bags?',
          'laptop bags?', 'satchels?', 'bundles?', 'cooler']
unattended:
  terms: ['unattended', 'left alone', 'left behind', 'abandon(?:ed)?', 'ownerless', 'no owner',
          'without (?:an? |its |any )?owner',
          '(?:nobody|no one|no-one) (?:\w+ ){0,2}(?:around|nearby|near it|in sight|with it|claim\w*|watching|came back|come back|returned|collected|owns)',
          'unclaimed', 'forgotten',
          'left (?:\w+ )?(?:on|under|in|by|at|near|beside|next to|against|outside|inside|behind|unattended|there)',
          'left (?:a|an|the|his|her|their|some|this|that) (?:\w+ ){0,2}(?:bags?|backpacks?|rucksacks?|suitcases?|luggage|packages?|parcels?|boxe?s?|briefcases?|duffel|duffle|purses?|handbags?|cases?|cartons?|sacks?|containers?)',
          '{{item}} (?:that is |which is |is |left |sitting |lying |standing )?(?:alone|by itself|on its own)',
          'with no (?:one|people|person|owner|passengers|travell?ers|shoppers)(?: (?:around|nearby|in sight|near it))?', 'no (?:people|one) (?:around|nearby|in sight)',
          'walk(?:s|ed|ing)? (?:off|away)', 'sitting alone', 'lying alone', 'by itself', 'on its own', 'all alone',
          'unaccompanied', 'stray', 'lone (?:bag|backpack|suitcase|package|parcel|box|briefcase)', 'mysterious',
          'suspicious', '(?:nobody|no one|no-one|noone) (?:\w+ ){0,3}(?:it|them|around|about|nearby|close by)\b',
          'nowhere to be seen', '(?:owner|owners) (?:\w+ ){0,2}(?:not|nowhere|gone|absent|missing)',
          'no sign of (?:an? |the |its )?owner', 'for hours', 'all day',
          'since (?:this morning|last night|yesterday)']
ownerless_strong:
  terms: ['(?:nobody|no one|no-one) (?:\w+ )?claim\w*', 'nowhere to be seen', 'no sign of (?:an? |the |its )?owner',
          'abandon(?:ed)?', 'unclaimed', 'for hours', 'all day', 'since (?:this morning|last night|yesterday)',
          '(?:owner|owners) (?:\w+ ){0,2}(?:not|nowhere|gone|absent|missing)', 'suspicious']
item_suspicious:
  terms: ['taped', 'wrapped in (?:brown )?(?:tape|packing tape)', 'suspicious', 'wires?', 'ticking', 'beeping', 'leak(?:s|ing)', 'smoking',
          'strange (?:smell|odou?r|noise|sound)', 'taped (?:up|shut)', 'duct tape', 'powder', 'hidden', 'concealed',
          'tucked (?:behind|under)', 'protruding', 'timer', 'battery pack', 'oily stains?']
item_benign:
  terms: ['lost and found', 'lost property', 'reception desk', 'cloakroom', 'coat check', 'locker', 'luggage rack',
          'baggage claim', 'carousel', 'conveyor', 'owner (?:nearby|returns|standing)']
contained_debris:
  note: 'Debris inside a container ("a skip full of rubble") is waste, not a blocked route or a failing wall.'
  regex: '\b(?:dumpsters?|bins?|skips?|containers?|trailers?|trucks?|wheelbarrows?) (?:full of|filled with|loaded with|of)\b'

# --- trash -----------------------------------------------------------------------------------------------
trash:
  terms: ['trash', 'garbage', 'rubbish', 'litter(?:ed|ing)?', 'waste', 'junk', 'refuse', 'bins?', 'dumpsters?',
          'wastebaskets?', 'waste ?paper baskets?', 'trash ?cans?', 'garbage ?cans?', 'garbage bags?', 'trash bags?',
          'bin bags?', 'bin liners?', 'recycl(?:ing|ables|e|ed)', 'empty (?:bottles|cans|boxes|cups|wrappers)',
          'wrappers?', 'crumpled (?:paper|papers|cans|cups)', 'cigarette butts?', 'food (?:waste|scraps|leftovers)',
          'leftovers', 'scraps', 'soda cans?', 'beer cans?', 'plastic bottles?', 'takeaway (?:boxes|containers|cups)',
          'take-out (?:boxes|containers|cups)', 'paper cups?', 'compost', 'dirty dishes', 'mess', 'messy',
          'crisp packets?', 'chip packets?', 'fly-?tipp\w*', 'black bin bags?',
          '(?:builder''?s |rubbish |waste )?skips?(?= full| of| bin|$)', 'offcuts']
tool_gun:
  note: 'Tools and toys named "... gun" that fire no bullets.'
  regex: '\b(?:glue|nail|staple|heat|spray|paint|caulk(?:ing)?|grease|rivet|massage|radar|speed|label|price|soldering|foam|bubble|water|squirt|dart|nerf|toy|cap|tattoo|barcode|scan(?:ner|ning)?|temperature|thermometer|air|blow|glitter|confetti|hot glue|grout|sealant|silicone|bolt|captive[- ]bolt|staple|tranquill?iser|tranquilizer|dart)[- ](?:guns?|pistols?)\b'
liquid:
  terms: ['water', 'liquid', 'fluid', 'coffee', 'tea', 'juice', 'milk', 'soda', 'cola', 'oil', 'wine', 'beer',
          'drinks?', 'paint', 'chemicals?', 'acid', 'bleach', 'fuel', 'gasoline', 'petrol', 'diesel', 'syrup',
          'sauce', 'soup', 'yogurt', 'smoothie', 'puddles?', 'wet', 'slippery', 'slick', 'leak(?:s|ed|ing|y)?',
          'drip(?:s|ped|ping)', 'flood(?:s|ed|ing)?', 'ice', 'icy', 'grease', 'soap', 'detergent', 'shampoo', 'vomit',
          'urine', 'blood', 'honey', 'spilt', 'sludge', 'mud', 'slime', 'cleaning (?:fluid|solution)']
fallen_object:
  note: 'Objects that fall or collapse: "a fallen shelf" is an obstruction, not a person down.'
  regex: '\b(?:fallen|fell|collapsed|toppled|knocked[- ]over|tipped[- ]over|falling)\s+(?:\w+\s+)?(?:shel(?:f|ves|ving)|trees?|branch(?:es)?|signs?|ladders?|box(?:es)?|chairs?|tables?|tiles?|debris|bottles?|glass(?:es)?|leaves|books?|items|racks?|cabinets?|poles?|walls?|ceilings?|scaffold(?:ing)?|tents?|stacks?|piles?|pallets?|crates?|bins?|furniture|lamps?|displays?|bikes?|bicycles?|scooters?|statues?|umbrellas?|plants?|pots?|cones?|barriers?|fences?|panels?|roofs?|structures?|buildings?|beams?|objects?|things|stuff|papers?|cups?|vases?|frames?|pictures?|mirrors?|monitors?|tvs?|computers?|printers?|trash ?cans?|carts?)\b|\b(?:shel(?:f|ves|ving)|tree|branch|sign|ladder|box(?:es)?|chair|table|rack|cabinet|pole|wall|ceiling|scaffold(?:ing)?|tent|stack|pile|pallet|crates?|bin|furniture|lamp|display|bike|bicycle|statue|roof|structure|building|beam|books?|tiles?|boxes)\s+(?:that\s+)?(?:has\s+|had\s+|have\s+)?(?:fallen|fell|collapsed|toppled|tipped over|knocked over|caved in|gave way|come down|came down|blown down|blew down|brought down)\b'
fall_risk:
  note: 'A person at risk of falling from a height (checked near a person word, so wires "dangling" do not count).'
  terms: ['on the (?:railway |train |tram |subway |metro )?(?:tracks|rails|railway line)', 'dangl(?:e|es|ed|ing) (?:from|off|over)',
          'hang(?:s|ing)? (?:from|off|over|onto|on to) (?:a |the )?(?:\w+ )?(?:railing|ledge|balcony|edge|window|windowsill|bridge|roof|cliff|gutter|scaffold(?:ing)?)',
          '(?:on|over|off|at) the (?:very )?(?:edge|ledge) of (?:a |the )?(?:\w+ )?(?:roof|balcony|bridge|building|platform|cliff|window)',
          'about to (?:fall|jump)', 'threaten(?:s|ed|ing)? to jump', '(?:going|wants|trying|try|tries) to jump',
          'jump(?:s|ing)? (?:off|from) (?:a |the )?(?:\w+ )?(?:roof|bridge|ledge|balcony|building|window|deck|tower)',
          'suicid\w*',
          'climb(?:s|ed|ing)? (?:over|onto|on) (?:a |the )?(?:\w+ )?(?:railing|balcony|fence|ledge|barrier|parapet|window ?sill)',
          'lean(?:s|ing)? (?:out|over) (?:of )?(?:a |the )?(?:\w+ )?(?:window|railing|balcony|edge)',
          'standing on (?:a |the )?(?:\w+ )?(?:ledge|railing|parapet|roof edge|window ?sill)']
stillness:
  note: 'Stillness: alarming on a floor, ordinary in a bed.'
  terms: ['motionless', 'not moving', 'unmoving', 'lifeless', 'limp', 'not responding', 'unresponsive',
          'not reacting', 'out cold', 'won''?t wake(?: up)?', 'eyes (?:closed|shut) and (?:still|not moving)']
routine_blood:
  note: 'Routine medicine and idioms with "blood" in them: not an injury.'
  regex: '\b(?:draw(?:s|ing|n)?|taking|takes?|took|giv(?:e|es|ing)|donat\w*|test(?:s|ing)?) (?:a |some )?blood\b|\bblood (?:tests?|samples?|pressure|donations?|drive|bank|bags?|oranges?|moon|type|sugar|work|draw)\b|\bblood(?:ied|y|-stained|stained)? (?:dressings?|bandages?|gauze|swabs?|gloves|tissues?|sheets|linen|waste|wipes)\b'
minor_injury:
  note: 'Small injuries: a plaster and a check, Medium at most.'
  regex: '\b(?:bleeding|grazed|scraped|scuffed|cut|skinned|bloody) (?:(?:his|her|their|a) )?(?:knee|knees|finger|fingers|hand|nose|lip|elbow|elbows|shin|toe|thumb|palm|chin)\b|\bnose ?bleed\b|\bpaper cut\b'
mobility_fall:
  note: 'Mobility aids that have tipped: their user is down.'
  terms: ['(?:overturned|tipped(?:[- ]over)?|toppled|capsized|upturned) (?:\w+ )?(?:wheelchair|walker|walking frame|mobility scooter|stroller|pram|crutches)',
          '(?:wheelchair|walker|mobility scooter|stroller|pram) (?:has )?(?:overturned|tipped over|toppled)',
          '(?:wheelchair|walker|walking frame|mobility scooter|crutches|walking stick|zimmer frame) (?:\w+ )?(?:on top of|across|over|pinning) (?:him|her|them)',
          '(?:thrown|fell|fallen|tipped|slid|slipped) (?:out of|from|off) (?:a |the |his |her |their )?(?:wheelchair|bed|chair|stroller|pram|bike|bicycle|stretcher|gurney)']
animal_names:
  note: 'Working animals whose names contain people words ("guard dog" is not a guard).'
  regex: '\b(?:guard|police|sniffer|service|guide|therapy|security|rescue) (?=(?:dog|horse|cat)s?\b)'

# --- detector cues (what changes a hazard's meaning) -----------------------------------------------------
toy_blade:
  regex: '\b(?:butter|plastic|toy|rubber|wooden|foam|fake|prop|safety|cardboard|inflatable)\s+(?:\w+\s+)?(?:knife|knives|scissors|swords?|daggers?|blades?|axes?)'
sport:
  terms: ['back ?yards?', 'back gardens?', 'gardens?', '(?<!car )parks?', 'beach', 'fields?', '(?:chop|split|cut)\w* (?:\w+ )?(?:wood|logs|firewood|kindling)', 'firewood', 'plumbers?', 'fixing', 'repairing', 'under (?:a|the) sink', 'balls?', 'game', 'match', 'pitch', 'batting', 'practice', 'cricket', 'softball', 'golf', 'hockey',
          'tennis',
          '(?:baseball|football|soccer|hockey|tennis|cricket|rugby) (?:players?|field|game|practice|diamond|pitch)',
          'team', 'league', 'tournament', 'drum(?:s|mer|ming)?', 'nails? into', 'piñata', 'pinata', 'gym(?:nasium)?',
          'batting cages?', 'nets', 'training', 'practis\w*', 'sports hall', 'coach(?:ing)?']
at_people:
  terms: ['at (?:someone|somebody|people|a person|a man|a woman|him|her|them|others|the crowd|staff|a child|another|other)',
          'toward(?:s)? (?:someone|somebody|people|a person|him|her|them|others)',
          '(?:hit|hits|hitting|beat|beats|beating|attack\w*|threaten\w*|chas\w*) (?:him|her|them|someone|somebody|people|a man|a woman|a boy|a girl|another|other)',
          'backing (?:off|away)', 'cower\w*']
carried_blunt:
  terms: ['(?:baseball |cricket |wooden |metal |aluminium |aluminum |softball )?bats?', 'crowbars?', 'sledge ?hammers?', 'axes?', 'hatchets?',
          'metal (?:pipes?|bars?)', 'iron bars?', 'lead pipes?', 'machetes?', 'clubs?', 'truncheons?']
concealed:
  terms: ['hid(?:es|ing|den)', 'hide', 'conceal(?:s|ed|ing)?', 'up (?:his|her|their) sleeves?',
          '(?:in|into|under) (?:his|her|their) (?:waistband|jacket|coat|hoodie|sleeve|sock|boot)',
          'tucked (?:into|in|under|behind)', 'slipp(?:ed|ing) (?:it )?into (?:his|her|their) pocket']
blade:
  terms: ['knife', 'knives', 'daggers?', 'cleavers?', 'box ?cutters?', 'switchblades?']
child:
  terms: ['toddlers?', 'child(?:ren)?', 'kids?', 'bab(?:y|ies)', 'infants?', 'boy', 'girl']
reaching:
  terms: ['(?:next to|beside|near|by|close to) (?:a |the )?(?:\w+ )?(?:toddlers?|child(?:ren)?|kids?|bab(?:y|ies)|infants?)', '(?:play|crawl|climb|toddl|wander)\w* (?:\w+ ){0,5}(?:near|beside|next to|by|around|close to) (?:a|an|the|some)', 'reach(?:es|ed|ing)', 'grab(?:s|bed|bing)', 'play(?:s|ed|ing) with', 'holding', 'touch(?:es|ed|ing)',
          'climb(?:s|ed|ing)', 'within reach', '(?:right |just )?(?:next to|beside|by|near|around) (?:it|them)\b']
helped_up:
  note: 'someone already being helped to their feet or out of a chair: a carer at work, not a casualty'
  terms: ['(?:help|assist|support|guid|steady|steadi|lift|eas)\w* (?:\w+ ){0,4}(?:up|to (?:his|her|their) feet|(?:to )?stand(?: up)?|(?:to )?get up|out of (?:a |the |his |her |their )?(?:bed|chair|armchair|wheelchair|bath))',
          'being helped (?:up|to (?:his|her|their) feet|to stand)', 'sit-to-stand', 'transfer(?:ring)? (?:him|her|them|a patient|a resident) (?:from|to|into|out of)']
down_medium_only:
  terms: ['sleeping', 'asleep', 'napping', 'still', 'curled up', 'on (?:his|her|their) back']
storey:
  regex: '\b(on|to|from|at) the (first|second|third|fourth|fifth|sixth|seventh|eighth|ninth|tenth|top|upper|lower|ground|next|same|\d+(?:st|nd|rd|th)?) floor\b'
captioner_frame:
  note: 'How captioners open a sentence about a camera frame ("a blurry photo of ...", "arafed man ..."): that the frame is a photo says nothing about the scene, so it must not read as "a photo of a gun".'
  regex: '(?:^|(?<=[.;|] ))(?:there (?:is|are) )?(?:an? |the )?(?:(?:blurry|blurred|grainy|dark|black and white|close[- ]up|low[- ]quality|cctv|security camera|overhead|wide[- ]angle|fuzzy) )*(?:photo|picture|image|photograph|shot|view|still|screenshot|snapshot|frame|footage|close[- ]up) (?:of|showing|from) |\bara(?:f|ff)(?:e|ed)\b ?'
needle_only:
  regex: '\b(?:needles?|syringes?|cannulas?|lancets?)\b'
medical_use:
  terms: ['phlebotom\w*', 'nurses?', 'doctors?', 'injection', 'inject(?:s|ed|ing)', 'vaccin\w*', 'drawing blood',
          'blood tests?', 'sharps (?:bins?|containers?|box(?:es)?)', 'insulin', 'cannula',
          'into (?:a|the|his|her) (?:patient''?s?|arm|forearm|vein)', 'clinic', 'blood samples?', 'tourniquets?',
          'hcas?', 'phlebotomy', 'in (?:a|the|his|her) (?:patient''?s? )?(?:arm|forearm|vein|hand)', 'paramedics?']
discarded:
  terms: ['in the sand', 'on the beach', 'in (?:a|the) (?:playground|park|sandpit|sandbox)', 'discarded', 'used (?:needle|syringe)s?', 'dropped', 'abandoned', 'on the (?:\w+ )?(?:floor|ground)',
          'on (?:a|the) (?:bench|seat|pavement|sidewalk|grass)', 'in the (?:sandpit|sandbox|grass|toilets?)',
          'lying (?:around|about)', 'poking out', 'sticking out', 'overfill\w*', 'overflowing', 'spilling out']
lying:
  terms: ['lying', 'laying']
on_floor:
  terms: ['on the (?:\w+ )?(?:floor|ground|pavement|sidewalk|tiles|stairs|road|carpet)']
overflowing_bin:
  regex: '\boverflow\w* (?:\w+ )?(?:bins?|skips?|dumpsters?|trash ?cans?|rubbish|waste|litter)'
rain_outdoors:
  regex: '\brain(?:water| water|fall|y)?\b'
outdoors:
  regex: '\b(?:open[- ]air|outdoors?|outside|in the street|on the (?:street|road|pavement|sidewalk)|tarmac|car boot|after (?:a|the) (?:shower|rain|storm)|market|field|grass|promenade|beach|towpath|quad|pitch|(?:open|outdoor|surface|uncovered) (?:car park|parking lot)|parking lot|playground|in the park)\b'
on_a_seat:
  regex: '\b(?:on|down|over|across) (?:a|the) (?:\w+ )?(?:bench|seat|picnic table|table)\b'
no_sign:
  regex: '\b(?:no|without|missing|not a|no sign of a|nobody has put out a) (?:a |any )?(?:wet[- ]floor |warning |caution |safety )?(?:signs?|cones?|barriers?)\b|\bnot (?:been )?(?:cleaned|mopped|signposted)\b|\bnobody (?:is )?(?:cleaning|mopping)\b'
drifting:
  regex: '\b(?:smoke|fog|mist|haze|light|lights|shadows?|sunlight|music|sound|steam)\s+(?:\w+\s+){0,2}(?:drifting|spreading|moving|rolling|shining|falling|dancing|sweeping|playing|swirling)\s+across\b'
placed_in_way:
  terms: ['block(?:ed|ing|s)?', 'obstruct\w*', 'barricad\w*', 'in front of', 'against', 'piled', 'stacked', 'wedged',
          'jammed', 'across the (?:\w+ )?(?:doorway|exit|stairs|door)']
heavy:
  terms: ['shel(?:f|ves|ving)', 'racks?', 'cabinets?', 'trees?', 'branch(?:es)?', 'scaffold(?:ing)?', 'ladders?',
          'pallets?', 'furniture', 'beams?', 'ceilings?', 'walls?', 'signs?', 'stacks?', 'piles?', 'crates?',
          'displays?', 'poles?', 'barriers?', 'fences?', 'panels?', 'lamps?', 'statues?', 'vending machines?',
          'bookcases?', 'tables?']
alarm_sounding:
  terms: ['(?:fire|smoke) alarms? (?:is |are )?(?:going off|ringing|blaring|sounding|beeping|shrieking|activated|triggered|wailing)']
drill:
  terms: ['drills?', 'test(?:s|ing)?']
depicted_fire:
  terms: ['posters?', 'pictures? of', 'photos? of', 'photographs? of', 'paintings?', 'drawings?',
          'on (?:a|the) (?:screen|tv|television|monitor|billboard|poster)', 'tv', 'television', 'movie', 'film',
          'video games?', 'cartoons?', 'props?', 'fake', 'stage effects?', 'led (?:candles?|flames?)',
          'electric (?:candles?|fire)', 'flame[- ]effect']
person_smoking:
  note: '"a visitor smoking": a cigarette, not a smoking ruin'
  regex: '{{person}}\s+(?:\w+\s+)?(?:is\s+|are\s+|was\s+)?smoking\b(?! (?:wreck|ruin|remains))'
oxygen:
  regex: '\boxygen\b(?! (?:bar|facial|levels? (?:are )?(?:fine|normal)))'
smoking_area:
  regex: '\b(?:designated )?smoking (?:shelter|area|zone|point|section)\b|\boutside\b'
naked_flame:
  terms: ['cigarettes?', 'cigars?', 'smoking', 'lighters?', 'match(?:es)?', 'candles?', 'vap(?:e|es|ing)']
hot_work:
  terms: ['weld(?:er|ers|ing)?', 'grind(?:er|ers|ing)', 'angle grinder', 'cutting torch', 'blacksmith', 'forge',
          'plasma cutter']
real_burning:
  terms: ['onto (?:a |the )?(?:pile of |heap of |stack of )?(?:cardboard|paper|rags|sawdust|boxes|wood shavings|packaging)', 'flames?', 'fire', 'on fire', 'smoke', 'smoky', 'burning', 'ablaze', 'alight', 'caught fire', 'spreading']
stage_smoke:
  terms: ['(?:fog|smoke|haze|mist|bubble) machines?', 'dry ice', 'pyro(?:technics?)?', 'flame effects?',
          'flame (?:cannons?|jets?|projectors?)', 'fire[- ]?(?:breath\w*|danc\w*|juggl\w*|eat\w*|twirl\w*)',
          'stage (?:smoke|fog|haze)', 'theatrical (?:smoke|fog|haze)', 'smoke effects?']
controlled_names:
  terms: ['log fires?', 'hearths?', 'open fireplaces?', 'wood ?burners?', 'log burners?', 'fire grates?', 'inglenook',
          'chimineas?', 'fire bowls?', 'pizza ovens?', 'tandoors?', 'fireplaces?', 'fire ?pits?', 'campfires?',
          'bonfires?', 'fireworks?']
unsafe_ground:
  terms: ['fallen', 'toppled', 'collapsed', 'debris', 'rubble', 'hole in the floor', 'open manhole',
          'broken (?:step|stairs)']
left_side:
  note: '"left" as a direction, not abandonment'
  terms: ['left (?:side|hand|corner|of|to right)']
left_item:
  regex: '{{item}}(?:\s+\w+){0,4}\s+left\b'
item_subject:
  note: 'A captioner names what it sees: a bag as the subject of a caption with no person in it has nobody with it.'
  regex: '^(?:there (?:is|are) )?(?:an?|the|one|two|some|a lone|a single)?\s*(?:[\w''-]+\s+){0,3}?{{item}}(?!\s+of\b)'
baggage:
  terms: ['(?<!bin )(?<!trash )(?<!garbage )(?<!rubbish )(?<!carrier )(?<!plastic )bags?', 'backpacks?', 'rucksacks?',
          'suitcases?', 'luggage', 'baggage', 'holdalls?', 'briefcases?', 'duff(?:el|le)(?: bags?)?', 'handbags?',
          'purses?', 'satchels?', 'laptop bags?', 'parcels?', 'packages?', 'trolley (?:bag|case)s?']
not_luggage:
  terms: ['owners?', 'luggage (?:trolleys?|carts?|racks?)', 'baggage (?:trolleys?|carts?|claim)', 'bags? of',
          'delivery', 'deliveries', 'post ?room', 'mail ?room', 'parcel lockers?', 'her', 'his', 'their', 'my',
          'your', 'our', 'piled', 'heaps?', 'stacks?', 'refuse', 'dumped', 'full of']
shared_public:
  terms: ['{{shared_place_words}}', 'lift', 'elevator', 'street', 'bus stop', 'under (?:a|the) seat']
toy_gun_kind:
  note: 'which "... gun" names are toys (the rest of TOOL_GUN are tools)'
  regex: 'water|squirt|dart|nerf|toy|cap|bubble|foam'
firing_range:
  terms: ['firing range']
replica_threat:
  note: 'a replica used to rob or threaten is still a threat'
  regex: 'robb|hostage|threaten|mask|hold(?:ing|s)? up|demand'
reached_floor:
  note: 'an overflowing bin is a spill only once something reaches the floor'
  regex: '\b(?:floor|ground|puddle|pool|leak\w*)\b'
debris_cleared:
  note: 'sharp debris being dealt with (a spill word like "small" says nothing about a needle)'
  terms: ['wet floor sign', 'caution sign', 'warning sign', '(?:safety |traffic |orange |yellow )?cones?', 'mopp(?:ed|ing)',
          'being (?:cleaned|wiped|mopped|swept|cleared)', 'clean(?:s|ed|ing)? (?:it )?up', 'sweep(?:s|ing)? (?:it )?up',
          'swept up', 'janitor', 'cleaner', 'custodian', 'dustpan', 'broom', 'roped off', 'cordoned off', 'taped off',
          'sharps (?:bins?|containers?|box(?:es)?)']
bladed_tool:
  note: 'blades that are farm, garden and kitchen tools as often as weapons: in a working use they are the sharp_object detector''s'
  terms: ['machetes?', 'sickles?', 'scythes?', 'billhooks?']
tool_work:
  terms: ['chop(?:s|ped|ping)?', 'cut(?:s|ting)?', 'clear(?:s|ed|ing)', 'harvest\w*', 'slash(?:es|ing)? (?:the |through )?(?:brush|undergrowth|weeds|grass|cane|sugar ?cane)',
          'coconuts?', 'sugar ?cane', 'undergrowth', 'brush', 'weeds', 'hedges?', 'crops?', 'farm(?:er|ers|ing)?', 'garden(?:er|ers|ing)?',
          'vendors?', 'market stalls?', 'fruit stand', 'plantation', 'orchard', 'allotment', 'jungle']
smoke_from_cooking:
  note: 'smoke that comes from something made to cook or burn'
  regex: '\b(?:smoke|smoking|smoky|steam)\b(?:\s+\w+){0,3}\s+(?:from|over|above|off|out of)\s+(?:a|an|the|his|her|their)\s+(?:\w+\s+)?(?:barbecues?|bbqs?|grills?|pots?|pans?|woks?|stoves?|hobs?|ovens?|toasters?|griddles?|smokers?|chimneys?|fireplaces?|campfires?|bonfires?|fire ?pits?|braziers?|tandoors?|pizza ovens?|kettles?)\b|\b(?:barbecues?|bbqs?|grills?|smokers?|griddles?|braziers?)\b(?:\s+\w+){0,3}\s+(?:with|and|giving off|sending up|puffing)\s+(?:\w+\s+)?smoke\b'
attended_cooking:
  terms: ['cook(?:s|ing|ed)?', 'chefs?', 'grilling', 'barbecuing', 'flipping', 'stirring', 'frying', 'roasting', 'toasting',
          'picnic', 'party', 'family', 'friends', '(?:man|woman|person|people|someone|dad|mum|mom) (?:\w+ )?(?:at|by|near|beside|next to|tending|standing over) (?:the|a) (?:\w+ )?(?:grill|barbecue|bbq|stove|hob|pot|pan)']
flame_out:
  note: 'flames, not only smoke: a cooking source is no excuse for these'
  terms: ['flames?', 'fire', 'blaze', 'ablaze', 'on fire', 'alight', 'inferno', 'burning', 'engulf\w*', 'out of control',
          'alarm', 'nobody', 'no one', 'unattended', 'left', 'spreading', 'filling', 'filled with', 'billowing', 'pouring', 'thick', 'black']
smoke_dark:
  terms: ['dark', 'gr[ae]y', 'brown', 'dense', 'heavy', 'acrid', 'lots of', 'a lot of', 'clouds? of']
at_rest_surface:
  note: 'a blade put down where tools are kept'
  terms: ['(?:stuck|standing|planted|left) (?:upright )?(?:in|into) (?:a |the )?(?:\w+ ){0,3}(?:bales?|hay|straw|soil|earth|ground|muck heap|manure|compost)', '(?:leaning|propped|standing|hung|hanging) (?:up )?(?:against|on) (?:a |the )?(?:\w+ ){0,2}(?:wall|fence|rack|shed|barn wall|post|hook|pegboard)', 'on (?:a|the) (?:\w+ ){0,2}(?:table|bench|workbench|shelf|rack|counter|desk|tray|hook|wall|board|pegboard|tool ?board|cart|trolley|toolbox)', 'in (?:a|the) (?:\w+ )?(?:toolbox|tool ?bag|tool ?chest|drawer|rack)']
fire_in_its_place:
  note: '"a fireplace with a fire": the fire is where it is meant to burn'
  regex: '\b(?:{{controlled_names}}|grills?|barbecues?|bbqs?|stoves?|ovens?|braziers?|candles?|lanterns?|kilns?|furnaces?)\s+(?:\w+\s+){0,2}(?:with|and|has|holding|containing|full of)\s+(?:a\s+|the\s+|some\s+)?(?:\w+\s+)?(?:fire|flames?|logs?|embers|coals?)\b'
fire_escaping:
  note: 'what says a fire has left its place'
  terms: ['spread\w*', 'out of control', 'engulf\w*', 'onto', 'caught', 'catch(?:es|ing)? fire', 'alarms?', 'filling', 'filled',
          'billowing', 'pouring', 'rugs?', 'carpets?', 'curtains?', 'unattended', 'nobody', 'no one', 'sparks? (?:on|onto|landing)',
          'leaping out', 'coming out']
