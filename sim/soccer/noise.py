"""The noise of one trial (SOC-7; paper §4.1): a table with one row of 12 uniform values per physics step.

The spec form, :func:`noise_table_spec`, draws the whole table at reset, as
SOC-7 states.  The env uses :class:`NoiseRows`, its fast twin: it hands
out the same rows, drawing them from the generator in chunks only as the
trial reaches them, and when the trial ends it advances the generator past
the rows it never drew.  The numbers, their order and the generator's state
afterwards are those of the whole table drawn at reset, bit for bit (the
property tests prove it): ``Generator.uniform`` consumes one 64-bit output
per value, so ``k`` values drawn in chunks equal ``k`` values drawn at once,
and ``bit_generator.advance(n)`` skips ``n`` outputs exactly.

Columns (SI-9): 0–7 the movement noise ``(vx, vy)`` of learner_0,
learner_1, the opponent and the ball; 8–9 the turn noise of learner_0 and
learner_1; 10–11 their kick noise.
"""

from __future__ import annotations

import numpy as np

from .config import SoccerConfig

__all__ = ["N_COLUMNS", "MOVE", "TURN", "KICK", "noise_bounds", "noise_table_spec", "NoiseRows"]

#: Values per row, and the first column of each kind of noise.
N_COLUMNS, MOVE, TURN, KICK = 12, 0, 8, 10

# Rows drawn at reset, and the largest chunk drawn later (chunks double).
_FIRST_CHUNK, _MAX_CHUNK = 16, 1024


def noise_bounds(config: SoccerConfig) -> np.ndarray:
    """The bound of each column: ``move_noise`` for the 8 movement columns, ``angle_noise`` for the 4 others."""
    return np.array([config.move_noise] * 8 + [config.angle_noise] * 4)


def noise_table_spec(rng: np.random.Generator, config: SoccerConfig) -> list[list[float]]:
    """The whole noise table of a trial, drawn at once (the spec form of SOC-7).

    Returns ``config.timeout_steps`` rows of :data:`N_COLUMNS` floats, each
    uniform in ``±bound`` of its column.
    """
    table = rng.uniform(-1.0, 1.0, size=(config.timeout_steps, N_COLUMNS)) * noise_bounds(config)
    return table.tolist()


class NoiseRows:
    """The rows of :func:`noise_table_spec`, drawn from ``rng`` in chunks as they are needed.

    Parameters
    ----------
    rng : numpy.random.Generator
        A generator over ``PCG64`` (what ``numpy.random.default_rng`` gives):
        :meth:`finish` uses ``bit_generator.advance``.
    config : SoccerConfig
    bounds : numpy.ndarray, optional
        :func:`noise_bounds` of ``config``, if the caller keeps it.

    Notes
    -----
    Nothing else may draw from ``rng`` between the construction and
    :meth:`finish`; the env owns its generator, so nothing does.
    """

    __slots__ = ("_rng", "_bounds", "_total", "_drawn", "rows")

    def __init__(self, rng: np.random.Generator, config: SoccerConfig, bounds: np.ndarray | None = None) -> None:
        self._rng = rng
        self._bounds = noise_bounds(config) if bounds is None else bounds
        self._total = config.timeout_steps
        self._drawn = 0
        #: the rows drawn so far; row ``k`` is the noise of physics step ``k``
        self.rows: list[list[float]] = []
        self.more(1)

    def more(self, step: int) -> list[list[float]]:
        """Draw rows until row ``step`` exists (or the table is complete); return :attr:`rows`."""
        while self._drawn <= step and self._drawn < self._total:
            n = min(max(_FIRST_CHUNK, min(self._drawn, _MAX_CHUNK)), self._total - self._drawn)
            chunk = self._rng.uniform(-1.0, 1.0, size=(n, N_COLUMNS)) * self._bounds
            self.rows.extend(chunk.tolist())
            self._drawn += n
        return self.rows

    def finish(self) -> None:
        """Advance the generator past the rows not drawn, as if the whole table had been."""
        left = self._total - self._drawn
        if left:
            # numpy's stubs give BitGenerator no advance(); the env's generator is a PCG64, which has it
            self._rng.bit_generator.advance(left * N_COLUMNS)  # type: ignore[attr-defined]
            self._drawn = self._total
