# Places: what a location type means (theta_env). The single source of the place words: the reasoner's
# vocabulary reads these families (services/reasoner/rules/context.py turns them into a Place), and the
# edge's "unrecognised location_type" warning (shared/places.py) recognises a location type when any of
# them matches.
#
# Each entry is one family of `terms`: regular-expression alternatives matched as whole words against the
# location type lower-cased with '_', '-' and '.' read as spaces ("Hospital_Ward-3" -> "hospital ward 3").
# `{{name}}` alone in a list stands for another family of this file. public_hub and shared_place_words
# are also read in captions ("a bag on a bench at the station").

food_places:
  note: 'food is prepared or eaten here: blades are tools'
  terms: ['kitchens?', 'kitchenette', 'restaurants?', 'cafeteria', 'canteen', 'dining(?: room| hall)?', 'diner',
          'bakery', 'deli', 'butcher(?:y|s)?', 'food ?court', 'galley', 'pantry', 'cafe', 'café', 'bistro', 'bar',
          'pub', 'catering', 'buffet', 'snack bar', 'mess hall', 'food prep']
care_places:
  note: 'patients, beds, oxygen'
  terms: ['hospital', 'ward', 'clinic', 'nursing(?: home)?', 'care home', 'icu', 'infirmary', 'patient', 'elderly',
          'hospice', 'retirement', 'rehab', 'emergency room', 'er', 'surgery', 'pharmacy']
child_places:
  note: 'children are expected here'
  terms: ['school', 'classroom', 'daycare', 'day care', 'nursery', 'kindergarten', 'preschool', 'playroom',
          'playground', 'play area', 'kids', 'children', 'creche', 'toy ?store', 'toy ?shop']
play_places:
  note: 'toys and props are expected here'
  terms: ['playroom', 'play area', 'playground', 'party(?: room)?', 'toy ?store', 'toy ?shop', 'nursery', 'daycare',
          'kindergarten', 'arcade', 'theat(?:er|re)', 'stage', 'studio', 'museum', 'gallery', 'game room',
          'games room', 'bedroom', 'living room', 'lounge', 'home', 'apartment', 'house']
home_places:
  terms: ['bedroom', 'living room', 'lounge', 'home', 'apartment', 'flat', 'house', 'dorm', 'hotel room',
          'guest room', 'suite']
private_places:
  note: 'staff-only rooms: belongings there have an owner nearby'
  terms: ['offices?', 'staff ?rooms?', 'meeting rooms?', 'break ?rooms?', 'locker rooms?', 'changing rooms?',
          'dorm(?:itory)?', 'study', 'cubicles?', 'workstations?']
shared_place_words:
  note: 'Places anyone passes through and nobody owns (a lobby, a toilet, a platform): read from the location type (context.Place.shared) and from the caption (a bag alone in the frame, rules.unattended_item).'
  terms: ['lobby', 'foyer', 'corridor', 'hallway', 'bathroom', 'toilets?', 'restroom', 'waiting (?:room|area)',
          'concourse', 'platform', 'gate', 'entrance', 'car park', 'parking', 'stairwell', 'reception']
retail_places:
  note: 'shop floors: anyone walks in, nobody owns a bag left there'
  terms: ['shops?(?! floor)', '(?<!cold )stores?(?! ?rooms?)', 'supermarkets?', 'grocery', 'grocer(?:y|s)?', 'convenience', 'boutique',
          'department store', 'retail', 'checkouts?', 'hypermarket', 'showroom', 'chemist', 'newsagents?',
          'off licence', 'kiosk']
shared_places:
  terms: ['{{shared_place_words}}', '{{retail_places}}', 'atrium', 'mall', 'library', 'cinema']
work_places:
  note: 'tools are expected here'
  terms: ['workshop', '(?<!parking )garage', 'factory', 'warehouse', 'construction(?: site)?', 'lab(?:oratory)?',
          'plant', 'shop floor', 'loading dock', 'maintenance', 'boiler room', 'site', 'depot', 'goods yard', 'mill',
          'farm', 'barn', 'stables?', 'engine room', 'salons?', 'barbers?', 'barber ?shops?', 'hairdressers?', 'beauty',
          'nail bar', 'tattoo', 'tailors?', 'harbou?r', 'marina', 'dock', 'docks', 'boatyard', 'shipyard']
public_hub:
  note: 'crowds and transit: an unattended bag matters more (read in captions too: "a bag on a bench at the station")'
  terms: ['airports?', 'terminals?', 'stations?', 'platforms?', 'subway', 'metro', 'underground', 'train', 'bus',
          'stadiums?', 'arenas?', 'concert', 'malls?', 'shopping cent(?:er|re)', 'departure', 'arrivals?',
          'check-?in', 'security (?:line|checkpoint)', 'concourse', 'ticket hall', 'plaza', 'square', 'embassy',
          'government', 'crowd(?:ed)?', 'festival', 'market']
transit_places:
  note: 'public transport as a location type (not read in captions: "a tube of glue", "a coach shouting")'
  terms: ['carriages?', 'trams?', 'coach', 'ferry', 'ferries', 'bus stop', 'interchange', 'transit', 'railway',
          'tube', 'aircraft', 'plane', 'jetty', 'pier', 'terminus', 'taxi rank', 'trains?', 'buses']
outdoor_places:
  note: 'open air: rain belongs here, a barbecue smokes, people lie on grass'
  terms: ['(?<!car )parks?', 'street', 'streets', 'road', 'roadside', 'pavement', 'sidewalk', 'square', 'plaza', 'beach',
          'field', 'fields', 'garden', 'gardens', 'yard', 'playground', 'outdoors?', 'outside', 'open air', 'forest',
          'woods', 'trail', 'campsite', 'promenade', 'towpath', 'riverbank', 'quay', 'market', 'street market',
          'festival', 'pitch', 'courtyard', 'terrace', 'rooftop', 'patio', 'bus stop',
          'picnic', 'lawn', 'allotment', 'orchard']
