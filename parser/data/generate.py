"""Generate the parser's instruction-plan dataset (train / validation / test / selection JSONL).

    python -m instruct2act.parser.data.generate [--seed 0] [--out DIR]

Every row is ``{"id", "split", "category", "family", "instruction", "plan", "unsupported"}``.
Sentences are composed from *phrasing families* (verb frames per template), object
mentions (synonyms, colours, positions, possessives, distractor objects), chain
connectives, politeness wrappers, rambling context and noise (typos, speech-to-text
lower case). The test split is built only from held-out material: phrasing families,
connective styles, politeness wrappers and out-of-domain requests that training and
validation never contain, so it measures generalisation to new wordings.
The validation split is a random 20 % of the development pool. The selection split, which
chooses the default model with validation, is built like the test split from a held-out
material of its own (the ``*_S`` lists), which no other split or training row contains.
"""
from __future__ import annotations

import argparse
import json
import random
import re
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

from instruct2act.parser.grammar import Frame, chain_ok, chain_steps, frame_ok

N_TRAIN, N_VAL, N_TEST = 1792, 448, 570
DATA_DIR = Path(__file__).resolve().parent

# ---------------------------------------------------------------- object mentions
NOUNS: dict[str, list[str]] = {
    "bottle": ["bottle", "water bottle", "flask", "plastic bottle", "drink bottle"],
    "glass": ["glass", "tumbler", "beaker", "drinking glass", "water glass"],
    "mug": ["mug", "cup", "coffee cup", "cup of tea", "tea mug", "teacup"],
    "bowl": ["bowl", "soup bowl", "deep dish", "cereal bowl", "mixing bowl"],
    "spoon": ["spoon", "teaspoon", "tablespoon", "metal spoon"],
    "sponge": ["sponge", "cloth", "rag", "dishcloth", "scrubber", "wipe", "cleaning cloth"],
    "tray": ["tray", "serving tray", "tea tray"],
    "plate": ["plate", "saucer", "flat dish", "dinner plate", "side plate"],
    "box": ["box", "crate", "container", "bin", "storage box", "cardboard box"],
    "can": ["can", "tin", "soda can", "coke can", "drink can", "tin can"],
    "apple": ["apple", "green apple", "red apple", "piece of fruit"],
    "marker": ["marker", "pen", "sharpie", "felt-tip", "felt tip pen", "marker pen"],
}
ADJ = ["red", "blue", "green", "white", "black", "yellow", "grey", "orange", "pink", "small",
       "big", "large", "little", "tall", "short", "plastic", "metal", "ceramic", "empty",
       "clean", "dirty", "old", "new", "purple", "shiny"]
TEST_ADJ = ["brown", "silver", "striped", "chipped", "heavy"]
PLACES = ["on the left", "on the right", "in front of you", "at the back", "near the edge",
          "by the sink", "by the window", "in the middle", "closest to you", "over there",
          "on the shelf", "at the far end"]
TEST_PLACES = ["nearest the wall", "by the bed", "on the trolley"]
RELPOS = ["next to the {x}", "beside the {x}", "behind the {x}", "near the {x}", "by the {x}",
          "from the {x}"]
TEST_RELPOS = ["to the left of the {x}", "left of the {x}"]
POSS = ["my", "her", "his", "the patient's", "the nurse's", "your", "our"]
PERSON = ["me", "the patient", "the nurse", "the doctor", "him", "her", "them", "us"]
TEST_PERSON = ["the lady", "the gentleman", "the visitor", "my colleague"]
SURFACES = ["table", "counter", "bench", "desk", "work surface", "tabletop", "countertop",
            "kitchen table", "worktop", "bedside table"]
LIQUIDS = ["water", "juice", "milk", "tea", "coffee", "soda", "lemonade", "orange juice"]
CONTENTS = ["tea", "coffee", "soup", "sugar", "milk", "mixture", "porridge", "batter", "drink"]
ON = {"tray": ["on", "onto", "on top of"], "plate": ["on", "onto", "on top of"],
      "table": ["on", "onto", "back on", "down on"], "box": ["in", "into", "inside"],
      "bowl": ["in", "into", "inside"], "mug": ["in", "into"], "glass": ["in", "into"],
      "?": ["on", "in"]}
VESSELS = ["bottle", "mug", "glass", "can", "bowl"]


@dataclass
class Ctx:
    """What a generated sentence draws from: train/dev material or held-out test material."""

    rng: random.Random
    test: bool
    held: bool = False  # set when a held-out item was used in the current sentence
    broad: bool = False  # also draw the broader training material (extra rows only)
    pseudo: float = 0.0  # share of clauses whose verbs become made-up words (extra rows only)
    pseudo_conn: float = 0.0  # share of forward chains whose connective is made up (extra rows only)
    mid_polite: float = 0.0  # share of chain clauses with their own politeness (extra rows only)
    pseudo_wrap: float = 0.0  # share of requests wrapped in made-up chatter (extra rows only)
    made_up: set = field(default_factory=set)  # the made-up verbs drawn so far
    exclude: frozenset = frozenset()  # phrasing families never to use (the verb hold-out split)
    only: frozenset = frozenset()  # phrasing families to use where a template has one
    select: bool = False  # with test: the selection material takes the test material's place

    def pick(self, train: list, test: list | None = None, sel: list | None = None):
        if self.select:
            test = sel
        if not (self.test and test):
            return self.rng.choice(train)
        pool = test if self.rng.random() < 0.5 else train + test
        x = self.rng.choice(pool)
        self.held |= x in test
        return x

    def family(self, items: list):
        """Choose among (name, held_out, ...) items; held-out ones only in the test split."""
        if self.test and self.rng.random() < 0.6:
            items = [x for x in items if x[1]] or items
        elif not self.test:
            items = [x for x in items if not x[1]]
        x = self.rng.choice(items)
        self.held |= bool(x[1])
        return x


def mention(ctx: Ctx, obj: str, bare: bool = False, det: bool = True) -> str:
    """A noun phrase for a canonical object: synonym, maybe an adjective, a position, a possessive."""
    r = ctx.rng
    if obj == "table":
        return "the " + r.choice(["table", "counter", "desk", "table top", "kitchen table"])
    noun = r.choice(NOUNS[obj])
    if bare:
        return noun
    words = []
    if r.random() < 0.3 and " " not in noun:
        words.append(ctx.pick(broad(ctx, ADJ, ADJ_B), TEST_ADJ, SEL_ADJ))
    np_ = " ".join(words + [noun])
    u = r.random()
    if u < 0.12:
        other = r.choice([o for o in NOUNS if o != obj])
        np_ += " " + ctx.pick(broad(ctx, RELPOS, RELPOS_B), TEST_RELPOS, SEL_RELPOS).format(x=r.choice(NOUNS[other][:2]))
    elif u < 0.25:
        np_ += " " + ctx.pick(broad(ctx, PLACES, PLACES_B), TEST_PLACES, SEL_PLACES)
    if not det or (ctx.broad and r.random() < 0.08):  # terse speech drops the article
        return np_
    d = r.random()
    if d < 0.1:
        return r.choice(POSS) + " " + np_
    if d < 0.17:
        return "that " + np_
    if d < 0.22:
        return "this " + np_
    return "the " + np_


def person(ctx: Ctx) -> str:
    return ctx.pick(broad(ctx, PERSON, PERSON_B), TEST_PERSON, SEL_PERSON)


def surface(ctx: Ctx) -> str:
    return "the " + ctx.rng.choice(SURFACES)


# ---------------------------------------------------------------- verb forms
IRREGULAR = {"put": ("putting", "put"), "set": ("setting", "set"), "give": ("giving", "given"),
             "take": ("taking", "taken"), "bring": ("bringing", "brought"),
             "get": ("getting", "got"), "hold": ("holding", "held"), "lay": ("laying", "laid"),
             "stick": ("sticking", "stuck"), "leave": ("leaving", "left"),
             "drop": ("dropping", "dropped"), "grab": ("grabbing", "grabbed"),
             "stir": ("stirring", "stirred"), "mop": ("mopping", "mopped"),
             "pop": ("popping", "popped"), "tip": ("tipping", "tipped"),
             "top": ("topping", "topped"), "shift": ("shifting", "shifted"),
             "use": ("using", "used"), "place": ("placing", "placed"),
             "move": ("moving", "moved"), "wipe": ("wiping", "wiped"),
             "hand": ("handing", "handed"), "pass": ("passing", "passed"),
             "lift": ("lifting", "lifted"), "raise": ("raising", "raised"),
             "pick": ("picking", "picked"), "fill": ("filling", "filled"),
             "pour": ("pouring", "poured"), "add": ("adding", "added"),
             "clean": ("cleaning", "cleaned"), "mix": ("mixing", "mixed"),
             "fetch": ("fetching", "fetched"), "scrub": ("scrubbing", "scrubbed"),
             "polish": ("polishing", "polished"), "deliver": ("delivering", "delivered"),
             "offer": ("offering", "offered"), "transfer": ("transferring", "transferred"),
             "empty": ("emptying", "emptied"), "whisk": ("whisking", "whisked"),
             "swirl": ("swirling", "swirled"), "load": ("loading", "loaded"),
             "store": ("storing", "stored"), "relocate": ("relocating", "relocated"),
             "decant": ("decanting", "decanted"), "serve": ("serving", "served"),
             "splash": ("splashing", "splashed"), "grip": ("gripping", "gripped"),
             "hoist": ("hoisting", "hoisted"), "seize": ("seizing", "seized"),
             "collect": ("collecting", "collected"), "sponge": ("sponging", "sponged"),
             "dust": ("dusting", "dusted"), "wash": ("washing", "washed"),
             "blend": ("blending", "blended"), "return": ("returning", "returned"),
             "carry": ("carrying", "carried"), "tidy": ("tidying", "tidied"),
             "rest": ("resting", "rested"), "sit": ("sitting", "sat"),
             "stand": ("standing", "stood"), "slide": ("sliding", "slid"),
             "let": ("letting", "let"), "make": ("making", "made"),
             "pack": ("packing", "packed"), "plonk": ("plonking", "plonked"),
             "shove": ("shoving", "shoved"), "slip": ("slipping", "slipped"),
             "toss": ("tossing", "tossed"), "chuck": ("chucking", "chucked"),
             "refill": ("refilling", "refilled"), "freshen": ("freshening", "freshened"),
             "give_": ("giving", "given"), "run": ("running", "run")}


