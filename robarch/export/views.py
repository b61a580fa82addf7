"""What a person looks at before the robot runs: the animated glTF, the viewer page and the pictures.

``robarch export PLAN --format gltf|html`` and ``--render DIR`` go through here:
:func:`replay_for` times the exported program (:mod:`robarch.export.timeline`),
:func:`view_files` writes the chosen view.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from robarch.export.model import Program
from robarch.export.timeline import Replay, build_replay

VIEW_FORMATS = ("gltf", "html")


def default_durations_path(design_source: str | Path | None, name: str) -> Path | None:
    """``<design folder>/../durations/<name>.json`` where that file exists (``compare``'s default)."""
    if not design_source:
        return None
    p = Path(design_source).parent.parent / "durations" / f"{name}.json"
    return p if p.is_file() else None


def replay_for(program: Program, cell, *, plan=None, durations=None, certificate: Mapping | None = None) -> Replay:
    return build_replay(program, cell, plan=plan, durations=durations, certificate=certificate)


def view_files(fmt: str, replay: Replay, cell) -> dict[str, bytes | str]:
    """The files of one view format (``gltf``: ``<design>.glb``; ``html``: ``<design>.html``)."""
    from robarch.export.validate import validate

    validate(replay.program)
    if fmt == "gltf":
        from robarch.export.gltf import write_gltf

        return dict(write_gltf(replay, cell))
    if fmt == "html":
        from robarch.export.html import write_html

        return dict(write_html(replay, cell))
    raise ValueError(f"unknown view format {fmt!r}")
