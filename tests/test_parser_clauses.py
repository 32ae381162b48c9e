"""The clause check (instruct2act.parser.clauses): when a chain said plainly is read clause by clause."""
import pytest

from instruct2act.parser.clauses import combine, split, splits
from instruct2act.parser.decode import Decoded
from instruct2act.parser.grammar import Frame, chain_steps

WIPE = Frame("clean", {"t": "sponge"})
PUT = Frame("pick_place", {"o": "can", "d": "tray"})


def read(*frames, conf=0.99, agree=True):
    plan = chain_steps(list(frames))
    return Decoded(list(frames), plan, [conf] * len(plan), conf, agree)


@pytest.mark.parametrize("text, parts", [
    ("wipe the table then put the can on the tray", ["wipe the table", "put the can on the tray"]),
    ("Wipe the table, and then put the can on the tray.", ["Wipe the table", "put the can on the tray"]),
    ("wipe the table. then after that put the can on the tray", ["wipe the table", "put the can on the tray"]),
    ("wipe the desk and stir the bowl", ["wipe the desk", "stir the bowl"]),
    ("first wipe the table, then stir the tea, then give me the cup",
     ["first wipe the table", "stir the tea", "give me the cup"]),
    # "that" before a noun only picks an object
    ("pour the milk into the mug and then put that enamel cup on the desk",
     ["pour the milk into the mug", "put that enamel cup on the desk"]),
])
def test_split_at_the_trained_forward_connectives(text, parts):
    assert split(text) == parts


@pytest.mark.parametrize("text", [
    "put the can on the tray",                                # one clause
    "put the can in the box, then the apple too",             # ellipsis
    "put the can in the box and the other one in the bowl",   # "the other one"
    "once you've wiped the table then stir the tea",          # a condition first
    "stir the tea and then give me the mug and then wipe the table and then pick up the can",  # four
    "wipe the table and then, when you can, stir that",       # a back-reference after politeness
    "pour water into the mug then stir it too",               # "it" and another back-reference
    "wipe the table then pass me that",                       # "that" alone
    "wipe the table then put that on the tray",               # "that" before a preposition
    "wipe the table and then hand me this one",               # "this one"
])
def test_no_split_where_the_whole_sentence_is_needed(text):
    assert split(text) is None


def test_sure_clauses_make_the_chain_the_whole_reading_dropped_a_task_of():
    frames, plan, conf = combine(read(WIPE), [read(WIPE), read(PUT)])
    assert frames == [WIPE, PUT] and plan == chain_steps([WIPE, PUT]) and conf == 0.99
    assert combine(read(), [read(WIPE), read(PUT)])[0] == [WIPE, PUT]   # read as unsupported


def test_the_whole_reading_stays_unless_every_clause_is_one_sure_task():
    assert combine(read(WIPE, PUT), [read(WIPE), read(PUT)]) is None          # nothing dropped
    assert combine(read(WIPE), [read(WIPE), read(PUT, conf=0.6)]) is None     # unsure
    assert combine(read(WIPE), [read(WIPE), read(PUT, agree=False)]) is None  # members disagree
    assert combine(read(WIPE), [read(WIPE), read()]) is None                  # unsupported clause
    assert combine(read(WIPE), [read(WIPE), read(PUT, WIPE)]) is None         # two tasks in one clause
    missing = Frame("pick_place", {"o": "?", "d": "tray"})
    assert combine(read(WIPE), [read(WIPE), read(missing)]) is None           # a later slot left "?"
    # the first clause has nothing before it to point to: its "?" is the request's own
    assert combine(read(missing), [read(missing), read(WIPE)])[0] == [missing, WIPE]
    # a pick-up keeps the object in the gripper: only last in a chain
    assert combine(read(), [read(Frame("pick_up", {"o": "apple"})), read(PUT)]) is None


