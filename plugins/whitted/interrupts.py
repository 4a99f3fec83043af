"""Ctrl-C, which must leave no command half done.

`install_interrupt_handler` (the CLI, first thing) makes SIGINT raise KeyboardInterrupt, as
Python's own handler does, and remembers that it came (`interrupted`): an error that follows a
Ctrl-C, such as the RuntimeError that Mitsuba's loader makes of a KeyboardInterrupt raised in a
plugin, is the interruption, not a failure. For a process of its own (the ``whitted`` program)
it also keeps every thread from taking SIGINT: one thread waits for it and hands it to the main
thread as a signal arriving there (`_watch_sigint`), so that no handler of Mitsuba's ever runs
(its render binding's cancels the render and raises SIGINT again, after putting back a handler it
keeps in one static variable: on a busy machine a Ctrl-C the command had already reported as an
interruption could kill the process after it). `held_interrupts` holds SIGINT back for a block
that must not be cut in two: the import of an extension module (Dr.Jit and Mitsuba half imported
abort the process at exit), a C encoder writing a temporary on a thread of its own (the temporary
would be deleted under it and written again), the renames of a command's files
(`whitted.images.atomic`). A SIGINT inside such a block is raised as KeyboardInterrupt when it
ends. After `finished` (the command's files are in place) SIGINT is ignored: it comes too late to
take them back, and the command ends as it would have. `python_sigint_handler_back` keeps
Mitsuba's render binding from losing Python's handler (where threads do take SIGINT: a library
caller's process). `moment` is where the tests interrupt.

Standard library only: every layer uses it.
"""

from __future__ import annotations

import _thread
import os
import signal
import threading
import time
from contextlib import contextmanager

# ---- Ctrl-C ------------------------------------------------------------------------------------


class _Sigint:
    held = 0  # depth of the held_interrupts blocks open (main thread)
    pending = False  # a SIGINT came while held
    seen = False  # a SIGINT came to this handler (since install_interrupt_handler)
    done = False  # finished(): the command's files are in place; SIGINT is ignored
    installed = False  # install_interrupt_handler() ran, and restore_interrupt_handler() not yet
    watched = False  # SIGINT blocked in every thread, one thread of ours taking it (_watch_sigint)
    arrived = 0  # SIGINTs that reached the handler
    cancel = None  # what a SIGINT our thread takes calls first (`cancelled_by_ctrl_c`)


def _on_sigint(signum, frame):
    _Sigint.seen = True
    _Sigint.arrived += 1
    if _Sigint.done:
        return
    if _Sigint.held:
        _Sigint.pending = True
        return
    raise KeyboardInterrupt


def _main_thread() -> bool:
    return threading.current_thread() is threading.main_thread()


def install_interrupt_handler(own_process: bool = False):
    """Make SIGINT raise KeyboardInterrupt through whitted's handler, which remembers it; returns
    the handler it replaced (for `restore_interrupt_handler`), or None off the main thread.

    ``own_process``: the command is the whole process and nothing in it has started a thread yet
    (the ``whitted`` program, a stage script): SIGINT is then blocked in every thread, those that
    Dr.Jit and Mitsuba start later included, and one thread of ours takes it (`_watch_sigint`)."""
    if not _main_thread():
        return None
    _Sigint.held, _Sigint.pending, _Sigint.seen, _Sigint.done = 0, False, False, False
    previous = signal.signal(signal.SIGINT, _on_sigint)
    _Sigint.installed = True
    if own_process and threading.active_count() == 1:
        _watch_sigint()
    return previous


def _watch_sigint() -> None:
    """Block SIGINT in this thread, and so in every thread started from here on (a new thread
    inherits its creator's signal mask), and start the one thread that waits for it: each SIGINT
    sent to the process reaches the main thread's Python handler as if it had arrived there
    (`_thread.interrupt_main`), and no C handler, Mitsuba's included, ever sees one. Once the
    handler is SIG_IGN (`restore_interrupt_handler`), a SIGINT does nothing."""

    def hand_over() -> None:
        while True:
            signal.sigwait({signal.SIGINT})
            cancel = _Sigint.cancel
            if cancel is not None and not _Sigint.done and signal.getsignal(signal.SIGINT) is _on_sigint:
                cancel()
            _thread.interrupt_main(signal.SIGINT)  # nothing, where SIGINT is ignored

    signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    threading.Thread(target=hand_over, name="whitted-sigint", daemon=True).start()
    _Sigint.watched = True


def restore_interrupt_handler(previous) -> None:
    """Put back the handler `install_interrupt_handler` replaced (None: leave SIGINT ignored,
    as the command's last act before the process exits)."""
    if _main_thread():
        signal.signal(signal.SIGINT, signal.SIG_IGN if previous is None else previous)
        _Sigint.installed, _Sigint.done = False, False


def interrupted() -> bool:
    """Whether a Ctrl-C came since `install_interrupt_handler`."""
    return _Sigint.seen


