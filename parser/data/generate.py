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
The material (word lists, phrasing families, connectives) is ``lexicon.yaml`` beside this file.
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
LEXICON = DATA_DIR / "lexicon.yaml"


# ---------------------------------------------------------------- the vocabulary
def _load_lexicon(path: Path = LEXICON) -> dict:
    """The word lists, phrasing families and connectives of ``lexicon.yaml``, in the shapes
    this module draws from: families and connectives as tuples (name, held_out, ...), verb
    forms as (gerund, perfect), every list in its file order (the random streams depend on it)."""
    import yaml

    with open(path, encoding="utf-8") as fh:
        lex = yaml.load(fh, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))

    def families(items: list[dict]) -> list[tuple]:
        return [(f["name"], f["held_out"], f["patterns"]) for f in items]

    def connectives(items: list[dict]) -> list[tuple]:
        return [(c["name"], c["held_out"], c["pattern"], c["reversed"] if "reversed" in c else tuple(c["order"]))
                for c in items]

    for key, value in lex.items():
        if key.startswith("FAMILIES"):
            lex[key] = {task: families(fams) for task, fams in value.items()}
        elif key.startswith("PUT_AFTER"):
            lex[key] = families(value)
        elif key.startswith("CONNECT"):
            lex[key] = connectives(value)
        elif key.startswith("IRREGULAR"):
            lex[key] = {verb: tuple(forms) for verb, forms in value.items()}
    return lex


_LEX = _load_lexicon()
# object mentions
NOUNS: dict[str, list[str]] = _LEX["NOUNS"]
ADJ, TEST_ADJ, PLACES, TEST_PLACES = _LEX["ADJ"], _LEX["TEST_ADJ"], _LEX["PLACES"], _LEX["TEST_PLACES"]
RELPOS, TEST_RELPOS, POSS = _LEX["RELPOS"], _LEX["TEST_RELPOS"], _LEX["POSS"]
PERSON, TEST_PERSON = _LEX["PERSON"], _LEX["TEST_PERSON"]
SURFACES, LIQUIDS, CONTENTS = _LEX["SURFACES"], _LEX["LIQUIDS"], _LEX["CONTENTS"]
ON: dict[str, list[str]] = _LEX["ON"]
VESSELS, TABLE_NAMES = _LEX["VESSELS"], _LEX["TABLE_NAMES"]
MISSING_NP, MISSING_IN_D, MISSING_D = _LEX["MISSING_NP"], _LEX["MISSING_IN_D"], _LEX["MISSING_D"]
# verb forms, the syllables of made-up verbs
IRREGULAR: dict[str, tuple[str, str]] = _LEX["IRREGULAR"]
_ONSET, _NUCLEUS, _CODA = _LEX["PSEUDO_ONSET"], _LEX["PSEUDO_NUCLEUS"], _LEX["PSEUDO_CODA"]
# phrasing families: (name, held_out, [patterns]); the pour-then-put clause and its links
FAMILIES: dict[str, list[tuple[str, bool, list[str]]]] = _LEX["FAMILIES"]
PUT_AFTER, PUT_LINK = _LEX["PUT_AFTER"], _LEX["PUT_LINK"]
# connectives: (name, held_out, pattern, reversed) for two clauses, (..., order) for three
CONNECTIVES, CONNECT3 = _LEX["CONNECTIVES"], _LEX["CONNECT3"]
LIST_VERBS, MISSING_LINKS = _LEX["LIST_VERBS"], _LEX["MISSING_LINKS"]
# politeness, rambling, out of domain, noise
POLITE_PRE, POLITE_GER, POLITE_POST = _LEX["POLITE_PRE"], _LEX["POLITE_GER"], _LEX["POLITE_POST"]
TEST_PRE, TEST_POST = _LEX["TEST_PRE"], _LEX["TEST_POST"]
RAMBLE, TEST_RAMBLE, TAIL = _LEX["RAMBLE"], _LEX["TEST_RAMBLE"], _LEX["TAIL"]
# first words of a clause, besides verbs, that "could you" may precede (_B, _S: with that material)
CLAUSE_STARTS, CLAUSE_STARTS_B, CLAUSE_STARTS_S = _LEX["CLAUSE_STARTS"], _LEX["CLAUSE_STARTS_B"], _LEX[
    "CLAUSE_STARTS_S"]