def conj(text: str, form: str) -> str:
    """Inflect every ``<verb>`` marker: imperative, gerund ("putting") or perfect ("put")."""
    def sub(m: re.Match) -> str:
        v = m.group(1)
        if v.startswith("_"):  # a made-up verb (pseudo_verb): regular forms
            return v[1:] if form == "imp" else v[1:] + ("ing" if form == "ger" else "ed")
        if form == "imp":
            return v
        ing, pp = IRREGULAR.get(v) or IRREGULAR_B.get(v) or IRREGULAR_S[v]
        return ing if form == "ger" else pp
    return re.sub(r"<(\w+)>", sub, text)


_ONSET = ["b", "bl", "br", "d", "dr", "f", "fl", "fr", "g", "gl", "gr", "k", "kl", "kr", "l", "m", "n",
          "p", "pl", "pr", "r", "s", "sk", "sl", "sm", "sn", "sp", "st", "str", "sw", "t", "tr", "v", "w", "z"]
_NUCLEUS = ["a", "e", "i", "o", "u", "ai", "ee", "oo", "ou", "ea"]
_CODA = ["", "b", "ck", "d", "f", "g", "k", "l", "m", "n", "nd", "nk", "p", "rf", "rk", "rm", "sh",
         "sk", "st", "t", "x", "zz"]


def pseudo_verb(r: random.Random) -> str:
    """A made-up verb ("blorf", "trineask"). Training rows whose verbs are made up teach the
    parser to read a verb it has never seen through its sentence (its objects, "with the
    spoon", "into the glass", a liquid, a person), which is how a person reads one; the
    held-out verbs of the test split are unseen words of this kind to the parser."""
    while True:
        w = "".join(r.choice(_ONSET) + r.choice(_NUCLEUS) for _ in range(r.choice((1, 1, 2)))) + r.choice(_CODA)
        if len(w) >= 4 and w not in _real_words():
            return w


@lru_cache(maxsize=1)
def _real_words() -> frozenset[str]:
    """Words a made-up verb must not be: every verb of the generator (held-out ones too) and
    every whole word of the default embedder's vocabulary (so made-up verbs are split into
    word pieces, like the rare held-out verbs)."""
    from instruct2act.parser.embedder import default_path

    vocab = (default_path() / "vocab.txt").read_text(encoding="utf-8").split()
    return frozenset(IRREGULAR) | frozenset(IRREGULAR_B) | frozenset(w for w in vocab if w.isalpha())


# ---------------------------------------------------------------- phrasing families
# Each family: (name, held_out, [patterns]). Slots: {o} {d} {c} {t} {p} {s} {liq} {in_d}
# ({in_d} = preposition + destination), {cont}. <verb> is inflected by conj().
FAMILIES: dict[str, list[tuple[str, bool, list[str]]]] = {
    "pick_up": [
        ("pickup", False, ["<pick> up {o}", "<pick> {o} up", "<pick> {o}"]),
        ("grab", False, ["<grab> {o}", "<grab> hold of {o}", "<grab> {o} for me"]),
        ("lift", False, ["<lift> {o}", "<lift> {o} up", "<raise> {o}", "<lift> {o} off the table"]),
        ("take", False, ["<take> {o}", "<take> hold of {o}", "<take> {o} and <hold> it"]),
        ("getcollect", False, ["<get> hold of {o}", "<collect> {o}", "<pick> {o} up and <hold> it"]),
        ("hoist", True, ["<hoist> {o}", "<hoist> up {o}", "<seize> {o}"]),
        ("grip", True, ["<grip> {o} and <lift> it", "<hold> {o} up in the air",
                        "<take> {o} in your gripper"]),
    ],
    "pick_place": [
        ("put", False, ["<put> {o} {in_d}", "<place> {o} {in_d}", "<put> {o} down {in_d}"]),
        ("move", False, ["<move> {o} to {d}", "<move> {o} over to {d}", "<transfer> {o} to {d}",
                         "<move> {o} {in_d}"]),
        ("pickput", False, ["<pick> up {o} and <put> it {in_d}", "<grab> {o} and <place> it {in_d}",
                            "<take> {o} and <put> it {in_d}", "<pick> {o} up and <set> it {in_d}"]),
        ("set", False, ["<set> {o} {in_d}", "<set> {o} down {in_d}", "<rest> {o} {in_d}"]),
        ("drop", False, ["<drop> {o} {in_d}", "<drop> {o} off {in_d}", "<toss> {o} {in_d}"]),
        ("goes", False, ["{o} goes {in_d}", "{o} belongs {in_d}", "{o} needs to go {in_d}"]),
        ("want", False, ["i want {o} {in_d}", "{o} should be {in_d}", "i need {o} {in_d}"]),
        ("carry", False, ["<carry> {o} to {d}", "<take> {o} to {d}", "<take> {o} over to {d}"]),
        ("stick", True, ["<stick> {o} {in_d}", "<plonk> {o} {in_d}", "<shove> {o} {in_d}"]),
        ("relocate", True, ["<relocate> {o} to {d}", "<shift> {o} {in_d}", "<slide> {o} {in_d}"]),
        ("store", True, ["<store> {o} {in_d}", "<pack> {o} {in_d}", "<lay> {o} {in_d}"]),
        ("leave", True, ["<take> {o} off the shelf and <leave> it {in_d}",
                         "<collect> {o} and <leave> it {in_d}", "let {o} sit {in_d}"]),
    ],
    "pour": [
        ("pourliq", False, ["<pour> {liq} into {c}", "<pour> some {liq} in {c}",
                            "<pour> a little {liq} into {c}"]),
        ("fill", False, ["<fill> {c} with {liq}", "<fill> {c} up with {liq}", "<fill> up {c}",
                         "<fill> {c}"]),
        ("pourfrom", False, ["<pour> from {o} into {c}", "<pour> {o} into {c}",
                             "<pour> the {liq} from {o} into {c}", "<pour> {o} out into {c}",
                             "<empty> {o} into {c}"]),
        ("add", False, ["<add> {liq} to {c}", "<add> some {liq} to {c}", "<top> up {c} with {liq}",
                        "<top> {c} up"]),
        ("tip", False, ["<tip> {o} into {c}", "<use> {o} to fill {c}", "<tip> the {liq} from {o} into {c}"]),
        ("decant", True, ["<decant> {o} into {c}", "<transfer> the {liq} from {o} to {c}",
                          "<splash> some {liq} into {c}"]),
        ("serve", True, ["<serve> some {liq} in {c}", "<refill> {c} with {liq}",
                         "<freshen> up {c} with some {liq}"]),
    ],
    "stir": [
        ("stir", False, ["<stir> {c}", "<stir> {c} with {t}", "<stir> the {cont} in {c}",
                         "<stir> the {cont} in {c} with {t}"]),
        ("givestir", False, ["give {c} a stir", "give {c} a quick stir with {t}",
                             "give the {cont} in {c} a good stir"]),
        ("usestir", False, ["<use> {t} to stir {c}", "<take> {t} and <stir> {c}",
                            "<grab> {t} and <stir> the {cont} in {c}"]),
        ("mix", False, ["<mix> {c}", "<mix> the {cont} in {c}", "<mix> {c} with {t}",
                        "<mix> up the {cont} in {c}"]),
        ("whisk", True, ["<whisk> {c}", "<whisk> the {cont} in {c} with {t}",
                         "<swirl> {t} around in {c}"]),
        ("blend", True, ["<blend> the {cont} in {c}", "<stir> up {c} using {t}",
                         "<run> {t} round {c} to mix it"]),
    ],
    "clean": [
        ("wipe", False, ["<wipe> {s}", "<wipe> down {s}", "<wipe> {s} down"]),
        ("clean", False, ["<clean> {s}", "<clean> up {s}", "<clean> off {s}"]),
        ("wipewith", False, ["<wipe> {s} with {t}", "<use> {t} to wipe {s}",
                             "<take> {t} and <clean> {s}", "<clean> {s} with {t}"]),
        ("giveclean", False, ["give {s} a wipe", "give {s} a good clean", "give {s} a wipe with {t}"]),
        ("scrub", True, ["<scrub> {s}", "<polish> {s}", "<scrub> {s} with {t}"]),
        ("sponge", True, ["<mop> up the spill on {s}", "<dust> {s}", "<wash> down {s}",
                          "<tidy> up the mess on {s}"]),
    ],
    "give": [
        ("give", False, ["<give> {o} to {p}", "<give> {p} {o}", "<hand> {o} to {p}", "<hand> {p} {o}",
                         "<hand> over {o}"]),
        ("bring", False, ["<bring> {o} to {p}", "<bring> {p} {o}", "<bring> {o} over to {p}",
                          "<bring> {o} here"]),
        ("pass", False, ["<pass> {o} to {p}", "<pass> {p} {o}", "<pass> {o} over"]),
        ("pickgive", False, ["<pick> up {o} and <hand> it to {p}", "<grab> {o} and <give> it to {p}",
                             "<take> {o} and <bring> it to {p}", "<pick> {o} up and <pass> it to {p}"]),
        ("need", False, ["can i have {o}", "i need {o}", "i want {o}", "may i have {o}"]),
        ("fetch", False, ["<fetch> {o} for {p}", "<get> {p} {o}", "<get> {o} for {p}",
                          "<fetch> {p} {o}"]),
        ("deliver", True, ["<deliver> {o} to {p}", "<offer> {o} to {p}", "<let> {p} have {o}"]),
        ("needs", True, ["{p} needs {o}", "{p} would like {o}", "<pass> over {o} to {p}",
                         "<return> {o} to {p}"]),
    ],
}
# pour-then-put: the put clause ({o2} = it / the vessel again)
PUT_AFTER = [("put", False, ["<put> {o2} {in_d}", "<place> {o2} {in_d}", "<set> {o2} down {in_d}",
                             "<leave> {o2} {in_d}"]),
             ("store", True, ["<stick> {o2} {in_d}", "<rest> {o2} {in_d}", "<lay> {o2} {in_d}"])]
