"""A probe of hand-written instructions in the constructions a chain is said with:
``python -m instruct2act.parser.research.constructions [MODEL ...]``.

256 sentences written by hand as a person might say them, in the kinds the outside check of the
parser reported (it is not that set, which is unseen): elliptical clauses ("hand me the pen,
then the apple, then the can"), re-mentions in a second sentence ("she wants the pen, pass it
over"), appositives and afterthoughts ("put the can in the box, the big crate near the door"),
lists of three, reverse chains pointing back ("stir the mug, but first pour some coffee into
it"), connectives that say the clause before is done ("once that's done"), a first clause said
as what is done first ("after you've wiped the table, ..."), a pour's vessel said by its
contents ("pour the tea in the cup into the bowl"), fillers and vague nouns where `?` is due,
slang, and single tasks and unsupported requests beside them. Not drawn by the generator and
not a split: a diagnostic, never trained on and never used to choose the default. Prints the
exact-plan share overall and by kind, and the wrong plans.
"""
from __future__ import annotations

import sys

from instruct2act.parser.grammar import Frame, chain_steps
from instruct2act.parser.research.plain_chains import probe_args, score


def P(o: str, d: str) -> Frame:
    return Frame("pick_place", {"o": o, "d": d})


def G(o: str) -> Frame:
    return Frame("give", {"o": o})


def U(o: str) -> Frame:
    return Frame("pick_up", {"o": o})


def POUR(o: str, c: str) -> Frame:
    return Frame("pour", {"o": o, "c": c})


def PP(o: str, c: str, d: str) -> Frame:
    return Frame("pour_put", {"o": o, "c": c, "d": d})


def S(c: str, t: str = "spoon") -> Frame:
    return Frame("stir", {"t": t, "c": c})


W = Frame("clean", {"t": "sponge"})
X = None   # unsupported: the empty plan

