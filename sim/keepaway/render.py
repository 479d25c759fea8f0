"""Top views of the keepaway region (KEEP-12).

The GIF writer and the pygame window of ``render_mode="human"`` are the field's
(:mod:`xol.sim.field.render`), shared with the soccer pass task.
"""

from __future__ import annotations

import numpy as np
from PIL import Image, ImageDraw

from .config import KeepawayConfig

__all__ = ["render_frame"]

GRASS, LINE, KEEPER, TAKER, BALL, REACH = (
    (40, 110, 60),
    (235, 235, 235),
    (40, 90, 220),
    (210, 50, 50),
    (250, 250, 250),
    (90, 150, 100),
)


def render_frame(game, config: KeepawayConfig, scale: float = 16.0, margin: float = 2.0) -> np.ndarray:
    """The region seen from above, as an ``(H, W, 3)`` uint8 array: keepers blue, takers red, the ball white,
    the holder's kickable circle drawn."""
    L, W = config.length, config.width
    width, height = round((L + 2 * margin) * scale), round((W + 2 * margin) * scale)
    image = Image.new("RGB", (width, height), GRASS)
    draw = ImageDraw.Draw(image)

    def px(x: float, y: float) -> tuple[float, float]:
        return ((x + L / 2 + margin) * scale, (W / 2 + margin - y) * scale)

    draw.rectangle((*px(-L / 2, W / 2), *px(L / 2, -W / 2)), outline=LINE, width=2)
    K = config.n_keepers
    for i, (x, y) in enumerate(game.pos):
        r = config.player_radius * scale
        cx, cy = px(x, y)
        if i == game.holder:
            q = config.kickable_distance * scale
            draw.ellipse((cx - q, cy - q, cx + q, cy + q), outline=REACH, width=1)
        draw.ellipse((cx - r, cy - r, cx + r, cy + r), fill=KEEPER if i < K else TAKER)
    bx, by = px(*game.ball)
    b = max(2.0, 0.085 * 2 * scale)
    draw.ellipse((bx - b, by - b, bx + b, by + b), fill=BALL)
    return np.asarray(image)
