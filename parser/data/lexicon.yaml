# The vocabulary of the parser's dataset generator (parser/data/generate.py): object mentions,
# verb forms, phrasing families, connectives, politeness, rambling, out-of-domain requests,
# foreign text and noise. generate.py composes sentences from these lists, drawing from them
# in order with seeded random streams, so an edit to a list a split reads changes that split
# (even reordering one): after one, regenerate with
# `python -m instruct2act.parser.data.generate --seed 0` and retrain, since the shipped
# splits and weights were made from this file as it is.
#
# Every word and table name is double-quoted (YAML reads some bare words, such as no, yes,
# on and off, as booleans); the fields of a family or connective (name, held_out, patterns,
# pattern, reversed, order) are not.
#
# Material is of three kinds: the development material (training and validation; items with
# held_out: true and the TEST_* lists are the test split's held-out material), the broader
# training material (*_B, extra generated rows only) and the selection material (*_S, SEL_*,
# the selection split only).

# ---------------------------------------------------------------- object mentions
"NOUNS":
  "bottle": ["bottle", "water bottle", "flask", "plastic bottle", "drink bottle"]
  "glass": ["glass", "tumbler", "beaker", "drinking glass", "water glass"]
  "mug": ["mug", "cup", "coffee cup", "cup of tea", "tea mug", "teacup"]
  "bowl": ["bowl", "soup bowl", "deep dish", "cereal bowl", "mixing bowl"]
  "spoon": ["spoon", "teaspoon", "tablespoon", "metal spoon"]
  "sponge": ["sponge", "cloth", "rag", "dishcloth", "scrubber", "wipe", "cleaning cloth"]
  "tray": ["tray", "serving tray", "tea tray"]
  "plate": ["plate", "saucer", "flat dish", "dinner plate", "side plate"]
  "box": ["box", "crate", "container", "bin", "storage box", "cardboard box"]
  "can": ["can", "tin", "soda can", "coke can", "drink can", "tin can"]
  "apple": ["apple", "green apple", "red apple", "piece of fruit"]
  "marker": ["marker", "pen", "sharpie", "felt-tip", "felt tip pen", "marker pen"]
"ADJ": ["red", "blue", "green", "white", "black", "yellow", "grey", "orange", "pink", "small", "big",
  "large", "little", "tall", "short", "plastic", "metal", "ceramic", "empty", "clean", "dirty", "old",
  "new", "purple", "shiny"]
"TEST_ADJ": ["brown", "silver", "striped", "chipped", "heavy"]
"PLACES": ["on the left", "on the right", "in front of you", "at the back", "near the edge", "by the sink",
  "by the window", "in the middle", "closest to you", "over there", "on the shelf", "at the far end"]
"TEST_PLACES": ["nearest the wall", "by the bed", "on the trolley"]
"RELPOS": ["next to the {x}", "beside the {x}", "behind the {x}", "near the {x}", "by the {x}",
  "from the {x}"]
"TEST_RELPOS": ["to the left of the {x}", "left of the {x}"]
"POSS": ["my", "her", "his", "the patient's", "the nurse's", "your", "our"]
"PERSON": ["me", "the patient", "the nurse", "the doctor", "him", "her", "them", "us"]
"TEST_PERSON": ["the lady", "the gentleman", "the visitor", "my colleague"]
"SURFACES": ["table", "counter", "bench", "desk", "work surface", "tabletop", "countertop", "kitchen table",
  "worktop", "bedside table"]
"LIQUIDS": ["water", "juice", "milk", "tea", "coffee", "soda", "lemonade", "orange juice"]
"CONTENTS": ["tea", "coffee", "soup", "sugar", "milk", "mixture", "porridge", "batter", "drink"]
# prepositions before each destination
"ON":
  "tray": ["on", "onto", "on top of"]
  "plate": ["on", "onto", "on top of"]
  "table": ["on", "onto", "back on", "down on"]
  "box": ["in", "into", "inside"]
  "bowl": ["in", "into", "inside"]
  "mug": ["in", "into"]
  "glass": ["in", "into"]
  "?": ["on", "in"]
"VESSELS": ["bottle", "mug", "glass", "can", "bowl"]
# what the table is called when it is a destination
"TABLE_NAMES": ["table", "counter", "desk", "table top", "kitchen table"]
# what stands for a slot an instruction leaves out ("put it over there"); repeats weigh a word
"MISSING_NP": ["it", "it", "this", "that", "that one", "this one"]
"MISSING_IN_D": ["over there", "there", "somewhere", "in it", "on that", "on there", "in there"]
"MISSING_D": ["there", "over there", "somewhere else", "that one"]

# ---------------------------------------------------------------- verb forms
# verb: [gerund, perfect]; every <verb> of a pattern is one of these (or of IRREGULAR_B / _S)
"IRREGULAR":
  "put": ["putting", "put"]
  "set": ["setting", "set"]
  "give": ["giving", "given"]
  "take": ["taking", "taken"]
  "bring": ["bringing", "brought"]
  "get": ["getting", "got"]
  "hold": ["holding", "held"]
  "lay": ["laying", "laid"]
  "stick": ["sticking", "stuck"]
  "leave": ["leaving", "left"]
  "drop": ["dropping", "dropped"]
  "grab": ["grabbing", "grabbed"]
  "stir": ["stirring", "stirred"]
  "mop": ["mopping", "mopped"]
  "pop": ["popping", "popped"]
  "tip": ["tipping", "tipped"]
  "top": ["topping", "topped"]
  "shift": ["shifting", "shifted"]
  "use": ["using", "used"]
  "place": ["placing", "placed"]
  "move": ["moving", "moved"]
  "wipe": ["wiping", "wiped"]
  "hand": ["handing", "handed"]
  "pass": ["passing", "passed"]
  "lift": ["lifting", "lifted"]
  "raise": ["raising", "raised"]
  "pick": ["picking", "picked"]
  "fill": ["filling", "filled"]
  "pour": ["pouring", "poured"]
  "add": ["adding", "added"]
  "clean": ["cleaning", "cleaned"]
  "mix": ["mixing", "mixed"]
  "fetch": ["fetching", "fetched"]
  "scrub": ["scrubbing", "scrubbed"]
  "polish": ["polishing", "polished"]
  "deliver": ["delivering", "delivered"]
  "offer": ["offering", "offered"]
  "transfer": ["transferring", "transferred"]
  "empty": ["emptying", "emptied"]
  "whisk": ["whisking", "whisked"]
  "swirl": ["swirling", "swirled"]
  "load": ["loading", "loaded"]
  "store": ["storing", "stored"]
  "relocate": ["relocating", "relocated"]
  "decant": ["decanting", "decanted"]
  "serve": ["serving", "served"]
  "splash": ["splashing", "splashed"]
  "grip": ["gripping", "gripped"]
  "hoist": ["hoisting", "hoisted"]
  "seize": ["seizing", "seized"]
  "collect": ["collecting", "collected"]
  "sponge": ["sponging", "sponged"]
  "dust": ["dusting", "dusted"]
  "wash": ["washing", "washed"]
  "blend": ["blending", "blended"]
  "return": ["returning", "returned"]
  "carry": ["carrying", "carried"]
  "tidy": ["tidying", "tidied"]
  "rest": ["resting", "rested"]
  "sit": ["sitting", "sat"]
  "stand": ["standing", "stood"]
  "slide": ["sliding", "slid"]
  "let": ["letting", "let"]
  "make": ["making", "made"]
  "pack": ["packing", "packed"]
  "plonk": ["plonking", "plonked"]
  "shove": ["shoving", "shoved"]
  "slip": ["slipping", "slipped"]
  "toss": ["tossing", "tossed"]
  "chuck": ["chucking", "chucked"]
  "refill": ["refilling", "refilled"]
  "freshen": ["freshening", "freshened"]
  "give_": ["giving", "given"]
  "run": ["running", "run"]
