"""The clause check (instruct2act.parser.clauses): when a chain said plainly is read clause by clause."""
import pytest

from instruct2act.parser.clauses import combine, coordinated, elided, list_frames, readings, split, splits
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
    "put the can in the box and the other one in the bowl",   # "the other one"
    "before wiping the table, stir the tea and then give me the cup",   # a condition first, said reversed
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
    # after a pour, a put of "it" moves the vessel poured: the pour-then-put template, one task; a whole
    # reading of the pour alone, however sure, drops that put
    put_it = Frame("pick_place", {"o": "?", "d": "tray"})
    frames, _, _ = combine(read(POUR), [read(POUR), read(put_it)], ["pour the water into the glass", "put it on the tray"])
    assert frames == [Frame("pour_put", {**POUR.args, "d": "tray"})]
    assert combine(read(frames[0]), [read(POUR), read(put_it)], ["pour the water into the glass", "put it on the tray"]) is None
    # elsewhere "it" stays `?` (the robot asks), so the whole reading stays
    assert combine(read(PUT), [read(PUT), read(give_it)], ["put the can on the tray", "hand it to me"]) is None
    assert combine(read(POUR), [read(POUR), read(give_it)], ["pour the bottle into the glass", "give it to me"]) is None
    # "it" read alone as a named object is a guess; a `?` where no "it" was said is not "it"
    assert combine(read(POUR), [read(POUR), read(Frame("stir", {"t": "spoon", "c": "mug"}))],
                   ["pour the water into the glass", "stir it"]) is None
    assert combine(read(POUR), [read(POUR), read(stir_it)], ["pour the water into the glass", "stir the tea"]) is None


def test_the_shipped_parser_reads_a_list_of_three_pointing_back():
    from instruct2act.parser.inference import Parser

    glass = Frame("stir", {"t": "spoon", "c": "glass"})
    plan = Parser(threads=1).parse("pour the water into the glass, stir it, then give it to me").plan
    assert plan == chain_steps([POUR, glass, Frame("give", {"o": "glass"})])


@pytest.mark.parametrize("text, parts", [
    ("wipe the table and once you're done, give me the sponge", ["wipe the table", "give me the sponge"]),
    ("wipe the table. when you're done, give me the sponge", ["wipe the table", "give me the sponge"]),
    ("clean the desk, once that's finished, put the pen in the mug", ["clean the desk", "put the pen in the mug"]),
    ("stir the bowl, and with that done, hand me the spoon", ["stir the bowl", "hand me the spoon"]),
])
def test_a_clause_that_says_the_one_before_is_done_is_read_in_order(text, parts):
    assert split(text) == parts


def test_an_elided_clause_repeats_the_verb_before_for_its_object():
    text = "hand me the pen, then the apple, then the can"
    assert split(text) == ["hand me the pen", "the apple", "the can"]
    assert readings(split(text)) == ["hand me the pen", "pick up the apple", "pick up the can"]
    assert elided("then the apple too") == "the apple" and elided("do the same with the glass") == "the glass"
    assert elided("the can in the box") is None and elided("put the can in the box") is None
    pen, apple, can = (Frame("give", {"o": o}) for o in ("marker", "apple", "can"))
    up = [read(Frame("pick_up", {"o": o})) for o in ("apple", "can")]
    frames, _, _ = combine(read(pen, apple), [read(pen), *up], split(text))
    assert frames == [pen, apple, can]
    # a pour repeats into another container; "the other one" is the same kind again
    pour = Frame("pour", {"o": "bottle", "c": "glass"})
    frames, _, _ = combine(read(pour), [read(pour), read(Frame("pick_up", {"o": "mug"}))],
                           ["pour water into the glass", "then the mug too"])
    assert frames == [pour, Frame("pour", {"o": "bottle", "c": "mug"})]
    assert combine(read(PUT), [read(PUT), read()], ["put the can on the tray", "the other one too"])[0] == [PUT, PUT]
    # the same object named again only describes it ("the cup, the blue mug"); a clean has no object to repeat
    mug = Frame("give", {"o": "mug"})
    assert combine(read(mug), [read(mug), read(Frame("pick_up", {"o": "mug"}))], ["hand me the cup", "the blue mug"]) is None
    assert combine(read(WIPE), [read(WIPE), read(Frame("pick_up", {"o": "can"}))], ["wipe the table", "then the can"]) is None
    # an elided place: the verb before again, with another place ("then into the mug"), never an object
    assert elided("then into the mug") == "the mug" and elided("into the mug and the can") is None
    frames, _, _ = combine(read(pour), [read(pour), read(Frame("pick_up", {"o": "mug"}))],
                           ["pour water into the glass", "then into the mug"])
    assert frames == [pour, Frame("pour", {"o": "bottle", "c": "mug"})]
    frames, _, _ = combine(read(PUT), [read(PUT), read(Frame("pick_up", {"o": "box"}))],
                           ["put the can on the tray", "and then in the box"])
    assert frames == [PUT, Frame("pick_place", {"o": "can", "d": "box"})]
    assert combine(read(PUT), [read(PUT), read()], ["put the can on the tray", "on the left"]) is None


