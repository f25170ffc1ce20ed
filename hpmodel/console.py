"""What reaches the terminal: solver text captured, progress shown only where a person watches.

CasADi and SUNDIALS write their warnings (``CV_TOO_MUCH_WORK`` ...) both through Python's
``sys.stdout``/``sys.stderr`` (CasADi's message callback) and from C straight to the process's file
descriptors 1 and 2. :func:`captured` redirects both, the Python streams and the descriptors, into
one temporary file while a solver runs and hands the text back, so that what matters of it (the flag,
the time, the design) can be folded into a result's message; with :func:`set_verbose`
(``--verbose``) it is passed through to stderr as well.

:func:`progress` is a `tqdm <https://tqdm.github.io>`_ bar on stderr, shown only when stderr is a
terminal and not switched off (:func:`set_quiet`, ``--quiet``); it never touches stdout, so
``--json`` output stays clean.
"""

from __future__ import annotations

import contextlib
import io
import os
import sys
import tempfile
import threading
from collections.abc import Callable, Iterable, Iterator

from tqdm import tqdm

__all__ = ["Captured", "captured", "progress", "set_quiet", "set_verbose", "solve", "verbose"]

_STATE = {"verbose": False, "quiet": False}


def set_verbose(flag: bool) -> None:
    """Pass captured solver text through to stderr (``--verbose``)."""
    _STATE["verbose"] = bool(flag)


def verbose() -> bool:
    """Whether solver text is to be shown (:func:`set_verbose`)."""
    return _STATE["verbose"]


def set_quiet(flag: bool) -> None:
    """Switch progress displays off (``--quiet``)."""
    _STATE["quiet"] = bool(flag)


#: one capture at a time: file descriptors 1 and 2 and ``sys.stdout`` are the process', so two threads
#: capturing at once would restore each other's sinks (and lose the terminal); their blocks take turns
_CAPTURE = threading.RLock()


class Captured:
    """Text the solvers wrote while :func:`captured` was active (``text`` after the block)."""

    text = ""


@contextlib.contextmanager
def captured() -> Iterator[Captured]:
    """Capture what C/C++ code writes to file descriptors 1 and 2 inside the block.

    Yields a :class:`Captured` whose ``text`` holds it afterwards (also when the block raises).
    Python's own streams are flushed first so that nothing printed before is swallowed. Blocks in
    different threads take turns (:data:`_CAPTURE`).
    """
    out = Captured()
    with _CAPTURE:
        sys.stdout.flush()
        sys.stderr.flush()
        try:
            fds = [(fd, os.dup(fd)) for fd in (1, 2)]
        except OSError:  # no such descriptors (embedded interpreters): nothing to capture
            yield out
            return
        with tempfile.TemporaryFile(mode="w+b") as sink, io.StringIO() as python:
            for fd, _ in fds:
                os.dup2(sink.fileno(), fd)
            try:
                with contextlib.redirect_stdout(python), contextlib.redirect_stderr(python):
                    yield out
            finally:
                sys.stdout.flush()
                sys.stderr.flush()
                for fd, saved in fds:
                    os.dup2(saved, fd)
                    os.close(saved)
                sink.seek(0)
                out.text = python.getvalue() + sink.read().decode(errors="replace")
                if _STATE["verbose"] and out.text:
                    sys.stderr.write(out.text)
                    sys.stderr.flush()


def solve(function: Callable[..., object], *args: object) -> object:
    """Call a CasADi solver (rootfinder, integrator) with its own text captured (:func:`captured`)."""
    with captured():
        return function(*args)


def progress(iterable: Iterable | None = None, total: int | None = None, description: str = "") -> tqdm:
    """A progress bar over ``iterable`` on stderr, shown only on a terminal and unless quiet."""
    disable = _STATE["quiet"] or not sys.stderr.isatty()
    return tqdm(
        iterable, total=total, desc=description, disable=disable, leave=False, file=sys.stderr, dynamic_ncols=True
    )
