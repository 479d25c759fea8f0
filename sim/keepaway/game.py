"""One keepaway episode, cycle by cycle: the referee, the fixed policies and the physics (KEEP-3 … KEEP-10).

A cycle, from the positions sensed at its start:

1. the referee judges (:func:`~xol.sim.keepaway.referee.judge`);
2. if the episode goes on, the keeper closest to the ball, if the ball is
   within its ``kickable_distance``, *holds the ball* and is the decision
   point (KEEP-7) — unless it passed on the cycle before, when it follows
   through with the same pass, as the framework does;
3. every player acts: the holder's HoldBall or PassBall(k); the other
   keepers by the framework's fixed policy (KEEP-8, KEEP-9); the takers by
   theirs (KEEP-9);
4. the kicks of the cycle are averaged (KEEP-7), noise is applied
   (KEEP-10), and the field advances one cycle.

:meth:`Game.advance` runs cycles until a decision is due or the episode ends.
"""

from __future__ import annotations

import math

import numpy as np

from xol.sim.field import Field, FieldConfig, LeanField

from . import skills
from .config import KeepawayConfig
from .referee import judge, start_positions
from .state import order_by_distance, state_variables

__all__ = ["Game", "HOLD"]

#: The action HoldBall; ``k >= 1`` is PassBall(k), a pass to the k-th closest teammate (KEEP-7).
HOLD = 0
#: Noise values drawn per cycle: (vx, vy) per player, the ball's (vx, vy), and (x, y) per kick
#: (at most one per player).
_CHUNK = 256
#: Noise rows made Python floats at once.
_ROWS = 16

XY = tuple[float, float]