def test_an_unsure_whole_reading_gives_way_to_sure_clauses_only_for_its_objects():
    stir, spoon, bowl = Frame("stir", {"t": "spoon", "c": "bowl"}), Frame("give", {"o": "spoon"}), Frame("give", {"o": "bowl"})
    texts = ["stir the bowl", "hand me the spoon"]
    frames, _, _ = combine(read(stir, bowl, conf=0.1), [read(stir), read(spoon)], texts)
    assert frames == [stir, spoon]
    assert combine(read(stir, bowl), [read(stir), read(spoon)], texts) is None               # a sure whole reading stays
    assert combine(read(spoon, stir, conf=0.1), [read(stir), read(spoon)], texts) is None    # its order stays
    assert combine(read(stir, WIPE, conf=0.1), [read(stir), read(spoon)], texts) is None     # its tasks stay


def test_a_first_clause_said_as_what_is_done_first_is_read_alone_without_its_lead():
    text = "after you've wiped the table, put the can in the box and hand me the apple"
    parts = ["after you've wiped the table", "put the can in the box", "hand me the apple"]
    assert splits(text)[0] == parts
    assert readings(parts) == ["wiped the table", "put the can in the box", "hand me the apple"]
    assert split("before you wipe the table, put the can in the box and hand me the apple") is None   # said reversed


def test_a_lead_that_says_the_clause_before_is_done_fixes_the_order():
    give = Frame("give", {"o": "apple"})
    parts = split("put the can in the box; when you've finished, hand me the apple")
    assert parts == ["put the can in the box", "hand me the apple"] and parts.ordered
    frames, _, _ = combine(read(give, PUT), [read(PUT), read(give)], parts)   # a sure whole reading said reversed
    assert frames == [PUT, give]
    plain = split("put the can in the box, then hand me the apple")
    assert not plain.ordered and combine(read(give, PUT), [read(PUT), read(give)], plain) is None


def test_a_list_of_objects_is_one_task_for_each():
    each, nps = coordinated("put both the apple and the can in the box")
    assert each == ["put the apple in the box", "put the can in the box"] and nps == ["the apple", "the can"]
    assert coordinated("hand me the cup, the spoon and the pen")[0] == ["hand me the cup", "hand me the spoon", "hand me the pen"]
    assert coordinated("give me the cup of tea and the red apple please")[1] == ["the cup of tea", "the red apple"]
    assert coordinated("pick up the can and put it in the box") is None
    apple, can = (Frame("pick_place", {"o": o, "d": "box"}) for o in ("apple", "can"))
    up = [read(Frame("pick_up", {"o": o})) for o in ("apple", "can")]
    assert list_frames([read(apple), read(can)], up) == [apple, can]
    # "put the can on the tray and the apple in the bowl" read so: the objects are not what the list names
    each, nps = coordinated("put the can on the tray and the apple in the bowl")
    assert nps == ["the tray", "the apple"]
    tray = [read(Frame("pick_up", {"o": o})) for o in ("tray", "apple")]
    assert list_frames([read(Frame("pick_place", {"o": "can", "d": "bowl"})), read(apple)], tray) is None
    # the same task differing in another slot, an unsure reading, or one thing twice: no list
    assert list_frames([read(apple), read(Frame("pick_place", {"o": "can", "d": "tray"}))], up) is None
    assert list_frames([read(apple), read(can, conf=0.5)], up) is None
    assert list_frames([read(apple), read(apple)], [up[0], up[0]]) is None


