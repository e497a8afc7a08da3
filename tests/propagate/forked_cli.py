"""The command line in a forked child of the test process: a separate process (its own exit code,
``os._exit`` and signals included, and its own file descriptors), without the second or so that a
new interpreter spends importing NumPy, SciPy, h5py and the package.

``run(*args)`` answers as ``subprocess.run([python, "-m", "propagate.cli", *args],
capture_output=True, text=True)`` does; ``setup`` runs in the child first (what a wrapper script
would patch before ``main``); ``start`` is ``subprocess.Popen``'s counterpart.  Tests that need a
new interpreter keep ``subprocess``: the entry point, an import's side effects, sweeps (a Dask
cluster hangs in a fork of a process that ran one before), the rerun commands (rerun's Rust
logger is inherited), and every command that runs numba's parallel loops (``field``, ``replay`` with stress maps), since GNU OpenMP
terminates a forked child of a process that has used it ("fork() called from a process already
using GNU OpenMP, this is unsafe")."""

from __future__ import annotations

import faulthandler
import os
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable


def run(*args: str, env: dict | None = None, setup: Callable[[], None] | None = None,
        timeout: float = 300) -> subprocess.CompletedProcess:
    """``propagate.cli.main(args)`` in a forked child; its exit code, stdout and stderr."""
    return start(*args, env=env, setup=setup).wait(timeout)


class Started:
    """A forked ``main(args)`` that runs while the test goes on (as ``subprocess.Popen``)."""

    def __init__(self, args: tuple, pid: int, out, err):
        self.args, self.pid, self._out, self._err = args, pid, out, err

    def wait(self, timeout: float = 300) -> subprocess.CompletedProcess:
        """Its exit code, stdout and stderr once it has ended (killed after ``timeout`` seconds)."""
        deadline = time.monotonic() + timeout
        try:
            while True:
                reaped, status = os.waitpid(self.pid, os.WNOHANG)
                if reaped:
                    break
                if time.monotonic() > deadline:
                    os.kill(self.pid, signal.SIGKILL)
                    os.waitpid(self.pid, 0)
                    raise subprocess.TimeoutExpired(["propagate", *self.args], timeout)
                time.sleep(0.005)
            self._out.seek(0)
            self._err.seek(0)
            return subprocess.CompletedProcess(["propagate", *self.args], os.waitstatus_to_exitcode(status),
                                               self._out.read().decode(errors="replace"),
                                               self._err.read().decode(errors="replace"))
        finally:
            self._out.close()
            self._err.close()


def start(*args: str, env: dict | None = None, setup: Callable[[], None] | None = None) -> Started:
    """Fork a child that runs ``propagate.cli.main(args)``, its output into temporary files."""
    out, err = tempfile.TemporaryFile(), tempfile.TemporaryFile()      # noqa: SIM115 - closed by wait()
    sys.stdout.flush()
    sys.stderr.flush()
    pid = os.fork()
    if pid == 0:
        code = 3
        try:
            faulthandler.disable()
            os.dup2(out.fileno(), 1)
            os.dup2(err.fileno(), 2)
            sys.stdout = open(1, "w", closefd=False)          # noqa: SIM115 - the child's own streams
            sys.stderr = open(2, "w", closefd=False)          # noqa: SIM115
            os.environ.update(env or {})
            signal.signal(signal.SIGINT, signal.default_int_handler)
            signal.signal(signal.SIGTERM, signal.SIG_DFL)
            if setup is not None:
                setup()
            from propagate.cli import main
            try:
                code = main(list(args))
            except SystemExit as exc:
                code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 2)
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
            os._exit(code if isinstance(code, int) else 0)
    return Started(args, pid, out, err)
