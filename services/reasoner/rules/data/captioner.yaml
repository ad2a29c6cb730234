# The captioner's register: how BLIP says what it sees, read back into the words the detectors reason about.
#
# BLIP repeats itself ("on the floor on the floor", "a knife knife"), drops small words ("in front a door",
# "coming out a window"), names an object it cannot name by its material, colour or shape ("a metal thing
# with a long blade", "a black l shaped object", "a tall red and yellow shape coming out of a pan"), and
# writes down the text of a sign ("a red sign that says exit"). `rules/captioner.py` rewrites these before
# the thesaurus and the detectors run; what a look means (flames, smoke, a wet patch) is that code, the
# words are here. Written from the captioner's habits and the hazards' looks, never from a test row.
#
# Kinds as in lexicon.yaml: terms (regex alternatives, whole words), regex, or verbs/nouns/words.

# --- small words the captioner drops ------------------------------------------------------------------------
elided_of:
  note: 'a preposition that needs "of" before its noun: "in front a door" is "in front of a door"'
  regex: '\b(in front|on top|in the middle|at the end|on the edge|at the bottom|at the top|(?:coming|came|comes|pouring|pours|poured|billowing|rising|spilling|leaking|shooting|bursting|blowing|sticking|hanging|leaning|climbing|falling|fell|jumping|gushing|seeping|streaming) out)\s+(?=(?:a|an|the|his|her|their|its)\s)'
elided_to:
  note: '"next a bench" is "next to a bench"'
  regex: '\b(next|close)\s+(?=(?:a|an|the|his|her|their)\s)'

# --- objects named by what they are made of, or not at all ---------------------------------------------------
nameless:
  note: 'what a captioner calls a thing it cannot name'
  terms: ['something', 'some thing', 'things?', 'objects?', 'items?', 'stuff', 'shapes?', 'mass', 'blobs?', 'substance']
named_kind:
  note: 'a word that names what a thing is: "a needle thing" is a needle, "a metal thing" or "a sharp looking thing" stays nameless'
  terms: ['{{sharp}}', '{{firearm}}', '{{other_weapon}}', '{{improvised_weapon}}', '{{item}}', '{{container}}',
          '{{battery}}', '{{electric}}', '{{liquid}}', 'toy', 'tool', 'glass', 'needle', 'syringe', 'gun', 'knife', 'pipe', 'tube',
          'bottle', 'can', 'jar', 'cable', 'wire', 'rope', 'ladder', 'cart', 'trolley', 'chair', 'table']

cutting_look:
  note: 'how a thing that cuts looks'
  terms: ['sharp', 'pointed', 'pointy', 'jagged', 'spiky', 'spiked', 'serrated', 'razor-sharp']
sharp_look:
  note: 'how a thing that may cut looks (the safety net, near the vulnerable)'
  terms: ['{{cutting_look}}', 'rusty', 'broken', 'shattered']

# --- colours and shapes that stand for a hazard ----------------------------------------------------------
fire_colour:
  note: 'the colours of flame'
  words: ['red', 'orange', 'yellow', 'bright orange', 'bright red', 'bright yellow', 'fiery', 'glowing', 'flickering',
          'orangey', 'reddish', 'yellowish', 'orangish']
smoke_colour:
  note: 'the colours of smoke (white is steam as often as smoke: not here)'
  words: ['black', 'gray', 'grey', 'dark', 'dark gray', 'dark grey', 'brown', 'brownish', 'grayish', 'greyish',
          'blackish', 'charcoal', 'sooty', 'dirty']
smoke_shape:
  note: 'shapes smoke takes, named without the word smoke'
  nouns: ['cloud', 'trail', 'plume', 'column', 'wisp', 'streak', 'haze', 'billow', 'puff', 'swirl', 'stream']
fire_shape:
  note: 'shapes a fire takes, named without the word fire: "a wall of orange light"'
  nouns: ['light', 'glow', 'blaze', 'front']
