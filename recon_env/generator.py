"""The mission generator: whole scenarios drawn from a distribution file, seeded and pure.

``load_scenario("gen:default~7")`` is draw 7 of the built-in preset ``default`` (presets:
:func:`list_presets`, the TOML files in ``recon_env/distributions``); ``gen:PATH.toml~7`` draws
from a distribution file of your own. ``python -m recon_env.generator default 7`` prints the
draw as a scenario TOML file. The same preset and number give the same scenario, bit for bit.

A draw spans every field a mission designer varies, not only positions: the search area's
distance, size and offset from the route, the target's placement, sensor, comms, fuel margin
(``fuel_kg = margin x`` :func:`recon_env.fuel.fuel_need`), start (at base or airborne), time
limit, and the threats. Threats come from named layout templates, because independent
per-field ranges cannot express a belt with a gap or a guarded target: one ground template
(:data:`GROUND_TEMPLATES`) and one air template (:data:`AIR_TEMPLATES`) per draw, by the
file's weights. Each draw carries ``Scenario.kind = "PRESET:GROUND+AIR"`` so results can be
grouped by it (:func:`template_of` reads it), and goes through
:func:`recon_env.scenario.parse_scenario`, the validation of hand-written files.
:class:`Strata` orders a distribution's draws template by template, for training blocks that
hold every template equally often. Which draw numbers may be trained on, validated on or
reported is said in :mod:`recon_env.seeds`.

Home base sits at the local origin. A distribution file is validated on load: a bad file
raises :class:`~recon_env.scenario.ScenarioError` naming the file and the field.
"""

from __future__ import annotations

import argparse
import math
import sys
import tomllib
from collections.abc import Sequence
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import tomli_w

from recon_env.fuel import fuel_need, level_burn_kg_s
from recon_env.scenario import _REQUIRED, Scenario, ScenarioError, _Table, parse_scenario

PREFIX = "gen:"
PRESET_DIR = "distributions"
GROUND_TEMPLATES = ("none", "single_site", "belt_gap", "guarded_target", "astride_route")
AIR_TEMPLATES = ("none", "patrol_near_home", "patrol_over_area", "crossing_patrols")
Range = tuple[float, float]

# Every [lo, hi] field of a distribution file: table -> field -> (least lo, greatest hi).
RANGES: dict[str, dict[str, Range]] = {
    "origin": {"lat_deg": (-89.0, 89.0), "lon_deg": (-180.0, 180.0)},
    "geometry": {"area_distance_m": (1000.0, 500000.0), "area_radius_m": (500.0, 100000.0),
                 "area_offset_m": (0.0, 100000.0), "waypoints": (1.0, 10.0),
                 "route_spread_m": (0.0, 100000.0), "altitude_m": (200.0, 12000.0),
                 "home_radius_m": (500.0, 20000.0), "capture_radius_m": (200.0, 10000.0)},
    "start": {"airborne_distance_m": (0.0, 500000.0), "speed_mps": (150.0, 300.0),
              "cruise_speed_mps": (150.0, 300.0)},
    "sensor": {"detect_range_m": (100.0, 100000.0), "classify_fraction": (0.05, 1.0),
               "field_of_view_deg": (1.0, 360.0), "dwell_s": (0.0, 600.0),
               "wide_dwell_rate": (0.0, 1.0)},
    "comms": {"range_m": (1000.0, 500000.0), "transmit_s": (0.0, 600.0)},
    "fuel": {"margin": (1.0, 10.0)},
    "limits": {"time_factor": (1.0, 20.0)},
    "ground": {"detection_radius_m": (1000.0, 200000.0), "tracking_fraction": (0.05, 1.0),
               "engagement_fraction": (0.05, 1.0), "kill_seconds": (1.0, 3600.0),
               "kill_per_second": (0.0, 1.0), "jitter_m": (0.0, 50000.0)},
    "air": {"altitude_m": (200.0, 15000.0), "speed_mps": (50.0, 600.0),
            "radar_range_m": (1000.0, 200000.0), "track_fraction": (0.05, 1.0),
            "weapon_fraction": (0.05, 1.0), "radar_cone_deg": (1.0, 360.0),
            "kill_seconds": (1.0, 3600.0), "route_jitter_m": (0.0, 50000.0)},
}
# Probabilities (0..1) and plain numbers of a distribution file: table -> field -> (lo, hi).
SCALARS: dict[str, dict[str, Range]] = {
    "target": {"fixed": (0.0, 1.0)},
    "start": {"at_base": (0.0, 1.0)},
    "limits": {"min_time_limit_s": (60.0, 86400.0), "reserve_fraction": (0.0, 1.0),
               "bingo_burn_factor": (0.0, 2.0)},
    "ground": {"probability_kill": (0.0, 1.0)},
}
# Scalars a distribution file may leave out, and their values then. bingo_burn_factor 0 leaves
# the bingo estimate's cruise burn at the scenario format's default (as every draw had before
# the field existed); f > 0 sets it to f x the kinematic level burn at the route's last
# altitude and the cruise speed, the altitude the aircraft flies home at.
SCALAR_DEFAULTS: dict[tuple[str, str], float] = {("limits", "bingo_burn_factor"): 0.0}
TEMPLATE_TABLES = {"ground": GROUND_TEMPLATES, "air": AIR_TEMPLATES}


@dataclass(frozen=True)
class Distribution:
    """A validated distribution file: the ranges, probabilities and template weights."""

    name: str
    description: str
    ranges: dict[str, dict[str, Range]]
    scalars: dict[str, dict[str, float]]
    templates: dict[str, dict[str, float]]
    origin_file: str = ""

    def range(self, table: str, field: str) -> Range:
        return self.ranges[table][field]


def _read_range(t: _Table, key: str, bounds: Range) -> Range:
    value = t.get(key)
    pair = value if isinstance(value, list) else [value, value]
    ok = (len(pair) == 2 and all(isinstance(x, (int, float)) and not isinstance(x, bool)
                                  and math.isfinite(x) for x in pair))
    if not ok:
        raise t._fail(key, f"expected a number or [lo, hi], got {value!r}")
    lo, hi = float(pair[0]), float(pair[1])
    if not bounds[0] <= lo <= hi <= bounds[1]:
        raise t._fail(key, f"expected {bounds[0]:g} <= lo <= hi <= {bounds[1]:g}, got {value!r}")
    return lo, hi


def _read_weights(t: _Table, names: Sequence[str]) -> dict[str, float]:
    w = t.sub("templates")
    weights = {n: w.number(n, 0.0, lo=0.0, hi=1e6) for n in names}
    w.done()
    if sum(weights.values()) <= 0:
        raise w._fail(names[0], f"expected a positive weight for at least one of "
                      f"{', '.join(names)}")
    return weights


def parse_distribution(data: dict[str, Any], source: str = "<memory>") -> Distribution:
    """Validate a distribution given as a TOML-shaped dict (``source`` names it in errors)."""
    top = _Table(data, "", source)
    name, description = top.text("name"), top.text("description", "")
    ranges: dict[str, dict[str, Range]] = {}
    scalars: dict[str, dict[str, float]] = {}
    templates: dict[str, dict[str, float]] = {}
    for table in sorted(set(RANGES) | set(SCALARS)):
        t = top.sub(table)
        ranges[table] = {k: _read_range(t, k, b) for k, b in RANGES.get(table, {}).items()}
        scalars[table] = {k: t.number(k, SCALAR_DEFAULTS.get((table, k), _REQUIRED), lo=b[0],
                                      hi=b[1]) for k, b in SCALARS.get(table, {}).items()}
        if table in TEMPLATE_TABLES:
            templates[table] = _read_weights(t, TEMPLATE_TABLES[table])
        t.done()
    top.done()
    return Distribution(name, description, ranges, scalars, templates, source)