def test_a_put_of_the_poured_vessel_is_the_pour_then_put_template():
    pour = Frame("pour", {"o": "bottle", "c": "glass"})
    same = Frame("pick_place", {"o": "bottle", "d": "tray"})
    assert combine(read(), [read(pour), read(same)])[0] == [Frame("pour_put", {"o": "bottle", "c": "glass", "d": "tray"})]
    # the pour-then-put template as the whole reading: one task, nothing dropped
    assert combine(read(Frame("pour_put", {"o": "bottle", "c": "glass", "d": "tray"})), [read(pour), read(same)]) is None
    # a put of another object after a pour is a task of its own
    assert combine(read(Frame("pour_put", {"o": "bottle", "c": "glass", "d": "tray"})),
                   [read(pour), read(PUT)])[0] == [pour, PUT]
    # a put of it back on the table is the pour's own place: one task, as the whole reading has it
    assert combine(read(pour), [read(pour), read(Frame("pick_place", {"o": "bottle", "d": "table"}))]) is None


def test_the_shipped_parser_reads_a_plain_chain_clause_by_clause():
    from instruct2act.parser.inference import Parser

    p = Parser(threads=1)
    text = "wipe the table and then put the can on the tray"
    assert p.parse(text).plan == chain_steps([WIPE, PUT])
    # back-references and lists are left to the whole reading
    off = Parser(threads=1, clause_check=False)
    for text in ["pour water into the mug then stir it", "give me the cup and the spoon",
                 "put the can on the tray and the apple in the bowl"]:
        assert p.parse(text).plan == off.parse(text).plan, text


def test_a_list_of_three_is_also_read_split_at_its_commas():
    text = "pour the water into the glass, stir it, then give it to me"
    assert splits(text) == [["pour the water into the glass", "stir it", "give it to me"],
                            ["pour the water into the glass, stir it", "give it to me"]]
    assert split("pour water into the mug then stir it") == ["pour water into the mug", "stir it"]   # "it" alone


POUR = Frame("pour", {"o": "bottle", "c": "glass"})


def test_it_is_the_container_stirred_or_poured_into():
    stir_it, give_it = Frame("stir", {"t": "spoon", "c": "?"}), Frame("give", {"o": "?"})
    texts = ["pour the water into the glass", "stir it", "give it to me"]
    frames, _, _ = combine(read(POUR, Frame("give", {"o": "glass"})), [read(POUR), read(stir_it), read(give_it)], texts)
    assert frames == [POUR, Frame("stir", {"t": "spoon", "c": "glass"}), Frame("give", {"o": "glass"})]
    # after a pour, a put of "it" moves the vessel poured: the pour-then-put template, one task
    put_it = Frame("pick_place", {"o": "?", "d": "tray"})
    assert combine(read(POUR), [read(POUR), read(put_it)], ["pour the water into the glass", "put it on the tray"]) is None
    # elsewhere "it" stays `?` (the robot asks), so the whole reading stays
    assert combine(read(PUT), [read(PUT), read(give_it)], ["put the can on the tray", "hand it to me"]) is None
    assert combine(read(POUR), [read(POUR), read(give_it)], ["pour the water into the glass", "give it to me"]) is None
    # "it" read alone as a named object is a guess; a `?` where no "it" was said is not "it"
    assert combine(read(POUR), [read(POUR), read(Frame("stir", {"t": "spoon", "c": "mug"}))],
                   ["pour the water into the glass", "stir it"]) is None
    assert combine(read(POUR), [read(POUR), read(stir_it)], ["pour the water into the glass", "stir the tea"]) is None


def test_the_shipped_parser_reads_a_list_of_three_pointing_back():
    from instruct2act.parser.inference import Parser

    glass = Frame("stir", {"t": "spoon", "c": "glass"})
    plan = Parser(threads=1).parse("pour the water into the glass, stir it, then give it to me").plan
    assert plan == chain_steps([POUR, glass, Frame("give", {"o": "glass"})])
