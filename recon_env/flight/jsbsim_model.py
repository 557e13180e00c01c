"""JSBSim F-16 backend of the Recon-v0 flight-model interface.

The agent aircraft is the F-16 that the ``jsbsim`` PyPI package ships. The
autopilot that turns heading/altitude/speed setpoints into stick, rudder and
throttle is our JSBSim system ``recon_autopilot.xml`` (package data beside this
module); it runs inside the FDM's C++ loop, so :meth:`JSBSimFlightModel.advance`
only writes three setpoint properties, calls ``fdm.run()`` once per physics
step, and reads the state back once at the end.

To add the system without committing JSBSim's files, the packaged ``aircraft/f16``
folder is copied at run time into a cache directory keyed by the JSBSim version
and a digest of our system file, one ``<system file="recon_autopilot"/>`` line
is inserted in front of the model's ``<flight_control>`` (so the autopilot runs
before the FCS in every frame), and our XML goes into its ``Systems/``.

Frame: positions are the local east-north of the ground point below the aircraft
in the tangent plane at the scenario's geodetic origin (WGS84), so a vertical
climb never moves the aircraft horizontally; altitude is geodetic height (JSBSim's
ground is at zero); heading is measured clockwise from the origin's north (true
heading plus the meridian convergence). These few lines of geodesy are written
here because the conversion is needed once per decision step and pulls in nothing.

Resets are bitwise reproducible: the initial conditions go in as a JSBSim v2 IC
file (ECEF position, local Euler angles, body velocity) that depends on the start
alone, the few properties that flight-control components carry from frame to
frame are written to fixed values, and the IC is run twice (see :meth:`reset`).
"""

from __future__ import annotations

import hashlib
import math
import os
import shutil
import socket
import tempfile
import weakref
from importlib import resources
from pathlib import Path

import jsbsim
import psutil

from recon_env.flight.base import AircraftState, Setpoint, StartState
from recon_env.geometry import LocalFrame, ecef_m

FT = 0.3048
LB = 0.45359237
AUTOPILOT_SYSTEM = "recon_autopilot"
SUPPORTED_AIRCRAFT = ("f16",)
# F-16 tank capacities (lbs) in tank-index order: two internal, two external.
F16_TANK_CAPACITY_LBS = (3486.0, 3486.0, 2991.0, 2991.0)
# Properties outside fcs/ that flight-control components read before they are
# recomputed in a frame (the gear actuator reads its own last output; our autopilot reads
# its PID outputs). reset() writes them to these values, after the fcs/ properties of the
# freshly loaded model, so no episode's last frame leaks into the next one's start.
# F-16 specific, like the tank layout.
F16_CARRIED_PROPERTIES = {
    "gear/gear-cmd-norm": 0.0,
    "gear/gear-pos-norm": 0.0,
    "ap/pull-cmd": 0.0,
    "ap/throttle-cmd": 0.0,
}
# Read once at the end of every advance(), in this order (see _read_state).
STATE_PROPERTIES = (
    "position/lat-geod-rad",
    "position/long-gc-rad",
    "position/geod-alt-ft",
    "attitude/psi-rad",
    "attitude/phi-rad",
    "attitude/theta-rad",
    "velocities/vtrue-fps",
    "velocities/h-dot-fps",
    *(f"propulsion/tank[{i}]/contents-lbs" for i in range(4)),
    "ap/fault-code",
)
SETPOINT_PROPERTIES = ("ap/heading-setpoint-rad", "ap/altitude-setpoint-m", "ap/speed-setpoint-mps")
FAULTS = {1.0: "crashed", 2.0: "envelope", 3.0: "fuel_out"}

class JSBSimSetupError(RuntimeError):
    """The JSBSim aircraft data could not be prepared or loaded."""


def _autopilot_xml() -> bytes:
    return resources.files("recon_env.flight").joinpath(f"{AUTOPILOT_SYSTEM}.xml").read_bytes()


def _cache_root() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "recon_env"


