"""A self-contained viewer page of the whole plan (``robarch export PLAN --format html``).

One HTML file that works offline: plotly.js (shipped inside the ``plotly``
Python package, extra ``viewer``) is embedded in the page and draws the 3-D
scene as two mesh traces — the static cell, and everything that moves (robot
links, tools, beams) as one mesh whose vertices robarch's own script
recomputes for the current robot minute. The script holds the robot's
kinematic tree (its forward kinematics in a few lines: the same chain as
:meth:`robarch.geometry.RobotModel.fk`), the program's joint keys on the
:class:`~robarch.export.timeline.Replay` timeline and every object's segments
(hidden, in the world, held at an offset to the tool interface).

Controls: play/pause, speed, a scrub bar over the plan with the steps as
coloured blocks (assemble, gripper, clamp), a step list (action, beam/tool,
minutes, certified clearance) that jumps to the step's focus (the moment its
beam or tool changes hands), camera presets. The current step's beams and
tools are highlighted. The page writes its state (step, minute, highlighted
objects, errors) into ``<pre id="state">`` and the title, and opens at
``#step=K`` (0-based) and with camera ``cam=NAME`` (``#step=4&cam=structure``), ``speed=S`` (robot minutes per second) and ``play`` when the address says so — what the browser test reads.
"""

from __future__ import annotations

import json

import numpy as np

from robarch.errors import InputError, Problem
from robarch.export.timeline import Replay

#: hex colours by kind / state
COLOURS = {
    "env": "#b8b8b4", "rack": "#8c8c94", "pickup": "#9a8066",
    "timber": "#c99e66", "timber_pickup": "#e6c78c", "highlight": "#ffcc0d", "tool_highlight": "#ff33b3",
    "gripper": "#40a659", "clamp": "#8c4d4d", "clamp_on_joint": "#e62626", "screwdriver": "#5973d9",
    "robot": "#f28c1a", "gantry": "#73737f",
}
GROUP_COLOURS = {"assemble": "#4c72b0", "gripper": "#dd8452", "clamp": "#55a868", "other": "#999999"}
MODES = {"hidden": 0, "world": 1, "held": 2}


def _m12(T: np.ndarray) -> list[float]:
    """A pose as 12 numbers (rows of the 3×4 part), metres."""
    return [round(float(T[r, c]) / (1000.0 if c == 3 else 1.0), 6) for r in range(3) for c in range(4)]


def _focus(replay: Replay, step) -> float:
    """The moment a step's beam or tool changes hands (else its middle)."""
    ids = [*step.beams, *step.tools]
    best = None
    for oid in ids:
        tr = replay.tracks.get(oid)
        if tr is None:
            continue
        for s in tr.segments:
            for t in (s.t0, s.t1):
                if step.t0 < t < step.t1 and s.mode == "held" and (best is None or (oid in step.beams and t > best)):
                    best = t
        if oid in step.beams and best is not None:
            break
    return float(best) if best is not None else (step.t0 + step.t1) / 2


def viewer_data(replay: Replay, cell) -> dict:
    """Everything the page's script needs, JSON-ready (metres, minutes)."""
    from robarch.export.gltf import _moved_by_prismatic_only

    model = replay.program.model
    ti = model.link_index(model.tool_interface)
    links = {
        "parent": [int(p) for p in model.link_parent],
        "origin": [_m12(T) for T in model.link_origin],
        "joint": [int(j) for j in model.link_joint],
        "axis": [[round(float(a), 9) for a in ax] for ax in model.link_axis],
        "prismatic": [bool(p) for p in model.link_prismatic],
        "tool_interface": ti,
    }
    robot_boxes = [{"link": int(s.link_index), "local": _m12(s.local), "ext": [round(float(e) / 1000.0, 6) for e in s.extents],
                    "colour": COLOURS["gantry"] if _moved_by_prismatic_only(model, s.link_index) else COLOURS["robot"],
                    "name": f"robot/{s.link}"} for s in model.shapes]
    objects = []
    for oid, tr in replay.tracks.items():
        objects.append({
            "id": oid, "kind": tr.kind, "type": tr.type,
            "boxes": [{"local": _m12(b.pose), "ext": [round(float(e) / 1000.0, 6) for e in b.extents]} for b in tr.boxes],
            "segments": [[round(s.t0, 6), round(s.t1, 6), MODES[s.mode], _m12(s.pose), s.where] for s in tr.segments],
        })
    prism = np.asarray(model.joint_prismatic, dtype=bool)
    q = np.where(prism[None], replay.q / 1000.0, replay.q)
    steps = [{"step": s.index, "action": s.action, "name": s.name, "group": s.group, "t0": round(s.t0, 6), "t1": round(s.t1, 6),
              "minutes": round(s.minutes, 3), "beams": list(s.beams), "tools": list(s.tools), "clearance_mm": s.clearance_mm,
              "focus": round(_focus(replay, s), 6)} for s in replay.steps]
    return {
        "format": "robarch.viewer/1",
        "design": replay.program.design,
        "time_unit": "min",
        "time_source": replay.time_source,
        "plan_minutes": round(replay.plan_minutes, 4),
        "duration": round(replay.duration, 6),
        "links": links,
        "robot_boxes": robot_boxes,
        "objects": objects,
        "times": [round(float(t), 6) for t in replay.times],
        "q": [[round(float(v), 6) for v in row] for row in q],
        "steps": steps,
        "colours": COLOURS,
        "group_colours": GROUP_COLOURS,
    }


