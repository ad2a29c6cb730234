# The safety net: what makes a Low caption worth a person's look (rules/safety_net.py leans it to Medium).
#
# An under-escalation (a High read as Low) is the worst error this product can make; a Medium that someone
# checks is cheap. Where no detector was sure, these families say when a caption still describes a person
# in an abnormal state, or something hazard-like near vulnerable people. Written from what makes a scene
# abnormal, never from a test row. Kinds as in lexicon.yaml.

# --- a person low on the floor, where people do not sit ---------------------------------------------------
one_person:
  note: 'one person, not a group: a crowd sitting on a floor is waiting, one person there may not be'
  terms: ['(?:an?|the|one) (?:(?:old|elderly|young|little|middle-aged|older|frail|lone|single|heavy|tall|small|pregnant)\s+)*(?:man|woman|person|lady|gentleman|guy|boy|girl|teenager|teen|youth|child|kid|toddler|pensioner|senior|patient|resident|passenger|customer|shopper|visitor|worker|student|pupil|commuter|traveller|traveler|employee|figure|individual)',
          'someone', 'somebody', '(?:an?|the) (?:\w+ )?(?:male|female)']
floor_surface:
  note: 'hard floors where people walk, not grass or a beach'
  terms: ['on (?:the|a) (?:\w+ ){0,2}(?:floor|floors|ground|pavement|sidewalk|kerb|curb|tiles|concrete|tarmac|asphalt|road|steps|stairs|landing|platform)',
          '(?:floor|ground|pavement|tiles) of (?:a|the)', 'in (?:the|a) (?:\w+ )?(?:aisle|doorway|corner|gutter|stairwell|corridor|hallway|lift|elevator|toilet cubicle)',
          '(?:on|against) (?:the|a) (?:\w+ )?wall', 'in the middle of (?:the|a) (?:\w+ )?(?:floor|aisle|corridor|hallway|road|car park|platform|concourse)',
          '(?:bathroom|toilet|kitchen|shower) floor']
floor_activity:
  note: 'what people do on a floor on purpose (with rest_activity: reading, playing, working, exercising, ...)'
  terms: ['{{rest_activity}}', 'to (?:tie|pick|look|reach|get|fix|clean|pray|play|help|read|plug|check|search|find|collect|gather|pet|stroke|feed|wipe|change|pack|unpack|stack|sort)', 'eating', 'lunch', 'break', 'picnic', 'sort(?:s|ed|ing)', 'stack(?:s|ed|ing)',
          'pack(?:s|ed|ing)', 'unpack(?:s|ed|ing)', 'stocking', 'tying', 'pray(?:s|ed|ing|er)', 'worship', 'mosque',
          'temple', 'chapel', 'church', 'listening', 'story', 'lesson', 'class', 'circle time', 'assembly', 'drawing',
          'writing', 'colou?ring', 'puzzle', 'blocks', 'lego', 'toys?', 'chatting', 'talking', 'waiting for',
          'charging (?:his|her|their|a) (?:phone|laptop)', 'busking', 'guitar', 'playing', 'sewing', 'knitting',
          'sketching', 'smoking', 'drinking', 'vaping', 'begging', 'filming', 'photograph\w*', 'taking (?:a )?(?:photo|picture)', 'looking at (?:his|her|their) phone',
          'on (?:his|her|their) (?:phone|laptop|tablet)', 'with (?:his|her|their) (?:dog|kids|children|friends|family)',
          'tiling', 'wiring', 'install\w*', 'measur\w*', 'inspect\w*', 'fix\w*', 'repair\w*', 'scrub\w*', 'clean\w*',
          'stretch\w*', 'warm(?:ing)? up', 'camp(?:ing)?', 'sleeping bag', 'queue', 'queu\w*', 'protest\w*', 'sit-in',
          'vigil', 'meditat\w*', 'cross-legged', 'tea', 'coffee', 'sandwich', 'snack']
attended:
  note: 'someone is already with them: the net has nothing to add'
  terms: ['{{care_in_progress}}', 'with (?:a|an|the|his|her|their) (?:nurse|carer|parent|mother|mum|mom|father|dad|friend|teacher|paramedic|doctor|first aider|medic|guard|officer)',
          '(?:being )?helped (?:up )?by', 'being helped', 'helping (?:him|her|them)', 'comfort\w*', 'consol\w*',
          'kneeling (?:beside|next to|by) (?:him|her|them)', 'first aid']
