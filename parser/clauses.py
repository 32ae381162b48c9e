"""The clause check: a chain said plainly is read clause by clause when the whole-sentence
reading holds fewer tasks than it has clauses, or as many but unsurely.

The models read a short chain ("wipe the table then put the can on the tray") as one task
more often than a long one: in their generated training material few sentences of ten
words hold two tasks. Where the words split at a forward connective the models were trained
with ("then", "and then", "after that", "after which", "before you", "and"; never a test split's
held-out one; a list of three, "A, B and then C" or "A, B, C", also at its commas; sentences that
each start with a task's verb, "A. B"), at a trained connective that says the chain out of the
order done ("B, but first A", "before you B, A", "B after A-ing"; :func:`reordered`), or before a
lead that says the clause before is done ("..., once that's done, B"; the lead is dropped), into
two or three clauses, none after the first pointing back but by "it" ("that one", "too", "the other": the whole sentence is
needed there; "that" before a noun, as in "put that cup on the tray", only picks an object) or
by naming only another object for the verb before ("hand me the pen, then the apple": an
*elided* clause), and the whole reading holds fewer tasks than that, each clause is parsed
alone. A first clause said as what is done first ("after you've wiped the table, ...") is read
without its lead. If every clause is then one sure task (confidence at least ``SURE``, an
ensemble's members agreeing, no slot left `?` but in the first clause, which has nothing
before it to point to, or where a later clause's "it" is the container stirred or poured into
just before, ``IT_AFTER``, or handed over after a pour that named no vessel to pour from; an
elided clause takes the template before with its own object) and the tasks make a chain of the grammar, that chain is the plan, in the grammar's own form
(:func:`~instruct2act.parser.grammar.canonical`: a pour and a put of the poured vessel are
one pour-then-put). A whole reading with as many tasks as clauses, but unsure, gives way only
for its objects: its tasks and their order stay, unless a later clause's lead fixed the order
("A; when you've finished, B", an afterthought "A. oh, and B"), which then puts the same tasks
in it. A list of objects for one verb ("put the apple and the can in the box") is one task for
each object, where the sentence said for each alone is one sure task naming it
(:func:`coordinated`, :func:`list_frames`). The clauses are split from the words with a
self-correction applied ("hand me the apple, no, the can" is one give), and a hand-over of the tool
the next task cleans or stirs with, fetched for no one ("get the cloth and wipe the table"), is
part of that task (:func:`fetched_tool`). Everything else keeps the whole reading.
"""
from __future__ import annotations

import re
from functools import lru_cache
from difflib import SequenceMatcher

from instruct2act.parser.embedder import PUT_VERB, SIDE
from instruct2act.parser.grammar import DEFAULT_TOOL, MISSING, POUR_INTO, Frame, canonical, chain_ok, chain_steps, frame_ok
from instruct2act.parser.inference import plan_confidence
from instruct2act.parser.mentions import names_a_thing as _names_a_thing

SURE = 0.9   # a clause read alone counts only when its least likely step is at least this likely

# the verbs a request starts with (an afterthought that only describes an object never does)
_VERBS = r"(?:put|place|set|move|give|hand|pass|bring|pour|fill|stir|mix|wipe|clean|pick|take|grab|get|drop|lay|leave|stick|carry|lift|empty|tip)"
TASK_VERB = re.compile(rf"^(?:then\s+)?{_VERBS}\b", re.I)

# "A, then B", "A and then B", "A. then B", "A then B", "A, and after that B", "A, after that B", "A and B",
# "A and uh then B", "A, after which B", "A and, while you're at it, B"; two sentences that each start with
# a task's verb ("A. B") split too, and "A as well as B-ing" (:func:`_split`)
# (a list, "the can on the tray and the apple in the bowl", has no clause a sure task alone)
SPLIT = re.compile(r"(?:\s*[,.;]\s*|\s+)(?:and\s+)?(?:(?:uh+|um+|er+m?)\s+)?(?:only\s+)?"
                   r"(?:then(?:\s+after\s+that)?|after\s+that|after\s+which),?\s+|\s+before\s+you\s+(?=[a-z])"
                   r"|(?:\s*,)?\s+(?:and\s*,?\s*)?while\s+you're\s+at\s+it\s*,?\s+|(?<!\boh)(?<!\boh,),?\s+and\s+"
                   r"|\s*[,.;]\s*(?=(?:once|when|after|with)(?:\s+\S+){0,2}\s+(?:done|finished|through|full|clean|ready)\b)"
                   r"|\s*[,.;]\s*(?=oh,?\s+and\b)", re.I)
_SENTENCE = re.compile(r"(?<=\w)\s*[.;]\s+", re.I)
_AS_WELL_AS = re.compile(r"^(?P<a>.+?),?\s+as\s+well\s+as\s+(?P<b>(?P<ing>[a-z]+ing)\b.*)$", re.I)


