"""The mission record: what an episode of Recon-v0 achieved, typed, from its final info.

``MissionRecord.from_info(info)`` reads ``info["mission"]`` (written by
:meth:`recon_env.world.World.summary` at episode end); every consumer (GE's recon fitness,
``baselines.compare``, replays, PPO evaluation) reads missions through it.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from recon_env.world import TIERS


@dataclass(frozen=True)
class MissionRecord:
    """Outcome, score, tiers reached, fuel, time and exposure of one single-aircraft mission."""

    outcome: str
    score: float
    detected: bool
    classified: bool
    reported: bool
    returned: bool
    fuel_used_kg: float
    sim_time: float
    exposure_detected_s: float
    exposure_tracked_s: float
    exposure_engaged_s: float
    killed_by: str | None
    target_guarded_by: str | None
    distance_flown_m: float
    kind: str = ""

    @property
    def success(self) -> bool:
        return self.outcome == "success"

    @property
    def tiers(self) -> dict[str, bool]:
        return {t: getattr(self, t) for t in TIERS}

    @classmethod
    def from_info(cls, info: Mapping[str, Any], kind: str = "") -> MissionRecord:
        """From an episode's final ``info`` (or its ``info["mission"]``); ``kind`` is the
        scenario's kind tag. A team mission's figures are its lead aircraft's."""
        m = info.get("mission", info)
        lead = m.get("agents", {}).get(next(iter(m.get("agents", {})), None), {})
        exposure = m.get("exposure_s", lead.get("exposure_s", {}))
        tiers = m["tiers"]
        return cls(
            outcome=m["outcome"], score=float(m["score"]),
            **{t: bool(tiers[t]) for t in TIERS},
            fuel_used_kg=float(m.get("fuel_used_kg", lead.get("fuel_used_kg", 0.0))),
            sim_time=float(m["sim_time"]),
            exposure_detected_s=float(exposure.get("detected", 0.0)),
            exposure_tracked_s=float(exposure.get("tracked", 0.0)),
            exposure_engaged_s=float(exposure.get("engaged", 0.0)),
            killed_by=m.get("killed_by", lead.get("killed_by")),
            target_guarded_by=m.get("target_guarded_by"),
            distance_flown_m=float(m.get("distance_flown_m", lead.get("distance_flown_m", 0.0))),
            kind=kind)
