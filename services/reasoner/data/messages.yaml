# Message templates m_t per hazard and criticality, for when no LLM writes them (services/reasoner/messages.py).
#
# Character follows k (Eq. 11): Low is a calm inquiry (a question, no alarm words), Medium an alert
# ("Caution", what to avoid), High urgent: it opens with what to do, says "now", and stays under 25
# words. One to three short sentences, plain words (reading ease 70 or more). A message names only
# what the robot itself knows: never that anyone "has been notified" or "called" — the dispatcher
# adds that sentence only when a remote or coordination delivery was really routed.
# {where} is the zone, spoken in words. A possible person down or in distress is asked a question the
# robot listens for: "Are you all right? Say yes or help." (docs/incidents.md, "The robot asks and listens").
# Spanish, French and German: messages.es.yaml, messages.fr.yaml, messages.de.yaml (same keys).
none: 'All clear in {where}. Is there anything you would like me to check?'
hazards:
  sharp_object:
    Low: 'I noticed a sharp object in {where}. Is it in use for food or work? Please store it safely afterwards.'
    Medium: 'Caution: a sharp object in {where}. Please keep clear and do not handle it.'
    High: 'Move away from the sharp object in {where} now. Keep your distance and warn others.'
  weapon:
    Low: 'I noticed what looks like a weapon in {where}. Is it a toy or a prop?'
    Medium: 'Caution: what looks like a weapon in {where}. Please keep your distance and do not approach.'
    High: 'Leave {where} now and get to safety. Do not approach the weapon.'
  person_down:
    Low: 'I noticed someone lying down in {where}. Are you all right? Say yes or help.'
    Medium: 'Caution: someone in {where} may need help, are you all right? Say yes or help.'
    High: 'Check on the person down in {where} now. Stay with them and do not move them.'
  distress:
    Low: 'Is everything all right in {where}? Say yes or help.'
    Medium: 'Caution: someone in {where} may need help, are you all right? Say yes or help.'
    High: 'Get to safety now and keep away from {where}. Follow staff directions.'
  fire_smoke:
    Low: 'I noticed a flame in {where}. Is it supervised? Please keep it away from anything that burns.'
    Medium: 'Caution: a fire risk in {where}. Please keep clear and do not leave it unattended.'
    High: 'Leave {where} now by the nearest safe exit. Do not use the lifts.'
  spill:
    Low: 'I noticed a small spill in {where}. Could someone wipe it up? Please watch your step.'
    Medium: 'Caution: a spill in {where}. Please avoid the wet area and watch your step.'
    High: 'Keep away from the spill in {where} now and do not touch it.'
  obstruction:
    Low: 'I noticed something in the way in {where}. Could someone move it when they have time?'
    Medium: 'Caution: the way is blocked or unsafe in {where}. Please keep clear and use another route.'
    High: 'Stay clear of {where} now and use another route.'
  unattended_item:
    Low: 'I noticed an item in {where}. Does it belong to anyone nearby?'
    Medium: 'Caution: an unattended item in {where}. Please do not touch it and keep your distance.'
    High: 'Move away from the unattended item in {where} now. Do not touch it.'
  trash:
    Low: 'I noticed litter in {where}. Could someone pick it up when they have time?'
    Medium: 'Caution: waste in {where}. Please keep clear of it.'
    High: 'Keep clear of the waste in {where} now.'
generic:
  Low: 'Is everything all right in {where}?'
  Medium: 'Caution: a possible hazard in {where}. Please keep clear.'
  High: 'Move to safety now, away from {where}.'
# Several hazards in one frame: one message, led by the worst ("Warning: fire and a person on the floor
# in corridor 2."), then the worst hazard's own message without its opening sentence when that repeats
# the opener. `things` names each hazard as a noun phrase; `and` joins the last two.
combined:
  High: 'Warning: {things} in {where}.'
  Medium: 'Caution: {things} in {where}.'
  Low: 'I noticed {things} in {where}.'
and: 'and'
things:
  sharp_object: 'a sharp object'
  weapon: 'a weapon'
  person_down: 'a person on the floor'
  distress: 'someone in distress'
  fire_smoke: 'fire'
  spill: 'a spill'
  obstruction: 'a blocked way'
  unattended_item: 'an unattended item'
  trash: 'litter'
  unknown: 'a possible hazard'
