"""Action costs from a JSON file: a flat ``{"action": seconds}`` mapping or a
document with a top-level ``"durations_s"`` mapping (robarch's duration
fixtures)."""

from __future__ import annotations

import json
import math
from pathlib import Path

from robarch.errors import InputError, Problem


def parse_costs(text: str, source: str = "costs.json") -> dict[str, float]:
    from robarch.io import parse_json

    data = parse_json(text, source)
    path = ""
    if isinstance(data, dict) and "durations_s" in data:
        data, path = data["durations_s"], "durations_s"
    if not isinstance(data, dict):
        raise InputError([Problem(f"{source}: {path or '$'}", f"expected an object mapping action names to costs, found {type(data).__name__}")], source)
    out: dict[str, float] = {}
    problems = []
    for name, value in data.items():
        where = f"{source}: {path + '.' if path else ''}{name}"
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value < 0:
            problems.append(Problem(where, f"expected a finite non-negative number, found {json.dumps(value)}"))
            continue
        out[name.lower()] = float(value)
    if problems:
        raise InputError(problems, source)
    return out


def load_costs(path) -> dict[str, float]:
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError([Problem(str(path), f"expected a readable costs file, found {exc.strerror or exc}")], str(path)) from None
    except UnicodeDecodeError as exc:
        raise InputError([Problem(str(path), f"expected a UTF-8 costs file, found byte {exc.object[exc.start]:#04x} "
                                             f"at offset {exc.start}")], str(path)) from None
    return parse_costs(text, str(path))
