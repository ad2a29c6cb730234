# Situations: hazards that live in how two word families combine (a structure + a failure verb).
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


# --- structures that fail --------------------------------------------------------------------------------
structure:
  nouns: ['ceiling', 'roof', 'wall', 'floor', 'deck', 'decking', 'balcony', 'canopy', 'awning', 'mezzanine',
          'walkway', 'footbridge', 'bridge', 'staircase', 'stairway', 'landing', 'railing', 'balustrade', 'handrail',
          'banister', 'scaffold', 'scaffolding', 'scaffold tower', 'racking', 'rack', 'shelving', 'shelving unit',
          'shelf unit', 'beam', 'girder', 'joist', 'rafter', 'pillar', 'column', 'lintel', 'chimney', 'facade',
          'façade', 'cladding', 'masonry', 'brickwork', 'plasterboard', 'drywall', 'ceiling tile', 'ceiling panel',
          'skylight', 'partition', 'mast', 'pylon', 'crane', 'gantry', 'grandstand', 'bleachers', 'foundation',
          'retaining wall', 'parapet', 'archway', 'overhang', 'soffit', 'light fitting', 'light fixture',
          'chandelier', 'signboard', 'billboard', 'hoarding', 'lamp post', 'lamppost', 'bookcase', 'wardrobe',
          'vending machine', 'stack', 'pile', 'load', 'slab', 'ground', 'pavement', 'road surface', 'car park',
          'parking deck', 'upper deck', 'ramp', 'glass panel', 'window pane', 'pane', 'glazing', 'roof panel',
          'structure', 'building', 'stairs', 'steps', 'fence', 'gate', 'marquee', 'tent', 'hoist', 'lift shaft',
          'elevator shaft', 'pallet racking', 'shelves']
  words: ['shelves']
failing:
  verbs: ['collapse', 'cave in', 'give way', 'crumble', 'sink', 'subside', 'buckle', 'topple', 'tip over',
          'come down', 'come crashing down', 'come away', 'break away', 'break off', 'snap', 'shear', 'detach',
          'rip away', 'peel away', 'wobble', 'sway', 'teeter', 'totter', 'shudder', 'lurch', 'keel over',
          'disintegrate', 'fall in', 'fall away', 'bulge', 'fracture', 'splinter']
  words: ['about to collapse', 'about to fall', 'about to give', 'about to go', 'about to come down',
          'on the verge of collapse', 'hanging by a thread', 'hanging loose', 'swinging loose', 'dangling',
          'hanging down', 'coming loose', 'come loose', 'came loose', 'unstable', 'unsafe', 'precarious',
          'precariously', 'dangerously', 'wobbly', 'rickety', 'gave way', 'caved in', 'has gone', 'have gone',
          'ready to fall', 'bent out of shape', 'sunk', 'sunken', 'in danger of collapse', 'in danger of collapsing',
          'structurally unsound', 'split open', 'torn away']
  finite: true
damaged:
  verbs: ['crack', 'lean', 'tilt', 'sag', 'warp', 'rot', 'corrode', 'loosen']
  words: ['cracked', 'cracks', 'loose', 'damaged', 'missing', 'broken', 'rusted through', 'rotten', 'holed', 'warped',
          'hole in', 'gap in', 'gaps in', 'uneven', 'lifted', 'bulging', 'bowed', 'buckled', 'split']
  finite: true
damaged_adj:
  note: 'before the noun: "a cracked beam", "loose railing"'
  words: ['cracked', 'loose', 'damaged', 'missing', 'broken', 'rotten', 'warped', 'bulging', 'bowed', 'buckled',
          'sagging', 'crumbling', 'collapsing', 'collapsed', 'wobbly', 'rickety', 'unstable', 'teetering', 'tilting',
          'split']
natural_sway:
  words: ['breeze', 'gently', 'in the wind', 'softly', 'decorative', 'mobile', 'bunting', 'flags']
managed:
  words: ['cordoned off', 'taped off', 'roped off', 'fenced off', 'barriered off', 'closed off', 'being repaired',
          'under repair', 'being fixed', 'repair crew', 'engineers inspecting', 'demolition', 'demolished',
          'being demolished', 'being dismantled', 'dismantling', 'being taken down', 'construction crew',
          'sealed off']
still:
  words: ['sturdy', 'stable', 'secure', 'intact', 'undamaged', 'solid', 'new', 'freshly']
badly:
  regex: '\b(?:badly|dangerously|severely|alarmingly|heavily|seriously|visibly|ominously|massively|about to|more and more|getting worse|spreading|gale|storm|high winds?|strong winds?|(?:walking|standing|people|queue) (?:\w+ )?(?:underneath|beneath|below))\b'

# --- material coming down --------------------------------------------------------------------------------
material:
  note: 'building fabric: coming down at all is a hazard'
  nouns: ['glass', 'debris', 'masonry', 'brick', 'tile', 'roof tile', 'slate', 'plaster', 'concrete', 'rubble',
          'rock', 'stone', 'chunk', 'fragment', 'shard', 'icicle', 'panel', 'cladding', 'beam', 'pipe', 'sheet metal',
          'plank', 'scaffold pole', 'scaffold board', 'mortar', 'render', 'stucco', 'insulation', 'ceiling tile',
          'grille', 'vent cover', 'cable tray', 'ceiling panel', 'roof panel', 'brickwork', 'glazing', 'pane']
  words: ['bits', 'pieces', 'chunks', 'glass']
load:
  note: 'ordinary things: a hazard when they come down from a height'
  nouns: ['box', 'crate', 'pallet', 'load', 'tool', 'object', 'shelf', 'sign', 'branch', 'bucket', 'cargo', 'barrel',
          'drum']
  words: ['stock', 'goods', 'stuff', 'things']