# the syllables of made-up verbs (generate.pseudo_verb)
"PSEUDO_ONSET": ["b", "bl", "br", "d", "dr", "f", "fl", "fr", "g", "gl", "gr", "k", "kl", "kr", "l", "m",
  "n", "p", "pl", "pr", "r", "s", "sk", "sl", "sm", "sn", "sp", "st", "str", "sw", "t", "tr", "v", "w", "z"]
"PSEUDO_NUCLEUS": ["a", "e", "i", "o", "u", "ai", "ee", "oo", "ou", "ea"]
"PSEUDO_CODA": ["", "b", "ck", "d", "f", "g", "k", "l", "m", "n", "nd", "nk", "p", "rf", "rk", "rm", "sh",
  "sk", "st", "t", "x", "zz"]

# ---------------------------------------------------------------- phrasing families
# Each family: name, held_out, patterns. Slots: {o} {d} {c} {t} {p} {s} {liq} {in_d}
# ({in_d} = preposition + destination), {cont}. <verb> is inflected by generate.conj().
"FAMILIES":
  "pick_up":
    - name: "pickup"
      held_out: false
      patterns: ["<pick> up {o}", "<pick> {o} up", "<pick> {o}"]
    - name: "grab"
      held_out: false
      patterns: ["<grab> {o}", "<grab> hold of {o}", "<grab> {o} for me"]
    - name: "lift"
      held_out: false
      patterns: ["<lift> {o}", "<lift> {o} up", "<raise> {o}", "<lift> {o} off the table"]
    - name: "take"
      held_out: false
      patterns: ["<take> {o}", "<take> hold of {o}", "<take> {o} and <hold> it"]
    - name: "getcollect"
      held_out: false
      patterns: ["<get> hold of {o}", "<collect> {o}", "<pick> {o} up and <hold> it"]
    - name: "hoist"
      held_out: true
      patterns: ["<hoist> {o}", "<hoist> up {o}", "<seize> {o}"]
    - name: "grip"
      held_out: true
      patterns: ["<grip> {o} and <lift> it", "<hold> {o} up in the air", "<take> {o} in your gripper"]
  "pick_place":
    - name: "put"
      held_out: false
      patterns: ["<put> {o} {in_d}", "<place> {o} {in_d}", "<put> {o} down {in_d}"]
    - name: "move"
      held_out: false
      patterns: ["<move> {o} to {d}", "<move> {o} over to {d}", "<transfer> {o} to {d}",
        "<move> {o} {in_d}"]
    - name: "pickput"
      held_out: false
      patterns: ["<pick> up {o} and <put> it {in_d}", "<grab> {o} and <place> it {in_d}",
        "<take> {o} and <put> it {in_d}", "<pick> {o} up and <set> it {in_d}"]
    - name: "set"
      held_out: false
      patterns: ["<set> {o} {in_d}", "<set> {o} down {in_d}", "<rest> {o} {in_d}"]
    - name: "drop"
      held_out: false
      patterns: ["<drop> {o} {in_d}", "<drop> {o} off {in_d}", "<toss> {o} {in_d}"]
    - name: "goes"
      held_out: false
      patterns: ["{o} goes {in_d}", "{o} belongs {in_d}", "{o} needs to go {in_d}"]
    - name: "want"
      held_out: false
      patterns: ["i want {o} {in_d}", "{o} should be {in_d}", "i need {o} {in_d}"]
    - name: "carry"
      held_out: false
      patterns: ["<carry> {o} to {d}", "<take> {o} to {d}", "<take> {o} over to {d}"]
    - name: "stick"
      held_out: true
      patterns: ["<stick> {o} {in_d}", "<plonk> {o} {in_d}", "<shove> {o} {in_d}"]
    - name: "relocate"
      held_out: true
      patterns: ["<relocate> {o} to {d}", "<shift> {o} {in_d}", "<slide> {o} {in_d}"]
    - name: "store"
      held_out: true
      patterns: ["<store> {o} {in_d}", "<pack> {o} {in_d}", "<lay> {o} {in_d}"]
    - name: "leave"
      held_out: true
      patterns: ["<take> {o} off the shelf and <leave> it {in_d}", "<collect> {o} and <leave> it {in_d}",
        "let {o} sit {in_d}"]
  "pour":
    - name: "pourliq"
      held_out: false
      patterns: ["<pour> {liq} into {c}", "<pour> some {liq} in {c}", "<pour> a little {liq} into {c}"]
    - name: "fill"
      held_out: false
      patterns: ["<fill> {c} with {liq}", "<fill> {c} up with {liq}", "<fill> up {c}", "<fill> {c}"]
    - name: "pourfrom"
      held_out: false
      patterns: ["<pour> from {o} into {c}", "<pour> {o} into {c}", "<pour> the {liq} from {o} into {c}",
        "<pour> {o} out into {c}", "<empty> {o} into {c}"]
    - name: "add"
      held_out: false
      patterns: ["<add> {liq} to {c}", "<add> some {liq} to {c}", "<top> up {c} with {liq}", "<top> {c} up"]
    - name: "tip"
      held_out: false
      patterns: ["<tip> {o} into {c}", "<use> {o} to fill {c}", "<tip> the {liq} from {o} into {c}"]
    - name: "decant"
      held_out: true
      patterns: ["<decant> {o} into {c}", "<transfer> the {liq} from {o} to {c}",
        "<splash> some {liq} into {c}"]
    - name: "serve"
      held_out: true
      patterns: ["<serve> some {liq} in {c}", "<refill> {c} with {liq}", "<freshen> up {c} with some {liq}"]
  "stir":
    - name: "stir"
      held_out: false
      patterns: ["<stir> {c}", "<stir> {c} with {t}", "<stir> the {cont} in {c}",
        "<stir> the {cont} in {c} with {t}"]
    - name: "givestir"
      held_out: false
      patterns: ["give {c} a stir", "give {c} a quick stir with {t}", "give the {cont} in {c} a good stir"]
    - name: "usestir"
      held_out: false
      patterns: ["<use> {t} to stir {c}", "<take> {t} and <stir> {c}",
        "<grab> {t} and <stir> the {cont} in {c}"]
    - name: "mix"
      held_out: false
      patterns: ["<mix> {c}", "<mix> the {cont} in {c}", "<mix> {c} with {t}", "<mix> up the {cont} in {c}"]
    - name: "whisk"
      held_out: true
      patterns: ["<whisk> {c}", "<whisk> the {cont} in {c} with {t}", "<swirl> {t} around in {c}"]
    - name: "blend"
      held_out: true
      patterns: ["<blend> the {cont} in {c}", "<stir> up {c} using {t}", "<run> {t} round {c} to mix it"]
  "clean":
    - name: "wipe"
      held_out: false
      patterns: ["<wipe> {s}", "<wipe> down {s}", "<wipe> {s} down"]
    - name: "clean"
      held_out: false
      patterns: ["<clean> {s}", "<clean> up {s}", "<clean> off {s}"]
    - name: "wipewith"
      held_out: false
      patterns: ["<wipe> {s} with {t}", "<use> {t} to wipe {s}", "<take> {t} and <clean> {s}",
        "<clean> {s} with {t}"]
    - name: "giveclean"
      held_out: false
      patterns: ["give {s} a wipe", "give {s} a good clean", "give {s} a wipe with {t}"]
    - name: "scrub"
      held_out: true
      patterns: ["<scrub> {s}", "<polish> {s}", "<scrub> {s} with {t}"]
    - name: "sponge"
      held_out: true
      patterns: ["<mop> up the spill on {s}", "<dust> {s}", "<wash> down {s}", "<tidy> up the mess on {s}"]
  "give":
    - name: "give"
      held_out: false
      patterns: ["<give> {o} to {p}", "<give> {p} {o}", "<hand> {o} to {p}", "<hand> {p} {o}",
        "<hand> over {o}"]
    - name: "bring"
      held_out: false
      patterns: ["<bring> {o} to {p}", "<bring> {p} {o}", "<bring> {o} over to {p}", "<bring> {o} here"]
    - name: "pass"
      held_out: false
      patterns: ["<pass> {o} to {p}", "<pass> {p} {o}", "<pass> {o} over"]
    - name: "pickgive"
      held_out: false
      patterns: ["<pick> up {o} and <hand> it to {p}", "<grab> {o} and <give> it to {p}",
        "<take> {o} and <bring> it to {p}", "<pick> {o} up and <pass> it to {p}"]
    - name: "need"
      held_out: false
      patterns: ["can i have {o}", "i need {o}", "i want {o}", "may i have {o}"]
    - name: "fetch"
      held_out: false
      patterns: ["<fetch> {o} for {p}", "<get> {p} {o}", "<get> {o} for {p}", "<fetch> {p} {o}"]
    - name: "deliver"
      held_out: true
      patterns: ["<deliver> {o} to {p}", "<offer> {o} to {p}", "<let> {p} have {o}"]
    - name: "needs"
      held_out: true
      patterns: ["{p} needs {o}", "{p} would like {o}", "<pass> over {o} to {p}", "<return> {o} to {p}"]
