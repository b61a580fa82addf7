"""Layer 5: task and motion planning — streams, the incremental loop with lazy
collision tests, certification, diagnosis and the plan document.

``plan_tamp(design, "E04" | "E06", rng=...)`` (a thin wrapper of
:class:`TampLoop`) returns a :class:`TampResult` whose plan (if any) is
validated and certified; see docs/tamp.md.
"""

from robarch.tamp.certify import Certificate, CheckedPair, Collision, certify, densify
from robarch.tamp.diagnose import Blocked, Diagnosis, MissingMotion
from robarch.tamp.document import PLAN_FORMAT, plan_document
from robarch.tamp.loop import MotionMemo, Progress, TampError, TampLoop, TampOptions, TampResult, TampStatistics, TampStatus, plan_tamp
from robarch.tamp.proofs import Proof
from robarch.tamp.streams import STREAM_METHODS, Binding, GeometryStreams, Motion, build_registry, instances

__all__ = [
    "Binding", "Blocked", "Certificate", "CheckedPair", "Collision", "Diagnosis", "GeometryStreams", "MissingMotion",
    "Motion", "MotionMemo", "PLAN_FORMAT", "Progress", "Proof", "TampLoop", "TampOptions", "STREAM_METHODS", "TampError", "TampResult", "TampStatistics", "TampStatus",
    "build_registry", "certify", "densify", "instances", "plan_document", "plan_tamp",
]
