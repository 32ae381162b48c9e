"""Where primitives come from: the entry-point group ``instruct2act.primitives``.

Every primitive, built-in or third-party, is an entry point ``name = "module:Class"``
in that group (the built-ins are declared in the project's own ``pyproject.toml``).
Discovery has two phases, as flake8's plugin finder does:

1. :func:`find_plugins` reads installed metadata only (no plugin code runs) and returns
   one :class:`Entry` per declaration, sorted, with clashes already decided: a name
   declared by several distributions keeps the one from ``instruct2act`` (a plugin
   cannot silently replace a built-in), else the first in sorted distribution order.
2. :func:`load_plugins` imports each kept entry and checks it against the contract
   (:func:`~.base.check_class`, ``NAME`` equal to the entry point's name). A plugin that
   fails to import or breaks the contract is recorded with a one-line reason and skipped.

Nothing in either phase raises: one broken plugin never takes the program down.
:func:`discover` runs both and caches the :class:`Registry`; ``Registry.build(step)``
turns a plan step (``grasp(can)``) into a leaf.
"""
from __future__ import annotations

import importlib
import re
from dataclasses import dataclass, field
from importlib import metadata

from .base import NAME_RE, Primitive, PrimitiveError, check_class

GROUP = "instruct2act.primitives"
HOST = "instruct2act"                    # the distribution whose declarations win a clash

_ARG = r"(?:[a-z][a-z0-9_]*|\?)"
STEP_RE = re.compile(rf"([a-z][a-z0-9_]*)\(((?:{_ARG})(?:, {_ARG})*)?\)\Z")
STEP_FORM = "name(arg, arg, ...) with lower-case names, one space after each comma, '?' for a missing argument"


def _canonical(dist: str) -> str:
    """PEP 503 normalisation, so ``Fakeplug_OK`` and ``fakeplug-ok`` sort and compare alike."""
    return re.sub(r"[-_.]+", "-", dist).lower()


def _one_line(exc: BaseException) -> str:
    msg = " ".join(str(exc).split())
    if len(msg) > 300:
        msg = msg[:297] + "..."
    return f"{type(exc).__name__}: {msg}" if msg else type(exc).__name__


@dataclass
class Entry:
    """One declaration in the group; after loading, its class or why it has none."""

    name: str
    value: str                           # "module:Class"
    dist: str                            # the distribution declaring it
    version: str
    cls: type | None = None
    error: str | None = None             # one line, set when it failed to load or broke the contract
    kept: bool = True                    # False: lost a clash, never loaded

    @property
    def provider(self) -> str:
        return f"{self.dist}=={self.version}"


@dataclass
class Registry:
    """The outcome of discovery: what loaded, what did not and why, and the clashes."""

    entries: list[Entry] = field(default_factory=list)
    clashes: list[str] = field(default_factory=list)

    @property
    def primitives(self) -> dict[str, type]:
        return {e.name: e.cls for e in self.entries if e.kept and e.cls is not None}

    @property
    def broken(self) -> list[Entry]:
        return [e for e in self.entries if e.kept and e.error is not None]

    def entry(self, name: str) -> Entry | None:
        """The kept declaration of ``name`` (loaded or broken), or None."""
        return next((e for e in self.entries if e.kept and e.name == name), None)

    def get(self, name: str) -> type:
        prims = self.primitives
        if name in prims:
            return prims[name]
        e = self.entry(name)
        if e is not None:            # declared but broken: say why rather than "unknown"
            raise PrimitiveError(f"primitive '{name}' from {e.provider} did not load: {e.error}")
        raise PrimitiveError(f"unknown primitive '{name}' (registered: {', '.join(sorted(prims)) or 'none'})")

    def build(self, step: str) -> Primitive:
        """The leaf for one plan step: ``build("move(can, tray)") -> Move("can", "tray")``."""
        m = STEP_RE.match(step.strip()) if isinstance(step, str) else None
        if m is None:
            raise PrimitiveError(f"malformed step {step!r} (expected {STEP_FORM})")
        name, inner = m.group(1), m.group(2)
        values = tuple(inner.split(", ")) if inner else ()
        cls = self.get(name)
        try:
            return cls(*values)
        except PrimitiveError:       # arity and the like: already a sentence naming the step
            raise
        except Exception as exc:     # a plugin's own bug: still one line, naming who to blame
            e = self.entry(name)
            raise PrimitiveError(f"{step}: {cls.__name__} from {e.provider if e else '?'} "
                                 f"could not be built: {_one_line(exc)}") from exc


def find_plugins() -> tuple[list[Entry], list[str]]:
    """Phase 1: every declaration in :data:`GROUP`, from metadata only; clashes decided.

    Returns the entries sorted by (name, distribution) and one sentence per clash.
    """
    try:
        eps = list(metadata.entry_points(group=GROUP))
    except Exception as exc:  # noqa: BLE001 - unreadable metadata of some distribution
        return [], [f"could not read the entry points of group {GROUP}: {_one_line(exc)}"]
    entries = []
    for ep in eps:
        dist = getattr(ep, "dist", None)
        name = getattr(dist, "name", None) or (dist.metadata["Name"] if dist is not None else None)
        entries.append(Entry(ep.name, ep.value, name or "?", getattr(dist, "version", None) or "?"))
    entries.sort(key=lambda e: (e.name, _canonical(e.dist) != HOST, _canonical(e.dist), e.value))

    clashes = []
    by_name: dict[str, list[Entry]] = {}
    for e in entries:
        by_name.setdefault(e.name, []).append(e)
    for name, group in by_name.items():
        winner, *losers = group      # sorted: the host first, then distribution order
        for lost in losers:
            lost.kept = False
            if _canonical(lost.dist) == _canonical(winner.dist):
                clashes.append(f"'{name}' is declared twice by {winner.provider}: kept {winner.value}, "
                               f"ignored {lost.value}")
            else:
                clashes.append(f"'{name}' is provided by {winner.provider} and by {lost.provider}: "
                               f"kept {winner.dist}'s {winner.value}, ignored {lost.value}")
    return entries, clashes


def load_plugins(entries: list[Entry]) -> list[Entry]:
    """Phase 2: import every kept entry and check it; failures become ``Entry.error``."""
    for e in entries:
        if not e.kept:
            continue
        e.cls, e.error = None, None
        try:
            if not NAME_RE.match(e.name):
                raise PrimitiveError(f"entry point name {e.name!r} must match [a-z][a-z0-9_]*")
            obj = metadata.EntryPoint(name=e.name, value=e.value, group=GROUP).load()
            check_class(obj)
            if obj.NAME != e.name:
                raise PrimitiveError(f"entry point name '{e.name}' differs from "
                                     f"{obj.__name__}.NAME {obj.NAME!r}")
            e.cls = obj
        except (Exception, SystemExit) as exc:  # noqa: BLE001 - a plugin's failure is data, not a crash
            e.error = _one_line(exc)
    return entries


_CACHE: Registry | None = None


def discover(refresh: bool = False) -> Registry:
    """Both phases, once per process (``refresh=True`` re-reads what is installed now)."""
    global _CACHE
    if _CACHE is None or refresh:
        importlib.invalidate_caches()    # see distributions installed since the last look
        entries, clashes = find_plugins()
        _CACHE = Registry(load_plugins(entries), clashes)
    return _CACHE


def clear_cache() -> None:
    global _CACHE
    _CACHE = None