def list_presets() -> list[str]:
    """Names of the built-in distribution presets."""
    root = resources.files("recon_env") / PRESET_DIR
    return sorted(p.name[:-5] for p in root.iterdir() if p.name.endswith(".toml"))


def load_distribution(name_or_path: str | Path) -> Distribution:
    """A built-in preset by name, or a distribution TOML file by path."""
    text = str(name_or_path)
    builtin = resources.files("recon_env") / PRESET_DIR / f"{text}.toml"
    if not text.endswith(".toml") and builtin.is_file():
        source, raw = f"{text}.toml (built-in preset)", builtin.read_bytes()
    else:
        path = Path(name_or_path)
        if not path.is_file():
            raise ScenarioError(f"{path}: no such distribution file, and not a built-in preset "
                                f"(presets: {', '.join(list_presets())})")
        source, raw = str(path), path.read_bytes()
    try:
        data = tomllib.loads(raw.decode("utf-8"))
    except UnicodeDecodeError as exc:
        raise ScenarioError(f"{source}: not UTF-8 text: {exc}") from exc
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"{source}: not valid TOML: {exc}") from exc
    return parse_distribution(data, source)


class _Draw:
    """Draws from one distribution with one generator; geometry helpers in the home frame."""

    def __init__(self, dist: Distribution, rng: np.random.Generator):
        self.dist, self.rng = dist, rng

    def u(self, table: str, field: str) -> float:
        lo, hi = self.dist.range(table, field)
        return lo + (hi - lo) * self.rng.random()

    def count(self, table: str, field: str) -> int:
        lo, hi = self.dist.range(table, field)
        return int(self.rng.integers(math.ceil(lo), math.floor(hi) + 1))

    def chance(self, table: str, field: str) -> bool:
        return bool(self.rng.random() < self.dist.scalars[table][field])

    def template(self, table: str) -> str:
        weights = self.dist.templates[table]
        names = [n for n in TEMPLATE_TABLES[table] if weights[n] > 0]
        p = np.array([weights[n] for n in names])
        return names[int(self.rng.choice(len(names), p=p / p.sum()))]

    def angle(self) -> float:
        return 2.0 * math.pi * self.rng.random()

    def kill(self, table: str) -> dict[str, Any]:
        if table == "ground" and self.chance("ground", "probability_kill"):
            return {"model": "probability", "per_second": self.u("ground", "kill_per_second")}
        return {"model": "exposure", "seconds": self.u(table, "kill_seconds")}


def _polar(r: float, a: float) -> tuple[float, float]:
    return r * math.sin(a), r * math.cos(a)


def _along(p: tuple[float, float], q: tuple[float, float], f: float,
           side: float = 0.0) -> list[float]:
    """The point a fraction ``f`` of the way from p to q, ``side`` metres to its right."""
    de, dn = q[0] - p[0], q[1] - p[1]
    length = math.hypot(de, dn) or 1.0
    return [p[0] + f * de + side * dn / length, p[1] + f * dn - side * de / length]


def _site(d: _Draw, name: str, at: Sequence[float], detection: float | None = None,
          jitter: bool = True) -> dict[str, Any]:
    detection = detection or d.u("ground", "detection_radius_m")
    tracking = detection * d.u("ground", "tracking_fraction")
    return {"name": name, "east_m": float(at[0]), "north_m": float(at[1]),
            "detection_radius_m": detection, "tracking_radius_m": tracking,
            "engagement_radius_m": tracking * d.u("ground", "engagement_fraction"),
            "kill": d.kill("ground"), "jitter_m": d.u("ground", "jitter_m") if jitter else 0.0}


