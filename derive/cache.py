"""A content-addressed store of displayed differences, so that regenerating redoes only what changed.

Shortening a difference for display (:func:`derive.errata.shown`, ``simplify`` within a budget) is
most of what ``python -m derive`` costs. Its result depends only on the expression, on the code of
the shortening and on sympy, so it is stored under the SHA-256 of those three
(:meth:`ShownStore.key`, with the constants it reads): an expression that changed, a changed
``shown`` or another sympy version misses and is computed afresh, and a stored entry can never
stand for another expression. The store (``derive/shown.json``, committed so that a fresh clone and
CI start warm) keeps only the entries of the last full regeneration, sorted by key, so that it too
regenerates to identical bytes. ``python -m derive --no-cache`` ignores it (the byte-identical
regeneration test does).
"""

from __future__ import annotations

import hashlib
import inspect
import json
from pathlib import Path
from typing import Callable

import sympy as sp

#: where the store lives
PATH = Path(__file__).with_name("shown.json")


class ShownStore:
    """Display forms by content key; ``path=None`` is an empty store that is never written.

    Parameters
    ----------
    path : Path or None
        The JSON file read at construction and written by :meth:`save`.
    """

    def __init__(self, path: Path | None = PATH):
        self.path = path
        self.stored: dict[str, str] = json.loads(path.read_text()) if path is not None and path.exists() else {}
        self.used: dict[str, str] = {}
        self.hits: set[str] = set()

    @staticmethod
    def key(expr: sp.Expr, compute: Callable, salt: str = "") -> str:
        """SHA-256 of sympy's version, ``compute``'s source, ``salt`` (the constants ``compute``
        reads) and ``srepr(expr)``."""
        text = "\n".join((sp.__version__, inspect.getsource(compute), salt, sp.srepr(expr)))
        return hashlib.sha256(text.encode()).hexdigest()

    def text(self, expr: sp.Expr, compute: Callable[[sp.Expr], sp.Expr], salt: str = "") -> str:
        """``str(compute(expr))``, from the store when its key is there."""
        key = self.key(expr, compute, salt)
        if key in self.stored:
            self.hits.add(key)
            self.used[key] = self.stored[key]
        elif key not in self.used:
            self.used[key] = str(compute(expr))
        return self.used[key]

    def save(self) -> None:
        """Write the entries used since construction (only those, sorted) to :attr:`path`."""
        if self.path is not None:
            self.path.write_text(json.dumps(dict(sorted(self.used.items())), indent=0) + "\n")
