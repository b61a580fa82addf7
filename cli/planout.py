"""Never lose a plan: each better plan goes to ``--out`` as it is found.

:class:`PlanWriter` is handed every new best plan document during a run; it
replaces ``--out`` atomically (temporary file in the same folder, then
``os.replace``, :func:`robarch.io.write_file`) with signals deferred while it
writes, so the file on disk is always a whole plan. Documents written during
the run say ``"status": "stopped_early"`` with ``"stopped": null`` (a run in
progress, or one killed without warning); the final write gives the run's own
status, or ``stopped_early`` with ``"stopped": "SIGINT"|"SIGTERM"|"timeout"``;
a run that ends without a plan removes what it wrote.

With ``keep=True`` (``plan --keep-plans``) each better plan is also written to a
numbered copy, ``OUT.1``, ``OUT.2``, … in the order found, like Fast Downward's
``sas_plan.N`` (same text as ``--out`` had then: a document says
``stopped_early`` with ``"stopped": null``); costs never increase along the
numbers, and the last copy is the plan ``--out`` holds at the end. Copies an
earlier run left (``OUT.1`` upwards while they exist) are removed at this run's
first plan, so the numbers never mix two runs.
"""

from __future__ import annotations

import glob

from pathlib import Path

from robarch_cli.interrupt import STOP
from robarch.plans import PlanDocument, write_sas_plan


def numbered(out: str, n: int) -> str:
    """The ``n``-th numbered copy of ``out`` (``plan.json`` -> ``plan.json.3``)."""
    return f"{out}.{n}"


class PlanWriter:
    def __init__(self, out: str | None, *, keep: bool = False) -> None:
        self.out = out
        self.keep = keep and out is not None
        self.best: PlanDocument | None = None
        self.writes = 0
        #: numbered copies written by this run, in order (``keep``)
        self.copies: list[str] = []

    @property
    def as_document(self) -> bool:
        return self.out is not None and Path(self.out).suffix.lower() == ".json"

    def text(self, doc: PlanDocument) -> str:
        return doc.dumps() if self.as_document else write_sas_plan(doc.plan)

    def _write(self, doc: PlanDocument, *, copy: bool = False) -> None:
        from robarch.io import write_file

        assert self.out is not None
        with STOP.deferred():
            text = self.text(doc)
            # --out first: a copy that cannot be written never costs the plan itself
            write_file(self.out, text)
            self.writes += 1
            if copy:
                if not self.copies:
                    self._remove_stale_copies()
                name = numbered(self.out, len(self.copies) + 1)
                write_file(name, text)
                self.copies.append(name)

    def _remove_stale_copies(self) -> None:
        """Every ``OUT.<n>`` file an earlier run left (numbers with gaps too), so the copies on disk are
        this run's alone."""
        assert self.out is not None
        out = Path(self.out)
        prefix = out.name + "."
        for p in out.parent.glob(glob.escape(prefix) + "*"):
            if p.name[len(prefix):].isdigit() and p.is_file():
                p.unlink()

    @staticmethod
    def _same_plan(a: PlanDocument | None, b: PlanDocument) -> bool:
        return a is not None and a.actions is not None and b.actions is not None and a.cost == b.cost \
            and [x.action for x in a.actions] == [x.action for x in b.actions]

    def offer(self, doc: PlanDocument) -> None:
        """A new best plan: keep it and replace ``--out`` with it."""
        self.best = doc
        if self.out:
            self._write(doc, copy=self.keep)
        STOP.check()

    def final(self, doc: PlanDocument) -> None:
        """The run's last document; after it, signals no longer change the outcome.

        A run that ends without a plan although it wrote one on the way (the TAMP
        loop's final certification rejected it) removes that file: its exit code
        says no plan, and no file may say otherwise (its numbered copies neither)."""
        new_plan = doc.actions is not None and not self._same_plan(self.best, doc)
        if doc.actions is not None:
            self.best = doc
        if self.out and doc.actions is not None:
            self._write(doc, copy=self.keep and new_plan)
        elif self.out and self.writes:
            with STOP.deferred():
                Path(self.out).unlink(missing_ok=True)
                for name in self.copies:
                    Path(name).unlink(missing_ok=True)
                self.copies = []
        STOP.commit()