# pour-then-put: the put clause ({o2} = it / the vessel again)
"PUT_AFTER":
  - name: "put"
    held_out: false
    patterns: ["<put> {o2} {in_d}", "<place> {o2} {in_d}", "<set> {o2} down {in_d}", "<leave> {o2} {in_d}"]
  - name: "store"
    held_out: true
    patterns: ["<stick> {o2} {in_d}", "<rest> {o2} {in_d}", "<lay> {o2} {in_d}"]
"PUT_LINK": [", then ", " and then ", " and ", " and after that ", ", and afterwards ", " then "]

# ---------------------------------------------------------------- connectives
# Connectives: name, held_out, pattern, reversed. A/B are clauses; forms after a colon
# ({A:perf}, {B:ger}).
"CONNECTIVES":
  - {name: "then", held_out: false, pattern: "{A}, then {B}", reversed: false}
  - {name: "andthen", held_out: false, pattern: "{A} and then {B}", reversed: false}
  - {name: "and", held_out: false, pattern: "{A} and {B}", reversed: false}
  - {name: "afterthat", held_out: false, pattern: "{A}, and after that {B}", reversed: false}
  - {name: "firstthen", held_out: false, pattern: "first {A}, then {B}", reversed: false}
  - {name: "dotthen", held_out: false, pattern: "{A}. then {B}", reversed: false}
  - {name: "followedby", held_out: false, pattern: "{A}, followed by {B}", reversed: false}
  - {name: "onceyouve", held_out: false, pattern: "once you've {A:perf}, {B}", reversed: false}
  - {name: "butfirst", held_out: false, pattern: "{B}, but first {A}", reversed: true}
  - {name: "beforeyou", held_out: false, pattern: "before you {B}, {A}", reversed: true}
  - {name: "Bbeforeyou", held_out: false, pattern: "{A} before you {B}", reversed: false}
  - {name: "after", held_out: false, pattern: "after {A:ger}, {B}", reversed: false}
  - {name: "afteryou", held_out: false, pattern: "{B} after you {A}", reversed: true}
  - {name: "thenplain", held_out: false, pattern: "{A} then {B}", reversed: false}
  # held out for the test split
  - {name: "next", held_out: true, pattern: "{A}, next {B}", reversed: false}
  - {name: "whendone", held_out: true, pattern: "{A}, and when you're done {B}", reversed: false}
  - {name: "afterwards", held_out: true, pattern: "{A}; afterwards {B}", reversed: false}
  - {name: "oncedone", held_out: true, pattern: "{B} once you've {A:perf}", reversed: true}
  - {name: "beforethat", held_out: true, pattern: "{B}, but before that {A}", reversed: true}
  - {name: "priorto", held_out: true, pattern: "before {B:ger}, {A}", reversed: true}
  - {name: "andalso", held_out: true, pattern: "{A} and also {B}", reversed: false}