def _split(text: str) -> list[str]:
    """:data:`SPLIT`'s clauses of ``text``, each also split into its sentences where every one starts with a
    task's verb ("wipe the table. put the can on the tray"; not "the tray is on the table. put ...")."""
    out = []
    for part in SPLIT.split(text.strip()):
        if (m := _AS_WELL_AS.match(part)) and m["ing"].lower() in _imperatives():
            out += [m["a"], _imperative(m["b"])]   # "A as well as B-ing": B said as a gerund, done after A
            continue
        said = _SENTENCE.split(part)
        tasks = all(TASK_VERB.match(re.sub(r"^please\s+", "", s.strip(), flags=re.I)) for s in said)
        out += said if len(said) > 1 and tasks else [part]
    return out


# a later clause that starts by saying the one before is finished ("once you're done, B", "and when
# that's finished, B", "with that done, B") is B said in order: the lead is dropped before reading
DONE = re.compile(r"^(?:and\s+)?(?:then\s*,?\s*)?(?:once|when|after|with|as\s+soon\s+as)\s+"
                  r"(?:you(?:'ve|\s+have)\s+done\s+(?:that|this|it)"
                  r"|you(?:'re|'ve|\s+are|\s+have)\s+(?:done|finished|through)(?:\s+with\s+(?:that|it|this))?"
                  r"|(?:that|this|it|everything)(?:'s|\s+is|\s+has\s+been)?\s+(?:done|finished|over)"
                  r"|(?:it|that|this|the\s+[a-z]+)(?:'s|\s+is)\s+(?:full|clean|ready)"
                  r"|(?:done|finished))\s*[,;]?\s*(?:then\s+)?", re.I)
# an afterthought, "A. oh, and B (too)", is B after A; said with "first" ("B. oh, and A first") it is not
AFTERTHOUGHT = re.compile(r"^oh,?\s+and\s+(?:also\s+)?(?P<b>.*?)(?:\s+(?:too|as\s+well|also))?$", re.I)


def said_first(clause: str) -> bool:
    """Whether ``clause`` ends in "first", however misspelt ("ifrst", "frist")."""
    last = re.sub(r"[^a-z]", "", (clause.split() or [""])[-1].lower())
    return last == "first" or len(last) in (4, 5, 6) and (sorted(last) == sorted("first")
                                                        or SequenceMatcher(None, last, "first").ratio() >= 0.8)


CONDITION = re.compile(r"\b(before|after|once|until|while)\b", re.I)
# a first clause said as what is done first: "once you've wiped the table, ...", "after stirring the tea, ..."
_DONE_FIRST = r"^(?:after|once|as\s+soon\s+as|when|having)"
FORWARD_LEAD = re.compile(_DONE_FIRST + r"\b", re.I)
# ... read alone without its lead ("wiped the table"): the lead alone asks for a clause after it
_LEAD = re.compile(_DONE_FIRST + r"\s+(?:(?:you|we)(?:'ve|\s+have|'re|\s+are)?\s+)?", re.I)
BACKREF = re.compile(r"\b(it|its|them|they|there|one|ones|same|too|also|"
                     r"other|another|both|either|again|well|first)\b|" + CONDITION.pattern, re.I)
# a demonstrative points back unless a noun follows it ("that one", "put that on the tray", "pass me that";
# not "put that cup on the tray")
DEMONSTRATIVE = re.compile(r"\b(?:that|this|these|those)\b(?:\s+([a-z'-]+))?", re.I)
NOT_A_NOUN = frozenset("""one ones thing stuff a an the and or then now too as so if when of to for with
    from in into on onto over up down away back off out here there across through by at again
    please is was i you""".split())


def points_back(clause: str) -> bool:
    """Whether ``clause`` refers to something said before it (so it cannot be read alone)."""
    if BACKREF.search(clause):
        return True
    return any(not m.group(1) or m.group(1).lower() in NOT_A_NOUN for m in DEMONSTRATIVE.finditer(clause))


IT = re.compile(r"\bit\b", re.I)
# what "it" in the next clause is, by the templates before and after: the container stirred
# ("stir the mug, then hand it to me"), the one poured into when it is stirred next ("pour water
# into the glass, stir it, then give it to me"), the vessel poured when it is put next (the
# pour-then-put template); elsewhere the generated material reads a later "it" as `?` (the robot
# asks: "pour the bottle into the glass, then give it to me" may mean either), so the whole
# reading stays
IT_AFTER = {("stir", task): "c" for task in ("pick_place", "give", "pour", "stir")}
IT_AFTER |= {("pour", "stir"): "c", ("pour", "pick_place"): "o"}
# the table wiped is what "it" is when a put comes next ("wipe the table, then put the can on it"),
# the tool wiped with when it is put or handed over and was named ("wipe the table with the cloth,
# then put it in the box"; unnamed, the robot asks);
# poured into after a put, it is whichever of the two holds a drink ("put the glass on the tray and
# pour water into it"; "put the glass in the bowl, then pour ..." may be either)
# ... and the one poured into when it is handed over next, if the pour named no vessel to pour from
# ("fill the glass with water, then hand it to me"); named, "it" may be either and the robot asks
SAID_SOURCE = re.compile(r"\b(?:from|out\s+of|bottle|flask|use|using)\b", re.I)


