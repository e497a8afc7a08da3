"""The resume check the growth and dynamic tests share: cut a stored history, resume it from the
command line, and ask for the uninterrupted run bit for bit."""

from __future__ import annotations

import subprocess
import sys

import h5py
import numpy as np

from propagate.files.history import _truncate, load


def cut_resume_and_compare(path, full, keep: int, profiles: tuple = (), timeout: float = 600) -> None:
    """Cut the history at ``path`` to ``keep`` rows, ``propagate run --resume`` it, and ask for
    ``full``'s rows, the named ``profiles`` and the events, bit for bit."""
    with h5py.File(path, "r+") as f:
        _truncate(f, keep)
    p = subprocess.run([sys.executable, "-m", "propagate.cli", "run", "--resume", str(path), "--quiet"],
                       capture_output=True, text=True, check=False, timeout=timeout)
    assert p.returncode in (0, 1), p.stderr
    again = load(str(path))
    assert len(again) == len(full)
    for k, v in full.steps.items():
        assert np.array_equal(again.steps[k], v, equal_nan=True), k
    for k in profiles:
        assert np.array_equal(again.profiles[k], full.profiles[k], equal_nan=True), k
    assert [e.as_dict() for e in again.events] == [e.as_dict() for e in full.events]
