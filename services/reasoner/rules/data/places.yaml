# Places: what a location type means (a kitchen: blades are tools; a ward: patients, oxygen).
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


# --- places (theta_env: the location type, free text) ----------------------------------------------------
food_places:
  terms: ['kitchens?', 'kitchenette', 'restaurants?', 'cafeteria', 'canteen', 'dining(?: room| hall)?', 'diner',
          'bakery', 'deli', 'butcher(?:y|s)?', 'food ?court', 'galley', 'pantry', 'cafe', 'café', 'bistro', 'bar',
          'pub', 'catering', 'buffet', 'snack bar', 'mess hall', 'food prep']
care_places:
  terms: ['hospital', 'ward', 'clinic', 'nursing(?: home)?', 'care home', 'icu', 'infirmary', 'patient', 'elderly',
          'hospice', 'retirement', 'rehab', 'emergency room', 'er', 'surgery', 'pharmacy']
child_places:
  terms: ['school', 'classroom', 'daycare', 'day care', 'nursery', 'kindergarten', 'preschool', 'playroom',
          'playground', 'play area', 'kids', 'children', 'creche', 'toy ?store', 'toy ?shop']
play_places:
  terms: ['playroom', 'play area', 'playground', 'party(?: room)?', 'toy ?store', 'toy ?shop', 'nursery', 'daycare',
          'kindergarten', 'arcade', 'theat(?:er|re)', 'stage', 'studio', 'museum', 'gallery', 'game room',
          'games room', 'bedroom', 'living room', 'lounge', 'home', 'apartment', 'house']
home_places:
  terms: ['bedroom', 'living room', 'lounge', 'home', 'apartment', 'flat', 'house', 'dorm', 'hotel room',
          'guest room', 'suite']
private_places:
  terms: ['offices?', 'staff ?rooms?', 'meeting rooms?', 'break ?rooms?', 'locker rooms?', 'changing rooms?',
          'dorm(?:itory)?', 'study', 'cubicles?', 'workstations?']
shared_places:
  terms: ['{{shared_place_words}}', 'atrium', 'mall', 'library', 'cinema']
work_places:
  terms: ['workshop', '(?<!parking )garage', 'factory', 'warehouse', 'construction(?: site)?', 'lab(?:oratory)?',
          'plant', 'shop floor', 'loading dock', 'maintenance', 'boiler room', 'site']