def scratch_dir(cache_root: Path | None = None) -> Path:
    """A new per-process folder under ``<cache>/scratch`` (named ``HOST-PID-...``) for the
    initial-conditions file; the folders of processes of this host that are gone (a SIGKILL
    leaves its folder behind) are swept first."""
    root = (cache_root or _cache_root()) / "scratch"
    root.mkdir(parents=True, exist_ok=True)
    host = socket.gethostname()
    for folder in root.iterdir():
        owner, _, pid = folder.name.rpartition("-")[0].rpartition("-")  # HOST-PID-random
        gone = pid.isdigit() and int(pid) != os.getpid() and not psutil.pid_exists(int(pid))
        if owner == host and gone:
            shutil.rmtree(folder, ignore_errors=True)
    return Path(tempfile.mkdtemp(prefix=f"{host}-{os.getpid()}-", dir=root))


def prepare_aircraft_dir(aircraft: str = "f16", cache_root: Path | None = None) -> Path:
    """Return a directory holding ``aircraft`` with our autopilot system added.

    Created once per (JSBSim version, model file, system file) in ``cache_root``
    (default ``$XDG_CACHE_HOME/recon_env`` or ``~/.cache/recon_env``); creation
    builds in a temporary sibling and renames it into place, so concurrent
    processes never see a half-written folder.
    """
    if aircraft not in SUPPORTED_AIRCRAFT:
        raise ValueError(f"aircraft: expected one of {SUPPORTED_AIRCRAFT}, got {aircraft!r}")
    source = Path(jsbsim.get_default_root_dir()) / "aircraft" / aircraft
    model_file = source / f"{aircraft}.xml"
    if not model_file.is_file():
        raise JSBSimSetupError(f"{model_file}: packaged aircraft model not found")
    system_xml = _autopilot_xml()
    model_xml = model_file.read_text(encoding="utf-8")
    digest = hashlib.sha256(system_xml + model_xml.encode()).hexdigest()[:12]
    parent = (cache_root or _cache_root()) / f"jsbsim-{jsbsim.__version__}-{digest}"
    final = parent / aircraft
    if (final / f"{aircraft}.xml").is_file():
        return parent
    marker = "<flight_control"
    if model_xml.count(marker) != 1:
        raise JSBSimSetupError(f"{model_file}: expected one {marker}> element to insert before")
    patched = model_xml.replace(marker, f'<system file="{AUTOPILOT_SYSTEM}"/>\n {marker}', 1)
    parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{aircraft}-", dir=parent))
    try:
        shutil.copytree(source, staging, dirs_exist_ok=True)
        (staging / f"{aircraft}.xml").write_text(patched, encoding="utf-8")
        (staging / "Systems").mkdir(exist_ok=True)
        (staging / "Systems" / f"{AUTOPILOT_SYSTEM}.xml").write_bytes(system_xml)
        try:
            os.rename(staging, final)
        except OSError:
            if not (final / f"{aircraft}.xml").is_file():
                raise
    finally:
        if staging.exists():
            shutil.rmtree(staging, ignore_errors=True)
    return parent


def _wrap_pi(angle: float) -> float:
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


