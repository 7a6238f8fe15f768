"""Reading an input file with a bound on its size: only regular files (a FIFO would block, a
device such as /dev/zero never ends), refused above a size limit before any byte is read, and
read no further than that limit if the file grows meanwhile."""

from __future__ import annotations

import os
import stat

from sp7_drake.input_errors import InputFileError

MAX_INPUT_BYTES = 256 * 1024 * 1024
"""Largest data file read [bytes]: a 4 h recording of 7 columns at 200 Hz is about 200 MB."""

_KINDS = ((stat.S_ISDIR, "a directory"), (stat.S_ISFIFO, "a FIFO (named pipe)"),
          (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
          (stat.S_ISSOCK, "a socket"))


def special_file_kind(mode: int) -> str | None:
    """What a non-regular file of st_mode ``mode`` is ("a FIFO (named pipe)", ...), or None
    for a regular file."""
    for test, kind in _KINDS:
        if test(mode):
            return kind
    return None if stat.S_ISREG(mode) else "not a regular file"


def checked_size(path, limit: int, error: type[InputFileError] = InputFileError,
                 allow_directory: bool = False) -> int:
    """The size [bytes] of the regular file at path; error(path, None, reason) when it is
    missing, a special file (a directory unless allowed) or larger than limit [bytes]."""
    try:
        info = os.stat(path)
    except FileNotFoundError:
        raise error(path, None, "file not found") from None
    except (OSError, ValueError) as e:  # ValueError: a NUL byte in the path
        raise error(path, None, f"cannot read file: {getattr(e, 'strerror', None) or e}") \
            from None
    kind = special_file_kind(info.st_mode)
    if kind == "a directory" and allow_directory:
        return 0
    if kind is not None:
        raise error(path, None, f"is {kind}, not a regular file")
    if info.st_size > limit:
        raise error(path, None, f"{info.st_size:,} bytes: larger than the {limit:,} bytes an "
                    "input file is read up to")
    return info.st_size


def read_bounded(path, limit: int = MAX_INPUT_BYTES,
                 error: type[InputFileError] = InputFileError) -> bytes:
    """The bytes of the regular file at path, at most limit [bytes] (checked_size's errors;
    also refused when the file grew past limit while read)."""
    checked_size(path, limit, error)
    try:
        with open(path, "rb") as f:
            raw = f.read(limit + 1)
    except (OSError, ValueError) as e:
        raise error(path, None, f"cannot read file: {getattr(e, 'strerror', None) or e}") \
            from None
    if len(raw) > limit:
        raise error(path, None, f"grew past the {limit:,} bytes an input file is read up to "
                    "while it was read")
    return raw
