"""A user's URDF is an input too: hostile numbers in it are located input errors, never an
internal error or a crash in the kinematics, FCL or pybullet (found in this session: a NaN,
Infinity or 1e308 joint origin was an OverflowError, exit 1)."""

from __future__ import annotations

import json
import re

import pytest
from hypothesis import given
from hypothesis import strategies as st

from robarch.errors import InputError
from tests.fuzz.harness import ROOT, budget, run_cli

URDF = (ROOT / "robarch" / "data" / "robots" / "gantry_irb4600.urdf").read_text(encoding="utf-8")
NUMBER_ATTRS = [m for m in re.finditer(r'(xyz|rpy|size|radius|length|lower|upper|axis xyz)="([^"]*)"', URDF)]
HOSTILE = ["nan", "inf", "-inf", "1e308", "-1e308", "1e400", "NaN NaN NaN", "", "x", "1 2", "0 0 0", "-1", "1e30 0 0"]


@st.composite
def hostile_urdf(draw):
    text = URDF
    for m in sorted(draw(st.lists(st.sampled_from(NUMBER_ATTRS), min_size=1, max_size=3, unique_by=lambda m: m.start())),
                    key=lambda m: -m.start()):
        value = draw(st.sampled_from(HOSTILE))
        if m.group(1) in ("xyz", "rpy", "axis xyz", "size") and " " not in value and value:
            value = f"{value} 0 0"
        text = text[: m.start(2)] + value + text[m.end(2):]
    return text


@budget(40)
@given(text=hostile_urdf())
def test_load_robot_raises_only_input_errors(tmp_path_factory, text):
    from robarch.geometry.robot import load_robot

    f = tmp_path_factory.mktemp("urdf") / "robot.urdf"
    f.write_text(text)
    try:
        model = load_robot(f)
    except InputError as exc:
        assert exc.problems
        return
    import numpy as np

    assert np.all(np.isfinite(model.link_origin))


@pytest.mark.parametrize("bad", ["nan", "inf", "1e308"])
def test_a_hostile_urdf_origin_is_a_located_input_error(tmp_path, bad):
    (tmp_path / "robot.urdf").write_text(re.sub(r'<origin xyz="[^ "]+', f'<origin xyz="{bad}', URDF, count=3))
    doc = json.loads((ROOT / "fixtures" / "designs" / "frame3.json").read_text())
    doc["robot"] = {"urdf": "robot.urdf"}
    (tmp_path / "d.json").write_text(json.dumps(doc))
    out = tmp_path / "p.json"
    r = run_cli(["plan", tmp_path / "d.json", "-e", "E04", "--timeout", "30", "--out", out], outputs=(out,))
    assert r.code == 2
    assert "robot.urdf: link gantry_x_link: expected a finite joint origin within ±1e+06 mm" in r.output


@pytest.mark.parametrize("axis", ["", "0 0 0", "nan 0 0", "1 0", "1 0 0 0"])
def test_a_bad_joint_axis_is_a_located_input_error(tmp_path, axis):
    """Found by make fuzz: <axis xyz=""/> was a ValueError (numpy broadcast), exit 1."""
    from robarch.geometry.robot import load_robot

    f = tmp_path / "robot.urdf"
    f.write_text(URDF.replace('<axis xyz="1 0 0"/>', f'<axis xyz="{axis}"/>', 1))
    with pytest.raises(InputError) as info:
        load_robot(f)
    assert any(p.where.startswith("robot.urdf: joint ") for p in info.value.problems), info.value


@pytest.mark.slow
def test_a_hostile_urdf_gives_the_message_alone(tmp_path):
    """1e308 in a joint origin overflows when scaled to mm: the exit-2 message, no numpy RuntimeWarning before it
    (the console script in its own process, where Python prints warnings)."""
    from tests.fuzz.harness import run_subprocess

    (tmp_path / "robot.urdf").write_text(re.sub(r'<origin xyz="[^ "]+', '<origin xyz="1e308', URDF, count=3))
    doc = json.loads((ROOT / "fixtures" / "designs" / "frame3.json").read_text())
    doc["robot"] = {"urdf": "robot.urdf"}
    (tmp_path / "d.json").write_text(json.dumps(doc))
    r = run_subprocess(["plan", tmp_path / "d.json", "-e", "E04", "--timeout", "30", "--out", tmp_path / "p.json"])
    assert r.returncode == 2
    assert "expected a finite joint origin" in r.stderr
    assert "Warning" not in r.stderr and "overflow" not in r.stderr, r.stderr


@pytest.mark.parametrize("bad", ["inf", "1e308", "-1e7"])
def test_a_prismatic_limit_out_of_range_is_a_located_input_error(tmp_path, bad):
    """An infinite or huge gantry travel was accepted and planned with; a revolute joint may still be
    unbounded (continuous)."""
    from robarch.geometry.robot import load_robot

    text = (ROOT / "robarch" / "data" / "robots" / "gantry_irb4600.urdf").read_text()
    f = tmp_path / "robot.urdf"
    f.write_text(text.replace('<limit lower="-1.0" upper="10.0"', f'<limit lower="-1.0" upper="{bad}"', 1)
                 if not bad.startswith("-") else text.replace('<limit lower="-1.0" upper="10.0"', f'<limit lower="{bad}" upper="10.0"', 1))
    with pytest.raises(InputError) as info:
        load_robot(f)
    assert any(p.where == "robot.urdf: joint gantry_x" and "prismatic joint's limits finite" in p.message
               for p in info.value.problems), info.value
