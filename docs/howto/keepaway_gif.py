"""Draw docs/_static/keepaway.gif: one 3 vs 2 episode of the hand-coded keepers, every cycle a frame.

``python docs/howto/keepaway_gif.py`` resets :class:`xol.sim.keepaway.Game`
with seed 7, lets the hand-coded policy (KEEP-11) decide, draws every cycle
with :func:`~xol.sim.keepaway.render.render_frame` (the env's ``rgb_array``
frame) and writes them at the simulator's 10 cycles a second, small enough
to stay well under 1 MB.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from xol.sim.field.render import write_gif
from xol.sim.keepaway import Game, KeepawayConfig, hand_coded
from xol.sim.keepaway.render import render_frame

OUT = Path(__file__).resolve().parents[1] / "_static" / "keepaway.gif"


def main(seed: int = 7, scale: float = 14.0) -> tuple[Path, int, str]:
    cfg = KeepawayConfig()
    game = Game(cfg)
    game.reset(np.random.default_rng(seed))
    frames = []
    while game.outcome is None:
        frames.append(render_frame(game, cfg, scale=scale))
        action = hand_coded(game.state()[0], None) if game.holder is not None else None
        game.cycle(action)
    frames.append(render_frame(game, cfg, scale=scale))
    write_gif(frames, OUT, fps=1.0 / cfg.cycle)
    return OUT, game.cycles, game.outcome


if __name__ == "__main__":
    seed = int(sys.argv[1]) if len(sys.argv) > 1 else 7
    print(*main(seed))
