# What the dispatcher itself says, per language (services/dispatcher/locale.py): mail subject and body
# labels, the honesty stage's sentences, the robot's question, the reminder, the T_max fallback's
# phrases and the messages of an escalation by reply. The reasoner writes m_t; these frame it.
# English keeps the hazards' own names in subjects (what receivers already filter on).
en:
  levels: {Low: 'Low', Medium: 'Medium', High: 'High'}
  hazards: {sharp_object: 'sharp_object', weapon: 'weapon', person_down: 'person_down', distress: 'distress',
            fire_smoke: 'fire_smoke', spill: 'spill', obstruction: 'obstruction', unattended_item: 'unattended_item',
            trash: 'trash', unknown: 'unknown', none: 'none'}
  subject: '[{level}] {reminder}{hazard} in {zone} — Sayso'
  reminder_tag: '[reminder {n}] '
  reminder: 'Reminder {n}, not yet acknowledged: {message}'
  oncall_tag: '[on-call step {n}] '
  oncall: 'On-call step {n}, not yet acknowledged: {message}'
  resolved_subject: '[Resolved] {hazard} in {zone} — Sayso'
  resolved: 'Resolved: the {hazard} in zone {zone} — {why}.'
  no_longer_seen: 'no longer seen'
  labels: {robot: 'Robot', zone: 'Zone', hazard: 'Hazard', criticality: 'Criticality', risk: 'Risk score',
           time: 'Time sensitivity', feasibility: 'Feasibility', people: 'People nearby',
           vulnerable: 'vulnerable people present', source: 'Assessed by', incident: 'Incident', why: 'Why',
           all_clear: 'all clear'}
  routed: {both: 'Staff and responders are being notified.', remote: 'Staff are being notified.',
           coordination: 'Responders are being alerted.'}
  plain: {Low: 'Please check this area.', Medium: 'Please take care and keep clear of this area.',
          High: 'Please move away from this area now.'}
  question: 'Are you all right? Say yes or help.'
  escalated: {Medium: 'Caution: someone in {where} may need help. Please check on them now.',
              High: 'Go to {where} now: someone may need help. Stay with them.'}
  fallback_unknown: 'Sayso could not assess in time what the robot sees here. Please check this area.'
  fallback_last_known: 'Sayso could not assess this scene in time. The last alert here was {level}. Please check this area.'
es:
  levels: {Low: 'Bajo', Medium: 'Medio', High: 'Alto'}
  hazards: {sharp_object: 'objeto cortante', weapon: 'arma', person_down: 'persona caída', distress: 'persona en apuros',
            fire_smoke: 'fuego o humo', spill: 'derrame', obstruction: 'obstrucción', unattended_item: 'objeto abandonado',
            trash: 'basura', unknown: 'peligro desconocido', none: 'sin peligro'}
  subject: '[{level}] {reminder}{hazard} en {zone} — Sayso'
  reminder_tag: '[recordatorio {n}] '
  reminder: 'Recordatorio {n}, aún sin confirmar: {message}'
  oncall_tag: '[guardia, paso {n}] '
  oncall: 'Guardia, paso {n}, aún sin confirmar: {message}'
  resolved_subject: '[Resuelto] {hazard} en {zone} — Sayso'
  resolved: 'Resuelto: {hazard} en la zona {zone} — {why}.'
  no_longer_seen: 'ya no se ve'
  labels: {robot: 'Robot', zone: 'Zona', hazard: 'Peligro', criticality: 'Criticidad', risk: 'Puntuación de riesgo',
           time: 'Urgencia', feasibility: 'Quién puede actuar', people: 'Personas cerca',
           vulnerable: 'hay personas vulnerables', source: 'Evaluado por', incident: 'Incidente', why: 'Motivo',
           all_clear: 'todo en orden'}
  routed: {both: 'Se está avisando al personal y a los servicios de emergencia.', remote: 'Se está avisando al personal.',
           coordination: 'Se está alertando a los servicios de emergencia.'}
  plain: {Low: 'Por favor, revise esta zona.', Medium: 'Tenga cuidado y manténgase alejado de esta zona.',
          High: 'Aléjese ahora de esta zona.'}
  question: '¿Está bien? Diga sí o ayuda.'
  escalated: {Medium: 'Precaución: alguien en {where} puede necesitar ayuda. Atiéndale, por favor.',
              High: 'Vaya ahora a {where}: alguien puede necesitar ayuda. Quédese con esa persona.'}
  fallback_unknown: 'Sayso no pudo evaluar a tiempo lo que ve el robot aquí. Por favor, revise esta zona.'
  fallback_last_known: 'Sayso no pudo evaluar esta escena a tiempo. La última alerta aquí fue {level}. Por favor, revise esta zona.'