def test_the_shipped_parser_reads_a_list_of_objects_and_a_self_correction():
    from instruct2act.parser.inference import Parser

    p = Parser(threads=1)
    put = [Frame("pick_place", {"o": o, "d": "tray"}) for o in ("can", "apple")]
    assert p.parse("put the can and the apple on the tray").plan == chain_steps(put)
    assert p.parse("put the can on the tray, no wait, on the plate").plan == Frame("pick_place", {"o": "can", "d": "plate"}).steps()
    assert p.parse("hand me the mug, sorry, the glass").plan == Frame("give", {"o": "glass"}).steps()
    # the clause check splits the corrected words: one give, not two
    assert p.parse("hand me the apple - no, the can").plan == Frame("give", {"o": "can"}).steps()
    assert p.parse("get me the bottle. oh wait, the glass").plan == Frame("give", {"o": "glass"}).steps()
    pour, stir = Frame("pour", {"o": "bottle", "c": "bowl"}), Frame("stir", {"t": "spoon", "c": "bowl"})
    assert p.parse("pour the milk into the bowl and stir").plan == chain_steps([pour, stir])   # was the pour alone


def test_a_last_clause_said_first_is_done_first():
    from instruct2act.parser.clauses import split

    parts = split("put the can in the box, and wipe the table first")
    assert parts == ["wipe the table", "put the can in the box"] and parts.ordered
    assert split("give me the cup. oh, and wipe the table first") == ["wipe the table", "give me the cup"]
    # pointing back to the clause it would precede ("fill it first"): no split, the whole reading stays
    assert split("stir the mug. oh, and fill it with tea first") is None


def test_put_in_or_on_it_after_a_put_is_the_one_the_preposition_fits():
    bowl, apple = Frame("pick_place", {"o": "bowl", "d": "tray"}), Frame("pick_place", {"o": "apple", "d": "?"})
    whole = read(bowl, Frame("pick_place", {"o": "apple", "d": "tray"}), conf=0.5)
    texts = ["put the bowl on the tray", "put the apple in it"]
    frames, _, _ = combine(whole, [read(bowl), read(apple)], texts)
    assert frames == [bowl, Frame("pick_place", {"o": "apple", "d": "bowl"})]
    # "on it" fits the tray alone; a plate on a tray, either: the whole reading stays
    from instruct2act.parser.clauses import _it_is
    assert _it_is(bowl, texts[0], "pick_place", "d", "put the apple on it") == "tray"
    plate = Frame("pick_place", {"o": "plate", "d": "tray"})
    assert _it_is(plate, "put the plate on the tray", "pick_place", "d", "put the apple on it") is None
    assert combine(whole, [read(plate), read(apple)], ["put the plate on the tray", "put the apple on it"]) is None


def test_fetching_the_tool_a_clean_or_a_stir_uses_is_part_of_that_task():
    from instruct2act.parser.clauses import fetched_tool

    wipe, give = Frame("clean", {"t": "sponge"}), Frame("give", {"o": "sponge"})
    both = read(give, wipe)
    assert fetched_tool("fetch the sponge and wipe the counter", both).frames == [wipe]
    assert fetched_tool("get the cloth and give the table a wipe", both).frames == [wipe]
    # someone to have it, a hand-over verb, or no fetching verb: the hand-over stays
    for text in ("get me the cloth and wipe the table", "get the sponge for the nurse, then wipe the desk",
                 "pass the cloth over, then wipe the desk", "wipe the table and i need the cloth"):
        assert fetched_tool(text, both).frames == [give, wipe], text
    # another object handed over before the wipe stays too
    cup = read(Frame("give", {"o": "mug"}), wipe)
    assert fetched_tool("get the cup and wipe the table", cup).frames == cup.frames


def test_it_after_a_pour_is_the_container_only_when_no_vessel_was_said_to_pour_from():
    pour, give = Frame("pour", {"o": "bottle", "c": "glass"}), Frame("give", {"o": "?"})
    whole = read(pour, give, conf=0.5)
    frames, _, _ = combine(whole, [read(pour), read(give)], ["fill the glass with water", "hand it to me"])
    assert frames == [pour, Frame("give", {"o": "glass"})]
    # "pour the bottle into the glass, then give it to me": either may be meant, the robot asks
    assert combine(whole, [read(pour), read(give)], ["pour the bottle into the glass", "give it to me"]) is None


