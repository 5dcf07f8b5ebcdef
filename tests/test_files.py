"""ddmr.files.atomic_path, the one atomic writer (plotting, write_text, animation, the generator
and the tools use it): the old file or the new one, never half of one, and no temporary left
behind."""
import json
import os

import pytest

from ddmr import files
from ddmr.files import atomic_path


def _names(folder):
    return sorted(p.name for p in folder.iterdir())


def test_the_new_file_replaces_the_old_one_whole(tmp_path):
    target = tmp_path / "sub" / "k.json"   # a missing folder is made
    with atomic_path(target) as tmp:
        assert tmp.parent == target.parent and tmp.name.endswith(".json") and tmp != target
        tmp.write_text("new")
        assert not target.exists()          # nothing is in place before the block ends
    assert target.read_text() == "new" and _names(target.parent) == ["k.json"]


@pytest.mark.parametrize("error", [ValueError, KeyboardInterrupt])
def test_any_exception_keeps_the_old_file_and_removes_the_temporary(tmp_path, error):
    target = tmp_path / "f.svg"
    target.write_text("old")
    with pytest.raises(error):
        with atomic_path(target) as tmp:
            tmp.write_text("half")
            raise error
    assert target.read_text() == "old" and _names(tmp_path) == ["f.svg"]


def test_a_failed_rename_removes_the_temporary(tmp_path, monkeypatch):
    target = tmp_path / "f.png"
    monkeypatch.setattr(os, "replace", lambda *args: (_ for _ in ()).throw(OSError(28, "full")))
    with pytest.raises(OSError):
        with atomic_path(target) as tmp:
            tmp.write_text("new")
    assert _names(tmp_path) == []


def test_permissions_of_the_old_file_or_of_a_new_one(tmp_path):
    mask = os.umask(0o022)
    try:
        with atomic_path(tmp_path / "new") as tmp:
            tmp.write_text("x")
        assert (tmp_path / "new").stat().st_mode & 0o777 == 0o644   # not mkstemp's private 0600
        kept = tmp_path / "kept"
        kept.write_text("x")
        kept.chmod(0o640)
        with atomic_path(kept) as tmp:
            tmp.write_text("y")
        assert kept.stat().st_mode & 0o777 == 0o640
        with atomic_path(kept, permissions=0o600) as tmp:
            tmp.write_text("z")
        assert kept.stat().st_mode & 0o777 == 0o600
    finally:
        os.umask(mask)


def test_an_unwritable_folder_fails_before_the_block_runs(tmp_path):
    if os.geteuid() == 0:
        pytest.skip("root writes into a read-only folder")
    folder = tmp_path / "ro"
    folder.mkdir()
    folder.chmod(0o555)
    ran = []
    try:
        with pytest.raises(PermissionError):
            with atomic_path(folder / "f"):
                ran.append(True)
    finally:
        folder.chmod(0o755)
    assert not ran


def test_an_interrupted_text_write_leaves_the_old_file_whole(tmp_path, monkeypatch):
    path = files.write_text(tmp_path / "k.json", '{"a": 1}\n')

    def interrupted(fd, *args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(os, "replace", interrupted)
    with pytest.raises(KeyboardInterrupt):
        files.write_text(path, '{"a": 2}\n')
    assert json.loads(path.read_text()) == {"a": 1}
    assert [p.name for p in tmp_path.iterdir()] == ["k.json"]


def test_written_files_are_not_private(tmp_path):
    # the temporary file behind an atomic write is created 0600; the file it becomes must not be
    path = files.write_text(tmp_path / "k.json", "{}\n")
    assert path.stat().st_mode & 0o044 == 0o044 & ~_umask()


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask
