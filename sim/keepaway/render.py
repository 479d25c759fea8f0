"""Top views of the keepaway region, and a pygame window for ``render_mode="human"`` (KEEP-12)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from .config import KeepawayConfig

__all__ = ["render_frame", "write_gif", "HumanWindow"]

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


def write_gif(frames: list[np.ndarray], path: str | Path, fps: float = 10.0) -> None:
    """Write RGB frames as an animated GIF that loops."""
    images = [Image.fromarray(f) for f in frames]
    images[0].save(path, save_all=True, append_images=images[1:], duration=round(1000 / fps), loop=0)


class HumanWindow:
    """A pygame window showing frames in real time (pygame is imported only here; the ``sim`` extra)."""

    def __init__(self, shape: tuple[int, ...], fps: float) -> None:
        import pygame

        self._pygame = pygame
        pygame.init()
        self.screen = pygame.display.set_mode((shape[1], shape[0]))
        pygame.display.set_caption("xol keepaway")
        self.clock = pygame.time.Clock()
        self.fps = fps

    def show(self, frame: np.ndarray) -> None:
        """Show ``frame``, an ``(H, W, 3)`` array, and wait for the next frame's time."""
        pygame = self._pygame
        pygame.event.pump()
        surface = pygame.surfarray.make_surface(np.ascontiguousarray(frame.swapaxes(0, 1)))
        self.screen.blit(surface, (0, 0))
        pygame.display.flip()
        self.clock.tick(self.fps)

    def close(self) -> None:
        """Close the window."""
        self._pygame.display.quit()
