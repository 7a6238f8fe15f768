"""Writing a run's files: all or nothing (everything goes to a temporary folder first and is
moved into place only when every file was written), and values made fit for strict JSON."""

from __future__ import annotations

import contextlib
import math
import os
import pathlib
import shutil
import stat
import tempfile
from collections.abc import Iterator

import numpy as np


def write_csv(path: str | pathlib.Path, data, columns) -> None:
    """A CSV with a header of column names and one row per row of data, every number with
    17 significant digits: read back, it is the same float64 to the last bit."""
    data = np.asarray(data, dtype=np.float64)
    np.savetxt(path, data.reshape(len(data), -1), delimiter=",", header=",".join(columns),
               comments="", fmt="%.17g")


OWNER_FILE = ".sp7-run"
"""The file in an output folder that names the command which wrote it."""


class OutputError(ValueError):
    """An output destination that cannot be used (the message names it and why)."""


STAGE_NAME_CHARS = 32
"""Characters of a destination's name kept in its staging name (".NAME." plus 8 random
characters), so that a destination whose name is as long as the file system allows can
still be staged."""


def _name_max(path: pathlib.Path) -> int:
    """The longest file name [bytes] the file system at path (or its nearest existing
    ancestor) allows."""
    for folder in (path.parent, *path.parent.parents):
        if folder.is_dir():
            try:
                return os.pathconf(folder, "PC_NAME_MAX")
            except (OSError, ValueError):
                break
    return 255


def check_destination(path: str | pathlib.Path, option: str) -> None:
    """OutputError for a destination that sp7 must never write: a symbolic link (writing
    would follow it elsewhere or replace the link), a special file (a FIFO, a device such
    as /dev/null, a socket: replacing it would break what uses it), or a name longer than
    the file system allows."""
    from sp7_drake.bounded_read import special_file_kind

    path = pathlib.Path(path)
    limit = _name_max(path)
    if len(os.fsencode(path.name)) > limit:
        raise OutputError(f"{option} {path.name[:40]}...: a name of "
                          f"{len(os.fsencode(path.name))} bytes; this file system allows "
                          f"{limit}")
    try:
        info = os.lstat(path)
    except (FileNotFoundError, NotADirectoryError):  # the callers name a file on its path
        return
    except (OSError, ValueError) as e:
        raise OutputError(f"{option} {path}: {getattr(e, 'strerror', None) or e}") from None
    if stat.S_ISLNK(info.st_mode):
        raise OutputError(f"{option} {path}: is a symbolic link (to {os.readlink(path)}); "
                          "give the destination itself")
    kind = special_file_kind(info.st_mode)
    if kind not in (None, "a directory"):
        raise OutputError(f"{option} {path}: is {kind}; sp7 writes only regular files and "
                          "folders, and never replaces a special file")


def owner_of(folder: pathlib.Path) -> str | None:
    """The command named by folder's owner file, or None when there is no readable one (a
    missing, special, oversized or non-UTF-8 marker is no sp7 command's)."""
    marker = folder / OWNER_FILE
    try:
        if not stat.S_ISREG(os.lstat(marker).st_mode) or os.lstat(marker).st_size > 64:
            return None
        return marker.read_bytes().decode("utf-8").strip() or None
    except (OSError, UnicodeDecodeError):
        return None


def check_output_folder(out_dir: str | pathlib.Path, owner: str, force: bool = False) -> None:
    """Refuse, before any work, an out_dir that cannot become this command's folder: a file
    on its path, or a non-empty folder that `sp7 <owner>` did not write (unless force)."""
    out_dir = pathlib.Path(out_dir)
    check_destination(out_dir, "--out")
    for folder in (out_dir, *out_dir.resolve().parents):
        if folder.exists() and not folder.is_dir():
            raise OutputError(f"--out {out_dir}: {folder} exists and is not a folder")
    if not out_dir.is_dir() or force or not any(out_dir.iterdir()):
        return
    written_by = owner_of(out_dir)
    if written_by != owner:
        by = f"`sp7 {written_by}`" if written_by else "something other than sp7"
        raise OutputError(f"--out {out_dir} holds files written by {by}; give an empty or "
                          f"new folder, or --force to replace its contents with this run's")


@contextlib.contextmanager
def staged_output(out_dir: str | pathlib.Path, owner: str) -> Iterator[pathlib.Path]:
    """Yield a temporary folder next to out_dir; on success it becomes out_dir in one step
    (out_dir's previous contents are removed, its owner file names `sp7 <owner>`); on any
    exception, an interrupt included, nothing of it remains and out_dir is as it was."""
    out_dir = pathlib.Path(out_dir)
    check_destination(out_dir, "--out")
    parent = out_dir.resolve().parent
    parent.mkdir(parents=True, exist_ok=True)
    short = out_dir.name[:STAGE_NAME_CHARS]
    stage = pathlib.Path(tempfile.mkdtemp(prefix=f".{short}.", dir=parent))
    try:
        yield stage
        (stage / OWNER_FILE).write_text(owner + "\n")
        os.chmod(stage, 0o777 & ~_umask())  # mkdtemp's 0700 would hide the folder from others
        if not out_dir.exists():
            os.rename(stage, out_dir)
            return
        _replace_folder(stage, out_dir, parent, short)
    finally:
        shutil.rmtree(stage, ignore_errors=True)


def _replace_folder(stage: pathlib.Path, out_dir: pathlib.Path, parent: pathlib.Path,
                    short: str) -> None:
    """Move stage to out_dir in place of its previous contents; on failure out_dir is as it
    was and no parking folder stays (unless the previous contents could not be put back:
    then they stay in the parking folder, which the error names)."""
    old = pathlib.Path(tempfile.mkdtemp(prefix=f".{short}.old.", dir=parent))
    keep_old = False
    try:
        os.rename(out_dir, old / "previous")
        try:
            os.rename(stage, out_dir)
        except BaseException:
            try:
                os.rename(old / "previous", out_dir)
            except OSError:
                keep_old = True
                raise OutputError(f"--out {out_dir}: the new outputs could not be moved in "
                                  f"and the previous ones stay in {old / 'previous'}") from None
            raise
    finally:
        if not keep_old:
            shutil.rmtree(old, ignore_errors=True)


def _umask() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return umask


@contextlib.contextmanager
def staged_file(path: str | pathlib.Path) -> Iterator[pathlib.Path]:
    """Yield a temporary path next to path; on success it replaces path, on any exception
    it is removed and path is left as it was."""
    path = pathlib.Path(path)
    check_destination(path, "output")
    parent = path.resolve().parent
    parent.mkdir(parents=True, exist_ok=True)
    handle, name = tempfile.mkstemp(prefix=f".{path.name[:STAGE_NAME_CHARS]}.", dir=parent)
    os.close(handle)
    stage = pathlib.Path(name)
    try:
        yield stage
        os.chmod(stage, 0o666 & ~_umask())  # mkstemp's 0600 would hide the file from others
        os.replace(stage, path)
    finally:
        stage.unlink(missing_ok=True)


def json_safe(value):
    """value with every non-finite float (NaN, +-inf) replaced by None, inside dicts, lists
    and tuples too (tuples become lists), so that json.dumps(..., allow_nan=False) accepts
    it; every other value is returned as it is."""
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value