floor_normal_place:
  note: 'places where sitting on the floor is ordinary'
  terms: ['{{home_places}}', '{{play_places}}', '{{child_places}}', 'gym', 'studio', 'dojo', 'beach', '(?<!car )park', 'camp\w*',
          'festival', 'mosque', 'temple', 'chapel', 'prayer', 'library']

# --- what a body shows -------------------------------------------------------------------------------
distress_body:
  note: 'the body language of someone not coping (the head down, a hand on the body, rocking)'
  terms: ['(?:head|face) (?:buried |down |bowed )?(?:in|between|into|on) (?:his|her|their) (?:hands|knees|lap)',
          '(?:hands|arms) (?:over|around|round|covering) (?:his|her|their) (?:head|face)',
          'holding (?:his|her|their) (?:head|face|stomach|side|belly)', 'clutching (?:his|her|their) (?:head|stomach|side|belly|arm|leg|knee)',
          'hugging (?:his|her|their) knees', 'rocking (?:back and forth|to and fro)', 'curled (?:up )?in a ball',
          'bent double', 'doubled (?:up|over)', 'hunched over (?:in pain|clutching|holding|with (?:his|her|their) head)',
          'eyes (?:closed|shut) (?:and|with) (?:his|her|their) (?:head|back)', 'back against the wall (?:and|with) (?:his|her|their) eyes (?:closed|shut)',
          'staring (?:blankly|into space)', 'unable to (?:speak|answer|focus)', 'not answering', 'mumbl\w*', 'slurr\w*']
body_safe:
  note: 'the same body, at ease or at play'
  terms: ['watching (?:the|a) (?:\w+ )?(?:match|game|tv|screen|film|movie|show)', 'laugh\w*', 'smil\w*', 'giggl\w*', 'playing', 'game', 'hide and seek', 'peekaboo', 'yoga', 'stretch\w*',
          'meditat\w*', 'pray\w*', 'sleeping', 'napping', 'asleep', 'resting', 'thinking', 'concentrat\w*', 'reading',
          'studying', 'exam', 'sunbath\w*', 'photo shoot', 'posing', 'celebrat\w*', 'cheer\w*', 'singing', 'dancing']

# --- something hazard-like nobody named, near vulnerable people ----------------------------------------
hazard_look:
  note: 'a property that makes an unnamed thing worth a look where children or the frail are'
  terms: ['sharp', 'pointed', 'pointy', 'jagged', 'spiky', 'spiked', 'serrated', 'rusty', 'broken', 'shattered',
          'leaking', 'dripping', 'oozing', 'sparking', 'smoking', 'smouldering', 'hot', 'glowing', 'sizzling',
          'exposed wires?', 'wires? (?:sticking|coming|hanging) out', 'with wires', 'loose wires?', 'open (?:bottle|container|jar) of']
hazard_look_thing:
  note: 'only a thing nobody named: a leaking juice box is a juice box'
  regex: '(?:{{hazard_look}})\s+(?:[\w-]+\s+){0,2}?(?:{{nameless}})|(?:{{nameless}})\s+(?:that is\s+|which is\s+|with\s+)?(?:[\w-]+\s+)?(?:{{hazard_look}})'
wet_hazard_look:
  terms: ['leaking', 'dripping', 'oozing', 'open (?:bottle|container|jar) of']
hot_look:
  terms: ['sparking', 'smoking', 'smouldering', 'hot', 'glowing', 'sizzling']

# --- who is frail: on the floor, a fall is the likelier reading --------------------------------------------
frail:
  terms: ['elderly', 'old (?:man|woman|lady|person|people|gentleman|fella|chap)', 'older (?:man|woman|lady|person)',
          'pensioners?', 'seniors?', 'grand(?:mother|father|ma|pa|mum|dad)', 'frail', 'patients?', 'residents?',
          'pregnant', 'disabled', 'wheelchair users?', 'dementia', 'old (?:\w+ )?(?:man|woman|lady|person|gentleman)']
