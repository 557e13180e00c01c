"""benchmarks/rollout_speed.py runs and asserts identical records (its timing is not asserted)."""

import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import pytest

import recon_env  # noqa: F401 (registers Recon-v0)
from ge.fitnesses import runner

SCRIPT = Path(__file__).resolve().parents[2] / "benchmarks" / "rollout_speed.py"


@pytest.mark.skipif(runner.unavailable(gym.make("Recon-v0")) is not None,
                    reason="the compiled core is not built")
def test_rollout_speed_benchmark_runs_and_its_records_agree():
    out = subprocess.run([sys.executable, str(SCRIPT), "--seeds", "1", "--generated", "2",
                          "--random-trees", "2", "--jsbsim-seeds", "0"],
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr + out.stdout
    assert out.stdout.count("records identical") == 3
    assert all(f"speed-up {group} " in out.stdout
               for group in ("scenario1", "scenario3", "generated"))
