"""Designs built in code for the hardening tests: a large valid design and a small seed document."""

from __future__ import annotations

import copy
import json
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
FRAME3 = ROOT / "fixtures" / "designs" / "frame3.json"


def frame3() -> dict:
    return json.loads(FRAME3.read_text(encoding="utf-8"))


def big_design(n_pairs: int = 1000, *, order: bool = True) -> dict:
    """``2 * n_pairs`` beams: frame3's ground beam and the clamped beam across it at 60 deg, repeated
    on a 3 m grid (no two pairs touch), with every joint and, if ``order``, the fixed order."""
    base = frame3()
    b0, b1 = base["beams"][0], base["beams"][1]
    cols = max(1, int(n_pairs ** 0.5))
    beams, joints, order_ids = [], [], []
    for k in range(n_pairs):
        dx, dy = 3000.0 * (k % cols), 3000.0 * (k // cols)
        for src, tag in ((b0, "bg"), (b1, "bc")):
            b = copy.deepcopy(src)
            b["id"] = f"{tag}{k}"
            b["start"] = [b["start"][0] + dx, b["start"][1] + dy, b["start"][2]]
            b["end"] = [b["end"][0] + dx, b["end"][1] + dy, b["end"][2]]
            beams.append(b)
            order_ids.append(b["id"])
        joints.append({"earlier": f"bg{k}", "later": f"bc{k}"})
    doc = {k: v for k, v in base.items() if k not in ("beams", "joints", "assembly_order")}
    doc.update(name=f"grid{2 * n_pairs}", description=f"{n_pairs} copies of frame3's first joint on a 3 m grid",
               beams=beams, joints=joints)
    if order:
        doc["assembly_order"] = order_ids
    return doc
