"""The flight-model interface that every backend of Recon-v0 implements.

The world asks a flight model for one thing: fly these setpoints for this many
seconds, then tell me where you are. Backends integrate at their own physics
rate inside :meth:`FlightModel.advance`, so per-physics-step work stays inside
the backend (for JSBSim: inside the FDM's C++ loop).

Frame and units: local east-north-up metres around the scenario's geodetic
origin; heading in radians clockwise from north in [-pi, pi); speeds in m/s
(true airspeed); fuel in kg.

Compiled by ``setup.py`` (Cython, pure-Python mode): :class:`AircraftState` and
:class:`Setpoint` then are extension-type dataclasses with C double fields, built some ten
times faster than Python dataclasses (two or three of them per decision step, in a step that
must run some 50 times faster than the JSBSim one). Interpreted, they are plain dataclasses;
fields given as ints or numpy floats become Python floats only when compiled.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import cython


@cython.dataclasses.dataclass
@cython.cclass
class AircraftState:
    """Kinematic state of one aircraft, SI units, ENU frame."""

    east: float
    north: float
    altitude: float
    heading: float
    speed: float
    fuel_kg: float
    bank: float = 0.0
    pitch: float = 0.0
    climb_rate: float = 0.0


# AircraftState's fields, in order: the names under which the world and the kinematic model
# keep the state as C fields (state_of and hold_state copy them).
STATE_FIELDS = ("east", "north", "altitude", "heading", "speed", "fuel_kg", "bank", "pitch",
                "climb_rate")


def state_of(holder: object) -> AircraftState:
    """A new AircraftState of the state fields an object keeps (:data:`STATE_FIELDS`)."""
    return AircraftState(*[getattr(holder, name) for name in STATE_FIELDS])


def hold_state(holder: object, state: AircraftState) -> None:
    """Copy an AircraftState into the state fields an object keeps."""
    for name in STATE_FIELDS:
        setattr(holder, name, getattr(state, name))


@cython.dataclasses.dataclass(frozen=True)
@cython.cclass
class Setpoint:
    """What the guidance asks the autopilot to hold."""

    heading: float
    altitude: float
    speed: float


@dataclass(frozen=True)
class StartState:
    """Initial conditions handed to a flight model on reset."""

    east: float
    north: float
    altitude: float
    heading: float
    speed: float
    fuel_kg: float
    origin_lat_deg: float
    origin_lon_deg: float


class FlightModel(Protocol):
    """A backend that flies the agent aircraft.

    ``fault`` is None while the aircraft is flyable; otherwise a short reason
    (``"crashed"``, ``"fuel_out"``, ``"nan_state"``, ``"envelope"``) that ends the
    episode. ``advance`` never raises for a flight fault: it sets ``fault``.
    """

    state: AircraftState
    fault: str | None

    def reset(self, start: StartState) -> AircraftState: ...

    def advance(self, setpoint: Setpoint, duration: float) -> AircraftState: ...

    def close(self) -> None: ...