PUT_LINK = [", then ", " and then ", " and ", " and after that ", ", and afterwards ", " then "]

# Connectives: (name, held_out, pattern, reversed). A/B are clauses; forms in brackets.
CONNECTIVES = [
    ("then", False, "{A}, then {B}", False), ("andthen", False, "{A} and then {B}", False),
    ("and", False, "{A} and {B}", False), ("afterthat", False, "{A}, and after that {B}", False),
    ("firstthen", False, "first {A}, then {B}", False), ("dotthen", False, "{A}. then {B}", False),
    ("followedby", False, "{A}, followed by {B}", False),
    ("onceyouve", False, "once you've {A:perf}, {B}", False),
    ("butfirst", False, "{B}, but first {A}", True), ("beforeyou", False, "before you {B}, {A}", True),
    ("Bbeforeyou", False, "{A} before you {B}", False),
    ("after", False, "after {A:ger}, {B}", False), ("afteryou", False, "{B} after you {A}", True),
    ("thenplain", False, "{A} then {B}", False),
    # held out for the test split
    ("next", True, "{A}, next {B}", False), ("whendone", True, "{A}, and when you're done {B}", False),
    ("afterwards", True, "{A}; afterwards {B}", False), ("oncedone", True, "{B} once you've {A:perf}", True),
    ("beforethat", True, "{B}, but before that {A}", True), ("priorto", True, "before {B:ger}, {A}", True),
    ("andalso", True, "{A} and also {B}", False),
]
CONNECT3 = [
    ("then3", False, "{A}, then {B}, then {C}", (0, 1, 2)), ("andthen3", False, "{A}, {B} and then {C}", (0, 1, 2)),
    ("first3", False, "first {A}, then {B}, and finally {C}", (0, 1, 2)),
    ("and3", False, "{A} and {B} and {C}", (0, 1, 2)),
    ("afterthat3", False, "{A}, after that {B}, then {C}", (0, 1, 2)),
    ("butfirst3", False, "{B} and then {C}, but first {A}", (0, 1, 2)),
    ("next3", True, "{A}, next {B}, and lastly {C}", (0, 1, 2)),
    ("once3", True, "once you've {A:perf}, {B}, and after that {C}", (0, 1, 2)),
    ("followed3", True, "{A} followed by {B} followed by {C}", (0, 1, 2)),
]

POLITE_PRE = ["please ", "could you ", "can you ", "would you ", "robot, ", "hey robot, ", "okay ",
              "i'd like you to ", "i need you to ", "if you could ", "when you get a chance, ",
              "go ahead and ", "um ", "so ", "now ", "right, ", "could you please ", "can you please "]
POLITE_GER = ["would you mind ", "do you mind "]
POLITE_POST = [" please", " thanks", " thank you", " for me", " now", " when you can",
               " if you don't mind", " right away", " for me please"]
TEST_PRE = ["would it be possible to ", "do me a favour and ", "be a dear and ", "kindly ",
            "i was wondering if you could "]
TEST_POST = [" cheers", " asap", " at your convenience", " would you", " ta"]
RAMBLE = ["ok so ", "alright, um, ", "so basically ", "listen, ", "right so ",
          "we're nearly done here, so ", "the patient is waiting, so ", "it's a bit of a mess here, ",
          "before we finish up, ", "sorry to bother you but ", "i'm in a hurry, "]
TEST_RAMBLE = ["ugh, long day. anyway, ", "i think lunch is ready so ", "quick thing, "]
TAIL = [", that would be great", ", thanks a lot", ", i'd appreciate it", " so it's out of the way",
        " when you have a moment", ", no rush"]

# Out-of-domain requests (the empty plan).
OOD = ["sing a song", "what time is it", "open the door", "open the bottle", "fold the towel",
       "turn on the lights", "tell me a joke", "close the window", "water the plants",
       "cut the apple", "peel the apple", "eat the apple", "throw the ball", "dance for me",
       "wash the mug", "wipe the tray", "clean the plate", "cook some pasta", "play some music",
       "what's the weather like", "how are you", "make the bed", "shut the fridge",
       "unscrew the cap of the bottle", "shake the bottle", "break the glass",
       "write a note with the marker", "draw a picture", "count the apples", "call my daughter",
       "open the box", "read me the news", "turn off the tv", "wash the bowl", "wipe the plate",
       "vacuum the floor", "charge your battery", "lock the door", "squash the can",
       "open the window", "close the box", "what is your name", "take out the rubbish",
       "iron my shirt", "wash the dishes", "crush the can", "heat up the soup", "slice the bread",
       "feed the cat", "turn the tap on", "wipe the bowl", "clean the mug", "shake hands with me",
       "switch off the oven", "find my glasses", "set an alarm", "walk the dog", "paint the box"]
TEST_OOD = ["microwave my lunch", "tie my shoelaces", "book a taxi", "open the curtains",
            "sweep the floor", "rinse the glass", "polish the spoon", "fix the chair",
            "what day is it today", "empty the dishwasher", "make me a sandwich", "bake a cake"]
FOREIGN = ["pon la lata en la caja", "mets la bouteille sur le plateau", "stell die tasse auf das tablett",
           "metti la mela nel piatto", "coloca o copo na bandeja", "limpia la mesa", "nettoie la table",
           "wisch den tisch ab", "dame el vaso por favor", "donne-moi la tasse",
           "gib mir bitte den löffel", "versa l'acqua nel bicchiere", "pega a garrafa",
           "remueve el té con la cuchara", "prends la pomme", "heb die dose auf",
           "zet de mok op het dienblad", "podnieś jabłko", "passe-moi le stylo s'il te plaît",
           "vierta el agua en el vaso", "leg den apfel in die schüssel", "puoi prendere la bottiglia",
           "把杯子放在托盘上", "コップを取って", "возьми чашку", "ضع العلبة في الصندوق",
           "컵을 쟁반에 놓아줘", "ले लो बोतल"]
TEST_FOREIGN = ["ponga la botella en la mesa", "mets le gobelet dans la boîte",
                "bring mir den becher", "prendi il cucchiaio", "sätt muggen på brickan",
                "把苹果给我", "положи яблоко в миску"]
NOISE = ["asdf qwer", "blah blah blah", "hmm", "hello", "thanks", "yes", "no", "okay", "the",
         "uh", "test test", "good morning", "never mind", "stop", "nothing",
         "12345", "what", "lalala"]
TEST_NOISE = ["zzz", "testing one two", "hi there", "sorry", "whatever"]


# ---------------------------------------------------------------- broader training material
# Used only by generate_extra (ctx.broad): more phrasings, connective orders, wrappers and
# noise from the development side. Nothing here is one of the test split's held-out items,
# and the three shipped splits are unchanged (their random streams never read these lists).
IRREGULAR_B = {"position": ("positioning", "positioned"), "park": ("parking", "parked"),
               "send": ("sending", "sent"), "transport": ("transporting", "transported"),
               "deposit": ("depositing", "deposited"), "remove": ("removing", "removed"),
               "clear": ("clearing", "cleared"), "combine": ("combining", "combined"),
               "snatch": ("snatching", "snatched"), "bring_": ("bringing", "brought"),
               "finish": ("finishing", "finished"), "start": ("starting", "started"),
               "go": ("going", "gone"), "do": ("doing", "done"), "throw": ("throwing", "thrown")}