fr:
  levels: {Low: 'Faible', Medium: 'Moyen', High: 'Élevé'}
  hazards: {sharp_object: 'objet tranchant', weapon: 'arme', person_down: 'personne à terre', distress: 'personne en détresse',
            fire_smoke: 'feu ou fumée', spill: 'flaque', obstruction: 'obstruction', unattended_item: 'objet abandonné',
            trash: 'déchets', unknown: 'danger inconnu', none: 'aucun danger'}
  subject: '[{level}] {reminder}{hazard} dans {zone} — Sayso'
  reminder_tag: '[rappel {n}] '
  reminder: "Rappel {n}, pas encore pris en charge : {message}"
  oncall_tag: '[astreinte, étape {n}] '
  oncall: "Astreinte, étape {n}, pas encore pris en charge : {message}"
  resolved_subject: '[Résolu] {hazard} dans {zone} — Sayso'
  resolved: 'Résolu : {hazard} dans la zone {zone} — {why}.'
  no_longer_seen: 'plus observé'
  labels: {robot: 'Robot', zone: 'Zone', hazard: 'Danger', criticality: 'Criticité', risk: 'Score de risque',
           time: 'Urgence', feasibility: 'Qui peut agir', people: 'Personnes à proximité',
           vulnerable: 'personnes vulnérables présentes', source: 'Évalué par', incident: 'Incident', why: 'Pourquoi',
           all_clear: 'fin d''alerte'}
  routed: {both: 'Le personnel et les secours sont prévenus.', remote: 'Le personnel est prévenu.',
           coordination: 'Les secours sont alertés.'}
  plain: {Low: 'Merci de vérifier cette zone.', Medium: "Soyez prudent et restez à l'écart de cette zone.",
          High: 'Éloignez-vous de cette zone maintenant.'}
  question: 'Tout va bien ? Dites oui ou aide.'
  escalated: {Medium: "Attention : quelqu'un dans {where} a peut-être besoin d'aide. Allez le voir, s'il vous plaît.",
              High: "Allez maintenant dans {where} : quelqu'un a peut-être besoin d'aide. Restez avec cette personne."}
  fallback_unknown: "Sayso n'a pas pu évaluer à temps ce que voit le robot ici. Merci de vérifier cette zone."
  fallback_last_known: "Sayso n'a pas pu évaluer cette scène à temps. La dernière alerte ici était {level}. Merci de vérifier cette zone."
de:
  levels: {Low: 'Niedrig', Medium: 'Mittel', High: 'Hoch'}
  hazards: {sharp_object: 'scharfer Gegenstand', weapon: 'Waffe', person_down: 'Person am Boden', distress: 'Person in Not',
            fire_smoke: 'Feuer oder Rauch', spill: 'verschüttete Flüssigkeit', obstruction: 'Hindernis',
            unattended_item: 'unbeaufsichtigter Gegenstand', trash: 'Abfall', unknown: 'unbekannte Gefahr', none: 'keine Gefahr'}
  subject: '[{level}] {reminder}{hazard} in {zone} — Sayso'
  reminder_tag: '[Erinnerung {n}] '
  reminder: 'Erinnerung {n}, noch nicht bestätigt: {message}'
  oncall_tag: '[Bereitschaft, Stufe {n}] '
  oncall: 'Bereitschaft, Stufe {n}, noch nicht bestätigt: {message}'
  resolved_subject: '[Erledigt] {hazard} in {zone} — Sayso'
  resolved: 'Erledigt: {hazard} in Zone {zone} — {why}.'
  no_longer_seen: 'nicht mehr gesehen'
  labels: {robot: 'Roboter', zone: 'Zone', hazard: 'Gefahr', criticality: 'Kritikalität', risk: 'Risikowert',
           time: 'Dringlichkeit', feasibility: 'Wer handeln kann', people: 'Personen in der Nähe',
           vulnerable: 'schutzbedürftige Personen anwesend', source: 'Bewertet von', incident: 'Vorfall', why: 'Warum',
           all_clear: 'Entwarnung'}
  routed: {both: 'Personal und Einsatzkräfte werden benachrichtigt.', remote: 'Das Personal wird benachrichtigt.',
           coordination: 'Die Einsatzkräfte werden alarmiert.'}
  plain: {Low: 'Bitte prüfen Sie diesen Bereich.', Medium: 'Bitte seien Sie vorsichtig und halten Sie Abstand.',
          High: 'Bitte verlassen Sie diesen Bereich jetzt.'}
  question: 'Ist alles in Ordnung? Sagen Sie ja oder Hilfe.'
  escalated: {Medium: 'Vorsicht: jemand in {where} braucht vielleicht Hilfe. Bitte sehen Sie nach.',
              High: 'Gehen Sie jetzt zu {where}: jemand braucht vielleicht Hilfe. Bleiben Sie bei der Person.'}
  fallback_unknown: 'Sayso konnte nicht rechtzeitig bewerten, was der Roboter hier sieht. Bitte prüfen Sie diesen Bereich.'
  fallback_last_known: 'Sayso konnte diese Szene nicht rechtzeitig bewerten. Die letzte Warnung hier war {level}. Bitte prüfen Sie diesen Bereich.'
