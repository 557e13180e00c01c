"""Never lose a run: a folder holding a run is refused, locked while in use, checkpoints are bound
to their run, Ctrl-C says what is true, outputs get normal file modes, unloadable pickles fall
back (issue 26's data-loss items; each of these failed before its fix)."""

from __future__ import annotations

import hashlib
import json
import os
import pickle
import shutil
import socket
import stat
import subprocess
import sys
from pathlib import Path

import pytest

from ge.checkpoint import MAGIC, checkpoint_folder, latest_checkpoint
from ge.cli import main
from ge.config import parse_config
from ge.run import run_evolution
from ge.runfolder import LOCK, RunFolderError

ANT = {"run": {"seed": 5, "population": 12, "generations": 2, "workers": 1, "progress": False},
       "grammar": {"file": "santafe"}, "init": {"max_size": 20, "max_depth": 8},
       "fitness": {"kind": "santafe"}}


def ant(out: Path, **run) -> object:
    return parse_config({**ANT, "run": {**ANT["run"], "out": str(out), **run}}, "ant.toml")


def config_file(tmp_path: Path, out: Path, **run) -> Path:
    lines = [f"[{table}]\n" + "".join(f"{k} = {json.dumps(v)}\n" for k, v in values.items())
             for table, values in {**ANT, "run": {**ANT["run"], "out": str(out), **run}}.items()]
    path = tmp_path / "ant.toml"
    path.write_text("\n".join(lines))
    return path


def test_a_folder_holding_a_run_is_refused_and_left_as_it_was(tmp_path):
    out = tmp_path / "run"
    run_evolution(ant(out))
    before = {p.name: p.read_bytes() for p in out.glob("*") if p.is_file()}
    with pytest.raises(RunFolderError, match=r"holds a run already .*--overwrite"):
        run_evolution(ant(out, seed=6))
    assert {p.name: p.read_bytes() for p in out.glob("*") if p.is_file()} == before
    assert main(["evolve", "--config", str(config_file(tmp_path, out, seed=6)), "--quiet"]) == 2


def test_overwrite_removes_the_old_run_first(tmp_path, capsys):
    out = tmp_path / "run"
    run_evolution(ant(out, generations=4))
    assert max(checkpoint_folder(out).glob("gen-*.ckpt")).name == "gen-000004.ckpt"
    assert main(["evolve", "--config", str(config_file(tmp_path, out, seed=6)), "--quiet",
                 "--overwrite"]) == 0
    # the old run's later checkpoint is gone, so the newest one is the new run's
    assert sorted(p.name for p in checkpoint_folder(out).glob("gen-*.ckpt")) == [
        "gen-000001.ckpt", "gen-000002.ckpt"]
    assert latest_checkpoint(out).config.run.seed == 6


def test_a_live_lock_is_refused_and_a_stale_one_taken_over(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    (out / LOCK).write_text(json.dumps({"host": socket.gethostname(), "pid": os.getpid()}))
    with pytest.raises(RunFolderError, match=rf"another run holds it .*pid {os.getpid()}"):
        run_evolution(ant(out))
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    (out / LOCK).write_text(json.dumps({"host": socket.gethostname(), "pid": dead.pid}))
    run_evolution(ant(out))
    assert not (out / LOCK).exists()  # released at the end


def test_a_checkpoint_of_another_run_is_refused(tmp_path):
    mine, other = tmp_path / "mine", tmp_path / "other"
    run_evolution(ant(mine))
    run_evolution(ant(other, seed=9))
    for path in checkpoint_folder(mine).glob("gen-*.ckpt"):
        path.unlink()
    for path in checkpoint_folder(other).glob("gen-*.ckpt"):
        shutil.copy(path, checkpoint_folder(mine))
    foreign = latest_checkpoint(mine)
    with pytest.raises(RunFolderError, match="belongs to another run"):
        run_evolution(foreign.config.with_overrides(out=str(mine)), resume=foreign)
    assert main(["evolve", "--resume", str(mine), "--quiet"]) == 2


def test_a_resume_that_only_extends_generations_goes_on(tmp_path):
    out = tmp_path / "run"
    run_evolution(ant(out))
    checkpoint = latest_checkpoint(out)
    longer = checkpoint.config.with_overrides(generations=3)
    assert run_evolution(longer, resume=checkpoint).state.generation == 3
    other = checkpoint.config.with_overrides(seed=99)
    with pytest.raises(RunFolderError, match="config differs"):
        run_evolution(other, resume=latest_checkpoint(out))


def test_ctrl_c_before_the_first_checkpoint_says_there_is_none(tmp_path, monkeypatch, capsys):
    (tmp_path / "stopper.py").write_text(
        "def make(cfg):\n    def fitness(phenotype, seeds):\n        raise KeyboardInterrupt\n"
        "    return fitness\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    path = config_file(tmp_path, tmp_path / "run")
    path.write_text(path.read_text().replace('kind = "santafe"', 'kind = "stopper:make"'))
    assert main(["evolve", "--config", str(path), "--quiet"]) == 130
    err = capsys.readouterr().err
    assert "no checkpoint was written yet" in err and "--resume" not in err


def test_outputs_get_the_umask_mode_of_plain_files(tmp_path):
    out = tmp_path / "run"
    run_evolution(ant(out))
    plain = stat.S_IMODE((out / "generations.jsonl").stat().st_mode)
    for path in (out / "summary.json", out / "best.txt",
                 *checkpoint_folder(out).glob("gen-*.ckpt")):
        assert stat.S_IMODE(path.stat().st_mode) == plain, path.name


def test_a_checkpoint_whose_pickle_does_not_load_falls_back(tmp_path):
    out = tmp_path / "run"
    run_evolution(ant(out))
    newest = max(checkpoint_folder(out).glob("gen-*.ckpt"))
    payload = pickle.dumps(0, protocol=0).replace(b"I0", b"cno_such_module\nThing\n)R")
    header = json.loads(newest.read_bytes()[len(MAGIC):].split(b"\n", 1)[0])
    header.update(payload_bytes=len(payload), sha256=hashlib.sha256(payload).hexdigest())
    newest.write_bytes(MAGIC + json.dumps(header).encode() + b"\n" + payload)
    assert latest_checkpoint(out).state.generation == 1
