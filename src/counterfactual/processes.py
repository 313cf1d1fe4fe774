"""Worker processes that die with their parent.

A pool worker whose parent is killed (SIGKILL leaves the parent no chance to stop it) would be
reparented to PID 1 and run its unit to the end, holding a CPU and a SUMO instance for
nothing. :func:`exit_with_parent` makes a worker exit as soon as its parent is gone: on Linux
the kernel sends it SIGKILL when the parent dies (``prctl(PR_SET_PDEATHSIG)``, no polling);
elsewhere a daemon thread polls the parent's PID every 0.2 s.
"""

from __future__ import annotations

import ctypes
import os
import signal
import sys
import threading
import time

PR_SET_PDEATHSIG = 1  # from <linux/prctl.h>
_POLL_S = 0.2  # [s] the watchdog's period where prctl is not available


def _parent_death_signal(sig: int) -> bool:
    """Asks Linux to send `sig` to this process when its parent dies; False elsewhere or when
    the call fails."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        return int(libc.prctl(PR_SET_PDEATHSIG, sig, 0, 0, 0)) == 0
    except (OSError, AttributeError):
        return False


def _watch_parent(parent: int) -> None:
    while os.getppid() == parent:
        time.sleep(_POLL_S)
    os._exit(1)


def exit_with_parent(parent: int) -> None:
    """Makes this process exit when the process `parent` (its parent's PID, passed from the
    parent: it may already be gone when this runs) dies.

    Args:
        parent: The parent's PID as the parent saw it (os.getpid() there).
    """
    armed = _parent_death_signal(signal.SIGKILL)
    if os.getppid() != parent:  # the parent died before the signal was armed
        os._exit(1)
    if not armed:
        threading.Thread(target=_watch_parent, args=(parent,), daemon=True).start()


def pool_worker_init(parent: int) -> None:
    """Initializer of the dataset's pool workers: they die with the parent and leave Ctrl-C
    to it (the parent stops them and keeps every finished shard).

    Args:
        parent: The parent's PID.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    exit_with_parent(parent)
