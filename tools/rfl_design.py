"""Write a CantiBox design moved into compas_fab's RFL cell, planned with one of its arms (issue 17).

    .venv/bin/python tools/rfl_design.py OUT.json [--box CantiBoxLeft] [--arm robot11] [--dx 2000 --dy 3200]

The RFL's URDF is read from the installed compas_fab package (a test extra); nothing of it is copied:
the design names the URDF by its absolute path. The case study's tool rack lies at y = -1500, outside
the RFL's Y travel (0 .. 9.65 m), so beams, rack and pickup station are moved by (dx, dy) mm.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

DESIGNS = Path(__file__).resolve().parents[1] / "fixtures" / "designs"


def rfl_urdf() -> Path:
    """compas_fab's RFL URDF (robot_library/rfl), from the installed package."""
    import compas_fab

    return Path(compas_fab.__file__).parent / "data" / "robot_library" / "rfl" / "urdf" / "robot_description.urdf"


def moved_design(doc: dict, urdf: str | Path, *, arm: str = "robot11", dx: float = 2000.0, dy: float = 3200.0) -> dict:
    """``doc`` (a robarch.design/1 document) moved by (dx, dy) mm, its robot one arm of the URDF's cell."""
    out = json.loads(json.dumps(doc))

    def move(p: list) -> list:
        return [p[0] + dx, p[1] + dy, *p[2:]]

    for b in out["beams"]:
        b["start"], b["end"] = move(b["start"]), move(b["end"])
    for t in out.get("tools", []):
        t["storage"]["origin"] = move(t["storage"]["origin"])
    if "pickup_station" in out:
        out["pickup_station"]["origin"] = move(out["pickup_station"]["origin"])
    out["robot"] = {"urdf": str(urdf), "arm": arm}
    out["name"] = f"{doc['name']}_rfl"
    return out


def _offset(text: str) -> float:
    """A finite offset in mm within the design format's coordinate range (argparse reports the rest)."""
    v = float(text)
    if not math.isfinite(v) or abs(v) > 1e6:
        raise argparse.ArgumentTypeError(f"expected a finite offset within ±1e6 mm, found {text!r}")
    return v


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=Path)
    ap.add_argument("--box", default="CantiBoxLeft", choices=sorted(p.stem for p in DESIGNS.glob("CantiBox*.json")))
    ap.add_argument("--arm", default="robot11")
    ap.add_argument("--dx", type=_offset, default=2000.0)
    ap.add_argument("--dy", type=_offset, default=3200.0)
    a = ap.parse_args()
    doc = json.loads((DESIGNS / f"{a.box}.json").read_text())
    text = json.dumps(moved_design(doc, rfl_urdf(), arm=a.arm, dx=a.dx, dy=a.dy), indent=1, allow_nan=False)
    a.out.write_text(text + "\n")


if __name__ == "__main__":
    main()
