"""Output files written whole or not at all, and output folders checked before any work starts.

Every file a command writes (renders, heat maps, the study's reports, the contact sheet) goes
through `write_whole`: each file is written under a temporary name in its own folder and renamed
into place only when all of them are complete, so an interrupted or failed write leaves the old
files (or none) and no temporary behind. Standard library only: both engines use it.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Callable

from .errors import WhittedError


def check_folder(path: str | os.PathLike, what: str) -> Path:
    """The folder ``path`` will be written in; `WhittedError` naming ``what`` (e.g. the option)
    when it is missing or not writable (a real probe: permission bits say nothing for root or a
    read-only file system)."""
    folder = Path(path).parent if str(Path(path).parent) else Path(".")
    if not folder.is_dir():
        raise WhittedError(f"{what}: output folder '{folder}' does not exist")
    try:
        tempfile.TemporaryFile(dir=folder).close()
    except OSError:
        raise WhittedError(f"{what}: output folder '{folder}' is not writable") from None
    return folder


def write_whole(writers: dict[Path, Callable[[Path], None]], what: str | None = None,
                parallel: bool = False) -> list[Path]:
    """Write each ``path`` by calling ``writers[path](temporary path)`` (each on its own thread
    with ``parallel``), then rename them all into place. An OSError becomes one `WhittedError`
    line naming ``what`` (or the file)."""
    temps: dict[Path, Path] = {}
    try:
        for path in writers:
            path = Path(path)
            fd, temp = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=path.suffix, dir=path.parent)
            os.close(fd)
            temps[path] = Path(temp)
        if parallel and len(writers) > 1:
            from concurrent.futures import ThreadPoolExecutor

            with ThreadPoolExecutor(len(writers)) as pool:
                for done in [pool.submit(write, temps[Path(path)]) for path, write in writers.items()]:
                    done.result()  # raises what the writer raised
        else:
            for path, write in writers.items():
                write(temps[Path(path)])
        umask = os.umask(0)
        os.umask(umask)
        for path, temp in temps.items():  # mkstemp makes files private (0600): the usual mode
            os.chmod(temp, 0o666 & ~umask)
            os.replace(temp, path)
        written, temps = list(temps), {}
        return written
    except OSError as exc:
        raise WhittedError(f"{what or next(iter(writers))}: cannot write the output "
                           f"({exc.strerror or exc})") from None
    finally:
        for temp in temps.values():
            temp.unlink(missing_ok=True)
