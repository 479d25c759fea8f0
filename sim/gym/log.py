"""What a training run leaves behind: one row per environment episode (GYM-5).

``outcomes[i]`` is how the environment's episode ``i`` ended:

- ``"reward"`` or ``"penalty"``: its last step was mapped to that outcome;
- ``"truncated"``: it was truncated (a time limit) with no outcome, and the
  agent's unfinished episode was discarded;
- ``"none"``: it terminated with no outcome (a Blackjack draw, a sparse
  task's zero-reward ending), and the agent's episode was discarded.

``returns[i]`` is the sum of the environment's rewards, ``steps[i]`` its
steps and ``penalties[i]`` how many agent episodes a penalty ended in it
(more than one where a penalty does not end the environment's episode, as
CliffWalking's cliff).
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

__all__ = ["TrainingLog", "ENDINGS", "COLUMNS"]

#: The values of :attr:`TrainingLog.outcomes`.
ENDINGS = ("reward", "penalty", "truncated", "none")
#: The CSV columns, in order.
COLUMNS = ("episode", "outcome", "return", "steps", "penalties")


@dataclass
class TrainingLog:
    """Per-episode record of :func:`~xol.sim.gym.train` (GYM-5).

    Attributes
    ----------
    outcomes : list of str
        One of :data:`ENDINGS` per environment episode.
    returns : list of float
        The sum of the environment's rewards in the episode.
    steps : list of int
        Environment steps in the episode.
    penalties : list of int
        Agent episodes ended by a penalty within the environment episode.
    seed : int or None
        The ``seed`` the environment was reset with.

    Examples
    --------
    >>> log = TrainingLog(
    ...     ["penalty", "reward", "reward", "truncated"], [-1.0, 1.0, 1.0, 0.0], [3, 5, 4, 9], [1, 0, 0, 0]
    ... )
    >>> log.success_rate(), log.success_rate(last=2)
    (0.5, 0.5)
    """

    outcomes: list[str] = field(default_factory=list)
    returns: list[float] = field(default_factory=list)
    steps: list[int] = field(default_factory=list)
    penalties: list[int] = field(default_factory=list)
    seed: int | None = None

    def __len__(self) -> int:
        return len(self.outcomes)

    def append(self, outcome: str, ret: float, steps: int, penalties: int) -> None:
        """Add one environment episode."""
        self.outcomes.append(outcome)
        self.returns.append(float(ret))
        self.steps.append(int(steps))
        self.penalties.append(int(penalties))

    def success_rate(self, last: int | None = None) -> float:
        """The fraction of the (last ``last``) episodes that ended in a reward; NaN for none."""
        outcomes = (
            self.outcomes if last is None else self.outcomes[len(self.outcomes) - min(last, len(self.outcomes)) :]
        )
        if not outcomes:
            return math.nan
        return sum(o == "reward" for o in outcomes) / len(outcomes)

    def rows(self) -> list[tuple]:
        """``(episode, outcome, return, steps, penalties)`` per episode, episodes counted from 0."""
        return list(zip(range(len(self)), self.outcomes, self.returns, self.steps, self.penalties))

    def write_csv(self, path: str | Path) -> Path:
        """Write :data:`COLUMNS` and one line per episode to ``path``; returns the path.

        Returns are written with ``repr``, so reading them back gives the same floats.
        """
        path = Path(path)
        with path.open("w", newline="", encoding="utf-8") as f:
            w = csv.writer(f)
            w.writerow(COLUMNS)
            for i, o, r, s, p in self.rows():
                w.writerow((i, o, repr(r), s, p))
        return path

    @classmethod
    def read_csv(cls, path: str | Path) -> TrainingLog:
        """The log :meth:`write_csv` wrote (without ``seed``, which the CSV does not hold)."""
        log = cls()
        with Path(path).open(newline="", encoding="utf-8") as f:
            for row in csv.DictReader(f):
                log.append(row["outcome"], float(row["return"]), int(row["steps"]), int(row["penalties"]))
        return log

    def moving_success(self, window: int) -> list[float]:
        """The success rate over the ``window`` episodes ending at each episode (fewer at the start)."""
        out, hits = [], 0
        for i, o in enumerate(self.outcomes):
            hits += o == "reward"
            if i >= window:
                hits -= self.outcomes[i - window] == "reward"
            out.append(hits / min(i + 1, window))
        return out

    def plot(self, ax=None, window: int | None = None, label: str | None = None):
        """The learning curve: the moving success rate against the episode, with matplotlib.

        Parameters
        ----------
        ax : matplotlib Axes, optional
            Where to draw; if omitted, a new ``matplotlib.figure.Figure`` (no
            pyplot state) with constrained layout, so the axis labels lie
            inside the saved image (GYM-13).
        window : int, optional
            Episodes per point; default ``max(1, len(self) // 20)``.

        Returns
        -------
        matplotlib.axes.Axes
            ``ax.figure.savefig("curve.png")`` saves it.
        """
        if ax is None:
            from matplotlib.figure import Figure

            ax = Figure(figsize=(6, 3.5), layout="constrained").subplots()
        window = max(1, len(self) // 20) if window is None else int(window)
        ax.plot(range(1, len(self) + 1), self.moving_success(window), label=label)
        ax.set_xlabel("episode")
        ax.set_ylabel(f"success rate (last {window})")
        ax.set_ylim(-0.02, 1.02)
        if label is not None:
            ax.legend()
        return ax
