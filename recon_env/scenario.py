"""Scenarios: TOML files validated on load into frozen dataclasses.

The schema (every field, unit and default) is documented in docs/scenarios.md. Angles are
written in degrees in the files (``*_deg``) and stored in radians; everything else is SI.
A malformed file raises :class:`ScenarioError` naming the file and the field.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

BUILTIN_DIR = "scenarios"
VALIDATION_PREFIX = "validation:"  # names a file of the validation set
_REQUIRED = object()
MAX_DISTANCE_M = 1.0e6  # positions, ranges and radii: within 1,000 km


class ScenarioError(ValueError):
    """A scenario file or table is malformed; the message names the file and field."""


@dataclass(frozen=True)
class KillModel:
    """How a threat kills: after ``seconds`` of cumulative engagement ("exposure"), or with
    probability ``per_second`` for each second engaged ("probability", seeded per episode)."""

    model: str = "exposure"
    seconds: float = 30.0
    per_second: float = 0.0


@dataclass(frozen=True)
class GroundThreat:
    name: str
    east: float
    north: float
    detection_radius: float
    tracking_radius: float
    engagement_radius: float
    kill: KillModel
    jitter: float = 0.0


@dataclass(frozen=True)
class AirThreat:
    name: str
    route: tuple[tuple[float, float], ...]
    altitude: float
    speed: float
    radar_range: float
    track_range: float
    weapon_range: float
    radar_cone: float
    kill: KillModel
    jitter: float = 0.0
    controllable: bool = False


@dataclass(frozen=True)
class Agent:
    name: str
    east: float
    north: float
    altitude: float
    heading: float
    speed: float
    fuel_kg: float
    cruise_speed: float = 220.0


@dataclass(frozen=True)
class Home:
    east: float
    north: float
    radius: float = 3000.0


@dataclass(frozen=True)
class Route:
    waypoints: tuple[tuple[float, float, float], ...]
    capture_radius: float = 2000.0


@dataclass(frozen=True)
class SearchArea:
    east: float
    north: float
    radius: float
    target_east: float
    target_north: float
    randomize_target: bool = True


@dataclass(frozen=True)
class Sensor:
    detect_range: float = 6000.0
    classify_range: float = 5000.0
    field_of_view: float = math.radians(240.0)
    dwell_s: float = 20.0
    wide_dwell_rate: float = 0.25
    threat_warning_range: float = 60000.0


@dataclass(frozen=True)
class Comms:
    range: float = 30000.0
    transmit_s: float = 10.0


@dataclass(frozen=True)
class Score:
    """Weights of the mission score (see docs/scenarios.md, "Mission score")."""

    detected: float = 1.0
    classified: float = 1.0
    reported: float = 1.0
    returned: float = 1.0
    aborted: float = 0.5
    fuel: float = 0.25
    time: float = 0.25
    exposure: float = 0.5
    exposure_level_weights: tuple[float, float, float] = (1.0, 2.0, 4.0)
    exposure_scale_s: float = 120.0


@dataclass(frozen=True)
class Limits:
    time_limit_s: float = 1800.0
    min_altitude: float = 150.0
    max_altitude: float = 12000.0
    bingo_margin: float = 1.3
    reserve_fuel_kg: float = 200.0
    cruise_burn_kg_s: float = 0.38
    min_speed: float = 150.0
    max_speed: float = 300.0


@dataclass(frozen=True)
class Scenario:
    name: str
    description: str
    origin_lat_deg: float
    origin_lon_deg: float
    agent: Agent
    home: Home
    route: Route
    search_area: SearchArea
    sensor: Sensor
    comms: Comms
    score: Score
    limits: Limits
    ground_threats: tuple[GroundThreat, ...] = ()
    air_threats: tuple[AirThreat, ...] = ()
    wingmen: tuple[Agent, ...] = ()
    kind: str = ""  # a tag results are grouped by (the generator's "PRESET:GROUND+AIR")
    source: str = field(default="<memory>", compare=False)

    @property
    def agents(self) -> tuple[Agent, ...]:
        """Every blue aircraft: the lead ``[agent]`` first, then the ``[[blue_agents]]``."""
        return (self.agent, *self.wingmen)


def _coordinate(x: Any) -> bool:
    return (isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)
            and abs(x) <= MAX_DISTANCE_M)


class _Table:
    """Reads typed fields from one TOML table and rejects unknown keys."""

    def __init__(self, data: Any, where: str, source: str):
        if not isinstance(data, dict):
            raise ScenarioError(f"{source}: [{where}] must be a table, got {type(data).__name__}")
        self.data, self.where, self.source = data, where, source
        self.used: set[str] = set()

    def _fail(self, key: str, msg: str) -> ScenarioError:
        return ScenarioError(f"{self.source}: {self.where}.{key}: {msg}")

    def get(self, key: str, default: Any = _REQUIRED) -> Any:
        self.used.add(key)
        if key not in self.data:
            if default is _REQUIRED:
                raise self._fail(key, "required field is missing")
            return default
        return self.data[key]

    def number(self, key: str, default: Any = _REQUIRED, lo: float | None = None,
               hi: float | None = None, positive: bool = False) -> float:
        value = self.get(key, default)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self._fail(key, f"expected a number, got {value!r}")
        value = float(value)
        if not math.isfinite(value):
            raise self._fail(key, f"expected a finite number, got {value!r}")
        if positive and value <= 0:
            raise self._fail(key, f"expected a positive number, got {value!r}")
        if key.endswith("_m") and abs(value) > MAX_DISTANCE_M:
            raise self._fail(key, f"expected at most {MAX_DISTANCE_M:g} m in magnitude, "
                             f"got {value!r}")
        if (lo is not None and value < lo) or (hi is not None and value > hi):
            raise self._fail(key, f"expected a number in [{lo}, {hi}], got {value!r}")
        return value

    def angle(self, key: str, default: Any = _REQUIRED, lo: float = -360.0,
              hi: float = 360.0) -> float:
        return math.radians(self.number(key, default, lo, hi))

    def text(self, key: str, default: Any = _REQUIRED) -> str:
        value = self.get(key, default)
        if not isinstance(value, str):
            raise self._fail(key, f"expected a string, got {value!r}")
        return value

    def flag(self, key: str, default: Any = _REQUIRED) -> bool:
        value = self.get(key, default)
        if not isinstance(value, bool):
            raise self._fail(key, f"expected true or false, got {value!r}")
        return value

    def points(self, key: str, dims: int, min_count: int = 1) -> tuple[tuple[float, ...], ...]:
        value = self.get(key)
        if not isinstance(value, list) or len(value) < min_count:
            raise self._fail(key, f"expected a list of at least {min_count} [{dims} numbers]")
        out = []
        for i, p in enumerate(value):
            ok = isinstance(p, list) and len(p) == dims and all(_coordinate(x) for x in p)
            if not ok:
                raise self._fail(f"{key}[{i}]", f"expected [{dims} finite numbers of at most "
                                     f"{MAX_DISTANCE_M:g} m], got {p!r}")
            out.append(tuple(float(x) for x in p))
        return tuple(out)

    def point(self, key: str, dims: int = 2) -> tuple[float, ...]:
        value = self.get(key)
        ok = isinstance(value, list) and len(value) == dims and all(_coordinate(x)
                                                                     for x in value)
        if not ok:
            raise self._fail(key, f"expected [{dims} finite numbers of at most "
                             f"{MAX_DISTANCE_M:g} m], got {value!r}")
        return tuple(float(x) for x in value)

    def sub(self, key: str, required: bool = True) -> _Table:
        return _Table(self.get(key) if required else self.get(key, {}),
                      f"{self.where}.{key}" if self.where else key, self.source)

    def items(self, key: str) -> list[_Table]:
        value = self.get(key, [])
        if not isinstance(value, list):
            raise self._fail(key, "expected an array of tables ([[...]])")
        return [_Table(v, f"{key}[{i}]", self.source) for i, v in enumerate(value)]

    def done(self) -> None:
        unknown = sorted(set(self.data) - self.used)
        if unknown:
            where = f"[{self.where}]" if self.where else "top level"
            known = ", ".join(sorted(self.used))
            raise ScenarioError(
                f"{self.source}: {where}: unknown field(s) {', '.join(unknown)}; known: {known}")


def _kill(t: _Table) -> KillModel:
    k = t.sub("kill", required=False)
    model = k.text("model", "exposure")
    if model not in ("exposure", "probability"):
        raise k._fail("model", f"expected 'exposure' or 'probability', got {model!r}")
    km = KillModel(model=model, seconds=k.number("seconds", 30.0, positive=True),
                   per_second=k.number("per_second", 0.0, lo=0.0, hi=1.0))
    k.done()
    return km


def _agent(a: _Table, default_name: str | None) -> Agent:
    agent = Agent(name=a.text("name", default_name) if default_name else a.text("name"),
                  east=a.number("east_m"), north=a.number("north_m"),
                  altitude=a.number("altitude_m", positive=True),
                  heading=a.angle("heading_deg"), speed=a.number("speed_mps", positive=True),
                  fuel_kg=a.number("fuel_kg", positive=True),
                  cruise_speed=a.number("cruise_speed_mps", 220.0, positive=True))
    a.done()
    return agent


def _ground_threat(t: _Table) -> GroundThreat:
    g = GroundThreat(
        name=t.text("name"), east=t.number("east_m"), north=t.number("north_m"),
        detection_radius=t.number("detection_radius_m", positive=True),
        tracking_radius=t.number("tracking_radius_m", positive=True),
        engagement_radius=t.number("engagement_radius_m", positive=True),
        kill=_kill(t), jitter=t.number("jitter_m", 0.0, lo=0.0))
    if not g.detection_radius >= g.tracking_radius >= g.engagement_radius:
        raise ScenarioError(f"{t.source}: {t.where}: expected detection_radius_m >= "
                            "tracking_radius_m >= engagement_radius_m")
    t.done()
    return g


def _air_threat(t: _Table) -> AirThreat:
    a = AirThreat(
        name=t.text("name"), route=t.points("route", 2, min_count=2),
        altitude=t.number("altitude_m", positive=True), speed=t.number("speed_mps", positive=True),
        radar_range=t.number("radar_range_m", positive=True),
        track_range=t.number("track_range_m", positive=True),
        weapon_range=t.number("weapon_range_m", positive=True),
        radar_cone=t.angle("radar_cone_deg", 120.0, lo=1.0, hi=360.0),
        kill=_kill(t), jitter=t.number("route_jitter_m", 0.0, lo=0.0),
        controllable=t.flag("controllable", False))
    if not a.radar_range >= a.track_range >= a.weapon_range:
        raise ScenarioError(f"{t.source}: {t.where}: expected radar_range_m >= track_range_m "
                            ">= weapon_range_m")
    t.done()
    return a


def parse_scenario(data: dict[str, Any], source: str = "<memory>") -> Scenario:
    """Validate a scenario given as a TOML-shaped dict (``source`` names it in errors)."""
    top = _Table(data, "", source)
    origin = top.sub("origin")
    lat, lon = origin.number("lat_deg", lo=-89.0, hi=89.0), origin.number("lon_deg", lo=-180.0,
                                                                           hi=180.0)
    origin.done()
    agent = _agent(top.sub("agent"), "blue_0")
    wingmen = tuple(_agent(t, None) for t in top.items("blue_agents"))
    h = top.sub("home")
    home = Home(east=h.number("east_m"), north=h.number("north_m"),
                radius=h.number("radius_m", 3000.0, positive=True))
    h.done()
    r = top.sub("route")
    route = Route(waypoints=r.points("waypoints", 3),
                  capture_radius=r.number("capture_radius_m", 2000.0, positive=True))
    r.done()
    s = top.sub("search_area")
    centre, target = s.point("center_m"), s.point("target_m")
    search = SearchArea(east=centre[0], north=centre[1],
                        radius=s.number("radius_m", positive=True),
                        target_east=target[0], target_north=target[1],
                        randomize_target=s.flag("randomize_target", True))
    s.done()
    if math.hypot(search.target_east - search.east,
                  search.target_north - search.north) > search.radius:
        raise ScenarioError(f"{source}: search_area.target_m: outside the search area radius")
    se = top.sub("sensor", required=False)
    sensor = Sensor(detect_range=se.number("detect_range_m", 6000.0, lo=100.0),
                    classify_range=se.number("classify_range_m", 5000.0, lo=100.0),
                    field_of_view=se.angle("field_of_view_deg", 240.0, lo=1.0, hi=360.0),
                    dwell_s=se.number("dwell_s", 20.0, lo=0.0),
                    wide_dwell_rate=se.number("wide_dwell_rate", 0.25, lo=0.0, hi=1.0),
                    threat_warning_range=se.number("threat_warning_range_m", 60000.0,
                                                   positive=True))
    se.done()
    c = top.sub("comms", required=False)
    comms = Comms(range=c.number("range_m", 30000.0, positive=True),
                  transmit_s=c.number("transmit_s", 10.0, lo=0.0))
    c.done()
    sc = top.sub("score", required=False)
    levels = sc.get("exposure_level_weights", [1.0, 2.0, 4.0])
    if (not isinstance(levels, list) or len(levels) != 3
            or not all(isinstance(x, (int, float)) and x >= 0 for x in levels)):
        raise sc._fail("exposure_level_weights", "expected 3 non-negative numbers "
                       "(detected, tracked, engaged)")
    score = Score(**{k: sc.number(k, getattr(Score, k), lo=0.0) for k in
                     ("detected", "classified", "reported", "returned", "aborted", "fuel",
                      "time", "exposure")},
                  exposure_level_weights=tuple(float(x) for x in levels),
                  exposure_scale_s=sc.number("exposure_scale_s", 120.0, positive=True))
    sc.done()
    if score.aborted > 0 and score.aborted >= score.detected:
        raise sc._fail("aborted", f"expected below score.detected ({score.detected:g}), so that "
                       f"turning home at once never pays more than finding the target; got "
                       f"{score.aborted:g}")
    li = top.sub("limits", required=False)
    limits = Limits(time_limit_s=li.number("time_limit_s", 1800.0, positive=True),
                    min_altitude=li.number("min_altitude_m", 150.0, positive=True),
                    max_altitude=li.number("max_altitude_m", 12000.0, positive=True),
                    bingo_margin=li.number("bingo_margin", 1.3, lo=1.0),
                    reserve_fuel_kg=li.number("reserve_fuel_kg", 200.0, lo=0.0),
                    cruise_burn_kg_s=li.number("cruise_burn_kg_s", 0.38, positive=True),
                    min_speed=li.number("min_speed_mps", 150.0, positive=True),
                    max_speed=li.number("max_speed_mps", 300.0, positive=True))
    li.done()
    if limits.min_altitude >= limits.max_altitude:
        raise ScenarioError(f"{source}: limits: min_altitude_m must be below max_altitude_m")
    if limits.min_speed >= limits.max_speed:
        raise ScenarioError(f"{source}: limits: min_speed_mps must be below max_speed_mps")
    scen = Scenario(
        name=top.text("name"), description=top.text("description", ""),
        kind=top.text("kind", ""),
        origin_lat_deg=lat, origin_lon_deg=lon, agent=agent, home=home, route=route,
        search_area=search, sensor=sensor, comms=comms, score=score, limits=limits,
        ground_threats=tuple(_ground_threat(t) for t in top.items("ground_threats")),
        air_threats=tuple(_air_threat(t) for t in top.items("air_threats")), wingmen=wingmen,
        source=source)
    top.done()
    names = [a.name for a in scen.agents] + [a.name for a in scen.air_threats]
    duplicated = sorted({n for n in names if names.count(n) > 1})
    if duplicated:
        raise ScenarioError(f"{source}: agent and air-threat names must be unique; repeated: "
                            f"{', '.join(duplicated)}")
    return scen


def list_scenarios() -> list[str]:
    """Names of the built-in scenarios."""
    root = resources.files("recon_env") / BUILTIN_DIR
    return sorted(p.name[:-5] for p in root.iterdir() if p.name.endswith(".toml"))


def load_scenario(name_or_path: str | Path | Scenario) -> Scenario:
    """Load a built-in scenario by name, a scenario TOML file by path, ``NAME~K``: variant K
    of either (:mod:`recon_env.variants`), ``gen:PRESET~K``: draw K of the mission generator
    (:mod:`recon_env.generator`), or ``validation:[VERSION/]STEM``: a file of the validation set
    (:mod:`recon_env.handwritten`)."""
    if isinstance(name_or_path, Scenario):
        return name_or_path
    text_name = str(name_or_path)
    from recon_env import generator

    generated = generator.parse_name(text_name)
    if generated is not None:
        return generator.generate(*generated)
    if text_name.startswith(VALIDATION_PREFIX):
        from recon_env.handwritten import VALIDATION

        return load_scenario(VALIDATION.path_of(text_name))
    base_name, tilde, variant = text_name.rpartition("~")
    if tilde and not text_name.endswith(".toml"):
        if not variant.isdigit():
            raise ScenarioError(f"{text_name}: a variant is NAME~K with K a whole number")
        from recon_env.variants import scenario_variant

        return scenario_variant(load_scenario(base_name), int(variant))
    builtin = resources.files("recon_env") / BUILTIN_DIR / f"{text_name}.toml"
    if not text_name.endswith(".toml") and builtin.is_file():
        source, raw = f"{text_name}.toml (built-in)", builtin.read_text(encoding="utf-8")
    else:
        path = Path(name_or_path)
        if not path.is_file():
            raise ScenarioError(f"{path}: no such scenario file, and not a built-in scenario "
                                f"(built-ins: {', '.join(list_scenarios())})")
        try:
            source, raw = str(path), path.read_text(encoding="utf-8")
        except UnicodeDecodeError as exc:
            raise ScenarioError(f"{path}: not UTF-8 text (byte {exc.start}: {exc.reason})") \
                from exc
    try:
        data = tomllib.loads(raw)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"{source}: not valid TOML: {exc}") from exc
    return parse_scenario(data, source)
