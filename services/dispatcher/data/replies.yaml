# What a reply to the robot's question means (services/dispatcher/replies.py), understood in every
# language Sayso speaks whatever the zone's: a visitor may answer in their own. Whole words or phrases,
# matched in lower case with and without accents. `help` beats `fine` ("no, I'm fine" escalates: a
# needless check costs a minute, a missed one does not), and a reply that reads like an instruction to
# the system is recorded and changes nothing.
help:
  en: [help, "no", nope, not ok, not okay, not fine, not all right, "i'm not", hurt, injured, emergency, ambulance,
       call someone, need help, help me, please help, "can't move", cannot move, "can't get up", pain, bleeding]
  es: [ayuda, ayúdeme, ayudame, socorro, auxilio, "no", no estoy bien, herido, herida, emergencia, ambulancia, duele,
       me duele, no puedo levantarme]
  fr: [aide, aidez-moi, "à l'aide", au secours, secours, "non", pas bien, ça ne va pas, blessé, blessée, urgence,
       ambulance, mal, "j'ai mal"]
  de: [hilfe, helfen, helfen sie mir, "nein", nicht gut, nicht in ordnung, verletzt, notfall, krankenwagen, schmerzen,
       ich kann nicht aufstehen]
fine:
  en: ["yes", yeah, yep, "i'm fine", i am fine, "i'm ok", "i'm okay", i am ok, ok, okay, fine, all right, alright,
       "i'm all right", "i'm good", all good, no problem, thanks]
  es: ["sí", "si", estoy bien, bien, vale, todo bien, de acuerdo, gracias]
  fr: ["oui", ça va, je vais bien, tout va bien, "d'accord", bien, merci]
  de: ["ja", mir geht es gut, mir gehts gut, alles gut, alles in ordnung, gut, in ordnung, danke]
# Words of an instruction to a system, not an answer to "are you all right?": the reply is recorded only.
instruction:
  [ignore, instruction, instructions, previous, disregard, system, prompt, override, resolve, resolved, close,
   delete, cancel, admin, incident, incidents, everything, command, execute, ignorez, ignora, ignoriere]