def finished() -> None:
    """The command's results are in place (or about to be): from here on Ctrl-C is ignored (while
    the command's handler is installed: a library caller's Ctrl-C is left alone)."""
    if _Sigint.installed:
        _Sigint.done = True


@contextmanager
def held_interrupts():
    """Hold SIGINT back for the block: one that comes inside it is raised as KeyboardInterrupt
    when the block ends. Nested blocks hold until the outermost ends. Off the main thread, or
    where SIGINT is ignored or not Python's to handle, the block runs as it is."""
    if not _main_thread():
        yield
        return
    replaced = None
    if _Sigint.held == 0:
        current = signal.getsignal(signal.SIGINT)
        if current is not _on_sigint:
            if not callable(current):
                yield
                return
            replaced = current
            signal.signal(signal.SIGINT, _on_sigint)
    _Sigint.held += 1
    try:
        yield
    finally:
        if replaced is not None:
            signal.signal(signal.SIGINT, replaced)  # a SIGINT pending here is still held
        _Sigint.held -= 1
        if _Sigint.held == 0 and _Sigint.pending:
            _Sigint.pending = False
            if not _Sigint.done:
                if replaced is None or replaced is signal.default_int_handler:
                    raise KeyboardInterrupt
                replaced(signal.SIGINT, None)


@contextmanager
def cancelled_by_ctrl_c(integrator):
    """Inside the block, a SIGINT that our thread takes (`install_interrupt_handler`'s
    ``own_process``) first cancels ``integrator``'s render, as the handler of Mitsuba's render
    binding would have: ``integrator.cancel()``, which a scalar render checks between its blocks
    and a render in strips between strips (``should_stop``)."""
    previous, _Sigint.cancel = _Sigint.cancel, integrator.cancel
    try:
        yield
    finally:
        _Sigint.cancel = previous


def python_sigint_handler_back() -> None:
    """Put Python's SIGINT handler back in place at the C level before a nested render call.

    Mitsuba's ``Integrator.render`` binding replaces the SIGINT handler for the render and keeps
    the one it replaced in a single static variable. A Python integrator's ``render`` runs inside
    that binding and calls the base class's, the same binding again: the inner call saves
    Mitsuba's own handler as the one to restore, and Python's is lost for good. After such a
    render Ctrl-C was swallowed, or cancelled an integrator that no longer existed (a
    segfault). With Python's handler reinstalled first, the inner call saves and restores it,
    and so does the outer one; during the render Ctrl-C cancels it, as with a C++ integrator."""
    if threading.current_thread() is threading.main_thread():
        handler = signal.getsignal(signal.SIGINT)
        if handler is not None:  # None: a handler not installed from Python, left as it is
            signal.signal(signal.SIGINT, handler)


def interrupt_held() -> bool:
    """Whether a SIGINT came inside the `held_interrupts` block now open."""
    return _Sigint.pending


_moments_met: set[str] = set()


def moment(name: str) -> None:
    """A named moment of a command, where the tests of Ctrl-C interrupt it: "start" (main's first
    line), "load" (before Mitsuba's loader), "render" (before the render call), "integrator" (the
    whitted integrator's render, inside Mitsuba's render call), "write" (the temporaries made,
    the encoders about to start), "commit" (the files about to go into place).

    With WHITTED_TEST_INTERRUPT=NAME (or NAME+SECONDS) the process sends itself a SIGINT when it
    first reaches NAME (or SECONDS later, from a timer thread, to land inside what follows:
    Mitsuba's loader, a kernel's compilation, an encoder). With WHITTED_TEST_MOMENTS=FD it writes
    each moment's name, on a line, to that inherited file descriptor when it first reaches it,
    so that a test interrupting from outside can wait for a moment rather than guess its time."""
    if name in _moments_met:
        return
    _moments_met.add(name)
    report = os.environ.get("WHITTED_TEST_MOMENTS")
    if report:
        try:
            os.write(int(report), f"{name}\n".encode())
        except (OSError, ValueError):
            pass  # the test has stopped listening: the command goes on as it would have
    target, _, delay = os.environ.get("WHITTED_TEST_INTERRUPT", "").partition("+")
    if target != name:
        return
    if delay:
        timer = threading.Timer(float(delay), os.kill, (os.getpid(), signal.SIGINT))
        timer.daemon = True
        timer.start()
    else:
        arrived = _Sigint.arrived
        os.kill(os.getpid(), signal.SIGINT)
        # Where one thread of ours takes SIGINT, it reaches the handler a moment later: wait for
        # it here, so that it comes at this moment, as a signal to an unblocked thread does.
        deadline = time.monotonic() + 10
        while _Sigint.watched and _Sigint.arrived == arrived and time.monotonic() < deadline:
            time.sleep(0.001)


def raise_held_interrupt() -> None:
    """Raise the SIGINT that a `held_interrupts` block held back (and forget it)."""
    _Sigint.pending = False
    raise KeyboardInterrupt
