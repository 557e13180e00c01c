"""Scenario variants for robustness: threats and target moved, routes changed, extra threats,
generated reproducibly from a seed and a base scenario.

``load_scenario("scenario3~7")`` is variant 7 of scenario3. Convention: seeds from 1000 up are
the held-out variants (``baselines.compare --heldout``), never to be trained on; train on a
family of variants with seeds below 1000.

Each variant keeps the base scenario's mission geometry recognisable (same home, similar
distances) but moves everything a tree could have memorised: the search area (and so the
target), every ground site, every enemy patrol route and the route waypoints; with probability
one half it adds a SAM site between the route's end and the search area.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from recon_env.scenario import GroundThreat, KillModel, Scenario
from recon_env.seeds import VARIANT_HELDOUT

FAMILY = "~*"  # "NAME~*" names the family of NAME's variants (a fitness plays variant k on seed k)


def family_member(name: str, k: int) -> str:
    """Member ``k`` of a family (``NAME~*`` -> ``NAME~k``, ``gen:PRESET~*`` -> ``gen:PRESET~k``);
    a plain scenario name is itself."""
    return f"{name.removesuffix(FAMILY)}~{k}" if name.endswith(FAMILY) else name


def _offset(rng: np.random.Generator, lo: float, hi: float) -> tuple[float, float]:
    r, a = lo + (hi - lo) * rng.random(), rng.random() * 2.0 * math.pi
    return r * math.sin(a), r * math.cos(a)


def scenario_variant(base: Scenario, seed: int) -> Scenario:
    """One variant of ``base``, fully determined by ``seed``."""
    rng = np.random.default_rng([seed, 0x5EED])
    area = base.search_area
    de, dn = _offset(rng, 3000.0, 9000.0)
    te, tn = _offset(rng, 0.0, 0.8 * area.radius)
    search = dataclasses.replace(area, east=area.east + de, north=area.north + dn,
                                 target_east=area.east + de + te,
                                 target_north=area.north + dn + tn)
    waypoints = []
    for e, n, alt in base.route.waypoints:
        oe, on = _offset(rng, 1000.0, 5000.0)
        waypoints.append((e + oe, n + on, alt))
    route = dataclasses.replace(base.route, waypoints=tuple(waypoints))
    ground = []
    for g in base.ground_threats:
        oe, on = _offset(rng, 2000.0, 8000.0)
        ground.append(dataclasses.replace(g, east=g.east + oe, north=g.north + on))
    air = []
    for a in base.air_threats:
        oe, on = _offset(rng, 2000.0, 8000.0)
        air.append(dataclasses.replace(a, route=tuple((e + oe, n + on) for e, n in a.route)))
    if rng.random() < 0.5:
        last = waypoints[-1]
        f = 0.3 + 0.4 * rng.random()
        ground.append(GroundThreat(
            name="sam-extra", east=last[0] + f * (search.east - last[0]) + 6000.0 * (
                rng.random() - 0.5),
            north=last[1] + f * (search.north - last[1]), detection_radius=16000.0,
            tracking_radius=9000.0, engagement_radius=4500.0,
            kill=KillModel("exposure", seconds=12.0), jitter=1000.0))
    return dataclasses.replace(base, name=f"{base.name}~{seed}", search_area=search,
                               route=route, ground_threats=tuple(ground), air_threats=tuple(air),
                               source=f"{base.source} (variant {seed})")


def heldout_variants(base: Scenario, count: int,
                     first_seed: int = VARIANT_HELDOUT.start) -> list[Scenario]:
    """``count`` held-out variants of ``base`` with seeds ``first_seed``, ``first_seed + 1``..."""
    return [scenario_variant(base, first_seed + k) for k in range(count)]
