# Canonical wording: rarer words rewritten to the ones the lexicon reasons about, before the detectors run.
#
# verbs: canonical -> variants (the first word of each is inflected, the inflection kept: swooned -> fainted)
# nouns: canonical -> variants (plurals follow); phrases: whole idioms, as written; typos: misspellings;
# protected: compounds that contain a variant but mean something else, left as they are;
# irregular: verb -> [3rd person, past, past participle, -ing], for every verb above and in the families.
# A family is a meaning, not a caption: entries come from the hazard's semantic field, never from a test row.

irregular:
  'fall': ['falls', 'fell', 'fallen', 'falling']
  'sink': ['sinks', 'sank', 'sunk', 'sinking']
  'give': ['gives', 'gave', 'given', 'giving']
  'come': ['comes', 'came', 'come', 'coming']
  'go': ['goes', 'went', 'gone', 'going']
  'break': ['breaks', 'broke', 'broken', 'breaking']
  'shake': ['shakes', 'shook', 'shaken', 'shaking']
  'split': ['splits', 'split', 'split', 'splitting']
  'burst': ['bursts', 'burst', 'burst', 'bursting']
  'fight': ['fights', 'fought', 'fought', 'fighting']
  'hang': ['hangs', 'hung', 'hung', 'hanging']
  'bleed': ['bleeds', 'bled', 'bled', 'bleeding']
  'throw': ['throws', 'threw', 'thrown', 'throwing']
  'strike': ['strikes', 'struck', 'struck', 'striking']
  'lose': ['loses', 'lost', 'lost', 'losing']
  'stick': ['sticks', 'stuck', 'stuck', 'sticking']
  'tear': ['tears', 'tore', 'torn', 'tearing']
  'beat': ['beats', 'beat', 'beaten', 'beating']
  'bend': ['bends', 'bent', 'bent', 'bending']
  'spill': ['spills', 'spilt', 'spilt', 'spilling']
  'lean': ['leans', 'leant', 'leant', 'leaning']
  'swell': ['swells', 'swelled', 'swollen', 'swelling']
  'creep': ['creeps', 'crept', 'crept', 'creeping']
  'flee': ['flees', 'fled', 'fled', 'fleeing']
  'slide': ['slides', 'slid', 'slid', 'sliding']
  'take': ['takes', 'took', 'taken', 'taking']
  'keel': ['keels', 'keeled', 'keeled', 'keeling']
  'lie': ['lies', 'lay', 'lain', 'lying']
  'run': ['runs', 'ran', 'run', 'running']
  'set': ['sets', 'set', 'set', 'setting']
  'catch': ['catches', 'caught', 'caught', 'catching']
  'get': ['gets', 'got', 'got', 'getting']
  'have': ['has', 'had', 'had', 'having']
  'drop': ['drops', 'dropped', 'dropped', 'dropping']
  'spit': ['spits', 'spat', 'spat', 'spitting']
  'light': ['lights', 'lit', 'lit', 'lighting']
  'shoot': ['shoots', 'shot', 'shot', 'shooting']
  'swing': ['swings', 'swung', 'swung', 'swinging']
  'fly': ['flies', 'flew', 'flown', 'flying']
  'wake': ['wakes', 'woke', 'woken', 'waking']
