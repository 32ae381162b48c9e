"""Constrained decoding: per-step distributions -> the most likely *valid* plan.

Every chain the grammar allows (:func:`grammar.skeletons`, 302 with the empty one) is a
fixed action sequence plus slot variables (a template's ``o``, ``d``, ``c``, ``t``) that
occur at known (step, argument) positions, and constants (``table``, ``person``, no
argument). A chain's score is the sum of its steps' action log-probabilities and its
fixed arguments' log-probabilities; each slot then takes the sensible value with the
largest summed log-probability over its occurrences. Only the few best chains by action
score get their slots filled. The result is valid by construction.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from instruct2act.parser.grammar import (ACTIONS, MAX_STEPS, TASKS, TEMPLATES, VALUES, Frame,
                                         canonical, chain_steps, frame_ok, skeletons, slot_values)

END = len(ACTIONS)
NONE = len(VALUES)
VI = {v: i for i, v in enumerate(VALUES)}


@dataclass
class Skeleton:
    tasks: tuple[str, ...]
    acts: np.ndarray                   # (L,) action ids, END padded
    fixed: tuple[np.ndarray, np.ndarray, np.ndarray]   # steps, arg positions, value ids
    # per frame: slot names, each slot's occurrences (steps, arg positions)
    frames: list[tuple[tuple[str, ...], list[tuple[np.ndarray, np.ndarray]]]]


@lru_cache(maxsize=None)
def combos(task: str) -> tuple[tuple[str, ...], np.ndarray]:
    """A template's slot names and every sensible joint assignment of them, as value ids."""
    slots = TEMPLATES[task][0]
    grid = itertools.product(*(slot_values(task, s) for s in slots))
    ok = [c for c in grid if frame_ok(Frame(task, dict(zip(slots, c))))]
    return slots, np.array([[VI[v] for v in c] for c in ok])


@lru_cache(maxsize=1)
def compiled(L: int = MAX_STEPS) -> tuple[list[Skeleton], np.ndarray]:
    out = []
    for tasks in skeletons():
        acts = np.full(L, END)
        ft, fk, fv = [], [], []
        frames = []
        t = 0
        for task in tasks:
            slots, pattern = TEMPLATES[task]
            occ: dict[str, list[tuple[int, int]]] = {s: [] for s in slots}
            for act, xs in pattern:
                acts[t] = ACTIONS.index(act)
                for k in range(2):
                    if k >= len(xs):
                        ft.append(t), fk.append(k), fv.append(NONE)
                    elif xs[k] in slots:
                        occ[xs[k]].append((t, k))
                    else:
                        ft.append(t), fk.append(k), fv.append(VI[xs[k]])
                t += 1
            frames.append((slots, [(np.array([p[0] for p in occ[s]]), np.array([p[1] for p in occ[s]]))
                                   for s in slots]))
        for t2 in range(t, L):
            for k in range(2):
                ft.append(t2), fk.append(k), fv.append(NONE)
        out.append(Skeleton(tasks, acts, (np.array(ft), np.array(fk), np.array(fv)), frames))
    return out, np.stack([s.acts for s in out])


@dataclass
class Decoded:
    frames: list[Frame]
    plan: list[str]
    step_confidence: list[float]
    confidence: float      # probability of the whole plan relative to the other candidates
    agree: bool = True     # an ensemble's members, each decoded alone, give this same plan


def decode(act_logp: np.ndarray, arg_logp: np.ndarray, top_k: int = 8) -> Decoded:
    """``act_logp`` (L, C), ``arg_logp`` (L, 2, V) log-probabilities -> best valid plan."""
    skels, acts = compiled(act_logp.shape[0])
    L = acts.shape[1]
    a_score = act_logp[np.arange(L)[None, :], acts].sum(1)               # (S,)
    for i, s in enumerate(skels):
        t, k, v = s.fixed
        a_score[i] += arg_logp[t, k, v].sum()
    cand = np.argsort(-a_score)[:top_k]
    results = []
    for i in cand:
        s = skels[i]
        total = a_score[i]
        frames = []
        for task, (slots, occ) in zip(s.tasks, s.frames):
            names, table = combos(task)
            score = np.zeros(len(table))
            for j, (t, k) in enumerate(occ):
                score += arg_logp[t, k][:, table[:, j]].sum(0)           # (n_combos,)
            c = int(np.argmax(score))
            total += score[c]
            frames.append(Frame(task, {n: VALUES[v] for n, v in zip(names, table[c])}))
        results.append((total, frames, i))
    total, frames, i = max(results, key=lambda r: r[0])
    plan = chain_steps(frames)
    conf = []
    for t, step in enumerate(plan):
        lp = act_logp[t, skels[i].acts[t]]
        _, inner = step[:-1].split("(")
        args = [a.strip() for a in inner.split(",") if a.strip()]
        for k in range(2):
            lp += arg_logp[t, k, VI[args[k]] if k < len(args) else NONE]
        conf.append(float(np.exp(lp)))
    sc = np.array([r[0] for r in results])
    rel = float(1.0 / np.exp(sc - total).sum())
    return Decoded(frames, plan, conf, rel)


@lru_cache(maxsize=None)
def chain_types(n_frames: int) -> tuple[tuple[tuple[str, ...], ...], np.ndarray]:
    """Every allowed chain and its template index per frame (``len(TASKS)``: no template)."""
    chains = skeletons()
    idx = np.full((len(chains), n_frames), len(TASKS))
    for i, ch in enumerate(chains):
        idx[i, :len(ch)] = [TASKS.index(t) for t in ch]
    return chains, idx


def decode_frames(type_logp: np.ndarray, slot_logp: np.ndarray, top_k: int = 8) -> Decoded:
    """Frame-level version: ``type_logp`` (3, 8) over the templates + none, ``slot_logp``
    (3, 4, V) over the values of slots o, c, d, t -> best valid chain of templates."""
    from instruct2act.parser.model import SLOTS

    chains, idx = chain_types(type_logp.shape[0])
    scores = type_logp[np.arange(idx.shape[1]), idx].astype(np.float64).sum(1)   # (chains,)
    results = []
    for i in np.argsort(-scores)[:top_k]:
        total, frames, fconf = scores[i], [], []
        for f, task in enumerate(chains[i]):
            names, table = combos(task)
            score = np.zeros(len(table))
            for j, name in enumerate(names):
                score += slot_logp[f, SLOTS.index(name)][table[:, j]]
            c = int(np.argmax(score))
            total += score[c]
            frames.append(Frame(task, {n: VALUES[v] for n, v in zip(names, table[c])}))
            fconf.append(float(np.exp(type_logp[f, TASKS.index(task)] + score[c])))
        results.append((total, frames, fconf))
    total, frames, fconf = max(results, key=lambda r: r[0])
    frames, held = canonical(frames)
    fconf = [min(fconf[i] for i in h) for h in held]
    conf = [c for f, c in zip(frames, fconf) for _ in f.steps()]
    sc = np.array([r[0] for r in results])
    return Decoded(frames, chain_steps(frames), conf, float(1.0 / np.exp(sc - total).sum()))