def it_only(clause: str) -> bool:
    """Whether ``clause`` points back by "it" and by nothing else."""
    return bool(IT.search(clause)) and not points_back(IT.sub(" ", clause))


# a later clause that only names another object for the clause before's verb: "hand me the pen,
# then the apple (too)", "..., same with the glass", "... and don't forget the spoon"; "the other one" is
# the same kind again; or another place for it ("pour water into the glass, then into the mug")
ELIDED = re.compile(r"^(?:(?:and|then|also|now|next|plus)\s+)*"
                    r"(?:(?:do\s+)?(?:the\s+)?same\s+(?:with|for)\s+|do\s+|(?:don't|do\s+not)\s+forget\s+(?:about\s+)?"
                    r"|(?P<prep>(?:into|in|inside|onto|on\s+top\s+of|on)\s+))?"
                    r"(?P<np>(?:the|a|an|my|your|his|her|their|our|this|that|these|those|some|another)"
                    r"(?:\s+[a-z'-]+){0,3}?)(?:\s+(?:too|as\s+well|also|please))*$", re.I)
NOT_IN_NP = frozenset("""in into on onto to from with by near next beside behind under over off out
    up down and or then is are goes go it them""".split())
OTHER = re.compile(r"\b(?:other|another)\b", re.I)


def elided(clause: str) -> str | None:
    """The object said by a clause that has no verb of its own ("then the apple too": "the apple"), else None."""
    m = ELIDED.match(clause.strip(" ,.;!?"))
    if m is None:
        return None
    np = m.group("np")
    words = np.lower().split()
    if len(words) < 2 and not OTHER.search(np) or set(words) & NOT_IN_NP:
        return None   # a bare "the", or words that are more than an object ("the can in the box")
    return np


# which slot an elided clause fills, by the template it repeats (the generated material's ellipsis), and
# which one an elided place fills
ELLIPSIS_SLOT = {"pick_place": "o", "give": "o", "pick_up": "o", "stir": "c", "pour": "c"}
PLACE_SLOT = {"pick_place": "d", "pour": "c", "stir": "c"}


def elided_place(clause: str) -> bool:
    """Whether an elided clause (:func:`elided`) names a place, not an object ("then into the mug")."""
    m = ELIDED.match(clause.strip(" ,.;!?"))
    return m is not None and m.group("prep") is not None


# a clause saying what is not wanted ("don't give me the mug", "I don't need the apple"); not "don't forget to"
NEGATED = re.compile(r"^(?:(?:no|oh|please|i|we|just)\s*,?\s+)*(?:don't|do\s+not|dont|never)\b(?!\s+forget\b)", re.I)


class Clauses(list):
    """The clauses of one way to read an instruction; ``ordered`` when a later one's lead said the
    one before is done ("..., when you've finished, B"): then their order is the words' order;
    ``listed`` when a clause's list of objects was read as one clause for each."""
    ordered = False
    listed = False
    elliptic = False   # a later clause names only an object for the verb before ("..., then the glass")
    comma = False   # split at a comma alone: a later clause on an object already said only describes it


def _clauses(parts: list[str]) -> Clauses | None:
    parts = [p.strip(" ,.;!?") for p in parts]
    # a first clause said as what is done first ("once you've wiped the table, ...") fixes the order too,
    # unless its "it" points forward ("after putting the spoon in it, hand me the mug": the whole reading)
    done_first = bool(FORWARD_LEAD.match(parts[0])) and not re.search(r"\b(?:it|them|there)\b", parts[0], re.I)
    # "A first, then B": the first clause said with "first" fixes the order as said
    ordered = done_first or len(parts) > 1 and said_first(parts[0]) and not said_first(parts[-1]) \
        or any(DONE.match(p) or AFTERTHOUGHT.match(p) and not said_first(p) for p in parts[1:])
    parts = Clauses(parts[:1] + [AFTERTHOUGHT.sub(r"\g<b>", DONE.sub("", p, count=1)) for p in parts[1:]])
    if len(parts) >= 2 and said_first(parts[-1]) and not any(said_first(p) for p in parts[:-1]) \
            and not re.search(r"\b(?:it|them|there|one|ones)\b", parts[-1], re.I):
        # "A, and B first", "A. oh, and B first": B is done first (where B points back to A, "fill it
        # first", the whole reading stays)
        parts = Clauses([parts[-1].rsplit(None, 1)[0].rstrip(" ,")] + parts[:-1])
        ordered = True
    parts.ordered = ordered
    parts.elliptic = any(elided(p) is not None for p in parts[1:])
    if not 2 <= len(parts) <= 3 or any(len(p.split()) < 2 for p in parts):
        return None
    first = CONDITION.findall(parts[0])
    if first and not (FORWARD_LEAD.match(parts[0]) and len(first) == 1):
        return None   # a first clause said as a condition, other than one done first ("once you've wiped the table")
    if any(NEGATED.match(p) for p in parts):
        return None   # "don't give me the mug, give me the glass": no task (embedder.informal drops it)
    if any(points_back(p) and not it_only(p) and elided(p) is None for p in parts[1:]):
        return None   # a clause pointing back, other than by "it" or by naming only an object
    return parts