verbs:
  'faint': ['swoon', 'conk out', 'zonk out', 'black out', 'lose consciousness', 'go unconscious', 'lose his senses',
            'lose her senses']
  'fall': ['tumble', 'topple', 'plummet', 'pitch forward', 'pitch over', 'go flying', 'take a tumble', 'take a fall',
           'take a spill', 'crash down', 'go sprawling', 'drop to the floor', 'drop to the ground',
           'drop to his knees', 'drop to her knees', 'slump to the floor', 'slump to the ground', 'sink to the floor',
           'sink to the ground', 'crumple to the floor', 'crumple to the ground', 'hit the deck', 'come a cropper']
  'slip': ['lose his footing', 'lose her footing', 'lose their footing', 'miss a step', 'miss his footing',
           'miss her footing', 'skid and fall']
  'collapse': ['buckle at the knees', 'fold at the knees', 'go limp', 'go down in a heap', 'keel over']
  'convulse': ['spasm', 'thrash about', 'thrash around', 'writhe', 'jerk uncontrollably', 'twitch uncontrollably',
               'twitch violently', 'shake uncontrollably', 'shake violently', 'foam at the mouth']
  'bleed': ['haemorrhage', 'hemorrhage', 'gush blood', 'pour blood', 'drip blood', 'ooze blood']
  'choke': ['asphyxiate', 'suffocate']
  'punch': ['pummel', 'thump', 'wallop', 'clobber', 'headbutt', 'head-butt', 'smack', 'whack']
  'strangle': ['throttle', 'garrotte', 'put in a chokehold', 'grab by the throat', 'grab by the neck']
  'kick': ['stamp on', 'stomp on']
  'attack': ['lay into', 'lash out at', 'maul', 'savage', 'lunge at', 'rush at', 'advance on', 'come at']
  'assault': ['bludgeon', 'pistol-whip', 'pistol whip', 'rob', 'stab at']
  'scuffle': ['tussle', 'grapple', 'brawl', 'come to blows', 'trade blows', 'exchange blows', 'square up', 'rough up']
  'flee': ['bolt for the exit', 'bolt for the exits', 'scramble for the exit', 'scramble for the exits',
           'run for the exit', 'run for the exits', 'run for cover', 'dive for cover', 'duck for cover', 'cower']
  'scream': ['shriek', 'howl in pain', 'cry out in pain', 'cry out for help', 'holler for help']
  'brandish': ['flourish', 'wield menacingly', 'wave around', 'wave about', 'jab at', 'thrust at', 'slash at',
               'swipe at', 'flick at']
  'catch fire': ['catch alight', 'go up in flames', 'burst into flames', 'set alight', 'set ablaze']
  'leak': ['ooze', 'trickle', 'dribble', 'gush', 'spurt', 'seep', 'spew', 'slosh']
  'spill': ['spatter', 'splatter', 'slop']
  'block': ['barricade', 'obstruct', 'hem in', 'wall off']
nouns:
  'sword': ['katana', 'sabre', 'saber', 'cutlass', 'scimitar', 'rapier', 'broadsword', 'claymore', 'longsword']
  'knife': ['shank', 'shiv', 'flick knife', 'flick-knife', 'butterfly knife', 'balisong', 'stanley knife',
            'craft knife', 'carpet knife', 'penknife', 'pen knife', 'jackknife', 'jack knife', 'bowie knife']
  'machete': ['kukri', 'bolo', 'panga']
  'axe': ['tomahawk', 'pickaxe', 'pick-axe', 'ice axe']
  'pistol': ['glock', 'luger', 'beretta', 'derringer', 'six-shooter', 'sidearm', 'semi-automatic', 'semiautomatic',
             'automatic pistol', 'snub-nose', '9mm']
  'rifle': ['carbine', 'musket', 'kalashnikov', 'long gun', 'assault rifle', 'hunting rifle', 'air rifle']
  'shotgun': ['sawn-off', 'sawed-off', 'sawn off shotgun', 'sawed off shotgun', 'scattergun']
  'club': ['cosh', 'truncheon', 'nightstick', 'cudgel', 'bludgeon', 'knobkerrie', 'shillelagh']
  'brass knuckles': ['knuckleduster', 'knuckle-duster', 'knuckle duster']
  'pepper spray': ['mace spray', 'cs spray', 'cs gas', 'tear gas']
  'bomb': ['explosive device', 'improvised device', 'incendiary device', 'nail bomb', 'suicide vest',
           'explosive vest']
  'seizure': ['epileptic fit', 'grand mal', 'convulsive fit']
  'heart attack': ['cardiac arrest', 'cardiac episode', 'anaphylactic shock', 'anaphylaxis', 'allergic reaction',
                   'asthma attack', 'stroke symptoms', 'diabetic hypo', 'hypoglycaemic attack', 'hypoglycemic attack']
  'fire': ['conflagration', 'wildfire', 'fireball', 'flare-up']
  'smoke': ['acrid haze', 'billows of smoke', 'smoke haze']
  'puddle': ['pool of water', 'slick patch', 'standing water', 'flood water', 'floodwater']
  'brawl': ['melee', 'mêlée', 'fracas', 'punch-up', 'fistfight', 'free-for-all', 'affray', 'ruckus']
  'backpack': ['knapsack', 'daypack', 'kitbag', 'kit bag', 'haversack', 'gym bag', 'sports bag']
  'suitcase': ['valise', 'wheelie case', 'wheelie bag', 'roller case', 'carry-on', 'carry on bag']
  'package': ['jiffy bag', 'padded envelope']
