# The trials of `instruct2act bench tasks`: per task, the objects it acts on, the gold plan
# (plans.md's template, in the order the person means it) and natural phrasings written by
# hand for this benchmark. None of them is parser training material: never train on them.
# {o}, {d}, {c} are filled with the object names of the variant drawn for a trial.
pick_place:
  variants:
    - {o: can, d: tray}
    - {o: apple, d: plate}
  plan: ["reach({o})", "grasp({o})", "lift({o})", "move({o}, {d})", "place({o}, {d})", "release({o})", "retract()"]
  phrasings:
    - "would you mind moving the {o} onto the {d}"
    - "the {o} belongs on the {d}, please put it there"
    - "can you set the {o} down on the {d} for me"
    - "pop the {o} onto the {d}"
    - "I'd like the {o} on the {d}"
pick_pour:
  variants:
    - {o: bottle, c: glass}
  plan: ["reach({o})", "grasp({o})", "lift({o})", "move({o}, {c})", "tilt({o}, {c})", "place({o}, table)", "release({o})", "retract()"]
  phrasings:
    - "I'm thirsty, could you fill my {c} with some water"
    - "please pour a little water from the {o} into the {c}"
    - "top up the {c} with water, would you"
    - "can I get some water poured into the {c}"
table_cleaning:
  variants:
    - {o: sponge}
  plan: ["reach({o})", "grasp({o})", "wipe(table)", "release({o})", "retract()"]
  phrasings:
    - "the table is dirty, can you give it a wipe"
    - "please clean up the mess on the table with the {o}"
    - "wipe down the table for me"
    - "could you scrub the table clean"
pick_give:
  variants:
    - {o: can}
    - {o: apple}
  plan: ["reach({o})", "grasp({o})", "lift({o})", "move({o}, person)", "give({o}, person)", "release({o})", "retract()"]
  phrasings:
    - "could you pass me the {o}"
    - "I need the {o}, hand it over please"
    - "may I have the {o}"
    - "bring me that {o}, would you"
stir:
  variants:
    - {o: spoon, c: bowl}
  plan: ["reach({o})", "grasp({o})", "lift({o})", "move({o}, {c})", "stir({c})", "release({o})", "retract()"]
  phrasings:
    - "give the {c} a good stir"
    - "could you mix what's in the {c} with the {o}"
    - "please stir the {c} for me"
    - "use the {o} to stir the {c}"
pick_up:
  variants:
    - {o: can}
    - {o: apple}
  plan: ["reach({o})", "grasp({o})", "lift({o})"]
  phrasings:
    - "lift the {o} off the table"
    - "could you pick the {o} up"
    - "grab the {o} and hold it"
    - "take hold of the {o}"
chain2:
  variants:
    - {o: can, d: tray, g: apple}
  plan: ["reach({o})", "grasp({o})", "lift({o})", "move({o}, {d})", "place({o}, {d})", "release({o})", "retract()",
         "reach({g})", "grasp({g})", "lift({g})", "move({g}, person)", "give({g}, person)", "release({g})", "retract()"]
  phrasings:
    - "put the {o} on the {d} and then pass me the {g}"
    - "first set the {o} down on the {d}, after that hand me the {g}"
    - "move the {o} onto the {d}, then give me the {g}"
chain3:
  variants:
    - {o: can, d: tray, g: apple, t: sponge}
  plan: ["reach({o})", "grasp({o})", "lift({o})", "move({o}, {d})", "place({o}, {d})", "release({o})", "retract()",
         "reach({g})", "grasp({g})", "lift({g})", "move({g}, person)", "give({g}, person)", "release({g})", "retract()",
         "reach({t})", "grasp({t})", "wipe(table)", "release({t})", "retract()"]
  phrasings:
    - "put the {o} on the {d}, then hand me the {g}, and then wipe the table"
    - "place the {o} on the {d}, give me the {g} and after that clean the table with the {t}"
    - "first the {o} onto the {d}, then pass me the {g}, then wipe down the table"