def readings(clauses: list[str]) -> list[str]:
    """The words the model reads for each clause: a later elided one is read for its object alone."""
    first = _LEAD.sub("", clauses[0], count=1) if FORWARD_LEAD.match(clauses[0]) else clauses[0]
    return [first] + [c if (np := elided(c)) is None else f"pick up {np}" for c in clauses[1:]]


def split(text: str) -> list[str] | None:
    """The clauses of a chain said in order, or None when the words do not split cleanly."""
    return _clauses(_split(text))


# "pick up the bottle and pour it into the glass" is one template (the grammar's "pick up o and
# put / hand it ..."): a pick-up and the clause after it on "it" are read together
PICK = re.compile(r"^(?:please\s+)?(?:pick\s+up|pick\s+(?:the|a|an|my|your|that|this)\b.*\bup$|grab|take|lift|get)\b", re.I)


def _one_template(parts: list[str]) -> list[str]:
    out: list[str] = []
    for p in parts:
        if out and PICK.match(out[-1].strip()) and " and " not in out[-1] and ", " not in out[-1] and it_only(p):
            out[-1] = f"{out[-1].strip()} and {p.strip()}"
        else:
            out.append(p)
    return out


def splits(text: str) -> list[list[str]]:
    """The ways to read ``text`` as clauses, most clauses first: a list of three, "A, B and then C",
    split at its commas too; then :func:`split`'s."""
    out = [r] if (r := reordered(text)) is not None else []
    base = _one_template(_with_lead(_split(text)))
    listed = _clauses([q for p in base for q in p.split(", ")])
    if listed and len(listed) == 3 and len(base) == 2:
        out.append(listed)
    head = base[0].split(", ", 1)
    if FORWARD_LEAD.match(base[0]) and len(head) == 2 and (lead := _clauses(head + base[1:])):
        out.append(lead)   # "once you've wiped the table, put the can in the box (and ...)": at the lead's comma
    if (plain := _clauses(base)) is not None:
        out.append(plain)
    if len(base) == 1 and len(pair := base[0].split(", ")) == 2 and all(map(_names_a_thing, pair)) \
            and (pair := _clauses(pair)) is not None:
        pair.comma = True
        out.append(pair)   # "can on tray, apple in bowl": two clauses said with a comma alone
    elif len(base) == 1 and len(three := base[0].split(", ")) == 3 and (three := _clauses(three)) is not None:
        three.comma = True
        out.append(three)   # "wipe the table, give me the can, put the apple in the box": a list of three clauses
    kept = _split_outside_lists(text.strip())
    if kept != base and any(coordinated(c) for c in kept) and (listing := _clauses(kept)) is not None:
        out.insert(0, listing)   # "put the pen and the spoon in the glass, then wipe the table": the list one clause
    return out


# a chain said out of the order done, with a trained connective: "B, but first A" ("B and then C, but first
# A", "C, but first A and B"), "before you B, (make sure you) A (and C)", "B after A-ing (and C-ing)", "B after
# you('ve) A(-ed)"; a clause that points ("it", "there") keeps the whole reading (a word may point forward)
_BUT_FIRST = re.compile(r"^(?P<late>.+?)\s*,?\s+but\s+first\s*,?\s+(?P<early>.+)$", re.I)
_BEFORE_YOU = re.compile(r"^before\s+you\s+(?P<late>[^,]+?)\s*,\s*(?:make\s+sure\s+(?:you\s+)?)?(?P<early>.+)$", re.I)
_AFTER = re.compile(r"^(?P<late>[^,]+?)(?<!\band)\s+after\s+"
                    r"(?:you(?:'ve|\s+have)?\s+(?P<early>.+)|(?=[a-z]+ing\b)(?P<ing>.+))$", re.I)
_POINTS = re.compile(r"\b(?:it|them|there|one|ones|that|this)\b", re.I)


@lru_cache(maxsize=1)
def _imperatives() -> dict[str, str]:
    """A task verb's gerund and perfect ("wiping", "given") -> the verb, from the training lexicon's forms."""
    from instruct2act.parser.mentions import _raw

    lex = _raw()
    return {f: v.rstrip("_") for table in ("IRREGULAR", "IRREGULAR_B") for v, forms in lex[table].items()
            if TASK_VERB.match(v.rstrip("_")) for f in forms}


