"""Top-down map frames of a recon :class:`~recon_env.world.World`, for ``render_mode``.

:class:`MapRenderer` draws, north up, with Pillow's ImageDraw: the search area, the route and
home base (with its comms range), every ground threat's detection / tracking / engagement
rings, the enemy aircraft with their radar cones, patrol routes and trails, each blue
aircraft's track coloured by the threat level it was under, the target once detected (and,
with ``show_true_target``, its true position from the start), a legend (track colours, threat
rings, radar cones), a scale bar, a title line (tree, scenario, seed, flight model: see
:func:`title_text`) and a status line (time, fuel, threat level or ``shot down``, tiers reached,
outcome: see :func:`status_text`).

Cost: nothing at all when an env's ``render_mode`` is None (no renderer exists). Otherwise
:meth:`MapRenderer.record` stores a few numbers per decision step, and the static layer (rings,
routes, legend) is drawn once per episode; tracks are drawn incrementally, so a frame costs a
copy of the track layer plus the moving objects, whatever the episode's length.

:class:`Renderer` is what an env holds: a map renderer plus, for ``"human"``, a matplotlib
window (:class:`HumanWindow`), which needs a display; without one it raises
:class:`DisplayUnavailableError` when the env is built.
"""

from __future__ import annotations

import math
import os
import sys
import warnings
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from recon_env.threats import EnemyAircraft

if TYPE_CHECKING:
    from recon_env.world import Blue, World

RENDER_MODES = ("human", "rgb_array")
LEVEL_NAMES = ("none", "detected", "tracked", "engaged")
TRACK_COLOURS = ((40, 90, 200), (215, 175, 0), (240, 120, 0), (205, 20, 20))
RING_COLOURS = ((235, 205, 60), (240, 140, 40), (215, 40, 40))  # detection, tracking, engagement
RING_ALPHA = (40, 55, 75)
BACKGROUND = (246, 244, 238)
GRID = (228, 225, 216)
INK = (60, 60, 70)
STATUS_BG = (38, 40, 48)
SEARCH_FILL, SEARCH_EDGE = (218, 236, 212), (90, 150, 80)
ROUTE = (90, 110, 160)
AIRCRAFT = (15, 35, 110)
ENEMY, ENEMY_TRAIL = (185, 30, 45), (230, 150, 155)
TARGET = (150, 40, 170)
REACHED, NOT_REACHED = (120, 220, 120), (130, 130, 140)
TITLE_BG = (226, 228, 234)
TITLE_HEIGHT, STATUS_HEIGHT = 22, 28
HEADER_HEIGHT = TITLE_HEIGHT + STATUS_HEIGHT  # the map starts below the title and status lines
LEGEND_BG = (255, 255, 255, 190)
TIER_LABELS = (("detected", "DET"), ("classified", "CLS"), ("reported", "REP"),
               ("returned", "HOME"))
# The legend, one column per section: (heading, ((label, kind of swatch, colour), ...)).
LEGEND = (
    ("track: threat level", tuple((name, "line", colour)
                                  for name, colour in zip(LEVEL_NAMES, TRACK_COLOURS,
                                                          strict=True))),
    ("threats", (("detection ring", "ring", RING_COLOURS[0]),
                 ("tracking ring", "ring", RING_COLOURS[1]),
                 ("engagement ring", "ring", RING_COLOURS[2]),
                 ("fighter radar cone", "cone", ENEMY_TRAIL))),
)
# Flight-model classes by the backend names of recon_env.flight.FLIGHT_MODELS (by class name:
# the JSBSim backend is not imported unless it is used).
FLIGHT_MODEL_NAMES = {"KinematicFlightModel": "kinematic", "JSBSimFlightModel": "jsbsim"}
DRAWN_SEED = 2 ** 64  # seeds this large were drawn by numpy (128 bits, reset(seed=None))


def stream_seed(rng: np.random.Generator) -> int | None:
    """The seed a generator was made from (Gymnasium's ``np_random_seed``), None if unknown."""
    entropy = getattr(getattr(rng.bit_generator, "seed_seq", None), "entropy", None)
    return int(entropy) if isinstance(entropy, int | np.integer) else None