# kind -> (sentence, its chain of templates)
ROWS: dict[str, list[tuple[str, list[Frame] | None]]] = {
    "pick_up": [
        ('pick the marker up', [U("marker")]),
        ('lift the can off the table', [U("can")]),
        ('can you take hold of the sponge', [U("sponge")]),
        ('please pick up the blue tumbler', [U("glass")]),
        ('pick up the spoon, the shiny one', [U("spoon")]),
        ('um, pick up the, uh, the bottle', [U("bottle")]),
        ('yank the apple off the table', [U("apple")]),
        ('so, um, the marker, could you pick it up', [U("marker")]),
        ('take the can off the tray', [U("can")]),
    ],
    "clean": [
        ('wipe down the counter', [W]),
        ('clean the table with the rag', [W]),
        ('give the desk a wipe', [W]),
        ("the table's dirty, can you wipe it", [W]),
        ('use the cloth to clean the work surface', [W]),
        ('scrub the bench please', [W]),
        ('like, just wipe the table or whatever', [W]),
        ("wipe 'er down, the table I mean", [W]),
        ("I'd like you to wipe the table, please", [W]),
        ('someone spilled coffee on the table, could you clean it up', [W]),
    ],
    "unsupported": [
        ('open the window', X),
        ('wash the mug', X),
        ('what time is it', X),
        ('wipe the table and then open the door', X),
        ('fold the towel on the chair', X),
        ('sing me a song', X),
        ('put the can in the box and then close the lid', X),
        ('stir the bowl and then sing a song', X),
        ('open the box and put the apple in it', X),
        ('put the apple in the fridge', X),
        ('hand me the scissors', X),
        ('wipe the mug with the sponge', X),
        ('can you juggle three apples', X),
        ('turn on the light', X),
        ('put the can in the box and water the plants', X),
        ('clean the window', X),
        ('bring me a sandwich', X),
        ('give the tray a wash', X),
    ],
    "pick_place": [
        ('the can is on the table. put it in the box', [P("can", "box")]),
        ('put the mug on the tray, the blue one', [P("mug", "tray")]),
        ('put the can in the box, the big crate near the door', [P("can", "box")]),
        ('chuck the apple in the bowl', [P("apple", "bowl")]),
        ('put the can in the box', [P("can", "box")]),
        ('place the apple on the plate, the small one', [P("apple", "plate")]),
        ('put the mug on the tray. the blue mug, I mean', [P("mug", "tray")]),
        ('move the bottle over to the tray', [P("bottle", "tray")]),
        ('drop the spoon into the glass', [P("spoon", "glass")]),
        ('could you set the bowl down on the table', [P("bowl", "table")]),
        ('pick up the apple and put it in the bowl', [P("apple", "bowl")]),
        ('stick the can on the plate, the one near the sink', [P("can", "plate")]),
        ('take the sponge and put it on the tray', [P("sponge", "tray")]),
        ('the apple is in the bowl. could you put it on the plate', [P("apple", "plate")]),
        ("there's a can on the table, put it in the box please", [P("can", "box")]),
        ('uh, could you, um, put the can in the box', [P("can", "box")]),
        ('toss the can in the bin', [P("can", "box")]),
        ('pop the can in the box', [P("can", "box")]),
        ('bung the apple in the bowl', [P("apple", "bowl")]),
        ('would you mind putting the apple in the bowl?', [P("apple", "bowl")]),
        ('put the apple down on the table', [P("apple", "table")]),
        ('set the mug on the saucer', [P("mug", "plate")]),
        ('drop the apple in the crate', [P("apple", "box")]),
        ('the sponge, put it in the bowl', [P("sponge", "bowl")]),
        ('take the spoon out of the mug and put it on the tray', [P("spoon", "tray")]),
    ],
    "pour": [
        ("pour what's in the glass into the bowl", [POUR("glass", "bowl")]),
        ('pour the water from the mug into the glass', [POUR("mug", "glass")]),
        ('pour some water into the glass', [POUR("bottle", "glass")]),
        ('fill the mug with juice', [POUR("bottle", "mug")]),
        ('pour the milk from the glass into the bowl', [POUR("glass", "bowl")]),
        ('empty the can into the bowl', [POUR("can", "bowl")]),
        ("pour what's in the mug into the glass", [POUR("mug", "glass")]),
        ('could you top up my glass', [POUR("bottle", "glass")]),
        ('add some tea to the cup', [POUR("bottle", "mug")]),
        ('pour the juice into the glass, the tall one', [POUR("bottle", "glass")]),
        ('the glass is empty. fill it with water', [POUR("bottle", "glass")]),
        ("pour what's in the bottle into the mug", [POUR("bottle", "mug")]),
        ('pour the contents of the can into the glass', [POUR("can", "glass")]),
        ("take what's in the mug and pour it into the bowl", [POUR("mug", "bowl")]),
        ('pour the tea in the cup into the bowl', [POUR("mug", "bowl")]),
        ('the patient is thirsty, pour some water into her glass', [POUR("bottle", "glass")]),
        ("there's juice in the bottle, pour it into the bowl", [POUR("bottle", "bowl")]),
        ('pour some milk in the mug', [POUR("bottle", "mug")]),
    ],
    "pour_put": [
        ('pour the bottle into the mug and then put it on the tray', [PP("bottle", "mug", "tray")]),
        ('pour the water from the bottle into the bowl, then set the bottle on the plate', [PP("bottle", "bowl", "plate")]),
        ('pour some juice into the mug, and then put the bottle on the tray', [PP("bottle", "mug", "tray")]),
        ('pour water from the bottle into the glass and put the bottle in the box', [PP("bottle", "glass", "box")]),
        ('empty the glass into the bowl and then put the glass on the tray', [PP("glass", "bowl", "tray")]),
    ],
    "give": [
        ('she wants the marker. pass it over', [G("marker")]),
        ('give me the apple, the green one on the left', [G("apple")]),
        ('gimme the can', [G("can")]),
        ('hand me the pen', [G("marker")]),
        ('she wants the pen, pass it over', [G("marker")]),
        ('bring the doctor the box', [G("box")]),
        ('can I have the apple', [G("apple")]),
        ('give him the mug, the red one', [G("mug")]),
        ('pick up the can and bring it to me', [G("can")]),
        ('see the mug? hand it to me', [G("mug")]),
        ("I'd like the spoon. the metal one.", [G("spoon")]),
        ('give me the cup, the blue one, please', [G("mug")]),
        ('yo grab me the apple', [G("apple")]),
        ('chuck me the apple', [G("apple")]),
        ('hey robot, can you pass the doctor the tumbler', [G("glass")]),
        ('quickly, hand me the sponge', [G("sponge")]),
        ('the cup by the sink, could you give it to me', [G("mug")]),
    ],
    "stir": [
        ('see the bowl by the sink? stir it', [S("bowl")]),
        ('stir the tea in the mug', [S("mug")]),
        ('stir the bowl with the marker', [S("bowl", "marker")]),
        ('mix the coffee in the cup', [S("mug")]),
        ("my tea needs stirring, it's in the blue mug", [S("mug")]),
        ('stir the glass with the pen', [S("glass", "marker")]),
    ],
    "missing": [
        ('uh put the um thing over there', [P("?", "?")]),
        ('grab that', [U("?")]),
        ('put it in the box', [P("?", "box")]),
        ('put this one on the tray', [P("?", "tray")]),
        ('pour water into it', [POUR("bottle", "?")]),
        ('pour it into the bowl', [POUR("?", "bowl")]),
        ('pass me that', [G("?")]),
        ('hand it to me', [G("?")]),
        ('stir it', [S("?")]),
        ('stir this', [S("?")]),
        ('put that over there', [P("?", "?")]),
        ('um, hand me, uh, that', [G("?")]),
        ('put the, uh, thingy on the tray', [P("?", "tray")]),
        ('pass me the thing', [G("?")]),
        ('stick that in the box', [P("?", "box")]),
        ('hand it over', [G("?")]),
        ('stir that one', [S("?")]),
        ('put these in the box', [P("?", "box")]),
        ('grab it', [U("?")]),
    ],
    "chain2": [
        ('put the can in the box, then the apple too', [P("can", "box"), P("apple", "box")]),
        ('hand me the cup, and then the spoon as well', [G("mug"), G("spoon")]),
        ('put the apple on the plate and then the other one too', [P("apple", "plate"), P("apple", "plate")]),
        ('stir the bowl, but first pour some milk into it', [POUR("bottle", "bowl"), S("bowl")]),
        ('hand me the tray, but first put the glass on it', [P("glass", "tray"), G("tray")]),
        ('before handing me the mug, stir it', [S("mug"), G("mug")]),
        ('put the cup on the tray after stirring it', [S("mug"), P("mug", "tray")]),
        ("wipe the table and once that's done put the can on the tray", [W, P("can", "tray")]),
        ("stir the tea in the mug, and when you're finished hand me the spoon", [S("mug"), G("spoon")]),
        ('wipe the table, then put the can on the tray', [W, P("can", "tray")]),
        ('put the apple in the bowl and then hand me the cup', [P("apple", "bowl"), G("mug")]),
        ('put the apple on the plate, and the can too', [P("apple", "plate"), P("can", "plate")]),
        ('give the nurse the bottle, then do the same with the glass', [G("bottle"), G("glass")]),
        ('pour some milk into the bowl, then stir it', [POUR("bottle", "bowl"), S("bowl")]),
        ('stir the mug, but first pour some coffee into it', [POUR("bottle", "mug"), S("mug")]),
        ('before you hand me the glass, fill it with water', [POUR("bottle", "glass"), G("glass")]),
        ('after putting the spoon in the mug, wipe the table', [P("spoon", "mug"), W]),
        ("wipe the table and once you're done, give me the sponge", [W, G("sponge")]),
        ("clean the desk. once that's done, put the marker in the glass", [W, P("marker", "glass")]),
        ("put the can on the tray after you've wiped the table", [W, P("can", "tray")]),
        ('clean the table first, then hand me the apple', [W, G("apple")]),
        ('put the mug on the plate. then wipe the table', [P("mug", "plate"), W]),
        ('hand the doctor the tray, followed by the box', [G("tray"), G("box")]),
        ("stir the bowl, and when you're finished hand me the spoon", [S("bowl"), G("spoon")]),
        ('the patient wants the glass. after that, put the can in the box', [G("glass"), P("can", "box")]),
        ('put the sponge in the box, then put the marker there too', [P("sponge", "box"), P("marker", "box")]),
        ('hand me the cup, the one with the tea, then wipe the table', [G("mug"), W]),
        ('put the can in the box, the big one by the door, and then give me the apple', [P("can", "box"), G("apple")]),
        ('pick up the bottle and pour it into the glass, then put the glass on the tray', [POUR("bottle", "glass"), P("glass", "tray")]),
        ('grab the spoon and stir the bowl, then wipe the table', [S("bowl"), W]),
        ('move the plate to the tray and then pick up the apple', [P("plate", "tray"), U("apple")]),
        ('before wiping the table, put the mug on the tray', [P("mug", "tray"), W]),
        ('give me the apple, but first put the can in the box', [P("can", "box"), G("apple")]),
        ('stir the glass and then hand it to me', [S("glass"), G("glass")]),
        ('fill the mug with coffee and stir it', [POUR("bottle", "mug"), S("mug")]),
        ('the can goes on the tray and the apple goes in the bowl', [P("can", "tray"), P("apple", "bowl")]),
        ('put the can on the tray and the apple in the bowl', [P("can", "tray"), P("apple", "bowl")]),
        ('wipe the counter, then put the sponge back in the box', [W, P("sponge", "box")]),
        ('give me the glass, but first fill it with juice', [POUR("bottle", "glass"), G("glass")]),
        ('stir the bowl after pouring some milk into it', [POUR("bottle", "bowl"), S("bowl")]),
        ('before you stir the mug, pour some coffee into it', [POUR("bottle", "mug"), S("mug")]),
        ('hand me the bowl after you stir it', [S("bowl"), G("bowl")]),
        ('put the mug on the tray, but stir it first', [S("mug"), P("mug", "tray")]),
        ('before giving the nurse the cup, stir it', [S("mug"), G("mug")]),
        ('after stirring the glass, hand it to me', [S("glass"), G("glass")]),
        ("once you've stirred the bowl, put it on the tray", [S("bowl"), P("bowl", "tray")]),
        ('wipe the table, but first put the apple in the bowl', [P("apple", "bowl"), W]),
        ('put the can in the box after you wipe the table', [W, P("can", "box")]),
        ('before you clean the counter, hand me the marker', [G("marker"), W]),
        ("after you've put the spoon in the glass, give me the apple", [P("spoon", "glass"), G("apple")]),
        ('wipe the table, and then stir the tea in the mug', [W, S("mug")]),
        ('put the apple in the bowl, then give the bowl to the doctor', [P("apple", "bowl"), G("bowl")]),
        ('first hand me the sponge and then put the can on the plate', [G("sponge"), P("can", "plate")]),
        ('put the marker in the mug and after that clean the desk', [P("marker", "mug"), W]),
        ('fill the glass with water. then give it to me', [POUR("bottle", "glass"), G("glass")]),
        ('stir the coffee in the cup and then put the spoon in the box', [S("mug"), P("spoon", "box")]),
        ('grab the can and put it on the tray, then wipe the table', [P("can", "tray"), W]),
        ('put the bowl on the plate and give me the spoon', [P("bowl", "plate"), G("spoon")]),
        ('could you wipe the table and then bring me the apple please', [W, G("apple")]),
        ("take the glass to the tray, and when that's done wipe the table", [P("glass", "tray"), W]),
        ('clean the work surface, after that pass the nurse the bottle', [W, G("bottle")]),
        ('the mug is dirty. put it in the box, then wipe the table', [P("mug", "box"), W]),
        ('put the apple on the plate, the red apple, and then hand me the can', [P("apple", "plate"), G("can")]),
        ("there's a spoon by the sink. put it in the mug and then wipe the table", [P("spoon", "mug"), W]),
        ('wipe the table, the one by the window, then put the can on the tray', [W, P("can", "tray")]),
        ('the spoon goes in the mug, and the pen goes in the glass', [P("spoon", "mug"), P("marker", "glass")]),
        ('grab the cloth and wipe down the desk, then put the cloth in the box', [W, P("sponge", "box")]),
        ('I need the apple. oh, and wipe the table too', [G("apple"), W]),
        ('put the bowl on the tray please. after that, could you hand me the spoon?', [P("bowl", "tray"), G("spoon")]),
        ('can you put the can on the plate and then give the nurse the apple', [P("can", "plate"), G("apple")]),
        ('please stir the soup in the bowl, then wipe the counter', [S("bowl"), W]),
        ('move the glass to the tray. the mug too.', [P("glass", "tray"), P("mug", "tray")]),
        ('give the doctor the marker and the nurse the spoon', [G("marker"), G("spoon")]),
        ('put the apple in the box, and the can on the tray', [P("apple", "box"), P("can", "tray")]),
        ('fill up the bowl with water and stir it please', [POUR("bottle", "bowl"), S("bowl")]),
        ('pick up the spoon, stir the bowl and put the spoon in the box', [S("bowl"), P("spoon", "box")]),
        ('wipe the table and then put it on the tray', [W, P("?", "tray")]),
        ('stir the tea in the mug and then put the spoon on the plate', [S("mug"), P("spoon", "plate")]),
        ('stir the bowl, then wipe the table', [S("bowl"), W]),
        ('stir the glass with the pen and put the pen in the box afterwards', [S("glass", "marker"), P("marker", "box")]),
        ('give the soup a good stir and then hand me the bowl', [S("bowl"), G("bowl")]),
        ('stir my coffee, then pass me the cup', [S("mug"), G("mug")]),
        ('mix the tea in the glass and put the glass on the tray', [S("glass"), P("glass", "tray")]),
        ('stir the mug, and then could you pick up the apple', [S("mug"), U("apple")]),
        ('put the glass on the tray, but first pour some juice into it', [POUR("bottle", "glass"), P("glass", "tray")]),
        ('hand me the bowl, but before that stir it', [S("bowl"), G("bowl")]),
        ('after putting the spoon in it, hand me the mug', [P("spoon", "mug"), G("mug")]),
        ('before handing me the glass, stir it', [S("glass"), G("glass")]),
        ('stir the bowl but pour milk into it first', [POUR("bottle", "bowl"), S("bowl")]),
        ('give me the apple and then the can', [G("apple"), G("can")]),
        ('put the mug on the tray, and the glass as well', [P("mug", "tray"), P("glass", "tray")]),
        ('pour juice into the glass, then into the mug too', [POUR("bottle", "glass"), POUR("bottle", "mug")]),
        ('stir the mug, then the glass', [S("mug"), S("glass")]),
        ('hand the nurse the spoon. the marker too.', [G("spoon"), G("marker")]),
        ("give me the mug, and when you're done with that, wipe the table", [G("mug"), W]),
        ('once the table is clean, put the can on it', [W, P("can", "table")]),
        ("pour water into the glass and once that's done give it to me", [POUR("bottle", "glass"), G("glass")]),
        ('put the apple on the plate then hand me the plate', [P("apple", "plate"), G("plate")]),
        ('pick up the cup and give it to the doctor, then clean the table', [G("mug"), W]),
    ],
    "chain3": [
        ('wipe the table, put the can in the box and then hand me the cup', [W, P("can", "box"), G("mug")]),
        ('pour water into the glass, stir it, then give it to me', [POUR("bottle", "glass"), S("glass"), G("glass")]),
        ('put the apple on the plate, the can in the box and the marker in the mug', [P("apple", "plate"), P("can", "box"), P("marker", "mug")]),
        ('first clean the table, then put the bowl on the tray, and finally hand me the spoon', [W, P("bowl", "tray"), G("spoon")]),
        ('pour milk into the bowl, stir it, and then wipe the table', [POUR("bottle", "bowl"), S("bowl"), W]),
        ('hand me the pen, then the apple, then the can', [G("marker"), G("apple"), G("can")]),
        ('put the mug on the tray, then wipe the table, and after that give the nurse the glass', [P("mug", "tray"), W, G("glass")]),
        ('stir the tea in the cup, give it to me, and then clean the desk', [S("mug"), G("mug"), W]),
        ('take the can to the box, the apple to the plate and then pick up the marker', [P("can", "box"), P("apple", "plate"), U("marker")]),
        ('before you wipe the table, put the glass on the tray and the mug on the plate', [P("glass", "tray"), P("mug", "plate"), W]),
        ('clean up the table. then put the can in the box. then pass me the bottle.', [W, P("can", "box"), G("bottle")]),
        ('put the bowl on the tray, wipe the table, then stir the mug', [P("bowl", "tray"), W, S("mug")]),
        ('put the can in the box, the apple on the plate, then wipe the table', [P("can", "box"), P("apple", "plate"), W]),
        ('first wipe the table, then pour water into the glass, and finally stir it', [W, POUR("bottle", "glass"), S("glass")]),
        ('hand me the spoon, then the sponge, and then the marker', [G("spoon"), G("sponge"), G("marker")]),
        ('stir the mug, hand it to me, then wipe the table', [S("mug"), G("mug"), W]),
        ('pour milk into the bowl, then stir it, then hand it to the patient', [POUR("bottle", "bowl"), S("bowl"), G("bowl")]),
        ('put the glass on the tray, put the mug on the plate, and put the can in the box', [P("glass", "tray"), P("mug", "plate"), P("can", "box")]),
        ('wipe the desk, then put the sponge in the box, then pick up the apple', [W, P("sponge", "box"), U("apple")]),
        ('give me the can, then the apple too, and then wipe the table', [G("can"), G("apple"), W]),
        ('put the apple in the bowl. then the can. then wipe the table.', [P("apple", "bowl"), P("can", "bowl"), W]),
        ('put the plate in the box, then wipe the table, then hand me the cup', [P("plate", "box"), W, G("mug")]),
        ('pour the coffee into the mug, stir it and hand it to me', [POUR("bottle", "mug"), S("mug"), G("mug")]),
        ('please clean the table and then stir the tea in my cup and then give me the cup', [W, S("mug"), G("mug")]),
        ("after you've wiped the table, put the can in the box and hand me the apple", [W, P("can", "box"), G("apple")]),
        ('put the apple in the box, then the can, then the marker', [P("apple", "box"), P("can", "box"), P("marker", "box")]),
        ('wipe the table, then stir the mug, then give me the spoon', [W, S("mug"), G("spoon")]),
        ('put the can on the tray, hand me the apple, and wipe the desk', [P("can", "tray"), G("apple"), W]),
        ('first pour water into the bowl, then stir it, and then put the spoon in the box', [POUR("bottle", "bowl"), S("bowl"), P("spoon", "box")]),
        ('clean the table. after that put the sponge in the bowl. then give me the apple', [W, P("sponge", "bowl"), G("apple")]),
    ],
}


def rows() -> list[tuple[str, str, list[str]]]:
    """(kind, sentence, plan) for every sentence of the probe."""
    return [(k, s, [] if fr is None else chain_steps(fr)) for k, items in ROWS.items() for s, fr in items]


def main(argv: list[str] | None = None) -> int:
    from instruct2act.parser.inference import Parser

    args = probe_args("constructions", __doc__, show=20).parse_args(argv)
    probe = rows()
    for m in args.models or [None]:
        parser = Parser(model=m, threads=args.threads, clause_check=not args.no_clause_check)
        exact, by, wrong = score(parser, probe)
        print(f"{parser.name}: {100 * exact:.1f} % of {len(probe)} exact; "
              + ", ".join(f"{k} {sum(v)}/{len(v)}" for k, v in by.items()))
        for s, got, plan in wrong[:args.show]:
            print(f"   {s!r}\n      got  {', '.join(got) or 'unsupported'}\n      want {', '.join(plan) or 'unsupported'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