"CONNECT3":
  - {name: "then3", held_out: false, pattern: "{A}, then {B}, then {C}", order: [0, 1, 2]}
  - {name: "andthen3", held_out: false, pattern: "{A}, {B} and then {C}", order: [0, 1, 2]}
  - {name: "first3", held_out: false, pattern: "first {A}, then {B}, and finally {C}", order: [0, 1, 2]}
  - {name: "and3", held_out: false, pattern: "{A} and {B} and {C}", order: [0, 1, 2]}
  - {name: "afterthat3", held_out: false, pattern: "{A}, after that {B}, then {C}", order: [0, 1, 2]}
  - {name: "butfirst3", held_out: false, pattern: "{B} and then {C}, but first {A}", order: [0, 1, 2]}
  - {name: "next3", held_out: true, pattern: "{A}, next {B}, and lastly {C}", order: [0, 1, 2]}
  - {name: "once3", held_out: true, pattern: "once you've {A:perf}, {B}, and after that {C}", order: [0, 1, 2]}
  - {name: "followed3", held_out: true, pattern: "{A} followed by {B} followed by {C}", order: [0, 1, 2]}
# list-style chains: "put the can on the tray and the apple in the bowl"
"LIST_VERBS":
  "pick_place": ["put", "place", "move", "set"]
  "give": ["give me", "hand me", "bring me", "pass me"]
# a request with a slot left out, chained to another
"MISSING_LINKS": [", then ", " and then ", " and "]

# ---------------------------------------------------------------- politeness, rambling, out of domain
"POLITE_PRE": ["please ", "could you ", "can you ", "would you ", "robot, ", "hey robot, ", "okay ",
  "i'd like you to ", "i need you to ", "if you could ", "when you get a chance, ", "go ahead and ", "um ",
  "so ", "now ", "right, ", "could you please ", "can you please "]
"POLITE_GER": ["would you mind ", "do you mind "]
"POLITE_POST": [" please", " thanks", " thank you", " for me", " now", " when you can",
  " if you don't mind", " right away", " for me please"]
"TEST_PRE": ["would it be possible to ", "do me a favour and ", "be a dear and ", "kindly ",
  "i was wondering if you could "]
"TEST_POST": [" cheers", " asap", " at your convenience", " would you", " ta"]
"RAMBLE": ["ok so ", "alright, um, ", "so basically ", "listen, ", "right so ",
  "we're nearly done here, so ", "the patient is waiting, so ", "it's a bit of a mess here, ",
  "before we finish up, ", "sorry to bother you but ", "i'm in a hurry, "]
"TEST_RAMBLE": ["ugh, long day. anyway, ", "i think lunch is ready so ", "quick thing, "]
"TAIL": [", that would be great", ", thanks a lot", ", i'd appreciate it", " so it's out of the way",
  " when you have a moment", ", no rush"]
# words a clause may start with besides a verb, so that "could you" fits before it
# (generate.imperative; the _B ones with the broader material, the _S ones in the selection split)
"CLAUSE_STARTS": ["first", "before", "after", "once"]
"CLAUSE_STARTS_B": ["as", "start", "step", "make"]
"CLAUSE_STARTS_S": ["ahead", "begin"]
# Out-of-domain requests (the empty plan).
"OOD": ["sing a song", "what time is it", "open the door", "open the bottle", "fold the towel",
  "turn on the lights", "tell me a joke", "close the window", "water the plants", "cut the apple",
  "peel the apple", "eat the apple", "throw the ball", "dance for me", "wash the mug", "wipe the tray",
  "clean the plate", "cook some pasta", "play some music", "what's the weather like", "how are you",
  "make the bed", "shut the fridge", "unscrew the cap of the bottle", "shake the bottle", "break the glass",
  "write a note with the marker", "draw a picture", "count the apples", "call my daughter", "open the box",
  "read me the news", "turn off the tv", "wash the bowl", "wipe the plate", "vacuum the floor",
  "charge your battery", "lock the door", "squash the can", "open the window", "close the box",
  "what is your name", "take out the rubbish", "iron my shirt", "wash the dishes", "crush the can",
  "heat up the soup", "slice the bread", "feed the cat", "turn the tap on", "wipe the bowl",
  "clean the mug", "shake hands with me", "switch off the oven", "find my glasses", "set an alarm",
  "walk the dog", "paint the box"]
"TEST_OOD": ["microwave my lunch", "tie my shoelaces", "book a taxi", "open the curtains",
  "sweep the floor", "rinse the glass", "polish the spoon", "fix the chair", "what day is it today",
  "empty the dishwasher", "make me a sandwich", "bake a cake"]
# a supported request beside an out-of-domain one ({T} and {X}): still the empty plan
"PARTIAL": ["{T} and {X}", "{X}, then {T}", "{T}, then {X}", "{X} and {T}", "first {X}, then {T}"]
"FOREIGN": ["pon la lata en la caja", "mets la bouteille sur le plateau", "stell die tasse auf das tablett",
  "metti la mela nel piatto", "coloca o copo na bandeja", "limpia la mesa", "nettoie la table",
  "wisch den tisch ab", "dame el vaso por favor", "donne-moi la tasse", "gib mir bitte den löffel",
  "versa l'acqua nel bicchiere", "pega a garrafa", "remueve el té con la cuchara", "prends la pomme",
  "heb die dose auf", "zet de mok op het dienblad", "podnieś jabłko", "passe-moi le stylo s'il te plaît",
  "vierta el agua en el vaso", "leg den apfel in die schüssel", "puoi prendere la bottiglia", "把杯子放在托盘上",
  "コップを取って", "возьми чашку", "ضع العلبة في الصندوق", "컵을 쟁반에 놓아줘", "ले लो बोतल"]
"TEST_FOREIGN": ["ponga la botella en la mesa", "mets le gobelet dans la boîte", "bring mir den becher",
  "prendi il cucchiaio", "sätt muggen på brickan", "把苹果给我", "положи яблоко в миску"]
"NOISE": ["asdf qwer", "blah blah blah", "hmm", "hello", "thanks", "yes", "no", "okay", "the", "uh",
  "test test", "good morning", "never mind", "stop", "nothing", "12345", "what", "lalala"]
"TEST_NOISE": ["zzz", "testing one two", "hi there", "sorry", "whatever"]