def flight_model_name(flight: object) -> str:
    """The backend name of a flight model (its class name if it is none of ours)."""
    name = type(flight).__name__
    return FLIGHT_MODEL_NAMES.get(name, name)


def title_text(tree: str | None, scenario: str, seed: int | None, flight_model: str,
               episode: int = 1) -> str:
    """The title line: the tree (when the caller named it), scenario, seed, flight model.

    ``episode`` > 1 says the episode continues the random stream of ``seed`` (a reset without
    a new seed); a seed of :data:`DRAWN_SEED` or more is one numpy drew for ``seed=None``."""
    if seed is None:
        seed_part = "seed unknown"
    elif seed >= DRAWN_SEED:
        seed_part = "random seed"
    else:
        seed_part = f"seed {seed}"
    if episode > 1:
        seed_part += f", episode {episode}"
    parts = [] if tree is None else [f"tree {tree}"]
    parts += [f"scenario {scenario}", seed_part, f"flight model {flight_model}"]
    return "   ".join(parts)


def threat_text(blues: Sequence[Blue]) -> str:
    """The threat part of the status line: the highest threat level on an aircraft still
    flying, and ``shot down`` for each one a threat killed (by name in a team)."""
    down = [b.name for b in blues if b.outcome == "shot_down"]
    flying = [b.threat_level for b in blues if b.active]
    parts = [f"threat {LEVEL_NAMES[max(flying, default=0)]}"] if flying or not down else []
    if down:
        parts.append("shot down" if len(blues) == 1 else f"{', '.join(down)} shot down")
    return "   ".join(parts)


def status_text(world: World) -> str:
    """The left part of the status line: sim time, fuel of each aircraft, :func:`threat_text`."""
    fuel = " ".join(f"{b.state.fuel_kg:.0f}" for b in world.blues)
    return f"t {world.time:5.0f} s   fuel {fuel} kg   {threat_text(world.blues)}"


def _over_white(colour: tuple, alpha: int) -> tuple[int, int, int]:
    """``colour`` at opacity ``alpha`` (0-255) over white (the legend's panel)."""
    return tuple(round(c * alpha / 255 + 255 * (1 - alpha / 255)) for c in colour)


class DisplayUnavailableError(RuntimeError):
    """``render_mode="human"`` without a display or an interactive matplotlib backend."""


def _font(size: int) -> ImageFont.ImageFont | ImageFont.FreeTypeFont:
    try:
        return ImageFont.load_default(size=size)
    except (TypeError, OSError):  # Pillow without FreeType: the fixed bitmap font
        return ImageFont.load_default()