def _ground(d: _Draw, template: str, route: list[list[float]], area: tuple[float, float],
            target: list[float], dwell_s: float) -> list[dict[str, Any]]:
    home = (0.0, 0.0)
    if template == "single_site":
        site = _site(d, "sam-1", [0.0, 0.0])
        side = (2.0 * d.rng.random() - 1.0) * 1.5 * site["tracking_radius_m"]
        site["east_m"], site["north_m"] = _along(home, area, 0.3 + 0.5 * d.rng.random(), side)
        return [site]
    if template == "astride_route":
        wp = route[int(d.rng.integers(len(route)))]
        de, dn = _polar(500.0 * d.rng.random(), d.angle())
        return [_site(d, "sam-route", [wp[0] + de, wp[1] + dn])]
    if template == "guarded_target":  # survivable by a quick narrow-sensor classification
        site = _site(d, "sam-guard", [0.0, 0.0], jitter=False)
        engagement = site["engagement_radius_m"]
        de, dn = _polar(0.8 * engagement * d.rng.random(), d.angle())
        site["east_m"], site["north_m"] = target[0] + de, target[1] + dn
        site["kill"] = {"model": "exposure", "seconds": max(
            d.u("ground", "kill_seconds"), 1.5 * dwell_s + 2.0 * engagement / 200.0)}
        return [site]
    if template == "belt_gap":  # a line of overlapping rings across the way, one slot open
        detection = d.u("ground", "detection_radius_m")
        proto = _site(d, "sam-belt", [0.0, 0.0], detection, jitter=False)
        spacing = 1.6 * proto["engagement_radius_m"]
        n = int(d.rng.integers(4, 7))
        gap = int(d.rng.integers(n))
        f = 0.35 + 0.3 * d.rng.random()
        sites = []
        for i in range(n):
            if i == gap:
                continue
            site = _site(d, f"sam-belt-{len(sites) + 1}", [0.0, 0.0], detection, jitter=False)
            site["east_m"], site["north_m"] = _along(home, area, f, (i - gap) * spacing
                                                     + spacing * (d.rng.random() - 0.5))
            sites.append(site)
        return sites
    return []


def _fighter(d: _Draw, name: str, route: list[list[float]]) -> dict[str, Any]:
    radar = d.u("air", "radar_range_m")
    track = radar * d.u("air", "track_fraction")
    return {"name": name, "route": route, "altitude_m": d.u("air", "altitude_m"),
            "speed_mps": d.u("air", "speed_mps"), "radar_range_m": radar,
            "track_range_m": track, "weapon_range_m": track * d.u("air", "weapon_fraction"),
            "radar_cone_deg": d.u("air", "radar_cone_deg"), "kill": d.kill("air"),
            "route_jitter_m": d.u("air", "route_jitter_m")}


def _racetrack(d: _Draw, centre: Sequence[float], length: float) -> list[list[float]]:
    a = d.angle()
    de, dn = _polar(length / 2.0, a)
    return [[centre[0] - de, centre[1] - dn], [centre[0] + de, centre[1] + dn]]


def _air(d: _Draw, template: str, area: tuple[float, float],
         area_radius: float) -> list[dict[str, Any]]:
    home = (0.0, 0.0)
    if template == "patrol_near_home":
        centre = _along(home, area, (10000.0 + 15000.0 * d.rng.random())
                        / max(math.hypot(*area), 1.0), 8000.0 * (d.rng.random() - 0.5))
        return [_fighter(d, "red-home", _racetrack(d, centre, 20000.0 + 20000.0 * d.rng.random()))]
    if template == "patrol_over_area":
        return [_fighter(d, "red-area", _racetrack(d, area, 2.0 * area_radius + 10000.0))]
    if template == "crossing_patrols":
        out = []
        for i, f in enumerate((0.3 + 0.2 * d.rng.random(), 0.55 + 0.2 * d.rng.random())):
            half = 15000.0 + 10000.0 * d.rng.random()
            out.append(_fighter(d, f"red-cross-{i + 1}", [_along(home, area, f, -half),
                                                          _along(home, area, f, half)]))
        return out
    return []


def _rounded(value: Any, key: str = "") -> Any:
    """Numbers to the precision a file author would write (metres and seconds to 0.1, degrees
    to 0.01, the rest to 4 decimals), so a printed draw reads well and loads to the same
    scenario."""
    if isinstance(value, dict):
        return {k: _rounded(v, k) for k, v in value.items()}
    if isinstance(value, list):
        return [_rounded(v, key) for v in value]
    if isinstance(value, float):
        digits = 2 if key.endswith("_deg") else 1 if key.endswith(
            ("_m", "_mps", "_s", "_kg", "waypoints", "route")) else 4
        return round(value, digits)
    return value


def draw_dict(dist: Distribution, number: int) -> dict[str, Any]:
    """Draw ``number`` of ``dist`` as a TOML-shaped scenario dict (what a file would hold)."""
    if number < 0:
        raise ScenarioError(f"{dist.origin_file}: draw numbers are whole numbers >= 0, "
                            f"got {number}")
    d = _Draw(dist, np.random.default_rng([number, 0x6E4E]))
    bearing = d.angle()
    distance = d.u("geometry", "area_distance_m")
    radius = d.u("geometry", "area_radius_m")
    altitude = d.u("geometry", "altitude_m")
    n_wp = d.count("geometry", "waypoints")
    spread = d.u("geometry", "route_spread_m")
    route_end = _polar(distance, bearing)
    route = []
    for i in range(n_wp):
        p = _along((0.0, 0.0), route_end, (i + 1) / (n_wp + 1),
                   spread * (2.0 * d.rng.random() - 1.0))
        route.append([p[0], p[1], altitude + 300.0 * (d.rng.random() - 0.5)])
    oe, on = _polar(d.u("geometry", "area_offset_m"), d.angle())
    area = (route_end[0] + oe, route_end[1] + on)
    te, tn = _polar(0.9 * radius * math.sqrt(d.rng.random()), d.angle())
    target = [area[0] + te, area[1] + tn]
    fixed_target = d.chance("target", "fixed")
    detect = d.u("sensor", "detect_range_m")
    sensor = {"detect_range_m": detect,
              "classify_range_m": max(100.0, detect * d.u("sensor", "classify_fraction")),
              "field_of_view_deg": d.u("sensor", "field_of_view_deg"),
              "dwell_s": d.u("sensor", "dwell_s"),
              "wide_dwell_rate": d.u("sensor", "wide_dwell_rate")}
    comms = {"range_m": d.u("comms", "range_m"), "transmit_s": d.u("comms", "transmit_s")}
    home_radius = d.u("geometry", "home_radius_m")
    at_base = d.chance("start", "at_base")
    start_e, start_n = (0.0, 0.0) if at_base else _polar(
        d.u("start", "airborne_distance_m"), d.angle())
    agent = {"east_m": start_e, "north_m": start_n,
             "altitude_m": altitude if not at_base else min(altitude, 1000.0),
             "heading_deg": math.degrees(d.angle()) - 180.0,
             "speed_mps": d.u("start", "speed_mps"), "fuel_kg": 1.0,
             "cruise_speed_mps": d.u("start", "cruise_speed_mps")}
    ground_kind, air_kind = d.template("ground"), d.template("air")
    if ground_kind == "guarded_target":
        fixed_target = True
    ground = _ground(d, ground_kind, route, area, target, sensor["dwell_s"])
    air = _air(d, air_kind, area, radius)
    margin = d.u("fuel", "margin")
    time_factor = d.u("limits", "time_factor")
    data: dict[str, Any] = {
        "name": f"{PREFIX}{dist.name}~{number}",
        "description": f"draw {number} of the {dist.name} mission distribution",
        "kind": f"{dist.name}:{ground_kind}+{air_kind}",
        "origin": {"lat_deg": d.u("origin", "lat_deg"), "lon_deg": d.u("origin", "lon_deg")},
        "agent": agent,
        "home": {"east_m": 0.0, "north_m": 0.0, "radius_m": home_radius},
        "route": {"waypoints": route, "capture_radius_m": d.u("geometry", "capture_radius_m")},
        "search_area": {"center_m": list(area), "radius_m": radius, "target_m": target,
                        "randomize_target": not fixed_target},
        "sensor": sensor, "comms": comms, "ground_threats": ground, "air_threats": air,
    }
    data = _rounded(data)
    need = fuel_need(parse_scenario(data, data["name"]))
    data["agent"]["fuel_kg"] = round(margin * need.need_kg, 1)
    limits = dist.scalars["limits"]
    data["limits"] = {"time_limit_s": round(max(limits["min_time_limit_s"],
                                                time_factor * need.time_s), 1),
                      "reserve_fuel_kg": round(limits["reserve_fraction"] * need.need_kg, 1)}
    if limits["bingo_burn_factor"] > 0:
        burn = level_burn_kg_s(data["route"]["waypoints"][-1][2],
                               data["agent"]["cruise_speed_mps"])
        data["limits"]["cruise_burn_kg_s"] = round(limits["bingo_burn_factor"] * burn, 4)
    return data


