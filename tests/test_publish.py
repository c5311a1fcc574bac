"""pchip.study.publish: atomic writes, umask permissions, symlinks written through, nothing left on failure."""
import os
import stat

import pytest

from pchip.study import publish


def leftovers(folder):
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("."))


def test_write_replaces_and_leaves_no_temporary(tmp_path):
    target = tmp_path / "a.txt"
    target.write_text("old")
    publish.write_text(target, "new")
    assert target.read_text() == "new"
    assert leftovers(tmp_path) == []


@pytest.mark.parametrize("mask", [0o022, 0o077, 0o002])
def test_mode_follows_the_umask(tmp_path, mask):
    old = os.umask(mask)
    try:
        publish.write_text(tmp_path / "f.txt", "x")
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "f.txt").stat().st_mode) == 0o666 & ~mask


def test_a_symlink_is_written_through(tmp_path):
    real = tmp_path / "real.txt"
    real.write_text("old")
    link = tmp_path / "link.txt"
    link.symlink_to(real)
    publish.write_text(link, "new")
    assert link.is_symlink() and real.read_text() == "new"


@pytest.mark.parametrize("error", [RuntimeError, KeyboardInterrupt])
def test_a_failed_write_keeps_the_old_file(tmp_path, error):
    target = tmp_path / "keep.txt"
    target.write_text("old")
    with pytest.raises(error):
        with publish.replacing(target) as tmp:
            tmp.write_text("half")
            raise error()
    assert target.read_text() == "old"
    assert leftovers(tmp_path) == []


def test_refusals_name_the_problem(tmp_path):
    with pytest.raises(IsADirectoryError, match="is a directory"):
        publish.write_text(tmp_path, "x")
    with pytest.raises(FileNotFoundError, match="no such directory"):
        publish.write_text(tmp_path / "no" / "f.txt", "x")
    assert list(tmp_path.iterdir()) == []