OOD, TEST_OOD, PARTIAL = _LEX["OOD"], _LEX["TEST_OOD"], _LEX["PARTIAL"]
FOREIGN, TEST_FOREIGN, NOISE, TEST_NOISE = _LEX["FOREIGN"], _LEX["TEST_FOREIGN"], _LEX["NOISE"], _LEX["TEST_NOISE"]
# the broader training material: generate_extra only (ctx.broad); the shipped splits never read it
IRREGULAR_B: dict[str, tuple[str, str]] = _LEX["IRREGULAR_B"]
FAMILIES_B: dict[str, list[tuple[str, bool, list[str]]]] = _LEX["FAMILIES_B"]
PUT_AFTER_B, PUT_LINK_B = _LEX["PUT_AFTER_B"], _LEX["PUT_LINK_B"]
CONNECTIVES_B, CONNECT3_B = _LEX["CONNECTIVES_B"], _LEX["CONNECT3_B"]
POLITE_PRE_B, POLITE_GER_B, POLITE_POST_B = _LEX["POLITE_PRE_B"], _LEX["POLITE_GER_B"], _LEX["POLITE_POST_B"]
RAMBLE_B, TAIL_B, ADJ_B, PLACES_B = _LEX["RAMBLE_B"], _LEX["TAIL_B"], _LEX["ADJ_B"], _LEX["PLACES_B"]
RELPOS_B, PERSON_B, OOD_B = _LEX["RELPOS_B"], _LEX["PERSON_B"], _LEX["OOD_B"]
FOREIGN_B, NOISE_B = _LEX["FOREIGN_B"], _LEX["NOISE_B"]
# the selection material: generate_selection only; no training row uses it
IRREGULAR_S: dict[str, tuple[str, str]] = _LEX["IRREGULAR_S"]
FAMILIES_S: dict[str, list[tuple[str, bool, list[str]]]] = _LEX["FAMILIES_S"]
PUT_AFTER_S, CONNECTIVES_S, CONNECT3_S = _LEX["PUT_AFTER_S"], _LEX["CONNECTIVES_S"], _LEX["CONNECT3_S"]
SEL_PRE, SEL_POST, SEL_RAMBLE, SEL_ADJ = _LEX["SEL_PRE"], _LEX["SEL_POST"], _LEX["SEL_RAMBLE"], _LEX["SEL_ADJ"]
SEL_PLACES, SEL_RELPOS, SEL_PERSON = _LEX["SEL_PLACES"], _LEX["SEL_RELPOS"], _LEX["SEL_PERSON"]
SEL_OOD, SEL_FOREIGN, SEL_NOISE = _LEX["SEL_OOD"], _LEX["SEL_FOREIGN"], _LEX["SEL_NOISE"]
# speech-to-text noise: fillers, mis-heard words
FILLERS, STT = _LEX["FILLERS"], _LEX["STT"]
# made-up connectives ({X}, {Y}: made-up words between clauses) and chatter ({X} around a request {T})
MADE_UP_LINKS2, MADE_UP_LINKS3, MADE_UP_WRAPS = _LEX["MADE_UP_LINKS2"], _LEX["MADE_UP_LINKS3"], _LEX["MADE_UP_WRAPS"]
# near-twins of held-out test items: drawn by the splits, never trained on
TWIN_PATTERNS = frozenset(_LEX["NEAR_TWINS"]["patterns"])
TWIN_LINKS = frozenset(_LEX["NEAR_TWINS"]["links"])
TWIN_CONNECTIVES = frozenset(_LEX["NEAR_TWINS"]["connectives"])
# the structure material (generated rows with ctx.struct only)
LEAD_O, LEAD_C, LEAD_D, LEAD_JOIN = _LEX["LEAD_O"], _LEX["LEAD_C"], _LEX["LEAD_D"], _LEX["LEAD_JOIN"]
SPILL, SPILL_CLAUSE, APPOS, ELLIPSIS = _LEX["SPILL"], _LEX["SPILL_CLAUSE"], _LEX["APPOS"], _LEX["ELLIPSIS"]
CONNECT3_X, MISSING_LAST_LINKS, POUR_CONTENTS = _LEX["CONNECT3_X"], _LEX["MISSING_LAST_LINKS"], _LEX["POUR_CONTENTS"]


# ---------------------------------------------------------------- object mentions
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
    struct: float = 0.0  # share of rows built with the structure material (extra rows only)
    chains: float = 0.0  # share of further rows that are plain chains of two or three tasks (extra rows only)
    then_put: float = 0.0  # share of further rows: a task, then a put of an object of its own (extra rows only)
    then_put_np: float = 0.0  # the same, never after a pour (extra rows only)
    short: float = 0.0  # share of further rows: chains said tersely, "the" and a noun (extra rows only)
    plain: bool = False  # set while a terse row is drawn: bare mentions, no politeness, no noise
    contrast: float = 0.0  # share of further rows drawn as minimal pairs (extra rows only)
    pending: list = field(default_factory=list)  # the further rows of a minimal pair, drawn next
    twin: bool = False  # set when a near-twin of a held-out item was used in the current row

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
        return "the " + r.choice(TABLE_NAMES)
    if ctx.plain and not bare:
        return "the " + r.choice(NOUNS[obj][:3])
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


# ---------------------------------------------------------------- material and noise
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
    if ctx.struct and f.task == "pour" and "o" in pron and r.random() < 0.3:
        pat = r.choice(POUR_CONTENTS)  # "pour what's in it into the bowl"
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
            return r.choice(MISSING_NP)
        if slot in pron:
            return pron[slot]
        return mention(ctx, obj)

    vals = {
        "o": np("o", a.get("o", "?")) if "o" in a else "",
        "c": np("c", a.get("c", "?")) if "c" in a else "",
        "t": np("t", a.get("t", "spoon")) if "t" in a else "",
        "p": person(ctx), "s": surface(ctx), "liq": r.choice(LIQUIDS), "cont": r.choice(CONTENTS),
    }
    ctx.twin |= pat in TWIN_PATTERNS
    if "d" in a and f.task == "pick_place":
        if "d" in pron:
            vals["in_d"] = r.choice(ON[a["d"]]) + " " + pron["d"]
            vals["d"] = pron["d"]
        elif "d" in missing:
            vals["in_d"] = r.choice(MISSING_IN_D)
            vals["d"] = r.choice(MISSING_D)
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
        link = r.choice(broad(ctx, PUT_LINK, PUT_LINK_B))
        ctx.twin |= link in TWIN_LINKS
        text = text + link + put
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
    verbs = set(IRREGULAR) | (set(IRREGULAR_B) | set(CLAUSE_STARTS_B) if ctx.broad else set()) \
        | (set(IRREGULAR_S) | set(CLAUSE_STARTS_S) if ctx.select else set())
    return text.split(" ")[0] in verbs | ctx.made_up | set(CLAUSE_STARTS)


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
    if ctx.plain:
        return text, "plain"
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


def pattern_forms(pat: str) -> dict[str, str]:
    """The verb form each clause slot of a chain pattern asks for: "after {A:ger}, {B}" -> {"A": "ger"}."""
    return dict(re.findall(r"\{([ABC]):(\w+)\}", pat))


def fill(pat: str, texts: dict[str, str]) -> str:
    """A chain pattern with its clause slots ({A}, {B:ger}, ...) replaced by their texts."""
    return re.sub(r"\{([ABC])(:\w+)?\}", lambda m: texts[m.group(1)], pat)


def chain(ctx: Ctx, n: int, tasks: tuple[str, ...] | None = None) -> dict:
    r = ctx.rng
    while tasks is None:
        tasks = tuple(r.choice(list(FAMILIES) + ["pour_put", "pick_place", "give"]) for _ in range(n))
        if not (chain_ok(tasks) and (n < 3 or len(set(tasks)) > 1)):
            tasks = None
    frames = [rand_frame(ctx, t) for t in tasks]
    for i in range(1, n):  # "pour from o ..., then put o on d" is the pour-then-put template
        while (frames[i - 1].task in ("pour", "pour_put") and frames[i].task == "pick_place"
               and frames[i].args["o"] == frames[i - 1].args["o"]):
            frames[i] = rand_frame(ctx, "pick_place")
    # list style: "put the can on the tray and the apple in the bowl"
    if n >= 2 and all(t == "pick_place" for t in tasks) and r.random() < 0.5:
        verb = r.choice(LIST_VERBS["pick_place"])
        parts = [f"{mention(ctx, f.args['o'])} {in_d(ctx, f.args['d'])}" for f in frames]
        text = f"{verb} " + (", ".join(parts[:-1]) + " and " + parts[-1])
        text, tag = style(ctx, text)
        return _row(ctx, text, frames, f"chain{n}", "list/" + tag)
    if n >= 2 and all(t == "give" for t in tasks) and r.random() < 0.5:
        verb = r.choice(LIST_VERBS["give"])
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
        forms = pattern_forms(pat)
        ta, fa = clause(ctx, frames[0], forms.get("A", "imp"), pron=pron[0])
        tb, fb = clause(ctx, frames[1], forms.get("B", "imp"), pron=pron[1])
        if ctx.mid_polite:
            last = said_last(pat, "AB")
            ta = mid_polite(ctx, ta, forms.get("A", "imp"), last == "A")
            tb = mid_polite(ctx, tb, forms.get("B", "imp"), last == "B")
        text = fill(pat, {"A": ta, "B": tb})
        fam = f"{fa}|{fb}|{name}"
        ctx.twin |= name in TWIN_CONNECTIVES
    else:
        name, _, pat, _ = ctx.family(allowed(ctx, CONNECT3, CONNECT3_B, CONNECT3_S))
        order = [pat.index("{" + k) for k in "ABC"]
        forward = name != "butfirst3" and order == sorted(order)
        if not forward and any(pron):
            name, _, pat, _ = CONNECT3[0]
            forward = True
        if forward and ctx.pseudo_conn and r.random() < ctx.pseudo_conn:
            name, pat = "madeup3", made_up_connective(ctx, 3)
        forms = pattern_forms(pat)
        parts = [clause(ctx, f, forms.get(k, "imp"), pron=p) for k, f, p in zip("ABC", frames, pron)]
        if ctx.mid_polite:
            last = said_last(pat, "ABC")
            parts = [(mid_polite(ctx, t, forms.get(k, "imp"), k == last), fam_) for k, (t, fam_) in zip("ABC", parts)]
        text = fill(pat, {k: t for k, (t, _) in zip("ABC", parts)})
        fam = "|".join(p[1] for p in parts) + "|" + name
    text, tag = style(ctx, text)
    return _row(ctx, text, frames, f"chain{n}", fam + "/" + tag)


# the pick-and-place phrasings that say the verb "put", "place" or "set" (a pour's own put uses them too)
PUT_FAMILIES = frozenset({"put", "pickput", "set", "front_b"})


def _then_put(ctx: Ctx, pour: bool = True) -> dict:
    """A task, then a pick-and-place said with put / place / set ("wipe the table and then put
    the can on the tray", "pour the milk into the bowl and put the apple on the plate"): the
    put is a task of its own, not the first one's (a pour's own put moves what it poured).
    ``pour=False``: never after a pour, whose own put says the same words."""
    r = ctx.rng
    first = r.choice(["clean", "stir", "give", "pour", "pour", "pick_place"] if pour
                     else ["clean", "stir", "give", "pick_place"])
    only, ctx.only = ctx.only, PUT_FAMILIES
    try:
        return chain(ctx, 2, (first, "pick_place"))
    finally:
        ctx.only = only


def _short_chain(ctx: Ctx) -> dict:
    """A chain of two (80 %) or three tasks said tersely ("wipe the table then put the can on
    the tray"): each object "the" and one of its three commonest nouns, no politeness, no
    noise, at most 12 words (17 for three). Few sentences of ten words hold two tasks in the mix,
    so a short one was read as one."""
    n = 2 if ctx.rng.random() < 0.8 else 3
    ctx.plain = True
    try:
        for _ in range(50):  # the short phrasings and connectives: at most 12 words a pair, 17 three
            row = chain(ctx, n)
            if len(row["instruction"].split()) <= (12 if n == 2 else 17):
                break
        return row
    finally:
        ctx.plain = False


WIPE_OOD = [x for x in OOD + OOD_B if x.split(" ")[0] in ("wipe", "clean", "wash")]


def _contrast(ctx: Ctx) -> dict:
    """A minimal pair, drawn as rows one after the other: the same words but for what the
    second clause acts on. After a pour, "put it (or the bottle) on the tray" is the pour's
    own put, one task, and "put the can on the tray" a task of its own; after a wipe, "put
    the can on the tray" is a task, "wipe the tray" none the robot has (the empty plan), and
    where the wiped thing is an object, a third row acts on it ("hand me the tray"). Both
    readings were confused: the put of another object read as the pour's, the put after a
    wipe dropped."""
    r = ctx.rng
    link = r.choice(broad(ctx, PUT_LINK, PUT_LINK_B))
    ctx.twin |= link in TWIN_LINKS
    _, _, ppats = ctx.family(broad(ctx, PUT_AFTER, PUT_AFTER_B))
    put = r.choice(ppats)
    if r.random() < 0.6:
        f = rand_frame(ctx, "pour_put")
        while not frame_ok(Frame("pour", {"o": f.args["o"], "c": f.args["c"]})):
            f = rand_frame(ctx, "pour_put")
        o, c, d = f.args["o"], f.args["c"], f.args["d"]
        ta, fa = clause(ctx, Frame("pour", {"o": o, "c": c}))
        named = any(re.search(rf"\b{re.escape(n)}\b", ta) for n in NOUNS[o])
        same = r.choice(["it", "it", "the " + r.choice(NOUNS[o][:3])]) if named else \
            "the " + r.choice(NOUNS[o][:3])
        other = r.choice([x for x in NOUNS if x not in (o, c, d)])
        where = in_d(ctx, d)
        one = conj(put.format(o2=same, in_d=where), "imp")
        two = conj(put.format(o2=mention(ctx, other), in_d=where), "imp")
        rows = [(one, [f], "pour_put", f"contrast/{fa}+put"),
                (two, [Frame("pour", {"o": o, "c": c}), Frame("pick_place", {"o": other, "d": d})],
                 "chain2", f"contrast/{fa}|put")]
    else:
        ta, fa = clause(ctx, Frame("clean", {"t": "sponge"}))
        ood = r.choice(WIPE_OOD)
        wipe = Frame("clean", {"t": "sponge"})
        other = rand_frame(ctx, "pick_place")
        d = ood.split(" ")[-1]
        if d in ON and d != "table":  # where it can, the put goes where the wipe would have
            same = Frame("pick_place", {"o": other.args["o"] if other.args["o"] != d else "can", "d": d})
            other = same if frame_ok(same) else other
        two = conj(put.format(o2=mention(ctx, other.args["o"]), in_d=in_d(ctx, other.args["d"])), "imp")
        rows = [(two, [wipe, other], "chain2", f"contrast/{fa}|put"),
                (ood, [], "unsupported", f"contrast/partial/{fa}")]
        # and a task on the very thing the unsupported wipe names ("..., then hand me the
        # tray"), so the wipe of a dish, not the dish, is what the robot cannot do
        acts = [Frame("give", {"o": d})] if d in NOUNS else []
        acts += [Frame("stir", {"t": "spoon", "c": d})] if d in ("bowl", "mug", "glass") else []
        acts = [f for f in acts if frame_ok(f)]
        if acts:
            f = r.choice(acts)
            tb, fb = clause(ctx, f)
            rows.append((tb, [wipe, f], "chain2", f"contrast/{fa}|{fb}"))
    r.shuffle(rows)
    out, state = [], r.getstate()
    for second, frames, cat, fam in rows:
        r.setstate(state)  # the rows get the same politeness, chatter and noise draws
        text, tag = style(ctx, ta + link + second)
        out.append(_row(ctx, text, frames, cat, f"{fam}/{tag}", unsupported=not frames))
    ctx.pending.extend(out[:0:-1])  # drawn next, in order
    return out[0]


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
        text, frames = (text + r.choice(MISSING_LINKS) + t2, [fr, other])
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
        text = r.choice(PARTIAL).replace("{X}", ood).replace("{T}", ta)
        text, tag = style(ctx, text)
        fam = "partial/" + fa
    elif u < 0.88:
        text, fam = ctx.pick(broad(ctx, FOREIGN, FOREIGN_B), TEST_FOREIGN, SEL_FOREIGN), "foreign"
    else:
        text, fam = ctx.pick(broad(ctx, NOISE, NOISE_B), TEST_NOISE, SEL_NOISE), "noise"
    return _row(ctx, text, [], "unsupported", fam, unsupported=True)


