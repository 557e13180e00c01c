"""A reinforcement-learning reference point: PPO (stable-baselines3) trained on Recon-v0.

    python -m baselines.ppo train --scenario "scenario3~*" --steps 500000 --seed 0 \\
        --out results/ppo/s3
    python -m baselines.compare --trees baseline ppo:results/ppo/s3 --scenarios scenario3 \\
        --heldout 5 --seeds 20
    python -m baselines.ppo ge-steps baselines/configs/ge_experiment3.toml
    python -m baselines.ppo plot results/ppo/s3 --out docs/img/ppo_training.png

The policy acts in the env's default ``behaviour`` action mode (``MultiDiscrete([10, 2, 2])``:
manoeuvre x sensor mode x comms mode), the very actions the trees' leaves ask for, so the
comparison is between deciders, not between flight controllers. Observations are the env's
Dict flattened by ``gymnasium.wrappers.FlattenObservation`` and scaled by SB3's
``VecNormalize`` (running mean and variance, saved with the model and frozen at evaluation);
rewards are the env's own, so an episode's return is its mission score.

Training episodes are drawn as ge's recon fitness draws them (``ge.fitnesses.recon.RolloutFitness``
and its warm env pool are reused): on ``"NAME~*"`` episode seed ``k`` plays variant ``k`` of NAME
(on ``"gen:PRESET~*"`` generator draw ``k``), on a plain scenario seed ``k`` is the episode seed.
Seeds run from ``--first-seed`` up and wrap around below the validation seeds (900,
``ge.config``), so no training episode sees a validation or held-out (>= 1000) seed (generator
draws 0-899 lie in ``recon_env.seeds.GENERATOR_TRAIN``); with ``--n-envs`` copies, copy ``i``
plays every ``n``-th seed from ``first + i``.

The run folder receives ``model.zip`` (SB3), ``vecnormalize.pkl`` and ``ppo.json`` (config,
hyperparameters, env steps, wall time, versions, a training curve). Same ``--seed``, same
model: SB3 seeds torch and numpy from it, and torch runs on one thread.
``PPOPolicy`` turns a run folder into an ``obs -> action`` policy (deterministic: the most
probable action of each channel) that ``baselines.compare`` flies beside the trees.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import sys
import time
from collections import Counter, deque
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import gymnasium
import numpy as np
import stable_baselines3
import torch
from gymnasium.wrappers import FlattenObservation
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

import bt
import recon_env
from baselines.compare import at_least
from ge.config import EvaluationSection, load_config
from ge.errors import GEError
from ge.fitnesses.recon import RolloutFitness, settings
from recon_env.mission import MissionRecord
from recon_env.scenario import ScenarioError
from recon_env.variants import family_member

VALIDATION_SEED = EvaluationSection.validation_seed  # training seeds stay below it
MODEL, NORMALISER, META = "model.zip", "vecnormalize.pkl", "ppo.json"
HYPERPARAMETERS: dict[str, Any] = {
    "rollout_steps": 2048, "batch_size": 256, "n_epochs": 10, "learning_rate": 3e-4, "gamma": 0.999,
    "gae_lambda": 0.95, "clip_range": 0.2, "ent_coef": 0.01, "net_arch": [64, 64],
}


class TrainingSeedError(ValueError):
    """Training seeds reaching into the validation (900-999) or held-out (>= 1000) ranges."""


def training_seeds(first: int, copies: int = 1) -> list[list[int]]:
    """The episode seeds each of ``copies`` env copies plays in turn: copy ``i`` every
    ``copies``-th seed of ``first .. VALIDATION_SEED - 1`` from ``first + i``."""
    if not 0 <= first <= VALIDATION_SEED - copies:
        raise TrainingSeedError(
            f"--first-seed: expected 0 <= seed <= {VALIDATION_SEED - copies} with {copies} env "
            f"copies (seeds {VALIDATION_SEED}-999 validate ge runs, seeds from 1000 are held-out "
            f"variants: never trained on), got {first}")
    return [list(range(first + i, VALIDATION_SEED, copies)) for i in range(copies)]


class RotatingScenario(gymnasium.Env):
    """Recon-v0 on one scenario or variant family whose every reset plays the next
    (scenario, seed) case of ``seeds`` as ge's rollout fitness would, cycling.

    The schedule, not ``reset``'s seed, picks the episode (SB3 seeds its envs on first reset).
    """

    def __init__(self, scenario: str, seeds: Sequence[int], flight_model: str = "kinematic"):
        self._flyer = RolloutFitness(scenarios=(scenario,), flight_model=flight_model)
        self._cases = self._flyer.cases(tuple(seeds))
        self._env = self._flyer.env(self._cases[0][0])
        self.observation_space = self._env.observation_space
        self.action_space = self._env.action_space
        self._next = 0

    def reset(self, *, seed: int | None = None,
              options: dict[str, Any] | None = None) -> tuple[Any, dict]:
        super().reset(seed=seed)
        name, episode_seed = self._cases[self._next % len(self._cases)]
        self._next += 1
        self._env = self._flyer.env(name)
        return self._env.reset(seed=episode_seed)

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict]:
        return self._env.step(action)

    def close(self) -> None:
        self._flyer.close()


class MissionLog(BaseCallback):
    """Counts episodes and keeps a training curve: after each rollout, env steps, mean
    mission score and success rate of the last ``window`` episodes."""

    def __init__(self, window: int = 100, every: int = 10, verbose: int = 0) -> None:
        super().__init__(verbose)
        self.recent: deque[tuple[float, bool]] = deque(maxlen=window)
        self.episodes, self.every, self.curve = 0, every, []
        self.outcomes: Counter[str] = Counter()

    def _on_step(self) -> bool:
        for info in self.locals["infos"]:
            if "mission" in info:
                mission = MissionRecord.from_info(info)
                self.episodes += 1
                self.outcomes[mission.outcome] += 1
                self.recent.append((mission.score, mission.success))
        return True

    def _on_rollout_end(self) -> None:
        if not self.recent:
            return
        point = {"env_steps": self.num_timesteps, "episodes": self.episodes,
                 "mean_score": statistics.fmean(s for s, _ in self.recent),
                 "success_rate": statistics.fmean(w for _, w in self.recent)}
        self.curve.append(point)
        if self.verbose and len(self.curve) % self.every == 0:
            print(f"steps {point['env_steps']:>9}  episodes {point['episodes']:>6}  "
                  f"score {point['mean_score']:+.2f}  success {point['success_rate']:.2f}",
                  flush=True)


def versions() -> dict[str, str]:
    """Versions of what a run depends on."""
    return {"python": platform.python_version(), "torch": torch.__version__,
            "stable_baselines3": stable_baselines3.__version__,
            "gymnasium": gymnasium.__version__, "numpy": np.__version__}


def _flat_env(scenario: str, seeds: Sequence[int], flight_model: str) -> gymnasium.Env:
    return Monitor(FlattenObservation(RotatingScenario(scenario, seeds, flight_model)))


def train(scenario: str, steps: int, seed: int, out: Path, n_envs: int = 16,
          first_seed: int = 0, flight_model: str = "kinematic",
          hyperparameters: dict[str, Any] | None = None, verbose: bool = False
          ) -> dict[str, Any]:
    """Train PPO for ``steps`` env steps; write the run folder ``out``; its ``ppo.json``."""
    recon_env.load_scenario(family_member(scenario, 0))  # a bad name fails here, clearly
    hp = {**HYPERPARAMETERS, **(hyperparameters or {})}
    seeds = training_seeds(first_seed, n_envs)
    torch.set_num_threads(1)
    venv = VecNormalize(DummyVecEnv([
        (lambda s=s: _flat_env(scenario, s, flight_model)) for s in seeds]),
        norm_obs=True, norm_reward=False, gamma=hp["gamma"])
    ppo_args = {k: v for k, v in hp.items() if k not in ("net_arch", "rollout_steps")}
    model = PPO("MlpPolicy", venv, seed=seed, device="cpu", n_steps=hp["rollout_steps"] // n_envs,
                policy_kwargs={"net_arch": list(hp["net_arch"])}, **ppo_args)
    log = MissionLog(verbose=int(verbose))
    start = time.perf_counter()
    model.learn(total_timesteps=steps, callback=log)
    wall = time.perf_counter() - start
    out.mkdir(parents=True, exist_ok=True)
    model.save(out / MODEL)
    venv.save(str(out / NORMALISER))
    venv.close()
    meta = {
        "scenario": scenario, "flight_model": flight_model, "seed": seed, "n_envs": n_envs,
        "training_seeds": f"{first_seed}-{VALIDATION_SEED - 1}, cycling",
        "steps_asked": steps, "env_steps": int(model.num_timesteps), "episodes": log.episodes,
        "outcomes": dict(log.outcomes), "wall_time_s": wall,
        "env_steps_per_s": model.num_timesteps / wall, "hyperparameters": hp,
        "versions": versions(), "curve": log.curve,
    }
    (out / META).write_text(json.dumps(meta, indent=1))
    return meta


class PPOPolicy:
    """A trained run folder as a policy: ``action = policy(obs)`` on Recon-v0's Dict
    observation, the most probable action of each channel; ``reset()`` at episode start."""

    def __init__(self, folder: str | Path) -> None:
        folder = Path(folder)
        meta = read_meta(folder)
        torch.set_num_threads(1)
        env = gymnasium.make("Recon-v0", scenario=family_member(meta["scenario"], 0))
        self._space = env.observation_space  # the Dict the policy's observations come in
        flat = FlattenObservation(env)  # what the normaliser was trained on (spaces checked)
        self._normaliser = VecNormalize.load(str(folder / NORMALISER), DummyVecEnv([lambda: flat]))
        self._normaliser.training = False
        self._model = PPO.load(folder / MODEL, device="cpu")

    def reset(self) -> None:
        """Start of an episode (the policy has no memory)."""

    def __call__(self, obs: dict[str, Any]) -> np.ndarray:
        flat = gymnasium.spaces.flatten(self._space, obs)
        action, _ = self._model.predict(self._normaliser.normalize_obs(flat), deterministic=True)
        return action


def read_meta(folder: Path) -> dict[str, Any]:
    """The ``ppo.json`` of a run folder; a clear error when it is not one."""
    missing = [n for n in (MODEL, NORMALISER, META) if not (folder / n).is_file()]
    if missing:
        raise FileNotFoundError(f"{folder}: not a baselines.ppo run folder (missing "
                                f"{', '.join(missing)})")
    return json.loads((folder / META).read_text())


class StepCounter(RolloutFitness):
    """The rollout fitness, counting the env steps and episodes it plays (in this process)."""

    env_steps = 0
    episodes = 0

    def play(self, tree: Any, scenario: Any, seed: int, trace: Any = None) -> bt.Episode:
        played = super().play(tree, scenario, seed, trace)
        self.env_steps += played.steps
        self.episodes += 1
        return played


def ge_steps(config: Path, out: Path) -> dict[str, Any]:
    """Env steps one ge run of ``config`` uses, counted by running it serially into ``out``."""
    from ge.run import run_evolution

    cfg = load_config(config).with_overrides(out=str(out), workers=1)
    fitness = StepCounter.from_settings(settings(cfg))
    start = time.perf_counter()
    result = run_evolution(cfg, fitness=fitness, progress=False)
    wall = time.perf_counter() - start
    return {"config": str(config), "env_steps": fitness.env_steps,
            "episodes": fitness.episodes, "evaluations": result.summary["evaluations"],
            "wall_time_s": wall, "env_steps_per_s": fitness.env_steps / wall}


def plot_curves(folders: Sequence[Path], path: Path) -> Path:
    """Training curves of run folders (mean score and success rate of the last 100 training
    episodes, stochastic actions, against env steps) in one PNG."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7, 6), layout="constrained")
    axes = fig.subplots(2, 1, sharex=True)
    for folder in folders:
        meta = read_meta(folder)
        steps = [p["env_steps"] / 1e6 for p in meta["curve"]]
        for ax, key in zip(axes, ("mean_score", "success_rate"), strict=True):
            ax.plot(steps, [p[key] for p in meta["curve"]], label=f"{meta['scenario']} "
                    f"({folder.name})")
    for ax, label in zip(axes, ("mission score", "success rate"), strict=True):
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].set_title("PPO training: last 100 training episodes")
    axes[1].set_xlabel("env steps (millions)")
    # one legend below both panels, where it hides no curve
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=2, fontsize=8, frameon=False)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    return path


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m baselines.ppo",
                                 description="PPO on Recon-v0 as an RL reference point.")
    sub = ap.add_subparsers(dest="command", required=True)
    t = sub.add_parser("train", help="train PPO on a scenario or variant family NAME~*")
    t.add_argument("--scenario", required=True, help='built-in name, TOML path or "NAME~*"')
    t.add_argument("--steps", type=at_least(1), required=True, help="env steps to train for")
    t.add_argument("--seed", type=at_least(0), default=0, help="PPO's seed (network, sampling)")
    t.add_argument("--first-seed", type=at_least(0), default=0,
                   help=f"first episode seed; seeds cycle below {VALIDATION_SEED}")
    t.add_argument("--n-envs", type=at_least(1), default=16,
                   help="env copies stepped together (one process; one policy call for all)")
    t.add_argument("--flight-model", default="kinematic", choices=recon_env.flight.FLIGHT_MODELS)
    t.add_argument("--out", type=Path, required=True)
    g = sub.add_parser("ge-steps", help="count the env steps of one ge run (runs it serially)")
    g.add_argument("config", type=Path)
    g.add_argument("--out", type=Path, default=Path("results/ppo/ge_steps"))
    c = sub.add_parser("plot", help="training curves of run folders into one PNG")
    c.add_argument("folders", type=Path, nargs="+")
    c.add_argument("--out", type=Path, default=Path("results/ppo/training.png"))
    args = ap.parse_args(argv)
    try:
        return _run(args)
    except (ScenarioError, TrainingSeedError, FileNotFoundError, GEError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


def _run(args: argparse.Namespace) -> int:
    if args.command == "plot":
        print(f"written: {plot_curves(args.folders, args.out)}")
    elif args.command == "train":
        meta = train(args.scenario, args.steps, args.seed, args.out, args.n_envs,
                     args.first_seed, args.flight_model, verbose=True)
        print(f"{meta['env_steps']} env steps, {meta['episodes']} episodes in "
              f"{meta['wall_time_s']:.0f} s ({meta['env_steps_per_s']:.0f} steps/s); "
              f"written: {args.out}")
    else:
        counted = ge_steps(args.config, args.out)
        (args.out / "ge_steps.json").write_text(json.dumps(counted, indent=1))
        print(json.dumps(counted, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
