"""Whether the objects of a plan are ones the instruction names.

The argument heads choose among the twelve canonical objects, so an object the robot does not
know is read as the nearest one it does: "hand me the stapler" was a give of the plate, "put
the banana in the bowl" a put of the apple. After decoding, every object of the plan must be
named by a word of the instruction: one of its synonyms in the lexicon (``data/lexicon.yaml``:
"cup" for the mug, "dish" for the bowl or the plate, "spun" heard for "spoon"), its plural, or a
slip of one (a letter left out, added, changed or two swapped; two for longer words). A pour's
bottle, a stir's spoon and a wipe's sponge are defaults the words need not say; `?`, the person
and the table are not objects. An object no word names makes the plan doubtful (the executive asks
before acting); where the instruction also names a thing the lexicon has no word for ("the
stapler"), the request is for an object outside the robot's world and gets the empty plan. So
does a plan that leaves out where to put or pour while the words say a place the robot has none
of ("put the apple in the fridge"), and one that drops a list member naming nothing the robot
knows ("put the can and the banana in the box").
"""
from __future__ import annotations

import re
from functools import lru_cache
from pathlib import Path

import yaml

from instruct2act.parser.grammar import Frame, chain_steps

LEXICON = Path(__file__).resolve().parent / "data" / "lexicon.yaml"
# a synonym's words that name no object alone ("water bottle", "tea tray", "soup bowl")
MODIFIERS = frozenset("""of water drink plastic green red metal cleaning soup cereal mixing storage cardboard
    serving tea soda coke dinner side flat deep drinking coffee piece""".split())
DEFAULTS = {("pour", "o"): "bottle", ("pour_put", "o"): "bottle", ("stir", "t"): "spoon", ("clean", "t"): "sponge"}
WORD = re.compile(r"[a-z]+(?:['-][a-z]+)*")
DET = re.compile(r"\b(?:the|a|an|my|your|his|her|our|their|this|that|some)\s+([a-z]+(?:-[a-z]+)*)\b")


def _not_known(key: str) -> bool:
    # the test and selection splits' own material is no word the parser may know; nor are the
    # things of requests it must refuse ("open the door"), made-up words, noise and other languages
    return key.startswith(("TEST_", "SEL_", "OOD", "PARTIAL", "FOREIGN", "NOISE", "PSEUDO", "MADE_UP")) \
        or key.endswith("_S") or key == "NEAR_TWINS"


# the lists whose words are things, places and what describes them: a word the lexicon lacks may be
# a slip of one of these ("the chunkky cloth"), not of any word ("remote" is a slip of "remove")
THING_LISTS = ("NOUNS", "ADJ", "ADJ_B", "PLACES", "PLACES_B", "RELPOS", "RELPOS_B", "PERSON", "PERSON_B",
               "SURFACES", "LIQUIDS", "CONTENTS", "TABLE_NAMES", "STT")


@lru_cache(maxsize=1)
def _raw() -> dict:
    """``lexicon.yaml`` as parsed, read once for both views below."""
    return yaml.load(LEXICON.read_text(encoding="utf-8"), Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))


@lru_cache(maxsize=1)
def lexicon() -> tuple[dict[str, frozenset[str]], frozenset[str]]:
    """(the words that name each object, every word the training material's lists hold)."""
    lex = _raw()
    heard = {k.lower(): v.lower() for k, v in lex.get("STT", {}).items()}
    names = {}
    for obj, synonyms in lex["NOUNS"].items():
        ws = {w for s in synonyms for w in WORD.findall(s.lower()) if w not in MODIFIERS or w == obj}
        names[obj] = frozenset(ws | {heard[w] for w in ws if w in heard})
    names["bowl"] |= {"dish"}
    names["plate"] |= {"dish"}
    words: set[str] = set()

    def walk(x) -> None:
        if isinstance(x, dict):
            if x.get("held_out") is True:
                return
            for k, v in x.items():
                if not (isinstance(k, str) and _not_known(k)):
                    words.update(WORD.findall(str(k).lower()))
                    walk(v)
        elif isinstance(x, list):
            for v in x:
                walk(v)
        elif isinstance(x, str):
            words.update(WORD.findall(x.lower()))

    walk(lex)
    return names, frozenset(words)


