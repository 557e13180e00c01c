"""An output folder belongs to one run: claimed, locked while it runs, never overwritten unasked.

``claim(out, config_hash, overwrite)`` starts a run in ``out``: it refuses a folder that holds
another run's files (:data:`RUN_FILES`) unless ``overwrite``, which removes them first; it takes
``out/.lock`` (the owner's host name and pid; a lock whose process is gone on this host is
stale and taken over) and refuses a folder another live run holds; and it writes ``run.json``
(a new run id and the hash of the config fields that change results). ``resume(out, ...)``
takes the lock of an existing run and returns its id, refusing a checkpoint of another run or
config. :meth:`Claim.release` (or leaving the ``with`` block) removes the lock.
"""

from __future__ import annotations

import json
import os
import secrets
import shutil
import socket
from dataclasses import dataclass
from pathlib import Path

import psutil

from ge.errors import GEError

LOCK = ".lock"
RUN_ID = "run.json"
RUN_FILES = ("generations.jsonl", "generations.csv", "summary.json", "best.txt",
             "progress.png", "checkpoints", RUN_ID)


class RunFolderError(GEError):
    """An output folder cannot be used: another run's files, a live lock, not a folder."""


@dataclass
class Claim:
    """A claimed output folder: the run's id; release the lock when done."""

    out: Path
    run_id: str
    config_hash: str

    def release(self) -> None:
        (self.out / LOCK).unlink(missing_ok=True)

    def __enter__(self) -> Claim:
        return self

    def __exit__(self, *exc: object) -> None:
        self.release()


def _owner() -> dict[str, object]:
    return {"host": socket.gethostname(), "pid": os.getpid()}


def _lock(out: Path) -> None:
    path = out / LOCK
    for _ in range(2):
        try:
            fd = os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o666)
        except FileExistsError:
            try:
                held = json.loads(path.read_text())
            except (OSError, ValueError):
                held = {}
            here = held.get("host") == socket.gethostname()
            if here and isinstance(held.get("pid"), int) and not psutil.pid_exists(held["pid"]):
                path.unlink(missing_ok=True)  # stale: its process is gone
                continue
            raise RunFolderError(f"{out}: another run holds it (lock {path}: host "
                                 f"{held.get('host', '?')}, pid {held.get('pid', '?')}); wait "
                                 f"for it, or delete the lock if that run is dead") from None
        with os.fdopen(fd, "w") as fh:
            json.dump(_owner(), fh)
        return
    raise RunFolderError(f"{out}: could not take the lock {path}")


def _folder(out: Path) -> None:
    if out.exists() and not out.is_dir():
        raise RunFolderError(f"{out}: is a file, not an output folder")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise RunFolderError(f"{out}: cannot create the output folder ({exc.strerror})") from exc


def held_files(out: str | Path) -> list[str]:
    """The names of :data:`RUN_FILES` that ``out`` holds: empty for a folder free to claim."""
    return [name for name in RUN_FILES if (Path(out) / name).exists()]


def claim(out: str | Path, config_hash: str, overwrite: bool = False) -> Claim:
    """Start a new run in ``out`` (see the module docstring)."""
    out = Path(out)
    _folder(out)
    _lock(out)
    try:
        found = held_files(out)
        if found and not overwrite:
            raise RunFolderError(f"{out}: holds a run already ({', '.join(found)}); continue it "
                                 f"with --resume {out}, choose another --out, or pass "
                                 f"--overwrite to replace it")
        for name in found:
            target = out / name
            shutil.rmtree(target) if target.is_dir() else target.unlink()
        run_id = secrets.token_hex(8)
        (out / RUN_ID).write_text(json.dumps({"run_id": run_id, "config_hash": config_hash})
                                  + "\n")
    except BaseException:
        (out / LOCK).unlink(missing_ok=True)
        raise
    return Claim(out, run_id, config_hash)


def resume(out: str | Path, run_id: str | None, checkpoint_hash: str,
           config_hash: str, also: tuple[str, ...] = ()) -> Claim:
    """Continue the run in ``out`` from a checkpoint carrying ``run_id`` and
    ``checkpoint_hash``, with a config whose hash is ``config_hash``; the folder's and the
    checkpoint's hash may also be one of ``also`` (the config's hash by older versions), and
    ``run.json`` then takes ``config_hash``. A checkpoint of another
    run, or a config that would change the run's course, is refused. A folder and checkpoint
    from before run ids (neither has one) are adopted under a new id."""
    out = Path(out)
    _folder(out)
    _lock(out)
    try:
        try:
            own = json.loads((out / RUN_ID).read_text())
        except (OSError, ValueError):
            own = None
        if own is None and run_id is None:  # both from before run ids: adopt the run
            run_id = secrets.token_hex(8)
            (out / RUN_ID).write_text(json.dumps({"run_id": run_id,
                                                  "config_hash": config_hash}) + "\n")
            own = {"run_id": run_id, "config_hash": config_hash}
            checkpoint_hash = config_hash
        if own is None:
            raise RunFolderError(f"{out}: no {RUN_ID}, but the checkpoint names run {run_id}: "
                                 f"it was copied from another run's folder; refusing it")
        if own.get("run_id") != run_id:
            raise RunFolderError(f"{out}: the checkpoint belongs to another run (run "
                                 f"{run_id or 'without an id'}; this folder's run is "
                                 f"{own.get('run_id')}); refusing it")
        hashes = (config_hash, *also)  # the config's hash, and its hash by older versions
        if own.get("config_hash") not in hashes or checkpoint_hash not in hashes:
            raise RunFolderError(f"{out}: the config differs from the run's in fields that "
                                 f"change its course; refusing to resume with it")
        if own.get("config_hash") != config_hash:
            (out / RUN_ID).write_text(json.dumps({"run_id": run_id,
                                                  "config_hash": config_hash}) + "\n")
    except BaseException:
        (out / LOCK).unlink(missing_ok=True)
        raise
    return Claim(out, run_id, config_hash)