# ---------------------------------------------------------------- the structure material
def _lead(ctx: Ctx, f: Frame) -> tuple[str, dict[str, str]] | None:
    """A sentence before the request naming one of its objects, and the slot the request
    then says as "it" ("the nurse left her cup on the bedside table, take it and put it on
    the tray")."""
    r = ctx.rng
    slots = {"pick_up": ["o"], "give": ["o"], "pick_place": ["o", "o", "d"], "pour": ["c", "c", "o"],
             "stir": ["c"]}.get(f.task)
    if not slots:
        return None
    slot = r.choice(slots)
    obj = f.args[slot]
    if obj == "table" or (f.task == "pour" and slot == "o" and obj == "bottle"):
        return None
    place = r.choice([p for p in broad(ctx, PLACES, PLACES_B) if p.split(" ")[0] in PREPOSITIONS])
    lead = r.choice({"o": LEAD_O, "c": LEAD_C, "d": LEAD_D}[slot])
    lead = lead.format(p=person(ctx), place=place, **{slot: mention(ctx, obj)})
    return lead, {slot: r.choice(["it", "it", "it", "that"])}


def _appositive(ctx: Ctx, obj: str) -> str:
    """An afterthought describing ``obj`` ("..., the blue one on the left")."""
    r = ctx.rng
    other = r.choice([o for o in NOUNS if o != obj])
    return r.choice(APPOS).format(
        adj=r.choice(broad(ctx, ADJ, ADJ_B)), noun=r.choice(NOUNS[obj][:3]),
        place=r.choice(broad(ctx, PLACES, PLACES_B)),
        relpos=r.choice(broad(ctx, RELPOS, RELPOS_B)).format(x=r.choice(NOUNS[other][:2])))


def _last_object(f: Frame) -> str:
    a = f.args
    for slot in ("d", "c", "o"):
        if slot in a and a[slot] not in ("table", "?"):
            return a[slot]
    return a.get("t", "sponge")


PREPOSITIONS = {"on", "in", "by", "near", "at", "next", "over", "under", "beside", "behind", "closest"}
# (task done first, task done second, slot of the first, slot of the second) sharing one object
BACKREFS = [("pour", "stir", "c", "c"), ("pick_place", "give", "d", "o"), ("stir", "give", "c", "o"),
            ("pour", "give", "c", "o"), ("stir", "pick_place", "c", "o")]
# of these, the ones whose "it" is clear when said in order ("stir the mug and hand it to me")
FORWARD_OK = {("stir", "give"), ("stir", "pick_place")}


def _backref(ctx: Ctx) -> dict:
    """Two tasks on one object, the second-said clause pointing back with "it": said in
    reverse ("stir the bowl, but first pour some milk into it", "hand the nurse the tray,
    but first put the glass on it") or, where unambiguous, in order."""
    r = ctx.rng
    first, second, s1, s2 = r.choice(BACKREFS)
    while True:
        fa, fb = rand_frame(ctx, first), rand_frame(ctx, second)
        args = dict(fb.args)
        args[s2] = fa.args[s1]
        fb = Frame(second, args)
        if frame_ok(fb) and fa.args[s1] != "table":
            break
    frames = [fa, fb]
    reverse = (first, second) not in FORWARD_OK or r.random() < 0.5
    conns = [c for c in allowed(ctx, CONNECTIVES, CONNECTIVES_B)
             if bool(c[3]) == reverse and c[0] not in TWIN_CONNECTIVES]
    name, _, pat, _ = ctx.family(conns)
    forms = pattern_forms(pat)
    # the clause said first is rendered first; the one said second says "it"
    said = [("B", fb, {}), ("A", fa, {s1: "it"})] if reverse else [("A", fa, {}), ("B", fb, {s2: "it"})]
    done = {k: clause(ctx, f, forms.get(k, "imp"), pron=pron) for k, f, pron in said}
    (ta, fam_a), (tb, fam_b) = done["A"], done["B"]
    text = fill(pat, {"A": ta, "B": tb})
    text, tag = style(ctx, text)
    return _row(ctx, text, frames, "chain2", f"backref/{fam_a}|{fam_b}|{name}/{tag}")


def _ellipsis(ctx: Ctx) -> dict:
    """A second task that reuses the first one's verb: "put the can in the box, then the
    apple too", "..., then the other one too" (the same kind of object again)."""
    r = ctx.rng
    task = r.choice(["pick_place", "pick_place", "give", "stir", "pour"])
    slot = {"pick_place": "o", "give": "o", "stir": "c", "pour": "c"}[task]
    while True:
        f = rand_frame(ctx, task)
        pat = r.choice(ELLIPSIS)
        same = "{o2}" not in pat
        o2 = f.args[slot] if same else r.choice(
            [o for o in (VESSELS + list(NOUNS)) if o != f.args[slot]])
        args = dict(f.args)
        args[slot] = o2
        g = Frame(task, args)
        if frame_ok(g):
            break
    text, fam = clause(ctx, f)
    text += pat.format(o2=mention(ctx, o2))
    text, tag = style(ctx, text)
    return _row(ctx, text, [f, g], "chain2", f"ellipsis/{fam}/{tag}")