FAMILIES_B: dict[str, list[tuple[str, bool, list[str]]]] = {
    "pick_up": [
        ("pickup_b", False, ["<lift> up {o}", "<pick> {o} off the table", "<raise> {o} up",
                             "<snatch> {o}", "<get> {o} off the table", "<take> {o} up",
                             "<pick> up {o} and <hold> it up"]),
        ("pickup_terse", False, ["{o} up", "up with {o}", "{o}, pick up"]),
        ("pickup_want", False, ["i want you to pick up {o}", "{o} needs picking up",
                                "<lift> {o} so i can see it"]),
    ],
    "pick_place": [
        ("put_b", False, ["<position> {o} {in_d}", "<park> {o} {in_d}", "<pop> {o} {in_d}",
                          "<put> {o} away {in_d}", "<get> {o} {in_d}", "<deposit> {o} {in_d}",
                          "<chuck> {o} {in_d}", "<load> {o} {in_d}"]),
        ("move_b", False, ["<bring> {o} to {d}", "<bring> {o} over to {d}", "<transport> {o} to {d}",
                           "<move> {o} across to {d}", "<take> {o} and <move> it to {d}"]),
        ("front_b", False, ["{in_d}, <put> {o}", "{in_d} <place> {o}", "{in_d} is where {o} goes"]),
        ("terse_b", False, ["{o} {in_d}", "{o} to {d}", "{o} -> {d}", "{o} onto {d}"]),
        ("want_b", False, ["make sure {o} ends up {in_d}", "{o} has to go {in_d}",
                           "can {o} go {in_d}", "{o} would be better {in_d}"]),
    ],
    "pour": [
        ("pour_b", False, ["<pour> {liq} from {o} into {c}", "<pour> some {liq} out of {o} into {c}",
                           "<fill> {c} from {o}", "<fill> {c} using {o}", "<pour> {c} some {liq}",
                           "<put> some {liq} in {c}", "<get> some {liq} into {c}",
                           "<pour> out {o} into {c}", "<empty> the {liq} into {c}"]),
        ("pour_want", False, ["{c} needs filling", "i'd like some {liq} in {c}", "{c} should be full",
                              "<give> {c} some {liq}"]),
    ],
    "stir": [
        ("stir_b", False, ["<stir> {c} around", "<stir> round {c}",
                           "<mix> {c} up with {t}", "<mix> {c} well", "<give> {c} a mix",
                           "<combine> the {cont} in {c}", "<stir> the {cont} in {c} thoroughly",
                           "<give> the {cont} a stir", "<stir> {c} up"]),
        ("stir_terse", False, ["{c} needs stirring", "{c}, stir", "stir {c} pls"]),
    ],
    "clean": [
        ("clean_b", False, ["<wipe> off {s}", "<wipe> {s} clean", "<clean> {s} down", "<wipe> over {s}",
                            "<get> {s} clean", "<remove> the crumbs from {s}", "<wipe> the spill off {s}",
                            "<clear> the mess off {s}",
                            "<run> {t} over {s}", "<wipe> the dirt off {s} with {t}"]),
        ("clean_want", False, ["{s} is dirty", "{s} needs a wipe", "{s} needs cleaning"]),
    ],
    "give": [
        ("give_b", False, ["<give> over {o}", "<hand> {o} back to {p}", "<bring> {o} back to {p}",
                           "<bring> {o} my way", "<send> {o} over to {p}", "<pass> {o} across to {p}",
                           "<hand> across {o}", "<take> {o} over to {p}"]),
        ("want_b", False, ["i'd like {o}", "could i get {o}", "i could use {o}", "{o} for {p}",
                           "{o} please", "{o} to me", "got {o}? pass it here"]),
    ],
}
PUT_AFTER_B = [("put_b", False, ["<pop> {o2} {in_d}", "<position> {o2} {in_d}", "<get> {o2} {in_d}",
                                 "<move> {o2} {in_d}"])]
PUT_LINK_B = [", after which ", " and once that's finished ", ", and then ", " then after that ",
              " and straight after ", ". then "]
CONNECTIVES_B = [
    ("afterthen_b", False, "{A}, and then {B}", False), ("thenafter_b", False, "{A}, then after that {B}", False),
    ("afterwhich_b", False, "{A}, after which {B}", False), ("subseq_b", False, "{A}, subsequently {B}", False),
    ("assoon_b", False, "as soon as you've {A:perf}, {B}", False),
    ("assoonrev_b", False, "{B} as soon as you've {A:perf}", True),
    ("afterrev_b", False, "{B} after {A:ger}", True), ("havingdone_b", False, "having {A:perf}, {B}", False),
    ("whenyouverev_b", False, "{B} when you've {A:perf}", True),
    ("firstrev_b", False, "{B}, but {A} first", True), ("actually_b", False, "{B}. oh, and {A} first", True),
    ("beforeyourev_b", False, "before you {B}, make sure you {A}", True),
    ("startby_b", False, "start by {A:ger}, then {B}", False), ("finish_b", False, "{A} and finish by {B:ger}", False),
    ("sentences_b", False, "{A}. {B}", False), ("comma_b", False, "{A}, {B}", False),
    ("andthenuh_b", False, "{A} and uh then {B}", False), ("aswell_b", False, "{A} as well as {B:ger}", False),
    ("first2_b", False, "first {A} and then {B}", False), ("step_b", False, "step one {A}, step two {B}", False),
    ("later_b", False, "{A} and later {B}", False), ("plus_b", False, "{A}, plus {B}", False),
]
CONNECT3_B = [
    ("comma3_b", False, "{A}, {B}, then {C}", (0, 1, 2)), ("sent3_b", False, "{A}. {B}. {C}", (0, 1, 2)),
    ("ordinal3_b", False, "first {A}, second {B}, third {C}", (0, 1, 2)),
    ("startfinish3_b", False, "start by {A:ger}, then {B}, and finish by {C:ger}", (0, 1, 2)),
    ("andthen3_b", False, "{A} and then {B} and then {C}", (0, 1, 2)),
    ("afterwhich3_b", False, "{A}, after which {B}, and then {C}", (0, 1, 2)),
    ("finally3_b", False, "{A}, then {B}, finally {C}", (0, 1, 2)),
    ("assoon3_b", False, "as soon as you've {A:perf}, {B} and then {C}", (0, 1, 2)),
    ("rev3_b", False, "{C}, but first {A} and then {B}", (0, 1, 2)),
    ("rev3b_b", False, "{B} and {C}, but {A} first", (0, 1, 2)),
    ("after3_b", False, "after {A:ger}, {B}, then {C}", (0, 1, 2)),
    ("mixed3_b", False, "{A}, and after that {B}. then {C}", (0, 1, 2)),
]
POLITE_PRE_B = ["would you be so kind as to ", "i'd appreciate it if you could ", "could you possibly ",
                "any chance you could ", "please could you ", "can i ask you to ", "would you please ",
                "if it's not too much trouble, ", "i'd love it if you could ", "you should ",
                "you need to ", "time to ", "i would like you to ", "it would be great if you could ",
                "do you think you could ", "i'd be grateful if you could ", "can you go ahead and ",
                "robot please ", "ok robot, ", "hey there, could you ", "please, ", "pls ", "plz ",
                "can u ", "could u ", "i want you to ", "help me out and ", "your next job: ",
                "try to ", "see if you can "]
POLITE_GER_B = ["would you mind ", "do you mind ", "how about ", "what about ", "could you try ",
                "i'd appreciate you ", "start "]
POLITE_POST_B = [" if possible", " if you can", " quickly", " please and thank you", " ok?", " thx",
                 " pls", " no hurry", " real quick", " many thanks", " thanks so much", " yeah",
                 " for me thanks", " okay", " please robot", " if that's ok", " carefully",
                 " gently", " thanks robot"]
RAMBLE_B = ["right then, ", "okay here's the thing, ", "so um yeah, ", "oh and, ", "one more thing, ",
            "while i'm thinking of it, ", "the kitchen is a mess so ", "my hands are full, so ",
            "since you're there, ", "if you're not busy, ", "er, ", "well, ", "anyway, ", "look, ",
            "hey, ", "excuse me, ", "ok robot listen, ", "alright alright, ", "so, uh, ",
            "i'm about to sit down and ", "we have guests coming so ", "hmm, let me think... ",
            "erm so what i need is, ", "oh dear, ", "good, now ", "okay, "]
TAIL_B = [", i think", " or whatever", ", ok", " if that's alright", ", you're a star", " before i forget",
          " and that's it", ", that's all", " i guess", ", thanks in advance", ", please and thanks"]
ADJ_B = ["wooden", "tiny", "huge", "dark", "light", "round", "square", "paper", "cold", "hot", "full",
         "half-empty", "favourite", "usual", "spare", "dirty old", "nice", "glossy", "matte", "grubby"]
PLACES_B = ["by the door", "near the oven", "next to the fridge", "in the corner", "at the front",
            "furthest from you", "on the far left", "to your right", "to your left", "right in front",
            "at the end of the table", "that i left out", "you just used", "from earlier",
            "that's empty", "with the label", "with the handle"]
RELPOS_B = ["in front of the {x}", "close to the {x}", "opposite the {x}", "under the {x}",
            "that's next to the {x}", "which is by the {x}"]
PERSON_B = ["my wife", "my husband", "the kid", "grandma", "grandad", "the man", "the woman",
            "my son", "my daughter", "the carer", "mum", "dad", "the chef", "the boss", "sam"]
OOD_B = ["clean the window", "wash my hair", "order a pizza", "fold the laundry", "open the fridge",
         "boil the kettle", "close the door", "turn up the heating", "check the oven",
         "water the garden", "cut the bread", "knit a scarf", "do my homework", "what's two plus two",
         "who are you", "play chess with me", "take a photo", "turn the page", "open the tin",
         "screw the lid on the bottle", "stack the plates", "drink the water", "smell the apple",
         "flip the pancake", "light a candle", "answer the phone", "wash the apple",
         "scratch my back", "hang up my coat", "peel the orange", "sharpen the pencil",
         "lift the table", "move the fridge", "wash the tray", "clean the box", "wipe the mug",
         "open the can", "throw the apple at me", "bite the apple", "dry the glass",
         "how tall are you", "tell me about yourself", "sit down", "go to sleep", "shut down",
         "fill in the form", "call an ambulance", "turn off the lights", "change the channel",
         "what should i cook", "is it raining", "print the document", "buy some milk"]
FOREIGN_B = ["pon el vaso en la bandeja", "prends la tasse s'il te plaît", "nimm den apfel",
             "sposta la scatola", "pega o copo", "mescola il tè", "rühr den tee um",
             "essuie la table", "dame la manzana", "geef me de lepel", "杯子给我", "りんごを取って",
             "дай мне ложку", "podaj mi kubek"]
NOISE_B = ["ok thanks", "wait", "sorry what", "bye", "ummm", "nevermind", "is it working", "robot",
           "hey", "huh", "great", "cool", "fine", "done", "uh huh", "what was that", "good job"]
