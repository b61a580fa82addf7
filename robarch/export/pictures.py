"""Pictures that say what they show: a captioned PNG per beam, a storyboard per plan, the finished scene.

Every picture is the :class:`~robarch.export.timeline.Replay` at one robot
minute: the robot at its configuration then, each tool and beam where the
timeline has it (clamps on their joints, held objects in the gripper), the
beam of the picture highlighted. A beam's picture is the moment it is let go
at its final pose — the robot at the placement pose, the beam still in the
gripper, the clamps that hold it on their joints. The caption names the plan
step, its action, the beam, the tools and the minute.

Drawing: pybullet's TinyRenderer (headless) for the 3-D view, matplotlib
(extra ``chart``) for captions and the storyboard grid.
"""

from __future__ import annotations

import io

import numpy as np

from robarch.export.timeline import Replay

#: RGBA by what an object is doing
COLOURS = {
    "timber": (0.80, 0.62, 0.40, 1.0),
    "pickup": (0.90, 0.78, 0.55, 1.0),
    "new": (1.00, 0.80, 0.05, 1.0),
    "gripper": (0.25, 0.65, 0.35, 1.0),
    "clamp": (0.55, 0.30, 0.30, 1.0),
    "clamp_on_joint": (0.90, 0.15, 0.15, 1.0),
    "clamp_active": (1.00, 0.20, 0.70, 1.0),
    "screwdriver": (0.35, 0.45, 0.85, 1.0),
    "robot": (0.95, 0.55, 0.10, 1.0),
    "gantry": (0.45, 0.45, 0.50, 1.0),
    "env": (0.72, 0.72, 0.72, 1.0),
}


def frame_boxes(replay: Replay, cell, t: float, *, highlight: tuple[str, ...] = (), robot: bool = True):
    """(extents mm, pose mm, rgba, owner) of everything at minute ``t``; ``highlight``: ids drawn bright."""
    model = replay.program.model
    out = []
    for o in cell.environment():
        for b in o.boxes:
            out.append((b.extents, o.pose @ b.pose, COLOURS["env"], o.id))
    q = replay.q_at(t)
    F = model.fk(q)
    ti = model.link_index(model.tool_interface)
    for oid, tr in replay.tracks.items():
        s = tr.segment_at(t)
        if s.mode == "hidden":
            continue
        P = F[ti] @ s.pose if s.mode == "held" else s.pose
        if oid in highlight:
            col = COLOURS["new"] if tr.kind == "beam" else COLOURS["clamp_active"]
        elif tr.kind == "beam":
            col = COLOURS["timber"] if s.where == "final" else COLOURS["pickup"]
        elif tr.kind == "clamp":
            col = COLOURS["clamp_on_joint"] if s.where.startswith("joint") else COLOURS["clamp"]
        else:
            col = COLOURS.get(tr.kind, COLOURS["gripper"])
        for b in tr.boxes:
            out.append((b.extents, P @ b.pose, col, oid))
    if robot:
        from robarch.export.gltf import _moved_by_prismatic_only

        for s in model.shapes:
            col = COLOURS["gantry"] if _moved_by_prismatic_only(model, s.link_index) else COLOURS["robot"]
            out.append((s.extents, F[s.link_index] @ s.local, col, f"robot/{s.link}"))
    return out


def camera_for(cell) -> dict:
    """A view of the whole structure and the robot above it (mm, degrees)."""
    pts = np.array([p for b in cell.design.beams for p in (b.start, b.end)], dtype=float)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    c = (lo + hi) / 2
    size = float(np.linalg.norm(hi - lo))
    return {"target": (float(c[0]), float(c[1]), float(hi[2] * 0.5 + 400.0)), "distance": max(5000.0, 1.5 * size + 2500.0),
            "yaw": 35.0, "pitch": -25.0}


def on_joints(replay: Replay, t: float) -> dict[str, str]:
    """Clamps and screwdrivers on a joint at minute ``t``: tool id → joint ``b1-b3``."""
    out = {}
    for oid, tr in replay.tracks.items():
        s = tr.segment_at(t)
        if s.mode == "world" and s.where.startswith("joint "):
            out[oid] = s.where[6:]
    return out


def beam_moments(replay: Replay) -> list[tuple[str, float, object]]:
    """(beam, minute it is let go at its final pose, its plan step) in assembly order."""
    out = []
    for b in replay.program.beams:
        try:
            t = replay.placement_time(b)
        except KeyError:
            continue
        step = next((s for s in replay.steps if b in s.beams and s.group == "assemble"), None) or replay.step_at(t)
        out.append((b, t, step))
    return out


