"""Writing output files atomically: each file the study and the command line write goes through here.

A file is written to a temporary file in the target's own folder and renamed
over the target only when it is complete, so a reader never sees half a
file.  On any failure, Ctrl-C included, the temporary file is removed and the
target is left as it was.  A new file gets the permissions ``open()`` would
give it (0666 less the umask, where ``tempfile.mkstemp`` alone gives 0600), a
replaced file keeps its own; a target that is a symbolic link is written
through (the file the link points to is replaced, the link stays), and a
loop of links is refused.
"""
from __future__ import annotations

import contextlib
import errno
import json
import os
import shutil
import stat
import tempfile
import threading
from pathlib import Path

__all__ = ["publish_tree", "replacing", "write_text", "write_bytes", "write_json", "check_writable", "make_folder", "make_folders", "all_or_nothing", "INTERRUPTED",
           "raise_if_interrupted"]

#: Set by the command line's SIGINT handler: an interrupt that Python had to
#: drop (one that arrives inside a garbage-collection callback is printed and
#: ignored) is still seen by :func:`raise_if_interrupted` before publishing.
INTERRUPTED = threading.Event()


def raise_if_interrupted():
    """Raise KeyboardInterrupt when an interrupt was requested."""
    if INTERRUPTED.is_set():
        raise KeyboardInterrupt


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _target(path):
    """The file a write to ``path`` replaces; OSError naming the problem."""
    path = Path(path)
    try:
        target = Path(os.path.realpath(path, strict=True))
    except FileNotFoundError:                     # a new file, or a dangling link: written through
        target = Path(os.path.realpath(path))
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            raise OSError(f"cannot write {path}: a loop of symbolic links") from None
        raise OSError(f"cannot write {path}: {_reason(exc)}") from None
    if target.is_dir():
        raise IsADirectoryError(f"cannot write {path}: it is a directory")
    if not target.parent.is_dir():
        raise FileNotFoundError(f"cannot write {path}: no such directory {target.parent}")
    return target


@contextlib.contextmanager
def replacing(path, suffix=".tmp"):
    """Yield a temporary path beside ``path``; it replaces ``path`` when the block ends normally.

    ``suffix`` is the temporary file's extension (matplotlib and Pillow pick
    the format from it).
    """
    target = _target(path)
    if target.exists() and not stat.S_ISREG(target.stat().st_mode):
        # /dev/null, a FIFO, a terminal: written into, never replaced by a file.
        with _into_special(path, target, suffix) as tmp:
            yield tmp
        return
    mode = (target.stat().st_mode & 0o7777) if target.exists() else 0o666 & ~_umask()
    try:
        fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=suffix)
    except PermissionError:
        raise PermissionError(f"cannot write {path}: permission denied in {target.parent}") from None
    except OSError as exc:                       # the temporary file's name is ours, not the user's
        raise OSError(f"cannot write {path}: {_reason(exc)}") from None
    os.close(fd)
    try:
        yield Path(tmp)
        os.chmod(tmp, mode)
        os.replace(tmp, target)
    except BaseException as exc:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        if isinstance(exc, OSError) and exc.filename is not None:
            raise OSError(f"cannot write {path}: {_reason(exc)}") from None
        raise


@contextlib.contextmanager
def _into_special(path, target, suffix):
    """Yield a temporary path elsewhere; its bytes are written into the special file ``target``."""
    folder = tempfile.mkdtemp(prefix="pchip-")
    tmp = Path(folder) / f"out{suffix}"
    try:
        yield tmp
        data = tmp.read_bytes() if tmp.exists() else b""
        try:
            with open(target, "wb") as f:
                f.write(data)
        except OSError as exc:
            raise OSError(f"cannot write {path}: {_reason(exc)}") from None
    finally:
        shutil.rmtree(folder, ignore_errors=True)


@contextlib.contextmanager
def all_or_nothing(paths, suffixes=None):
    """Temporary paths for several files that replace theirs only when all were written.

    The missing folders are created, and every temporary file, before the
    block runs (so an unwritable destination is found before any work); none
    replaces its file unless the whole block succeeds, and a refusal removes
    the folders it created."""
    suffixes = suffixes or [Path(p).suffix or ".tmp" for p in paths]
    created = make_folders(sorted({Path(p).parent for p in paths}))
    try:
        with contextlib.ExitStack() as stack:
            yield [stack.enter_context(replacing(p, s)) for p, s in zip(paths, suffixes)]
    except BaseException:
        _remove_empty(created)
        raise


