"""PRJ on an episode (PRJ[episode]): penalty judgment with O(MN) memory.

PAPS and Improved PARP do not store every transition.  When an episode ends
in a penalty they run the PRJ fixpoint on that episode alone: its last rule
is penalised directly, only the transitions seen in the episode are used,
and at each state of the episode every rule the agent knows counts, with its
irrational flag and its current penalty status.  Paper §2.2 and §3.1; spec
``spec/core.md`` section *PRJ[episode]* (PRJE-*), interpretation I-4.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable, Sequence
from itertools import chain

from .prj import _rule_set, penalty_states
from .rules import Rule, check_episode

__all__ = ["prj_episode", "prj_episode_spec", "episode_transitions"]


def episode_transitions(episode: Sequence[Rule]) -> dict[Rule, set]:
    """The transitions seen in one episode: rule ``i`` leads to ``s_{i+1}`` (PRJE-2).

    Every rule of the episode is a key; the last rule's own final step leads
    to the outcome, not to a state, so it adds nothing.

    Raises
    ------
    SpecError
        EPI-1/EPI-2 and the rule clauses for a malformed episode.

    >>> episode_transitions([("x", "a"), ("y", "a"), ("x", "a")])
    {('x', 'a'): {'y'}, ('y', 'a'): {'x'}}
    """
    rules = check_episode(episode)
    T: dict[Rule, set] = {r: set() for r in rules}
    for i in range(len(rules) - 1):
        T[rules[i]].add(rules[i + 1][0])
    return T


def episode_inputs(
    episode: Sequence[Rule],
    known_rules: Iterable[Rule],
    penalty_rules: Iterable[Rule],
    irrational: Iterable[Rule],
) -> tuple[tuple[Rule, ...], frozenset, frozenset, frozenset]:
    """Check the arguments of a PRJ[episode] function (PRJE-3); return ``(rules, known, prior, irrational)``.

    ``rules`` is the episode as a tuple of rules (:func:`~xol.rules.check_episode`);
    the other three are the rule sets, each checked to hold rules only.
    """
    rules = check_episode(episode)
    known = _rule_set(known_rules, "PRJE-3")
    return rules, known, _rule_set(penalty_rules, "PRJE-3"), _rule_set(irrational, "PRJE-3")


def prj_episode(
    episode: Sequence[Rule],
    known_rules: Iterable[Rule],
    penalty_rules: Iterable[Rule] = frozenset(),
    irrational: Iterable[Rule] = frozenset(),
) -> frozenset:
    """The rules of a penalty-ended episode that PRJ[episode] judges penalty rules.

    The fixpoint of PRJ (PRJ-2) restricted to the episode (PRJE-1..PRJE-4):

    * the last rule is a penalty rule (PRJE-1);
    * a rule of the episode is a penalty rule if, somewhere in the episode,
      the state that follows it is a penalty state (PRJE-2);
    * a state is a penalty state if every rule known there (``known_rules``
      plus the episode's own) is judged in this run, already in
      ``penalty_rules``, or in ``irrational`` (PRJE-3).

    Parameters
    ----------
    episode : sequence of (state, action)
        A penalty-ended episode; must not be empty.
    known_rules : collection of rules
        Every rule the agent knows (its O(MN) table).
    penalty_rules : collection of rules, optional
        The rules that are penalty rules now (for Improved PARP, PL > gamma).
    irrational : collection of rules, optional
        The rules known to be irrational.

    Returns
    -------
    frozenset of rules
        Rules of the episode judged penalty rules in this run (PRJE-4).  A rule
        in ``penalty_rules`` is in the result only if this episode judges it.

    Notes
    -----
    The worklist of :func:`~xol.prj.prj` (per-state counters of *live*
    rules: known, not irrational, not penalty), run on the episode's own
    positions: the positions that each state follows are indexed once, so
    time and memory are linear in the episode plus the known rules, and no
    container is made per rule (PRJE-5).

    Examples
    --------
    ``za`` is penalised; ``y`` knows only ``ya``, so ``y`` is a penalty state and
    ``xa`` is judged too; ``x`` also knows ``xb``, so ``x`` is no penalty state
    and ``wa`` is not judged:

    >>> ep = [("w", "a"), ("x", "a"), ("y", "a"), ("z", "a")]
    >>> sorted(prj_episode(ep, known_rules={("x", "b"), *ep}))
    [('x', 'a'), ('y', 'a'), ('z', 'a')]
    """
    rules, known, prior, irr = episode_inputs(episode, known_rules, penalty_rules, irrational)
    last = rules[-1]
    # follows[s]: the positions i < n-1 whose following state s_{i+1} is s
    # (PRJE-2), as one int per state and a list only for repeated states.
    first: dict = {}
    more: dict = {}
    for i in range(len(rules) - 1):
        s2 = rules[i + 1][0]
        if s2 in first:
            more.setdefault(s2, []).append(i)
        else:
            first[s2] = i
    # live[s]: rules known at an episode state s (K_s, PRJE-3) that are
    # neither irrational nor a penalty rule yet.
    live = dict.fromkeys((s for s, _ in rules), 0)
    penalty = set()
    for r in chain(rules, known, prior, irr):
        s = r[0]
        if s in live and r not in penalty:
            penalty.add(r)  # `penalty` doubles as "counted" until reset below
            live[s] += r not in irr and r not in prior
    penalty = set(prior)
    judged = {last}
    queue: deque = deque()

    def mark(r: Rule) -> None:
        if r in penalty:
            return
        penalty.add(r)
        if r not in irr:
            live[r[0]] -= 1
            if live[r[0]] == 0:
                queue.append(r[0])

    mark(last)  # PRJE-1
    queue.extend(s for s, k in live.items() if k == 0)
    done: set = set()
    while queue:
        s = queue.popleft()
        if s in done:
            continue
        done.add(s)  # s is a penalty state (PRJE-3)
        if s in first:
            for i in (first[s], *more.get(s, ())):
                judged.add(rules[i])  # PRJE-2: rule i leads to the penalty state s
                mark(rules[i])
    return frozenset(judged)


def prj_episode_spec(
    episode: Sequence[Rule],
    known_rules: Iterable[Rule],
    penalty_rules: Iterable[Rule] = frozenset(),
    irrational: Iterable[Rule] = frozenset(),
) -> frozenset:
    """Spec form of :func:`prj_episode`: iterate PRJE-1..PRJE-3 to a fixpoint."""
    rules, known, prior, irr = episode_inputs(episode, known_rules, penalty_rules, irrational)
    known = known | prior | irr | set(rules)
    n = len(rules)
    judged: frozenset = frozenset()
    while True:
        states = penalty_states(known, judged | prior, irr)
        new = {rules[-1]} | {rules[i] for i in range(n - 1) if rules[i + 1][0] in states}
        if new == judged:
            return frozenset(judged)
        judged = frozenset(new)