coming_down:
  verbs: ['rain down', 'shower down', 'crash down', 'plummet', 'tumble', 'come down', 'come loose', 'come away',
          'break off', 'fly off', 'peel off', 'peel away', 'blow off', 'slide off', 'slip off', 'drop from',
          'dislodge']
  words: ['falling', 'about to fall', 'fell from', 'fell off', 'fell', 'fallen', 'dropped from', 'came down from',
          'dropping from', 'dropping off', 'dropping down']
not_material:
  words: ['leaves', 'snow', 'snowflakes', 'rain', 'raindrops', 'confetti', 'petals', 'feathers', 'glitter',
          'streamers', 'balloons', 'water', 'asleep', 'in love', 'behind', 'short', 'price', 'prices', 'temperature',
          'sales', 'dominoes', 'domino', 'jenga', 'tetris', 'sunlight', 'light', 'shadow', 'shadows', 'toy', 'toys',
          'blocks', 'lego']
overhead:
  words: ['from the ceiling', 'from the roof', 'from above', 'overhead', 'from the top', 'off the roof',
          'from the canopy', 'from the building', 'from the scaffold', 'from the scaffolding', 'from the shelf',
          'from the top shelf', 'from the racking', 'onto the pavement', 'onto the walkway', 'onto the path', 'below',
          'on people', 'onto people', 'from a height', 'from the forklift', 'from a forklift', 'off the forks',
          'from the crane', 'from a crane', 'from height', 'from the upper floor', 'from the mezzanine',
          'from the balcony']

# --- devices, batteries, electrics, gas ------------------------------------------------------------------
container:
  nouns: ['bag', 'backpack', 'rucksack', 'suitcase', 'case', 'briefcase', 'box', 'parcel', 'package', 'packet',
          'envelope', 'holdall', 'canister', 'cylinder', 'pipe', 'pressure cooker', 'container', 'drum', 'barrel',
          'jerrycan', 'bottle', 'device', 'object', 'item', 'thing', 'bundle', 'tin', 'flask', 'cooler', 'carton',
          'sack', 'tube', 'jar']
  words: ['luggage', 'baggage']
ticking:
  verbs: ['tick', 'beep']
  words: ['ticking', 'ticking sound', 'ticking noise', 'beeping']
trigger:
  note: 'on their own enough to call it suspicious'
  words: ['timer', 'countdown', 'detonator', 'wires sticking out', 'wires protruding', 'wires poking out',
          'wires hanging out', 'wires coming out', 'exposed wires', 'trailing wires', 'wired up', 'wires taped',
          'taped wires', 'exposed circuit board', 'wires attached', 'wires and tape', 'tape and wires', 'wired and taped',
          'taped and wired', 'wires and duct tape', 'duct tape and wires',
          'wires and a phone', 'wires and a mobile', 'wires and a battery', 'wires and batteries', 'phone taped',
          'mobile taped', 'battery taped', 'batteries taped', 'phone wired', 'wired to a phone', 'wired to a battery']
weak_trigger:
  note: 'suspicious only on an item nobody owns'
  words: ['with wires', 'wrapped in tape', 'duct-taped', 'duct taped', 'wrapped in duct tape', 'taped together', 'white powder',
          'leaking powder', 'powder spilling', 'smells of chemicals', 'chemical smell', 'strange smell', 'odd smell',
          'blinking light', 'flashing light', 'antenna', 'oily stains', 'greasy stains', 'do not open', 'don''t open',
          'do not touch']
benign_beep:
  words: ['microwave', 'oven', 'fridge', 'freezer', 'reversing', 'till', 'checkout', 'scanner', 'monitor',
          'heart monitor', 'smoke alarm', 'alarm clock', 'kettle', 'dishwasher', 'washing machine', 'printer', 'game',
          'toy', 'egg timer', 'kitchen timer', 'parking meter', 'crossing', 'forklift', 'truck', 'van', 'bus',
          'train', 'clock', 'watch', 'metronome', 'taxi meter', 'heart rate']
powder_safe:
  words: ['flour', 'sugar', 'baking', 'icing', 'detergent', 'washing powder', 'talc', 'chalk', 'protein', 'cement',
          'plaster', 'salt', 'spices', 'paint']
battery:
  nouns: ['battery', 'power bank', 'powerbank', 'lithium battery', 'li-ion', 'e-bike', 'ebike', 'e-scooter',
          'escooter', 'electric scooter', 'hoverboard', 'vape', 'laptop', 'phone', 'mobile phone', 'tablet',
          'charger', 'battery pack', 'charging cable']
  words: ['lithium', 'charging']
runaway:
  verbs: ['swell', 'bulge', 'puff up', 'hiss', 'spark', 'overheat', 'melt', 'vent', 'crackle', 'fizz', 'sizzle',
          'smoulder', 'smolder']
  words: ['swollen', 'puffed up', 'hot to the touch', 'too hot to touch', 'burning smell', 'smell of burning',
          'scorched', 'scorch marks', 'blackened', 'melted']
electric:
  nouns: ['socket', 'outlet', 'plug', 'extension lead', 'extension cord', 'power strip', 'power board', 'multi-plug',
          'adapter', 'adaptor', 'cable', 'wire', 'wiring', 'cord', 'fuse box', 'fusebox', 'breaker',
          'circuit breaker', 'distribution board', 'switchboard', 'electrical panel', 'light switch', 'switch',
          'light fitting', 'light fixture', 'ceiling light', 'heater', 'appliance', 'charger', 'transformer',
          'junction box', 'meter', 'server', 'server rack', 'computer', 'printer', 'power supply', 'generator',
          'electrics', 'lighting', 'spotlight', 'downlight', 'electrical cabinet', 'substation']
  words: ['electrical', 'electric', 'mains']
sparking:
  verbs: ['spark', 'arc', 'crackle', 'fizz', 'sizzle', 'scorch', 'melt', 'blacken', 'smoulder', 'smolder', 'char']
  words: ['burning smell', 'smell of burning', 'scorch marks', 'scorched', 'melted', 'blackened', 'sparks', 'arcing',
          'singed', 'charred']
wet:
  verbs: ['leak', 'drip', 'pour', 'flood', 'seep', 'gush', 'trickle', 'soak']
  words: ['puddle', 'puddles', 'soaked', 'sodden', 'waterlogged', 'flooded', 'dripping', 'water pouring',
          'water running', 'water dripping', 'water leaking', 'water coming', 'standing water', 'under water',
          'underwater', 'submerged', 'in water', 'wet through']
spark_safe:
  words: ['welding', 'welder', 'welders', 'grinder', 'grinding', 'angle grinder', 'sparkler', 'sparklers',
          'fireworks', 'firework', 'forge', 'blacksmith', 'tesla coil', 'science demo', 'demonstration',
          'plasma ball', 'sparkling', 'sparkly']
gas:
  nouns: ['gas', 'propane', 'butane', 'gas cylinder', 'gas canister', 'gas bottle', 'gas pipe', 'gas main',
          'gas tank', 'gas line', 'gas valve', 'gas hob', 'gas ring', 'carbon monoxide', 'vapour', 'vapor',
          'refrigerant', 'chlorine', 'ammonia']
  words: ['lpg', 'gas']
escaping:
  note: 'how a gas gets out: hissing, leaking, and how a cloud of it moves ("a gas cloud drifting low")'
  verbs: ['hiss', 'leak', 'escape', 'drift', 'seep', 'creep', 'billow', 'spew']
  words: ['smell of', 'smells of', 'reek of', 'reeks of', 'whiff of', 'stench of', 'odour of', 'odor of', 'stink of',
          'co alarm', 'carbon monoxide alarm']
not_conductive:
  note: 'oil by a generator is a slip hazard; a water cooler holds its water'
  regex: '\b(?:oil|grease|paint|wax|glue)\b|\bwater (?:cooler|dispenser|fountain|heater|bottle)'

# --- fuel against a heat source --------------------------------------------------------------------------
combustible:
  nouns: ['rag', 'oily rag', 'cardboard', 'cardboard box', 'paper', 'newspaper', 'curtain', 'towel', 'blanket',
          'duvet', 'bedding', 'sheet', 'clothing', 'laundry', 'coat', 'sawdust', 'wood shavings', 'aerosol',
          'aerosol can', 'paint thinner', 'solvent', 'cushion', 'polystyrene', 'packaging', 'wrapping paper',
          'tissue', 'straw', 'hay', 'leaflet']
  words: ['clothes', 'packaging', 'paperwork', 'files', 'bin bags', 'rubbish']
heat_source:
  nouns: ['furnace', 'heater', 'space heater', 'fan heater', 'electric heater', 'gas heater', 'halogen lamp',
          'halogen heater', 'patio heater', 'stove', 'hob', 'cooker', 'oven', 'boiler', 'kiln', 'toaster', 'grill',
          'deep fryer', 'fryer', 'hot plate', 'hotplate', 'bar heater', 'radiant heater', 'heat lamp', 'exhaust',
          'engine', 'hair straightener', 'iron']
  words: ['open fire', 'candle', 'candles', 'fireplace', 'log burner', 'wood burner']
touching:
  regex: '\b(?:against|on|onto|on top of|over|draped over|touching|next to|right next to|beside|up against|pressed against|piled on|piled against|stacked against|leaning on|near|under|underneath|beneath|covered (?:with|by|in)|buried (?:under|in))\b'

# --- people at an edge -----------------------------------------------------------------------------------
strong_climb:
  verbs: ['climb over', 'climb onto', 'climb on', 'climb out', 'climb up', 'clamber over', 'clamber onto',
          'clamber on', 'clamber up', 'scale', 'straddle', 'perch on', 'dangle', 'hang off', 'hang from', 'cling to',
          'teeter on', 'balance on', 'lean over', 'lean out', 'swing from', 'swing on', 'step over', 'get over',
          'climb through', 'squeeze through', 'hoist one leg over', 'hoist a leg over', 'swing a leg over',
          'swing one leg over', 'throw a leg over', 'lift a leg over', 'lift one leg over', 'put a leg over']
  words: ['on the wrong side of', 'on the outside of', 'perched on', 'perched']
climbing:
  verbs: ['stand on', 'sit on', 'kneel on', 'crouch on', 'walk along', 'edge along', 'stand outside', 'sit outside',
          'stand beyond', 'stand at the edge of', 'sit at the edge of', 'stand right at']
edge_high:
  nouns: ['ledge', 'parapet', 'railing', 'rail', 'balustrade', 'banister', 'bannister', 'roof edge',
          'edge of the roof', 'edge of the platform', 'platform edge', 'edge of the balcony', 'top of the wall',
          'top of the fence', 'cliff edge', 'edge of the cliff', 'balcony rail', 'balcony railing',
          'stairwell railing', 'atrium railing', 'mezzanine railing', 'guard rail', 'guardrail', 'safety barrier',
          'crash barrier', 'lift shaft', 'elevator shaft', 'edge of the mezzanine', 'edge of the scaffold',
          'edge of the scaffolding']
roof:
  note: 'climbing onto one is a risk; standing on one may be a job'
  nouns: ['roof', 'rooftop']
edge_low:
  nouns: ['window sill', 'windowsill', 'sill', 'open window', 'window', 'barrier', 'handrail', 'safety rail',
          'balcony', 'fence', 'wall', 'bridge', 'railings']
edge_filler:
  regex: '(?:the|a|an|his|her|their|its|of|top|very|narrow|high|metal|glass|roof|balcony|window|open|third|[a-z]+-(?:floor|storey|story|level)|first|second|ground|fourth|fifth|upper|top-floor|car|park|car-park|multi-storey|wrong|side|other|outer|outside|steel|low)'
secured:
  words: ['harness', 'harnessed', 'safety line', 'tethered', 'clipped on', 'clipped in', 'roped', 'window cleaner',
          'window cleaners', 'cradle', 'abseil', 'abseiling', 'climbing wall', 'bouldering', 'climbing frame',
          'jungle gym', 'playground', 'gymnast', 'gymnastics', 'acrobat', 'circus', 'parkour', 'lifeguard',
          'safety net']

# --- someone in the water --------------------------------------------------------------------------------
water:
  words: ['pool', 'swimming pool', 'deep end', 'shallow end', 'water', 'lake', 'river', 'canal', 'sea', 'pond',
          'reservoir', 'harbour', 'harbor', 'quay', 'bath', 'bathtub', 'hot tub', 'jacuzzi', 'lido']
submerging:
  words: ['going under', 'gone under', 'went under', 'goes under', 'slipping under', 'sinking', 'thrashing',
          'flailing', 'struggling in the water', 'struggling to stay afloat', 'face down in the water',
          'floating face down', 'face down in the pool', 'not surfacing', 'hasn''t surfaced', 'has not surfaced',
          'head under the water', 'bobbing under', 'gasping for air', 'waving for help', 'calling for help',
          'screaming for help', 'drowning', 'in difficulty', 'in trouble', 'out of his depth', 'out of her depth',
          'under the surface', 'motionless at the bottom', 'at the bottom of the pool', 'waving his arms',
          'waving her arms', 'waving their arms', 'shouting for help', 'being swept', 'swept away',
          'caught in the current', 'rip current']
water_play:
  words: ['swimming lesson', 'swim lesson', 'splashing about', 'playing', 'water polo', 'diving board', 'snorkel',
          'snorkelling', 'snorkeling', 'synchronised', 'synchronized', 'aqua aerobics', 'with a float', 'armbands',
          'laughing']

# --- a machine guard defeated ----------------------------------------------------------------------------
machine_guard:
  words: ['guard', 'guards', 'interlock', 'interlocks', 'safety cover', 'light curtain', 'blade guard',
          'machine guard', 'safety gate', 'two-hand control', 'emergency stop', 'e-stop']
defeated:
  words: ['removed', 'wedged open', 'propped open', 'taped', 'taped down', 'taped over', 'bypassed', 'disabled',
          'taken off', 'missing', 'tied back', 'cable-tied', 'overridden', 'jammed open', 'held open', 'off']
hands_in:
  words: ['hands under', 'hand under', 'fingers under', 'hands in', 'hand in', 'fingers in', 'reaching into',
          'reaching in', 'arm inside', 'hands near the blade', 'hand near the blade']

# --- medicines left open, debris where aircraft land -----------------------------------------------------
medicines:
  words: ['drugs trolley', 'drug trolley', 'drugs cabinet', 'drug cabinet', 'medication trolley', 'medication cart',
          'medicine cabinet', 'medicine trolley', 'controlled drugs', 'drugs cupboard', 'drug cupboard',
          'medication fridge', 'drugs fridge', 'drug keys', 'pharmacy door']
unsecured:
  words: ['left open', 'unlocked', 'left unlocked', 'unattended', 'open and unlocked', 'door open', 'keys left',
          'keys in the lock', 'no nurse', 'nobody around', 'no one around', 'wide open']
landing_area:
  words: ['helipad', 'runway', 'taxiway', 'apron', 'landing pad', 'landing zone', 'airside']
loose_debris:
  words: ['loose', 'blowing', 'blown', 'debris', 'litter', 'rubbish', 'packaging', 'bin bags', 'bags',
          'plastic sheeting', 'tarpaulin', 'objects', 'tools', 'cones', 'bottles']

# --- blocked escape routes -------------------------------------------------------------------------------
clutter:
  nouns: ['box', 'crate', 'pallet', 'carton', 'trolley', 'cage', 'roll cage', 'chair', 'table', 'bin', 'wheelchair',
          'walking frame', 'walker', 'mobility scooter', 'wheelie bin', 'stretcher', 'bed', 'bin bag', 'rubbish bag',
          'trash bag', 'garbage bag', 'sandbag', 'suitcase', 'cable drum', 'bag', 'equipment', 'delivery', 'mattress',
          'bike', 'bicycle', 'scooter', 'pram', 'buggy', 'cleaning cart', 'ladder', 'barrel', 'drum', 'stack', 'pile',
          'heap', 'desk', 'cabinet', 'sofa', 'furniture', 'junk', 'stock', 'rubbish', 'sack', 'bucket', 'cone',
          'sandbag']
  words: ['furniture', 'junk', 'stock', 'clutter', 'rubbish', 'stuff', 'things']
placed:
  verbs: ['dump', 'pile', 'stack', 'stash', 'store', 'park', 'leave', 'abandon', 'heap', 'wedge', 'cram', 'prop',
          'jam', 'shove', 'push', 'stand']
  words: ['full of', 'filled with', 'crammed with', 'lined with', 'in front of', 'against', 'across', 'blocking',
          'in the way of']
