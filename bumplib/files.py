"""Atomic file writes: every file bumplib writes appears complete or not at all.

A reader (a notebook, ``make reproduce``'s report, a test, another process) that opens a
file while bumplib rewrites it sees either the old content or the new, never a truncated
file or one mixing two writers: the new content goes to a temporary file in the same
folder, is flushed to disk, and then replaces the target in one ``os.replace`` (atomic on
POSIX and Windows when both paths are on one file system, which the same folder
guarantees).  Two writers racing on one path both succeed; the last ``os.replace`` wins.

Used for the claims CSVs and ``REPRODUCTION.md`` (:mod:`bumplib.ledger`), figures
(:func:`bumplib.plotting.savefig`) and the synthetic recordings (:mod:`bumplib.synthetic`).
"""
from __future__ import annotations

import contextlib
import os
import secrets
import time
from pathlib import Path

__all__ = ["replacing", "write_bytes", "write_text"]


@contextlib.contextmanager
def replacing(path, mode: str = "w", encoding: str | None = "utf-8", newline: str | None = ""):
    """``with replacing(path) as fh: fh.write(...)``: write ``path`` atomically.

    ``mode`` "w" (text; ``encoding``, ``newline`` as for :func:`open`; the default
    ``newline=""`` writes line ends exactly as given) or "wb".  The folder must exist.  If
    the block raises, ``path`` is left as it was and the temporary file is removed.  A new
    file gets the permissions of a plain ``open(path, "w")`` (0o666 less the umask); an
    existing one keeps its own.
    """
    if mode not in ("w", "wb"):
        raise ValueError(f"mode must be 'w' or 'wb', got {mode!r}")
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.{secrets.token_hex(4)}.tmp")
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0),
                 0o666)
    try:
        if path.exists():
            os.chmod(tmp, path.stat().st_mode & 0o7777)
        kw = {} if mode == "wb" else {"encoding": encoding, "newline": newline}
        with open(fd, mode, closefd=True, **kw) as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        _replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def _replace(src, dst, attempts: int = 20):
    """``os.replace``; on Windows a reader holding ``dst`` open makes it fail for a moment,
    so retry briefly (POSIX never fails that way)."""
    for i in range(attempts):
        try:
            os.replace(src, dst)
            return
        except PermissionError:
            if os.name != "nt" or i == attempts - 1:
                raise
            time.sleep(0.01 * (i + 1))


def write_text(path, text: str, encoding: str = "utf-8") -> Path:
    """Write ``text`` to ``path`` atomically (line ends as given); returns the path."""
    with replacing(path, "w", encoding=encoding) as fh:
        fh.write(text)
    return Path(path)


def write_bytes(path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically; returns the path."""
    with replacing(path, "wb") as fh:
        fh.write(data)
    return Path(path)