class JSBSimFlightModel:
    """Recon-v0 agent aircraft flown by JSBSim's F-16 and our autopilot system.

    One FGFDMExec per instance, loaded once; every :meth:`reset` writes the
    initial conditions and calls ``reset_to_initial_conditions``, so an episode
    gives the same bits whether it is the instance's first or its hundredth
    (the ``fcs/`` properties of the freshly loaded model are written back too:
    the F-16's flap states would otherwise survive the reset, docs/jsbsim.md).
    """

    def __init__(self, physics_hz: float = 60.0, aircraft: str = "f16") -> None:
        if not (isinstance(physics_hz, int | float) and math.isfinite(physics_hz)):
            raise ValueError(f"physics_hz: expected a finite number, got {physics_hz!r}")
        if not 10.0 <= physics_hz <= 1000.0:
            raise ValueError(f"physics_hz: expected 10..1000 Hz, got {physics_hz}")
        self.physics_hz = float(physics_hz)
        self.aircraft = aircraft
        aircraft_path = prepare_aircraft_dir(aircraft)
        jsbsim.FGJSBBase().debug_lvl = 0  # no banner, no load chatter
        fdm = jsbsim.FGFDMExec(jsbsim.get_default_root_dir())
        fdm.set_debug_level(0)
        fdm.disable_output()
        fdm.set_aircraft_path(str(aircraft_path))
        if not fdm.load_model(aircraft):
            raise JSBSimSetupError(f"{aircraft_path / aircraft}: JSBSim failed to load the model")
        fdm.set_dt(1.0 / self.physics_hz)
        self._fdm = fdm
        # The flight-control system as loaded: flap states and the like survive
        # reset_to_initial_conditions, so every reset writes these values back.
        catalog = fdm.query_property_catalog("fcs/").split("\n")
        writable = [line.removesuffix(" (RW)") for line in catalog if line.endswith(" (RW)")]
        self._fresh_fcs = {name: fdm[name] for name in writable}
        pm = fdm.get_property_manager()
        nodes = {prop: pm.get_node(prop) for prop in (*STATE_PROPERTIES, *SETPOINT_PROPERTIES)}
        missing = [prop for prop, node in nodes.items() if node is None]
        if missing:
            raise JSBSimSetupError(f"{aircraft_path}: properties not found: {missing}")
        self._state_getters = tuple(nodes[p].get_double_value for p in STATE_PROPERTIES)
        self._setpoint_setters = tuple(nodes[p].set_double_value for p in SETPOINT_PROPERTIES)
        self._scratch = scratch_dir()
        self._ic_file = self._scratch / "start.xml"
        self._cleanup = weakref.finalize(self, shutil.rmtree, self._scratch, True)
        self._frame = LocalFrame(0.0, 0.0)
        self._convergence = 0.0
        self._carry = 0.0
        self.fault: str | None = None
        self.state = AircraftState(0.0, 0.0, 0.0, 0.0, 0.0, 0.0)

    @property
    def fdm(self) -> jsbsim.FGFDMExec:
        """The underlying JSBSim executive (read properties; do not reload)."""
        return self._fdm

    def reset(self, start: StartState) -> AircraftState:
        """Place the aircraft at ``start`` in level flight, engine running, gear up."""
        fuel_lbs = _validate_start(start)
        self._frame = LocalFrame.from_degrees(start.origin_lat_deg, start.origin_lon_deg)
        lat, lon = self._frame.to_geodetic(start.east, start.north)
        _e, _n, conv = self._frame.to_local(lat, lon)
        fdm = self._fdm
        self._ic_file.write_text(_ic_xml(lat, lon, start, conv), encoding="utf-8")
        if not fdm.load_ic(str(self._ic_file), False):
            raise JSBSimSetupError(f"{self._ic_file}: JSBSim rejected the initial conditions")
        for prop, value in self._fresh_fcs.items():
            fdm[prop] = value
        for prop, value in F16_CARRIED_PROPERTIES.items():
            fdm[prop] = value
        # Twice: the first IC run still sees accelerations left from the previous
        # frame (JSBSim computes pilot accelerations before body accelerations), and
        # its flight-control step takes one integrator step on them; the second
        # starts from the first's accelerations, which depend on the IC alone.
        fdm.reset_to_initial_conditions(0)
        fdm.reset_to_initial_conditions(0)
        for i, contents in enumerate(fuel_lbs):
            fdm[f"propulsion/tank[{i}]/contents-lbs"] = contents
        fdm["simulation/terminate"] = 0.0
        self._carry = 0.0
        self.fault = None
        self._write_setpoint(Setpoint(start.heading, start.altitude, start.speed), conv)
        self.state = self._read_state()
        return self.state

    def advance(self, setpoint: Setpoint, duration: float) -> AircraftState:
        """Fly ``setpoint`` for ``duration`` seconds of simulated time.

        Runs whole physics steps; a fractional remainder carries to the next call.
        Stops early, with :attr:`fault` set, when the aircraft crashes, leaves the
        envelope, runs out of fuel, or its state turns non-finite.
        """
        if not (math.isfinite(duration) and duration >= 0.0):
            raise ValueError(f"duration: expected a finite number >= 0 s, got {duration}")
        if self.fault is not None:
            return self.state
        total = duration * self.physics_hz + self._carry
        steps = int(total + 1e-9)
        self._carry = max(0.0, total - steps)
        self._write_setpoint(setpoint, self._convergence)
        run = self._fdm.run
        for _ in range(steps):
            if not run():
                break
        self.state = self._read_state()
        return self.state

    def close(self) -> None:
        """Release the FDM and the instance's scratch directory."""
        self._fdm = None  # type: ignore[assignment]
        self._cleanup()

    def _write_setpoint(self, setpoint: Setpoint, convergence: float) -> None:
        set_heading, set_altitude, set_speed = self._setpoint_setters
        set_heading(setpoint.heading - convergence)
        set_altitude(setpoint.altitude)
        set_speed(setpoint.speed)

    def _read_state(self) -> AircraftState:
        values = [get() for get in self._state_getters]
        if not math.isfinite(math.fsum(values)):  # any NaN or inf
            self.fault = "nan_state"
            return self.state
        lat, lon, alt_ft, psi, phi, theta, vt_fps, hdot_fps, t0, t1, t2, t3, code = values
        east, north, conv = self._frame.to_local(lat, lon)
        self._convergence = conv
        if code:
            self.fault = FAULTS.get(code, "envelope")
        return AircraftState(
            east=east,
            north=north,
            altitude=alt_ft * FT,
            heading=_wrap_pi(psi + conv),
            speed=vt_fps * FT,
            fuel_kg=(t0 + t1 + t2 + t3) * LB,
            bank=phi,
            pitch=theta,
            climb_rate=hdot_fps * FT,
        )