def test_an_afterthought_is_done_after_unless_said_first():
    parts = split("put the can in the box. oh and hand me the apple")
    assert parts == ["put the can in the box", "hand me the apple"] and parts.ordered
    assert split("I need the apple. oh, and wipe the table too") == ["I need the apple", "wipe the table"]
    # the material's "B. oh, and A first": A is done first
    assert split("give me the mug. oh, and wipe the table first") == ["wipe the table", "give me the mug"]


def test_a_pick_up_and_a_clause_on_it_are_one_template():
    text = "pick up the bottle and pour it into the glass, then put the glass on the tray"
    assert splits(text) == [["pick up the bottle and pour it into the glass", "put the glass on the tray"]]
    assert splits("pick the cup up and hand it to me and wipe the table") == [["pick the cup up and hand it to me", "wipe the table"]]
    assert splits("wipe the table and give it to me") == [["wipe the table", "give it to me"]]   # no pick-up before "it"


@pytest.mark.parametrize("text, parts", [
    ("pour juice into the glass; once it's full, hand it to the patient", ["pour juice into the glass", "hand it to the patient"]),
    ("wipe the table. when it is clean, put the can on it", ["wipe the table", "put the can on it"]),
    ("give me the can, and after you've done that, wipe the desk", ["give me the can", "wipe the desk"]),
])
def test_a_lead_that_says_a_state_or_done_that_is_dropped_whole(text, parts):
    got = split(text)
    assert got == parts and got.ordered


def test_a_done_lead_splits_an_unsure_whole_reading_into_its_clauses_tasks():
    give = Frame("give", {"o": "can"})
    parts = split("give me the can, and after you've done that, wipe the desk")
    other = Frame("pick_place", {"o": "can", "d": "box"})
    frames, _, _ = combine(read(other, WIPE, conf=0.03), [read(give), read(WIPE)], parts)
    assert frames == [give, WIPE]
    assert combine(read(other, WIPE), [read(give), read(WIPE)], parts) is None   # a sure whole reading keeps its tasks
    assert combine(read(WIPE, WIPE), [read(give), read(WIPE)], parts) is None   # even one that repeats a task
    plain = split("give me the can, then wipe the desk")
    assert combine(read(other, WIPE, conf=0.03), [read(give), read(WIPE)], plain) is None   # no lead: its tasks stay
    # but an unsure task said twice in a row is one task the clauses say once (clauses.unrepeated)
    frames, _, _ = combine(read(WIPE, WIPE, conf=0.03), [read(give), read(WIPE)], plain)
    assert frames == [give, WIPE]


def test_it_is_the_table_wiped_or_the_one_of_a_put_that_holds_a_drink():
    put_it = Frame("pick_place", {"o": "can", "d": "?"})
    frames, _, _ = combine(read(WIPE, conf=0.5), [read(WIPE), read(put_it)], ["wipe the table", "put the can on it"])
    assert frames == [WIPE, Frame("pick_place", {"o": "can", "d": "table"})]
    glass, pour_it = Frame("pick_place", {"o": "glass", "d": "tray"}), Frame("pour", {"o": "bottle", "c": "?"})
    frames, _, _ = combine(read(glass), [read(glass), read(pour_it)], ["put the glass on the tray", "pour water into it"])
    assert frames == [glass, Frame("pour", {"o": "bottle", "c": "glass"})]
    # a glass put in a bowl: either may be poured into, the whole reading stays
    in_bowl = Frame("pick_place", {"o": "glass", "d": "bowl"})
    assert combine(read(in_bowl), [read(in_bowl), read(pour_it)], ["put the glass in the bowl", "pour water into it"]) is None