class Game:
    """The state and the rules of one keepaway episode; built anew by :meth:`reset`.

    Attributes
    ----------
    cycles : int
        Cycles simulated since the reset.
    outcome : str or None
        ``"taken"`` or ``"out"`` once the episode has ended.
    holder : int or None
        The keeper whose decision is due, or None.
    """

    def __init__(self, config: KeepawayConfig) -> None:
        self.config = config
        self.n = config.n_keepers + config.n_takers
        self._field_config = FieldConfig(
            player_radius=config.player_radius,
            player_mass=config.player_mass,
            drive_max_force=config.player_mass * config.player_accel,
            damping=config.ball_decay ** (1.0 / config.cycle),
            collision_slop=config.collision_slop,
            iterations=config.solver_iterations,
        )
        self._open_spots = skills.OpenSpots(config, self.n)
        self._factors = skills.path_factors(config)
        self._width = 2 * self.n + 2 + 2 * self.n
        #: The pymunk field of the episode under way; None before the first reset.
        self.field: Field | None = None
        self.cycles = 0
        self.outcome: str | None = None
        self.holder: int | None = None
        self.count = 0

    # --- episode -------------------------------------------------------------------
    def reset(self, rng: np.random.Generator) -> None:
        """Place the players as the referee does (KEEP-5), in a new field, and run to the first decision."""
        cfg = self.config
        self._rng = rng
        keepers, takers, ball = start_positions(rng, cfg)
        if self.field is not None:
            self.field.close()  # the last episode's, emptied before it goes (KEEP-3)
        # the lean build: the control bodies and joints as bare Chipmunk objects, the same simulation bit for bit
        self.field = LeanField(self._field_config, keepers + takers, ball)
        self._noise = np.empty((0, self._width))
        self._row = 0
        self.cycles = 0
        self.count = 0
        self.outcome = None
        self.holder = None
        self._last_pass: tuple[int, int, int] | None = None  # (keeper, cycle, action)
        self._sense()
        self.advance(None)

    def _noise_row(self) -> list[float]:
        # a chunk of _CHUNK rows is drawn at once, and made Python floats _ROWS rows at a time (an episode uses
        # few of them: the rest are drawn, as the generator's stream has it, but never converted)
        r = self._row
        if r >= len(self._noise):
            self._noise = self._rng.uniform(-1.0, 1.0, size=(_CHUNK, self._width))
            r = 0
        if r % _ROWS == 0:
            self._rows = self._noise[r : r + _ROWS].tolist()
        self._row = r + 1
        return self._rows[r % _ROWS]

    def _sense(self) -> None:
        """Read the field, judge (KEEP-4) and find the decision that is due (KEEP-7)."""
        cfg = self.config
        assert self.field is not None
        xs, ys, vxs, vys, ball, bv = self.field.state()
        K = cfg.n_keepers
        self.pos = list(zip(xs, ys))
        self.vel = list(zip(vxs, vys))
        self.ball, self.ball_v = ball, bv
        keepers, takers = self.pos[:K], self.pos[K:]
        self.outcome, self.count = judge(ball, keepers, takers, self.count, cfg)
        self.holder = None
        self._follow = None
        if self.outcome is not None:
            return
        bx, by = ball
        self._k_dist = dists = [math.hypot(x - bx, y - by) for x, y in keepers]  # the cycle's too
        h = dists.index(min(dists))  # ties by index
        if dists[h] < cfg.kickable_distance:
            last = self._last_pass
            if last is not None and last[0] == h and last[1] == self.cycles - 1:
                self._follow = (h, last[2])
            else:
                self.holder = h

    def state(self) -> tuple[list[float], list[int]]:
        """The state variables with the current holder (or the keeper closest to the ball) as K1 (KEEP-6)."""
        K = self.config.n_keepers
        h = self.holder
        if h is None:
            bx, by = self.ball
            h = min(range(K), key=lambda i: (math.hypot(self.pos[i][0] - bx, self.pos[i][1] - by), i))
        return state_variables(h, self.pos[:K], self.pos[K:])

    def advance(self, action: int | None) -> None:
        """Apply ``action`` of the holder (if a decision is due) and run cycles to the next decision or end."""
        while self.outcome is None:
            if self.holder is not None:
                if action is None:
                    return
                self.cycle(action)
                action = None
            else:
                self.cycle()

    def cycle(self, action: int | None = None) -> None:
        """Run one cycle: the holder's ``action`` if a decision is due (else ignored), then sense (KEEP-4, KEEP-7).

        For drawing every cycle of an episode; :meth:`advance` runs cycles to the next decision.
        """
        if self.outcome is not None:
            return
        if self.holder is not None:
            if action is None:
                raise ValueError("a decision is due: cycle() needs the holder's action")
            decision: tuple[int, int] | None = (self.holder, int(action))
        else:
            decision = self._follow
        self._cycle(decision)
        self._sense()

    # --- one cycle ----------------------------------------------------------------------
    def _cycle(self, decision: tuple[int, int] | None) -> None:
        cfg = self.config
        field = self.field
        assert field is not None
        K, n = cfg.n_keepers, self.n
        pos, vel, ball, bv = self.pos, self.vel, self.ball, self.ball_v
        keepers, takers = pos[:K], pos[K:]
        noise = self._noise_row()
        commands: list[XY] = [(0.0, 0.0)] * n
        kicks: list[XY] = []
        reach = cfg.kickable_distance

        # keepers (KEEP-7, KEEP-8)
        holder = decision[0] if decision is not None else None
        if decision is not None:
            h, a = decision
            if a == HOLD:
                me = skills.coast(keepers[h], vel[h], cfg)
                target = skills.hold_target(me, takers, vel[K:], ball, cfg.keeper_hold_distance, cfg)
                kicks.append(skills.kick_velocity(ball, target, cfg))
            else:
                order = order_by_distance(keepers, keepers[h])
                if order[0] != h:
                    order.remove(h)
                    order.insert(0, h)
                kicks.append(skills.pass_velocity(ball, keepers[order[a]], cfg))
                self._last_pass = (h, self.cycles, a)
        # the keepers race to the ball (the fastest, ties by index, is the last with a value); every taker's reach
        self._intercepts = skills.intercepts(pos, ball, bv, cfg, self._factors, race=K)
        kc = self._intercepts[0]
        first = K - 1
        while kc[first] is None:
            first -= 1
        point = self._intercepts[1][first]
        assert point is not None
        getting_open = [i for i in range(K) if i != first and i != holder]
        if first != holder:
            if self._k_dist[first] >= reach:
                commands[first] = skills.move_velocity(keepers[first], point, cfg)
        if getting_open:
            spots = self._open_spots(getting_open, pos, takers, point)
            hyp, buffer = math.hypot, cfg.get_open_buffer
            for i, spot in zip(getting_open, spots):
                if hyp(spot[0] - keepers[i][0], spot[1] - keepers[i][1]) >= buffer:
                    commands[i] = skills.move_velocity(keepers[i], spot, cfg)
        self._first = first

        # takers (KEEP-9)
        self._takers(commands, kicks, keepers, takers, ball, bv)

        # the kicks of the cycle are averaged, each within the kick's limit and with its noise (KEEP-10)
        vx, vy = bv
        col = 2 * n + 2
        share = 1.0 / len(kicks) if kicks else 0.0
        for kx, ky in kicks:
            dx, dy = kx - bv[0], ky - bv[1]
            size = math.hypot(dx, dy)
            if size > cfg.kick_speed_max:
                dx, dy = dx / size * cfg.kick_speed_max, dy / size * cfg.kick_speed_max
                size = cfg.kick_speed_max
            r = cfg.kick_rand * size
            vx += (dx + r * noise[col]) * share
            vy += (dy + r * noise[col + 1]) * share
            col += 2
        speed = math.hypot(vx, vy)
        if speed > cfg.ball_speed_max:
            vx, vy = vx / speed * cfg.ball_speed_max, vy / speed * cfg.ball_speed_max
            speed = cfg.ball_speed_max
        r = cfg.ball_rand * speed
        field.set_ball_velocity(vx + r * noise[2 * n], vy + r * noise[2 * n + 1])
        pr, hyp, drive = cfg.player_rand, math.hypot, field.drive
        for i, (cx, cy) in enumerate(commands):
            r = pr * hyp(cx, cy)
            drive(i, cx + r * noise[2 * i], cy + r * noise[2 * i + 1])
        field.step(cfg.cycle, cfg.substeps)
        self.cycles += 1

    def _takers(self, commands, kicks, keepers, takers, ball, bv) -> None:
        """The takers' hand-coded policy (framework ``KeepawayPlayer::taker``; KEEP-9)."""
        cfg = self.config
        K = cfg.n_keepers
        bx, by = ball
        reach = cfg.kickable_distance
        t_dist = [math.hypot(x - bx, y - by) for x, y in takers]
        t_order = sorted(range(len(takers)), key=t_dist.__getitem__)  # a stable sort: ties by index
        closest_keeper = min(self._k_dist)
        with_ball = None
        for rank, j in enumerate(t_order):
            me = takers[j]
            if rank == 0 and t_dist[j] < reach:
                # the closest taker with the ball kickable keeps it
                me = skills.coast(me, self.vel[K + j], cfg)
                target = skills.hold_target(me, keepers, self.vel[:K], ball, cfg.taker_hold_distance, cfg)
                kicks.append(skills.kick_velocity(ball, target, cfg))
                continue
            if rank >= 2:
                if with_ball is None:
                    with_ball = self._first
                commands[K + j] = skills.move_velocity(me, self._mark(with_ball, keepers, takers, ball), cfg)
                continue
            # a teammate has it: leave it to him
            other = t_order[0] if rank else None
            if other is not None and t_dist[other] < reach and t_dist[other] <= closest_keeper:
                continue
            point = self._intercepts[1][K + j]  # a taker's reach: never None (no race)
            assert point is not None
            commands[K + j] = skills.move_velocity(me, point, cfg)

    def _mark(self, with_ball: int, keepers, takers, ball) -> XY:
        """The spot of a taker beyond the second: mark the most open keeper (framework ``markMostOpenOpponent``).

        The keeper other than ``with_ball`` with the fewest takers in the
        cone from ``with_ball`` to it (ties by index), marked from
        ``mark_distance`` toward the ball.
        """
        cfg = self.config
        start = keepers[with_ball]
        sx, sy = start
        lanes, w2 = skills._lanes_from(start, takers), cfg.cone_width * cfg.cone_width  # one a taker
        best, fewest = None, None
        for i, k in enumerate(keepers):
            if i == with_ball:
                continue
            count = sum(not skills._lane_open_to(k[0] - sx, k[1] - sy, [lane], w2) for lane in lanes)
            if fewest is None or count < fewest:
                best, fewest = i, count
        assert best is not None
        return skills.mark_target(keepers[best], ball, cfg)