# Used only by generate_selection: phrasings of no other material (development, broader
# training, test), written from the test split's definition (unseen verb frames, connectives,
# wrappers and words), never from its items. The selection split they make chooses the
# default model by how it generalises (train.choose_default); no training row uses them.
IRREGULAR_S = {"nab": ("nabbing", "nabbed"), "clutch": ("clutching", "clutched"),
               "scoop": ("scooping", "scooped"), "clasp": ("clasping", "clasped"),
               "tuck": ("tucking", "tucked"), "plant": ("planting", "planted"),
               "perch": ("perching", "perched"), "nestle": ("nestling", "nestled"),
               "dump": ("dumping", "dumped"), "dribble": ("dribbling", "dribbled"),
               "trickle": ("trickling", "trickled"), "ladle": ("ladling", "ladled"),
               "drizzle": ("drizzling", "drizzled"), "dispense": ("dispensing", "dispensed"),
               "churn": ("churning", "churned"), "agitate": ("agitating", "agitated"),
               "beat": ("beating", "beaten"), "buff": ("buffing", "buffed"), "sanitise": ("sanitising", "sanitised"),
               "disinfect": ("disinfecting", "disinfected"), "rub": ("rubbing", "rubbed"),
               "spruce": ("sprucing", "spruced"), "lend": ("lending", "lent"),
               "present": ("presenting", "presented"), "supply": ("supplying", "supplied"),
               "provide": ("providing", "provided")}
FAMILIES_S: dict[str, list[tuple[str, bool, list[str]]]] = {
    "pick_up": [("nab_s", True, ["<nab> {o}", "<clutch> {o}", "<scoop> up {o}", "<clasp> {o}"])],
    "pick_place": [("tuck_s", True, ["<tuck> {o} {in_d}", "<plant> {o} {in_d}", "<perch> {o} {in_d}",
                                     "<nestle> {o} {in_d}", "<dump> {o} {in_d}"])],
    "pour": [("dribble_s", True, ["<dribble> some {liq} into {c}", "<trickle> the {liq} from {o} into {c}",
                                  "<ladle> some {liq} into {c}", "<drizzle> {liq} into {c}",
                                  "<dispense> {o} into {c}"])],
    "stir": [("churn_s", True, ["<churn> the {cont} in {c}", "<agitate> {c} with {t}", "<beat> the {cont} in {c}",
                                "<churn> {c} with {t}"])],
    "clean": [("buff_s", True, ["<buff> {s}", "<sanitise> {s}", "<disinfect> {s} with {t}", "<rub> down {s}",
                                "<spruce> up {s}"])],
    "give": [("lend_s", True, ["<lend> {p} {o}", "<present> {o} to {p}", "<supply> {p} with {o}",
                               "<provide> {p} with {o}"]),
             ("asking_s", True, ["{p} is asking for {o}", "{p} has been wanting {o}"])],
}
PUT_AFTER_S = [("tuck_s", True, ["<tuck> {o2} {in_d}", "<perch> {o2} {in_d}", "<plant> {o2} {in_d}"])]
CONNECTIVES_S = [
    ("fromthere_s", True, "{A}, and from there {B}", False), ("whereupon_s", True, "{A}, whereupon {B}", False),
    ("followingthat_s", True, "{A}; following that, {B}", False),
    ("thereafter_s", True, "{A}, and thereafter {B}", False),
    ("withthat_s", True, "{A}, and with that done, {B}", False),
    ("aheadof_s", True, "ahead of {B:ger}, {A}", True), ("beforehand_s", True, "{B}, though {A} beforehand", True),
]
CONNECT3_S = [
    ("fromthere3_s", True, "{A}, from there {B}, and to finish {C}", (0, 1, 2)),
    ("begin3_s", True, "begin by {A:ger}, move on to {B:ger}, and wrap up by {C:ger}", (0, 1, 2)),
    ("thereafter3_s", True, "{A}, thereafter {B}, and last of all {C}", (0, 1, 2)),
]
SEL_PRE = ["might you ", "if you would, ", "i'd be thankful if you'd ", "would you care to ",
           "robot, if it's no bother, "]
SEL_POST = [" much obliged", " in a sec", " if you'd be so good", " when it suits", " appreciated"]
SEL_RAMBLE = ["gosh, what a morning. so ", "bit of a mess in here, ", "the guests have gone, so ", "honestly, "]
SEL_ADJ = ["enamel", "steel", "chunky", "speckled", "dented"]
SEL_PLACES = ["on the windowsill", "beside the toaster", "by the radiator"]
SEL_RELPOS = ["just right of the {x}", "a little behind the {x}"]
SEL_PERSON = ["the porter", "my neighbour", "the cleaner", "auntie"]
SEL_OOD = ["knead the dough", "repair the lamp", "hoover the rug", "brush my teeth", "sew on a button",
           "mow the lawn", "plug in the phone", "juggle the apples"]
SEL_FOREIGN = ["metti la tazza sul vassoio", "coloca la manzana en el plato", "zet het bord in de doos",
               "wirf die dose in den karton", "verse l'eau dans le verre"]
SEL_NOISE = ["erm hang on", "oops", "forget it", "uh oh", "bless you"]
FILLERS = ["um", "uh", "er", "like", "you know", "erm", "i mean"]
STT = {"two": "to", "tray": "trey", "mug": "mag", "cup": "cop", "the": "a", "bowl": "bowel",
       "spoon": "spun", "plate": "plait", "put": "but", "glass": "class",
       "marker": "marcher", "sponge": "spunge", "into": "in to", "onto": "on to", "box": "bocks"}


def broad(ctx: Ctx, items: list, extra: list) -> list:
    """``items``, plus the broader training material when the context draws extra rows."""
    return items + extra if ctx.broad else items


def speech_noise(r: random.Random, text: str) -> str:
    """Speech-to-text artefacts: fillers, a repeated word, a mis-heard word."""
    words = text.split(" ")
    u = r.random()
    if u < 0.4 and len(words) > 2:
        words.insert(r.randrange(1, len(words)), r.choice(FILLERS))
    elif u < 0.6:
        i = r.randrange(len(words))
        words.insert(i, words[i])
    elif u < 0.85:
        idx = [i for i, w in enumerate(words) if w in STT]
        if idx:
            i = r.choice(idx)
            words[i] = STT[words[i]]
    return " ".join(words)


# ---------------------------------------------------------------- frames with text
def rand_frame(ctx: Ctx, task: str) -> Frame:
    """A random sensible frame for a template."""
    r = ctx.rng
    for _ in range(100):
        if task in ("pick_up", "give"):
            f = Frame(task, {"o": r.choice(list(NOUNS))})
        elif task == "pick_place":
            o = r.choice(list(NOUNS))
            d = r.choice(["tray", "plate", "box", "bowl", "table"] + (["mug", "glass"] if o in ("spoon", "marker") else []))
            f = Frame(task, {"o": o, "d": d})
        elif task in ("pour", "pour_put"):
            o = r.choice(VESSELS) if r.random() < 0.5 else "bottle"
            args = {"o": o, "c": r.choice(["glass", "mug", "bowl"])}
            if task == "pour_put":
                args["d"] = r.choice(["tray", "plate", "box", "bowl"])
            f = Frame(task, args)
        elif task == "stir":
            f = Frame(task, {"t": "marker" if r.random() < 0.15 else "spoon",
                             "c": r.choice(["bowl", "mug", "glass"])})
        else:
            f = Frame("clean", {"t": "sponge"})
        if frame_ok(f):
            return f
    raise RuntimeError(task)


def in_d(ctx: Ctx, d: str) -> str:
    prep = ctx.rng.choice(ON[d])
    if d == "table":
        return prep + " " + mention(ctx, "table")
    return prep + " " + mention(ctx, d)


def clause(ctx: Ctx, f: Frame, form: str = "imp", missing: set[str] | None = None,
           pron: dict[str, str] | None = None) -> tuple[str, str]:
    """Render one frame as a clause; returns (text, family name). ``missing`` slots become
    "it/this/that"; ``pron`` slots are replaced by a pronoun referring back."""
    r = ctx.rng
    missing = missing or set()
    pron = pron or {}
    key = "pour" if f.task == "pour_put" else f.task
    families = allowed(ctx, FAMILIES[key], FAMILIES_B.get(key, []), FAMILIES_S.get(key, []))
    fam, _, pats = ctx.family(families)
    a = f.args
    pats = list(pats)
    # Pattern constraints from the frame.
    if f.task in ("pour", "pour_put"):
        if a["o"] == "bottle" and "o" not in missing and "o" not in pron and r.random() < 0.6:
            pats = [p for p in pats if "{o}" not in p] or pats
        else:
            pats = [p for p in pats if "{o}" in p] or None
            if pats is None:
                fam, _, pats = next(x for x in FAMILIES["pour"] if x[0] == "pourfrom")
                pats = list(pats)
    if f.task == "stir":
        named = a.get("t") != "spoon" or r.random() < 0.5
        keep = [p for p in pats if ("{t}" in p) == named]
        if not keep and a.get("t") != "spoon":  # a family that never names the tool
            fam, _, keep = next(x for x in FAMILIES["stir"] if x[0] == "stir")
            keep = [p for p in keep if "{t}" in p]
        pats = keep or pats
    if f.task == "clean":
        named = r.random() < 0.4
        keep = [p for p in pats if ("{t}" in p) == named]
        pats = keep or pats
    for slot in missing | set(pron):
        need = ("{in_d}", "{d}") if slot == "d" else ("{" + slot + "}",)
        pats = [p for p in pats if any(n in p for n in need)] or pats
    pat = r.choice(pats)
    if form != "imp" and not pat.startswith("<"):
        pat = r.choice([p for fam_ in families
                        for p in fam_[2] if p.startswith("<") and not fam_[1]])
        if f.task in ("pour", "pour_put") and a["o"] != "bottle" and "{o}" not in pat:
            pat = "<pour> {o} into {c}"
        if f.task == "stir" and "{t}" not in pat and a.get("t") == "marker":
            pat = "<stir> {c} with {t}"
    if form == "imp" and not pat.startswith("<") and "{p}" not in pat and f.task != "give" \
            and not pat.startswith("give"):
        form = "imp"

    def np(slot: str, obj: str) -> str:
        if slot in missing:
            return r.choice(["it", "it", "this", "that", "that one", "this one"])
        if slot in pron:
            return pron[slot]
        return mention(ctx, obj)

    vals = {
        "o": np("o", a.get("o", "?")) if "o" in a else "",
        "c": np("c", a.get("c", "?")) if "c" in a else "",
        "t": np("t", a.get("t", "spoon")) if "t" in a else "",
        "p": person(ctx), "s": surface(ctx), "liq": r.choice(LIQUIDS), "cont": r.choice(CONTENTS),
    }
    if "d" in a and f.task == "pick_place":
        if "d" in missing:
            vals["in_d"] = r.choice(["over there", "there", "somewhere", "in it", "on that",
                                     "on there", "in there"])
            vals["d"] = r.choice(["there", "over there", "somewhere else", "that one"])
        else:
            vals["in_d"] = in_d(ctx, a["d"])
            vals["d"] = mention(ctx, a["d"])
    text = conj(made_up(ctx, pat).format(**vals), form)
    if f.task == "pour_put":
        pfam, _, ppats = ctx.family(selection(ctx, broad(ctx, PUT_AFTER, PUT_AFTER_B), PUT_AFTER_S))
        # "it" only when the vessel was named: after "fill the glass", "it" would be the glass
        named_o = "{o}" in pat and "o" not in missing
        o2 = r.choice(["it", "it", "the " + r.choice(NOUNS[a["o"]][:3])]) if named_o \
            else "the " + r.choice(NOUNS[a["o"]][:3])
        # the put clause keeps its real verb: with both verbs made up, "V the bottle into the
        # glass and W it on the plate" reads as well as two templates as one pour-then-put
        put = conj(r.choice(ppats).format(o2=o2, in_d=in_d(ctx, a["d"])), form)
        text = text + r.choice(broad(ctx, PUT_LINK, PUT_LINK_B)) + put
        fam += "+" + pfam
    return text, fam


