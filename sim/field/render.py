"""Showing frames of a field: animated GIFs and a pygame window, for every task on one (SOC-17, KEEP-12).

A task draws its own frames, ``(H, W, 3)`` uint8 arrays (the soccer pass
task's top view like the paper's Fig. 4, keepaway's region); this module
only writes or shows them.  pygame is imported only when a window opens
(the ``sim`` extra).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image

__all__ = ["write_gif", "HumanWindow"]


def write_gif(frames: list[np.ndarray], path: str | Path, fps: float) -> None:
    """Write RGB frames as an animated GIF that loops, ``fps`` frames a second."""
    images = [Image.fromarray(f) for f in frames]
    images[0].save(path, save_all=True, append_images=images[1:], duration=round(1000 / fps), loop=0)


class HumanWindow:
    """A pygame window that shows frames at real time, for ``render_mode="human"``.

    Parameters
    ----------
    shape : tuple
        ``(height, width, 3)`` of the frames.
    fps : float
        Frames per second of simulated time; :meth:`show` waits so that
        frames are shown no faster (pygame's clock; the display may drop
        frames it cannot draw that fast).
    caption : str
        The window's title.

    Notes
    -----
    Needs pygame (the ``sim`` extra).  With ``SDL_VIDEODRIVER=dummy`` it
    runs without a display, as the tests do.
    """

    def __init__(self, shape: tuple[int, ...], fps: float, caption: str = "xol") -> None:
        import pygame

        self._pygame = pygame
        pygame.init()
        pygame.display.init()
        self.screen = pygame.display.set_mode((shape[1], shape[0]))
        pygame.display.set_caption(caption)
        self.clock = pygame.time.Clock()
        self.fps = fps

    def show(self, frame: np.ndarray) -> None:
        """Draw ``frame`` (an ``(H, W, 3)`` uint8 array), keep the window responsive, wait for the next frame's time."""
        pygame = self._pygame
        pygame.event.pump()
        surface = pygame.surfarray.make_surface(np.ascontiguousarray(frame.swapaxes(0, 1)))
        self.screen.blit(surface, (0, 0))
        pygame.display.flip()
        self.clock.tick(self.fps)

    def close(self) -> None:
        """Close the window."""
        self._pygame.display.quit()
