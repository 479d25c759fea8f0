"""The overhead camera's view of the simulator (VIS-1, VIS-2; paper §5.3, Fig. 15).

Rendered RGB frames with seeded pixel noise and lighting.

The camera looks straight down on the field: a green field inside white
walls, black round robot bodies, each carrying its two Table 1 markers, and
an orange ball, in the colours of :data:`~xol.sim.vision.colours.RENDER_COLOURS`.
The image covers the field and its walls at one scale in both axes, centred;
the bands left over are a dark grey that no Table 2 box holds.

Markers (interpretation VI-2): two equal discs on the robot's heading axis,
the *centre marker* at ``-marker_offset * r`` behind the robot's centre and
the *outside marker* at ``+marker_offset * r`` ahead of it, so that the
centre of gravity of the two markers is the robot's centre (Fig. 13a) and
the direction from the centre marker to the outside marker is its heading
(Fig. 14, Eq. 2).

Image coordinates: ``u`` to the right, ``v`` *down*, in pixels, the pixel in
row ``i`` and column ``j`` covering ``[j, j+1) x [i, i+1)``.  Field
coordinates: ``x`` right, ``y`` *up*, in metres (spec/soccer.md).

Glossary: ``s`` pixels per metre, ``(cu, cv)`` the image point of the field
origin, ``r`` robot radius.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from xol.errors import ConfigError, check_whole
from xol.sim.soccer.config import SoccerConfig
from xol.sim.soccer.geometry import Poses

from .colours import RENDER_COLOURS
from .markers import ROBOTS

__all__ = ["CameraConfig", "Camera", "NOISE_LEVELS", "camera_config", "OUTSIDE"]

#: Colour of the image outside the walls (no Table 2 box holds it).
OUTSIDE = (40, 40, 40)

# standard deviation of a + b - 255 for independent uniform bytes a, b
_TRIANGLE_SD = math.sqrt(2 * (256**2 - 1) / 12)

#: The named noise levels: ``{name: (pixel_noise, lighting)}`` (VIS-2).
NOISE_LEVELS = {"none": (0.0, 0.0), "low": (3.0, 0.05), "high": (6.0, 0.10)}


@dataclass(frozen=True)
class CameraConfig:
    """What the camera sees and how noisily (VIS-1, VIS-2).

    Attributes
    ----------
    width, height : int
        Resolution in pixels; default 640 x 480 (VIS-1).
    pixel_noise : float
        Standard deviation, in 8-bit levels, of the noise added to every
        channel of every pixel, independently (VIS-2).  The noise is the sum
        of two independent uniform variables (a triangular distribution),
        scaled: zero-mean, bounded at ``±2.45 σ``, close to Gaussian, and
        several times cheaper to draw than normal variates.  Default 0.
    lighting : float
        Largest relative change of brightness: each frame's gain is
        ``1 + lighting * U(-1, 1)``, times a linear gradient
        ``1 + s * (cos φ * x + sin φ * y)`` over image coordinates ``x, y``
        scaled to [-1, 1], with ``φ`` uniform and ``s = lighting * U(0, 1)``
        (so at most ``±√2 s`` in a corner) (VIS-2).  In [0, 0.5).  Default 0.
    marker_radius : float
        Radius of each marker disc, as a fraction of the robot radius.
    marker_offset : float
        Distance of each marker's centre from the robot's centre, as a
        fraction of the robot radius (interpretation VI-2).

    Raises
    ------
    ConfigError
        ``VIS-1`` for a resolution that is not a positive integer, ``VIS-2``
        for a noise level out of range, ``VIS-1`` for markers that overlap or
        leave the robot's body.
    """

    width: int = 640
    height: int = 480
    pixel_noise: float = 0.0
    lighting: float = 0.0
    marker_radius: float = 0.25
    marker_offset: float = 0.4

    def __post_init__(self) -> None:
        for name in ("width", "height"):
            check_whole(getattr(self, name), "VIS-1", f"{name} in pixels", low=16, high=8192, error=ConfigError)
        for name, top in (("pixel_noise", 255.0), ("lighting", 0.5)):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not 0.0 <= v < top:
                raise ConfigError("VIS-2", f"{name} must be a number in [0, {top})", v)
        m, d = self.marker_radius, self.marker_offset
        if not (0 < m and m < d and d + m <= 1.0):
            raise ConfigError(
                "VIS-1",
                "markers must be disjoint discs inside the body: 0 < radius < offset, offset + radius <= 1",
                (m, d),
            )


def camera_config(noise: str | CameraConfig = "none", **overrides) -> CameraConfig:
    """A :class:`CameraConfig` at a named noise level of :data:`NOISE_LEVELS`, or ``noise`` itself (VIS-2).

    Raises
    ------
    ConfigError
        ``VIS-2`` for an unknown level name; ``VIS-1`` for an unknown field.
    """
    if isinstance(noise, CameraConfig):
        base = {f: getattr(noise, f) for f in CameraConfig.__dataclass_fields__}
    elif isinstance(noise, str) and noise in NOISE_LEVELS:
        base = dict(zip(("pixel_noise", "lighting"), NOISE_LEVELS[noise]))
    else:
        raise ConfigError("VIS-2", f"noise must be a CameraConfig or one of {sorted(NOISE_LEVELS)}", noise)
    unknown = set(overrides) - set(CameraConfig.__dataclass_fields__)
    if unknown:
        raise ConfigError("VIS-1", "unknown camera config key", sorted(unknown))
    return CameraConfig(**{**base, **overrides})


class Camera:
    """The overhead camera over one field: geometry and rendering (VIS-1, VIS-2).

    Parameters
    ----------
    config : SoccerConfig, optional
        The field; the defaults if omitted.
    camera : CameraConfig, optional

    Attributes
    ----------
    scale : float
        Pixels per metre, the same along both axes.
    marker_px : float
        Radius of a marker in pixels.
    """

    def __init__(self, config: SoccerConfig | None = None, camera: CameraConfig | None = None) -> None:
        self.config = config if config is not None else SoccerConfig()
        self.camera = camera if camera is not None else CameraConfig()
        cfg, cam = self.config, self.camera
        w = cfg.wall_thickness
        self.scale = min(cam.width / (cfg.field_length + 2 * w), cam.height / (cfg.field_width + 2 * w))
        self.cu, self.cv = cam.width / 2.0, cam.height / 2.0
        self.marker_px = cam.marker_radius * cfg.robot_radius * self.scale
        self._background = self._draw_background()
        # pixel-centre coordinates scaled to [-1, 1], for the lighting gradient
        self._ux = ((np.arange(cam.width, dtype=np.float32) + 0.5) - self.cu) / self.cu
        self._uy = ((np.arange(cam.height, dtype=np.float32) + 0.5) - self.cv) / self.cv

    # --- geometry ---------------------------------------------------------------
    def to_image(self, x: float, y: float) -> tuple[float, float]:
        """Image point ``(u, v)`` of the field point ``(x, y)``: v grows downward."""
        return self.cu + self.scale * x, self.cv - self.scale * y

    def to_field(self, u, v):
        """Field point ``(x, y)`` of the image point ``(u, v)``; the inverse of :meth:`to_image`."""
        return (u - self.cu) / self.scale, (self.cv - v) / self.scale

    def marker_centres(self, pose: tuple[float, float, float]) -> tuple[tuple[float, float], tuple[float, float]]:
        """Field points of the centre and outside markers of a robot at ``pose`` (interpretation VI-2)."""
        x, y, theta = pose
        d = self.camera.marker_offset * self.config.robot_radius
        c, s = math.cos(theta), math.sin(theta)
        return (x - d * c, y - d * s), (x + d * c, y + d * s)

    # --- drawing ------------------------------------------------------------------
    def _draw_background(self) -> np.ndarray:
        cfg, cam = self.config, self.camera
        image = np.empty((cam.height, cam.width, 3), dtype=np.uint8)
        image[:] = OUTSIDE
        w = cfg.wall_thickness
        half_l, half_w = cfg.field_length / 2, cfg.field_width / 2
        self._fill_rect(image, -half_l - w, half_l + w, -half_w - w, half_w + w, RENDER_COLOURS["wall"])
        self._fill_rect(image, -half_l, half_l, -half_w, half_w, RENDER_COLOURS["field"])
        return image

    def _fill_rect(self, image, x0, x1, y0, y1, colour) -> None:
        # pixels whose centres lie inside the rectangle
        u0, v1 = self.to_image(x0, y0)
        u1, v0 = self.to_image(x1, y1)
        j0, j1 = max(0, math.ceil(u0 - 0.5)), min(image.shape[1], math.floor(u1 - 0.5) + 1)
        i0, i1 = max(0, math.ceil(v0 - 0.5)), min(image.shape[0], math.floor(v1 - 0.5) + 1)
        image[i0:i1, j0:j1] = colour

    def _disc(self, image: np.ndarray, x: float, y: float, radius: float, colour) -> None:
        """Paint the pixels whose centres lie within ``radius`` metres of ``(x, y)``."""
        u, v = self.to_image(x, y)
        rp = radius * self.scale
        j0, j1 = max(0, math.floor(u - rp)), min(image.shape[1], math.ceil(u + rp) + 1)
        i0, i1 = max(0, math.floor(v - rp)), min(image.shape[0], math.ceil(v + rp) + 1)
        if j0 >= j1 or i0 >= i1:
            return
        jj = np.arange(j0, j1) + 0.5 - u
        ii = np.arange(i0, i1) + 0.5 - v
        inside = ii[:, None] ** 2 + jj[None, :] ** 2 <= rp * rp
        image[i0:i1, j0:j1][inside] = colour

    def clean_frame(self, poses: Poses) -> np.ndarray:
        """The noiseless frame of ``poses``: ``(height, width, 3)`` uint8 (VIS-1)."""
        image = self._background.copy()
        cfg, m = self.config, self.camera.marker_radius * self.config.robot_radius
        for robot in ROBOTS:
            pose = getattr(poses, robot.body)
            self._disc(image, pose[0], pose[1], cfg.robot_radius, RENDER_COLOURS["robot"])
            centre, outside = self.marker_centres(pose)
            self._disc(image, *centre, m, RENDER_COLOURS[robot.centre])
            self._disc(image, *outside, m, RENDER_COLOURS[robot.outside])
        self._disc(image, *poses.ball, cfg.ball_radius, RENDER_COLOURS["ball"])
        return image

    def render(self, poses: Poses, rng: np.random.Generator | None = None) -> np.ndarray:
        """The camera's frame of ``poses``, with this camera's lighting and pixel noise (VIS-1, VIS-2).

        Parameters
        ----------
        poses : Poses
            True poses, from ``SoccerPassEnv.poses()``.
        rng : numpy.random.Generator, optional
            The only source of noise; needed unless both noise levels are 0.
            Draws, in this order: gain, gradient direction, gradient
            strength (if ``lighting``), then ``2 * height * width * 3``
            bytes of pixel noise (if ``pixel_noise``).

        Returns
        -------
        numpy.ndarray
            ``(height, width, 3)`` uint8.
        """
        image = self.clean_frame(poses)
        cam = self.camera
        if cam.pixel_noise == 0 and cam.lighting == 0:
            return image
        if rng is None:
            raise ConfigError("VIS-2", "a noisy camera needs a numpy.random.Generator", rng)
        out = image.astype(np.float32)
        # rounding to the nearest level is folded into the offset: clip, then truncate
        offset = 0.5
        if cam.lighting > 0:
            gain = 1.0 + cam.lighting * rng.uniform(-1.0, 1.0)
            phi = rng.uniform(0.0, 2.0 * math.pi)
            strength = cam.lighting * rng.uniform(0.0, 1.0)
            across = gain * (1.0 + strength * math.cos(phi) * self._ux)
            down = (gain * strength * math.sin(phi)) * self._uy
            out *= (across[None, :] + down[:, None])[:, :, None]
        if cam.pixel_noise > 0:
            # (a + b - 255) * k for two uniform bytes a, b: triangular on [-255 k, 255 k]
            k = cam.pixel_noise / _TRIANGLE_SD
            n = out.size
            raw = np.frombuffer(rng.bytes(2 * n), dtype=np.uint8)
            noise = np.add(raw[:n], raw[n:], dtype=np.float32).reshape(out.shape)
            noise *= np.float32(k)
            out += noise
            offset -= 255.0 * k
        out += np.float32(offset)
        np.clip(out, 0.0, 255.0, out=out)
        return out.astype(np.uint8)