def _reason(exc):
    """An OSError's reason without its file names (its strerror, lower case)."""
    text = exc.strerror or str(exc)
    return text[:1].lower() + text[1:]


def make_folder(path):
    """Create the folder ``path`` and its parents if missing (the command line's one
    rule for output locations); OSError naming ``path`` when it cannot be a folder."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise NotADirectoryError(f"cannot write into {path}: it is a file, not a folder")
    if path.is_symlink() and not path.exists():
        raise FileNotFoundError(f"cannot create the folder {path}: it is a symbolic link to nowhere "
                                f"(or a loop of them)")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OSError(f"cannot create the folder {path}: {_reason(exc)}") from None
    return path


def make_folders(paths):
    """:func:`make_folder` for several folders; on a refusal, the folders it created are removed again."""
    created = []
    try:
        for path in paths:
            missing = [p for p in [Path(path), *Path(path).parents] if not p.exists() and not p.is_symlink()]
            created.extend(reversed(missing))
            make_folder(path)
    except OSError:
        _remove_empty(created)
        raise
    return created


def _remove_empty(folders):
    for folder in reversed(folders):
        with contextlib.suppress(OSError):
            folder.rmdir()


def write_bytes(path, data):
    """Write ``data`` (bytes) to ``path`` atomically; returns ``Path(path)``."""
    with replacing(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)


def write_text(path, text):
    """Write ``text`` (UTF-8) to ``path`` atomically; returns ``Path(path)``."""
    return write_bytes(path, text.encode("utf-8"))


def write_json(path, data):
    """Write ``data`` as indented JSON (one trailing newline) atomically."""
    return write_text(path, json.dumps(data, indent=1) + "\n")


def check_writable(path):
    """Raise OSError (naming the problem) unless ``path`` could be written."""
    _target(path)


def _images_match(old, new, name):
    from .compare import images_match
    return images_match(old, new, name)


def publish_tree(stage, out):
    """Move every file of ``stage`` to the same place under ``out``, all or
    nothing: each replaced file is kept (a hard link, else a copy) until the
    last one is in place, and put back if any move fails or is interrupted.
    A file with the existing one's bytes, and a figure within the tolerance of
    the existing one, keep the existing one (a PNG or GIF, and the PNG's PDF).
    Returns the paths written."""
    files = sorted(p.relative_to(stage) for p in stage.rglob("*") if p.is_file())
    keep = set()
    for rel in files:
        old, new = out / rel, stage / rel
        if not old.is_file():
            continue
        if old.read_bytes() == new.read_bytes():
            keep.add(rel)
        elif rel.suffix in (".png", ".gif") and _images_match(old, new, rel.name):
            keep.add(rel)                              # and its PDF, where the existing one is there
            if (out / rel.with_suffix(".pdf")).is_file():
                keep.add(rel.with_suffix(".pdf"))
    files = [rel for rel in files if rel not in keep]
    backups = stage / ".replaced"
    done = []                                          # (target, backup or None)
    target = out
    raise_if_interrupted()
    try:
        for i, rel in enumerate(files):
            target = out / rel
            target.parent.mkdir(parents=True, exist_ok=True)
            backup = None
            if target.exists():
                backup = backups / str(i)
                backup.parent.mkdir(exist_ok=True)
                try:
                    os.link(target, backup)
                except OSError:
                    shutil.copy2(target, backup)
            os.replace(stage / rel, target)
            done.append((target, backup))
            raise_if_interrupted()
    except BaseException as exc:
        for placed, backup in reversed(done):
            if backup is not None:
                os.replace(backup, placed)
            else:
                placed.unlink(missing_ok=True)
        if isinstance(exc, OSError) and exc.strerror:  # name the user's file, not the staging one
            raise OSError(exc.errno, exc.strerror, str(target)) from None
        raise
    return [placed for placed, _ in done]
