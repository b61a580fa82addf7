"""Hypothesis strategies that turn a valid document into a hostile one."""

from __future__ import annotations

import copy
import json
from typing import Any

from hypothesis import strategies as st

#: values a hostile document puts where a valid one had something else
HOSTILE = [
    float("nan"), float("inf"), float("-inf"), 1e308, -1e308, 1e-320, -0.0, 0, -1, 2**63, 10**40, 1e6 + 1,
    "", " ", "b1\n", "B1", "x" * 5000, "\u0000", "é", "(", ")", "; comment", None, True, False, [], {},
    [1, 2], [0, 0, 0], [1e308, 1e308, 1e308], {"a": 1}, [[[[[[[[]]]]]]]],
]


def paths(doc: Any, *, max_depth: int = 80) -> list[tuple]:
    """Every path into a JSON value (the root excluded), down to ``max_depth``; iterative, since
    mutated values may be nested a thousand deep."""
    out: list[tuple] = []
    stack: list[tuple[Any, tuple]] = [(doc, ())]
    while stack:
        node, prefix = stack.pop()
        if len(prefix) >= max_depth:
            continue
        items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else ()
        for k, v in items:
            out.append((*prefix, k))
            stack.append((v, (*prefix, k)))
    out.sort(key=lambda p: (len(p), [str(x) for x in p]))  # the same order for the same document
    return out


def _parent(doc: Any, path: tuple) -> tuple[Any, Any]:
    node = doc
    for k in path[:-1]:
        node = node[k]
    return node, path[-1]


@st.composite
def mutated(draw, doc: Any, *, max_mutations: int = 3, max_depth: int = 80) -> Any:
    """``doc`` with 1..max_mutations edits: replace a value by a hostile one, delete a key or item,
    duplicate an item, swap two values, or nest a value deeply; at paths at most ``max_depth`` long."""
    doc = _copy(doc)
    for _ in range(draw(st.integers(1, max_mutations))):
        ps = paths(doc, max_depth=max_depth)
        if not ps:
            break
        path = draw(st.sampled_from(ps))
        parent, key = _parent(doc, path)
        op = draw(st.sampled_from(["replace", "replace", "replace", "delete", "duplicate", "swap", "nest", "number"]))
        if op == "replace":
            parent[key] = copy.deepcopy(draw(st.sampled_from(HOSTILE)))
        elif op == "number":
            parent[key] = draw(st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-2**70, 2**70)))
        elif op == "delete":
            del parent[key]
        elif op == "duplicate" and isinstance(parent, list):
            parent.insert(key, _copy(parent[key]))
        elif op == "swap":
            other = draw(st.sampled_from(ps))
            if other[:len(path)] == path or path[:len(other)] == other:
                continue  # an ancestor swapped with its descendant would make a cycle
            try:
                p2, k2 = _parent(doc, other)
                parent[key], p2[k2] = p2[k2], parent[key]
            except (KeyError, IndexError, TypeError):
                pass
        elif op == "nest":
            v = parent[key]
            for _ in range(draw(st.sampled_from([2, 70, 1200]))):
                v = [v]
            parent[key] = v
    return doc


def _copy(doc: Any) -> Any:
    """A deep copy without recursion (values may be nested a thousand deep)."""
    root: list[Any] = [None]
    stack: list[tuple[Any, Any, Any]] = [(doc, root, 0)]
    while stack:
        node, parent, key = stack.pop()
        if isinstance(node, dict):
            new: Any = dict.fromkeys(node)
            stack.extend((v, new, k) for k, v in node.items())
        elif isinstance(node, list):
            new = [None] * len(node)
            stack.extend((v, new, i) for i, v in enumerate(node))
        else:
            new = node
        parent[key] = new
    return root[0]


def dumps(doc: Any) -> str:
    """JSON text the way Python writes it: NaN/Infinity as bare words (as the fuzz run outside found);
    very deep values through a flat writer (json.dumps recurses)."""
    try:
        return json.dumps(doc, allow_nan=True)
    except (RecursionError, ValueError):
        return _flat(doc)


def _flat(doc: Any) -> str:
    out: list[str] = []
    stack: list[Any] = [doc]
    while stack:
        v = stack.pop()
        if isinstance(v, _Lit):
            out.append(v.text)
        elif isinstance(v, list):
            stack.append(_Lit("]"))
            for i, x in enumerate(reversed(v)):
                stack.append(x)
                if i < len(v) - 1:
                    stack.append(_Lit(","))
            stack.append(_Lit("["))
        elif isinstance(v, dict):
            stack.append(_Lit("}"))
            items = list(v.items())
            for i, (k, x) in enumerate(reversed(items)):
                stack.append(x)
                stack.append(_Lit(json.dumps(str(k)) + ":"))
                if i < len(items) - 1:
                    stack.append(_Lit(","))
            stack.append(_Lit("{"))
        elif isinstance(v, int) and not isinstance(v, bool):
            out.append(str(v))  # json.dumps refuses ints over 4,300 digits
        else:
            out.append(json.dumps(v, allow_nan=True))
    return "".join(out)


class _Lit:
    __slots__ = ("text",)

    def __init__(self, text: str) -> None:
        self.text = text


@st.composite
def text_mutated(draw, text: str, *, max_edits: int = 3) -> str:
    """``text`` with a few byte-level edits: truncation, deletion, insertion of hostile snippets."""
    snippets = ["(", ")", "((((", "))))", "[", "]", "{", "}", '"', ",", ":", "NaN", "-Infinity", "1e400", "9" * 5000,
                "\\ud800", "\n", "\x00", ";", "-", "?x", " either ", "(and ", "(not ", "(= ?a ?b)", "(:requirements :adl)"]
    for _ in range(draw(st.integers(1, max_edits))):
        if not text:
            break
        i = draw(st.integers(0, len(text)))
        op = draw(st.sampled_from(["truncate", "delete", "insert", "insert", "repeat"]))
        if op == "truncate":
            text = text[:i]
        elif op == "delete":
            j = draw(st.integers(i, min(len(text), i + 40)))
            text = text[:i] + text[j:]
        elif op == "insert":
            text = text[:i] + draw(st.sampled_from(snippets)) + text[i:]
        else:
            text = text[:i] + draw(st.sampled_from(snippets)) * draw(st.sampled_from([2, 120, 800])) + text[i:]
    return text