def made_up(ctx: Ctx, pat: str) -> str:
    """``pat`` with, for a ``ctx.pseudo`` share of clauses, each ``<verb>`` made up."""
    if not (ctx.pseudo and ctx.rng.random() < ctx.pseudo):
        return pat

    def sub(_m: re.Match) -> str:
        w = pseudo_verb(ctx.rng)
        ctx.made_up.add(w)
        return f"<_{w}>"
    return re.sub(r"<\w+>", sub, pat)


# made-up connectives join clauses in the order they are said: a person who meets an
# unknown joiner between two requests does them in turn
MADE_UP_LINKS2 = ["{A}, and {X} {B}", "{A} and {X} {B}", "{A}, {X} {B}", "{A}. {X} {B}", "{A} {X} {B}",
                  "{A}, {X}, {B}", "{A}; {X} {B}"]
MADE_UP_LINKS3 = ["{A}, {X} {B}, {Y} {C}", "{A}, {X} {B}, and {Y} {C}", "{A} {X} {B} and {Y} {C}",
                  "{A}. {X} {B}. {Y} {C}", "{A} and {X} {B}, {Y} {C}"]


def made_up_connective(ctx: Ctx, n: int) -> str:
    """A forward chain pattern whose connectives are one to three made-up words ("{A}, and
    skag blorf {B}"): the parser learns to read a joiner it has never seen ("next", "and
    also") as "then" instead of dropping or reordering a clause."""
    r = ctx.rng
    pat = r.choice(MADE_UP_LINKS2 if n == 2 else MADE_UP_LINKS3)
    for slot in ("{X}", "{Y}"):
        if slot in pat:
            words = [pseudo_verb(r) for _ in range(r.choice((1, 1, 2, 3)))]
            ctx.made_up.update(words)
            pat = pat.replace(slot, " ".join(words))
    return pat


def selection(ctx: Ctx, items: list, sel: list) -> list:
    """``items``; for the selection split, their training ones and ``sel`` as the held-out ones."""
    return [c for c in items if not c[1]] + sel if ctx.select else items


# made-up chatter around a request: what a person says besides the request itself
MADE_UP_WRAPS = ["{X}, {T}", "{X} so {T}", "{X}. {T}", "{X}, so {T}", "{X} and {T}", "{T}, {X}", "{T} {X}",
                 "{T}. {X}"]


def made_up_wrapper(ctx: Ctx, text: str) -> str:
    """For a ``ctx.pseudo_wrap`` share of requests, one to four made-up words said before or
    after it ("blorf skag, so put the cup on the tray", "wipe the table, trineask"): chatter
    the parser does not know ("gosh, what a morning", "be a dear and") is not the request,
    and does not make it out of domain."""
    r = ctx.rng
    if not (ctx.pseudo_wrap and r.random() < ctx.pseudo_wrap):
        return text
    words = [pseudo_verb(r) for _ in range(r.choice((1, 2, 2, 3, 4)))]
    ctx.made_up.update(words)
    return r.choice(MADE_UP_WRAPS).replace("{X}", " ".join(words)).replace("{T}", text)


def allowed(ctx: Ctx, items: list, extra: list, sel: list = ()) -> list:
    """The (name, ...) items a context may use (verb families, connectives): ``broad``'s (or
    the selection split's, :func:`selection`), less ``ctx.exclude``, within ``ctx.only``
    where any item is in it."""
    items = [c for c in selection(ctx, broad(ctx, items, extra), list(sel)) if c[0] not in ctx.exclude]
    if ctx.only:
        items = [c for c in items if c[0] in ctx.only] or items
    return items


def imperative(ctx: Ctx, text: str) -> bool:
    """Whether ``text`` starts with a verb (or "first", "before" ...), so "could you" fits before it."""
    verbs = set(IRREGULAR) | (set(IRREGULAR_B) | {"as", "start", "step", "make"} if ctx.broad else set()) \
        | (set(IRREGULAR_S) | {"ahead", "begin"} if ctx.select else set())
    return text.split(" ")[0] in verbs | ctx.made_up | {"first", "before", "after", "once"}


def mid_polite(ctx: Ctx, text: str, form: str, last: bool) -> str:
    """For a ``ctx.mid_polite`` share of a chain's clauses, politeness of their own inside the
    sentence ("wipe the table, and then when you get a chance, stir the tea", "put the cup
    away if you don't mind, then ..."): what follows "when you ..." or "please" is not always
    the end of the request."""
    r = ctx.rng
    if not (ctx.mid_polite and r.random() < ctx.mid_polite):
        return text
    if form == "imp" and imperative(ctx, text) and (last or r.random() < 0.5):
        return r.choice(broad(ctx, POLITE_PRE, POLITE_PRE_B)) + text
    if not last:
        return text + r.choice(broad(ctx, POLITE_POST, POLITE_POST_B))
    return text


def said_last(pat: str, clauses: str) -> str:
    """Which of a chain pattern's clauses ("AB", "ABC") comes last in its words."""
    return max(clauses, key=lambda k: pat.index("{" + k))


def style(ctx: Ctx, text: str, form_ok: bool = True) -> tuple[str, str]:
    """Wrap a clause in politeness / rambling / terse style and surface noise."""
    r = ctx.rng
    u = r.random()
    tag = "plain"
    # a request wrapper ("could you ...") only fits a clause that starts with a verb
    if u < 0.35 and not imperative(ctx, text):
        u = 0.4
    if u < 0.35:
        if ctx.test and r.random() < 0.6:
            text = r.choice(SEL_PRE if ctx.select else TEST_PRE) + text
            tag = "polite_select" if ctx.select else "polite_test"
            ctx.held = True
        else:
            text = r.choice(broad(ctx, POLITE_PRE, POLITE_PRE_B)) + text
            tag = "polite"
    elif u < 0.5:
        text = text + ctx.pick(broad(ctx, POLITE_POST, POLITE_POST_B), TEST_POST, SEL_POST)
        tag = "polite_post"
    elif u < 0.62:
        text = ctx.pick(broad(ctx, RAMBLE, RAMBLE_B), TEST_RAMBLE, SEL_RAMBLE) + text + \
            (r.choice(broad(ctx, TAIL, TAIL_B)) if r.random() < 0.5 else "")
        tag = "rambling"
    wrapped = made_up_wrapper(ctx, text)
    return wrapped, tag + ("+wrap" if wrapped != text else "")


def typo(r: random.Random, text: str) -> str:
    words = text.split(" ")
    idx = [i for i, w in enumerate(words) if len(w) >= 4 and w.isalpha()]
    if not idx:
        return text
    i = r.choice(idx)
    w = words[i]
    k = r.randrange(1, len(w) - 1)
    op = r.random()
    if op < 0.3:
        w = w[:k] + w[k + 1:]
    elif op < 0.6:
        w = w[:k - 1] + w[k] + w[k - 1] + w[k + 1:]
    elif op < 0.8:
        w = w[:k] + w[k] + w[k:]
    else:
        w = w[:k] + r.choice("aeiouy") + w[k + 1:]
    words[i] = w
    text = " ".join(words)
    return text.replace(" the ", " teh ", 1) if r.random() < 0.1 else text


def surface_form(r: random.Random, text: str, noisy: bool = False) -> str:
    """Punctuation and case: speech-to-text lower case, or written with capital and mark.
    ``noisy`` (extra rows): more typos, sometimes two, and speech-to-text artefacts."""
    text = re.sub(r"\s+", " ", text).strip()
    if r.random() < 0.2:
        text = typo(r, text)
    if noisy:
        if r.random() < 0.15:
            text = typo(r, text)
        if r.random() < 0.2:
            text = speech_noise(r, text)
    u = r.random()
    if u < 0.4:
        return re.sub(r"[.,;!?]", "", text).lower()
    end = "?" if re.match(r"(could|can|would|may|do|mind|i was)", text) else r.choice([".", ".", "!", ""])
    return text[0].upper() + text[1:] + end


