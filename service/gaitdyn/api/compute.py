"""Per-request CPU-time budget: compute endpoints run their work in a ``pebble.ProcessPool`` whose timeout kills the
worker process, so a runaway computation is really stopped (a thread or ``asyncio.wait_for`` timeout would not stop
CPU-bound Pinocchio code), the client gets 504 problem+json, and the pool starts a fresh worker for the next
request. Workers are started with ``spawn`` (no fork of a threaded server) and warm their models on start-up; an
``RLIMIT_CPU`` slightly above the budget is a backstop inside each worker.

With ``isolate_compute=False`` (tests, profiling) the work runs in the request thread with no budget.
"""

from __future__ import annotations

import multiprocessing
import resource
from concurrent.futures import TimeoutError as FutureTimeout
from concurrent.futures.process import BrokenProcessPool
from typing import Any, Callable

from pebble import ProcessPool
from pebble.common import ProcessExpired

__all__ = ["ComputePool", "ComputeTimeout", "ComputeUnavailable"]


class ComputeTimeout(Exception):
    """The computation exceeded the per-request budget (504)."""

    def __init__(self, budget_s: float):
        super().__init__(f"the computation exceeded its {budget_s:g} s budget and was stopped")
        self.budget_s = budget_s


class ComputeUnavailable(Exception):
    """The worker died for another reason (503)."""


def _init_worker(budget_s: float) -> None:
    soft = int(budget_s) + 2
    try:
        resource.setrlimit(resource.RLIMIT_CPU, (soft, soft + 1))
    except (ValueError, OSError):     # pragma: no cover - platform without RLIMIT_CPU
        pass
    from ..body import MODEL_NAMES
    from ..dynamics import load_model
    for name in MODEL_NAMES:
        load_model(name)


class ComputePool:
    def __init__(self, *, workers: int, budget_s: float, isolate: bool):
        self.budget_s = budget_s
        self.isolate = isolate
        self.workers = workers
        self.pool = self._new_pool() if isolate else None

    def _new_pool(self) -> ProcessPool:
        return ProcessPool(max_workers=self.workers, initializer=_init_worker, initargs=(self.budget_s,),
                           context=multiprocessing.get_context("spawn"))

    def run(self, fn: Callable[..., Any], *args: Any) -> Any:
        if self.pool is None:
            return fn(*args)
        future = self.pool.schedule(fn, args=args, timeout=self.budget_s)
        try:
            return future.result()
        except FutureTimeout:
            raise ComputeTimeout(self.budget_s) from None
        except ProcessExpired as exc:
            raise ComputeUnavailable(f"the computation's worker stopped ({exc})") from None
        except (BrokenProcessPool, RuntimeError) as exc:
            # the pool itself broke (e.g. a result that could not be sent back): replace it, answer 503
            self.pool.stop()
            self.pool = self._new_pool()
            raise ComputeUnavailable(f"the compute pool failed ({type(exc).__name__}) and was restarted") from None

    def close(self) -> None:
        if self.pool is not None:
            self.pool.stop()
            self.pool.join(timeout=5)