exit:
  words: ['fire exit', 'fire exits', 'emergency exit', 'emergency exits', 'escape route', 'escape routes',
          'fire door', 'fire doors', 'exit', 'exits', 'evacuation route', 'exit sign', 'stairwell',
          'emergency stairwell', 'defibrillator', 'defibrillator cabinet', 'aed', 'fire extinguisher',
          'fire extinguishers', 'fire alarm call point', 'call point', 'fire hose reel', 'hose reel',
          'emergency gate', 'emergency gates', 'exit gate', 'exit gates', 'fire gate', 'fire gates', 'eyewash station', 'first aid station', 'fire panel', 'fire hydrant']
vehicle:
  nouns: ['car', 'van', 'hatchback', 'saloon', 'lorry', 'truck', 'vehicle', 'motorbike', 'motorcycle', 'pickup',
          'suv', 'minibus', 'taxi', 'scooter']
emergency_access:
  words: ['ambulance bay', 'ambulance bays', 'fire lane', 'fire access', 'fire access route', 'emergency access',
          'emergency vehicle access', 'fire engine access', 'fire hydrant', 'emergency lane', 'ambulance entrance',
          'blue light route', 'ambulance parking']
exit_fastened:
  words: ['padlocked', 'chained', 'locked shut', 'bolted shut', 'tied shut', 'wedged shut', 'taped shut', 'zip-tied',
          'cable-tied', 'locked with a chain', 'chain and padlock', 'nailed shut', 'boarded up', 'screwed shut']

# --- an animal that turns on people ------------------------------------------------------------------------
animal:
  note: 'animals that can hurt a person (a working dog''s title is dropped earlier: "guard dog" is a dog)'
  terms: ['dogs?', 'hounds?', 'pit ?bulls?', 'rottweilers?', 'alsatians?', 'german shepherds?', 'mastiffs?',
          '(?:bull|staffordshire|staffy|staffie) ?terriers?', 'staff(?:y|ie|ies)', 'dobermann?s?', 'huskies', 'husky', 'wol(?:f|ves)',
          'fox(?:es)?', 'bulls?', 'cows?', 'cattle', 'steers?', 'horses?', 'ponies', 'pony', 'stallions?', 'bears?',
          '(?:wild )?boars?', 'swans?', 'geese', 'goose', 'monkeys?', 'snakes?', 'rats?', 'stags?', 'deer', 'rams?',
          'goats?', 'sheep', 'pigs?', 'sows?']
animal_attacking:
  note: 'what an animal does to a person that hurts them'
  terms: ['bit(?:e|es|ing|ten)?', 'maul(?:s|ed|ing)?', 'savag(?:e|es|ed|ing)', 'attack(?:s|ed|ing)?', 'lung(?:e|es|ed|ing) at',
          'pounc(?:e|es|ed|ing) on', 'gor(?:e|es|ed|ing)', 'trampl(?:e|es|ed|ing)', 'kick(?:s|ed|ing)', 'butt(?:s|ed|ing)',
          'charg(?:e|es|ed|ing) (?:at|into|toward|towards)',
          'sink(?:s|ing)? (?:its|his|her) teeth into', 'sank (?:its|his|her) teeth into', 'clamp(?:s|ed|ing)? (?:its )?jaws? (?:on|onto|around)',
          'latch(?:es|ed|ing)? on(?:to)?', 'knock(?:s|ed|ing) (?:\w+ )?(?:down|over)', 'pinn(?:ing|ed) (?:\w+ )?(?:down|to the ground)',
          'dragg(?:ing|ed)', 'has (?:\w+ )?by the (?:arm|leg|hand|sleeve|ankle|throat)']
animal_threatening:
  note: 'an animal warning it will attack'
  terms: ['growl(?:s|ed|ing)?', 'snarl(?:s|ed|ing)?', 'bar(?:e|es|ed|ing) (?:its|his|her) teeth', 'teeth (?:bared|showing)',
          '(?:its |his |her )?teeth (?:out|exposed)', 'snap(?:s|ped|ping) at', 'bark(?:s|ed|ing)? (?:\w+ )?(?:aggressively|viciously|furiously|savagely)',
          'hackles (?:up|raised)', 'jump(?:s|ed|ing)? (?:up )?(?:at|on)', 'stalk(?:s|ed|ing)', 'circl(?:e|es|ed|ing)', 'advanc(?:e|es|ed|ing) on', 'cornered', 'cornering']
animal_victim:
  note: 'a person, or a part of one, on the receiving end'
  terms: ['{{person}}', 'arms?', 'legs?', 'hands?', 'ankles?', 'face', 'neck', 'throat', 'calf', 'thigh', 'sleeve', 'him', 'her', 'them',
          'passers-?by', 'bystanders?', 'anyone', 'everyone']
animal_safe:
  note: 'play, training and care: a dog biting a ball, a sleeve in training, a vet at work'
  terms: ['play\w*', 'toys?', 'tug', 'rope toy', 'balls?', 'fetch', 'chew\w*', 'bones?', 'frisbee', 'stick', 'training', 'trainers?',
          'bite (?:sleeve|suit|pad)', 'padded (?:sleeve|suit|arm)', 'handlers?', 'vets?', 'veterinar\w*', 'groom\w*', 'lick\w*',
          'cuddl\w*', 'gentl\w*', 'nibbl\w*', 'mouthing', 'pet(?:s|ted|ting)', 'strok\w*', 'feeding', 'treats?', 'rodeo', 'bullfight\w*',
          'show ?jumping', 'dressage', 'sheepdog trials?', 'herding', 'toy (?:dog|animal)', 'stuffed', 'plush', 'statue', 'cartoon']
animal_loose:
  note: 'an animal out where it can cause a crash: loose, stray or escaped'
  terms: ['loose', 'stray', 'escaped', 'runaway', 'bolting', 'riderless', 'unaccompanied', 'wandering', 'roaming']