def caption(replay: Replay, beam: str, t: float, step) -> str:
    n = len(replay.steps)
    held = [oid for oid, tr in replay.tracks.items() if tr.kind != "beam" and tr.segment_at(t).mode == "held"]
    joints = on_joints(replay, t)
    here = {c: j for c, j in joints.items() if beam in j.split("-")}
    parts = [f"step {step.index + 1}/{n}: {step.action}" if step is not None else "", f"beam {beam}"]
    if held:
        parts.append("tool " + ", ".join(held))
    clamps = [c for c in here if replay.tracks[c].kind == "clamp"]
    drivers = [c for c in here if replay.tracks[c].kind == "screwdriver"]
    if clamps:
        parts.append("clamps " + ", ".join(f"{c} on {here[c]}" for c in clamps))
    if drivers:
        parts.append("screwdrivers " + ", ".join(f"{c} on {here[c]}" for c in drivers))
    parts.append(f"{t:.1f} min")
    return " · ".join(p for p in parts if p)


def _figure_png(images: list[np.ndarray], captions: list[str], *, cols: int, title: str = "", scale: float = 1.0) -> bytes:
    try:
        import matplotlib

        matplotlib.use("Agg", force=True)
        from matplotlib.figure import Figure
    except ImportError:  # pragma: no cover - the chart extra is part of `make setup`
        from robarch.geometry.render import encode_png

        return encode_png(images[0])
    rows = (len(images) + cols - 1) // cols
    h, w = images[0].shape[:2]
    fw = cols * w / 100.0 * scale
    fh = rows * (h / 100.0 + 0.45) * scale + (0.4 if title else 0.0)
    fig = Figure(figsize=(fw, fh), dpi=100)
    if title:
        fig.suptitle(title, fontsize=11)
    for k, (img, cap) in enumerate(zip(images, captions)):
        ax = fig.add_subplot(rows, cols, k + 1)
        ax.imshow(img)
        ax.set_axis_off()
        ax.set_title(cap, fontsize=7 if cols > 1 else 9, wrap=True)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None})
    return buf.getvalue()


def beam_picture(replay: Replay, cell, beam: str, *, width: int = 800, height: int = 600) -> tuple[bytes, float]:
    """(captioned PNG, minute) of a beam at its placement."""
    from robarch.geometry.render import render_boxes

    t = replay.placement_time(beam)
    step = next((s for b, tt, s in beam_moments(replay) if b == beam), None)
    hl = (beam,) + tuple(c for c, j in on_joints(replay, t).items() if beam in j.split("-"))
    boxes = [(e, T, c) for e, T, c, _ in frame_boxes(replay, cell, t, highlight=hl)]
    img = render_boxes(boxes, width=width, height=height, **camera_for(cell))
    return _figure_png([img], [caption(replay, beam, t, step)], cols=1), t


def storyboard(replay: Replay, cell, *, frames: int = 12, width: int = 400, height: int = 300, cols: int = 4) -> bytes:
    """A grid of key frames: beam placements spread over the plan (at most ``frames``), captioned."""
    from robarch.geometry.render import render_boxes

    moments = beam_moments(replay)
    if len(moments) > frames:
        pick = np.unique(np.round(np.linspace(0, len(moments) - 1, frames)).astype(int))
        moments = [moments[i] for i in pick]
    cam = camera_for(cell)
    images, caps = [], []
    for b, t, step in moments:
        hl = (b,) + tuple(c for c, j in on_joints(replay, t).items() if b in j.split("-"))
        boxes = [(e, T, c) for e, T, c, _ in frame_boxes(replay, cell, t, highlight=hl)]
        images.append(render_boxes(boxes, width=width, height=height, **cam))
        what = step.action.strip("()").split()[0].replace("assemble_beam_by_", "").replace("_", " ") if step is not None else ""
        caps.append(f"{(step.index + 1) if step is not None else '?'}. {b} ({what}) · {t:.0f} min")
    if not images:
        return b""
    cols = min(cols, len(images))
    title = f"{replay.program.design}: {len(replay.program.beams)} beams, {len(replay.steps)} steps, {replay.duration:.1f} robot min"
    return _figure_png(images, caps, cols=cols, title=title)


def render_pictures(replay: Replay, cell, *, progress=None) -> dict[str, bytes]:
    """``<design>_<beam>.png`` per beam, ``<design>_storyboard.png`` and ``<design>.glb`` (the finished
    structure, the robot at home, a node per object). ``progress(done, total, name)`` after each picture."""
    from robarch.geometry.collision import CollisionChecker
    from robarch.geometry.render import scene_glb

    d = replay.program.design
    out: dict[str, bytes] = {}
    beams = [b for b, _, _ in beam_moments(replay)]
    total = len(beams) + 2
    for k, b in enumerate(beams):
        out[f"{d}_{b}.png"], _ = beam_picture(replay, cell, b)
        if progress is not None:
            progress(k + 1, total, f"{d}_{b}.png")
    sb = storyboard(replay, cell)
    if sb:
        out[f"{d}_storyboard.png"] = sb
    if progress is not None:
        progress(len(beams) + 1, total, f"{d}_storyboard.png")
    scene = cell.scene(assembled=list(replay.program.beams))
    out[f"{d}.glb"] = scene_glb(scene, checker=CollisionChecker(cell.model, scene), q=replay.program.home)
    if progress is not None:
        progress(total, total, f"{d}.glb")
    return out
