"""Ending the processes a grading run started, and only those.

A submission's code can start processes of its own, in new sessions that no
process-group kill reaches. Every process of a run therefore inherits an
environment variable with a token unique to that run, and
:func:`end_marked_processes` kills the processes that carry it (read from
``/proc``, where available). Killing by that token rather than by a recorded
process id cannot hit an unrelated process that reused the id.
"""

from __future__ import annotations

import os
import signal
import subprocess
import time
import uuid
from pathlib import Path

__all__ = ["RUN_TOKEN_VARIABLE", "end_marked_processes", "kill_process_group", "new_run_token"]

#: Environment variable that marks every process of one grading run.
RUN_TOKEN_VARIABLE = "COURSE_LAB_GRADING_RUN"


def new_run_token() -> str:
    """A fresh token for one run."""
    return uuid.uuid4().hex


def kill_process_group(process: subprocess.Popen) -> None:
    """Kill the process group led by ``process`` (started with ``start_new_session=True``) if it still runs.

    Only call it before ``process`` has been waited for: afterwards its id may
    belong to someone else.
    """
    if process.poll() is not None:
        return
    try:
        os.killpg(process.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


def _marked_pids(token: str) -> list[int]:
    marker = f"{RUN_TOKEN_VARIABLE}={token}".encode()
    pids = []
    for entry in Path("/proc").iterdir() if Path("/proc").is_dir() else ():
        if not entry.name.isdigit() or int(entry.name) == os.getpid():
            continue
        try:
            if marker in (entry / "environ").read_bytes().split(b"\0"):
                pids.append(int(entry.name))
        except OSError:  # gone meanwhile, or another user's process
            continue
    return pids


def end_marked_processes(token: str, rounds: int = 3) -> int:
    """Kill every process whose environment carries the run ``token``; return how many were killed.

    Several rounds catch children started while their parents were being killed.
    Where ``/proc`` does not exist this does nothing.
    """
    killed = 0
    for _ in range(rounds):
        pids = _marked_pids(token)
        if not pids:
            break
        for pid in pids:
            try:
                os.kill(pid, signal.SIGKILL)
                killed += 1
            except (ProcessLookupError, PermissionError):
                pass
        time.sleep(0.05)  # let them go before looking for children they started meanwhile
    return killed