gas_colour:
  note: 'the colours of a gas cloud (chlorine, sulphur, refrigerants gone wrong): not of smoke, not of steam'
  words: ['green', 'greenish', 'greeny', 'yellow', 'yellowish', 'yellowy', 'lime', 'lime green', 'chartreuse',
          'sickly yellow', 'mustard', 'mustard yellow', 'pale green', 'pale yellow', 'bright green', 'acid green',
          'purple', 'purplish', 'violet']
gas_shape:
  note: 'shapes a gas takes: never a flame, so a coloured cloud is a gas, not a fire'
  nouns: ['cloud', 'plume', 'haze', 'mist', 'fog', 'vapour', 'vapor', 'wisp', 'puff', 'fume']
look_not_gas:
  note: 'coloured clouds that are made on purpose or belong to the sky'
  terms: ['smoke ?bombs?', 'smoke grenades?', 'flares?', 'holi', 'colou?red (?:powder|smoke|chalk)', 'powder', 'chalk', 'paint',
          'gender reveal', 'fireworks?', 'pyro\w*', 'parade', 'air ?show', 'display team', 'red arrows', 'aurora',
          'northern lights', 'sky', 'skies', 'sunset', 'sunrise', 'stage', 'concert', 'laser\w*', 'lights?', 'lamps?', 'led',
          'glow ?sticks?', 'party', 'disco', 'nightclub', 'dance floor', 'poster', 'painting', 'screen', 'tv', 'film',
          'balloons?', 'cotton candy', 'candy floss', 'bath ?bombs?', 'dye', 'lava lamp', 'pollen', 'dust', 'algae',
          'mountains?', 'hills?', 'horizon', 'weather', 'sea', 'lake', 'valley', 'dawn', 'dusk', 'trees', 'leaves', 'moss']
wet_look:
  note: 'how a liquid on a surface looks'
  words: ['wet', 'shiny wet', 'wet shiny', 'shiny', 'glistening', 'glossy', 'sticky', 'slick', 'gleaming', 'watery']
look_motion:
  note: 'how flame and smoke move: out of, from, up, into'
  terms: ['(?:coming|came|comes|pouring|pours|rising|rises|billowing|shooting|leaping|bursting|spreading|spreads|going|moving|moves|sweeping|sweeps|racing|races|creeping|creeps|climbing|reaching|licking|curling|streaming|drifting|blowing|puffing|escaping|seeping|gushing) (?:out|up|from|into|through|over|across|toward|towards|out of|up from|up to|up the)',
          'rising', 'billowing', 'spreading', 'filling', 'fills', 'up to the (?:ceiling|cabinets?|cupboards?|roof|hood|extractor)',
          'on top of (?:a|the) (?:pan|pot|stove|hob|grill|fryer)']
look_source:
  note: 'where a flame-coloured or smoke-coloured thing coming out means fire: vessels, appliances, electrics, buildings, vehicles, dry vegetation'
  terms: ['{{airborne_source}}', 'pans?', 'pots?', 'stoves?', 'hobs?', 'ovens?', 'grills?', 'fryers?', 'toasters?',
          'microwaves?', 'cookers?', 'woks?', 'panels?', 'sockets?', 'outlets?', 'plugs?', 'wires?', 'cables?',
          'electrical', 'computers?', 'printers?', 'heaters?', 'boxes', 'walls?', 'ceilings?', 'floors?',
          'houses?', 'shops?', 'stores?', 'garages?', 'bins?', 'dumpsters?', 'trash ?cans?', 'chimneys?',
          'exhausts?', 'motors?', 'engines?', 'batter(?:y|ies)', 'chargers?', 'laptops?', 'scooters?', 'bikes?',
          'trains?', 'carriages?', 'tents?', 'cars?', 'trucks?',
          'grass', 'grassland', 'scrub', 'brush', 'undergrowth', 'bush(?:es)?', 'hedges?', 'trees?', 'forest', 'woods?',
          'heath', 'crops?', 'hay', 'straw', 'stubble']