@lru_cache(maxsize=1)
def thing_words() -> frozenset[str]:
    """The words of the lexicon's lists of things, places and their descriptions."""
    lex = _raw()
    out: set[str] = set()
    for key in THING_LISTS:
        v = lex.get(key, [])
        items = [x for syn in v.values() for x in (syn if isinstance(syn, list) else [syn])] + list(v) \
            if isinstance(v, dict) else v
        out.update(w for x in items for w in WORD.findall(str(x).lower()))
    return frozenset(out)


def slips(a: str, b: str) -> int:
    """Edits from ``a`` to ``b``: letters left out, added or changed, or two side by side swapped."""
    d = [[i + j if i * j == 0 else 0 for j in range(len(b) + 1)] for i in range(len(a) + 1)]
    for i in range(1, len(a) + 1):
        for j in range(1, len(b) + 1):
            d[i][j] = min(d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] != b[j - 1]))
            if i > 1 and j > 1 and a[i - 1] == b[j - 2] and a[i - 2] == b[j - 1]:
                d[i][j] = min(d[i][j], d[i - 2][j - 2] + 1)
    return d[-1][-1]


def _names(word: str, key: str) -> bool:
    # a word the lexicon knows is itself, not a slip of another ("please" is no slip of "plate")
    return word == key or len(word) >= 3 and word not in lexicon()[1] and slips(word, key) <= (1 if len(key) <= 4 else 2)


def unnamed(text: str, frames) -> list[str]:
    """The objects of ``frames`` that no word of ``text`` names, defaults aside."""
    names, _ = lexicon()
    said = WORD.findall(text.lower())
    words = set(said) | {w[:-2] for w in said if w.endswith("es")} | {w[:-1] for w in said if w.endswith("s")}
    out = []
    for f in frames:
        for slot, v in f.args.items():
            if v not in names or DEFAULTS.get((f.task, slot)) == v or v in out:
                continue
            if words & names[v]:
                continue   # said as it is: the common case, no slips to count
            if not any(_names(w, k) for w in words for k in names[v] if abs(len(w) - len(k)) <= 2):
                out.append(v)
    return out


# the words for the table (the work surface is no object, but a place the robot has)
TABLE_WORDS = frozenset("table counter bench desk surface tabletop countertop worktop".split())
# the table said as the thing to carry ("give me the table", "pick up the desk"): the work surface is a
# place, never an object to move (not "give the table a wipe", "get the counter clean")
TABLE_CARRIED = re.compile(r"\b(?:give|hand|pass|bring|fetch|get|pick\s+up|lift|carry|move|put|place|take|grab)"
                           r"\s+(?:(?:me|us|him|her|them)\s+)?(?:the|a|my|your|this|that|our)\s+(?:[a-z]+\s+)?"
                           rf"(?:{'|'.join(sorted(TABLE_WORDS))})\b"
                           r"(?!\s+(?:a|an|some|clean|cleaned|wiped|spotless|tidy|down|up|off)\b)", re.I)


def table_carried(text: str) -> str | None:
    """The word for the table that ``text`` asks to carry, else None ("the table spoon" is a spoon)."""
    for m in TABLE_CARRIED.finditer(text):
        after = WORD.findall(text[m.end():].lower())[:1]
        if not (after and names_an_object(after[0])):
            return m.group(0).split()[-1].lower()
    return None


def objects_of(word: str) -> list[str]:
    """The objects ``word`` names as it is said or as a plural (no slips)."""
    forms = {word, word.rstrip("s")} | ({word[:-2]} if word.endswith("es") else set())
    return [v for v, ws in lexicon()[0].items() if forms & ws]


