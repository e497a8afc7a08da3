import subprocess

import pytest


def mount_tmpfs(path, size: str) -> bool:
    """Mount a tmpfs of ``size`` at ``path`` (needs root); whether it worked."""
    path.mkdir(exist_ok=True)
    p = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(path)], capture_output=True,
                       check=False)
    return p.returncode == 0


@pytest.fixture
def small_fs(tmp_path):
    """A 2 MiB tmpfs (needs root; skipped elsewhere)."""
    mnt = tmp_path / "small"
    if not mount_tmpfs(mnt, "2M"):
        pytest.skip("cannot mount a size-limited tmpfs here (not root)")
    yield mnt
    subprocess.run(["umount", "-l", str(mnt)], check=False)
