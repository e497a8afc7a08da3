"""The files beside a history (``NAME.lock``, ``NAME.shadow``, ``NAME.prev``, ``NAME.new``,
``NAME.journal``) and the
outputs of a command are only ever regular files of the user who runs it.

A symbolic link planted in their place (in a shared directory, say) would make a run write
through it, over a file of the user's own; a FIFO or a device would block or swallow the
writes.  Such a file is refused before anything is written (:class:`SideFileError`, exit code 2
on the command line), and nothing is followed: the writer lock opens with ``O_NOFOLLOW``
(:mod:`propagate.files.locking`), and the shadow copies are checked before each is created
(:mod:`propagate.files.shadowfile`).
"""

from __future__ import annotations

import os
import stat

#: the companions of a history or sweep file ``NAME``
SUFFIXES = (".lock", ".shadow", ".prev", ".new", ".journal")


class SideFileError(ValueError):
    """A file the program would write is a link, not a regular file, or another user's."""


def check_side_file(path: str) -> None:
    """Refuse ``path`` unless it is absent or a regular file of this user (not followed if a link)."""
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        return
    why = ""
    if stat.S_ISLNK(st.st_mode):
        why = "is a symbolic link"
    elif not stat.S_ISREG(st.st_mode):
        why = "is not a regular file"
    elif st.st_uid != os.geteuid():
        why = "belongs to another user"
    if why:
        raise SideFileError(f"{path} {why}: refused, nothing was written (the program writes only regular "
                            "files of its own there; remove it, or choose another file name)")


def check_side_files(path: str) -> None:
    """:func:`check_side_file` for each companion of ``path`` (:data:`SUFFIXES`)."""
    for suffix in SUFFIXES:
        check_side_file(path + suffix)