def _chain3(ctx: Ctx) -> dict:
    """Three clauses as a list or with the last-done one said first."""
    r = ctx.rng
    while True:
        tasks = tuple(r.choice(list(FAMILIES) + ["pick_place", "give"]) for _ in range(3))
        if chain_ok(tasks) and len(set(tasks)) > 1:
            break
    frames = [rand_frame(ctx, t) for t in tasks]
    name, _, pat, _ = ctx.family(CONNECT3_X)
    forms = pattern_forms(pat)
    parts = [clause(ctx, f, forms.get(k, "imp")) for k, f in zip("ABC", frames)]
    text = fill(pat, {k: t for k, (t, _) in zip("ABC", parts)})
    text, tag = style(ctx, text)
    return _row(ctx, text, frames, "chain3", "|".join(p[1] for p in parts) + f"|{name}/{tag}")


def _missing_last(ctx: Ctx) -> dict:
    """A task, then one whose object is only "that": "wipe the table then pass me that"."""
    r = ctx.rng
    first = rand_frame(ctx, r.choice(["clean", "pick_place", "give", "stir"]))
    task = r.choice(["give", "pick_place", "pick_up"])
    f = rand_frame(ctx, task)
    args = dict(f.args)
    args["o"] = "?"
    ta, fa = clause(ctx, first)
    tb, fb = clause(ctx, f, missing={"o"})
    text, tag = style(ctx, ta + r.choice(MISSING_LAST_LINKS) + tb)
    return _row(ctx, text, [first, Frame(task, args)], "missing", f"missinglast/{fa}|{fb}/{tag}")


def structure(ctx: Ctx) -> dict:
    """A row of the structure material (see ``lexicon.yaml``): the words do not say one
    task a clause, so the parser must read which words are a task, which only describe an
    object, and what "it" points to."""
    r = ctx.rng
    u = r.random()
    if u < 0.2:
        return _backref(ctx)
    if u < 0.32:
        return _ellipsis(ctx)
    if u < 0.44:
        return _chain3(ctx)
    if u < 0.5:
        return _missing_last(ctx)
    if u < 0.56:  # "someone spilled juice on the bench, grab the cloth and clean it up"
        lead = r.choice(SPILL).format(liq=r.choice(LIQUIDS), s=surface(ctx), p=person(ctx))
        t = mention(ctx, "sponge")
        text = lead + r.choice(LEAD_JOIN) + conj(r.choice(SPILL_CLAUSE).format(t=t), "imp")
        text, tag = style(ctx, text, form_ok=False)
        return _row(ctx, text, [Frame("clean", {"t": "sponge"})], "clean", f"spill/{tag}")
    task = r.choice(["pick_up", "pick_place", "pick_place", "give", "give", "pour", "stir"])
    f = rand_frame(ctx, task)
    if u < 0.8 and (lead := _lead(ctx, f)):  # "she wants the pen, pass it over"
        text, pron = lead
        body, fam = clause(ctx, f, pron=pron)
        join = r.choice(LEAD_JOIN)
        if join.endswith("you ") and not imperative(ctx, body):
            join = ". "
        text, tag = style(ctx, text + join + body, form_ok=False)
        return _row(ctx, text, [f], task, f"lead/{fam}/{tag}")
    body, fam = clause(ctx, f)  # "..., the green one"
    text, tag = style(ctx, body)
    text += _appositive(ctx, _last_object(f))
    return _row(ctx, text, [f], task, f"appos/{fam}/{tag}")


