"""Outputs appear complete or not at all.

Every file the sandbox writes goes to a temporary name beside its final name and is
moved into place (an atomic rename on one filesystem) only once it is complete. An
error or Ctrl-C on the way removes the temporary file and leaves any earlier file
under the final name untouched.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path


def _read_umask() -> int:
    # The only portable way to read the umask is to set it and put it back; do it once at
    # import, before any writer thread exists, so no other thread sees the zero umask.
    mask = os.umask(0)
    os.umask(mask)
    return mask


_UMASK = _read_umask()


@contextlib.contextmanager
def atomic_path(final: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path to write; on success rename it to `final`.

    The temporary name keeps `final`'s suffix, so tools that pick a format from the
    extension (ffmpeg, OpenCV) still do the right thing.

    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> with atomic_path(d / "a.txt") as tmp:
    ...     _ = tmp.write_text("hello")
    >>> (d / "a.txt").read_text(), sorted(p.name for p in d.iterdir())
    ('hello', ['a.txt'])
    >>> oct((d / "a.txt").stat().st_mode & 0o777) == oct(0o666 & ~_umask())
    True
    >>> with atomic_path(d / "a.txt" / "b.txt") as tmp:   # a file cannot hold a file
    ...     pass
    Traceback (most recent call last):
    ...
    FileExistsError: [Errno 17] File exists: '.../a.txt/b.txt'
    """
    final = Path(final)
    try:
        final.parent.mkdir(parents=True, exist_ok=True)
        fd, name = tempfile.mkstemp(prefix=f".{final.stem}.", suffix=f".partial{final.suffix}", dir=final.parent)
    except OSError as err:
        raise _about(err, final) from None
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        # mkstemp makes the file private (0600); outputs are ordinary files for a person
        # or a web server to read, so give them the mode open() would have.
        if tmp.exists():
            os.chmod(tmp, 0o666 & ~_umask())
        try:
            os.replace(tmp, final)
        except OSError as err:
            raise _about(err, final) from None
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()
        raise


def _umask() -> int:
    return _UMASK


def _about(err: OSError, final: Path) -> OSError:
    """The same error, naming the output the caller asked for (not a folder on its way, nor
    the temporary file) as its filename."""
    return type(err)(err.errno, err.strerror, str(final))


def write_text_atomic(final: str | os.PathLike[str], text: str) -> Path:
    """Write `text` to `final` through a temporary file; return the final path."""
    with atomic_path(final) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(final)
