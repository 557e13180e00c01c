"""The speed benchmark runs and its three engines and the flat interpreter agree (its timing is
not asserted)."""

import subprocess
import sys
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[2] / "benchmarks" / "bt_speed.py"


def test_bt_speed_benchmark_engines_agree():
    pytest.importorskip("py_trees")
    pytest.importorskip("behaviortreepy")
    out = subprocess.run([sys.executable, str(SCRIPT), "--ticks", "300", "--seconds", "0.02"],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr + out.stdout
    assert out.stdout.count("statuses and requests agree on all 300 ticks") == 2
    assert out.stdout.count("ours / py_trees = ") == 2
    assert out.stdout.count("(the flat program's node tick counts too)") == 2
    assert out.stdout.count("flat, C / ours = ") == 2
