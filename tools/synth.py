#!/usr/bin/env python3
"""Write generated designs (robarch.design.synth) to a folder.

    .venv/bin/python tools/synth.py OUT_DIR [--kinds wall,portal,tower,cell,frame] [--sizes 5,20,60] [--seeds 0,1]

One ``<name>.json`` per (kind, size, seed), plus ``<name>.urdf`` where the
cell is larger than the built-in gantry; prints one line per design.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from robarch.design.synth import KINDS, synthesize  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=Path)
    ap.add_argument("--kinds", default=",".join(KINDS))
    ap.add_argument("--sizes", default="5,20,60")
    ap.add_argument("--seeds", default="0")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    for kind in args.kinds.split(","):
        for size in (int(s) for s in args.sizes.split(",")):
            for seed in (int(s) for s in args.seeds.split(",")):
                d = synthesize(kind, size, seed)
                for name, text in d.files().items():
                    (args.out / name).write_text(text)
                print(f"{d.name}: {d.beam_count} beams{' (own URDF)' if d.urdf else ''}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
