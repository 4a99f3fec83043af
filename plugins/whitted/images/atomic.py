"""Output files written whole or not at all, and output folders checked before any work starts.

Every file a command writes (renders, heat maps, the study's reports, the contact sheet) goes
through `write_whole`: each file is written under a temporary name in its own folder and renamed
into place only when all of them are complete, so an interrupted or failed write leaves the old
files (or none) and no temporary behind. A writer's failure (an OSError, or the RuntimeError
that OpenEXR raises for a full disk) is one `WhittedError` line.

A command of the CLI is all or nothing (`all_or_nothing`): inside the block, `write_whole` writes
its temporaries and holds their renames, `Outputs.commit` renames every file of the command into
place at its end, and leaving the block any other way deletes them, and the folders the command
made (`make_folder`) if they are empty. Ctrl-C (or an error) before the commit leaves every
output folder as it was (`whitted.interrupts` holds it back while files are renamed).

Standard library only: both engines use it.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable, Iterable
from contextlib import contextmanager
from pathlib import Path

from ..errors import WhittedError
from ..interrupts import held_interrupts, interrupt_held, moment, raise_held_interrupt

# ---- The command's outputs ---------------------------------------------------------------------


class Outputs:
    """The files (and folders) one command writes, put in place together by `commit`."""

    def __init__(self):
        self.held: list[tuple[Path, Path]] = []  # (temporary, final), in the order written
        self.removed: list[Path] = []  # old files the outputs replace with none
        self.folders: list[Path] = []  # made by the command, deepest last

    def commit(self) -> list[Path]:
        """Rename every held file into place (Ctrl-C held back meanwhile); returns them."""
        with held_interrupts():
            moment("commit")
            try:
                _rename_into_place(self.held, self.removed)
            except OSError as exc:
                raise WhittedError(
                    f"{self.held[0][1] if self.held else self.removed[0]}: cannot put "
                    f"the output in place ({write_failure(exc)})"
                ) from None
            written, self.held, self.removed = [final for _, final in self.held], [], []
            self.folders = []
        return written

    def discard(self) -> None:
        for temp, _ in self.held:
            temp.unlink(missing_ok=True)
        self.held = []
        for folder in reversed(self.folders):
            try:
                folder.rmdir()  # only if empty: what was there before, or put there since, stays
            except OSError:
                pass
        self.folders = []


_outputs: Outputs | None = None  # the all_or_nothing block open, if any


@contextmanager
def all_or_nothing():
    """A command's outputs: yields an `Outputs`; call its ``commit()`` when the command's work
    is done. Whatever is not committed when the block ends is deleted. Nested blocks are part of
    the outermost."""
    global _outputs
    if _outputs is not None:
        yield _outputs
        return
    outputs = _outputs = Outputs()
    try:
        yield outputs
    finally:
        _outputs = None
        with held_interrupts():
            outputs.discard()


def commit() -> list[Path]:
    """Commit the open `all_or_nothing` block's files (none open: nothing to do)."""
    return _outputs.commit() if _outputs is not None else []


def make_folder(path: str | os.PathLike) -> Path:
    """``mkdir -p path``; inside `all_or_nothing`, the folders it made are removed again (if
    empty) when the command does not commit."""
    path = Path(path)
    missing = []
    for folder in (path, *path.parents):
        if folder.exists():
            break
        missing.append(folder)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise WhittedError(f"{path}: cannot make the output folder ({write_failure(exc)})") from None
    if _outputs is not None:
        _outputs.folders.extend(reversed(missing))
    return path


# ---- Writing -----------------------------------------------------------------------------------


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
    if Path(path).is_dir():
        raise WhittedError(f"{what}: is a folder; name the output file (like {Path(path) / 'out.exr'})")
    return folder


def write_failure(exc: BaseException) -> str:
    """Why a writer failed, in a few words: an OSError's strerror, or the last line of the
    RuntimeError a C library raised (OpenEXR: "... No space left on device")."""
    if isinstance(exc, OSError) and exc.strerror:
        return exc.strerror
    lines = [line.strip() for line in str(exc).splitlines() if line.strip()]
    return lines[-1] if lines else type(exc).__name__


def _rename_into_place(pairs: list[tuple[Path, Path]], removed: Iterable[Path] = ()) -> None:
    umask = os.umask(0)
    os.umask(umask)
    for temp, path in pairs:  # mkstemp makes files private (0600): the usual mode
        os.chmod(temp, 0o666 & ~umask)
        os.replace(temp, path)
    for path in removed:
        Path(path).unlink(missing_ok=True)


def write_whole(
    writers: dict[Path, Callable[[Path], None]],
    what: str | None = None,
    parallel: bool = False,
    removed: Iterable[Path] = (),
) -> list[Path]:
    """Write each ``path`` by calling ``writers[path](temporary path)`` (each on its own thread
    with ``parallel``), then rename them all into place and delete the old files ``removed``
    (which these outputs replace by none) in the same step (inside `all_or_nothing`: when the
    command commits). A writer's failure becomes one `WhittedError` line naming ``what`` (or the
    file); Ctrl-C while writing waits for the writers, deletes the temporaries and is raised."""
    temps: dict[Path, Path] = {}
    named: dict[Path, Path] = {}  # final -> temporary, for the message
    try:
        with held_interrupts():
            try:
                for name in writers:
                    path = Path(name)
                    fd, temp_name = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=path.suffix, dir=path.parent)
                    os.close(fd)
                    temps[path] = named[path] = Path(temp_name)
                moment("write")
                if parallel and len(writers) > 1:
                    from concurrent.futures import ThreadPoolExecutor

                    with ThreadPoolExecutor(len(writers)) as pool:
                        futures = [pool.submit(write, temps[Path(path)]) for path, write in writers.items()]
                        for done in futures:
                            done.result()  # raises what the writer raised (the others finish first)
                else:
                    for path, write in writers.items():
                        write(temps[Path(path)])
                if interrupt_held():  # Ctrl-C while writing: nothing goes into place
                    raise_held_interrupt()
                pairs = [(temp, path) for path, temp in temps.items()]
                if _outputs is not None:
                    _outputs.held.extend(pairs)
                    _outputs.removed.extend(Path(path) for path in removed)
                else:
                    _rename_into_place(pairs, [Path(path) for path in removed])
                written, temps = list(writers), {}
                return [Path(path) for path in written]
            finally:
                for temp in temps.values():
                    temp.unlink(missing_ok=True)
    except (OSError, RuntimeError, MemoryError) as exc:
        if isinstance(exc, RuntimeError) and isinstance(exc.__cause__, KeyboardInterrupt):
            raise KeyboardInterrupt from None
        reason = write_failure(exc)
        for path, temp in named.items():  # the file as the user named it, not its temporary
            reason = reason.replace(str(temp), str(path))
        raise WhittedError(f"{what or next(iter(writers))}: cannot write the output ({reason})") from None
