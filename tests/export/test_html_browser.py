"""The viewer page in a real browser: headless Chromium loads it offline, no errors, the 3-D view is
drawn, and jumping to a step highlights that step's beam (read back from the page's state and seen in
the screenshot). Needs the Debian package ``chromium`` (``.ci/run`` installs it); skipped without."""

from __future__ import annotations

import json
import re
import shutil
import subprocess

import pytest

from tests.export.viz_support import export, mini_replay

pytest.importorskip("plotly", reason="plotly (extra 'viewer') is not installed")
BROWSER = next((shutil.which(b) for b in ("chromium", "chromium-browser", "google-chrome") if shutil.which(b)), None)
pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(BROWSER is None, reason="headless Chromium not installed (apt-get install chromium)")]

FLAGS = ["--headless", "--no-sandbox", "--disable-dev-shm-usage", "--enable-unsafe-swiftshader", "--use-angle=swiftshader",
         "--hide-scrollbars", "--window-size=1200,760", "--virtual-time-budget=10000", "--enable-logging=stderr", "--v=0"]


def chromium(url: str, *extra: str, timeout: float = 120.0) -> subprocess.CompletedProcess:
    return subprocess.run([BROWSER, *FLAGS, *extra, url], capture_output=True, text=True, timeout=timeout)


def page_state(url: str) -> tuple[dict, str]:
    r = chromium(url, "--dump-dom")
    m = re.search(r'<pre id="state">(.*?)</pre>', r.stdout, re.S)
    assert m, r.stderr[-2000:]
    return json.loads(m.group(1)), r.stderr


def console_errors(stderr: str) -> list[str]:
    return [ln for ln in stderr.splitlines() if "CONSOLE" in ln and ("Uncaught" in ln or ":ERROR:" in ln)]


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    return export("html", tmp_path_factory.mktemp("browser") / "out") / "Mini.html"


def test_jumping_to_a_step_highlights_its_beam(page):
    replay, *_ = mini_replay()
    assemble = [s for s in replay.steps if s.group == "assemble"]
    for s in (assemble[0], assemble[-1]):
        state, stderr = page_state(f"{page.as_uri()}#step={s.index}")
        assert state["errors"] == [] and console_errors(stderr) == []
        assert state["step"] == s.index and state["action"] == s.action
        assert s.beam in state["highlighted"] and s.beam in state["visible_highlighted"]


def test_the_canvas_is_drawn(page, tmp_path):
    from matplotlib.image import imread

    replay, *_ = mini_replay()
    last = [s for s in replay.steps if s.group == "assemble"][-1]
    shot = tmp_path / "viewer.png"
    r = chromium(f"{page.as_uri()}#step={last.index}&cam=structure", f"--screenshot={shot}")
    assert shot.is_file(), r.stderr[-2000:]
    assert console_errors(r.stderr) == []
    img = imread(str(shot))[:, :, :3].astype(float) * 255
    view = img[:600, :800]  # the 3-D view (left of the step list, above the controls)
    assert view.std() > 10, "the 3-D view is blank"
    r, g, b = view[..., 0], view[..., 1], view[..., 2] + 1e-9
    lit = r > 120
    orange = lit & (g / r > 0.4) & (g / r < 0.65) & (b / r < 0.25)  # the robot, shaded
    yellow = lit & (g / r > 0.7) & (b / r < 0.25)  # the highlighted beam, shaded
    assert int(orange.sum()) > 50, "no robot drawn"
    assert int(yellow.sum()) > 50, "no highlighted beam drawn"


def test_playing_advances_the_plan(page):
    replay, *_ = mini_replay()
    start = replay.steps[1]
    state, stderr = page_state(f"{page.as_uri()}#step={start.index}&speed=0.5&play")
    assert state["errors"] == [] and console_errors(stderr) == []
    assert state["time"] > start.t1 and state["step"] > start.index