def _imperative(clause: str) -> str:
    """``clause`` ("wiping the table", "given me the marker") with its first word as the verb said alone."""
    head, _, rest = clause.strip().partition(" ")
    return f"{_imperatives().get(head.lower(), head)} {rest}".strip()


def reordered(text: str) -> Clauses | None:
    """The clauses of ``text`` in the order done, where a trained connective says them out of it, else None."""
    m = next((m for rx in (_BUT_FIRST, _BEFORE_YOU, _AFTER) if (m := rx.match(text.strip(" .!?")))), None)
    if m is None:
        return None
    parts = [_imperative(p) for p in _split(m["early"] or m["ing"])] + _split(m["late"])
    parts = [p.strip(" ,.;!?") for p in parts]
    if not all(TASK_VERB.match(p) for p in parts) or any(_POINTS.search(p) for p in parts):
        return None
    if (got := _clauses(parts)) is not None:
        got.ordered = True
    return got


def _with_lead(parts: list[str]) -> list[str]:
    """``parts`` with a first one that only leads into the request, naming nothing ("go ahead and ...",
    "can you go ahead and ...", "try and ..."), said with the clause it leads into: no task of its own."""
    lead = parts[0]
    if len(parts) > 1 and len(lead.split()) <= 5 and not re.search(r"[,.;:!?]", lead) \
            and not _names_a_thing(lead) \
            and not re.search(r"\b(?:it|them|that|this)\b", lead, re.I):
        return [f"{parts[0].strip()} and {parts[1].strip()}"] + parts[2:]
    return parts


def _split_outside_lists(text: str) -> list[str]:
    """:data:`SPLIT`'s clauses of ``text``, not split inside a list of objects ("the pen and the spoon")."""
    lists = [m.span("list") for m in COORDINATED.finditer(text)]
    parts, start = [], 0
    for m in SPLIT.finditer(text):
        if any(a < m.start() and m.end() < b for a, b in lists):
            continue
        parts.append(text[start:m.start()])
        start = m.end()
    return _one_template(parts + [text[start:]])


def unrepeated(frames: list[Frame]) -> list[Frame]:
    """``frames`` without one that only repeats the one before: the same task on the same objects, or a
    put of the vessel that a pour-then-put already put there. An unsure whole reading that says a task
    twice where the clauses say it once ("put the big bowl on the tray, pour milk into it, then stir it"
    read as two stirs) holds one task fewer than it seems."""
    out: list[Frame] = []
    for f in frames:
        if out and (f == out[-1] or out[-1].task == "pour_put" and f.task == "pick_place"
                    and (f.args.get("o"), f.args.get("d")) == (out[-1].args.get("o"), out[-1].args.get("d"))):
            continue
        out.append(f)
    return out


def wanted(text: str, whole) -> list[list[str]]:
    """The readings as clauses to try for ``text``, whose whole reading decoded to ``whole``."""
    n = len(unrepeated(whole.frames) if plan_confidence(whole) < SURE else whole.frames)
    asks = any(v == MISSING for f in whole.frames for v in f.args.values())
    return [p for p in splits(text) if n < len(p) or n == len(p) and (p.ordered or p.elliptic or asks
                                                                      or plan_confidence(whole) < SURE)
            or any(coordinated(c) for c in p)]   # a clause's list may be more tasks than its clauses


def _fills(frames: list[Frame], whole: list[Frame]) -> bool:
    """Whether ``frames`` are the tasks of ``whole`` with some of its `?` filled and nothing else changed."""
    return len(frames) == len(whole) and frames != whole and all(
        f.task == g.task and f.args.keys() == g.args.keys()
        and all(v == MISSING or f.args[k] == v for k, v in g.args.items()) for f, g in zip(frames, whole))


# put in or on "it" after a put: the one of the two moved and its place that the preposition fits ("put the
# bowl on the tray, then put the apple in it": the bowl); where both fit, the robot asks
_INTO_IT = re.compile(r"\b(?:in|into|inside)\s+it\b", re.I)
_ONTO_IT = re.compile(r"\b(?:on|onto|on\s+top\s+of)\s+it\b", re.I)
_HOLDS = {"in": frozenset({"box", "bowl", "mug", "glass"}), "on": frozenset({"tray", "plate"})}


