"""PRJ on an episode (PRJ[episode]): penalty judgment with O(MN) memory.

PAPS and Improved PARP do not store every transition.  When an episode ends
in a penalty they run the PRJ fixpoint on that episode alone: its last rule
is penalised directly, only the transitions seen in the episode are used,
and at each state of the episode every rule the agent knows counts, with its
irrational flag and its current penalty status.  Paper §2.2 and §3.1; spec
``spec/core.md`` section *PRJ[episode]* (PRJE-*), interpretation I-4.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from .prj import _rule_set, penalty_states, prj
from .rules import Rule, check_episode

__all__ = ["prj_episode", "prj_episode_spec", "episode_transitions"]


def episode_transitions(episode: Sequence[Rule]) -> dict[Rule, set]:
    """The transitions seen in one episode: rule ``i`` leads to ``s_{i+1}`` (PRJE-2).

    Every rule of the episode is a key; the last rule's own final step leads
    to the outcome, not to a state, so it adds nothing.
    """
    T: dict[Rule, set] = {r: set() for r in episode}
    for i in range(len(episode) - 1):
        T[episode[i]].add(episode[i + 1][0])
    return T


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

    Examples
    --------
    ``za`` is penalised; ``y`` knows only ``ya``, so ``y`` is a penalty state and
    ``xa`` is judged too; ``x`` also knows ``xb``, so ``x`` is no penalty state
    and ``wa`` is not judged:

    >>> ep = [("w", "a"), ("x", "a"), ("y", "a"), ("z", "a")]
    >>> sorted(prj_episode(ep, known_rules={("x", "b"), *ep}))
    [('x', 'a'), ('y', 'a'), ('z', 'a')]
    """
    rules = check_episode(episode)
    known = _rule_set(known_rules, "PRJE-3")
    prior = _rule_set(penalty_rules, "PRJE-3")
    irr = _rule_set(irrational, "PRJE-3")
    episode_states = {s for s, _ in rules}
    # K_s for the episode's states only: O(M) per state, O(MN) in all.
    at_states = {r for r in known | prior | irr if r[0] in episode_states} | set(rules)
    T = episode_transitions(rules)
    # Known rules off the episode count at their state but lead nowhere here.
    graph = {r: set() for r in at_states} | T
    # The prior penalty rules are fixed marks that the episode's states see;
    # the worklist of `prj` then finds the rules this episode judges.
    judged = prj(graph, penalized={rules[-1]} | (prior & at_states), irrational=irr & at_states)
    ep_rules = set(rules)
    last = rules[-1]
    return frozenset(
        r for r in judged.rules if r in ep_rules and (r == last or T[r] & judged.states)
    )


def prj_episode_spec(
    episode: Sequence[Rule],
    known_rules: Iterable[Rule],
    penalty_rules: Iterable[Rule] = frozenset(),
    irrational: Iterable[Rule] = frozenset(),
) -> frozenset:
    """Spec form of :func:`prj_episode`: iterate PRJE-1..PRJE-3 to a fixpoint."""
    rules = check_episode(episode)
    prior, irr = _rule_set(penalty_rules, "PRJE-3"), _rule_set(irrational, "PRJE-3")
    known = _rule_set(known_rules, "PRJE-3") | prior | irr | set(rules)
    n = len(rules)
    judged: frozenset = frozenset()
    while True:
        states = penalty_states(known, judged | prior, irr)
        new = {rules[-1]} | {rules[i] for i in range(n - 1) if rules[i + 1][0] in states}
        if new == judged:
            return frozenset(judged)
        judged = frozenset(new)