# "can you ...", "can i ...", "... when you can": the modal, not the tin
_NOT_AFTER_DET = "".join(rf"(?<!\b{d}\s)" for d in ("the", "a", "my", "your", "that", "this", "his", "her", "our"))
_MODAL_CAN = re.compile(rf"{_NOT_AFTER_DET}\bcan\s+(?=(?:you|u|i|we)\b)"
                        r"|(?:(?<=\byou\s)|(?<=\bi\s)|(?<=\bwe\s))can\b(?!\s+(?:of|on|in|into|from|to)\b)", re.I)


def unmodal(text: str) -> str:
    """``text`` without the modal "can" ("can you", "when you can"), which names no tin."""
    return _MODAL_CAN.sub("", text)


def named(text: str) -> list[str]:
    """The objects the words of ``text`` name as said (or as plurals), in the order said; the modal
    "can" names none."""
    out: list[str] = []
    for w in WORD.findall(unmodal(text.lower())):
        out += [v for v in objects_of(w) if v not in out]
    return out


# where an object is, said by another ("the tea by the bottle"): the other only describes it
WHERE_BY = re.compile(r"\b(?:next\s+to|beside|behind|near|by|from|left\s+of|right\s+of|in\s+front\s+of|close\s+to"
                      r"|with|of)\s+(?:the|a|an|my|your|his|her|our|their|that|this)\s+(?:[a-z'-]+\s+){0,2}?[a-z'-]+", re.I)


def swapped(text: str, frames, other: list[str] | None = None) -> str | None:
    """An object ``text`` names that ``frames`` leave out while they act on one no word names: the
    nearest plan the grammar allows took another object for it ("put the apple in the glass", a put
    in a cup being for a spoon, read as the bowl). None where the plan keeps every object named, or
    the one left out only says where another is ("stir the tea by the bottle"). ``other``: the
    plan's unnamed objects (:func:`unnamed`), where already known."""
    if not (unnamed(text, frames) if other is None else other):
        return None
    used = {v for f in frames for v in f.args.values()}
    left = [v for v in named(WHERE_BY.sub(" ", text)) if v not in used]
    return left[0] if left else None


POINTER = re.compile(r"\b(?:it|them)\b", re.I)


def same_unknown(text: str, frames, other: list[str]) -> list | None:
    """``frames`` with their unnamed objects asked for (`?`) where the plan already asks for one the
    words point to and another pointing word is left for them: in "pour water into it and then stir
    it" both say the same unknown vessel, so the stir's is `?` too, not a cup no word names. None
    where that does not hold ("put it on the tray and stir his tea" keeps the tea's mug)."""
    if not any(v == "?" for f in frames for v in f.args.values()) or len(POINTER.findall(text)) < 2:
        return None
    return [Frame(f.task, {k: "?" if v in other and DEFAULTS.get((f.task, k)) != v else v for k, v in f.args.items()})
            for f in frames]


def unknown(text: str) -> list[str]:
    """The words after a determiner that no list of the training material holds (a word of six
    letters or more may be a slip of a thing's word): "the stapler", "the vase", "the remote"."""
    _, known = lexicon()
    things = thing_words()
    out = []
    for w in DET.findall(text.lower()):
        if w in known or len(w) >= 6 and any(abs(len(w) - len(k)) <= 1 and slips(w, k) <= 1 for k in things):
            continue
        out.append(w)
    return out


# a place said after "in" / "on" and a determiner: its words up to the first that cannot be in it
PLACE = re.compile(r"\b(?:in|into|on|onto|inside)\s+(?:the|a|an|my|your|his|her|our|their|this|that)\s+([a-z' -]+)")
PLACE_STOP = frozenset("""please for me now then and or too also thanks thank with from by near next beside behind
    under over at of to in into on onto inside down up away there here it that this which so""".split())
# words that say where on or in a thing, or stand for one (a `?` is due: the robot asks)
NOT_A_PLACE = TABLE_WORDS | frozenset("""thing things stuff one ones other whatever something side left right top
    middle edge corner front back end bottom centre center""".split())
# a destination the instruction leaves out, or says as a place the robot has no word for
OPEN_DEST = re.compile(r"^(?:move|tilt)\([^,]+, \?\)$|^stir\(\?\)$")