_CORNERS = [(-1, -1, -1), (1, -1, -1), (1, 1, -1), (-1, 1, -1), (-1, -1, 1), (1, -1, 1), (1, 1, 1), (-1, 1, 1)]
_TRIS = [(0, 1, 2), (0, 2, 3), (4, 6, 5), (4, 7, 6), (0, 5, 1), (0, 4, 5), (1, 6, 2), (1, 5, 6), (2, 7, 3), (2, 6, 7), (3, 4, 0), (3, 7, 4)]


def _env_mesh(cell) -> dict:
    xs, ys, zs, i, j, k, fc = [], [], [], [], [], [], []
    for o in cell.environment():
        col = COLOURS["rack"] if o.id.startswith("post_") else COLOURS["pickup"] if o.id == "pickup_table" else COLOURS["env"]
        for b in o.boxes:
            T = o.pose @ b.pose
            h = np.asarray(b.extents, dtype=float) / 2
            base = len(xs)
            for c in _CORNERS:
                p = T[:3, :3] @ (h * np.asarray(c)) + T[:3, 3]
                xs.append(round(p[0] / 1000.0, 5))
                ys.append(round(p[1] / 1000.0, 5))
                zs.append(round(p[2] / 1000.0, 5))
            for a, bb, cc in _TRIS:
                i.append(base + a)
                j.append(base + bb)
                k.append(base + cc)
                fc.append(col)
    return {"x": xs, "y": ys, "z": zs, "i": i, "j": j, "k": k, "facecolor": fc}