# ---------------------------------------------------------------- broader training material
# Used only by generate_extra (ctx.broad): more phrasings, connective orders, wrappers and
# noise from the development side. Nothing here is one of the test split's held-out items,
# and the three shipped splits are unchanged (their random streams never read these lists).
"IRREGULAR_B":
  "position": ["positioning", "positioned"]
  "park": ["parking", "parked"]
  "send": ["sending", "sent"]
  "transport": ["transporting", "transported"]
  "deposit": ["depositing", "deposited"]
  "remove": ["removing", "removed"]
  "clear": ["clearing", "cleared"]
  "combine": ["combining", "combined"]
  "snatch": ["snatching", "snatched"]
  "bring_": ["bringing", "brought"]
  "finish": ["finishing", "finished"]
  "start": ["starting", "started"]
  "go": ["going", "gone"]
  "do": ["doing", "done"]
  "throw": ["throwing", "thrown"]
"FAMILIES_B":
  "pick_up":
    - name: "pickup_b"
      held_out: false
      patterns: ["<lift> up {o}", "<pick> {o} off the table", "<raise> {o} up", "<snatch> {o}",
        "<get> {o} off the table", "<take> {o} up", "<pick> up {o} and <hold> it up"]
    - name: "pickup_terse"
      held_out: false
      patterns: ["{o} up", "up with {o}", "{o}, pick up"]
    - name: "pickup_want"
      held_out: false
      patterns: ["i want you to pick up {o}", "{o} needs picking up", "<lift> {o} so i can see it"]
  "pick_place":
    - name: "put_b"
      held_out: false
      patterns: ["<position> {o} {in_d}", "<park> {o} {in_d}", "<pop> {o} {in_d}", "<put> {o} away {in_d}",
        "<get> {o} {in_d}", "<deposit> {o} {in_d}", "<chuck> {o} {in_d}", "<load> {o} {in_d}"]
    - name: "move_b"
      held_out: false
      patterns: ["<bring> {o} to {d}", "<bring> {o} over to {d}", "<transport> {o} to {d}",
        "<move> {o} across to {d}", "<take> {o} and <move> it to {d}"]
    - name: "front_b"
      held_out: false
      patterns: ["{in_d}, <put> {o}", "{in_d} <place> {o}", "{in_d} is where {o} goes"]
    - name: "terse_b"
      held_out: false
      patterns: ["{o} {in_d}", "{o} to {d}", "{o} -> {d}", "{o} onto {d}"]
    - name: "want_b"
      held_out: false
      patterns: ["make sure {o} ends up {in_d}", "{o} has to go {in_d}", "can {o} go {in_d}",
        "{o} would be better {in_d}"]
  "pour":
    - name: "pour_b"
      held_out: false
      patterns: ["<pour> {liq} from {o} into {c}", "<pour> some {liq} out of {o} into {c}",
        "<fill> {c} from {o}", "<fill> {c} using {o}", "<pour> {c} some {liq}", "<put> some {liq} in {c}",
        "<get> some {liq} into {c}", "<pour> out {o} into {c}", "<empty> the {liq} into {c}"]
    - name: "pour_want"
      held_out: false
      patterns: ["{c} needs filling", "i'd like some {liq} in {c}", "{c} should be full",
        "<give> {c} some {liq}"]
  "stir":
    - name: "stir_b"
      held_out: false
      patterns: ["<stir> {c} around", "<stir> round {c}", "<mix> {c} up with {t}", "<mix> {c} well",
        "<give> {c} a mix", "<combine> the {cont} in {c}", "<stir> the {cont} in {c} thoroughly",
        "<give> the {cont} a stir", "<stir> {c} up"]
    - name: "stir_terse"
      held_out: false
      patterns: ["{c} needs stirring", "{c}, stir", "stir {c} pls"]
  "clean":
    - name: "clean_b"
      held_out: false
      patterns: ["<wipe> off {s}", "<wipe> {s} clean", "<clean> {s} down", "<wipe> over {s}",
        "<get> {s} clean", "<remove> the crumbs from {s}", "<wipe> the spill off {s}",
        "<clear> the mess off {s}", "<run> {t} over {s}", "<wipe> the dirt off {s} with {t}"]
    - name: "clean_want"
      held_out: false
      patterns: ["{s} is dirty", "{s} needs a wipe", "{s} needs cleaning"]
  "give":
    - name: "give_b"
      held_out: false
      patterns: ["<give> over {o}", "<hand> {o} back to {p}", "<bring> {o} back to {p}",
        "<bring> {o} my way", "<send> {o} over to {p}", "<pass> {o} across to {p}", "<hand> across {o}",
        "<take> {o} over to {p}"]
    - name: "want_b"
      held_out: false
      patterns: ["i'd like {o}", "could i get {o}", "i could use {o}", "{o} for {p}", "{o} please",
        "{o} to me", "got {o}? pass it here"]
"PUT_AFTER_B":
  - name: "put_b"
    held_out: false
    patterns: ["<pop> {o2} {in_d}", "<position> {o2} {in_d}", "<get> {o2} {in_d}", "<move> {o2} {in_d}"]
"PUT_LINK_B": [", after which ", " and once that's finished ", ", and then ", " then after that ",
  " and straight after ", ". then "]
"CONNECTIVES_B":
  - {name: "afterthen_b", held_out: false, pattern: "{A}, and then {B}", reversed: false}
  - {name: "thenafter_b", held_out: false, pattern: "{A}, then after that {B}", reversed: false}
  - {name: "afterwhich_b", held_out: false, pattern: "{A}, after which {B}", reversed: false}
  - {name: "subseq_b", held_out: false, pattern: "{A}, subsequently {B}", reversed: false}
  - {name: "assoon_b", held_out: false, pattern: "as soon as you've {A:perf}, {B}", reversed: false}
  - {name: "assoonrev_b", held_out: false, pattern: "{B} as soon as you've {A:perf}", reversed: true}
  - {name: "afterrev_b", held_out: false, pattern: "{B} after {A:ger}", reversed: true}
  - {name: "havingdone_b", held_out: false, pattern: "having {A:perf}, {B}", reversed: false}
  - {name: "whenyouverev_b", held_out: false, pattern: "{B} when you've {A:perf}", reversed: true}
  - {name: "firstrev_b", held_out: false, pattern: "{B}, but {A} first", reversed: true}
  - {name: "actually_b", held_out: false, pattern: "{B}. oh, and {A} first", reversed: true}
  - {name: "beforeyourev_b", held_out: false, pattern: "before you {B}, make sure you {A}", reversed: true}
  - {name: "startby_b", held_out: false, pattern: "start by {A:ger}, then {B}", reversed: false}
  - {name: "finish_b", held_out: false, pattern: "{A} and finish by {B:ger}", reversed: false}
  - {name: "sentences_b", held_out: false, pattern: "{A}. {B}", reversed: false}
  - {name: "comma_b", held_out: false, pattern: "{A}, {B}", reversed: false}
  - {name: "andthenuh_b", held_out: false, pattern: "{A} and uh then {B}", reversed: false}
  - {name: "aswell_b", held_out: false, pattern: "{A} as well as {B:ger}", reversed: false}
  - {name: "first2_b", held_out: false, pattern: "first {A} and then {B}", reversed: false}
  - {name: "step_b", held_out: false, pattern: "step one {A}, step two {B}", reversed: false}
  - {name: "later_b", held_out: false, pattern: "{A} and later {B}", reversed: false}
  - {name: "plus_b", held_out: false, pattern: "{A}, plus {B}", reversed: false}
