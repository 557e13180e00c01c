"""The parallel recon environment (PettingZoo): several recon aircraft, and enemy fighters that
policies can fly.

Agents: every blue aircraft of the scenario (the ``[agent]`` lead, then ``[[blue_agents]]``),
and every enemy fighter marked ``controllable = true``; uncontrolled fighters fly their routes
as in Recon-v0. Blue agents have Recon-v0's observation and behaviour action spaces (same
vocabulary, ``recon_env.vocabulary()``); red agents have their own
(``recon_env.red_vocabulary()``: patrol, intercept, return_to_station, hold_course) and the
observation of :func:`recon_env.observation.red_observation_space`.

Rewards: every blue agent gets the team reward (the increment of the team mission score,
documented in :mod:`recon_env.world`), red agents its negative (zero-sum). A blue agent
terminates when it ends (returned home after the report, shot down, crashed, out of fuel); red
agents terminate when every blue has ended; everyone still flying is truncated at the time
limit. ``infos[agent]["mission"]`` holds the team record once the episode is over.

Both this env and Recon-v0 are thin fronts over one :class:`~recon_env.world.World`.
``aec_env(...)`` gives the AEC view through PettingZoo's own conversion. ``render_mode`` is
``"rgb_array"`` or ``"human"``, as for Recon-v0 (:mod:`recon_env.render`), showing every aircraft.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from pettingzoo import ParallelEnv
from pettingzoo.utils.conversions import parallel_to_aec

from recon_env.flight import FlightModel
from recon_env.observation import observation_space, observe, observe_red, red_observation_space
from recon_env.render import Renderer
from recon_env.scenario import Scenario, load_scenario
from recon_env.vocabulary import (
    COMMS_MODES,
    MANOEUVRES,
    RED_MODES,
    SENSOR_MODES,
    InvalidActionError,
    RedVocabulary,
    Vocabulary,
    behaviour_command,
)
from recon_env.world import World


class ReconParallelEnv(ParallelEnv):
    """Team reconnaissance as a PettingZoo ``ParallelEnv`` (see the module docstring)."""

    metadata = {"name": "recon_parallel_v0", "render_modes": ["human", "rgb_array"],
                "render_fps": 4,
                "is_parallelizable": True}

    def __init__(self, scenario: str | Scenario = "scenario4",
                 flight_model: str | FlightModel = "kinematic", decision_hz: float = 1.0,
                 max_threats: int = 4, physics_hz: float | None = None,
                 render_mode: str | None = None):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode: expected one of {self.metadata['render_modes']} "
                             f"or None, got {render_mode!r}")
        self.scenario = load_scenario(scenario)
        kwargs = {} if physics_hz is None else {"physics_hz": physics_hz}
        self.world = World(self.scenario, flight_model, decision_hz, **kwargs)
        self.render_mode, self.max_threats = render_mode, max_threats
        self.blue_agents = [b.name for b in self.world.blues]
        self.red_index = {t.name: i for i, t in enumerate(self.world.threats)
                          if t.is_air and t.spec.controllable}
        self.possible_agents = [*self.blue_agents, *self.red_index]
        self.agents: list[str] = []
        blue_obs, red_obs = observation_space(max_threats), red_observation_space(
            len(self.blue_agents))
        blue_act = spaces.MultiDiscrete([len(MANOEUVRES), len(SENSOR_MODES), len(COMMS_MODES)])
        self._obs_spaces = {a: blue_obs if a in self.blue_agents else red_obs
                            for a in self.possible_agents}
        self._act_spaces = {a: blue_act if a in self.blue_agents else spaces.Discrete(
            len(RED_MODES)) for a in self.possible_agents}
        self._vocab = {"blue": Vocabulary(), "red": RedVocabulary()}
        self.renderer = None if render_mode is None else Renderer(
            self.world, render_mode, self.metadata["render_fps"])
        self._closed = False

    def observation_space(self, agent: str) -> spaces.Space:
        return self._obs_spaces[agent]

    def action_space(self, agent: str) -> spaces.Space:
        return self._act_spaces[agent]

    def vocabulary(self, agent: str) -> Vocabulary | RedVocabulary:
        """The leaf vocabulary a behaviour tree flying ``agent`` binds to."""
        return self._vocab["blue" if agent in self.blue_agents else "red"]

    def reset(self, seed: int | None = None,
              options: dict[str, Any] | None = None) -> tuple[dict, dict]:
        self._check_open("reset")
        self.world.reset(seeding.np_random(seed)[0])  # Recon-v0's seeding and its errors
        self.agents = list(self.possible_agents)
        if self.renderer is not None:
            self.renderer.reset()
        return ({a: self._observe(a) for a in self.agents},
                {a: {"sim_time": 0.0} for a in self.agents})

    def step(self, actions: dict[str, Any]) -> tuple[dict, dict, dict, dict, dict]:
        self._check_open("step")
        if not isinstance(actions, Mapping):
            raise InvalidActionError(f"actions must be a dict of agent name -> action, got "
                                     f"{type(actions).__name__}")
        if not self.agents:
            raise RuntimeError("step() called before reset() or after the episode ended")
        unknown = sorted(set(actions) - set(self.agents))
        if unknown:
            raise InvalidActionError(f"actions for agents not in play: {unknown}; "
                                     f"in play: {self.agents}")
        commands = [self._blue_command(b.name, actions) if b.active else None
                    for b in self.world.blues]
        reds = {a: self._red_command(a, actions) for a in self.agents if a in self.red_index}
        reward = self.world.step(commands, reds)
        if self.renderer is not None:
            self.renderer.update()
        w = self.world
        over, timeout = w.outcome is not None, w.outcome == "timeout"
        rewards, terms, truncs, infos = {}, {}, {}, {}
        for a in self.agents:
            if a in self.red_index:
                rewards[a], ended = -reward, over
                terms[a], truncs[a] = over and not timeout, over and timeout
            else:
                b = w.blues[self.blue_agents.index(a)]
                rewards[a], ended = reward, not b.active
                terms[a] = ended and b.outcome != "timeout"
                truncs[a] = ended and b.outcome == "timeout"
            infos[a] = {"sim_time": w.time}
            if a in self.blue_agents and ended:
                infos[a]["agent"] = w.agent_summary(w.blues[self.blue_agents.index(a)])
            if over:
                infos[a]["mission"] = w.summary()
        observations = {a: self._observe(a) for a in self.agents}
        self.agents = [a for a in self.agents if not (terms[a] or truncs[a])]
        return observations, rewards, terms, truncs, infos

    def _observe(self, agent: str) -> dict:
        if agent in self.red_index:
            return observe_red(self.world, self.red_index[agent])
        return observe(self.world, self.world.blues[self.blue_agents.index(agent)],
                       self.max_threats, self.scenario.sensor.threat_warning_range)

    def _blue_command(self, agent: str, actions: dict[str, Any]) -> tuple:
        if agent not in actions:
            raise InvalidActionError(f"no action for blue agent {agent!r}")
        return (*behaviour_command(actions[agent], agent), None)

    def _red_command(self, agent: str, actions: dict[str, Any]) -> int:
        if agent not in actions:
            raise InvalidActionError(f"no action for red agent {agent!r}")
        a = np.asarray(actions[agent])
        if not (a.shape == () and np.issubdtype(a.dtype, np.integer)
                and 0 <= int(a) < len(RED_MODES)):
            raise InvalidActionError(f"{agent}: red action must be an integer 0-"
                                     f"{len(RED_MODES) - 1}, got {actions[agent]!r}")
        return int(a)

    def render(self) -> np.ndarray | None:
        """The current top-down map (``"rgb_array"``), or show it (``"human"``); None without a
        render_mode."""
        return None if self.renderer is None else self.renderer.render()

    def _check_open(self, call: str) -> None:
        if self._closed:
            raise gymnasium.error.ClosedEnvironmentError(f"recon parallel env: {call}() after "
                                                         f"close()")

    def close(self) -> None:
        """Release the renderer and the flight models; closing twice is harmless."""
        if self._closed:
            return
        self._closed = True
        if self.renderer is not None:
            self.renderer.close()
        for b in self.world.blues:
            b.flight.close()


def parallel_env(**kwargs: Any) -> ReconParallelEnv:
    """The parallel recon env (arguments as :class:`ReconParallelEnv`)."""
    return ReconParallelEnv(**kwargs)


def aec_env(**kwargs: Any):
    """The AEC view of the parallel recon env, through PettingZoo's own conversion."""
    return parallel_to_aec(parallel_env(**kwargs))
