"""Never lose a plan: each better plan goes to ``--out`` as it is found.

:class:`PlanWriter` is handed every new best plan document during a run; it
replaces ``--out`` atomically (temporary file in the same folder, then
``os.replace``, :func:`robarch.io.write_file`) with signals deferred while it
writes, so the file on disk is always a whole plan. Documents written during
the run say ``"status": "stopped_early"`` with ``"stopped": null`` (a run in
progress, or one killed without warning); the final write gives the run's own
status, or ``stopped_early`` with ``"stopped": "SIGINT"|"SIGTERM"|"timeout"``;
a run that ends without a plan removes what it wrote.
"""

from __future__ import annotations

from pathlib import Path

from robarch_cli.interrupt import STOP
from robarch.plans import PlanDocument, write_sas_plan


class PlanWriter:
    def __init__(self, out: str | None) -> None:
        self.out = out
        self.best: PlanDocument | None = None
        self.writes = 0

    @property
    def as_document(self) -> bool:
        return self.out is not None and Path(self.out).suffix.lower() == ".json"

    def text(self, doc: PlanDocument) -> str:
        return doc.dumps() if self.as_document else write_sas_plan(doc.plan)

    def _write(self, doc: PlanDocument) -> None:
        from robarch.io import write_file

        with STOP.deferred():
            write_file(self.out, self.text(doc))
            self.writes += 1

    def offer(self, doc: PlanDocument) -> None:
        """A new best plan: keep it and replace ``--out`` with it."""
        self.best = doc
        if self.out:
            self._write(doc)
        STOP.check()

    def final(self, doc: PlanDocument) -> None:
        """The run's last document; after it, signals no longer change the outcome.

        A run that ends without a plan although it wrote one on the way (the TAMP
        loop's final certification rejected it) removes that file: its exit code
        says no plan, and no file may say otherwise."""
        if doc.actions is not None:
            self.best = doc
        if self.out and doc.actions is not None:
            self._write(doc)
        elif self.out and self.writes:
            with STOP.deferred():
                Path(self.out).unlink(missing_ok=True)
        STOP.commit()
