"""The tree in the terminal while it runs, and its line-by-line form for logs and CI.

:class:`LiveView` redraws py_trees' unicode tree in place: status symbols in colour, each
node's feedback message, the step in progress, simulated and wall time. It moves the
cursor home and rewrites each line, clearing only what is left of it, so the screen never
goes blank between frames (no flicker), and it never prints more lines than the terminal
has: a finished subtree folds into its one line, as does one that has not started.
:class:`LineView` prints each status change once, with its simulated time.
"""
from __future__ import annotations

import shutil
import sys
import time

import py_trees
from py_trees.common import Status

SYMBOLS = py_trees.display.unicode_symbols
COLOURS = {Status.SUCCESS: "\x1b[32m", Status.FAILURE: "\x1b[31m", Status.RUNNING: "\x1b[33m",
           Status.INVALID: "\x1b[90m"}
RESET, BOLD = "\x1b[0m", "\x1b[1m"
QUIET = ("template", "plan", "mission", "sequence", "selector", "retry", "locate, reach")


def _kind(node) -> str:
    if isinstance(node, py_trees.composites.Parallel):
        return "parallel"
    if isinstance(node, py_trees.decorators.Decorator):
        return "decorator"
    if isinstance(node, py_trees.composites.Sequence):
        return "sequence_with_memory" if node.memory else "sequence_without_memory"
    if isinstance(node, py_trees.composites.Selector):
        return "selector_with_memory" if node.memory else "selector_without_memory"
    return "behaviour"


def running_step(root) -> str | None:
    """The leaf being ticked now (the tree's tip while it runs)."""
    tip = root.tip()
    return tip.name if tip is not None and root.status == Status.RUNNING else None


def tree_lines(root, colour: bool = True, max_lines: int | None = None) -> list[str]:
    """The tree as lines: type symbol, name, status symbol, feedback message.

    Subtrees that finished or have not started show only their own line; when the tree
    still has more lines than ``max_lines``, the deepest open levels fold too.
    """
    def line(node, depth: int, folded: bool) -> str:
        s = node.status
        sym = SYMBOLS[s]
        name = node.name + (" …" if folded and node.children else "")
        msg = f" -- {node.feedback_message}" if node.feedback_message and s != Status.INVALID else ""
        text = f"{'    ' * depth}{SYMBOLS[_kind(node)]} {name} [{sym}]{msg}"
        if colour:
            bold = BOLD if s == Status.RUNNING and not node.children else ""
            text = f"{COLOURS[s]}{bold}{text}{RESET}"
        return text

    def walk(node, depth: int, limit: int | None):
        folded = bool(node.children) and node.status != Status.RUNNING and depth > 0
        if limit is not None and depth >= limit:
            folded = bool(node.children)
        yield line(node, depth, folded)
        if not folded:
            for child in node.children:
                yield from walk(child, depth + 1, limit)

    lines = list(walk(root, 0, None))
    limit = 8
    while max_lines is not None and len(lines) > max_lines and limit > 1:
        limit -= 1
        lines = list(walk(root, 0, limit))
    if max_lines is not None and len(lines) > max_lines:
        lines = lines[:max_lines - 1] + [f"... {len(lines) - max_lines + 1} more"]
    return lines


class LiveView:
    """Redraws the tree in place on a terminal, at most ``fps`` times a wall second."""

    def __init__(self, stream=None, fps: float = 5.0, colour: bool = True):
        self.stream = stream or sys.stdout
        self.period = 1.0 / fps
        self.colour = colour
        self.last = -1e9
        self.drawn = 0
        self.stream.write("\x1b[?25l\x1b[2J")     # hide the cursor, start from a clear screen once
        self.stream.flush()

    def frame(self, root, sim_s: float, wall_s: float) -> str:
        cols, rows = shutil.get_terminal_size((100, 40))
        step = running_step(root) or "-"
        head = f"instruct2act run   simulated {sim_s:7.1f} s   wall {wall_s:7.1f} s"
        lines = [head, f"step: {step}", ""] + tree_lines(root, self.colour, max_lines=max(4, rows - 5))
        # cut to the width in visible characters; the colour codes are not counted
        out = []
        for ln in lines:
            out.append(_clip(ln, cols - 1) + "\x1b[K")
        return "\x1b[H" + "\n".join(out) + "\n\x1b[J"

    def update(self, root, sim_s: float, wall_s: float, force: bool = False) -> None:
        now = time.perf_counter()
        if not force and now - self.last < self.period:
            return
        self.last = now
        self.stream.write(self.frame(root, sim_s, wall_s))
        self.stream.flush()

    def close(self, root, sim_s: float, wall_s: float) -> None:
        self.update(root, sim_s, wall_s, force=True)
        self.stream.write("\x1b[?25h")
        self.stream.flush()


class LineView:
    """``--no-live``: one line per status change of a leaf (composites' changes are left out)."""

    def __init__(self, stream=None):
        self.stream = stream or sys.stdout

    def events(self, events: list[str], sim_s: float) -> None:
        for e in events:
            if not e.startswith(QUIET):
                self.stream.write(f"[{sim_s:7.2f} s] {e}\n")
        self.stream.flush()


def _clip(text: str, width: int) -> str:
    """``text`` cut to ``width`` visible characters, escape sequences kept whole."""
    out, seen, i = [], 0, 0
    while i < len(text):
        if text[i] == "\x1b":
            j = text.find("m", i)
            if j < 0:
                break
            out.append(text[i:j + 1])
            i = j + 1
            continue
        if seen < width:
            out.append(text[i])
            seen += 1
        i += 1
    return "".join(out)
