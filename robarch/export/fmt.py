"""Invariant number formatting and identifier rules shared by the writers."""

from __future__ import annotations

import hashlib
import math
import re
from dataclasses import dataclass

import numpy as np


def num(x: float, digits: int) -> str:
    """Fixed-point text with ``.`` as decimal mark; never ``-0.000``."""
    s = f"{float(x):.{digits}f}"
    if s.lstrip("-").strip("0.") == "":
        s = s.lstrip("-")
    return s


def rounded(x: float, digits: int) -> float:
    """A float rounded for JSON; -0.0 becomes 0.0."""
    v = round(float(x), digits)
    return 0.0 if v == 0 else v


def deg(rad: float) -> float:
    return math.degrees(float(rad))


@dataclass(frozen=True, slots=True)
class IdentifierRule:
    """A controller language's identifier rule: first a letter, then letters, digits or '_'."""

    language: str
    max_length: int
    pattern: str = r"[A-Za-z][A-Za-z0-9_]*"

    def problem(self, name: str) -> str | None:
        if len(name) > self.max_length:
            return f"identifier '{name}' has {len(name)} characters, {self.language} allows {self.max_length}"
        if not re.fullmatch(self.pattern, name):
            return f"identifier '{name}' is not a valid {self.language} name (a letter, then letters, digits or '_')"
        return None

    def fit(self, name: str) -> str:
        """``name`` if it is short enough, else its first characters, '_' and 6 hex digits of its SHA-1: a
        deterministic identifier within the language's length that stays distinct for distinct long names
        (design names and beam ids have no length limit; controller identifiers do)."""
        if len(name) <= self.max_length:
            return name
        digest = hashlib.sha1(name.encode("utf-8")).hexdigest()[:6]
        return f"{name[: self.max_length - 7]}_{digest}"


def code_name(name: str) -> str:
    """A design name as the stem of controller identifiers: every character other than a letter, digit or '_'
    becomes '_' (design names may hold '-'; RAPID, KRL and URScript names may not)."""
    return re.sub(r"[^A-Za-z0-9_]", "_", name)


RAPID_IDS = IdentifierRule("RAPID", 32)
KRL_IDS = IdentifierRule("KRL", 24)
URSCRIPT_IDS = IdentifierRule("URScript", 63)


def euler_zyx_deg(R: np.ndarray) -> tuple[float, float, float]:
    """KUKA A, B, C (deg): R = Rz(A) Ry(B) Rx(C)."""
    b = math.asin(max(-1.0, min(1.0, -float(R[2, 0]))))
    if abs(math.cos(b)) > 1e-9:
        a = math.atan2(float(R[1, 0]), float(R[0, 0]))
        c = math.atan2(float(R[2, 1]), float(R[2, 2]))
    else:
        a = math.atan2(-float(R[0, 1]), float(R[1, 1]))
        c = 0.0
    return tuple(_canonical(math.degrees(v)) for v in (a, b, c))


def _canonical(d: float) -> float:
    """-180 and 180 are the same angle: write 180 (stable text across platforms)."""
    return 180.0 if abs(abs(d) - 180.0) < 5e-5 else d


def quaternion(R: np.ndarray) -> tuple[float, float, float, float]:
    """Unit quaternion (w, x, y, z) of a rotation matrix, w >= 0."""
    m = np.asarray(R, dtype=float)
    t = m[0, 0] + m[1, 1] + m[2, 2]
    if t > 0:
        s = math.sqrt(t + 1.0) * 2
        q = (0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s)
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2]) * 2
        q = ((m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s)
    elif m[1, 1] > m[2, 2]:
        s = math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2]) * 2
        q = ((m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s)
    else:
        s = math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1]) * 2
        q = ((m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s)
    n = math.sqrt(sum(v * v for v in q))
    q = tuple(v / n for v in q)
    return q if q[0] >= 0 else tuple(-v for v in q)
