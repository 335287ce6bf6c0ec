"""Atomic file writes: a file is either the old one or the whole new one.

The one helper every writer of railcorr uses (caches, figures, settings,
profile and mobility CSVs); it depends on the standard library only, so
any module can import it.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

__all__ = ["atomic_output", "atomic_write"]


@contextlib.contextmanager
def atomic_output(path):
    """A temporary path that replaces ``path`` when the block succeeds.

    For writers that want a file name (``fig.savefig(tmp)``): the
    temporary file sits in the same folder, keeps ``path``'s suffix (so a
    writer can infer the format from it) and is moved into place with
    :func:`os.replace` -- a reader sees the old file or the whole new one,
    never half a file; on an error the temporary file is removed and
    ``path`` is left as it was.

    Examples
    --------
    >>> with atomic_output("fig.png") as tmp:        # doctest: +SKIP
    ...     fig.savefig(tmp)
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.",
                               suffix=f".tmp{path.suffix}")
    os.close(fd)
    try:
        yield Path(tmp)
        os.chmod(tmp, new_file_mode())        # mkstemp makes it 0600
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def atomic_write(path, data: str | bytes) -> Path:
    """Write a file so that it is either whole or absent.

    ``str`` is written as UTF-8, ``bytes`` as they are (through
    :func:`atomic_output`); returns the path.
    """
    path = Path(path)
    raw = data.encode("utf-8") if isinstance(data, str) else bytes(data)
    with atomic_output(path) as tmp:
        tmp.write_bytes(raw)
    return path


def new_file_mode() -> int:
    """Permissions ``open()`` would give a new file (0666 less the umask)."""
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask
