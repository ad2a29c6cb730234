# Incidents in time (docs/incidents.md): the packaged default of SAYSO_PERSISTENCE_FILE.
#
# persist_s        an incident seen again this long after it was first seen (or last escalated by time)
#                  escalates one level; null: it never escalates by staying
# resolve_after_s  an incident not seen for this long resolves; null: SAYSO_RESOLVE_AFTER_S (600 s), which
#                  this default leaves in charge (a site file may give a hazard its own, e.g. spill: 900)
default:
  persist_s: 900
  resolve_after_s: null
hazards:
  spill: {persist_s: 900}
  unattended_item: {persist_s: 300}
  obstruction: {persist_s: 1800}
  person_down: {persist_s: 120}
  distress: {persist_s: 300}
  fire_smoke: {persist_s: 120}
  trash: {persist_s: null}
# A hazard that worsens escalates one level at once, whatever its window.
worsening:
  rho_rise: 1.0            # ρ rose by at least this, rising at every one of the last `rising_sightings`
  rising_sightings: 3
  people_rise: 3           # this many more people than the fewest seen since the last escalation
  vulnerable_arriving: true
# Who gets a "resolved" message when an incident resolves because it was not seen for its window:
# of each recipient group, the channels and addresses that were told about it (delivered).
resolved:
  nearby: false
  remote: true
  coordination: true
