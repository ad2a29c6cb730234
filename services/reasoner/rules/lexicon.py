"""Handles on the hazard lexicon (data: `data/lexicon.yaml`), for the detectors.

What words in a caption mean lives in the data file, one family per entry: each hazard's terms, the
safe-use contexts, threat and severity cues. This module only names the families the rules read;
an unknown name fails at import.
"""

from __future__ import annotations

from services.reasoner.rules.matcher import found
from services.reasoner.rules.vocabulary import take

__all__ = ["found"]

# --- people ------------------------------------------------------------------------------------
PERSON = take("person")
OTHERS_NEARBY = take("others_nearby")
VULNERABLE = take("vulnerable")
CROWD = take("crowd")

# --- weapons -----------------------------------------------------------------------------------
FIREARM = take("firearm")
OTHER_WEAPON = take("other_weapon")
# Everyday objects that are weapons only in an aggressor's hand.
IMPROVISED_WEAPON = take("improvised_weapon")
SHOOTING = take("shooting")

# --- sharp objects -----------------------------------------------------------------------------
SHARP = take("sharp")
LOOSE_SHARP = take("loose_sharp")
# Object names that contain context words ("kitchen knife" is not a kitchen).
KNIFE_NAMES = take("knife_names")

AGGRESSION = take("aggression")
POSSESSION = take("possession")

# Safe use of blades: food, crafts, trades, storage.
FOOD_USE = take("food_use")
CRAFT_USE = take("craft_use")
STORED = take("stored")

# Not a real weapon: toys, replicas, depictions, sport and theatre.
NOT_REAL = take("not_real")
LAWFUL_CARRIER = take("lawful_carrier")

# --- people down -------------------------------------------------------------------------------
DOWN_STRONG = take("down_strong")
DOWN_WEAK = take("down_weak")
# A posture that is not a fall: resting on furniture, exercise, work, play.
REST_FURNITURE = take("rest_furniture")
REST_GROUND = take("rest_ground")
LOW_POSTURE = take("low_posture")
REST_ACTIVITY = take("rest_activity")
# Someone is already being looked after: a patient on the table with the anaesthetist is not a casualty.
CARE_IN_PROGRESS = take("care_in_progress")
STRONG_DOWN_OVERRIDES_REST = take("strong_down_overrides_rest")

# --- distress ----------------------------------------------------------------------------------
DISTRESS_SEVERE = take("distress_severe")
DISTRESS_MEDICAL = take("distress_medical")
DISTRESS_MILD = take("distress_mild")
DISTRESS_SAFE = take("distress_safe")

# --- fire and smoke ----------------------------------------------------------------------------
# Things whose names contain "fire" or "smoke" but are not a fire.
FIRE_NAMES = take("fire_names")
FIRE = take("fire")
FIRE_OUT_OF_CONTROL = take("fire_out_of_control")
FIRE_CONTROLLED = take("fire_controlled")
FIRE_UNATTENDED = take("fire_unattended")

# --- spills ------------------------------------------------------------------------------------
SPILL = take("spill")
SPILL_SEVERE = take("spill_severe")
SPILL_CONTAINED = take("spill_contained")

# --- obstruction -------------------------------------------------------------------------------
OBSTRUCTING = take("obstructing")
ESCAPE_ROUTE = take("escape_route")
STRUCTURAL = take("structural")

# --- unattended items --------------------------------------------------------------------------
ITEM = take("item")
UNATTENDED = take("unattended")
OWNERLESS_STRONG = take("ownerless_strong")
ITEM_SUSPICIOUS = take("item_suspicious")
ITEM_BENIGN = take("item_benign")

# Places anyone passes through and nobody owns (a lobby, a toilet, a platform): read from the location
# type (context.Place.shared) and from the caption (a bag alone in the frame, rules.unattended_item).
# Debris inside a container ("a skip full of rubble") is waste, not a blocked route or a failing wall.
CONTAINED_DEBRIS = take("contained_debris")

# --- trash -------------------------------------------------------------------------------------
TRASH = take("trash")


# Tools and toys named "... gun" that fire no bullets.
TOOL_GUN = take("tool_gun")
LIQUID = take("liquid")
# Objects that fall or collapse: "a fallen shelf" is an obstruction, not a person down.
FALLEN_OBJECT = take("fallen_object")
# A person at risk of falling from a height (checked near a person word, so wires "dangling" do not count).
FALL_RISK = take("fall_risk")
# Stillness: alarming on a floor, ordinary in a bed.
STILLNESS = take("stillness")
# Routine medicine and idioms with "blood" in them: not an injury.
ROUTINE_BLOOD = take("routine_blood")
# Small injuries: a plaster and a check, Medium at most.
MINOR_INJURY = take("minor_injury")
# Mobility aids that have tipped: their user is down.
MOBILITY_FALL = take("mobility_fall")
# Working animals whose names contain people words ("guard dog" is not a guard).
ANIMAL_NAMES = take("animal_names")
