"""Replay one tree on one scenario and seed: a PNG of the track map, an animated GIF and a
Tacview ACMI file, and the mission summary.

    python -m baselines.replay --tree tests/render/recon_tree.bt --scenario scenario3 --seed 0 \\
        --flight-model jsbsim --out replays/

``--tree`` is a tree file (bt text form), a shipped baseline name or a ge run folder (as for
:mod:`baselines.compare`). Files are named ``<tree>_<scenario>_seed<N>_<flight model>`` (the
scenario's name without folders, ``.toml`` or other characters a file name should not hold) with
``.png`` (the last frame, 800 px), ``.gif`` (at most ``--gif-frames`` frames spread evenly over
the episode, 480 px, about ten seconds long) and ``.acmi`` (:mod:`recon_env.tacview`), and the
tree itself coloured by how often each node was ticked in the episode: ``_tree.dot`` always,
``_tree.png`` when Graphviz's ``dot`` is installed (otherwise a message says so).
"""

from __future__ import annotations

import argparse
import re
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import gymnasium as gym
from PIL import Image

import bt
from baselines.compare import at_least, load_entry
from recon_env.flight import FLIGHT_MODELS
from recon_env.mission import MissionRecord
from recon_env.render import MapRenderer
from recon_env.scenario import ScenarioError
from recon_env.tacview import TacviewRecorder

PNG_SIZE, GIF_SIZE = 800, 480
GIF_SECONDS, GIF_HOLD_MS, GIF_MIN_MS = 10.0, 2500, 40


@dataclass(frozen=True)
class Replay:
    """What a replay produced: the mission record and the three files."""

    mission: MissionRecord
    png: Path
    gif: Path
    acmi: Path
    tree_dot: Path
    tree_png: Path | None
    note: str = ""


class GifFrames:
    """Keeps between ``limit / 2`` and ``limit`` frames spread evenly over an episode of unknown
    length: every ``stride``-th step is kept, and when the frames overflow every other one is
    dropped and the stride doubles."""

    def __init__(self, limit: int):
        if limit < 2:
            raise ValueError(f"--gif-frames: expected at least 2, got {limit}")
        self.limit, self.stride = limit, 1
        self.frames: list[Image.Image] = []
        self.steps: list[int] = []

    def offer(self, step: int, draw) -> None:
        """Keep ``draw()`` (a Pillow image) as the frame of ``step`` if it falls on the stride."""
        if step % self.stride:
            return
        self.frames.append(draw())
        self.steps.append(step)
        if len(self.frames) > self.limit:
            self.frames, self.steps = self.frames[::2], self.steps[::2]
            self.stride *= 2

    def finish(self, step: int, draw) -> None:
        """Make sure the episode's last step is the last frame."""
        if not self.steps or self.steps[-1] != step:
            self.frames.append(draw())
            self.steps.append(step)

    def save(self, path: Path) -> None:
        """An animated GIF on one shared palette, the last frame held a moment."""
        palette = self.frames[-1].quantize(colors=96, method=Image.Quantize.MEDIANCUT)
        frames = [f.quantize(palette=palette, dither=Image.Dither.NONE) for f in self.frames]
        each = max(GIF_MIN_MS, round(GIF_SECONDS * 1000 / len(frames)))
        frames[0].save(path, save_all=True, append_images=frames[1:], loop=0,
                       duration=[each] * (len(frames) - 1) + [GIF_HOLD_MS])


def _stem(tree_name: str, scenario: str, seed: int, flight_model: str) -> str:
    """The files' common name: a scenario file's folders and ``.toml`` dropped, and every
    character that is not a word character, ``~`` or ``-`` made ``_`` (``gen:dists/x.toml~3``
    -> ``gen_x~3``, ``validation:v2/y`` -> ``validation_v2_y``): one file in ``--out``."""
    scenario_name = re.sub(r"[^:]*?([^/:]+)\.toml", r"\1", scenario)
    return re.sub(r"[^\w~-]+", "_", f"{tree_name}_{scenario_name}_seed{seed}_{flight_model}")