def _dashed(draw: ImageDraw.ImageDraw, points: list[tuple[float, float]], fill: tuple,
            width: int = 1, dash: float = 8.0) -> None:
    """A dashed polyline (dash and gap of ``dash`` pixels)."""
    for (x0, y0), (x1, y1) in zip(points, points[1:], strict=False):
        length = math.hypot(x1 - x0, y1 - y0)
        n = max(1, int(length // dash))
        for k in range(0, n, 2):
            a, b = k / n, min(k + 1, n) / n
            draw.line([(x0 + a * (x1 - x0), y0 + a * (y1 - y0)),
                       (x0 + b * (x1 - x0), y0 + b * (y1 - y0))], fill=fill, width=width)


def _arrow(draw: ImageDraw.ImageDraw, x: float, y: float, heading: float, size: float,
           fill: tuple, outline: tuple = (255, 255, 255)) -> None:
    """An aircraft symbol: a triangle pointing along ``heading`` (rad clockwise from north)."""
    s, c = math.sin(heading), math.cos(heading)

    def at(forward: float, right: float) -> tuple[float, float]:
        return x + forward * s + right * c, y - forward * c + right * s

    draw.polygon([at(size, 0), at(-0.7 * size, 0.6 * size), at(-0.35 * size, 0),
                  at(-0.7 * size, -0.6 * size)], fill=fill, outline=outline)


class MapRenderer:
    """RGB frames (``height x width x 3`` uint8) of a world, north up, equal scale both ways.

    The map's extent comes from the scenario alone (not from one episode's jitter), so frames
    of different seeds of one scenario share one projection. Call :meth:`reset` after the
    world's reset, :meth:`record` after each of its steps, :meth:`frame` when a picture is
    wanted.

    ``tree`` names the tree in the title line (the world does not know it: set it, or the
    attribute, when a tree flies); the scenario, seed and flight model come from the world.
    """

    def __init__(self, world: World, width: int = 640, height: int = 640,
                 show_true_target: bool = False, tree: str | None = None):
        if width < 200 or height < 200:
            raise ValueError(f"map size: expected width and height >= 200 px, got "
                             f"{width} x {height}")
        self.world, self.width, self.height = world, width, height
        self.show_true_target, self.tree = show_true_target, tree
        self._font, self._small = _font(13), _font(11)
        self._rng: np.random.Generator | None = None
        self._episode = 0
        self._fit_extent()
        self._tracks: list[list[tuple[float, float, int]]] = []
        self._trails: list[list[tuple[float, float]]] = []
        self._layer: Image.Image | None = None

    # ------------------------------------------------------------------ projection
    def _fit_extent(self) -> None:
        sc = self.world.scenario
        boxes = [(a.east, a.north, 2000.0) for a in sc.agents]
        boxes.append((sc.home.east, sc.home.north, sc.home.radius))
        boxes += [(e, n, sc.route.capture_radius) for e, n, _ in sc.route.waypoints]
        area = sc.search_area
        boxes.append((area.east, area.north, area.radius))
        boxes += [(g.east, g.north, g.tracking_radius + g.jitter) for g in sc.ground_threats]
        boxes += [(e, n, a.jitter + 2000.0) for a in sc.air_threats for e, n in a.route]
        west = min(e - r for e, _, r in boxes)
        east = max(e + r for e, _, r in boxes)
        south = min(n - r for _, n, r in boxes)
        north = max(n + r for _, n, r in boxes)
        pad = 0.04 * max(east - west, north - south)
        west, east, south, north = west - pad, east + pad, south - pad, north + pad
        map_h = self.height - HEADER_HEIGHT
        self.scale = min(self.width / (east - west), map_h / (north - south))  # px per metre
        self._x0 = (west + east) / 2 - self.width / 2 / self.scale
        self._y0 = (south + north) / 2 + map_h / 2 / self.scale

    def to_pixel(self, east: float, north: float) -> tuple[float, float]:
        """Pixel (x, y) of a local point (metres)."""
        return ((east - self._x0) * self.scale,
                HEADER_HEIGHT + (self._y0 - north) * self.scale)

    def _circle(self, draw: ImageDraw.ImageDraw, east: float, north: float, radius: float,
                **style) -> None:
        x, y = self.to_pixel(east, north)
        r = radius * self.scale
        draw.ellipse([x - r, y - r, x + r, y + r], **style)

    # ------------------------------------------------------------------ episode
    def reset(self) -> None:
        """Start an episode: draw the static layer for the world's current placement."""
        w = self.world
        self._episode = self._episode + 1 if w.rng is self._rng else 1
        self._rng = w.rng
        self._tracks = [[] for _ in w.blues]
        self._trails = [[] for _ in w.air]
        self._drawn_tracks = [0] * len(w.blues)
        self._drawn_trails = [0] * len(w.air)
        self._layer = self._static_layer()
        self.record()

    def record(self) -> None:
        """Store the aircraft positions of the current step (cheap; nothing is drawn)."""
        w = self.world
        for b, track in zip(w.blues, self._tracks, strict=True):
            if b.active or not track or track[-1][:2] != (b.state.east, b.state.north):
                track.append((b.state.east, b.state.north, b.threat_level))
        for t, trail in zip(w.air, self._trails, strict=True):
            trail.append((t.east, t.north))

    def _static_layer(self) -> Image.Image:
        w, sc = self.world, self.world.scenario
        img = Image.new("RGB", (self.width, self.height), BACKGROUND)
        draw = ImageDraw.Draw(img)
        self._grid(draw)
        area = sc.search_area
        self._circle(draw, area.east, area.north, area.radius, fill=SEARCH_FILL,
                     outline=SEARCH_EDGE, width=2)
        x, y = self.to_pixel(area.east, area.north + area.radius)
        draw.text((x, y + 3), "search area", fill=SEARCH_EDGE, font=self._small, anchor="mt")
        rings = Image.new("RGBA", img.size, (0, 0, 0, 0))
        ring_draw = ImageDraw.Draw(rings)
        # ring by ring, not site by site: a fill replaces the layer's pixels, so a site's
        # detection ring drawn after its neighbour's engagement ring would hide it
        for level, (colour, alpha) in enumerate(zip(RING_COLOURS, RING_ALPHA, strict=True)):
            for g in w.ground:
                radius = (g.spec.detection_radius, g.spec.tracking_radius,
                          g.spec.engagement_radius)[level]
                self._circle(ring_draw, g.east, g.north, radius, fill=(*colour, alpha),
                             outline=(*colour, 200), width=1)
        img.paste(Image.alpha_composite(img.convert("RGBA"), rings).convert("RGB"))
        draw = ImageDraw.Draw(img)
        for g in w.ground:
            x, y = self.to_pixel(g.east, g.north)
            draw.regular_polygon((x, y, 6), 3, fill=ENEMY, outline=(255, 255, 255))
            draw.text((x, y + 8), g.name, fill=ENEMY, font=self._small, anchor="mt")
        for t in w.air:
            loop = [self.to_pixel(e, n) for e, n in t.route]
            _dashed(draw, [*loop, loop[0]], ENEMY_TRAIL, width=1, dash=5)
        self._circle(draw, sc.home.east, sc.home.north, sc.comms.range, outline=(150, 170, 215),
                     width=1)
        self._circle(draw, sc.home.east, sc.home.north, sc.home.radius, outline=ROUTE, width=1)
        route = [self.to_pixel(a.east, a.north) for a in sc.agents[:1]]
        route += [self.to_pixel(e, n) for e, n, _ in sc.route.waypoints]
        _dashed(draw, route, ROUTE, width=2)
        for i, (px, py) in enumerate(route[1:], start=1):
            draw.ellipse([px - 4, py - 4, px + 4, py + 4], outline=ROUTE, width=2)
            draw.text((px + 6, py - 6), f"WP{i}", fill=ROUTE, font=self._small)
        x, y = self.to_pixel(sc.home.east, sc.home.north)
        draw.rectangle([x - 5, y - 5, x + 5, y + 5], fill=ROUTE, outline=(255, 255, 255))
        draw.text((x + 8, y + 2), "home", fill=ROUTE, font=self._small)
        self._legend(img)
        return img

    def _grid(self, draw: ImageDraw.ImageDraw) -> None:
        """10 km grid lines, and a scale bar in the lower right corner."""
        step = 10000.0
        west, north = self._x0, self._y0
        east = west + self.width / self.scale
        south = north - (self.height - HEADER_HEIGHT) / self.scale
        for k in range(math.ceil(west / step), math.floor(east / step) + 1):
            x, _ = self.to_pixel(k * step, 0.0)
            draw.line([(x, HEADER_HEIGHT), (x, self.height)], fill=GRID)
        for k in range(math.ceil(south / step), math.floor(north / step) + 1):
            _, y = self.to_pixel(0.0, k * step)
            draw.line([(0, y), (self.width, y)], fill=GRID)
        bar = step * self.scale
        x1, y = self.width - 12, self.height - 14
        draw.line([(x1 - bar, y), (x1, y)], fill=INK, width=3)
        draw.text((x1 - bar / 2, y - 4), "10 km", fill=INK, font=self._small, anchor="mb")

    def _legend(self, img: Image.Image) -> None:
        """:data:`LEGEND`, its sections side by side on a pale panel, in the map corner that
        :meth:`_legend_corner` finds freest."""
        draw = ImageDraw.Draw(img)
        rows = max(len(entries) for _, entries in LEGEND)
        widths = [max(draw.textlength(heading, font=self._small),
                      24 + max(draw.textlength(label, font=self._small) for label, _, _ in entries))
                  for heading, entries in LEGEND]
        box_w, box_h = sum(widths) + 16 * len(LEGEND) - 2, 14 * rows + 26
        left, top = self._legend_corner(box_w, box_h)
        panel = Image.new("RGBA", img.size, (0, 0, 0, 0))
        ImageDraw.Draw(panel).rectangle([left, top, left + box_w, top + box_h], fill=LEGEND_BG)
        img.paste(Image.alpha_composite(img.convert("RGBA"), panel).convert("RGB"))
        draw = ImageDraw.Draw(img)
        x = left + 6
        for (heading, entries), width in zip(LEGEND, widths, strict=True):
            draw.text((x, top + 4), heading, fill=INK, font=self._small)
            for i, (label, kind, colour) in enumerate(entries):
                yy = top + 14 * i + 24
                self._swatch(draw, kind, colour, x, yy)
                draw.text((x + 24, yy), label, fill=INK, font=self._small, anchor="lm")
            x += width + 16

    def _legend_corner(self, box_w: float, box_h: float) -> tuple[float, float]:
        """The upper left pixel of the legend: the lower left, upper left or upper right map
        corner (the scale bar holds the lower right one) with the fewest scenario features
        (home, start, waypoints, sites, search area, patrol points, and their labels to the
        right) under it; the lower left one on a tie."""
        sc = self.world.scenario
        points = [(a.east, a.north) for a in sc.agents] + [(sc.home.east, sc.home.north)]
        points += [(e, n) for e, n, _ in sc.route.waypoints]
        points += [(g.east, g.north) for g in sc.ground_threats]
        points += [(sc.search_area.east, sc.search_area.north)]
        points += [p for a in sc.air_threats for p in a.route]
        pixels = [self.to_pixel(e, n) for e, n in points]
        margin, label = 16, 80
        corners = [(4, self.height - 4 - box_h), (4, HEADER_HEIGHT + 4),
                   (self.width - 4 - box_w, HEADER_HEIGHT + 4)]

        def covered(corner: tuple[float, float]) -> int:
            x, y = corner
            return sum(x - margin - label <= px <= x + box_w + margin
                       and y - margin <= py <= y + box_h + margin for px, py in pixels)

        return min(corners, key=covered)

    def _swatch(self, draw: ImageDraw.ImageDraw, kind: str, colour: tuple, x: float,
                y: float) -> None:
        """The legend's sample of a line, a threat ring or a radar cone, 18 px wide at y."""
        if kind == "line":
            draw.line([(x, y), (x + 18, y)], fill=colour, width=3)
        elif kind == "ring":
            alpha = RING_ALPHA[RING_COLOURS.index(colour)]
            draw.ellipse([x + 3, y - 6, x + 15, y + 6], fill=_over_white(colour, alpha),
                         outline=_over_white(colour, 200), width=1)
        else:  # a radar cone: a wedge opening to the right
            draw.pieslice([x - 10, y - 14, x + 18, y + 14], -25, 25, outline=colour, width=1)

    # ------------------------------------------------------------------ frames
    def _draw_new_track(self) -> None:
        """Add the segments recorded since the last frame to the track layer."""
        assert self._layer is not None
        draw = ImageDraw.Draw(self._layer)
        for i, trail in enumerate(self._trails):
            start = max(self._drawn_trails[i] - 1, 0)
            if len(trail) - start >= 2:
                draw.line([self.to_pixel(e, n) for e, n in trail[start:]], fill=ENEMY_TRAIL,
                          width=1)
                self._drawn_trails[i] = len(trail)
        for i, track in enumerate(self._tracks):
            for k in range(max(self._drawn_tracks[i], 1), len(track)):
                (e0, n0, _), (e1, n1, level) = track[k - 1], track[k]
                draw.line([self.to_pixel(e0, n0), self.to_pixel(e1, n1)],
                          fill=TRACK_COLOURS[level], width=3)
            self._drawn_tracks[i] = len(track)

    def image(self) -> Image.Image:
        """The current frame as a Pillow image."""
        if self._layer is None:
            raise RuntimeError("render before reset(): the map has no episode to show")
        self._draw_new_track()
        img = self._layer.copy()
        draw = ImageDraw.Draw(img)
        w = self.world
        self._draw_target(draw)
        for t in w.air:
            self._draw_enemy(draw, t)
        for b in w.blues:
            x, y = self.to_pixel(b.state.east, b.state.north)
            if b.outcome == "shot_down" or b.outcome == "crashed":
                draw.line([(x - 7, y - 7), (x + 7, y + 7)], fill=ENEMY, width=3)
                draw.line([(x - 7, y + 7), (x + 7, y - 7)], fill=ENEMY, width=3)
            else:
                _arrow(draw, x, y, b.state.heading, 12, AIRCRAFT)
            if len(w.blues) > 1:
                draw.text((x + 9, y - 14), b.name, fill=AIRCRAFT, font=self._small)
        self._title(draw)
        self._status(draw)
        return img

    def frame(self) -> np.ndarray:
        """The current frame, ``(height, width, 3)`` uint8."""
        return np.asarray(self.image(), dtype=np.uint8)

    def _draw_target(self, draw: ImageDraw.ImageDraw) -> None:
        w = self.world
        x, y = self.to_pixel(*w.target)
        if w.detected:
            fill = TARGET if w.classified else None
            draw.regular_polygon((x, y, 9), 4, rotation=45, fill=fill, outline=TARGET, width=2)
            if w.reported:
                draw.ellipse([x - 13, y - 13, x + 13, y + 13], outline=TARGET, width=2)
            draw.text((x + 16, y), "target", fill=TARGET, font=self._small, anchor="lm")
        elif self.show_true_target:
            draw.line([(x - 5, y - 5), (x + 5, y + 5)], fill=NOT_REACHED, width=2)
            draw.line([(x - 5, y + 5), (x + 5, y - 5)], fill=NOT_REACHED, width=2)
            draw.text((x + 8, y), "target (true)", fill=NOT_REACHED, font=self._small,
                      anchor="lm")

    def _draw_enemy(self, draw: ImageDraw.ImageDraw, t: EnemyAircraft) -> None:
        x, y = self.to_pixel(t.east, t.north)
        r = t.spec.radar_range * self.scale
        centre = math.degrees(t.heading) - 90.0  # Pillow angles: clockwise from east
        half = math.degrees(t.spec.radar_cone) / 2.0
        draw.pieslice([x - r, y - r, x + r, y + r], centre - half, centre + half,
                      outline=ENEMY_TRAIL, width=1)
        _arrow(draw, x, y, t.heading, 9, ENEMY)
        draw.text((x + 9, y + 4), t.name, fill=ENEMY, font=self._small)

    def title(self) -> str:
        """The title line of the current episode (:func:`title_text`)."""
        w = self.world
        return title_text(self.tree, w.scenario.name, stream_seed(w.rng),
                          flight_model_name(w.flight), self._episode)

    def _title(self, draw: ImageDraw.ImageDraw) -> None:
        draw.rectangle([0, 0, self.width, TITLE_HEIGHT - 1], fill=TITLE_BG)
        text = self.title()
        font = self._font if draw.textlength(text, font=self._font) <= self.width - 16 \
            else self._small
        draw.text((8, TITLE_HEIGHT / 2), text, fill=INK, font=font, anchor="lm")

    def _status(self, draw: ImageDraw.ImageDraw) -> None:
        w = self.world
        top, mid = TITLE_HEIGHT, TITLE_HEIGHT + STATUS_HEIGHT / 2
        draw.rectangle([0, top, self.width, HEADER_HEIGHT - 1], fill=STATUS_BG)
        draw.text((8, mid), status_text(w), fill=(235, 235, 240), font=self._font, anchor="lm")
        reached = {"detected": w.detected, "classified": w.classified, "reported": w.reported,
                   "returned": any(b.returned for b in w.blues)}
        x = self.width - 8
        if w.outcome is not None:
            x = draw.textbbox((x, 0), w.outcome, font=self._font, anchor="ra")[0] - 12
            draw.text((self.width - 8, mid), w.outcome, fill=(255, 215, 120),
                      font=self._font, anchor="rm")
        for key, label in reversed(TIER_LABELS):
            colour = REACHED if reached[key] else NOT_REACHED
            draw.text((x, mid), label, fill=colour, font=self._font, anchor="rm")
            x = draw.textbbox((x, 0), label, font=self._font, anchor="ra")[0] - 8


def display_available() -> bool:
    """Whether a window can be shown (always assumed on macOS and Windows)."""
    if sys.platform.startswith(("darwin", "win")):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


class HumanWindow:
    """Shows frames in a matplotlib window at ``fps`` frames per second."""

    def __init__(self, fps: float):
        if not display_available():
            raise DisplayUnavailableError(
                "render_mode='human' needs a display (DISPLAY / WAYLAND_DISPLAY is not set); "
                "use render_mode='rgb_array' on a headless machine")
        import matplotlib.pyplot as plt
        from matplotlib.backends import BackendFilter, backend_registry

        backend = plt.get_backend().lower()
        if backend in backend_registry.list_builtin(BackendFilter.NON_INTERACTIVE):
            raise DisplayUnavailableError(
                f"render_mode='human' needs an interactive matplotlib backend, but the backend "
                f"is {backend!r} (set MPLBACKEND, e.g. to 'TkAgg', or use render_mode="
                f"'rgb_array')")
        self._plt, self.fps = plt, fps
        self._figure = self._image = None

    def show(self, frame: np.ndarray) -> None:
        """Draw one frame and wait 1 / fps seconds (keeps the window responsive)."""
        plt = self._plt
        if self._figure is None or not plt.fignum_exists(self._figure.number):
            self._figure = plt.figure("Recon-v0", figsize=(frame.shape[1] / 100,
                                                            frame.shape[0] / 100))
            ax = self._figure.add_axes((0, 0, 1, 1))
            ax.set_axis_off()
            self._image = ax.imshow(frame)
            plt.show(block=False)
        else:
            self._image.set_data(frame)
        self._figure.canvas.draw_idle()
        plt.pause(1.0 / self.fps)

    def close(self) -> None:
        if self._figure is not None:
            self._plt.close(self._figure)
            self._figure = None


class Renderer:
    """What an env with a ``render_mode`` holds: the map, and a window for ``"human"``.

    ``reset()`` after the world's reset and ``update()`` after each step (both show the frame
    in ``"human"`` mode, as Gymnasium expects); ``render()`` returns the frame for
    ``"rgb_array"`` (None for ``"human"``). ``renderer.map.show_true_target = True`` marks the
    target's true position before it is detected (a debugging aid).
    """

    def __init__(self, world: World, mode: str, fps: float):
        if mode not in RENDER_MODES:
            raise ValueError(f"render_mode: expected one of {RENDER_MODES}, got {mode!r}")
        self.mode = mode
        self.window = None
        if mode == "human":
            try:
                self.window = HumanWindow(fps)
            except DisplayUnavailableError as exc:  # headless: draw off-screen, say so once
                warnings.warn(f"{exc}; drawing off-screen instead", RuntimeWarning,
                              stacklevel=4)
        self.map = MapRenderer(world)

    def reset(self) -> None:
        self.map.reset()
        if self.window is not None:
            self.window.show(self.map.frame())

    def update(self) -> None:
        self.map.record()
        if self.window is not None:
            self.window.show(self.map.frame())

    def render(self) -> np.ndarray | None:
        frame = self.map.frame()
        if self.mode != "human":
            return frame
        if self.window is not None:
            self.window.show(frame)
        return None

    def close(self) -> None:
        if self.window is not None:
            self.window.close()