def _bounds(cell, replay: Replay) -> tuple[np.ndarray, np.ndarray]:
    from robarch.geometry.scene import GROUND_EXTENT

    x0, x1, y0, y1 = GROUND_EXTENT
    model = replay.program.model
    F = model.fk(replay.q[:: max(1, len(replay.q) // 200)])
    top = max(float(F[:, s.link_index, 2, 3].max()) + float(np.linalg.norm(s.extents)) / 2 for s in model.shapes) + 300.0
    return np.array([x0, y0, -200.0]) / 1000.0, np.array([x1, y1, max(top, 3000.0)]) / 1000.0


def _figure_html(replay: Replay, cell) -> str:
    try:
        import plotly.graph_objects as go
    except ImportError:
        raise InputError([Problem("--format html", "expected plotly installed (pip install 'robarch[viewer]'), found none")]) from None
    lo, hi = _bounds(cell, replay)
    env = _env_mesh(cell)
    fig = go.Figure()
    fig.add_trace(go.Mesh3d(name="cell", flatshading=True, hoverinfo="skip", showscale=False,
                            lighting={"ambient": 0.55, "diffuse": 0.8, "specular": 0.05}, **env))
    fig.add_trace(go.Mesh3d(name="moving", x=[0, 0, 0], y=[0, 0, 0], z=[0, 0, 0], i=[0], j=[1], k=[2], facecolor=["#000000"],
                            flatshading=True, hoverinfo="skip", showscale=False,
                            lighting={"ambient": 0.55, "diffuse": 0.8, "specular": 0.05}))
    size = hi - lo
    ratio = size / size.max()
    axis = {"showbackground": False, "showgrid": False, "zeroline": False, "showticklabels": False, "title": {"text": ""}}
    fig.update_layout(
        margin={"l": 0, "r": 0, "t": 0, "b": 0}, showlegend=False, paper_bgcolor="#f7f7f5",
        scene={"xaxis": {**axis, "range": [lo[0], hi[0]], "autorange": False},
               "yaxis": {**axis, "range": [lo[1], hi[1]], "autorange": False},
               "zaxis": {**axis, "range": [lo[2], hi[2]], "autorange": False},
               "aspectmode": "manual", "aspectratio": {"x": ratio[0], "y": ratio[1], "z": ratio[2]},
               "camera": {"eye": {"x": 0.95, "y": -0.95, "z": 0.7}}},
        uirevision="robarch",
    )
    return fig.to_html(include_plotlyjs=True, full_html=False, div_id="scene",
                       config={"displaylogo": False, "responsive": True, "modeBarButtonsToRemove": ["toImage"]})


def html_page(replay: Replay, cell) -> str:
    """The viewer page as text."""
    data = viewer_data(replay, cell)
    lo, hi = _bounds(cell, replay)
    pts = np.array([p for b in cell.design.beams for p in (b.start, b.end)], dtype=float) / 1000.0
    c = (pts.min(axis=0) + pts.max(axis=0)) / 2 if len(pts) else (lo + hi) / 2
    size = hi - lo
    ratio = size / size.max()
    centre = ((c - (lo + hi) / 2) / size * ratio).tolist()  # the structure's centre in plotly's normalised scene units
    data["structure_centre"] = [round(v, 4) for v in centre]
    payload = json.dumps(data, separators=(",", ":"), allow_nan=False).replace("</", "<\\/")
    title = f"robarch · {replay.program.design}"
    return (_TEMPLATE.replace("@TITLE@", title).replace("@FIGURE@", _figure_html(replay, cell))
            .replace("@DATA@", payload).replace("@SCRIPT@", _SCRIPT))


def write_html(replay: Replay, cell) -> dict[str, str]:
    return {f"{replay.program.design}.html": html_page(replay, cell)}


_TEMPLATE = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>@TITLE@</title>
<script>window.robarchErrors = []; window.addEventListener("error", function (e) { window.robarchErrors.push(String(e.message || e)); });</script>
<style>
body { margin: 0; font: 13px/1.35 system-ui, sans-serif; background: #f7f7f5; color: #222; }
#top { display: flex; height: calc(100vh - 118px); }
#view { flex: 1; min-width: 0; height: 100%; position: relative; overflow: hidden; }
#view > div, #scene { height: 100%; }
#side { width: 380px; display: flex; flex-direction: column; border-left: 1px solid #ccc; position: relative; z-index: 2; background: #f7f7f5; }
#info { padding: 6px 10px; border-bottom: 1px solid #ccc; min-height: 70px; background: #fff; }
#info b { font-size: 14px; }
#steps { flex: 1; overflow-y: auto; }
#steps table { border-collapse: collapse; width: 100%; }
#steps td { padding: 2px 4px; border-bottom: 1px solid #eee; white-space: nowrap; cursor: pointer; font-size: 12px; }
#steps td.w { white-space: normal; width: 100%; }
#steps small { color: #555; }
#steps tr:hover { background: #eef; }
#steps tr.current { background: #ffe680; }
#steps td.g { width: 6px; padding: 0; }
#bar { height: 118px; padding: 6px 10px; box-sizing: border-box; border-top: 1px solid #ccc; background: #fff; }
#strip { position: relative; height: 14px; margin: 4px 0; background: #eee; }
#strip div { position: absolute; top: 0; height: 14px; cursor: pointer; }
#cursor { position: absolute; top: -3px; width: 2px; height: 20px; background: #000; pointer-events: none; }
#scrub { width: 100%; }
button, select { font: inherit; margin-right: 4px; }
.legend span { display: inline-block; width: 10px; height: 10px; margin: 0 3px 0 10px; vertical-align: middle; }
#state { display: none; }
</style>
</head>
<body>
<div id="top">
<div id="view">
@FIGURE@
</div>
<div id="side">
<div id="info"></div>
<div id="steps"><table id="steptable"></table></div>
</div>
</div>
<div id="bar">
<div>
<button id="play">&#9654; play</button>
<select id="speed" title="robot minutes per second">
<option value="0.25">0.25 min/s</option><option value="1" selected>1 min/s</option><option value="5">5 min/s</option>
<option value="20">20 min/s</option><option value="60">60 min/s</option>
</select>
<span id="clock"></span>
<span style="float:right">camera:
<button data-cam="iso">iso</button><button data-cam="top">top</button><button data-cam="front">front</button>
<button data-cam="side">side</button><button data-cam="structure">structure</button></span>
</div>
<input id="scrub" type="range" min="0" max="1000" step="any" value="0" aria-label="plan time">
<div id="strip"><span id="cursor"></span></div>
<div class="legend" id="legend"></div>
</div>
<pre id="state">{}</pre>
<script id="robarch-data" type="application/json">@DATA@</script>
<script>
@SCRIPT@
</script>
</body>
</html>
"""

_SCRIPT = r"""
"use strict";
(function () {
  const errors = window.robarchErrors || [];
  const consoleError = console.error;
  console.error = function () { errors.push(Array.from(arguments).join(" ")); consoleError.apply(console, arguments); };
  const D = JSON.parse(document.getElementById("robarch-data").textContent);
  const L = D.links, NL = L.parent.length;
  const gd = document.getElementById("scene");
  // -- geometry: 3x4 poses as 12 numbers (row major)
  function mul(A, B) {
    const C = new Array(12);
    for (let r = 0; r < 3; r++) {
      for (let c = 0; c < 4; c++) {
        let s = A[r * 4] * B[c] + A[r * 4 + 1] * B[4 + c] + A[r * 4 + 2] * B[8 + c];
        if (c === 3) s += A[r * 4 + 3];
        C[r * 4 + c] = s;
      }
    }
    return C;
  }
  function jointMotion(axis, prismatic, v) {
    if (prismatic) return [1, 0, 0, axis[0] * v, 0, 1, 0, axis[1] * v, 0, 0, 1, axis[2] * v];
    const [x, y, z] = axis, c = Math.cos(v), s = Math.sin(v), t = 1 - c;
    return [t * x * x + c, t * x * y - s * z, t * x * z + s * y, 0,
            t * x * y + s * z, t * y * y + c, t * y * z - s * x, 0,
            t * x * z - s * y, t * y * z + s * x, t * z * z + c, 0];
  }
  function fk(q) {
    const T = new Array(NL);
    for (let i = 0; i < NL; i++) {
      const p = L.parent[i];
      let base = p < 0 ? L.origin[i] : mul(T[p], L.origin[i]);
      const j = L.joint[i];
      T[i] = j < 0 ? base : mul(base, jointMotion(L.axis[i], L.prismatic[i], q[j]));
    }
    return T;
  }
  function qAt(t) {
    const ts = D.times, n = ts.length;
    if (t <= ts[0]) return D.q[0];
    if (t >= ts[n - 1]) return D.q[n - 1];
    let lo = 0, hi = n - 1;
    while (hi - lo > 1) { const m = (lo + hi) >> 1; if (ts[m] <= t) lo = m; else hi = m; }
    const f = (t - ts[lo]) / (ts[hi] - ts[lo]), a = D.q[lo], b = D.q[hi];
    return a.map((v, k) => v + f * (b[k] - v));
  }
  function segmentAt(o, t) {
    for (const s of o.segments) if (t <= s[1]) return s;
    return o.segments[o.segments.length - 1];
  }
  // -- the moving mesh: 8 corners and 12 triangles per box
  const CORNERS = [[-1,-1,-1],[1,-1,-1],[1,1,-1],[-1,1,-1],[-1,-1,1],[1,-1,1],[1,1,1],[-1,1,1]];
  const TRIS = [[0,1,2],[0,2,3],[4,6,5],[4,7,6],[0,5,1],[0,4,5],[1,6,2],[1,5,6],[2,7,3],[2,6,7],[3,4,0],[3,7,4]];
  const boxes = [];  // {owner, kind, local, ext, link}
  for (const o of D.objects) for (const b of o.boxes) boxes.push({owner: o, local: b.local, ext: b.ext});
  for (const b of D.robot_boxes) boxes.push({owner: null, local: b.local, ext: b.ext, link: b.link, colour: b.colour});
  const I = [], J = [], K = [];
  boxes.forEach(function (b, n) { for (const t of TRIS) { I.push(8 * n + t[0]); J.push(8 * n + t[1]); K.push(8 * n + t[2]); } });
  const C = D.colours;
  const byStep = D.steps;
  let current = -1, time = 0, playing = false, last = null;
  function stepAt(t) {
    for (let k = 0; k < byStep.length; k++) if (t >= byStep[k].t0 && t <= byStep[k].t1) return k;
    return t > D.duration - 1e-9 ? byStep.length - 1 : -1;
  }
  function objectColour(o, s, hl) {
    if (hl.has(o.id)) return o.kind === "beam" ? C.highlight : C.tool_highlight;
    if (o.kind === "beam") return s[4] === "final" ? C.timber : C.timber_pickup;
    if (o.kind === "clamp") return s[4].startsWith("joint") ? C.clamp_on_joint : C.clamp;
    return C[o.kind] || C.gripper;
  }
  function frame(t) {
    const q = qAt(t), T = fk(q), TI = T[L.tool_interface];
    const k = stepAt(t), hl = new Set(k >= 0 ? byStep[k].beams.concat(byStep[k].tools) : []);
    const x = [], y = [], z = [], fc = [], shown = [];
    const poseOf = new Map();
    for (const o of D.objects) {
      const s = segmentAt(o, t);
      if (s[2] === 0) { poseOf.set(o.id, null); continue; }
      poseOf.set(o.id, {P: s[2] === 2 ? mul(TI, s[3]) : s[3], col: objectColour(o, s, hl)});
      if (hl.has(o.id)) shown.push(o.id);
    }
    for (const b of boxes) {
      let P, col;
      if (b.owner) {
        const st = poseOf.get(b.owner.id);
        if (st === null) {  // hidden: all corners on one point, no area
          for (let c = 0; c < 8; c++) { x.push(0); y.push(0); z.push(-1); }
          for (let f = 0; f < 12; f++) fc.push("#000000");
          continue;
        }
        P = mul(st.P, b.local); col = st.col;
      } else { P = mul(T[b.link], b.local); col = b.colour; }
      for (const c of CORNERS) {
        const u = c[0] * b.ext[0] / 2, v = c[1] * b.ext[1] / 2, w = c[2] * b.ext[2] / 2;
        x.push(P[0] * u + P[1] * v + P[2] * w + P[3]);
        y.push(P[4] * u + P[5] * v + P[6] * w + P[7]);
        z.push(P[8] * u + P[9] * v + P[10] * w + P[11]);
      }
      for (let f = 0; f < 12; f++) fc.push(col);
    }
    return {x: x, y: y, z: z, fc: fc, step: k, shown: shown, hl: Array.from(hl)};
  }
  function fmtStep(s) {
    const what = s.beams.length ? "beam " + s.beams.join("-") : "";
    const tools = s.tools.length ? "tool " + s.tools.join(", ") : "";
    return [what, tools].filter(Boolean).join(" · ");
  }
  function clearance(s) { return s.clearance_mm === null ? "no certified motion" : "certified clearance " + s.clearance_mm.toFixed(1) + " mm"; }
  // -- step list and strip
  const table = document.getElementById("steptable");
  byStep.forEach(function (s, k) {
    const tr = document.createElement("tr");
    tr.id = "step-" + k;
    tr.innerHTML = "<td class='g' style='background:" + (D.group_colours[s.group] || "#999") + "'></td><td>" + (k + 1) + "</td><td class='w'>" +
      s.name.replace(/_/g, " ") + "<br><small>" + fmtStep(s) + "</small></td><td style='text-align:right'>" + s.minutes.toFixed(1) +
      " min</td><td style='text-align:right' title='certified clearance'>" + (s.clearance_mm === null ? "" : s.clearance_mm.toFixed(0) + " mm") + "</td>";
    tr.addEventListener("click", function () { jump(k); });
    table.appendChild(tr);
  });
  const strip = document.getElementById("strip");
  byStep.forEach(function (s, k) {
    const d = document.createElement("div");
    d.style.left = (100 * s.t0 / D.duration) + "%";
    d.style.width = Math.max(0.05, 100 * (s.t1 - s.t0) / D.duration) + "%";
    d.style.background = D.group_colours[s.group] || "#999";
    d.title = (k + 1) + ". " + s.action + " (" + s.minutes.toFixed(1) + " min)";
    d.addEventListener("click", function () { jump(k); });
    strip.appendChild(d);
  });
  document.getElementById("legend").innerHTML = Object.keys(D.group_colours).filter(g => byStep.some(s => s.group === g))
    .map(g => "<span style='background:" + D.group_colours[g] + "'></span>" + g).join("") +
    " &nbsp; timeline: " + D.time_source + ", " + D.plan_minutes.toFixed(1) + " plan minutes";
  const scrub = document.getElementById("scrub"), clock = document.getElementById("clock"), cursor = document.getElementById("cursor");
  const info = document.getElementById("info"), stateEl = document.getElementById("state");
  let drawn = false;
  function show(t) {
    time = Math.max(0, Math.min(D.duration, t));
    const f = frame(time);
    const upd = {x: [f.x], y: [f.y], z: [f.z], facecolor: [f.fc]};
    if (!drawn) { upd.i = [I]; upd.j = [J]; upd.k = [K]; drawn = true; }
    Plotly.restyle(gd, upd, [1]);
    scrub.value = String(1000 * time / D.duration);
    cursor.style.left = (100 * time / D.duration) + "%";
    clock.textContent = time.toFixed(2) + " / " + D.duration.toFixed(1) + " robot min";
    if (f.step !== current) {
      if (current >= 0) document.getElementById("step-" + current).classList.remove("current");
      current = f.step;
      if (current >= 0) {
        const row = document.getElementById("step-" + current);
        row.classList.add("current");
        const box = document.getElementById("steps");
        if (row.offsetTop < box.scrollTop || row.offsetTop > box.scrollTop + box.clientHeight - 20) box.scrollTop = row.offsetTop - 40;
      }
    }
    const s = current >= 0 ? byStep[current] : null;
    info.innerHTML = s ? "<b>step " + (current + 1) + "/" + byStep.length + ": " + s.action + "</b><br>" + fmtStep(s) +
      "<br>" + s.minutes.toFixed(2) + " min (" + s.t0.toFixed(1) + "–" + s.t1.toFixed(1) + ") · " + clearance(s) : "<b>" + D.design + "</b>";
    const state = {step: current, time: Number(time.toFixed(4)), action: s ? s.action : null, highlighted: f.hl,
                   visible_highlighted: f.shown, playing: playing, errors: errors};
    stateEl.textContent = JSON.stringify(state);
    document.title = "robarch · " + D.design + " · step " + (current + 1) + "/" + byStep.length;
  }
  function jump(k) { playing = false; setPlay(); show(byStep[k].focus); }
  function setPlay() { document.getElementById("play").innerHTML = playing ? "&#10074;&#10074; pause" : "&#9654; play"; }
  function tick(now) {
    if (playing) {
      if (last !== null) {
        const rate = Number(document.getElementById("speed").value);
        let t = time + rate * (now - last) / 1000;
        if (t >= D.duration) { t = D.duration; playing = false; setPlay(); }
        show(t);
      }
      last = now;
      requestAnimationFrame(tick);
    } else last = null;
  }
  document.getElementById("play").addEventListener("click", function () {
    playing = !playing; setPlay();
    if (playing) { if (time >= D.duration) time = 0; last = null; requestAnimationFrame(tick); }
  });
  scrub.addEventListener("input", function () { playing = false; setPlay(); show(D.duration * Number(scrub.value) / 1000); });
  const c0 = D.structure_centre;
  const CAMS = {
    iso: {eye: {x: 0.95, y: -0.95, z: 0.7}, center: {x: 0, y: 0, z: 0}},
    top: {eye: {x: 0, y: -0.01, z: 2.2}, center: {x: 0, y: 0, z: 0}},
    front: {eye: {x: 0, y: -2.2, z: 0.25}, center: {x: 0, y: 0, z: 0}},
    side: {eye: {x: 2.2, y: 0, z: 0.25}, center: {x: 0, y: 0, z: 0}},
    structure: {eye: {x: c0[0] + 0.55, y: c0[1] - 0.55, z: c0[2] + 0.4}, center: {x: c0[0], y: c0[1], z: c0[2]}},
  };
  document.querySelectorAll("button[data-cam]").forEach(function (b) {
    b.addEventListener("click", function () { Plotly.relayout(gd, {"scene.camera": CAMS[b.dataset.cam]}); });
  });
  const cam = /cam=(\w+)/.exec(location.hash);
  if (cam && CAMS[cam[1]]) Plotly.relayout(gd, {"scene.camera": CAMS[cam[1]]});
  const m = /step=(\d+)/.exec(location.hash);
  if (m && Number(m[1]) < byStep.length) jump(Number(m[1])); else show(0);
  const sp = /speed=([\d.]+)/.exec(location.hash);
  if (sp) { const o = document.createElement("option"); o.value = sp[1]; o.textContent = sp[1] + " min/s"; const sel = document.getElementById("speed"); sel.appendChild(o); sel.value = sp[1]; }
  if (/\bplay\b/.test(location.hash)) document.getElementById("play").click();
})();
"""
