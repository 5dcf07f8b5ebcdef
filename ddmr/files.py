"""Atomic file writes: every file ddmr and its tools write appears whole or not at all.

A file is written to a temporary file beside it and renamed onto it: a reader sees the old file
or the new one, concurrent writers each rename a whole file, and an exception or an interrupt
(KeyboardInterrupt included) leaves the old file as it was and no temporary behind.
"""
from __future__ import annotations

import contextlib
import os
import pathlib
import tempfile

__all__ = ["atomic_path", "write_text"]


@contextlib.contextmanager
def atomic_path(path, permissions=None):
    """Write `path` atomically: yield a temporary file's path to write to, then rename it onto path.

    Parameters
    ----------
    path : str or pathlib.Path
        The file to (re)place; its folder is created if it is missing.
    permissions : int, optional
        Mode bits of the new file.  Default: those of the file it replaces, or, for a new file,
        ``0o666`` less the umask (what ``open`` gives; a temporary file alone would be private).

    Yields
    ------
    pathlib.Path
        A new, empty file in path's folder, whose name ends like path's (a writer that picks the
        format by the extension picks the right one).  The rename happens when the block ends
        without an exception; on any exception the temporary file is removed and the exception
        goes on.

    Raises
    ------
    OSError
        If the folder cannot be written (before the block runs) or the rename fails.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> target = pathlib.Path(tempfile.mkdtemp()) / "numbers.txt"
    >>> with atomic_path(target) as tmp:
    ...     _ = tmp.write_text("1.616\\n")
    >>> target.read_text()
    '1.616\\n'
    >>> sorted(p.name for p in target.parent.iterdir())
    ['numbers.txt']
    """
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=f".tmp{path.suffix}")
    os.close(fd)
    try:
        yield pathlib.Path(tmp)
        if permissions is None:
            permissions = os.stat(path).st_mode & 0o777 if path.exists() else 0o666 & ~_umask()
        os.chmod(tmp, permissions)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_text(path, text: str) -> pathlib.Path:
    """Write `text` to `path` atomically (atomic_path): an interrupt leaves either the old file or
    the new one, never half of one.

    Parameters
    ----------
    path : str or pathlib.Path
        The file; its folder is created if missing.
    text : str
        What it will hold.

    Returns
    -------
    pathlib.Path
        path.

    Examples
    --------
    >>> import tempfile
    >>> path = write_text(pathlib.Path(tempfile.mkdtemp()) / "table.md", "| a |\\n")
    >>> path.read_text(), sorted(p.name for p in path.parent.iterdir())
    ('| a |\\n', ['table.md'])
    """
    with atomic_path(path) as tmp, open(tmp, "w") as handle:
        handle.write(text)
    return pathlib.Path(path)