"CONNECT3_B":
  - {name: "comma3_b", held_out: false, pattern: "{A}, {B}, then {C}", order: [0, 1, 2]}
  - {name: "sent3_b", held_out: false, pattern: "{A}. {B}. {C}", order: [0, 1, 2]}
  - {name: "ordinal3_b", held_out: false, pattern: "first {A}, second {B}, third {C}", order: [0, 1, 2]}
  - {name: "startfinish3_b", held_out: false, pattern: "start by {A:ger}, then {B}, and finish by {C:ger}", order: [0, 1, 2]}
  - {name: "andthen3_b", held_out: false, pattern: "{A} and then {B} and then {C}", order: [0, 1, 2]}
  - {name: "afterwhich3_b", held_out: false, pattern: "{A}, after which {B}, and then {C}", order: [0, 1, 2]}
  - {name: "finally3_b", held_out: false, pattern: "{A}, then {B}, finally {C}", order: [0, 1, 2]}
  - {name: "assoon3_b", held_out: false, pattern: "as soon as you've {A:perf}, {B} and then {C}", order: [0, 1, 2]}
  - {name: "rev3_b", held_out: false, pattern: "{C}, but first {A} and then {B}", order: [0, 1, 2]}
  - {name: "rev3b_b", held_out: false, pattern: "{B} and {C}, but {A} first", order: [0, 1, 2]}
  - {name: "after3_b", held_out: false, pattern: "after {A:ger}, {B}, then {C}", order: [0, 1, 2]}
  - {name: "mixed3_b", held_out: false, pattern: "{A}, and after that {B}. then {C}", order: [0, 1, 2]}
"POLITE_PRE_B": ["would you be so kind as to ", "i'd appreciate it if you could ", "could you possibly ",
  "any chance you could ", "please could you ", "can i ask you to ", "would you please ",
  "if it's not too much trouble, ", "i'd love it if you could ", "you should ", "you need to ", "time to ",
  "i would like you to ", "it would be great if you could ", "do you think you could ",
  "i'd be grateful if you could ", "can you go ahead and ", "robot please ", "ok robot, ",
  "hey there, could you ", "please, ", "pls ", "plz ", "can u ", "could u ", "i want you to ",
  "help me out and ", "your next job: ", "try to ", "see if you can "]
"POLITE_GER_B": ["would you mind ", "do you mind ", "how about ", "what about ", "could you try ",
  "i'd appreciate you ", "start "]
"POLITE_POST_B": [" if possible", " if you can", " quickly", " please and thank you", " ok?", " thx",
  " pls", " no hurry", " real quick", " many thanks", " thanks so much", " yeah", " for me thanks", " okay",
  " please robot", " if that's ok", " carefully", " gently", " thanks robot"]
"RAMBLE_B": ["right then, ", "okay here's the thing, ", "so um yeah, ", "oh and, ", "one more thing, ",
  "while i'm thinking of it, ", "the kitchen is a mess so ", "my hands are full, so ",
  "since you're there, ", "if you're not busy, ", "er, ", "well, ", "anyway, ", "look, ", "hey, ",
  "excuse me, ", "ok robot listen, ", "alright alright, ", "so, uh, ", "i'm about to sit down and ",
  "we have guests coming so ", "hmm, let me think... ", "erm so what i need is, ", "oh dear, ",
  "good, now ", "okay, "]
"TAIL_B": [", i think", " or whatever", ", ok", " if that's alright", ", you're a star", " before i forget",
  " and that's it", ", that's all", " i guess", ", thanks in advance", ", please and thanks"]
"ADJ_B": ["wooden", "tiny", "huge", "dark", "light", "round", "square", "paper", "cold", "hot", "full",
  "half-empty", "favourite", "usual", "spare", "dirty old", "nice", "glossy", "matte", "grubby"]
"PLACES_B": ["by the door", "near the oven", "next to the fridge", "in the corner", "at the front",
  "furthest from you", "on the far left", "to your right", "to your left", "right in front",
  "at the end of the table", "that i left out", "you just used", "from earlier", "that's empty",
  "with the label", "with the handle"]
"RELPOS_B": ["in front of the {x}", "close to the {x}", "opposite the {x}", "under the {x}",
  "that's next to the {x}", "which is by the {x}"]
"PERSON_B": ["my wife", "my husband", "the kid", "grandma", "grandad", "the man", "the woman", "my son",
  "my daughter", "the carer", "mum", "dad", "the chef", "the boss", "sam"]
"OOD_B": ["clean the window", "wash my hair", "order a pizza", "fold the laundry", "open the fridge",
  "boil the kettle", "close the door", "turn up the heating", "check the oven", "water the garden",
  "cut the bread", "knit a scarf", "do my homework", "what's two plus two", "who are you",
  "play chess with me", "take a photo", "turn the page", "open the tin", "screw the lid on the bottle",
  "stack the plates", "drink the water", "smell the apple", "flip the pancake", "light a candle",
  "answer the phone", "wash the apple", "scratch my back", "hang up my coat", "peel the orange",
  "sharpen the pencil", "lift the table", "move the fridge", "wash the tray", "clean the box",
  "wipe the mug", "open the can", "throw the apple at me", "bite the apple", "dry the glass",
  "how tall are you", "tell me about yourself", "sit down", "go to sleep", "shut down", "fill in the form",
  "call an ambulance", "turn off the lights", "change the channel", "what should i cook", "is it raining",
  "print the document", "buy some milk"]
