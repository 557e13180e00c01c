"""Checkpoints: kill -9 and Ctrl-C mid-run then resume == an uninterrupted run; damaged files."""

import json
import logging
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from ge.checkpoint import CheckpointError, checkpoint_folder, latest_checkpoint, read_checkpoint
from ge.config import parse_config
from ge.run import run_evolution

ROOT = Path(__file__).resolve().parents[2]
# Each generation must take long enough to be interrupted at a checkpoint while the run goes
# on: with the compiled runner one episode is about a millisecond, so 10 trees x 20 episodes.
RECON = """
[run]
seed = 3
population = 10
generations = 8
workers = 2
[grammar]
file = "recon"
max_depth = 20
[init]
method = "ptc2"
min_size = 12
max_size = 30
max_depth = 12
[variation]
mutation_prob = 0.05
[selection]
elitism = 2
[evaluation]
episodes = 20
seed = 100
[fitness]
kind = "rollout"
scenarios = ["scenario1"]
"""
ANT = {"run": {"seed": 5, "population": 30, "generations": 4, "workers": 1, "progress": False},
       "grammar": {"file": "santafe"}, "init": {"max_size": 20, "max_depth": 8},
       "fitness": {"kind": "santafe"}}
WALL = re.compile(rb'"wall_time": [^,}]+')


def evolve(*args: str) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    # Ctrl-C must reach the child even when this process was started with SIGINT ignored (as a
    # background job of a non-interactive shell is): the child inherits an ignored SIGINT.
    return subprocess.Popen([sys.executable, "-m", "ge", "evolve", "--quiet", *args], cwd=ROOT,
                            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


def signal_after(proc: subprocess.Popen, out: Path, generation: int, sig: int) -> int:
    """Send ``sig`` once a checkpoint of ``generation`` exists; returns the exit code."""
    target = checkpoint_folder(out) / f"gen-{generation:06d}.ckpt"
    while not target.exists():
        assert proc.poll() is None, proc.stderr.read().decode()
        time.sleep(0.02)
    proc.send_signal(sig)
    return proc.wait(timeout=120)


def wall_free(path: Path) -> bytes:
    """The log without its one machine-dependent field (wall_time: JSONL key, CSV column)."""
    data = path.read_bytes()
    if path.suffix == ".csv":
        return b"\n".join(b",".join(row.split(b",")[:-1]) for row in data.splitlines())
    return WALL.sub(b'"wall_time": 0', data)


def final_population(out: Path) -> bytes:
    state = latest_checkpoint(out).state
    return json.dumps([[i.genome, i.phenotype, i.fitness.value, dict(i.fitness.extra)]
                       for i in state.population], sort_keys=True).encode()


def test_kill_9_and_ctrl_c_then_resume_equal_an_uninterrupted_run(tmp_path):
    config = tmp_path / "tiny.toml"
    config.write_text(RECON)
    whole, broken = tmp_path / "whole", tmp_path / "broken"
    assert evolve("--config", str(config), "--out", str(whole)).wait(timeout=300) == 0

    run = evolve("--config", str(config), "--out", str(broken))
    assert signal_after(run, broken, 1, signal.SIGKILL) == -signal.SIGKILL
    assert not (broken / "summary.json").exists()
    with (broken / "generations.jsonl").open("a") as fh:  # as if killed in the middle of a write
        fh.write('{"generation": 99, "be')
    run = evolve("--resume", str(broken))
    assert signal_after(run, broken, 3, signal.SIGINT) == 130
    assert b"--resume" in run.stderr.read()
    assert latest_checkpoint(broken).state.generation < 8
    assert evolve("--resume", str(broken)).wait(timeout=300) == 0

    for name in ("generations.jsonl", "generations.csv"):
        assert wall_free(broken / name) == wall_free(whole / name)
    assert final_population(broken) == final_population(whole)
    assert json.loads((broken / "summary.json").read_text())["best_phenotype"] == json.loads(
        (whole / "summary.json").read_text())["best_phenotype"]


@pytest.fixture()
def ant_run(tmp_path):
    cfg = parse_config({**ANT, "run": {**ANT["run"], "out": str(tmp_path / "ant")}})
    return cfg, run_evolution(cfg)


def test_a_truncated_checkpoint_is_reported_and_the_previous_one_used(ant_run, caplog):
    cfg, result = ant_run
    newest, previous = sorted(checkpoint_folder(result.out).glob("gen-*.ckpt"), reverse=True)
    newest.write_bytes(newest.read_bytes()[:-100])
    with pytest.raises(CheckpointError, match=rf"{re.escape(str(newest))}: truncated"):
        read_checkpoint(newest)
    with caplog.at_level(logging.WARNING, logger="ge"):
        resumed = latest_checkpoint(result.out)
    assert resumed.path == previous and "truncated" in caplog.text
    assert resumed.state.generation == cfg.run.generations - 1
    again = run_evolution(cfg, resume=resumed)
    assert [i.genome for i in again.state.population] == [
        i.genome for i in result.state.population]


def test_files_that_are_not_checkpoints_give_clear_errors(ant_run, tmp_path):
    folder = checkpoint_folder(ant_run[1].out)
    for path in folder.glob("gen-*.ckpt"):
        path.write_bytes(b"hello\n")
    with pytest.raises(CheckpointError, match="no intact checkpoint: .*not a checkpoint"):
        latest_checkpoint(ant_run[1].out)
    with pytest.raises(CheckpointError, match="no checkpoint files"):
        latest_checkpoint(tmp_path / "nothing")
