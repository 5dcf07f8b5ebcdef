"""Atomic file writes: every file ddmr and its tools write appears whole or not at all.

A file is written to a temporary file beside it and renamed onto it: a reader sees the old file
or the new one, concurrent writers each rename a whole file, and an exception or an interrupt
(KeyboardInterrupt included) leaves the old file as it was and no temporary behind.  A writer
killed outright (SIGKILL, a power cut) cannot remove its temporary: the next write of the same
file does, and .gitignore names their pattern (".NAME.RANDOM.tmp.SUFFIX") meanwhile.
"""
from __future__ import annotations

import contextlib
import errno
import os
import pathlib
import re
import stat
import tempfile

try:
    import fcntl
except ImportError:   # not POSIX: temporaries are not locked, and none is taken for a dead one
    fcntl = None

__all__ = ["atomic_path", "write_text", "file_in_the_way"]


@contextlib.contextmanager
def atomic_path(path, permissions=None):
    """Write `path` atomically: yield a temporary file's path to write to, then rename it onto path.

    Parameters
    ----------
    path : str or pathlib.Path
        The file to (re)place; its folder is created if it is missing.  A symbolic link is
        followed: the file it names is replaced, the link kept.
    permissions : int, optional
        Mode bits of the new file.  Default: those of the file it replaces, or, for a new file,
        ``0o666`` less the umask (what ``open`` gives; a temporary file alone would be private).

    Yields
    ------
    pathlib.Path
        A new, empty file in path's folder, whose name ends like path's (a writer that picks the
        format by the extension picks the right one).  The rename happens when the block ends
        without an exception; on any exception the temporary file is removed and the exception
        goes on.  Temporaries of path left by writers killed outright are removed first.

    Raises
    ------
    OSError
        If the folder cannot be written (before the block runs) or the rename fails;
        IsADirectoryError if path is a folder, NotADirectoryError naming the file in the way if
        path's folder or one above it is a file.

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
    if path.is_symlink():   # write the file the link names: the link stays a link
        path = pathlib.Path(os.path.realpath(path))
    if path.is_dir():
        raise IsADirectoryError(errno.EISDIR, f"{path} is a folder, not a file to write")
    blocker = file_in_the_way(path.parent)
    if blocker is not None:
        raise NotADirectoryError(errno.ENOTDIR, f"{path} cannot be written: {blocker} is a file, "
                                                f"not a folder")
    path.parent.mkdir(parents=True, exist_ok=True)
    _remove_dead_temporaries(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=f".tmp{path.suffix}")
    try:
        _lock(fd)   # held until the rename: the mark of a live writer's temporary
        yield pathlib.Path(tmp)
        if permissions is None:
            permissions = os.stat(path).st_mode & 0o777 if path.exists() else 0o666 & ~_umask()
        os.chmod(tmp, permissions)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    finally:
        os.close(fd)


def _lock(fd):
    """Lock the open file fd (True), without waiting; False if another process holds it, or the
    file system has no locks.  The lock goes with the process: a killed writer's is released."""
    if fcntl is None:
        return False
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:   # held (BlockingIOError), or no locks here (ENOLCK): not ours to take
        return False
    return True


def _remove_dead_temporaries(path):
    """Remove the temporaries of path that writers killed outright left: the regular files named
    as atomic_path names them (mkstemp's 8 random characters) that no live writer holds locked.
    Other files beside path, and a live writer's temporary, are left alone."""
    pattern = re.compile(re.escape(f".{path.name}.") + r"[a-z0-9_]{8}" + re.escape(f".tmp{path.suffix}"))
    try:
        names = [name for name in os.listdir(path.parent) if pattern.fullmatch(name)]
    except OSError:
        return
    for name in names:
        leftover = path.parent / name
        with contextlib.suppress(OSError):
            # no link followed, no wait on a FIFO: only a regular file is taken
            fd = os.open(leftover, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_NONBLOCK", 0))
            try:
                if stat.S_ISREG(os.fstat(fd).st_mode) and _lock(fd):
                    os.unlink(leftover)
            finally:
                os.close(fd)


def file_in_the_way(folder):
    """The first of folder and its parents that exists and is not a folder (a file, or a link to
    one), or None: why folder cannot be made or written into.

    Examples
    --------
    >>> import tempfile
    >>> here = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (here / "notes.txt").write_text("mine")
    >>> file_in_the_way(here / "notes.txt" / "figures") == here / "notes.txt"
    True
    >>> file_in_the_way(here / "figures") is None
    True
    """
    for place in (pathlib.Path(folder), *pathlib.Path(folder).parents):
        if place.exists() or place.is_symlink():
            return None if place.is_dir() else place
    return None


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
