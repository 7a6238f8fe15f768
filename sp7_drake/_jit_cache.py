"""Where numba keeps the compiled kernels: a folder named after a hash of this package's
source, so that editing any module recompiles everything that depends on it.

numba's own cache is keyed on the timestamp of the file that holds each jitted function,
not on the files of the functions it calls: after an edit of channels.py, the batch driver
in batch.py would otherwise keep running the old kernels.
"""

import hashlib
import os
import pathlib
import sys


def _source_hash() -> str:
    digest = hashlib.sha256()
    root = pathlib.Path(__file__).resolve().parent
    for path in sorted(root.rglob("*.py")):
        digest.update(path.relative_to(root).as_posix().encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def configure() -> None:
    """Point numba's cache at the folder of this source tree (unless NUMBA_CACHE_DIR is set)."""
    if "NUMBA_CACHE_DIR" in os.environ:
        return
    base = pathlib.Path(os.environ.get("XDG_CACHE_HOME", pathlib.Path.home() / ".cache"))
    folder = base / "sp7_drake" / f"numba-{_source_hash()}"
    os.environ["NUMBA_CACHE_DIR"] = str(folder)
    if "numba" in sys.modules:  # numba read its configuration already
        sys.modules["numba"].config.CACHE_DIR = str(folder)