def _it_is(prev: Frame, prev_text: str | None, task: str, slot: str, text: str | None = None) -> str | None:
    """What "it" in the ``slot`` of a ``task`` (said as ``text``) after ``prev`` (the task before, said
    as ``prev_text``) is."""
    if (prev.task, task, slot) == ("clean", "pick_place", "d"):
        return "table"
    if (prev.task, task, slot) == ("pick_place", "pick_place", "d") and text:
        prep = "in" if _INTO_IT.search(text) else "on" if _ONTO_IT.search(text) else None
        fits = {v for v in (prev.args.get("o"), prev.args.get("d")) if prep and v in _HOLDS[prep]}
        return fits.pop() if len(fits) == 1 else None
    if prev.task == "clean" and task in ("pick_place", "give") and slot == "o":   # the tool, where it was named
        from instruct2act.parser.mentions import unnamed
        tool = prev.args.get("t", "sponge")
        said = re.sub(r"\bwipe(?=\s+(?:the|down|up|off|over|it|that|this|a|my|your)\b)|\ba\s+(?:[a-z]+\s+)?wipe\b", "",
                      prev_text or "", flags=re.I)
        # "wipe" the verb, or the deed ("the bench needs a wipe", "give it a quick wipe"), names no wipe
        return tool if said and not unnamed(said, [Frame("pick_up", {"o": tool})]) else None
    if (prev.task, task) == ("pick_place", "pour"):   # poured into: the one of the two that holds a drink
        into = {v for v in (prev.args.get("o"), prev.args.get("d")) if v in POUR_INTO}
        return into.pop() if len(into) == 1 else None
    if (prev.task, task) == ("pour", "give"):
        unnamed = prev_text is not None and prev.args.get("o") == "bottle" and not SAID_SOURCE.search(prev_text)
        return prev.args["c"] if unnamed else None
    return prev.args[k] if (k := IT_AFTER.get((prev.task, task))) else None


def _sure(d, prev: Frame | None, text: str | None, prev_text: str | None = None) -> Frame | None:
    """The one sure task of a clause read alone, its "it" resolved from ``prev``, the frame before
    (said as ``prev_text``)."""
    np = elided(text) if prev is not None and text else None
    if np is not None and OTHER.search(np):
        return prev if prev.task in ELLIPSIS_SLOT else None   # "the other one": the same kind again
    if len(d.frames) != 1 or not d.agree or plan_confidence(d) < SURE:
        return None
    f = d.frames[0]
    if np is not None:   # read as "pick up <np>": its object fills the slot the template before said
        slot = (PLACE_SLOT if elided_place(text) else ELLIPSIS_SLOT).get(prev.task)
        o = f.args.get("o", MISSING)
        if f.task != "pick_up" or slot is None or o in (MISSING, prev.args.get(slot)):
            return None   # the same object named again is a description ("the cup, the blue mug"), not a task
        g = Frame(prev.task, {**prev.args, slot: o})
        return g if frame_ok(g) else None
    if prev is None:
        return f   # a first clause has nothing before it to point to: its `?` is the request's own
    said_it = bool(text) and it_only(text)
    if MISSING not in f.args.values():
        return None if said_it else f   # "it" read alone as a named object is a guess
    slots = [k for k, v in f.args.items() if v == MISSING]
    if len(slots) != 1 or not said_it or (it := _it_is(prev, prev_text, f.task, slots[0], text)) is None:
        return None
    g = Frame(f.task, {**f.args, slots[0]: it})
    return g if frame_ok(g) and MISSING not in g.args.values() else None


def _objects(f: Frame) -> set[str]:
    return {v for v in f.args.values() if v not in (MISSING, "table", "person")}


def combine(whole, parts: list, texts: list[str] | None = None) -> tuple[list[Frame], list[str], float] | None:
    """The chain of the clauses read alone (decoded ``parts``, said as ``texts``), or None to keep ``whole``.
    Clauses said in an order their leads fix (``Clauses.ordered``) also put a whole reading's tasks in it."""
    frames: list[Frame | None] = []
    for i, d in enumerate(parts):
        frames.append(_sure(d, frames[-1] if frames else None, texts[i] if texts else None,
                            texts[i - 1] if texts and i else None))
        if frames[-1] is None:
            return None
    if getattr(texts, "comma", False) and _objects(frames[1]) & _objects(frames[0]) \
            and not (texts and TASK_VERB.match(texts[1])):
        return None   # "pour ... into the mixing bowl, I mean the soup bowl": no second task; a second
        # clause that starts with a verb is one ("fill the mug with coffee, put the mug on the tray")
    if texts and MISSING in frames[0].args.values() and FORWARD_LEAD.match(texts[0]) \
            and re.search(r"\b(?:it|them|there)\b", texts[0], re.I):
        # "after putting the green spoon in it, hand me the mug": the first clause's "it" points forward,
        # which it cannot see read alone; the whole reading's task the same but for that slot says what
        same = [g for g in whole.frames if g.task == frames[0].task
                and all(v == MISSING or g.args.get(k) == v for k, v in frames[0].args.items())]
        if len(same) != 1:
            return None
        frames[0] = same[0]
    said_apart = len(frames)
    frames, _ = canonical(frames)   # "pour the bottle ..., then put the bottle on the tray": one template
    # a task an unsure whole reading repeats counts once where the clauses say it once ("wipe the counter
    # and wipe the desk" is two wipes; a sure whole reading keeps its tasks)
    once = plan_confidence(whole) < SURE and unrepeated(frames) == frames
    said = [f.task for f in (unrepeated(whole.frames) if once else whole.frames)]
    tasks = [f.task for f in frames]
    # a pour with or without the put of the poured vessel after it: the clauses say which where the whole
    # reading drops a put they say ("fill the mug, then please put the bottle back on the tray": a task fewer,
    # not the same tasks) or, unsure, adds one none of them says
    unit = [t.replace("pour_put", "pour") for t in tasks]
    put_back = tasks != said and unit == [t.replace("pour_put", "pour") for t in said] \
        and (said_apart > len(said) or plan_confidence(whole) < SURE)
    if len(frames) < len(said) or not chain_ok(tuple(tasks)):
        return None
    if len(frames) == len(said) and any(getattr(texts, k, False) for k in ("ordered", "listed", "elliptic")) \
            and frames != list(whole.frames) \
            and (sorted(tasks) == sorted(said) or plan_confidence(whole) < SURE or texts.elliptic):
        pass   # "A; when you've finished, B" read as B first, or as other objects, or unsurely as other tasks:
        # the lead splits A from B (or a clause's list of objects is one task each, or an elided clause
        # repeats the verb before, however sure the whole reading: "stir the bowl, then the mug please"),
        # the clauses read alone sure
    elif len(frames) == len(said) and not put_back and not _fills(frames, list(whole.frames)) \
            and (tasks != said or frames == list(whole.frames) or plan_confidence(whole) >= SURE):
        return None   # as many tasks: only an unsure whole reading's objects give way, never its tasks or order,
        # and a `?` of the whole reading that a clause's "it" says ("wipe the table with it, and after that
        # put it in the box": the sponge)
    return frames, chain_steps(frames), min(plan_confidence(d) for d in parts)