def test_it_after_a_wipe_is_the_tool_only_where_the_wipe_named_it():
    put_it = Frame("pick_place", {"o": "?", "d": "box"})
    whole = read(WIPE, put_it, conf=0.5)
    frames, _, _ = combine(whole, [read(WIPE), read(put_it)], ["wipe the table with the cloth", "put it in the box"])
    assert frames == [WIPE, Frame("pick_place", {"o": "sponge", "d": "box"})]
    assert combine(whole, [read(WIPE), read(put_it)], ["wipe the table", "put it in the box"]) is None
    # a pick-up said in a list before the wipe stays out of the pick-up-and-"it" template
    assert splits("pick up the sponge, wipe the table with it, then put it in the box")[-1] == \
        ["pick up the sponge, wipe the table with it", "put it in the box"]


def test_a_clause_that_lists_objects_is_one_clause_read_for_each():
    from instruct2act.parser.clauses import _with_lists

    text = "put the pen and the spoon in the glass, then wipe the table"
    ways = splits(text)
    assert ways[0] == ["put the pen and the spoon in the glass", "wipe the table"]   # not split inside the list
    pen, spoon = (Frame("pick_place", {"o": o, "d": "glass"}) for o in ("marker", "spoon"))
    each, nps = coordinated(ways[0][0])
    read_ = {each[0]: read(pen), each[1]: read(spoon), "wipe the table": read(WIPE),
             f"pick up {nps[0]}": read(Frame("pick_up", {"o": "marker"})), f"pick up {nps[1]}": read(Frame("pick_up", {"o": "spoon"}))}
    inner = {ways[0][0]: (each, nps)}
    texts, parts = _with_lists(ways[0], ways[0], {**read_, ways[0][0]: read(pen)}, inner)
    assert texts == each + ["wipe the table"] and texts.listed
    frames, _, _ = combine(read(pen, WIPE), parts, texts)
    assert frames == [pen, spoon, WIPE]
    # the objects must be what the list names: no list, the clause read whole
    texts, _ = _with_lists(ways[0], ways[0], {**read_, f"pick up {nps[1]}": read(Frame("pick_up", {"o": "marker"})),
                                               ways[0][0]: read(pen)}, inner)
    assert texts == ways[0] and not texts.listed


def test_the_shipped_parser_reads_a_list_inside_a_chain():
    from instruct2act.parser.inference import Parser

    p = Parser(threads=1)
    want = [Frame("pick_place", {"o": o, "d": "box"}) for o in ("can", "apple")] + [Frame("give", {"o": "mug"})]
    assert p.parse("put the can and the apple in the box, then give me the cup").plan == chain_steps(want)   # was a give of the apple


def test_two_clauses_said_with_a_comma_alone_unless_the_second_only_describes():
    can, apple = Frame("pick_place", {"o": "can", "d": "tray"}), Frame("pick_place", {"o": "apple", "d": "bowl"})
    ways = splits("can on tray, apple in bowl")
    assert ways == [["can on tray", "apple in bowl"]] and ways[0].comma
    frames, _, _ = combine(read(can), [read(can), read(apple)], ways[0])
    assert frames == [can, apple]
    pour = Frame("pour", {"o": "bottle", "c": "bowl"})
    ways = splits("pour the juice into the mixing bowl, i mean the soup bowl")
    assert combine(read(pour), [read(pour), read(Frame("give", {"o": "bowl"}))], ways[-1]) is None
    # the second clause starts with a verb: a task of its own, on the same object or not
    fill, put = Frame("pour", {"o": "bottle", "c": "mug"}), Frame("pick_place", {"o": "mug", "d": "tray"})
    ways = splits("fill the mug with coffee, put the mug on the tray")
    assert ways[-1].comma
    whole = read(Frame("pour_put", {"o": "bottle", "c": "mug", "d": "tray"}))
    frames, _, _ = combine(whole, [read(fill), read(put)], ways[-1])
    assert frames == [fill, put]


def test_a_lead_that_names_nothing_goes_with_the_clause_it_leads_into():
    assert [list(p) for p in splits("go ahead and pour water into the glass, then give it to me")] == \
        [["go ahead and pour water into the glass", "give it to me"]]
    assert [list(p) for p in splits("can you go ahead and wipe the table and then hand me the sponge")] == \
        [["can you go ahead and wipe the table", "hand me the sponge"]]
    # a first part that names a thing is a clause of its own
    assert [list(p) for p in splits("wipe the table and then give me the sponge")] == \
        [["wipe the table", "give me the sponge"]]


