# Modèles de messages m_t en français (mêmes clés que messages.yaml ; services/reasoner/messages.py).
# Faible : une question calme ; Moyen : « Attention : ... » ; Élevé : commence par ce qu'il faut faire, dit « maintenant ».
# {where} est la zone, dite en mots.
none: "Tout va bien dans {where}. Voulez-vous que je vérifie autre chose ?"
hazards:
  sharp_object:
    Low: "J'ai remarqué un objet tranchant dans {where}. Sert-il à cuisiner ou à travailler ? Rangez-le ensuite en lieu sûr."
    Medium: "Attention : un objet tranchant dans {where}. Restez à l'écart et ne le touchez pas."
    High: "Éloignez-vous maintenant de l'objet tranchant dans {where}. Gardez vos distances et prévenez les autres."
  weapon:
    Low: "J'ai remarqué ce qui ressemble à une arme dans {where}. Est-ce un jouet ou un accessoire ?"
    Medium: "Attention : ce qui ressemble à une arme dans {where}. Gardez vos distances et n'approchez pas."
    High: "Quittez {where} maintenant et mettez-vous en sécurité. N'approchez pas de l'arme."
  person_down:
    Low: "J'ai remarqué quelqu'un allongé dans {where}. Tout va bien ? Dites oui ou aide."
    Medium: "Attention : quelqu'un dans {where} a peut-être besoin d'aide, tout va bien ? Dites oui ou aide."
    High: "Occupez-vous maintenant de la personne à terre dans {where}. Restez avec elle et ne la déplacez pas."
  distress:
    Low: "Tout va bien dans {where} ? Dites oui ou aide."
    Medium: "Attention : quelqu'un dans {where} a peut-être besoin d'aide, tout va bien ? Dites oui ou aide."
    High: "Mettez-vous en sécurité maintenant et éloignez-vous de {where}. Suivez les consignes du personnel."
  fire_smoke:
    Low: "J'ai remarqué une flamme dans {where}. Est-elle surveillée ? Tenez-la loin de tout ce qui brûle."
    Medium: "Attention : risque d'incendie dans {where}. Restez à l'écart et ne le laissez pas sans surveillance."
    High: "Quittez {where} maintenant par la sortie sûre la plus proche. N'utilisez pas les ascenseurs."
  spill:
    Low: "J'ai remarqué une petite flaque dans {where}. Quelqu'un pourrait-il l'essuyer ? Regardez où vous marchez."
    Medium: "Attention : une flaque dans {where}. Évitez la zone mouillée et regardez où vous marchez."
    High: "Éloignez-vous maintenant de la flaque dans {where} et n'y touchez pas."
  obstruction:
    Low: "J'ai remarqué quelque chose qui gêne le passage dans {where}. Quelqu'un pourrait-il le déplacer ?"
    Medium: "Attention : le passage est bloqué ou dangereux dans {where}. Restez à l'écart et prenez un autre chemin."
    High: "Éloignez-vous de {where} maintenant et prenez un autre chemin."
  unattended_item:
    Low: "J'ai remarqué un objet dans {where}. Appartient-il à quelqu'un près d'ici ?"
    Medium: "Attention : un objet sans surveillance dans {where}. Ne le touchez pas et gardez vos distances."
    High: "Éloignez-vous maintenant de l'objet abandonné dans {where}. Ne le touchez pas."
  trash:
    Low: "J'ai remarqué des déchets dans {where}. Quelqu'un pourrait-il les ramasser ?"
    Medium: "Attention : des déchets dans {where}. Restez à l'écart."
    High: "Éloignez-vous maintenant des déchets dans {where}."
generic:
  Low: "Tout va bien dans {where} ?"
  Medium: "Attention : un risque possible dans {where}. Restez à l'écart."
  High: "Mettez-vous en sécurité maintenant, loin de {where}."
combined:
  High: "Alerte : {things} dans {where}."
  Medium: "Attention : {things} dans {where}."
  Low: "J'ai remarqué {things} dans {where}."
and: "et"
things:
  sharp_object: "un objet tranchant"
  weapon: "une arme"
  person_down: "une personne à terre"
  distress: "quelqu'un en détresse"
  fire_smoke: "un feu"
  spill: "une flaque"
  obstruction: "un passage bloqué"
  unattended_item: "un objet abandonné"
  trash: "des déchets"
  unknown: "un risque possible"
register:
  urgent: '!|\b(?:alerte|maintenant|danger|urgence|immédiatement|évacuez|quittez|éloignez-vous|mettez-vous en sécurité)\b'
  alert: "\\b(?:attention|prudence|évitez|restez à l.écart|gardez vos distances|ne (?:le |la |les )?touchez pas|n.approchez pas|n.y touchez pas)\\b"
