"""The loop around the steps of either driver: progress and stop requests.

Both drivers step through :func:`stepping`: a progress bar (tqdm) and SIGINT/SIGTERM turned into a
``KeyboardInterrupt`` between steps, never inside a write, so an interrupted history stays valid and
resumable.
"""

from __future__ import annotations

import contextlib
import signal
import threading


@contextlib.contextmanager
def _stop_requests():
    """A list that becomes non-empty when SIGINT or SIGTERM arrives (main thread only)."""
    requests: list[int] = []
    if threading.current_thread() is not threading.main_thread():
        yield requests
        return
    previous = {sig: signal.getsignal(sig) for sig in (signal.SIGINT, signal.SIGTERM)}
    for sig in previous:
        signal.signal(sig, lambda signum, frame: requests.append(signum))
    try:
        yield requests
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


@contextlib.contextmanager
def stepping(progress: bool, total: int, initial: int, unit: str):
    """The loop around the steps of either driver: a progress bar (tqdm, off when stderr is not a
    terminal) and the stop requests of :func:`_stop_requests`.  Yields ``tick(postfix, finished)``,
    called after each step: it advances the bar (``postfix()`` is evaluated only when a bar is
    shown) and raises ``KeyboardInterrupt`` between steps, never inside a write, when a stop was
    requested and the run is not finished."""
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=total, initial=initial, unit=unit, leave=True, dynamic_ncols=True, disable=None)
    with _stop_requests() as stop:
        def tick(postfix, finished: bool) -> None:
            if bar is not None:
                bar.update(1)
                bar.set_postfix_str(postfix())
            if stop and not finished:
                raise KeyboardInterrupt
        try:
            yield tick
        finally:
            if bar is not None:
                bar.close()


def step_until_done(step, state, progress: bool, total: int, postfix):
    """``state = step(state)`` until ``state.done``, through :func:`stepping` (progress bar, stop
    requests between steps); ``postfix(k, state)`` describes the bar after a step at level ``k``.
    The load-level loops of one crack and of several share it."""
    with stepping(progress, total, state.step, "step") as tick:
        while not state.done:
            k = state.k
            state = step(state)
            tick(lambda k=k, st=state: postfix(k, st), state.done)
    return state
