# Meldungsvorlagen m_t auf Deutsch (dieselben Schlüssel wie messages.yaml; services/reasoner/messages.py).
# Niedrig: eine ruhige Frage; Mittel: "Vorsicht: ..."; Hoch: beginnt mit dem, was zu tun ist, und sagt "jetzt".
# {where} ist die Zone, in Worten gesprochen.
none: 'Alles in Ordnung in {where}. Soll ich noch etwas prüfen?'
hazards:
  sharp_object:
    Low: 'Ich habe einen scharfen Gegenstand in {where} bemerkt. Wird er zum Kochen oder Arbeiten benutzt? Bitte danach sicher verstauen.'
    Medium: 'Vorsicht: ein scharfer Gegenstand in {where}. Bitte halten Sie Abstand und fassen Sie ihn nicht an.'
    High: 'Gehen Sie jetzt weg von dem scharfen Gegenstand in {where}. Halten Sie Abstand und warnen Sie andere.'
  weapon:
    Low: 'Ich habe in {where} etwas bemerkt, das wie eine Waffe aussieht. Ist es ein Spielzeug oder eine Requisite?'
    Medium: 'Vorsicht: etwas, das wie eine Waffe aussieht, in {where}. Bitte halten Sie Abstand und gehen Sie nicht näher heran.'
    High: 'Verlassen Sie {where} jetzt und bringen Sie sich in Sicherheit. Nähern Sie sich nicht der Waffe.'
  person_down:
    Low: 'Ich habe jemanden in {where} liegen sehen. Ist alles in Ordnung? Sagen Sie ja oder Hilfe.'
    Medium: 'Vorsicht: jemand in {where} braucht vielleicht Hilfe, ist alles in Ordnung? Sagen Sie ja oder Hilfe.'
    High: 'Kümmern Sie sich jetzt um die gestürzte Person in {where}. Bleiben Sie bei ihr und bewegen Sie sie nicht.'
  distress:
    Low: 'Ist in {where} alles in Ordnung? Sagen Sie ja oder Hilfe.'
    Medium: 'Vorsicht: jemand in {where} braucht vielleicht Hilfe, ist alles in Ordnung? Sagen Sie ja oder Hilfe.'
    High: 'Bringen Sie sich jetzt in Sicherheit und halten Sie sich von {where} fern. Folgen Sie den Anweisungen des Personals.'
  fire_smoke:
    Low: 'Ich habe eine Flamme in {where} bemerkt. Wird sie beaufsichtigt? Bitte von Brennbarem fernhalten.'
    Medium: 'Vorsicht: Brandgefahr in {where}. Bitte halten Sie Abstand und lassen Sie es nicht unbeaufsichtigt.'
    High: 'Verlassen Sie {where} jetzt über den nächsten sicheren Ausgang. Benutzen Sie keine Aufzüge.'
  spill:
    Low: 'Ich habe in {where} etwas Verschüttetes bemerkt. Könnte es jemand aufwischen? Bitte achten Sie auf Ihre Schritte.'
    Medium: 'Vorsicht: in {where} ist etwas verschüttet. Bitte meiden Sie die nasse Stelle und achten Sie auf Ihre Schritte.'
    High: 'Halten Sie sich jetzt von der verschütteten Flüssigkeit in {where} fern und berühren Sie sie nicht.'
  obstruction:
    Low: 'Ich habe in {where} etwas im Weg bemerkt. Könnte es jemand bei Gelegenheit wegräumen?'
    Medium: 'Vorsicht: der Weg in {where} ist blockiert oder unsicher. Bitte halten Sie Abstand und nehmen Sie einen anderen Weg.'
    High: 'Halten Sie sich jetzt von {where} fern und nehmen Sie einen anderen Weg.'
  unattended_item:
    Low: 'Ich habe einen Gegenstand in {where} bemerkt. Gehört er jemandem hier?'
    Medium: 'Vorsicht: ein unbeaufsichtigter Gegenstand in {where}. Bitte fassen Sie ihn nicht an und halten Sie Abstand.'
    High: 'Gehen Sie jetzt weg von dem unbeaufsichtigten Gegenstand in {where}. Fassen Sie ihn nicht an.'
  trash:
    Low: 'Ich habe Abfall in {where} bemerkt. Könnte ihn jemand bei Gelegenheit aufheben?'
    Medium: 'Vorsicht: Abfall in {where}. Bitte halten Sie Abstand.'
    High: 'Halten Sie sich jetzt vom Abfall in {where} fern.'
generic:
  Low: 'Ist in {where} alles in Ordnung?'
  Medium: 'Vorsicht: ein mögliches Risiko in {where}. Bitte halten Sie Abstand.'
  High: 'Bringen Sie sich jetzt in Sicherheit, weg von {where}.'
combined:
  High: 'Warnung: {things} in {where}.'
  Medium: 'Vorsicht: {things} in {where}.'
  Low: 'Ich habe {things} in {where} bemerkt.'
and: 'und'
things:
  sharp_object: 'ein scharfer Gegenstand'
  weapon: 'eine Waffe'
  person_down: 'eine Person am Boden'
  distress: 'jemand in Not'
  fire_smoke: 'Feuer'
  spill: 'eine verschüttete Flüssigkeit'
  obstruction: 'ein versperrter Weg'
  unattended_item: 'ein unbeaufsichtigter Gegenstand'
  trash: 'Abfall'
  unknown: 'ein mögliches Risiko'
register:
  urgent: '!|\b(?:warnung|jetzt|sofort|gefahr|notfall|dringend|evakuieren|verlassen sie|bringen sie sich in sicherheit)\b'
  alert: '\b(?:vorsicht|achtung|abstand|meiden sie|nicht anfassen|fassen sie \w+ nicht an|nicht berühren|gehen sie nicht näher)\b'
