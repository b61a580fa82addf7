"""The writer registry: format name -> ``writer(program) -> {relative path: text}``.

Every writer validates the program before it returns anything; nothing is
written here (the caller hands the texts to :func:`robarch.io.write_tree`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

from robarch.export.jsonfmt import write_json
from robarch.export.krl import write_krl
from robarch.export.model import Program
from robarch.export.rapid import write_rapid
from robarch.export.report import write_report
from robarch.export.urscript import write_urscript

Writer = Callable[[Program], dict[str, str]]

WRITERS: Mapping[str, Writer] = {
    "json": write_json,
    "rapid": write_rapid,
    "urscript": write_urscript,
    "krl": write_krl,
    "report": write_report,
}