def _row(ctx: Ctx, text: str, frames: list[Frame], category: str, family: str,
         unsupported: bool = False) -> dict:
    text = surface_form(ctx.rng, text, ctx.broad and not ctx.plain)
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
    if ctx.pending:  # the further rows of a minimal pair (their near-twin mark is the pair's)
        return ctx.pending.pop()
    ctx.twin = False
    if ctx.struct and ctx.rng.random() < ctx.struct:
        return structure(ctx)
    # drawn only when asked for, so the rows of a recipe without it stay the same
    if ctx.chains and ctx.rng.random() < ctx.chains:
        return chain(ctx, 2 if ctx.rng.random() < 0.65 else 3)
    if ctx.then_put and ctx.rng.random() < ctx.then_put:
        return _then_put(ctx)
    if ctx.then_put_np and ctx.rng.random() < ctx.then_put_np:
        return _then_put(ctx, pour=False)
    if ctx.short and ctx.rng.random() < ctx.short:
        return _short_chain(ctx)
    if ctx.contrast and ctx.rng.random() < ctx.contrast:
        return _contrast(ctx)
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
            if dev_ctx.twin:
                row["near_twin"] = True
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
    for row in pool[N_TRAIN:]:  # the mark matters to training only
        row.pop("near_twin", None)
    splits = {"train": pool[:N_TRAIN], "val": pool[N_TRAIN:], "test": test}
    for name, rows in splits.items():
        for i, row in enumerate(rows):
            row["id"] = f"{name}{i:04d}"
            row["split"] = name
    return splits


def sentence_key(row: dict) -> str:
    """A sentence's identity for "no row repeats": its letters and spaces, lower-cased."""
    return re.sub(r"[^a-z ]", "", row["instruction"].lower())


def draw_new(n: int, draw, seen: set[str], prefix: str, split: str, keep=lambda row: True,
              digits: int = 4) -> list[dict]:
    """``n`` rows from ``draw()`` that ``keep`` accepts and whose sentence is not in ``seen``
    (which grows with them), numbered ``prefix0000...`` in ``split``."""
    out: list[dict] = []
    while len(out) < n:
        row = draw()
        key = sentence_key(row)
        if keep(row) and key not in seen:
            seen.add(key)
            row["id"], row["split"] = f"{prefix}{len(out):0{digits}d}", split
            out.append(row)
    return out


def split_sentences(seed: int) -> set[str]:
    """The sentence keys of the three splits of ``seed``: what no further generated row may be."""
    return {sentence_key(r) for rows in generate(seed).values() for r in rows}


def generate_extra(n: int, seed: int = 0, broad: bool = True, near_twins: bool = False,
                   struct: float = 0.0, **made_up: float) -> list[dict]:
    """``n`` further training rows from the development material and the broader training
    material (``FAMILIES_B`` ...; never the test split's held-out items), none equal to a
    row of the three splits. ``broad=False``: the development material alone. ``made_up``:
    the shares of made-up material (fields of :class:`Ctx`): ``pseudo``, of clauses whose verbs are
    made-up words (:func:`pseudo_verb`); ``pseudo_conn``, of forward chains whose connectives
    are (:func:`made_up_connective`); ``mid_polite``, of chain clauses with politeness of
    their own (:func:`mid_polite`); ``pseudo_wrap``, of requests wrapped in made-up chatter
    (:func:`made_up_wrapper`). ``struct``: the share of rows built with the structure
    material (:func:`structure`); ``chains``, of further rows that are plain chains of two
    or three tasks (the pairs of templates and phrasings a chain can join are many more
    than the mix draws); ``then_put``, of further rows that are a task and then a put of
    another object (:func:`_then_put`); ``then_put_np``, the same never after a pour; ``short``,
    of further rows that are chains said tersely (:func:`_short_chain`); ``contrast``, of
    further rows drawn as minimal pairs (:func:`_contrast`). No row
    uses a near-twin of a held-out item (``NEAR_TWINS``) unless ``near_twins`` (how models
    before that rule were trained)."""
    ctx = Ctx(random.Random(seed + 1000), False, broad=broad, struct=struct, **made_up)
    keep = (lambda row: True) if near_twins else (lambda row: not ctx.twin)
    return draw_new(n, lambda: sample(ctx), split_sentences(seed), "extra", "extra", keep, digits=5)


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
    return draw_new(n, draw, split_sentences(seed), "select", "select", keep=lambda row: ctx.held)


def write(splits: dict[str, list[dict]], out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    keys = ("id", "split", "category", "family", "instruction", "plan", "unsupported")
    for name, rows in splits.items():
        with open(out / f"{name}.jsonl", "w") as fh:
            for row in rows:
                extra = {"near_twin": True} if row.get("near_twin") else {}
                fh.write(json.dumps({**{k: row[k] for k in keys}, **extra}) + "\n")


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