"FOREIGN_B": ["pon el vaso en la bandeja", "prends la tasse s'il te plaît", "nimm den apfel",
  "sposta la scatola", "pega o copo", "mescola il tè", "rühr den tee um", "essuie la table",
  "dame la manzana", "geef me de lepel", "杯子给我", "りんごを取って", "дай мне ложку", "podaj mi kubek"]
"NOISE_B": ["ok thanks", "wait", "sorry what", "bye", "ummm", "nevermind", "is it working", "robot", "hey",
  "huh", "great", "cool", "fine", "done", "uh huh", "what was that", "good job"]

# ---------------------------------------------------------------- selection material
# Used only by generate_selection: phrasings of no other material (development, broader
# training, test), written from the test split's definition (unseen verb frames, connectives,
# wrappers and words), never from its items. The selection split they make chooses the
# default model by how it generalises (research.default_rule.choose_default); no training row
# uses them.
"IRREGULAR_S":
  "nab": ["nabbing", "nabbed"]
  "clutch": ["clutching", "clutched"]
  "scoop": ["scooping", "scooped"]
  "clasp": ["clasping", "clasped"]
  "tuck": ["tucking", "tucked"]
  "plant": ["planting", "planted"]
  "perch": ["perching", "perched"]
  "nestle": ["nestling", "nestled"]
  "dump": ["dumping", "dumped"]
  "dribble": ["dribbling", "dribbled"]
  "trickle": ["trickling", "trickled"]
  "ladle": ["ladling", "ladled"]
  "drizzle": ["drizzling", "drizzled"]
  "dispense": ["dispensing", "dispensed"]
  "churn": ["churning", "churned"]
  "agitate": ["agitating", "agitated"]
  "beat": ["beating", "beaten"]
  "buff": ["buffing", "buffed"]
  "sanitise": ["sanitising", "sanitised"]
  "disinfect": ["disinfecting", "disinfected"]
  "rub": ["rubbing", "rubbed"]
  "spruce": ["sprucing", "spruced"]
  "lend": ["lending", "lent"]
  "present": ["presenting", "presented"]
  "supply": ["supplying", "supplied"]
  "provide": ["providing", "provided"]
"FAMILIES_S":
  "pick_up":
    - name: "nab_s"
      held_out: true
      patterns: ["<nab> {o}", "<clutch> {o}", "<scoop> up {o}", "<clasp> {o}"]
  "pick_place":
    - name: "tuck_s"
      held_out: true
      patterns: ["<tuck> {o} {in_d}", "<plant> {o} {in_d}", "<perch> {o} {in_d}", "<nestle> {o} {in_d}",
        "<dump> {o} {in_d}"]
  "pour":
    - name: "dribble_s"
      held_out: true
      patterns: ["<dribble> some {liq} into {c}", "<trickle> the {liq} from {o} into {c}",
        "<ladle> some {liq} into {c}", "<drizzle> {liq} into {c}", "<dispense> {o} into {c}"]
  "stir":
    - name: "churn_s"
      held_out: true
      patterns: ["<churn> the {cont} in {c}", "<agitate> {c} with {t}", "<beat> the {cont} in {c}",
        "<churn> {c} with {t}"]
  "clean":
    - name: "buff_s"
      held_out: true
      patterns: ["<buff> {s}", "<sanitise> {s}", "<disinfect> {s} with {t}", "<rub> down {s}",
        "<spruce> up {s}"]
  "give":
    - name: "lend_s"
      held_out: true
      patterns: ["<lend> {p} {o}", "<present> {o} to {p}", "<supply> {p} with {o}",
        "<provide> {p} with {o}"]
    - name: "asking_s"
      held_out: true
      patterns: ["{p} is asking for {o}", "{p} has been wanting {o}"]
"PUT_AFTER_S":
  - name: "tuck_s"
    held_out: true
    patterns: ["<tuck> {o2} {in_d}", "<perch> {o2} {in_d}", "<plant> {o2} {in_d}"]
"CONNECTIVES_S":
  - {name: "fromthere_s", held_out: true, pattern: "{A}, and from there {B}", reversed: false}
  - {name: "whereupon_s", held_out: true, pattern: "{A}, whereupon {B}", reversed: false}
  - {name: "followingthat_s", held_out: true, pattern: "{A}; following that, {B}", reversed: false}
  - {name: "thereafter_s", held_out: true, pattern: "{A}, and thereafter {B}", reversed: false}
  - {name: "withthat_s", held_out: true, pattern: "{A}, and with that done, {B}", reversed: false}
  - {name: "aheadof_s", held_out: true, pattern: "ahead of {B:ger}, {A}", reversed: true}
  - {name: "beforehand_s", held_out: true, pattern: "{B}, though {A} beforehand", reversed: true}
"CONNECT3_S":
  - {name: "fromthere3_s", held_out: true, pattern: "{A}, from there {B}, and to finish {C}", order: [0, 1, 2]}
  - {name: "begin3_s", held_out: true, pattern: "begin by {A:ger}, move on to {B:ger}, and wrap up by {C:ger}", order: [0, 1, 2]}
  - {name: "thereafter3_s", held_out: true, pattern: "{A}, thereafter {B}, and last of all {C}", order: [0, 1, 2]}
"SEL_PRE": ["might you ", "if you would, ", "i'd be thankful if you'd ", "would you care to ",
  "robot, if it's no bother, "]
"SEL_POST": [" much obliged", " in a sec", " if you'd be so good", " when it suits", " appreciated"]
"SEL_RAMBLE": ["gosh, what a morning. so ", "bit of a mess in here, ", "the guests have gone, so ",
  "honestly, "]
"SEL_ADJ": ["enamel", "steel", "chunky", "speckled", "dented"]
"SEL_PLACES": ["on the windowsill", "beside the toaster", "by the radiator"]
"SEL_RELPOS": ["just right of the {x}", "a little behind the {x}"]
"SEL_PERSON": ["the porter", "my neighbour", "the cleaner", "auntie"]
"SEL_OOD": ["knead the dough", "repair the lamp", "hoover the rug", "brush my teeth", "sew on a button",
  "mow the lawn", "plug in the phone", "juggle the apples"]
"SEL_FOREIGN": ["metti la tazza sul vassoio", "coloca la manzana en el plato", "zet het bord in de doos",
  "wirf die dose in den karton", "verse l'eau dans le verre"]
"SEL_NOISE": ["erm hang on", "oops", "forget it", "uh oh", "bless you"]