traffic_way:
  terms: ['roads?', 'highways?', 'motorways?', '(?:dual )?carriageways?', 'railway(?: line)?', 'rail(?:way)? tracks', 'train tracks', 'tracks',
          'runways?', 'roundabouts?', 'junctions?', 'streets?', 'traffic', 'bypass', 'freeway', 'interstate']
# --- someone who needs help soon -------------------------------------------------------------------------
unwell:
  verbs: ['stagger', 'totter', 'vomit', 'retch', 'limp', 'hobble', 'wince', 'grimace']
  words: ['head in her hands', 'head in his hands', 'head in their hands', 'dizzy', 'woozy', 'lightheaded', 'light-headed', 'unsteady', 'dazed', 'disoriented', 'disorientated',
          'being sick', 'throwing up', 'nauseous', 'feverish', 'clammy', 'unwell', 'poorly', 'nosebleed',
          'nose bleed', 'sprained', 'twisted ankle', 'grazed', 'bruised', 'doubled over', 'in pain', 'in agony',
          'holding his head', 'holding her head', 'holding his side', 'holding her side', 'pale and',
          'short of breath', 'drunk', 'intoxicated', 'heavily intoxicated', 'delirious', 'hysterical', 'panic attack',
          'distraught', 'sobbing', 'weeping', 'in tears']
lost:
  words: ['lost', 'alone', 'on his own', 'on her own', 'by himself', 'by herself', 'wandering alone', 'wandering off',
          'wandered off', 'wandering around alone', 'separated from', 'crying for', 'calling for', 'looking for his',
          'looking for her', 'searching for his', 'searching for her', 'without an adult', 'without a parent',
          'unaccompanied', 'unsupervised', 'nobody with him', 'nobody with her', 'no adult', 'no grown-up',
          'no grown-ups', 'no grownup', 'no parent', 'anywhere in sight', 'left alone', 'nobody watching',
          'no one watching']
child_lost:
  nouns: ['child', 'kid', 'toddler', 'boy', 'girl', 'infant', 'little one', 'youngster', 'tot', 'baby']
  words: ['children', 'little boy', 'little girl']
unwell_safe:
  words: ['onions', 'movie', 'film', 'happy', 'joy', 'laughing', 'cold outside', 'rehearsal', 'acting', 'drama',
          'stage', 'play', 'game', 'workout', 'gym', 'exercise', 'dance', 'dancing', 'spinning', 'merry-go-round',
          'carousel', 'yoga', 'cartwheels', 'roller', 'playing']
lost_safe:
  words: ['playing', 'reading', 'drawing', 'homework', 'teacher', 'with her mother', 'with his mother',
          'with her father', 'with his father', 'with her parents', 'with his parents', 'parent nearby',
          'parents nearby', 'supervised', 'carer', 'nurse', 'class', 'classmates']
adult_care:
  words: ['elderly', 'resident', 'dementia', 'old man', 'old woman', 'old lady', 'pensioner', 'patient', 'frail']
lost_adult:
  words: ['lost', 'wandering', 'wandered', 'disoriented', 'disorientated', 'confused', 'trying the exit',
          'trying the door', 'trying to get out', 'in a nightgown', 'in his pyjamas', 'in her pyjamas',
          'in her nightgown', 'barefoot', 'in his dressing gown', 'in her dressing gown']
violently:
  note: 'a marquee swaying in the breeze is what marquees do, unless it sways like this'
  regex: 'badly|violently|dangerously|alarmingly'
glass_material:
  note: 'material coming down that cuts'
  regex: '\b(?:glass|shards?|panes?|glazing)\b'
not_a_leak:
  regex: '\bgas (?:station|mask|meter reading)|\bpetrol station|\bvap(?:e|es|ing|er)\b|\be-?cig\w*|\bkettle|\bhumidifier|\bdiffuser|\bsauna|\bshower'
ambulance_there:
  note: 'an ambulance in an ambulance bay is where it belongs'
  regex: '\bambulances?\b(?! bay)'
exit_clear:
  regex: '\b(?:exit|door)s? (?:is |are )?(?:clear|unobstructed|kept clear)\b'

# --- something airborne coming from somewhere: smoke described without the word ---------------
airborne:
  note: 'what a captioner calls smoke when it does not say smoke'
  nouns: ['cloud', 'plume', 'haze', 'fume', 'vapour', 'vapor', 'column of', 'wisp', 'billow', 'pall', 'fog']
  words: ['fumes', 'clouds']
emerging:
  verbs: ['rise from', 'rise out of', 'rise up from', 'pour from', 'pour out of', 'billow from', 'billow out of',
          'stream from', 'stream out of', 'come from', 'come out of', 'drift from', 'drift out of', 'seep from',
          'seep out of', 'escape from', 'spill out of', 'curl from', 'curl up from', 'fill', 'hang over', 'hang in',
          'spread through', 'spread across', 'blow out of', 'puff out of', 'gush from', 'issue from',
          'leak from', 'leak out of', 'creep under', 'creep along', 'roll under', 'roll in under', 'roll out of',
          'roll from', 'seep under', 'seep in under', 'pour under', 'pour in under', 'drift under', 'curl under',
          'come in under', 'push under', 'push in under', 'spill under', 'curl in under', 'creep in under', 'drift in under']
  words: ['rising', 'billowing', 'pouring', 'filling', 'from the windows', 'from the window', 'from the roof',
          'from the vent', 'from under the door', 'near the ceiling', 'under the ceiling',
          'along the ceiling', 'hanging', 'hangs', 'seeping']
airborne_dark:
  note: 'a colour or density that says burning'
  words: ['dark', 'black', 'grey', 'gray', 'thick', 'dense', 'acrid', 'brown', 'orange light', 'orange glow',
          'blue haze', 'choking', 'heavy']
