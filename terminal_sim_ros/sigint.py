"""Worker processes that leave Ctrl-C to the command that started them.

A terminal's Ctrl-C sends SIGINT to the whole foreground process group: the command and
every worker process it started (the lattice build's multiprocessing pool, a sweep's local
Dask cluster). Each worker would print its own KeyboardInterrupt traceback. Started with
SIGINT ignored, the workers inherit that disposition (across fork, and across exec for
spawned interpreters, which then install no KeyboardInterrupt handler); the command alone
answers with its one line and stops them as it exits.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Callable
from typing import TypeVar

T = TypeVar('T')


def start_workers_ignoring_sigint(start: Callable[[], T]) -> T:
    """``start()`` (which starts worker processes) with SIGINT ignored while it runs, then
    this process's handler back. Off the main thread (where no handler can be set) it just
    calls ``start()``."""
    if threading.current_thread() is not threading.main_thread():
        return start()
    before = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        return start()
    finally:
        signal.signal(signal.SIGINT, before)
