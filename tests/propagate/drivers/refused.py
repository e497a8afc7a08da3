"""The refusal check the drivers' tests share: a bad scene given to ``propagate run`` exits 2 with one
line naming its key, and writes no history."""

from __future__ import annotations

import subprocess
import sys


def refused_in_one_line(tmp_path, text: str, needle: str) -> None:
    """``propagate run`` on the scene ``text`` exits 2 with one line holding ``needle``, and writes no
    history."""
    f, out = tmp_path / "refused.toml", tmp_path / "refused.h5"
    f.write_text(text)
    p = subprocess.run([sys.executable, "-m", "propagate.cli", "run", str(f), "--out", str(out), "--quiet"],
                       capture_output=True, text=True, check=False, timeout=120)
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1 and needle in p.stderr, p.stderr
    assert not out.exists()