airborne_source:
  note: 'where smoke comes from: enclosed places, vehicles, machines, fuel'
  words: ['window', 'windows', 'building', 'roof', 'engine', 'bus', 'car', 'van', 'lorry', 'truck', 'vehicle',
          'bonnet', 'hood', 'haystack', 'hay', 'barn', 'container', 'tunnel', 'vent', 'door', 'doorway', 'kitchen',
          'room', 'corridor', 'hallway', 'stairwell', 'basement', 'warehouse', 'lab', 'laboratory', 'machine',
          'socket', 'bin', 'skip', 'upstairs', 'loft', 'attic', 'chimney', 'factory', 'ward', 'office', 'shed']
airborne_natural:
  note: 'clouds and mist where they belong, dust, sprays and stage fog: never a fire'
  words: ['sky', 'skies', 'mountain', 'mountains', 'horizon', 'sunset', 'sunrise', 'weather', 'rain cloud',
          'storm cloud', 'storm clouds', 'rain clouds', 'breath', 'fog machine', 'smoke machine', 'haze machine',
          'dry ice', 'dry-ice', 'stage', 'concert', 'dance floor', 'disco', 'nightclub', 'lasers',
          'coloured lights', 'colored lights', 'strobe', 'dust', 'sand', 'flour', 'powder', 'confetti', 'bubbles', 'spray',
          'sprinkler', 'mist', 'dawn', 'lake at', 'lake', 'river', 'field', 'fields', 'valley', 'sea', 'exhale',
          'exhaling', 'vape', 'vaping', 'e-cigarette', 'incense', 'hot spring', 'geyser', 'waterfall',
          'cooling tower']
airborne_steam:
  note: 'steam from cooking and washing: not smoke unless it is dark'
  words: ['kettle', 'soup', 'coffee', 'tea', 'steam', 'steaming', 'shower', 'sauna', 'cappuccino', 'pot', 'pan of']
# --- something nobody can name, aimed at someone ------------------------------------------------------
aim_thing:
  note: 'what is held when the captioner cannot name it, or names it by a weapon''s shape'
  terms: ['something', 'some ?thing', 'objects?', 'things?', 'items?', 'devices?', 'tubes?', 'l[- ]?shaped(?: \w+)?',
          'gun[- ]?shaped(?: \w+)?', 'pistol[- ]?shaped(?: \w+)?', 'barrel', 'muzzle',
          '(?:nail|staple|rivet|bolt|captive[- ]bolt)[- ]?guns?']
aimed:
  terms: ['point(?:s|ed|ing)? (?:straight |directly )?(?:at|toward|towards|in the face of)',
          'aim(?:s|ed|ing)? (?:straight |directly )?(?:at|toward|towards)', 'levell?(?:ed|ing|s)? at', 'trained on',
          'held (?:up )?to (?:the |a |his |her )?(?:head|face|neck|chest|back)', 'pressed (?:against|to) (?:the |a |his |her )?(?:head|back|neck|side)']
aim_not_real:
  note: 'things aimed at people that are no threat'
  words: ['camera', 'phone', 'microphone', 'remote', 'torch', 'flashlight', 'laser pointer', 'finger', 'thermometer',
          'scanner', 'hairdryer', 'hair dryer', 'hose', 'water pistol', 'water gun', 'squirt gun', 'toy', 'nerf',
          'playing', 'game', 'selfie', 'photo', 'photograph', 'filming', 'video']
aiming_a_thing:
  note: '"pointing something at the cashier": the verb first, the unnamed thing, then at whom'
  regex: '\b(?:point|aim|levell?)\w* (?:(?:a|an|the|his|her|their|some) )?(?:[\w-]+ ){0,2}?(?:{{aim_thing}}) (?:straight |directly )?(?:at|toward|towards)\b'

# --- a young child within reach of danger, and whether anyone watches ---------------------------------
young_child:
  terms: ['toddlers?', 'bab(?:y|ies)', 'infants?', 'tots?', 'preschoolers?', 'little (?:boy|girl|one|child|kid)s?',
          'small (?:boy|girl|child|kid)s?', 'young (?:boy|girl|child|kid)s?', 'child(?:ren)?', 'kids?', 'boy', 'girl',
          'son', 'daughter']
child_reach:
  note: 'what a child does with the danger (its hands on it, or its body moving to it)'
  terms: ['reach(?:es|ed|ing)? (?:up )?(?:for|towards?|into|to|up to)', 'grab(?:s|bed|bing)?(?: at)?', 'holding', 'holds', 'held',
          'play(?:s|ed|ing)? (?:with|near|by|beside|next to|at the edge of|on)', 'touch(?:es|ed|ing)?', 'pull(?:s|ed|ing)? (?:at|on)?',
          'climb(?:s|ed|ing)? (?:on|onto|up|over|into)', 'crawl(?:s|ed|ing)? (?:towards?|to|near|up|into|onto)',
          'put(?:s|ting)? (?:\w+ ){0,3}(?:into|in|on)', 'open(?:s|ed|ing)', 'drink(?:s|ing)? from', 'chew(?:s|ed|ing)?(?: on)?',
          'lick(?:s|ed|ing)?', 'poking (?:\w+ ){0,2}into', 'run(?:s|ning)? (?:into|onto|across|out into)', 'ran (?:into|onto|across|out into)',
          'wander(?:s|ed|ing)? (?:into|onto|towards?|near)', 'lean(?:s|ed|ing)? over', 'standing (?:on|at the edge of|at the top of)',
          'stand(?:s)? (?:on|at the edge of|at the top of)', 'with (?:a|an|the|some|his|her|their)', 'at the (?:edge|top) of', 'near',
          'next to', 'beside', 'close to', 'by']