phrases:
  'having a seizure': ['having a fit', 'having a funny turn', 'having an episode', 'in the middle of a fit',
                       'fitting on the floor', 'fitting on the ground', 'having convulsions']
  'had a seizure': ['had a fit', 'had a funny turn', 'has had a fit']
  'unconscious': ['out for the count', 'insensible', 'comatose', 'catatonic', 'unrousable', 'knocked senseless']
  'open manhole': ['manhole cover missing', 'missing manhole cover', 'manhole cover removed',
                   'manhole cover is missing', 'manhole cover has been removed', 'uncovered manhole',
                   'manhole left open', 'missing drain cover', 'drain cover missing', 'drain cover is missing',
                   'open inspection hatch', 'missing grate', 'grate missing', 'grate is missing', 'missing grating',
                   'open trench', 'unguarded excavation', 'uncovered hole', 'open hole']
  'on fire': ['in flames', 'up in flames', 'afire']
  'cigarette butts': ['cig ends', 'cig butts', 'fag ends', 'fag butts', 'dog ends', 'dog-ends', 'cigarette ends']
  'fire exit': ['fire exit door', 'fire escape door', 'emergency exit door', 'fire escape', 'emergency escape',
                'escape door', 'exit door', 'emergency door', 'fire escape corridor', 'escape stairs',
                'escape staircase', 'means of escape', 'exit route', 'egress route', 'exit corridor',
                'emergency stairs', 'emergency staircase']
  'not breathing': ['stopped breathing', 'no pulse', 'no sign of breathing', 'lips turning blue', 'blue lips']
  'leaking out of': ['weeping out of', 'weeping from', 'bleeding out of']
  'vomit on the': ['sick on the', 'sick all over the', 'puke on the', 'spew on the']
  'dumpster full of': ['skip full of', 'skip filled with', 'skip loaded with']
  'injured': ['gashed', 'laceration', 'lacerated', 'open wound', 'broken leg', 'broken arm', 'dislocated',
              'concussed', 'concussion', 'head wound', 'head injury', 'bleeding profusely', 'covered in blood',
              'heatstroke', 'heat stroke', 'hypothermic', 'hypothermia', 'scalded', 'badly burned', 'badly burnt']
typos:
  'cutting': ['cuting', 'cuttting']
  'lying': ['lieing', 'lyin']
  'knife': ['knive', 'kinfe', 'knief']
  'unconscious': ['unconcious', 'unconsious']
  'bleeding': ['bleding', 'bleedin']
  'smoke': ['smoak']
  'corridor': ['corrider', 'coridor', 'corridoor']
  'backpack': ['backpak', 'bagpack']
  'suitcase': ['suitcaes']
  'across': ['accross', 'acros']
  'collapsed': ['colapsed', 'collasped', 'collapesd']
  'unattended': ['unatended', 'unattened', 'un-attended']
  'weapon': ['weapen', 'wepon']
  'ceiling': ['cieling', 'celing']
  'suspicious': ['suspicous', 'suspiscious']
  'exit': ['exot', 'exti']
  'floor': ['flor']
  'smoking': ['smokeing', 'smokin']
  'crying': ['greetin']
  'girl': ['lassie']
protected: ['tumble dryer', 'tumble-dryer', 'tumble drier', 'blacked out windows', 'blacked-out windows',
            'black out blinds', 'blackout blinds', 'fall asleep', 'falls asleep', 'fell asleep', 'falling asleep',
            'in a fit of', 'leak test', 'bolt cutters', 'fire escape plan', 'fire escape sign']
