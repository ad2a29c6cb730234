# Plantillas de mensajes m_t en español (mismas claves que messages.yaml; services/reasoner/messages.py).
# Bajo: una pregunta tranquila; Medio: "Precaución: ..."; Alto: empieza por lo que hay que hacer y dice "ahora".
# {where} es la zona, dicha en palabras.
none: 'Todo en orden en {where}. ¿Quiere que revise algo más?'
hazards:
  sharp_object:
    Low: 'He visto un objeto cortante en {where}. ¿Se usa para cocinar o trabajar? Guárdelo en un lugar seguro después.'
    Medium: 'Precaución: hay un objeto cortante en {where}. Manténgase alejado y no lo toque.'
    High: 'Aléjese ahora del objeto cortante en {where}. Mantenga la distancia y avise a los demás.'
  weapon:
    Low: 'He visto algo que parece un arma en {where}. ¿Es un juguete o un accesorio?'
    Medium: 'Precaución: algo que parece un arma en {where}. Mantenga la distancia y no se acerque.'
    High: 'Salga de {where} ahora y póngase a salvo. No se acerque al arma.'
  person_down:
    Low: 'He visto a alguien tumbado en {where}. ¿Está bien? Diga sí o ayuda.'
    Medium: 'Precaución: alguien en {where} puede necesitar ayuda, ¿está bien? Diga sí o ayuda.'
    High: 'Atienda ahora a la persona caída en {where}. Quédese con ella y no la mueva.'
  distress:
    Low: '¿Va todo bien en {where}? Diga sí o ayuda.'
    Medium: 'Precaución: alguien en {where} puede necesitar ayuda, ¿está bien? Diga sí o ayuda.'
    High: 'Póngase a salvo ahora y aléjese de {where}. Siga las indicaciones del personal.'
  fire_smoke:
    Low: 'He visto una llama en {where}. ¿Está vigilada? Manténgala lejos de lo que pueda arder.'
    Medium: 'Precaución: riesgo de incendio en {where}. Manténgase alejado y no lo deje sin vigilancia.'
    High: 'Salga de {where} ahora por la salida segura más cercana. No use los ascensores.'
  spill:
    Low: 'He visto un pequeño derrame en {where}. ¿Alguien podría limpiarlo? Mire dónde pisa.'
    Medium: 'Precaución: hay un derrame en {where}. Evite la zona mojada y mire dónde pisa.'
    High: 'Aléjese ahora del derrame en {where} y no lo toque.'
  obstruction:
    Low: 'He visto algo que estorba en {where}. ¿Alguien podría moverlo cuando pueda?'
    Medium: 'Precaución: el paso está bloqueado o no es seguro en {where}. Manténgase alejado y use otra ruta.'
    High: 'Aléjese de {where} ahora y use otra ruta.'
  unattended_item:
    Low: 'He visto un objeto en {where}. ¿Es de alguien que esté cerca?'
    Medium: 'Precaución: un objeto sin vigilancia en {where}. No lo toque y mantenga la distancia.'
    High: 'Aléjese ahora del objeto abandonado en {where}. No lo toque.'
  trash:
    Low: 'He visto basura en {where}. ¿Alguien podría recogerla cuando pueda?'
    Medium: 'Precaución: residuos en {where}. Manténgase alejado.'
    High: 'Aléjese ahora de los residuos en {where}.'
generic:
  Low: '¿Va todo bien en {where}?'
  Medium: 'Precaución: un posible riesgo en {where}. Manténgase alejado.'
  High: 'Póngase a salvo ahora, lejos de {where}.'
combined:
  High: 'Atención: {things} en {where}.'
  Medium: 'Precaución: {things} en {where}.'
  Low: 'He visto {things} en {where}.'
and: 'y'
things:
  sharp_object: 'un objeto cortante'
  weapon: 'un arma'
  person_down: 'una persona en el suelo'
  distress: 'alguien en apuros'
  fire_smoke: 'fuego'
  spill: 'un derrame'
  obstruction: 'un paso bloqueado'
  unattended_item: 'un objeto abandonado'
  trash: 'basura'
  unknown: 'un posible riesgo'
# The register a message is written in (urgent → High, alert → Medium, else Low), as regular expressions.
register:
  urgent: '!|\b(?:ahora|atención|peligro|emergencia|inmediatamente|urgente|evacúe|salga|póngase a salvo|aléjese)\b'
  alert: '\b(?:precaución|cuidado|evite|manténgase alejad[oa]|mantenga la distancia|no (?:lo |la |los )?toque|no se acerque)\b'