def _ic_xml(lat: float, lon: float, start: StartState, convergence: float) -> str:
    """JSBSim v2 initial conditions that fix every state from these numbers alone.

    ECEF position, local Euler angles and body velocity are read as given (no
    dependence on what the IC object held before); body rates follow the local
    frame. ``repr`` keeps every float exact through the XML.
    """
    x, y, z = (c / FT for c in ecef_m(lat, lon, start.altitude))
    psi = (start.heading - convergence) % (2.0 * math.pi)
    return f"""<?xml version="1.0"?>
<initialize name="recon_start" version="2.0">
  <position frame="ECEF" unit="FT">
    <x>{x!r}</x> <y>{y!r}</y> <z>{z!r}</z>
  </position>
  <orientation frame="LOCAL" unit="RAD">
    <roll>0.0</roll> <pitch>0.0</pitch> <yaw>{psi!r}</yaw>
  </orientation>
  <velocity frame="BODY" unit="FT/SEC">
    <x>{start.speed / FT!r}</x> <y>0.0</y> <z>0.0</z>
  </velocity>
  <running>-1</running>
</initialize>
"""


def _validate_start(start: StartState) -> tuple[float, ...]:
    """Check ``start`` and return per-tank fuel (lbs), internal tanks filled first."""
    for field in ("east", "north", "altitude", "heading", "speed", "fuel_kg"):
        value = getattr(start, field)
        if not math.isfinite(value):
            raise ValueError(f"StartState.{field}: expected a finite number, got {value}")
    if not 50.0 <= start.altitude <= 15000.0:
        raise ValueError(f"StartState.altitude: expected 50..15000 m, got {start.altitude}")
    if not 60.0 <= start.speed <= 450.0:
        raise ValueError(f"StartState.speed: expected 60..450 m/s, got {start.speed}")
    capacity_kg = sum(F16_TANK_CAPACITY_LBS) * LB
    if not 0.0 <= start.fuel_kg <= capacity_kg:
        raise ValueError(
            f"StartState.fuel_kg: expected 0..{capacity_kg:.0f} kg (F-16 tanks), "
            f"got {start.fuel_kg}"
        )
    fuel_lbs = start.fuel_kg / LB
    internal = min(fuel_lbs, F16_TANK_CAPACITY_LBS[0] + F16_TANK_CAPACITY_LBS[1])
    external = fuel_lbs - internal
    return internal / 2.0, internal / 2.0, external / 2.0, external / 2.0