def test_a_first_clause_said_as_done_first_fixes_the_order_of_an_unsure_whole_reading():
    put_on_it = Frame("pick_place", {"o": "bowl", "d": "?"})
    wrong = read(Frame("pick_place", {"o": "bowl", "d": "table"}), Frame("give", {"o": "bowl"}), conf=0.4)
    texts = splits("once you've wiped the table, put the bowl on it")[0]
    assert texts.ordered
    frames, _, _ = combine(wrong, [read(WIPE), read(put_on_it)], texts)
    assert frames == [WIPE, Frame("pick_place", {"o": "bowl", "d": "table"})]
    # its "it" pointing forward: not an order fixed ("after putting the spoon in it, hand me the mug")
    assert not splits("after putting the spoon in it, hand me the mug")[0].ordered


def test_an_elided_clause_repeats_the_verb_before_even_with_a_please():
    texts = splits("stir the mug, then the glass")[0]
    assert texts.elliptic and readings(texts) == ["stir the mug", "pick up the glass"]
    stir = Frame("stir", {"t": "spoon", "c": "mug"})
    unsure = read(stir, Frame("give", {"o": "glass"}), conf=0.5)
    frames, _, _ = combine(unsure, [read(stir), read(Frame("pick_up", {"o": "glass"}))], texts)
    assert frames == [stir, Frame("stir", {"t": "spoon", "c": "glass"})]


def test_a_list_read_as_different_tasks_for_its_objects_is_one_task_each():
    from instruct2act.parser.clauses import _mixed

    mixed = read(Frame("give", {"o": "apple"}), Frame("pick_place", {"o": "can", "d": "box"}))
    same = read(Frame("pick_place", {"o": "apple", "d": "box"}), Frame("pick_place", {"o": "can", "d": "box"}))
    assert _mixed(mixed, ["the apple", "the can"]) and not _mixed(same, ["the apple", "the can"])
    assert not _mixed(mixed, ["the apple", "the can", "the pen"])



def test_a_whole_reading_that_repeats_a_task_holds_one_task_fewer():
    from instruct2act.parser.clauses import unrepeated

    stir = Frame("stir", {"t": "spoon", "c": "bowl"})
    pour_put = Frame("pour_put", {"o": "bottle", "c": "glass", "d": "tray"})
    assert unrepeated([PUT, stir, stir]) == [PUT, stir]
    assert unrepeated([pour_put, Frame("pick_place", {"o": "bottle", "d": "tray"})]) == [pour_put]
    assert unrepeated([stir, PUT, stir]) == [stir, PUT, stir]   # not one after the other: two tasks
    # three sure clauses against an unsure whole reading of a wrong put and two stirs
    texts = splits("put the big bowl on the tray, pour milk into it, then stir it")[0]
    put, pour = Frame("pick_place", {"o": "bowl", "d": "tray"}), Frame("pour", {"o": "bottle", "c": "?"})
    wrong = read(Frame("pick_place", {"o": "bottle", "d": "tray"}), stir, stir, conf=0.1)
    frames, _, _ = combine(wrong, [read(put), read(pour), read(Frame("stir", {"t": "spoon", "c": "?"}))], texts)
    assert frames == [put, Frame("pour", {"o": "bottle", "c": "bowl"}), stir]


def test_a_first_clause_whose_it_points_forward_takes_that_object_from_the_whole_reading():
    put_in, give = Frame("pick_place", {"o": "spoon", "d": "mug"}), Frame("give", {"o": "mug"})
    texts = splits("after putting the green spoon in it, hand me the mug")[0]
    unsure = read(put_in, give, conf=0.3)
    got = combine(unsure, [read(Frame("pick_place", {"o": "spoon", "d": "?"})), read(give)], texts)
    assert got is None or got[0] == [put_in, give]   # never the `?` the clause alone cannot resolve
    # where the whole reading has no such task, the clauses cannot say what "it" is: the whole reading stays
    other = read(Frame("give", {"o": "spoon"}), give, conf=0.3)
    assert combine(other, [read(Frame("pick_place", {"o": "spoon", "d": "?"})), read(give)], texts) is None


