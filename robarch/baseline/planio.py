"""Plan files for pricing: the plan (a :class:`~robarch.plans.Plan`) of any file robarch reads.

The reader is :mod:`robarch.plans` (:func:`~robarch.plans.read_plan`, the one
reader of plan files, for compare, export and batch runs alike); this module
only takes the plan out of the document and refuses a document that has none.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from robarch.errors import InputError, located
from robarch.plans import Plan, PlanDocument


def _plan_of(doc: PlanDocument, source: str) -> Plan:
    plan = doc.plan
    if plan is None:
        raise InputError([located(f"{source}: actions", "a plan", f"none (status {doc.status})")], source)
    return plan


def parse_plan_json(data: Any, source: str = "<plan>") -> Plan:
    """The plan of parsed JSON: a ``robarch.plan/1`` document (also robarch 0.1.0's
    ``{"plan": [...]}``) or a bare list of actions (``{"name": ..., "args": [...]}``
    or ``"(name arg ...)"``); names and arguments lower-cased like sas_plan text."""
    return _plan_of(PlanDocument.from_json({"actions": data} if isinstance(data, list) else data, source), source)


def read_plan_text(text: str, source: str = "<plan>") -> Plan:
    """sas_plan text, or JSON when the text starts with ``{`` or ``[``."""
    from robarch.plans import read_plan_text as read_document

    return _plan_of(read_document(text, source), source)


def read_plan_file(path: str | Path) -> Plan:
    """The plan of a plan file (:func:`robarch.plans.read_plan`)."""
    from robarch.plans import read_plan

    return _plan_of(read_plan(path), str(path))