# a put on the table that no word says: where the words say a place the robot has none of, the table
# is the nearest the decoder found for it ("could you put the apple in the oven?")
UNSAID_TABLE = re.compile(r"^move\([^,]+, table\)$")


def table_said(text: str) -> bool:
    """Whether a word of ``text`` says the table (or "down"), as said or as a slip ("the edsk")."""
    return any(w == "down" or any(_names(w, k) for k in TABLE_WORDS) for w in WORD.findall(text.lower()))


@lru_cache(maxsize=1)
def object_words() -> frozenset[str]:
    """Every word that names one of the objects."""
    return frozenset().union(*lexicon()[0].values())


def names_a_thing(text: str) -> bool:
    """Whether ``text`` says one of the robot's objects or the table (else it is no task to read alone:
    "..., i'd appreciate it", "bit of a mess in here, ...", "before we finish up, ...")."""
    words = set(re.findall(r"[a-z]+", unmodal(text.lower())))
    return bool(words & (TABLE_WORDS | object_words()))


def names_an_object(word: str) -> bool:
    """Whether ``word`` names one of the objects: as said, as a plural, or as a slip of one."""
    every = object_words()
    return word in every or word.rstrip("s") in every \
        or any(_names(word, k) for k in every if abs(len(word) - len(k)) <= 2)


def outside_place(text: str) -> str | None:
    """The head word of a place the words put something in or on that is none of the robot's
    objects nor a word for the table ("in the fridge", "on the shelf"), else None."""
    _, known = lexicon()
    things = thing_words()
    for m in PLACE.finditer(text.lower()):
        words = []
        for w in m.group(1).split():
            if w in PLACE_STOP:
                break
            words.append(w)
        if not words or len(words) > 3:
            continue
        head = words[-1]
        if head in NOT_A_PLACE or names_an_object(head):
            continue   # an object, perhaps misspelt ("the obwl"), or where on one
        if head in things or head not in known and len(head) >= 4:
            return head
    return None


LANDMARK = re.compile(r"\b(?:near|next\s+to|beside|behind|by|under|opposite|between|from|of|front\s+of|close\s+to)\s*$", re.I)


def unknown_in_list(text: str) -> str | None:
    """The head word of a list's member that names no object and no word the lexicon holds ("put the
    can and the banana in the box": "banana"; the plan would do the rest, half the request), else None."""
    from instruct2act.parser.clauses import COORDINATED, coordinated

    if (got := coordinated(text)) is None or LANDMARK.search(text[:COORDINATED.search(text).start()]):
        return None   # no list, or one said where something is ("near the oven and the spoon")
    _, known = lexicon()
    for np in got[1]:
        head = WORD.findall(np.lower())[-1]
        if head not in known and not names_an_object(head):
            return head
    return None


def review(text: str, d) -> tuple[list[str], bool, str | None]:
    """(plan, doubtful, reason) for the decoded ``d`` of ``text``: the plan is emptied when it acts
    on an object no word names while the words name a thing the robot does not know, or when it
    leaves out where to put or pour while the words say a place that is none of the robot's ("put
    the apple in the fridge"); doubtful when only an object is unnamed."""
    from instruct2act.parser.embedder import unpaused

    text = unpaused(text)   # "give, um, me the table" says what "give me the table" says
    if any(OPEN_DEST.match(s) or UNSAID_TABLE.match(s) and not table_said(text) for s in d.plan) \
            and (place := outside_place(text)):
        return [], False, f"names a place the robot does not have: {place!r}"
    if d.plan and (table := table_carried(text)):
        return [], False, f"asks to move the {table}, which is where things go, not a thing to carry"
    if d.plan and (thing := unknown_in_list(text)):
        return [], False, f"names an object the robot does not know: {thing!r}"
    if not d.plan or not (other := unnamed(text, d.frames)):
        return d.plan, False, None
    if thing := swapped(text, d.frames, other):
        return [], False, f"asks for something the robot cannot do with the {thing}"
    if frames := same_unknown(text, d.frames, other):
        return chain_steps(frames), False, None
    if things := unknown(text):
        return [], False, f"names an object the robot does not know: {things[0]!r}"
    return d.plan, True, None
