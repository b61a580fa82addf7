"""Pictures that say what they show (``export --render``): the robot at the beam's placement pose (the
regression of issue 16: it hung far above the structure), the new beam highlighted, clamps on their
joints, a caption naming step, action, beam and tools, a storyboard, a .glb with named nodes."""

from __future__ import annotations

import io

import numpy as np
import pytest

from tests.export.viz_support import export, mini_replay

pytest.importorskip("matplotlib")


def test_robot_at_the_placement_pose():
    from robarch.export.pictures import beam_moments
    from robarch.geometry.scene import beam_pose

    replay, cell, pi, _ = mini_replay()
    model = cell.model
    ti = model.link_index(model.tool_interface)
    moments = beam_moments(replay)
    assert [b for b, _, _ in moments] == ["a", "b", "c"]
    for b, t, step in moments:
        assert step.group == "assemble" and step.beams == (b,)
        q = replay.q_at(t)
        # the certified assembly trajectory ends at the placement: the picture's configuration is that end
        traj = pi.trajectories[step.index]
        assert traj is not None
        np.testing.assert_allclose(q, np.asarray(traj["q"][-1]), atol=1e-6)
        # the beam in the gripper is at its final pose, the flange right at it (not metres above)
        F = model.fk(q)[ti]
        held = next(s for s in replay.tracks[b].segments if s.mode == "held")
        np.testing.assert_allclose(F @ held.pose, beam_pose(cell.design.beam(b)), atol=1e-6)
        assert np.linalg.norm(F[:3, 3] - beam_pose(cell.design.beam(b))[:3, 3]) < 600.0


def test_clamps_on_their_joints_and_the_caption():
    from robarch.export.pictures import beam_moments, caption, frame_boxes, on_joints

    replay, cell, _, _ = mini_replay()
    b, t, step = next(m for m in beam_moments(replay) if m[0] == "c")
    joints = on_joints(replay, t)
    assert joints == {"c1": "a-c", "c2": "b-c"}
    text = caption(replay, b, t, step)
    assert text.startswith(f"step {step.index + 1}/{len(replay.steps)}: (assemble_beam_by_clamping_method c")
    assert "beam c" in text and "tool g3" in text and "clamps c1 on a-c, c2 on b-c" in text and "min" in text
    boxes = frame_boxes(replay, cell, t, highlight=("c", "c1", "c2"))
    owners = {o for *_, o in boxes}
    assert {"a", "b", "c", "c1", "c2", "g3", "platform", "robot/link_3"} <= owners
    # a clamp's boxes sit where the cell puts a clamp on that joint
    pl = next(p for p in cell.clamp_placements(("a", "c")))
    placements = [p.jaw @ cell.tool_model("c1").attach_in_jaw for p in cell.clamp_placements(("a", "c"))]
    c1 = replay.tracks["c1"].segment_at(t).pose
    assert min(np.abs(c1 - P).max() for P in placements) < 1e-3, pl


def test_render_writes_captioned_pictures_a_storyboard_and_named_scene(tmp_path):
    import trimesh
    from matplotlib.image import imread

    render = tmp_path / "pics"
    export("report", tmp_path / "r", "--render", render)
    names = sorted(p.name for p in render.iterdir())
    assert names == ["Mini.glb", "Mini_a.png", "Mini_b.png", "Mini_c.png", "Mini_storyboard.png"]
    img = imread(str(render / "Mini_c.png"))[:, :, :3] * 255
    r, g, b = img[..., 0] + 1e-9, img[..., 1], img[..., 2]
    yellow = (r > 150) & (g / r > 0.7) & (b / r < 0.25)
    assert yellow.sum() > 20, "the new beam is not highlighted"
    glb = trimesh.load(io.BytesIO((render / "Mini.glb").read_bytes()), file_type="glb")
    assert {"a", "b", "c", "g3", "c1", "robot/link_3"} <= set(glb.geometry)
