"""Recon-v0: an airborne reconnaissance mission among ground and airborne threats.

The manual, laid out like Gymnasium's own environments, is the docstring of
:class:`ReconEnv` (``help(recon_env.ReconEnv)``).

This module and the simulation core are compiled by ``setup.py`` when a C compiler is at hand
(Cython, pure-Python mode; the kinematic step must run some 50 times faster than the JSBSim
one); ``RECON_PURE_PYTHON=1`` runs the same files interpreted, with the same results.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from recon_env.flight import FlightModel, Setpoint
from recon_env.observation import observation_space, observe
from recon_env.render import Renderer
from recon_env.scenario import Scenario, load_scenario
from recon_env.vocabulary import (
    COMMS_MODES,
    MANOEUVRES,
    SENSOR_MODES,
    InvalidActionError,
    Vocabulary,
    behaviour_command,
)
from recon_env.world import World

ACTION_MODES = ("behaviour", "setpoint")


class ReconEnv(gym.Env):
    """Recon-v0: an airborne reconnaissance mission among ground and airborne threats.

    ## Description
    An agent aircraft takes off from home base, follows a waypoint route to a search area, finds
    and classifies a ground target hidden in it, reports it to base over a comms link, and comes
    home before its fuel runs out. Ground threats (SAM sites) and enemy fighters flying patrol
    routes detect, track and engage it; each threat's kill model can shoot it down. The method
    comes from a 2019 master's thesis that evolved behaviour trees for this mission.

    ## Action Space
    ``action_mode="behaviour"`` (default): ``MultiDiscrete([10, 2, 2])``, one behaviour per channel:
    manoeuvre (0 hold_course, 1 follow_route, 2 goto_search_area, 3 search_area, 4 orbit_target,
    5 evade_threat, 6 avoid_threat_zone, 7 return_to_base, 8 climb, 9 descend), sensor
    (0 sensor_wide, 1 sensor_narrow), comms (0 comms_silent, 1 report_target). The env's own
    guidance flies each manoeuvre. ``recon_env.vocabulary()`` gives every name with its meaning.

    ``action_mode="setpoint"``: ``Box(-1, 1, (5,))``: heading (x pi rad from north), altitude and
    speed (linear over the scenario's [min, max] limits), sensor narrow if > 0, report if > 0.

    ## Observation Space
    A ``Dict`` of named fields, documented in :mod:`recon_env.observation`: own state, condition
    flags, threat level, bearing/range to waypoint, search area, home and target, progress, and
    the K nearest known threats. ``gymnasium.wrappers.FlattenObservation`` flattens it.

    ## Rewards
    The reward of a step is the increment of the mission score, so the undiscounted return equals
    the episode's mission score: tier weights for target detected, classified, reported, and
    returned home (= success), plus on success the fuel fraction left and the time fraction unused
    (weighted), minus a bounded exposure term ``w * (1 - exp(-E / scale))`` where E is the seconds
    spent at each threat level weighted by level. An aborted mission (below) earns the ``aborted``
    weight instead of the success terms, below the detection tier's. Weights come from the
    scenario's ``[score]``.

    ## Starting State
    The scenario's agent start (position, altitude, heading, speed, fuel). The target's position
    and the threats' jitter are drawn from the episode's seed when the scenario says so.

    ## Episode End
    Terminated on success (reported, then back within the home radius), ``aborted`` (mission
    failed, aircraft safe: it has left the home radius, ``fuel_low`` has latched, and it is back
    within the home radius with no classified target to report), shot down, crash, fuel out, or a
    flight-model fault; truncated at the scenario's time limit. ``fuel_low`` latches: once the
    bingo estimate says turn home, it stays true for the rest of the episode. ``info["mission"]``
    at episode end holds outcome, score, tiers reached, exposure seconds per level, fuel used,
    distance flown, and ``target_guarded_by``: the ground site whose engagement ring holds the
    target, or None. Every step's info has ``sim_time`` (s).

    ## Arguments
    ``gymnasium.make("Recon-v0", scenario="scenario1", flight_model="kinematic",
    action_mode="behaviour", decision_hz=1.0, max_threats=4, physics_hz=None, render_mode=None)``:
    ``scenario`` is a built-in name, a TOML path or a :class:`~recon_env.scenario.Scenario`;
    ``flight_model`` is ``"kinematic"`` or ``"jsbsim"``; ``physics_hz`` defaults to the backend's
    own. ``render_mode``: ``"rgb_array"`` (``render()`` returns a top-down map, see
    :mod:`recon_env.render`) or ``"human"`` (a matplotlib window; without a display it warns once
    and draws off-screen). On a team scenario (``[[blue_agents]]``), Recon-v0 flies the lead
    ``[agent]`` alone; the parallel env (``recon_env.parallel_env``) flies them all.

    ## Version History
    * v0: initial version; the ``aborted`` outcome and the latched ``fuel_low`` came later under
      the same id (2026-12), so episodes flown before differ where fuel ran low.
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 4}

    def __init__(self, scenario: str | Scenario = "scenario1",
                 flight_model: str | FlightModel = "kinematic", action_mode: str = "behaviour",
                 decision_hz: float = 1.0, max_threats: int = 4, physics_hz: float | None = None,
                 render_mode: str | None = None):
        if action_mode not in ACTION_MODES:
            raise ValueError(f"action_mode: expected one of {ACTION_MODES}, got {action_mode!r}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode: expected one of {self.metadata['render_modes']} "
                             f"or None, got {render_mode!r}")
        if max_threats < 1:
            raise ValueError(f"max_threats must be >= 1, got {max_threats}")
        # Recon-v0 flies the lead aircraft only: a team scenario's wingmen stay on the ground.
        self.scenario = dataclasses.replace(load_scenario(scenario), wingmen=())
        kwargs = {} if physics_hz is None else {"physics_hz": physics_hz}
        self.world = World(self.scenario, flight_model, decision_hz, **kwargs)
        self.vocabulary = Vocabulary()
        self.action_mode, self.max_threats, self.render_mode = action_mode, max_threats, render_mode
        self.observation_space = observation_space(max_threats)
        if action_mode == "behaviour":
            self.action_space = spaces.MultiDiscrete(
                [len(MANOEUVRES), len(SENSOR_MODES), len(COMMS_MODES)])
        else:
            self.action_space = spaces.Box(-1.0, 1.0, (5,), dtype=np.float32)
        self.renderer = None if render_mode is None else Renderer(
            self.world, render_mode, self.metadata["render_fps"])
        self._ended = True
        self._closed = False

    def reset(self, *, seed: Any = None,  # int | None; typed Any so that the compiled module
              options: dict[str, Any] | None = None) -> tuple[dict, dict]:  # coerces nothing
        self._check_open("reset")
        super().reset(seed=seed)  # gymnasium.utils.seeding's checks, on both paths
        self.world.reset(self.np_random)
        self._ended = False
        if self.renderer is not None:
            self.renderer.reset()
        return self._obs(), {"sim_time": 0.0}

    def step(self, action: Any) -> tuple[dict, float, bool, bool, dict]:
        self._check_open("step")
        if self._ended:
            raise RuntimeError("step() called before reset() or after the episode ended")
        if self.action_mode == "behaviour":
            reward = self.world.step([(*self._behaviour(action), None)])
        else:
            reward = self.world.step([self._setpoint(action)])
        if self.renderer is not None:
            self.renderer.update()
        w = self.world
        info: dict[str, Any] = {"sim_time": w.time}
        terminated = w.outcome is not None and w.outcome != "timeout"
        truncated = w.outcome == "timeout"
        if w.outcome is not None:
            self._ended = True
            info["mission"] = w.summary()
        return self._obs(), float(reward), terminated, truncated, info

    def _obs(self) -> dict:
        return observe(self.world, self.world.blues[0], self.max_threats,
                       self.scenario.sensor.threat_warning_range)

    def _behaviour(self, action: Any) -> tuple[int, int, int]:
        return behaviour_command(action, "Recon-v0")

    def _setpoint(self, action: Any) -> tuple[int, int, int, Setpoint]:
        try:
            ok = not np.iscomplexobj(np.asarray(action))  # float64 would drop the imaginary part
            a = np.asarray(action, dtype=np.float64) if ok else None
            ok = ok and a.shape == (5,) and bool(np.all(np.isfinite(a))) and \
                bool(np.all(np.abs(a) <= 1.0))
        except (TypeError, ValueError):
            ok = False
        if not ok:
            raise InvalidActionError(
                f"Recon-v0 setpoint action must be 5 finite numbers in [-1, 1], got {action!r}")
        lim = self.scenario.limits
        heading, altitude, speed, sensor, comms = a.tolist()  # floats, never numpy scalars
        sp = Setpoint(heading * math.pi,
                      lim.min_altitude + (altitude + 1) / 2 * (lim.max_altitude - lim.min_altitude),
                      lim.min_speed + (speed + 1) / 2 * (lim.max_speed - lim.min_speed))
        return 0, int(sensor > 0), int(comms > 0), sp

    def render(self) -> np.ndarray | None:
        """The current top-down map as ``(H, W, 3)`` uint8 (``"rgb_array"``), or show it
        (``"human"``); None without a render_mode."""
        if self.renderer is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode="
                            "'rgb_array' or 'human' to gymnasium.make")
            return None
        return self.renderer.render()

    def _check_open(self, call: str) -> None:
        if self._closed:
            raise gym.error.ClosedEnvironmentError(f"Recon-v0: {call}() after close()")

    def close(self) -> None:
        """Release the renderer and the flight model; closing twice is harmless."""
        if self._closed:
            return
        self._closed = True
        if self.renderer is not None:
            self.renderer.close()
        self.world.flight.close()
