import os
import stat

import pytest

from robarch.errors import InputError
from robarch.io import write_file, write_tree


def test_write_tree_creates_folder_whole(tmp_path):
    out = tmp_path / "new"
    write_tree(out, {"a.txt": "A", "sub/b.bin": b"B"})
    assert (out / "a.txt").read_text() == "A" and (out / "sub" / "b.bin").read_bytes() == b"B"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["new"]  # no stage folder left behind


def test_write_tree_replaces_files_in_existing_folder(tmp_path):
    (tmp_path / "keep.txt").write_text("old")
    (tmp_path / "a.txt").write_text("old")
    write_tree(tmp_path, {"a.txt": "new"})
    assert (tmp_path / "a.txt").read_text() == "new" and (tmp_path / "keep.txt").read_text() == "old"
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_write_tree_refuses_a_file_as_folder(tmp_path):
    (tmp_path / "f").write_text("x")
    with pytest.raises(InputError, match="expected an output folder, found a file"):
        write_tree(tmp_path / "f", {"a": "b"})


def test_outputs_follow_the_umask(tmp_path):
    old = os.umask(0o022)
    try:
        path = write_file(tmp_path / "plan.txt", "x")
        out = write_tree(tmp_path / "dir", {"a": "b"})[0]
    finally:
        os.umask(old)
    assert stat.S_IMODE(path.stat().st_mode) == 0o644
    assert stat.S_IMODE(out.stat().st_mode) == 0o644
    assert stat.S_IMODE(out.parent.stat().st_mode) == 0o755