def generate(preset: str | Path | Distribution, number: int) -> Scenario:
    """Draw ``number`` of a preset (name), distribution file (path) or :class:`Distribution`."""
    dist = preset if isinstance(preset, Distribution) else load_distribution(preset)
    data = draw_dict(dist, number)
    return parse_scenario(data, f"{data['name']} (generated from {dist.origin_file})")


def template_of(kind: str, table: str = "ground") -> str:
    """The ``table`` template a draw's kind tag names (``"PRESET:GROUND+AIR"``); a tag of
    another shape (a hand-written scenario's) is returned whole."""
    preset, colon, layout = kind.rpartition(":")
    ground, plus, air = layout.partition("+")
    if not (preset and colon and plus):
        return kind
    return ground if table == "ground" else air


class Strata:
    """The draws of one distribution taken template by template, for training blocks that
    hold each template equally often.

    With n templates of ``table`` weighted above zero, index k is the ``k // n``-th draw
    number (counting from ``start``) whose template is the ``k % n``-th, so any n consecutive
    indices hold one draw of each: a block of 30 default-preset draws holds 6 of each of its
    five ground templates, where 30 plain draws hold anywhere from none to a dozen of one.
    Within a template the draws are the distribution's own, in order. Draws are made once
    each, as far as the highest index asked for.
    """

    def __init__(self, dist: Distribution, table: str = "ground", start: int = 0) -> None:
        if table not in TEMPLATE_TABLES:
            raise ValueError(f"table: expected one of {list(TEMPLATE_TABLES)}, got {table!r}")
        self.dist, self.table, self.start, self.scanned = dist, table, start, start
        weights = dist.templates[table]
        self.names = tuple(n for n in TEMPLATE_TABLES[table] if weights[n] > 0)
        self.found: dict[str, list[int]] = {n: [] for n in self.names}

    def expected(self, index: int) -> float:
        """About where the draw at ``index`` lies, from the template weights, without drawing."""
        weights = self.dist.templates[self.table]
        name, j = self.names[index % len(self.names)], index // len(self.names)
        return self.start + (j + 1) * sum(weights.values()) / weights[name]

    def draw(self, index: int) -> int:
        """The draw number at ``index`` (a whole number >= 0)."""
        name, j = self.names[index % len(self.names)], index // len(self.names)
        while len(self.found[name]) <= j:
            kind = draw_dict(self.dist, self.scanned)["kind"]
            self.found[template_of(kind, self.table)].append(self.scanned)
            self.scanned += 1
        return self.found[name][j]


MAX_SITES = {"none": 0, "single_site": 1, "belt_gap": 5, "guarded_target": 1, "astride_route": 1}
MAX_FIGHTERS = {"none": 0, "patrol_near_home": 1, "patrol_over_area": 1, "crossing_patrols": 2}