# a list of objects for one verb: "put the apple and the can in the box", "hand me the cup, the spoon
# and the pen": one task for each, the verb and the rest of the words shared
_DET = r"(?:the|a|an|my|your|his|her|their|our|this|that|some)"
_NP_STOP = NOT_IN_NP | set("""the a an my your his her their our this that some please for too also as me us him
    them at""".split())   # not "of": "the cup of tea" is one object
_WORD = r"(?!(?:%s)\b)[a-z'-]+" % "|".join(sorted(_NP_STOP))
# an object may be said with the side it is on ("the spoon on the right and the marker"): not a list of sides
_ON_SIDE = rf"\s+(?:on|at|in|near|by)\s+the\s+(?:far\s+)?{SIDE}\b"
_NP = rf"{_DET}(?:\s+{_WORD}){{1,3}}(?:{_ON_SIDE})?"
COORDINATED = re.compile(rf"\b(?:both\s+)?(?P<list>{_NP}(?:\s*,\s*{_NP})?,?\s+(?:and|plus|as\s+well\s+as)\s+{_NP})"
                         rf"(?=\s+(?:{'|'.join(sorted(_NP_STOP))})\b|\s*[,.;!?]|\s*$)", re.I)
_AND = re.compile(r"\s*,\s*(?:and\s+|plus\s+)?|,?\s+(?:and|plus|as\s+well\s+as)\s+", re.I)


def coordinated(text: str) -> tuple[list[str], list[str]] | None:
    """For a list of objects ("put the apple and the can in the box"): the instruction said for each
    one alone ("put the apple in the box", ...) and the objects ("the apple", ...); else None."""
    m = COORDINATED.search(text)
    if m is None:
        return None
    nps = _AND.split(m.group("list"))
    if not 2 <= len(nps) <= 3:
        return None
    if PUT_VERB.search(text[:m.start()]) and any(re.search(_ON_SIDE, np) for np in nps):
        return None   # "put the can on the left and the apple on the tray": for a put, a side may be where it goes
    return [text[:m.start()] + np + text[m.end():] for np in nps], nps


def list_frames(each: list, objects: list) -> list[Frame] | None:
    """The tasks of a list of objects: ``each`` (the instruction read for each object) must be one sure
    task apiece, the same task differing only in the object slot, that slot holding what ``objects``
    ("pick up <object>", read alone) name, each a different one."""
    frames = []
    for d, o in zip(each, objects):
        if any(len(x.frames) != 1 or not x.agree or plan_confidence(x) < SURE for x in (d, o)):
            return None
        frames.append(d.frames[0])
    task, slot = frames[0].task, ELLIPSIS_SLOT.get(frames[0].task)
    named = [o.frames[0].args.get("o", MISSING) for o in objects]
    if slot is None or MISSING in named or len(set(named)) != len(named):
        return None
    rest = [{k: v for k, v in f.args.items() if k != slot} for f in frames]
    if any(f.task != task or f.args.get(slot) != n or r != rest[0] for f, n, r in zip(frames, named, rest)):
        return None
    return frames if chain_ok(tuple(f.task for f in frames)) else None


def _mixed(d, nps: list[str]) -> bool:
    """Whether the reading ``d`` holds one task for each of a list's objects but not the same task for
    all ("put both the apple and the can in the box" read as a give and a put)."""
    return len(d.frames) == len(nps) and len({f.task for f in d.frames}) > 1