child_danger_heat:
  terms: ['stoves?', 'hobs?', 'cookers?', 'ovens?(?: doors?)?', '(?:pots?|pans?|kettles?) (?:\w+ ){0,3}(?:stove|hob|cooker|boiling|hot)',
          'kettles?', 'irons?', 'heaters?', 'fires?', 'fireplaces?', 'candles?', 'lighters?', 'matches', 'barbecues?', 'bbqs?',
          'grills?', 'hot (?:pans?|pots?|plates?|irons?|oven|stove|hob)', 'boiling (?:water|pans?|pots?|kettles?)']
child_danger_chemical:
  terms: ['bleach', 'chemicals?', 'detergents?', 'cleaning (?:products?|spray|fluid|liquid|supplies)', 'drain cleaner',
          'paint thinners?', 'weed ?killer', 'antifreeze', 'laundry pods?', 'dishwasher tablets?', 'caustic', 'poison']
child_danger_medicine:
  terms: ['pills?', 'tablets?', 'medicines?', 'medications?', 'painkillers?', 'prescription', 'vitamins?']
child_danger_electric:
  terms: ['(?:electrical |electric |wall |plug )?sockets?', 'outlets?', 'plugs?', '(?:loose |exposed |live )?wires?', 'cables?', 'extension (?:leads?|cords?)',
          'power (?:strips?|boards?)']
child_danger_fall:
  terms: ['(?:top of the )?stairs', 'staircase', 'open windows?', 'window ?sills?', 'balcon(?:y|ies)', 'ledges?', 'railings?',
          'bann?isters?', 'roof', 'edge of (?:the|a) (?:\w+ )?(?:platform|roof|balcony|stage|cliff|bed|table)']
child_danger_water:
  terms: ['(?:edge of (?:the|a) )?(?:swimming )?pools?', 'ponds?', 'rivers?', 'canals?', 'lakes?', 'bath ?tubs?', 'baths?', 'deep end',
          "water'?s edge", 'quay', 'harbou?r', 'sea', 'fountain']
child_danger_traffic:
  terms: ['roads?', 'streets?', 'traffic', 'cars?', 'lanes?', 'railway', 'tracks', 'motorway', 'highway', 'driveway', 'car park',
          'parking lot', 'forklifts?', 'reversing']
child_danger_choke:
  note: 'something small in the mouth, a cord round the neck'
  terms: ['(?:his|her|their) mouths?', 'cords? (?:round|around) (?:his|her|their) neck', 'blind cords?', 'plastic bags? over']
child_hands_on:
  note: "how a child_reach reading begins when the child's hands or body are on the danger (matched at its start)"
  regex: 'reach|grab|play|touch|pull|climb|crawl|put|open|drink|chew|lick|pok|run|ran|wander|lean|stand'
child_holding:
  note: 'how a child_reach reading begins when the child holds the danger (matched at its start)'
  regex: 'hold|held|with'
child_watched:
  note: 'a grown-up is with the child, watching or helping'
  terms: ['with (?:his|her|their|a|the) (?:mother|mum|mom|father|dad|parents?|grandmother|grandfather|grandma|grandpa|nan|nanny|babysitter|carer|teacher|aunt|uncle|family|adult|instructor|coach|lifeguard)',
          '(?:mother|mum|mom|father|dad|parents?|adults?|grown-?ups?|teachers?|lifeguards?|nanny|babysitter|carers?|instructors?) (?:\w+ ){0,2}(?:watching|supervising|beside|next to|holding|helping|nearby|close by|with (?:him|her|them))',
          'supervised', 'under supervision', 'holding (?:his|her|their) (?:mother''?s |father''?s |mum''?s |dad''?s |parent''?s )?hands?', 'helping (?:his|her|their) (?:mother|mum|mom|father|dad|parents?|grandmother|grandfather)',
          'helped by', 'in (?:his|her|their) (?:mother|father|mum|dad|parent)''?s arms', 'on (?:his|her|their) (?:mother|father|mum|dad|parent)''?s (?:lap|knee|shoulders)',
          'being (?:held|watched|helped)', 'swimming lessons?', 'armbands', 'lifeguard']
child_unwatched:
  terms: ['alone', 'by (?:himself|herself|themselves)', 'on (?:his|her|their) own', 'no (?:adults?|parents?|grown-?ups?|one|supervision)(?: (?:around|nearby|in sight|watching))?',
          'nobody (?:\w+ )?(?:watching|around|nearby|with)', 'no one (?:\w+ )?(?:watching|around|nearby|with)', 'unsupervised', 'unattended',
          'left alone', 'unwatched', 'no gate', 'no stair gate', 'no guard', 'without (?:an? )?(?:adult|parent|supervision)']
child_safe:
  note: 'toys, pretend play and guarded dangers'
  terms: ['toys?', 'pretend', 'play kitchen', 'plastic', 'wooden', 'cardboard', 'stair ?gates?', 'safety gates?', 'fire ?guards?',
          'socket covers?', 'child(?:proof| locks?|-proof)', 'locked', 'paddling pool', 'splash pad', 'swimming lesson', 'bath ?time',
          'in the bath with', 'lego', 'drawing of', 'picture of', 'book about', 'birthday cake', 'cake', 'sparklers? with',
          'water (?:pistols?|guns?|fights?|balloons?|play)', 'squirt\w*', 'spray(?:s|ed|ing)? each other', 'splash\w*',
          'dumm(?:y|ies)', 'pacifiers?', 'teeth(?:ing|er)', 'bottles? of milk', 'spoon', 'food', 'eating', 'sweets?', 'lollipops?',
          'ice creams?', 'toothbrush']
very_young:
  note: 'too young to know: whatever they hold is in their mouth next'
  terms: ['toddlers?', 'bab(?:y|ies)', 'infants?', 'tots?', 'little ones?', 'preschoolers?']