def outside(dist: Distribution, scenario: Scenario) -> list[str]:
    """Why ``scenario`` is a mission ``dist`` never draws (empty if every checked feature lies
    inside its ranges): sizes, sensor, comms, fuel margin, start, time, threat counts."""
    sc, area, sensor = scenario, scenario.search_area, scenario.sensor
    need = fuel_need(sc)
    home = (sc.home.east, sc.home.north)
    start = math.hypot(sc.agent.east - home[0], sc.agent.north - home[1])
    features = [
        ("geometry", "area_distance_m", math.hypot(area.east - home[0], area.north - home[1])),
        ("geometry", "area_radius_m", area.radius),
        ("geometry", "waypoints", len(sc.route.waypoints)),
        ("sensor", "detect_range_m", sensor.detect_range),
        ("sensor", "classify_fraction", sensor.classify_range / sensor.detect_range),
        ("sensor", "field_of_view_deg", math.degrees(sensor.field_of_view)),
        ("sensor", "dwell_s", sensor.dwell_s),
        ("sensor", "wide_dwell_rate", sensor.wide_dwell_rate),
        ("comms", "range_m", sc.comms.range),
        ("comms", "transmit_s", sc.comms.transmit_s),
        ("fuel", "margin", need.margin),
    ]
    if start > sc.home.radius or dist.scalars["start"]["at_base"] == 0.0:
        features.append(("start", "airborne_distance_m", start))
    reasons = []
    for table, key, value in features:
        lo, hi = dist.range(table, key)
        if key == "area_distance_m":  # the area is moved off the route's end afterwards
            offset = dist.range("geometry", "area_offset_m")[1]
            lo, hi = max(0.0, lo - offset), hi + offset
        slack = 1e-6 + 0.01 * max(abs(lo), abs(hi))  # the files' rounding
        if not lo - slack <= value <= hi + slack:
            reasons.append(f"{table}.{key} = {value:.4g} outside [{lo:g}, {hi:g}]")
    floor, (f_lo, f_hi) = dist.scalars["limits"]["min_time_limit_s"], dist.range("limits",
                                                                                "time_factor")
    if not max(floor, f_lo * need.time_s) - 1.0 <= sc.limits.time_limit_s \
            <= max(floor, f_hi * need.time_s) + 1.0:
        reasons.append(f"limits.time_limit_s = {sc.limits.time_limit_s:g} outside "
                       f"max({floor:g}, [{f_lo:g}, {f_hi:g}] x the flight time)")
    sites = max(n for t, n in MAX_SITES.items() if dist.templates["ground"][t] > 0)
    fighters = max(n for t, n in MAX_FIGHTERS.items() if dist.templates["air"][t] > 0)
    if len(sc.ground_threats) > sites:
        reasons.append(f"{len(sc.ground_threats)} ground sites, more than its {sites}")
    if len(sc.air_threats) > fighters:
        reasons.append(f"{len(sc.air_threats)} fighters, more than its {fighters}")
    return reasons


def parse_name(name: str) -> tuple[str, int] | None:
    """``gen:PRESET~K`` -> (PRESET, K); None for names without the ``gen:`` prefix."""
    if not name.startswith(PREFIX):
        return None
    preset, tilde, number = name[len(PREFIX):].rpartition("~")
    if not tilde or not preset or not number.isdigit():
        raise ScenarioError(f"{name}: a generated mission is gen:PRESET~K (PRESET a preset name "
                            f"or distribution file, K a whole number), e.g. gen:default~7")
    return preset, int(number)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m recon_env.generator",
                                     description="Print a generated mission as scenario TOML.")
    parser.add_argument("preset", help=f"a preset ({', '.join(list_presets())}) or a "
                        "distribution TOML file")
    parser.add_argument("number", type=int, help="the draw number (a whole number >= 0)")
    args = parser.parse_args(argv)
    try:
        data = draw_dict(load_distribution(args.preset), args.number)
    except ScenarioError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    sys.stdout.write(f"# {data['name']}: python -m recon_env.generator {args.preset} "
                     f"{args.number}\n{tomli_w.dumps(data)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