def _with_lists(p: Clauses, said: list[str], read: dict, inner: dict) -> tuple[Clauses, list]:
    """The clauses ``p`` (read as ``said``) and their readings, a clause that lists objects for its verb
    replaced by the clause said for each object where :func:`list_frames` holds."""
    texts, parts = Clauses(), []
    for c, r in zip(p, said):
        if c in inner and r == c:
            each, nps = inner[c]
            if list_frames([read[e] for e in each], [read[f"pick up {np}"] for np in nps]):
                texts.extend(each)
                parts.extend(read[e] for e in each)
                texts.listed = True
                continue
        texts.append(c)
        parts.append(read[r])
    texts.ordered, texts.comma, texts.elliptic = p.ordered, p.comma, p.elliptic
    return texts, parts


# "get the cloth and wipe the table": fetching the tool a clean or a stir then uses is part of that task,
# not a hand-over, unless the words name someone to have it or a hand-over ("get me the cloth", "for the
# nurse", "pass the cloth over")
_FETCH = re.compile(r"\b(?:get|fetch|grab|take|pick|collect)\b", re.I)
_SOMEONE = re.compile(r"\b(?:i|we|me|us|him|her|them|for|to|patient|nurse|doctor|someone|somebody|over"
                      r"|pass|hand|bring|lend|supply|provide|present|offer|deliver"
                      r"|give(?!\s+(?:the|it|that|this|my|your|our)\s+(?:[a-z-]+\s+){0,2}?a\s+))\b", re.I)


def fetched_tool(text: str, d):
    """``d`` without a hand-over or pick-up of the tool that the next task cleans or stirs with,
    where ``text`` fetches ("get", "grab", ...) and names no one to have it nor a hand-over."""
    from instruct2act.parser.decode import Decoded

    fs = d.frames
    drop = [j for j in range(len(fs) - 1) if fs[j].task in ("give", "pick_up")
            and DEFAULT_TOOL.get(fs[j + 1].task) == fs[j].args.get("o") == fs[j + 1].args.get("t")]
    if not drop or not _FETCH.search(text) or _SOMEONE.search(text):
        return d
    frames = [f for j, f in enumerate(fs) if j not in drop]
    plan = chain_steps(frames)
    return Decoded(frames, plan, [d.confidence] * len(plan), d.confidence, d.agree)


def check(model, embedder, texts: list[str], decoded: list) -> list:
    """``decoded`` (the whole readings of ``texts``) with the clause check applied."""
    return [fetched_tool(t, d) for t, d in zip(texts, _check(model, embedder, texts, decoded))]


def _check(model, embedder, texts: list[str], decoded: list) -> list:
    from instruct2act.parser.decode import Decoded
    from instruct2act.parser.model import collate, top_layers

    from instruct2act.parser.embedder import corrected, uncontext, unpaused, untopic, unwrapped

    # read inside what wraps the request ("okay, ...", "... please") and after what only says how things are
    # ("i spilled some juice, could you ..."); "hand me the apple, no, the can" is one clause
    texts = [untopic(corrected(unpaused(uncontext(unwrapped(t)[1])))) for t in texts]
    asks = [(i, ways) for i, (t, d) in enumerate(zip(texts, decoded)) if (ways := wanted(t, d))]
    lists = [(i, got) for i, (t, d) in enumerate(zip(texts, decoded))
             if (got := coordinated(t)) and (len(d.frames) < len(got[1]) or _mixed(d, got[1]))]
    if not asks and not lists:
        return decoded
    # a clause that lists objects for its verb ("put the pen and the spoon in the glass, then ..."): read
    # for each object too
    inner = {c: got for _, ways in asks for p in ways for c in p if (got := coordinated(c))}
    flat = sorted({c for _, ways in asks for p in ways for c in readings(p)}
                  | {c for each, nps in [*(g for _, g in lists), *inner.values()] for c in each + [f"pick up {np}" for np in nps]})
    E, toks = embedder.encode(flat, top=top_layers(model))
    read = dict(zip(flat, model.plans(collate(E, toks))))
    out = list(decoded)
    for i, ways in asks:
        for p in ways:   # the first way whose clauses make a chain
            texts, parts = _with_lists(p, readings(p), read, inner)
            if got := combine(decoded[i], parts, texts):
                frames, plan, conf = got
                out[i] = Decoded(frames, plan, [conf] * len(plan), conf, True)
                break
    for i, (each, nps) in lists:
        objects = [read[f"pick up {np}"] for np in nps]
        frames = list_frames([read[c] for c in each], objects)
        if frames and (len(frames) > len(out[i].frames) or _mixed(out[i], nps) and frames != list(out[i].frames)):
            # each object its task, whatever the clauses gave
            conf = min(plan_confidence(d) for d in [read[c] for c in each] + objects)
            plan = chain_steps(frames)
            out[i] = Decoded(frames, plan, [conf] * len(plan), conf, True)
    return out