def replay(tree: str, scenario: str, seed: int, out: str | Path,
           flight_model: str = "kinematic", gif_frames: int = 80,
           true_target: bool = True) -> Replay:
    """Fly ``tree`` once on ``scenario`` with ``seed``; write PNG, GIF and ACMI into ``out``."""
    entry = load_entry(tree)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    base = out / _stem(entry.name.split(" ")[0], scenario, seed, flight_model)
    paths = {kind: base.with_suffix(f".{kind}") for kind in ("png", "gif", "acmi")}
    tree_dot = base.with_name(base.name + "_tree.dot")
    env = TacviewRecorder(gym.make("Recon-v0", scenario=scenario, flight_model=flight_model),
                          paths["acmi"])
    world, vocabulary = env.unwrapped.world, env.unwrapped.vocabulary
    parsed = bt.parse(entry.text, vocabulary, source=str(tree))
    trace = bt.Trace(parsed, record=False)
    policy = bt.BTPolicy(parsed, vocabulary, trace)
    maps = [MapRenderer(world, size, size, show_true_target=true_target, tree=entry.name)
            for size in (PNG_SIZE, GIF_SIZE)]
    gif = GifFrames(gif_frames)
    try:
        obs, _ = env.reset(seed=seed)
        policy.reset()
        for m in maps:
            m.reset()
        step, info = 0, {}
        gif.offer(step, maps[1].image)
        while "mission" not in info:
            obs, _, _, _, info = env.step(policy(obs))
            step += 1
            for m in maps:
                m.record()
            gif.offer(step, maps[1].image)
        gif.finish(step, maps[1].image)
    finally:
        env.close()
    maps[0].image().save(paths["png"], optimize=True)
    gif.save(paths["gif"])
    dot = bt.to_dot(parsed, vocabulary, counts=trace.counts, heat=True, name=entry.name)
    tree_dot.write_text(dot, encoding="utf-8")
    tree_png, note = tree_dot.with_suffix(".png"), ""
    try:
        bt.write_picture(dot, tree_png)
    except bt.GraphvizError as error:
        tree_png, note = None, str(error)
    return Replay(MissionRecord.from_info(info), paths["png"], paths["gif"], paths["acmi"],
                  tree_dot, tree_png, note)


def summary_text(mission: MissionRecord) -> str:
    """The mission record as a few lines for people."""
    tiers = ", ".join(name for name, reached in mission.tiers.items() if reached) or "none"
    lines = [f"outcome {mission.outcome}   score {mission.score:.3f}   "
             f"time {mission.sim_time:.0f} s",
             f"tiers reached: {tiers}"]
    if mission.target_guarded_by:
        lines.append(f"target inside the engagement ring of {mission.target_guarded_by}")
    killed = f"   killed by {mission.killed_by}" if mission.killed_by else ""
    lines.append(f"fuel used {mission.fuel_used_kg:.0f} kg   flown "
                 f"{mission.distance_flown_m / 1000:.1f} km   exposure detected "
                 f"{mission.exposure_detected_s:.0f} s, tracked "
                 f"{mission.exposure_tracked_s:.0f} s, engaged "
                 f"{mission.exposure_engaged_s:.0f} s{killed}")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m baselines.replay", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tree", required=True,
                        help="tree file (bt text), shipped baseline name or ge run folder")
    parser.add_argument("--scenario", required=True, help="built-in scenario name or TOML path")
    parser.add_argument("--seed", type=at_least(0), required=True)
    parser.add_argument("--flight-model", choices=FLIGHT_MODELS, default="kinematic")
    parser.add_argument("--out", required=True, help="folder for the PNG, GIF and ACMI files")
    parser.add_argument("--gif-frames", type=at_least(1), default=80,
                        help="most frames in the GIF (default 80)")
    parser.add_argument("--hide-true-target", action="store_true",
                        help="draw the target only once detected (default: mark its true "
                             "position from the start)")
    args = parser.parse_args(argv)
    if Path(args.out).exists() and not Path(args.out).is_dir():
        print(f"error: --out {args.out}: is a file, not a folder", file=sys.stderr)
        return 2
    try:
        result = replay(args.tree, args.scenario, args.seed, args.out, args.flight_model,
                        args.gif_frames, not args.hide_true_target)
    except (bt.TreeSyntaxError, bt.BindError, bt.TreeStructureError, ScenarioError,
            FileNotFoundError, ValueError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    except OSError as error:
        print(f"error: {error.filename or args.out}: {error.strerror}", file=sys.stderr)
        return 2
    print(summary_text(result.mission))
    for kind in ("png", "gif", "acmi", "tree_dot", "tree_png"):
        if getattr(result, kind) is not None:
            print(f"{kind}: {getattr(result, kind)}")
    if result.note:
        print(f"note: {result.note}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
