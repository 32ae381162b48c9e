"""Every object of a plan named by the instruction (instruct2act.parser.mentions)."""
from instruct2act.parser.decode import Decoded
from instruct2act.parser.grammar import Frame, chain_steps
from instruct2act.parser.mentions import review, slips, unknown, unnamed


def read(*frames):
    plan = chain_steps(list(frames))
    return Decoded(list(frames), plan, [0.99] * len(plan), 0.99, True)


def test_an_object_is_named_by_a_synonym_a_slip_of_one_or_a_default():
    assert unnamed("put the cup on the saucer", [Frame("pick_place", {"o": "mug", "d": "plate"})]) == []
    assert unnamed("tip the mug into the cereal bwol", [Frame("pour", {"o": "mug", "c": "bowl"})]) == []   # a slip
    assert unnamed("put the spun in the glass", [Frame("pick_place", {"o": "spoon", "d": "glass"})]) == []  # misheard
    assert unnamed("pour water into the glass", [Frame("pour", {"o": "bottle", "c": "glass"})]) == []      # the default
    assert unnamed("stir the bowl", [Frame("stir", {"t": "spoon", "c": "bowl"})]) == []
    assert unnamed("hand me the stapler", [Frame("give", {"o": "plate"})]) == ["plate"]
    assert unnamed("stir the pot", [Frame("stir", {"t": "spoon", "c": "bowl"})]) == ["bowl"]
    assert slips("bwol", "bowl") == 1 and slips("stapler", "plate") > 2


def test_a_thing_the_robot_does_not_know_empties_the_plan_a_plain_guess_is_doubtful():
    assert unknown("hand me the stapler") == ["stapler"] and unknown("put the can by the door on the tray") == []
    plan, doubtful, why = review("hand me the stapler", read(Frame("give", {"o": "plate"})))
    assert plan == [] and not doubtful and "stapler" in why
    give = read(Frame("give", {"o": "plate"}))
    assert review("pass me that thing, the one by the door", give) == (give.plan, True, None)   # nothing unknown named
    assert review("hand me the plate", give) == (give.plan, False, None)


def test_the_shipped_parser_refuses_an_object_outside_its_world():
    from instruct2act.parser.inference import Parser

    p = Parser(threads=1)
    r = p.parse("hand me the stapler")   # was a give of the plate
    assert r.unsupported and r.plan == [] and "stapler" in r.reason
    assert p.parse("put the banana in the bowl").unsupported   # was a put of the apple
    ok = p.parse("put the cup on the saucer")
    assert ok.plan == Frame("pick_place", {"o": "mug", "d": "plate"}).steps() and not ok.unsupported


def test_a_word_the_lexicon_lacks_is_a_slip_only_of_a_word_for_a_thing():
    assert unknown("give me the remote") == ["remote"]          # one slip from "remove", a verb
    assert unknown("put the can on the countertopp") == []       # one slip from "countertop"


def test_a_plural_names_its_object():
    assert unnamed("put the boxes on the tray", [Frame("pick_place", {"o": "box", "d": "tray"})]) == []
    assert unnamed("put the dishes on the tray", [Frame("pick_place", {"o": "plate", "d": "tray"})]) == []


def test_a_place_the_robot_does_not_have_empties_a_plan_that_leaves_out_where():
    from instruct2act.parser.mentions import outside_place

    assert outside_place("put the apple in the fridge") == "fridge"
    assert outside_place("put the can on the shelf please") == "shelf"
    assert outside_place("put the can in the obwl") is None          # a slip of "bowl"
    assert outside_place("put the can on the left side") is None     # where on something, not a place
    assert outside_place("put it in the thing") is None
    open_put = read(Frame("pick_place", {"o": "apple", "d": "?"}))
    plan, doubtful, why = review("put the apple in the fridge", open_put)
    assert plan == [] and "fridge" in why
    assert review("put the apple over there", open_put) == (open_put.plan, False, None)   # the robot asks where
    put = read(Frame("pick_place", {"o": "apple", "d": "bowl"}))
    assert review("put the apple from the fridge in the bowl", put) == (put.plan, False, None)   # a place said, not left out


def test_a_list_member_the_robot_does_not_know_empties_the_plan():
    from instruct2act.parser.mentions import unknown_in_list

    assert unknown_in_list("put the can and the banana in the box") == "banana"
    assert unknown_in_list("put the can and the dented apple in the box") is None   # a description, a known object
    assert unknown_in_list("hand me the cloth near the ovyn and the spoon") is None  # where the cloth is
    put = read(Frame("pick_place", {"o": "can", "d": "box"}))
    plan, _, why = review("put the can and the banana in the box", put)   # was the can alone: half the request
    assert plan == [] and "banana" in why


