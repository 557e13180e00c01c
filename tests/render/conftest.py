"""Shared helpers: the example tree file, a flown episode, the text a map draws, and a strict
ACMI 2.1 reader."""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import pytest
from PIL import ImageDraw

import bt

TREE_FILE = Path(__file__).with_name("recon_tree.bt")


def fly(env, seed: int, steps: int | None = None, each_step=None) -> dict:
    """Fly the example tree on ``env`` (``steps`` decisions, or to the end); returns the last info.

    ``each_step(env)`` runs after every step."""
    vocab = env.unwrapped.vocabulary
    policy = bt.BTPolicy(bt.parse_file(TREE_FILE, vocab), vocab)
    obs, info = env.reset(seed=seed)
    policy.reset()
    n = 0
    while steps is None or n < steps:
        obs, _, terminated, truncated, info = env.step(policy(obs))
        n += 1
        if each_step is not None:
            each_step(env)
        if terminated or truncated:
            break
    return info


@pytest.fixture
def tree_file() -> Path:
    return TREE_FILE


@pytest.fixture(name="fly")
def fly_fixture():
    return fly


@pytest.fixture
def drawn_text(monkeypatch) -> list[str]:
    """Every string Pillow draws while the test runs."""
    texts: list[str] = []
    original = ImageDraw.ImageDraw.text

    def spy(self, xy, text, *args, **kwargs):
        texts.append(text)
        return original(self, xy, text, *args, **kwargs)

    monkeypatch.setattr(ImageDraw.ImageDraw, "text", spy)
    return texts


HEX_ID = re.compile(r"0|[1-9A-Fa-f][0-9A-Fa-f]*")
NUMBER = re.compile(r"[-+]?(\d+(\.\d*)?|\.\d+)([eE][-+]?\d+)?")
ISO_UTC = re.compile(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d(\.\d+)?Z")
TAGS = {"Air", "Ground", "Sea", "Weapon", "Sensor", "Navaid", "Misc", "Static", "Heavy",
        "Medium", "Light", "Minor", "FixedWing", "Rotorcraft", "Armor", "AntiAircraft",
        "Vehicle", "Watercraft", "Human", "Biologic", "Missile", "Rocket", "Bomb", "Torpedo",
        "Projectile", "Beam", "Decoy", "Building", "Bullseye", "Waypoint", "Tank", "Warship",
        "AircraftCarrier", "Submarine", "Infantry", "Parachutist", "Shell", "Bullet", "Grenade",
        "Flare", "Chaff", "SmokeGrenade", "Aerodrome", "Container", "Shrapnel", "Explosion"}
COLOURS = {"Red", "Orange", "Yellow", "Green", "Cyan", "Blue", "Violet"}
EVENTS = {"Message", "Bookmark", "Debug", "LeftArea", "Destroyed", "TakenOff", "Landed",
          "Timeout"}


@dataclass
class Track:
    """One object as a reader would rebuild it: absolute transform and properties over time."""

    created: float
    props: dict[str, str] = field(default_factory=dict)
    transform: list[float] | None = None
    samples: list[tuple[float, list[float]]] = field(default_factory=list)
    removed: float | None = None


@dataclass
class Acmi:
    globals: dict[str, str]
    objects: dict[int, Track]
    events: list[tuple[float, str, list[int], str]]
    times: list[float]


def parse_acmi(text: str) -> Acmi:
    """A strict reader of the ACMI 2.1 text format; any deviation is an AssertionError."""
    assert "\r" not in text, "lines must end with LF"
    lines = text.split("\n")
    assert lines[0] == "FileType=text/acmi/tacview" and lines[1] == "FileVersion=2.1"
    assert lines[-1] == "", "the file ends with a line break"
    glob: dict[str, str] = {}
    objects: dict[int, Track] = {}
    events: list = []
    times: list[float] = []
    ref_lon = ref_lat = None
    for number, line in enumerate(lines[2:-1], start=3):
        where = f"line {number}: {line!r}"
        if line.startswith("#"):
            assert NUMBER.fullmatch(line[1:]), where
            t = float(line[1:])
            assert not times or t > times[-1], f"{where}: time frames must increase"
            times.append(t)
            continue
        if line.startswith("-"):
            assert HEX_ID.fullmatch(line[1:]), where
            oid = int(line[1:], 16)
            assert oid in objects and objects[oid].removed is None, f"{where}: unknown object"
            objects[oid].removed = times[-1]
            continue
        ident, _, rest = line.partition(",")
        assert HEX_ID.fullmatch(ident) and rest, where
        oid = int(ident, 16)
        props = [p.replace("\\,", ",") for p in re.split(r"(?<!\\),", rest)]
        for prop in props:
            key, eq, value = prop.partition("=")
            assert eq and re.fullmatch(r"[A-Za-z][A-Za-z0-9]*", key), f"{where}: {prop!r}"
            if oid == 0:
                if key == "Event":
                    kind, *ids, message = value.split("|")
                    assert kind in EVENTS, f"{where}: event type {kind!r}"
                    assert all(HEX_ID.fullmatch(i) and int(i, 16) in objects for i in ids), where
                    events.append((times[-1] if times else 0.0, kind,
                                   [int(i, 16) for i in ids], message))
                else:
                    glob[key] = value
                    if key == "ReferenceLongitude":
                        ref_lon = float(value)
                    elif key == "ReferenceLatitude":
                        ref_lat = float(value)
                continue
            assert times, f"{where}: object data before the first time frame"
            track = objects.setdefault(oid, Track(times[-1]))
            assert track.removed is None, f"{where}: object used after its removal"
            if key != "T":
                track.props[key] = value
                continue
            parts = value.split("|")
            assert len(parts) in (3, 5, 6, 9), f"{where}: {len(parts)} T components"
            assert all(p == "" or NUMBER.fullmatch(p) for p in parts), where
            if track.transform is None:
                assert all(parts), f"{where}: an object's first transform is complete"
                track.transform = [0.0] * len(parts)
            assert len(parts) == len(track.transform), f"{where}: T notation changed"
            for i, p in enumerate(parts):
                if p:
                    track.transform[i] = float(p) + ((ref_lon if i == 0 else ref_lat)
                                                     if i < 2 else 0.0)
            track.samples.append((times[-1], list(track.transform)))
    assert ISO_UTC.fullmatch(glob.get("ReferenceTime", "")), "ReferenceTime"
    assert ref_lon is not None and ref_lat is not None, "reference longitude and latitude"
    for oid, track in objects.items():
        for key in ("Name", "Type", "Color"):
            assert key in track.props, f"object {oid:X} has no {key}"
        assert set(track.props["Type"].split("+")) <= TAGS, track.props["Type"]
        assert track.props["Color"] in COLOURS, track.props["Color"]
        assert track.transform is not None, f"object {oid:X} has no position"
    return Acmi(glob, objects, events, times)


@pytest.fixture(name="parse_acmi")
def parse_acmi_fixture():
    return parse_acmi
