"""S-expressions with locations: the lowest layer of the PDDL reader.

Text is split into symbols and parenthesised lists; every node remembers the
line and column it starts at so later layers can say *where* a problem is.
Names are folded to lower case (PDDL is case-insensitive); ``;`` starts a
comment that runs to the end of the line.
"""

from __future__ import annotations

import bisect
import re

from robarch.errors import InputError, Problem

_TOKEN = re.compile(r";[^\n]*|\(|\)|[^\s();]+")

#: deepest nesting of lists read; every later stage (normalisation, grounding) recurses once per
#: level, so deeper input is refused here, located, instead of a RecursionError later.
#: Real domains nest under 20.
MAX_DEPTH = 100


class Node:
    """A symbol (``text`` set, ``items`` None) or a list (``items`` set)."""

    __slots__ = ("text", "items", "line", "col", "source", "end_line", "end_col")

    def __init__(self, text, items, line, col, source):
        self.text = text
        self.items = items
        self.line = line
        self.col = col
        self.source = source
        self.end_line = line
        self.end_col = col

    @property
    def where(self) -> str:
        return f"{self.source}:{self.line}:{self.col}"

    @property
    def is_list(self) -> bool:
        return self.items is not None

    def describe(self) -> str:
        """How the node reads in an 'expected X, found Y' message."""
        if self.items is None:
            return f"'{self.text}'"
        if not self.items:
            return "'()'"
        head = self.items[0]
        if head.items is None:
            return f"'({head.text} ...)'"
        return "a nested list"

    def __repr__(self) -> str:  # pragma: no cover - debugging aid
        if self.items is None:
            return self.text
        return "(" + " ".join(repr(i) for i in self.items) + ")"


def parse_sexprs(text: str, source: str, *, max_depth: int = MAX_DEPTH) -> list[Node]:
    """All top-level S-expressions of ``text``; raises InputError on unbalanced parentheses
    and on lists nested deeper than ``max_depth``."""
    line_starts = [0]
    for m in re.finditer("\n", text):
        line_starts.append(m.end())

    def loc(offset: int) -> tuple[int, int]:
        i = bisect.bisect_right(line_starts, offset) - 1
        return i + 1, offset - line_starts[i] + 1

    stack: list[Node] = []
    top: list[Node] = []
    for m in _TOKEN.finditer(text):
        tok = m.group()
        if tok[0] == ";":
            continue
        line, col = loc(m.start())
        if tok == "(":
            if len(stack) >= max_depth:
                raise InputError([Problem(f"{source}:{line}:{col}",
                                          f"expected lists nested at most {max_depth} deep, found deeper nesting")], source)
            stack.append(Node(None, [], line, col, source))
        elif tok == ")":
            if not stack:
                raise InputError([Problem(f"{source}:{line}:{col}", "expected an expression, found an unmatched ')'")], source)
            node = stack.pop()
            node.end_line, node.end_col = line, col
            (stack[-1].items if stack else top).append(node)
        else:
            node = Node(tok.lower(), None, line, col, source)
            (stack[-1].items if stack else top).append(node)
    if stack:
        node = stack[-1]
        line, col = loc(len(text))
        raise InputError(
            [Problem(node.where, f"expected ')' to close the list opened here, found the end of the file at {line}:{col}")],
            source,
        )
    return top
