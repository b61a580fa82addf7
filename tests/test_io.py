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


def test_nonfinite_problems_one_walker_for_built_values():
    """robarch.io.nonfinite_problems: the one walker (designs built in code, plans' trajectories)."""
    from robarch.io import nonfinite_problems

    data = {"q": [[0.0, float("nan")], (1.0, float("-inf"))], "ok": 1e300, "n": {"x": float("inf")}}
    got = [str(p) for p in nonfinite_problems(data, prefix="p.json: ", root=("actions", 2, "trajectory"))]
    assert got == ["p.json: actions[2].trajectory.n.x: expected a finite number, found Infinity",
                   "p.json: actions[2].trajectory.q[0][1]: expected a finite number, found NaN",
                   "p.json: actions[2].trajectory.q[1][1]: expected a finite number, found -Infinity"]
    assert nonfinite_problems([[[[1.0]]]], max_depth=2) == nonfinite_problems([[[[float("nan")]]]], max_depth=2)
    assert [p.message for p in nonfinite_problems([[[[1.0]]]], max_depth=2)] == [
        "expected nesting at most 2 deep, found deeper"]
    assert nonfinite_problems({"a": [1, 2.5, "nan"]}) == []


def test_write_trees_all_or_none(tmp_path):
    """export --out and --render: a folder that cannot be written leaves the other unwritten too."""
    from robarch.io import write_trees

    (tmp_path / "afile").write_text("x")
    with pytest.raises(InputError, match="expected an output folder, found a file"):
        write_trees({tmp_path / "out": {"a.txt": "A"}, tmp_path / "afile": {"p.png": b"P"}})
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile"]  # no out/, no stage folder
    written = write_trees({tmp_path / "out": {"a.txt": "A"}, tmp_path / "pics": {"p.png": b"P"}})
    assert written == [tmp_path / "out" / "a.txt", tmp_path / "pics" / "p.png"]
    assert (tmp_path / "pics" / "p.png").read_bytes() == b"P"


def test_write_trees_nested_and_same_folder(tmp_path):
    from robarch.io import write_trees

    write_trees({tmp_path / "out": {"a.txt": "A"}, tmp_path / "out" / "pics": {"p.png": b"P"}})
    assert (tmp_path / "out" / "a.txt").read_text() == "A" and (tmp_path / "out" / "pics" / "p.png").read_bytes() == b"P"
    write_trees({tmp_path / "same": {"a.txt": "A"}, str(tmp_path / "same"): {"b.txt": "B"}})
    assert sorted(p.name for p in (tmp_path / "same").iterdir()) == ["a.txt", "b.txt"]
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]