# ---------------------------------------------------------------- categories
def single(ctx: Ctx, task: str) -> dict:
    f = rand_frame(ctx, task)
    if ctx.broad and ctx.rng.random() < 0.08:  # "would you mind putting ..."
        text, fam = clause(ctx, f, "ger")
        text = ctx.rng.choice(POLITE_GER_B) + text
        return _row(ctx, text, [f], task, fam + "/polite_ger")
    text, fam = clause(ctx, f)
    text, tag = style(ctx, text)
    return _row(ctx, text, [f], task, fam + "/" + tag)


def chain(ctx: Ctx, n: int) -> dict:
    r = ctx.rng
    while True:
        tasks = tuple(r.choice(list(FAMILIES) + ["pour_put", "pick_place", "give"]) for _ in range(n))
        if chain_ok(tasks) and (n < 3 or len(set(tasks)) > 1):
            break
    frames = [rand_frame(ctx, t) for t in tasks]
    for i in range(1, n):  # "pour from o ..., then put o on d" is the pour-then-put template
        while (frames[i - 1].task in ("pour", "pour_put") and frames[i].task == "pick_place"
               and frames[i].args["o"] == frames[i - 1].args["o"]):
            frames[i] = rand_frame(ctx, "pick_place")
    # list style: "put the can on the tray and the apple in the bowl"
    if n >= 2 and all(t == "pick_place" for t in tasks) and r.random() < 0.5:
        verb = r.choice(["put", "place", "move", "set"])
        parts = [f"{mention(ctx, f.args['o'])} {in_d(ctx, f.args['d'])}" for f in frames]
        text = f"{verb} " + (", ".join(parts[:-1]) + " and " + parts[-1])
        text, tag = style(ctx, text)
        return _row(ctx, text, frames, f"chain{n}", "list/" + tag)
    if n >= 2 and all(t == "give" for t in tasks) and r.random() < 0.5:
        verb = r.choice(["give me", "hand me", "bring me", "pass me"])
        parts = [mention(ctx, f.args["o"]) for f in frames]
        text = f"{verb} " + (", ".join(parts[:-1]) + " and " + parts[-1])
        text, tag = style(ctx, text)
        return _row(ctx, text, frames, f"chain{n}", "list/" + tag)
    # pronoun back-reference: pour into c, then stir it; place o, then give it
    pron: list[dict[str, str]] = [{} for _ in frames]
    for i in range(1, n):
        prev, cur = frames[i - 1], frames[i]
        if r.random() < 0.35:
            if prev.task in ("pour", "pour_put") and cur.task == "stir":
                frames[i] = Frame("stir", {"t": cur.args["t"], "c": prev.args["c"]})
                pron[i] = {"c": "it"}
            elif prev.task == "pick_place" and cur.task in ("give", "pick_up"):
                frames[i] = Frame(cur.task, {"o": prev.args["o"]})
                pron[i] = {"o": "it"}
    if n == 2:
        name, _, pat, rev = ctx.family(allowed(ctx, CONNECTIVES, CONNECTIVES_B, CONNECTIVES_S))
        if rev and any(pron):  # a back-reference must follow its antecedent in the words
            name, _, pat, rev = next(c for c in CONNECTIVES if c[0] == "then")
        if not rev and ctx.pseudo_conn and r.random() < ctx.pseudo_conn:
            name, pat = "madeup", made_up_connective(ctx, 2)
        forms = {k: f for k, f in re.findall(r"\{([AB]):(\w+)\}", pat)}
        ta, fa = clause(ctx, frames[0], forms.get("A", "imp"), pron=pron[0])
        tb, fb = clause(ctx, frames[1], forms.get("B", "imp"), pron=pron[1])
        if ctx.mid_polite:
            last = said_last(pat, "AB")
            ta = mid_polite(ctx, ta, forms.get("A", "imp"), last == "A")
            tb = mid_polite(ctx, tb, forms.get("B", "imp"), last == "B")
        text = re.sub(r"\{([AB])(:\w+)?\}", lambda m: ta if m.group(1) == "A" else tb, pat)
        fam = f"{fa}|{fb}|{name}"
    else:
        name, _, pat, _ = ctx.family(allowed(ctx, CONNECT3, CONNECT3_B, CONNECT3_S))
        order = [pat.index("{" + k) for k in "ABC"]
        forward = name != "butfirst3" and order == sorted(order)
        if not forward and any(pron):
            name, _, pat, _ = CONNECT3[0]
            forward = True
        if forward and ctx.pseudo_conn and r.random() < ctx.pseudo_conn:
            name, pat = "madeup3", made_up_connective(ctx, 3)
        forms = {k: f for k, f in re.findall(r"\{([ABC]):(\w+)\}", pat)}
        parts = [clause(ctx, f, forms.get(k, "imp"), pron=p) for k, f, p in zip("ABC", frames, pron)]
        if ctx.mid_polite:
            last = said_last(pat, "ABC")
            parts = [(mid_polite(ctx, t, forms.get(k, "imp"), k == last), fam_) for k, (t, fam_) in zip("ABC", parts)]
        text = re.sub(r"\{([ABC])(:\w+)?\}", lambda m: parts["ABC".index(m.group(1))][0], pat)
        fam = "|".join(p[1] for p in parts) + "|" + name
    text, tag = style(ctx, text)
    return _row(ctx, text, frames, f"chain{n}", fam + "/" + tag)


def missing(ctx: Ctx) -> dict:
    r = ctx.rng
    task = r.choice(["pick_place", "pick_place", "pour", "give", "pick_up", "stir", "pick_place"])
    f = rand_frame(ctx, task)
    slot = {"pick_place": r.choice(["o", "d", "o"]), "pour": r.choice(["o", "c"]), "give": "o",
            "pick_up": "o", "stir": "c"}[task]
    if task == "pour" and slot == "o":
        f = Frame("pour", {"o": r.choice(["mug", "glass", "can"]), "c": f.args["c"]})
    args = dict(f.args)
    args[slot] = "?"
    text, fam = clause(ctx, f, missing={slot})
    fr = Frame(task, args)
    if task == "stir":
        fr = Frame("stir", {"t": f.args["t"], "c": "?"})
    frames = [fr]
    if task != "pick_up" and r.random() < 0.3:  # the other templates of a chain stay
        other = rand_frame(ctx, r.choice(["clean", "give", "pick_place"]))
        t2, f2 = clause(ctx, other)
        text, frames = (text + r.choice([", then ", " and then ", " and "]) + t2, [fr, other])
        fam += "|" + f2
    text, tag = style(ctx, text)
    return _row(ctx, text, frames, "missing", fam + "/" + tag)


def unsupported(ctx: Ctx) -> dict:
    r = ctx.rng
    u = r.random()
    if u < 0.4:
        text = ctx.pick(broad(ctx, OOD, OOD_B), TEST_OOD, SEL_OOD)
        text, tag = style(ctx, text)
        fam = "ood/" + tag
    elif u < 0.7:  # supported in part: still the empty plan
        f = rand_frame(ctx, r.choice(list(FAMILIES)))
        ta, fa = clause(ctx, f)
        ood = ctx.pick(broad(ctx, OOD, OOD_B), TEST_OOD, SEL_OOD)
        text = r.choice([f"{ta} and {ood}", f"{ood}, then {ta}", f"{ta}, then {ood}",
                         f"{ood} and {ta}", f"first {ood}, then {ta}"])
        text, tag = style(ctx, text)
        fam = "partial/" + fa
    elif u < 0.88:
        text, fam = ctx.pick(broad(ctx, FOREIGN, FOREIGN_B), TEST_FOREIGN, SEL_FOREIGN), "foreign"
    else:
        text, fam = ctx.pick(broad(ctx, NOISE, NOISE_B), TEST_NOISE, SEL_NOISE), "noise"
    return _row(ctx, text, [], "unsupported", fam, unsupported=True)


def _row(ctx: Ctx, text: str, frames: list[Frame], category: str, family: str,
         unsupported: bool = False) -> dict:
    text = surface_form(ctx.rng, text, ctx.broad)
    return {"category": category, "family": family, "instruction": text,
            "plan": chain_steps(frames), "unsupported": unsupported}


MIX = [("pick_up", 0.07), ("pick_place", 0.15), ("pour", 0.09), ("pour_put", 0.05), ("stir", 0.07),
       ("clean", 0.07), ("give", 0.12), ("chain2", 0.15), ("chain3", 0.07), ("missing", 0.07),
       ("unsupported", 0.09)]


# extra rows: more chains (where unseen connectives hurt most) and partial requests
MIX_B = [("pick_up", 0.06), ("pick_place", 0.12), ("pour", 0.08), ("pour_put", 0.05), ("stir", 0.06),
         ("clean", 0.06), ("give", 0.10), ("chain2", 0.21), ("chain3", 0.11), ("missing", 0.06),
         ("unsupported", 0.09)]


def sample(ctx: Ctx) -> dict:
    u, acc = ctx.rng.random(), 0.0
    for cat, w in (MIX_B if ctx.broad else MIX):
        acc += w
        if u < acc:
            break
    if cat == "chain2":
        return chain(ctx, 2)
    if cat == "chain3":
        return chain(ctx, 3)
    if cat == "missing":
        return missing(ctx)
    if cat == "unsupported":
        return unsupported(ctx)
    return single(ctx, cat)


def generate(seed: int = 0) -> dict[str, list[dict]]:
    """The three splits, deterministic for a seed; no sentence occurs twice anywhere."""
    seen: set[str] = set()
    dev_ctx, test_ctx = Ctx(random.Random(seed), False), Ctx(random.Random(seed + 1), True)
    pool: list[dict] = []
    while len(pool) < N_TRAIN + N_VAL:
        row = sample(dev_ctx)
        key = re.sub(r"[^a-z ]", "", row["instruction"].lower())
        if key not in seen:
            seen.add(key)
            pool.append(row)
    test: list[dict] = []
    while len(test) < N_TEST:
        test_ctx.held = False
        row = sample(test_ctx)
        key = re.sub(r"[^a-z ]", "", row["instruction"].lower())
        if key not in seen and test_ctx.held:
            seen.add(key)
            test.append(row)
    random.Random(seed + 2).shuffle(pool)
    splits = {"train": pool[:N_TRAIN], "val": pool[N_TRAIN:], "test": test}
    for name, rows in splits.items():
        for i, row in enumerate(rows):
            row["id"] = f"{name}{i:04d}"
            row["split"] = name
    return splits


def _key(row: dict) -> str:
    """A sentence's identity for "no row repeats": its letters and spaces, lower-cased."""
    return re.sub(r"[^a-z ]", "", row["instruction"].lower())


def _draw_new(n: int, draw, seen: set[str], prefix: str, split: str, keep=lambda row: True,
              digits: int = 4) -> list[dict]:
    """``n`` rows from ``draw()`` that ``keep`` accepts and whose sentence is not in ``seen``
    (which grows with them), numbered ``prefix0000...`` in ``split``."""
    out: list[dict] = []
    while len(out) < n:
        row = draw()
        key = _key(row)
        if keep(row) and key not in seen:
            seen.add(key)
            row["id"], row["split"] = f"{prefix}{len(out):0{digits}d}", split
            out.append(row)
    return out


def _split_sentences(seed: int) -> set[str]:
    return {_key(r) for rows in generate(seed).values() for r in rows}


def generate_extra(n: int, seed: int = 0, broad: bool = True, **made_up: float) -> list[dict]:
    """``n`` further training rows from the development material and the broader training
    material (``FAMILIES_B`` ...; never the test split's held-out items), none equal to a
    row of the three splits. ``broad=False``: the development material alone. ``made_up``:
    the shares of made-up material (fields of :class:`Ctx`): ``pseudo``, of clauses whose verbs are
    made-up words (:func:`pseudo_verb`); ``pseudo_conn``, of forward chains whose connectives
    are (:func:`made_up_connective`); ``mid_polite``, of chain clauses with politeness of
    their own (:func:`mid_polite`); ``pseudo_wrap``, of requests wrapped in made-up chatter
    (:func:`made_up_wrapper`)."""
    ctx = Ctx(random.Random(seed + 1000), False, broad=broad, **made_up)
    return _draw_new(n, lambda: sample(ctx), _split_sentences(seed), "extra", "extra", digits=5)


# names of the broader training-only verb frames and connectives (the generalisation split)
BROAD_NAMES = ({n for fams in FAMILIES_B.values() for n, *_ in fams} | {n for n, *_ in PUT_AFTER_B}
               | {c[0] for c in CONNECTIVES_B} | {c[0] for c in CONNECT3_B} | {"polite_ger"})


SELECTION_NAMES = frozenset(n for fams in FAMILIES_S.values() for n, *_ in fams)


def uses_broad(row: dict) -> bool:
    """Whether a generated row was built with a broader training-only verb frame or connective."""
    return any(p in BROAD_NAMES for p in re.split(r"[|/+]", row["family"]))


def _verb_only(row: dict, names) -> bool:
    """Whether a row is a single template phrased with one of the families ``names``, with no connective."""
    head = row["family"].split("/")[0]
    return "|" not in head and "+" not in head and head in names


def unseen_verb_only(row: dict) -> bool:
    """Whether a generalisation row's one unseen item is a verb frame: a single template
    phrased with a broader training-only family, with no connective."""
    return _verb_only(row, BROAD_NAMES)


def selection_verb_only(row: dict) -> bool:
    """Whether a selection row's one unseen item is a verb frame (a single template phrased
    with a selection family, no connective)."""
    return _verb_only(row, SELECTION_NAMES)


# One development family per template whose verbs no other development family uses as its
# main verb (clean has none): the verb hold-out split leaves them out of training.
VERB_HOLDOUT = {"pick_up": "lift", "pick_place": "drop", "pour": "tip", "stir": "mix", "give": "fetch"}


def _without(rows: list[dict], names) -> list[dict]:
    """``rows`` less those whose family (verb frames, connective) names any of ``names``."""
    names = set(names)
    return [r for r in rows if not set(re.split(r"[|/+]", r["family"])) & names]


def without_verb_holdout(rows: list[dict]) -> list[dict]:
    """``rows`` (e.g. the train split) less those phrased with a :data:`VERB_HOLDOUT` family."""
    return _without(rows, VERB_HOLDOUT.values())


def generate_verb_holdout(n_train: int, n_eval: int, seed: int = 0, **made_up: float) -> tuple[list[dict], list[dict]]:
    """A split that measures reading an unseen verb, never touching the test split:
    ``n_train`` rows of the development material without the :data:`VERB_HOLDOUT` families
    (train beside :func:`without_verb_holdout` of the train split), and ``n_eval``
    single-template rows phrased with them ("raise the mug", "toss the can in the box",
    "mix the tea in the cup", "fetch the plate for the nurse")."""
    held_names = frozenset(VERB_HOLDOUT.values())
    seen = _split_sentences(seed)
    ctx = Ctx(random.Random(seed + 3000), False, exclude=held_names, **made_up)
    train = _draw_new(n_train, lambda: sample(ctx), seen, "vtrain", "extra", digits=5)
    ev = Ctx(random.Random(seed + 4000), False, only=held_names)
    tasks = list(VERB_HOLDOUT)
    held = _draw_new(n_eval, lambda: single(ev, ev.rng.choice(tasks)), seen, "verb", "verb_holdout",
                     keep=lambda row: row["family"].split("/")[0] in held_names)
    return train, held


# Development connectives that join clauses in their spoken order with words no other
# development connective uses ("followed by", "and after that", "and finally"; "and after
# that" stays in training as a link of pour-then-put): the connective hold-out split
# leaves them out of training.
CONNECTIVE_HOLDOUT = ("followedby", "afterthat", "afterthat3", "first3")


def without_connective_holdout(rows: list[dict]) -> list[dict]:
    """``rows`` less those joined by a :data:`CONNECTIVE_HOLDOUT` connective."""
    return _without(rows, CONNECTIVE_HOLDOUT)


def generate_connective_holdout(n_train: int, n_eval: int, seed: int = 0, **made_up: float) -> tuple[list[dict], list[dict]]:
    """A split that measures reading an unseen connective, never touching the test split:
    ``n_train`` rows of the development material without the :data:`CONNECTIVE_HOLDOUT`
    connectives (train beside :func:`without_connective_holdout` of the train split), and
    ``n_eval`` chains of two and three joined by them ("A, followed by B", "first A, then B,
    and finally C")."""
    held = frozenset(CONNECTIVE_HOLDOUT)
    seen = _split_sentences(seed)
    ctx = Ctx(random.Random(seed + 5000), False, exclude=held, **made_up)
    train = _draw_new(n_train, lambda: sample(ctx), seen, "ctrain", "extra", digits=5)
    ev = Ctx(random.Random(seed + 6000), False, only=held)
    rows = _draw_new(n_eval, lambda: chain(ev, ev.rng.choice((2, 2, 3))), seen, "conn", "connective_holdout",
                     keep=lambda row: row["family"].split("/")[0].split("|")[-1] in held)
    return train, rows


def generate_generalisation(n_train: int, n_eval: int, seed: int = 0, **made_up: float) -> tuple[list[dict], list[dict]]:
    """A split for choosing designs by how they generalise, never touching the test split:
    ``n_train`` rows of the development material alone (beside the train split) and ``n_eval``
    rows that each use a broader training-only verb frame or connective, which those never
    contain. None equals a row of the three shipped splits or of each other."""
    train = generate_extra(n_train, seed=seed, broad=False, **made_up)
    seen = _split_sentences(seed) | {_key(r) for r in train}
    ctx = Ctx(random.Random(seed + 2000), False, broad=True)
    held = _draw_new(n_eval, lambda: sample(ctx), seen, "gen", "generalisation", keep=uses_broad)
    return train, held


N_SELECT = 600


def generate_selection(n: int = N_SELECT, seed: int = 0) -> list[dict]:
    """The selection split: ``n`` rows of the development material in which each row uses at
    least one item of the selection material (``FAMILIES_S``, ``CONNECTIVES_S``, ``SEL_*``),
    drawn as the test split draws its held-out items. No training row (train split,
    :func:`generate_extra`, the generalisation splits) ever uses that material, so the
    selection split measures generalisation for choosing among trained models, as the test
    split does for reporting."""
    ctx = Ctx(random.Random(seed + 7000), True, select=True)

    def draw() -> dict:
        ctx.held = False
        return sample(ctx)
    return _draw_new(n, draw, _split_sentences(seed), "select", "select", keep=lambda row: ctx.held)


def write(splits: dict[str, list[dict]], out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    keys = ("id", "split", "category", "family", "instruction", "plan", "unsupported")
    for name, rows in splits.items():
        with open(out / f"{name}.jsonl", "w") as fh:
            for row in rows:
                fh.write(json.dumps({k: row[k] for k in keys}) + "\n")


def main(argv: list[str] | None = None, prog: str = "generate") -> int:
    ap = argparse.ArgumentParser(prog=prog, description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", type=Path, default=DATA_DIR)
    args = ap.parse_args(argv)
    splits = {**generate(args.seed), "select": generate_selection(seed=args.seed)}
    write(splits, args.out)
    print(", ".join(f"{k}: {len(v)}" for k, v in splits.items()), "->", args.out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