def test_a_plan_that_swapped_a_named_object_for_an_unnamed_one_is_refused():
    from instruct2act.parser.mentions import named, swapped

    assert named("put the cup by the bottle in the bowls") == ["mug", "bottle", "bowl"]
    # a put in a cup is for a spoon or a marker: the nearest valid plan took the bowl for the glass
    bowl = read(Frame("pick_place", {"o": "apple", "d": "bowl"}))
    assert swapped("put the apple in the glass", bowl.frames) == "glass"
    plan, _, why = review("put the apple in the glass", bowl)
    assert plan == [] and "glass" in why
    # every object named is used, or the unnamed one is all there is: kept (the second flagged doubtful)
    assert swapped("put the apple by the glass in the bowl", bowl.frames) is None
    stir = read(Frame("stir", {"t": "spoon", "c": "glass"}))
    assert review("his drink needs stirring", stir) == (stir.plan, True, None)
    assert review("his drink by the bottle needs stirring", stir) == (stir.plan, True, None)   # where it is


def test_the_table_said_as_a_thing_to_carry_is_refused():
    wipe = read(Frame("clean", {"t": "sponge"}))
    plan, _, why = review("give me the table", wipe)
    assert plan == [] and "table" in why
    assert review("pick up the kitchen desk", wipe)[0] == []
    for text in ("give the table a wipe", "get the counter clean", "wipe down the desk", "hand me the table spoon"):
        assert review(text, wipe) == (wipe.plan, False, None), text
    put = read(Frame("pick_place", {"o": "mug", "d": "table"}))
    assert review("put the cup on the table", put) == (put.plan, False, None)


def test_an_unnamed_object_pointed_to_again_is_asked_for_like_the_first():
    pour_stir = read(Frame("pour", {"o": "bottle", "c": "?"}), Frame("stir", {"t": "spoon", "c": "mug"}))
    plan, doubtful, why = review("pour water into it and then stir it", pour_stir)
    assert plan == chain_steps([Frame("pour", {"o": "bottle", "c": "?"}), Frame("stir", {"t": "spoon", "c": "?"})])
    assert not doubtful and why is None
    # one pointing word, for the put: the tea's cup stays (flagged, as no word names it)
    put_stir = read(Frame("pick_place", {"o": "?", "d": "tray"}), Frame("stir", {"t": "spoon", "c": "mug"}))
    assert review("put it on the tray and stir his tea", put_stir) == (put_stir.plan, True, None)
    # nothing asked for: the plan stays as read
    stir = read(Frame("stir", {"t": "spoon", "c": "mug"}))
    assert review("stir it, then stir it again", stir) == (stir.plan, True, None)


def test_a_word_the_lexicon_knows_is_no_slip_of_an_object():
    # "please" is two edits from "plate", "top" one from "tip" (a felt tip): neither names it
    assert unnamed("hand me the stapler please", [Frame("give", {"o": "plate"})]) == ["plate"]
    assert unnamed("put the bowl on the table top", [Frame("give", {"o": "marker"})]) == ["marker"]
    assert review("hand me the stapler please", read(Frame("give", {"o": "plate"})))[0] == []
    assert unnamed("put the cup on the plaet please", [Frame("pick_place", {"o": "mug", "d": "plate"})]) == []


def test_a_put_on_a_table_no_word_says_where_the_words_say_a_place_the_robot_lacks():
    on_table = read(Frame("pick_place", {"o": "apple", "d": "table"}))
    plan, _, why = review("could you put the apple in the oven?", on_table)
    assert plan == [] and "oven" in why
    assert review("put the apple down on the counter", on_table) == (on_table.plan, False, None)


def test_the_modal_can_names_no_tin():
    from instruct2act.parser.mentions import named

    assert named("stir his tea when you can") == [] and named("can you give me the cup") == ["mug"]
    assert named("put the can you see in the box") == ["can", "box"]   # after a determiner, the tin
    assert named("give me the can if you can") == ["can"]
    # a stir of the mug no word names, said with "when you can", is no swap for the tin
    stir = read(Frame("stir", {"t": "spoon", "c": "mug"}))
    assert review("stir his tea when you can", stir) == (stir.plan, True, None)
    assert review("stir his tea and the can", stir)[0] == []
