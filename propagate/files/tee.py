"""A writer that hands one run's steps and events on to several sinks (the history file, a
rerun recording, ...): what the drivers write to when a run has observers."""

from __future__ import annotations


class TeeWriter:
    """Sends the loop's steps and events to several observers."""

    def __init__(self, *writers):
        self.writers = writers

    @property
    def events(self):
        return self.writers[0].events

    def start(self, scene, axes):
        for w in self.writers:
            w.start(scene, axes)

    def step(self, row, profile):
        for w in self.writers:
            w.step(row, profile)

    def event(self, ev):
        for w in self.writers:
            w.event(ev)

    def close(self):
        """Close every writer, even after one of them fails (the first failure is raised)."""
        failure = None
        for w in self.writers:
            try:
                w.close()
            except Exception as exc:  # noqa: BLE001 - passed on below, after the others are closed
                failure = failure or exc
        if failure is not None:
            raise failure