def test_a_chain_said_out_of_order_is_split_in_the_order_done():
    """The trained connectives that say a chain out of the order done give its clauses in that order,
    the verbs of "after A-ing" and "after you've A-ed" as said alone; a clause that points keeps the
    whole reading, and "and after" (afterwards) is no reversal."""
    from instruct2act.parser.clauses import reordered

    assert reordered("stir the bowl and then put the can on the tray, but first wipe the table") == \
        ["wipe the table", "stir the bowl", "put the can on the tray"]
    assert reordered("pour the water into the mug, but first wipe the table and put the can on the tray") == \
        ["wipe the table", "put the can on the tray", "pour the water into the mug"]
    assert reordered("before you pick up the apple, wipe the table and stir the bowl") == \
        ["wipe the table", "stir the bowl", "pick up the apple"]
    assert reordered("before you put the can on the tray, make sure you wipe the table") == \
        ["wipe the table", "put the can on the tray"]
    assert reordered("wipe the table after giving me the marker and stirring the bowl") == \
        ["give me the marker", "stir the bowl", "wipe the table"]
    assert reordered("stir the bowl after you've wiped the table and given me the marker") == \
        ["wipe the table", "give me the marker", "stir the bowl"]
    assert reordered("put the can on the tray, but first wipe the table").ordered
    assert reordered("put it on the tray, but first fill the glass") is None   # "it" may point forward
    assert reordered("put the can in the box and after wipe the table") is None
    assert reordered("wipe the table after the can is on the tray") is None   # no task said after "after"


def test_two_sentences_that_each_start_with_a_task_are_two_clauses():
    assert splits("clean the counter. put the can on the tray. stir the bowl")[0] == \
        ["clean the counter", "put the can on the tray", "stir the bowl"]
    assert splits("wipe the table; put the can on the tray")[0] == ["wipe the table", "put the can on the tray"]
    assert splits("the tray is on the table. put the mug on the tray") == []   # a context sentence is no task
    assert splits("wipe the table and uh then put the can on the tray")[0] == ["wipe the table", "put the can on the tray"]
    assert splits("pour the water into the mug, after which put the can on the tray")[0] == \
        ["pour the water into the mug", "put the can on the tray"]
    assert splits("pour the water into the mug before you put the can on the tray")[0] == \
        ["pour the water into the mug", "put the can on the tray"]


def test_the_clauses_say_whether_a_pour_puts_its_vessel_away():
    """An unsure whole reading's pour-then-put that no clause says ("..., pour the water into the mug and
    then put the apple in the bowl" read as the bottle put in the bowl) gives way to the clauses' pour."""
    put = Frame("pick_place", {"o": "apple", "d": "bowl"})
    invented = Frame("pour_put", {**POUR.args, "d": "bowl"})
    frames, _, _ = combine(read(WIPE, invented, put, conf=0.5), [read(WIPE), read(POUR), read(put)],
                           ["wipe the table", "pour the water into the glass", "put the apple in the bowl"])
    assert frames == [WIPE, POUR, put]
    # a sure whole reading keeps its tasks
    assert combine(read(WIPE, invented, put), [read(WIPE), read(POUR), read(put)],
                   ["wipe the table", "pour the water into the glass", "put the apple in the bowl"]) is None


def test_a_listed_object_may_say_its_side_but_a_put_may_go_there():
    assert coordinated("pick up the spoon on the right and the marker and put them in the mug")[1] == \
        ["the spoon on the right", "the marker"]   # not a list of "the right" and "the marker"
    assert coordinated("hand me the cup on the left and the spoon")[1] == ["the cup on the left", "the spoon"]
    assert coordinated("put the can on the left and the apple on the tray") is None   # the can may go to the left


def test_dont_forget_names_another_object_for_the_verb_before():
    assert elided("and don't forget the spoon") == "the spoon"
    assert elided("don't forget about the pen") == "the pen"


def test_a_first_clause_said_with_first_fixes_the_order_as_said():
    assert split("clean the table first, then hand me the apple").ordered
    assert not split("clean the table, then hand me the apple").ordered


def test_a_task_said_as_well_as_another_as_a_gerund_is_done_after_it():
    assert splits("pour the water into the mug as well as putting the can on the tray")[0] == \
        ["pour the water into the mug", "put the can on the tray"]
    assert splits("put the pen as well as the spoon in the mug, then wipe the table")[0] == \
        ["put the pen as well as the spoon in the mug", "wipe the table"]   # a list of objects stays one clause
