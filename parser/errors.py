"""The parser's errors meant for the user: bad input, exit code 2.

The CLI prints any exception with an ``exit_code`` as one line (DEVELOPING.md), so the
parser defines its own here instead of importing the executive. Catch :class:`ParserError`
for all of them; the subclasses say what was wrong.
"""
from __future__ import annotations


class ParserError(ValueError):
    """Base of the parser's user-facing errors."""

    exit_code = 2


class InputError(ParserError):
    """An instruction or an option of `instruct2act parse` that cannot be read, or weights
    that are missing or do not fit this grammar."""


class PlanError(ParserError):
    """A plan string or chain that breaks the grammar."""


class DataError(ParserError):
    """A dataset file, or an option of training or a parser benchmark."""


class PrecisionError(ParserError):
    """A ``--precision`` this processor cannot train with."""


class EmbedderError(ParserError, RuntimeError):
    """The embedder cannot be found or loaded. Also a RuntimeError, as it was before it
    joined :class:`ParserError`, so callers catching that keep working."""