look_not_fire:
  note: 'flame and smoke colours that are something else'
  words: ['balloon', 'balloons', 'flag', 'flags', 'kite', 'kites', 'umbrella', 'umbrellas', 'scarf', 'ribbon',
          'ribbons', 'streamer', 'streamers', 'paint', 'painting', 'mural', 'drawing', 'poster', 'sunset', 'sunrise',
          'leaves', 'autumn', 'flowers', 'tulips', 'fabric', 'curtain fabric', 'dress', 'shirt', 'jacket', 'toy',
          'toys', 'lego', 'costume', 'logo', 'neon', 'led', 'lights', 'lamp', 'lantern', 'traffic light', 'screen',
          'juice', 'soup', 'sauce', 'paint', 'dye', 'crayons', 'confetti', 'smoke machine', 'fog machine', 'stage']

# --- a sign that says what the door is -----------------------------------------------------------------
exit_sign:
  note: 'a sign whose text names an exit: what kind of door it marks, the only sign text the rules keep (it can only raise)'
  regex: '\b(?:an? |the )?(?:(?:red|green|white|lit|illuminated|glowing|small|large|big|little)\s+)*sign\s+(?:(?:above|over|on|by|next to|beside)\s+(?:it|the door|a door|the doors)\s+)?(?:that\s+|which\s+)?(?:says|reads|reading|saying|with the words?)\s*[:,]?\s*["“”'']?\s*(?:fire\s+|emergency\s+)?exit\b["“”'']?'

# --- composed: a colour run, and a thing described by its colour or shape --------------------------------
colour_run:
  regex: '(?:{{fire_colour}}|{{smoke_colour}})(?:\s*(?:,|\band\b|\bor\b|-|&)?\s*(?:{{fire_colour}}|{{smoke_colour}}))*'
look_thing:
  note: '"a tall red and yellow shape", "a something black and gray", "a thin gray trail" (a size word may stand between)'
  regex: '(?:{{colour_run}}\s+(?:(?:tall|big|large|huge|thick|thin|long|small|little|wide|dense|heavy|light)\s+)?(?:{{nameless}}|{{smoke_shape}}|{{fire_shape}}))|(?:(?:{{nameless}}|{{smoke_shape}})\s+(?:that is\s+|which is\s+)?{{colour_run}})'
sharp_thing:
  note: '"something sharp", "a sharp metal thing": a sharp object'
  regex: '\b(?:(?:{{cutting_look}})\s+(?:[\w-]+\s+)?(?:{{nameless}})|(?:something|some thing)\s+(?:[\w-]+\s+)?(?:{{cutting_look}}))'
gas_thing:
  note: '"a yellow green cloud", "a greenish haze": a gas cloud (a size or density word may stand between)'
  regex: '\b(?:{{gas_colour}})(?:(?:\s*-\s*|\s+|\s*(?:and|or)\s+)(?:{{gas_colour}}))*\s+(?:(?:thick|thin|low|dense|heavy|large|big|huge|small|faint|strange|odd|wispy)\s+)?(?:{{gas_shape}})'
wet_thing:
  note: '"a shiny wet something on the floor": a wet patch'
  regex: '(?:{{wet_look}})\s+(?:{{nameless}})'
unnamed_object:
  note: 'a caption that mentions an object without naming it (hints.py lets the CAM classifier''s hint name it)'
  regex: '\b(?:something|some ?thing|objects|items|things|(?:an?|the|some) (?:[\w-]+ ){0,3}?(?:object|item|thing|tool|device|shape)|(?:holding|carrying|wielding|pointing|waving|gripping|clutching)(?: up)?(?: a| an)?(?: \w+)? (?:object|thing|item|device|tool))\b'