# ---------------------------------------------------------------- speech-to-text noise
"FILLERS": ["um", "uh", "er", "like", "you know", "erm", "i mean"]
# a word and how speech-to-text mishears it
"STT":
  "two": "to"
  "tray": "trey"
  "mug": "mag"
  "cup": "cop"
  "the": "a"
  "bowl": "bowel"
  "spoon": "spun"
  "plate": "plait"
  "put": "but"
  "glass": "class"
  "marker": "marcher"
  "sponge": "spunge"
  "into": "in to"
  "onto": "on to"
  "box": "bocks"

# ---------------------------------------------------------------- made-up material (generate_extra's made-up options)
# made-up connectives join clauses in the order they are said: a person who meets an
# unknown joiner between two requests does them in turn ({X}, {Y}: one to three made-up words)
"MADE_UP_LINKS2": ["{A}, and {X} {B}", "{A} and {X} {B}", "{A}, {X} {B}", "{A}. {X} {B}", "{A} {X} {B}",
  "{A}, {X}, {B}", "{A}; {X} {B}"]
"MADE_UP_LINKS3": ["{A}, {X} {B}, {Y} {C}", "{A}, {X} {B}, and {Y} {C}", "{A} {X} {B} and {Y} {C}",
  "{A}. {X} {B}. {Y} {C}", "{A} and {X} {B}, {Y} {C}"]
# made-up chatter ({X}) around a request ({T}): what a person says besides the request itself
"MADE_UP_WRAPS": ["{X}, {T}", "{X} so {T}", "{X}. {T}", "{X}, so {T}", "{X} and {T}", "{T}, {X}", "{T} {X}",
  "{T}. {X}"]

# ---------------------------------------------------------------- near-twins of held-out material
# Development items so close to a held-out test item that a model trained on them is not
# tested on new wording there: the test's held-out PUT_AFTER "store" ("rest it on the tray"),
# its "afterwards", "once you've ... " (reversed) and "followed by" connectives. The splits
# still draw them (so every split's random stream stays as it was), but a training row that
# used one is marked `near_twin` and left out of training, and generated rows never use them.
"NEAR_TWINS":
  "patterns": ["<rest> {o} {in_d}"]
  "links": [", and afterwards "]
  "connectives": ["onceyouve", "followedby"]

# ---------------------------------------------------------------- the structure material
# Constructions in which the words that say the tasks are not one clause a task (generated
# rows only, `train parser --structures S`): a sentence before the request that names the
# object the request calls "it"; descriptions and afterthoughts that only describe an object
# already named; a second clause that reuses the first one's verb; chains said in reverse
# order whose first-done clause points back with "it"; lists of three clauses; a missing
# object in the last clause. None is a held-out item of the test or selection split.
"LEAD_O": ["{p} wants {o}", "{p} left {o} {place}", "there's {o} {place}", "see {o}?", "you see {o}",
  "{o} is in the way", "{o} is over there", "{p} has been asking for {o}", "i can't reach {o}",
  "{o} is {place}", "look at {o}", "{o} has been sitting there all day", "{p} is looking for {o}",
  "i found {o}", "{p} dropped {o} earlier", "so {o} is {place}", "about {o}", "{o} is still out",
  "{p} was using {o}", "{p} would love {o}"]
"LEAD_C": ["{c} is empty", "{c} is {place}", "there's {c} {place}", "{p} is thirsty and {c} is empty",
  "see {c}", "{c} needs a top-up", "look at {c}"]
"LEAD_D": ["{d} is {place}", "there's {d} {place}", "see {d}", "{d} is empty", "{p} brought {d} over",
  "{d} is free now"]
"LEAD_JOIN": [", ", ". ", ", so ", ", could you ", ". can you ", " - ", ", please ", "; ", ", can you ",
  ". would you "]
"SPILL": ["someone spilled {liq} all over {s}", "there's {liq} on {s}", "{s} is sticky",
  "{p} knocked a drink over on {s}", "{s} is a mess", "there are crumbs all over {s}",
  "i spilled some {liq}", "{s} is filthy"]
"SPILL_CLAUSE": ["<clean> it up", "<wipe> it up", "<wipe> it down", "<clean> it", "<wipe> that up",
  "<grab> {t} and <clean> it up", "<take> {t} and <wipe> it", "<get> {t} and <wipe> it down",
  "<wipe> it up with {t}", "<use> {t} to clean it up"]
"APPOS": [", the {adj} one", ", the {adj} one {place}", ", the one {place}", ", i mean the {noun}",
  ", you know, the {adj} one", ", the {noun} {place}", " - the {adj} {noun}", ", that {adj} one",
  ", the {adj} {noun} {relpos}", ", not the other one", ", the one {relpos}", ", the {adj} {noun}",
  ", that one", ", the {noun}, i mean"]
"ELLIPSIS": [", then {o2} too", " and {o2} as well", ". same with {o2}", ", and do the same with {o2}",
  ", then {o2}", ", and {o2} too", ". {o2} as well", ", then the other one too", ", and then the other one",
  ". now do {o2}", " - {o2} too", ", same for {o2}"]
# three clauses: a list, and the third said first
"CONNECT3_X":
  - {name: "list3_x", held_out: false, pattern: "{A}, {B} and {C}", order: [0, 1, 2]}
  - {name: "listcomma3_x", held_out: false, pattern: "{A}, {B}, and {C}", order: [0, 1, 2]}
  - {name: "listplain3_x", held_out: false, pattern: "{A}, {B}, {C}", order: [0, 1, 2]}
  - {name: "beforeyou3_x", held_out: false, pattern: "before you {C}, {A} and {B}", order: [0, 1, 2]}
  - {name: "afterger3_x", held_out: false, pattern: "{C} after {A:ger} and {B:ger}", order: [0, 1, 2]}
  - {name: "afterperf3_x", held_out: false, pattern: "{C} after you've {A:perf} and {B:perf}", order: [0, 1, 2]}
  - {name: "butfirstand3_x", held_out: false, pattern: "{C}, but first {A} and {B}", order: [0, 1, 2]}
  - {name: "then3and_x", held_out: false, pattern: "{A} and {B}, then {C}", order: [0, 1, 2]}
# a missing object said in the last clause ("wipe the table then pass me that")
"MISSING_LAST_LINKS": [", then ", " and then ", " and ", ". then ", ", and after that "]
# the vessel of a pour said by what is in it
"POUR_CONTENTS": ["<pour> what's in {o} into {c}", "<pour> the contents of {o} into {c}",
  "<empty> {o} into {c}", "<tip> what's in {o} into {c}", "<pour> whatever is in {o} into {c}"]
