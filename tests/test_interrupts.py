"""Ctrl-C at any moment of a command: exit status 130, one line, and every output folder as it was.

A command's files go into place together when its work is done (`whitted.images.atomic`, `whitted.interrupts`); a Ctrl-C
before that leaves nothing, temporary or final, and one that comes after it is too late: the
command ends as it would have (exit 0, its files, its lines). Either way the exit status says
which happened, and nothing crashes.

The moments are reached two ways. WHITTED_TEST_INTERRUPT=MOMENT[+SECONDS] makes the command send
itself a SIGINT at a named moment (start, load, render, integrator, write, commit), or that many
seconds later from a timer thread, to land inside what follows (the imports of Mitsuba, its
loader, the compilation of a kernel never compiled before, an encoder): each delay is small
against the shortest that stretch has lasted on any machine measured, and a loaded machine only
makes the stretch longer. And, as a user does it, SIGINT from outside after the moments the
command reports as it reaches them (`conftest.StartedCommand`), as many times as it took the old
crash to show (segfaults in about 4 of 14 such runs). No test waits a fixed time for a command to
get somewhere.
"""

from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conftest import SCENES, StartedCommand, whitted_cli

BRIEF = (SCENES / "brief.xml").read_text().replace('"textures/', f'"{SCENES}/textures/')


def cold_scene(folder: Path, name: str = "cold.xml") -> Path:
    """The brief's scene with an ambient term no kernel was compiled for yet (it is a literal of
    the kernel): its render compiles for about half a second, a moment Ctrl-C can land in."""
    value = f"0.2{random.randrange(10**8):08d}"
    text = BRIEF.replace('<rgb name="ambient" value="0.2"/>', f'<rgb name="ambient" value="{value}"/>')
    assert text != BRIEF
    path = folder / name
    path.write_text(text)
    return path


def run(*args, cwd, moment=None, timeout=120):
    """``whitted ARGS``, interrupted at ``moment`` (None: not interrupted)."""
    return whitted_cli(
        *args,
        cwd=cwd,
        timeout=timeout,
        drop_env=("WHITTED_TEST_INTERRUPT",),
        env={"WHITTED_TEST_INTERRUPT": moment} if moment is not None else None,
    )


def files_under(folder: Path) -> list[str]:
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*")) if folder.exists() else []


def assert_interrupted(result, out: Path, before: list[str]):
    """Exit 130, the one line, and the folder as it was (no temporary either)."""
    assert result.returncode == 130, (result.returncode, result.stderr[-2000:])
    assert result.stderr.strip().splitlines() == ["whitted: interrupted"], result.stderr[-2000:]
    assert files_under(out) == before


def assert_complete(result, out: Path, names: list[str]):
    """Exit 0, no line on stderr, and exactly the complete files."""
    from whitted.images.exr import read_exr

    assert result.returncode == 0, (result.returncode, result.stderr[-2000:])
    assert result.stderr == ""
    assert files_under(out) == sorted(names)
    for name in names:
        if name.endswith(".exr"):
            assert read_exr(out / name).shape[2] == 3


@pytest.mark.parametrize(
    "moment",
    [
        "start",  # the first line of main: before the arguments are read
        "start+0.15",  # inside the imports of Dr.Jit and Mitsuba (once an abort at exit)
        "load",  # before Mitsuba's loader
        "load+0.01",  # inside it: our plugins' constructors run Python
        "render",  # before the render call (inside it: the test after this one)
        "write",  # the temporaries made, the encoders about to start
        "write+0.003",  # inside the encoders, on their threads
    ],
)
def test_ctrl_c_at_a_moment_of_a_render_is_exit_130_one_line_and_no_file(moment, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "x.png").write_bytes(b"an older png")  # what was there stays as it was
    scene = cold_scene(tmp_path)
    result = run("render", scene, "--size", "96x96", "--aa", "3", "-o", out / "x.exr", cwd=tmp_path, moment=moment)
    assert_interrupted(result, out, ["x.png"])
    assert (out / "x.png").read_bytes() == b"an older png"


@pytest.mark.parametrize("moment", ["integrator", "integrator+0.05"])
def test_ctrl_c_inside_the_render_call_is_exit_130_one_line_and_no_file(moment, tmp_path):
    """SIGINT inside Mitsuba's render call: as the whitted integrator's render begins there
    (Python code under Mitsuba's binding, which swaps the SIGINT handler), and a moment later,
    in the tracing or the compilation of a kernel never compiled before (0.25 s or more on any
    machine measured, longer on a loaded one: the delay lands inside it however busy it is)."""
    out = tmp_path / "out"
    out.mkdir()
    (out / "x.png").write_bytes(b"an older png")
    result = run(
        "render", cold_scene(tmp_path), "--size", "96x96", "--aa", "3", "-o", out / "x.exr", cwd=tmp_path, moment=moment
    )
    assert_interrupted(result, out, ["x.png"])
    assert (out / "x.png").read_bytes() == b"an older png"


def blocks_sigint(status: str) -> bool:
    """Whether a /proc/PID/task/TID/status text says the thread has SIGINT blocked."""
    mask = next(line.split()[1] for line in status.splitlines() if line.startswith("SigBlk:"))
    return bool(int(mask, 16) & (1 << (signal.SIGINT - 1)))


def test_no_thread_of_the_whitted_program_takes_sigint_but_its_own_and_ctrl_c_is_130(tmp_path):
    """Inside the render call every thread of the process but one, Dr.Jit's and Mitsuba's
    included, has SIGINT blocked, so no C handler runs (Mitsuba's binding's raises SIGINT again
    after restoring a handler it saved); the one thread of ours that waits for it hands it to
    Python's handler: a SIGINT from outside there ends the command at 130, one line, no file."""
    out = tmp_path / "out"
    out.mkdir()
    args = ("render", cold_scene(tmp_path), "--size", "96x96", "--aa", "3", "-o", out / "x.exr")
    command = StartedCommand(*args, cwd=tmp_path)
    assert command.wait_for("integrator")
    tasks = Path(f"/proc/{command.process.pid}/task")
    statuses = {}
    for task in tasks.iterdir():
        try:
            statuses[task.name] = (task / "status").read_text()
        except OSError:
            pass  # a thread that ended meanwhile
    # The thread waiting in sigwait has SIGINT unblocked while it waits (the kernel lets through
    # what it waits for); every other thread must have it blocked.
    taking = [tid for tid, status in statuses.items() if not blocks_sigint(status)]
    assert len(statuses) >= 3, statuses  # the main thread, ours, and Dr.Jit's at least
    assert len(taking) == 1, (taking, sorted(statuses))
    assert command.interrupt()
    assert_interrupted(command.finish(), out, [])


def test_ctrl_c_in_the_default_output_folder_removes_the_folder_it_made(tmp_path):
    scene = cold_scene(tmp_path)
    result = run("render", scene, "--size", "16x16", cwd=tmp_path, moment="write")
    assert_interrupted(result, tmp_path / "out", [])
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("repeat", range(6))
def test_ctrl_c_once_the_files_are_in_place_is_too_late_and_the_render_ends_as_usual(repeat, tmp_path):
    """SIGINT while the files are renamed into place: ignored; exit 0, both files, the lines.
    (Six times: after a render is where the lost SIGINT handler crashed the process.)"""
    out = tmp_path / "out"
    out.mkdir()
    result = run("render", SCENES / "brief.xml", "--size", "24x24", "-o", out / "x.exr", cwd=tmp_path, moment="commit")
    assert_complete(result, out, ["x.exr", "x.png"])
    assert result.stdout.strip().splitlines()[-1].startswith("24x24, 4 spp")


@pytest.mark.parametrize("repeat", range(6))
def test_ctrl_c_while_writing_after_a_render_is_exit_130_and_no_file(repeat, tmp_path):
    """SIGINT after the render, in the encoders' time: no file, no temporary, no crash."""
    out = tmp_path / "out"
    out.mkdir()
    result = run(
        "render",
        SCENES / "brief.xml",
        "--size",
        "64x64",
        "-o",
        out / "x.exr",
        cwd=tmp_path,
        moment=f"write+{0.001 * repeat}",
    )
    assert_interrupted(result, out, [])


def test_ctrl_c_at_any_moment_from_outside_never_crashes_and_is_all_or_nothing(tmp_path):
    """The issue's loop: SIGINT from outside at 16 points spread over a whole render (start-up,
    loading, compiling, rendering, writing, exiting), one thread so that the render is long.
    Each point is a moment the command reports (start, load, render, integrator, write, commit)
    and a delay after it, measured on a first run: on a loaded machine a point may move into
    the next stretch, never before its moment, and the first is at "start" itself. Each run
    ends interrupted (130, one line, no file) or complete (0, both files, no stderr)."""
    scene = cold_scene(tmp_path)  # compiled once, by the run that measures the stretches
    args = ("render", scene, "--size", "128x128", "--aa", "6", "-t", "1")
    first = StartedCommand(*args, "-o", tmp_path / "t.exr", cwd=tmp_path)
    assert first.wait_for("start")
    started = time.perf_counter()
    stretches = [("start", 0.0)]  # (moment, seconds from "start" to it)
    while (name := first.next_moment()) is not None:
        stretches.append((name, time.perf_counter() - started))
    assert first.finish().returncode == 0
    length = time.perf_counter() - started
    assert [name for name, _ in stretches] == ["start", "load", "render", "integrator", "write", "commit"]
    outcomes = []
    for k in range(16):
        point = (length + 0.1) * k / 15  # the last lands in the exit, or after it
        name, at = [(name, at) for name, at in stretches if at <= point][-1]
        out = tmp_path / f"run{k}"
        out.mkdir()
        command = StartedCommand(*args, "-o", out / "x.exr", cwd=tmp_path)
        if command.wait_for(name):
            time.sleep(point - at)
            command.interrupt()
        result = command.finish()
        if result.returncode == 130:
            assert_interrupted(result, out, [])
        else:
            assert_complete(result, out, ["x.exr", "x.png"])
        outcomes.append((name, result.returncode))
    assert ("start", 130) in outcomes, outcomes  # interrupted at its first moment, however busy the machine


def test_ctrl_c_in_stages_leaves_no_stage_image_no_sheet_and_no_folder(tmp_path):
    scenes = tmp_path / "stages"
    scenes.mkdir()
    for name in ("02_diffuse.xml", "04_shadows.xml"):
        (scenes / name).write_text((SCENES / "stages" / name).read_text())
    for moment in ("start", "render", "write", "write+0.003"):
        out = tmp_path / f"sheet_{moment}"
        result = run("stages", "--scenes", scenes, "--size", "16x16", "--out", out, cwd=tmp_path, moment=moment)
        assert_interrupted(result, out, [])
        assert not out.exists()


def test_stages_interrupted_after_the_commit_writes_every_stage_and_the_sheet(tmp_path):
    scenes = tmp_path / "stages"
    scenes.mkdir()
    for name in ("02_diffuse.xml", "04_shadows.xml"):
        (scenes / name).write_text((SCENES / "stages" / name).read_text())
    out = tmp_path / "sheet"
    result = run("stages", "--scenes", scenes, "--size", "16x16", "--out", out, cwd=tmp_path, moment="commit")
    assert result.returncode == 0 and result.stderr == "", result.stderr
    assert files_under(out) == ["02_diffuse.exr", "02_diffuse.png", "04_shadows.exr", "04_shadows.png", "stages.png"]


SIGINT_AFTER_RENDER = """
import os, signal, sys, time
signal.signal(signal.SIGINT, signal.default_int_handler)  # as Python starts where SIGINT is not ignored
import mitsuba as mi
import whitted
whitted.register("llvm_ad_rgb")
from whitted import load_file
scene = load_file(sys.argv[1], **{"width": 8, "height": 8})
for _ in range(3):
    mi.render(scene)
try:
    os.kill(os.getpid(), signal.SIGINT)
    time.sleep(10)
    print("no KeyboardInterrupt")
except KeyboardInterrupt:
    print("KeyboardInterrupt")
"""


def test_a_sigint_after_a_whitted_render_in_python_raises_keyboard_interrupt(tmp_path):
    """After mi.render with the whitted integrator, Python's SIGINT handler is Python's again:
    Ctrl-C raises KeyboardInterrupt (before the fix it was swallowed, or crashed the process)."""
    result = subprocess.run(
        [sys.executable, "-c", SIGINT_AFTER_RENDER, str(SCENES / "brief.xml")],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=tmp_path,
    )
    assert result.returncode == 0, result.stderr[-2000:]
    assert result.stdout.strip() == "KeyboardInterrupt"


@pytest.fixture
def python_sigint():
    """SIGINT handled by Python's default handler for the test, as in a process started from a
    terminal (one started in the background by a script inherits SIGINT ignored); put back after."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


def test_a_held_interrupt_is_raised_when_the_block_ends(python_sigint):
    """`held_interrupts` in Python: the SIGINT inside the block is raised at its end, not in it."""
    from whitted.interrupts import held_interrupts

    reached = []
    with pytest.raises(KeyboardInterrupt):
        with held_interrupts():
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(0.05)
            reached.append("end of the block")
    assert reached == ["end of the block"]
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_a_command_that_stops_before_its_commit_leaves_none_of_its_files(tmp_path):
    """`all_or_nothing`: a file written whole is still held until the commit; an interruption
    after the first of two renders leaves neither (nor the folder the command made)."""
    from whitted.images.atomic import all_or_nothing, make_folder, write_whole

    out = tmp_path / "out"
    with pytest.raises(KeyboardInterrupt):
        with all_or_nothing():
            make_folder(out)
            write_whole({out / "first.exr": lambda temp: temp.write_text("first")})
            assert not (out / "first.exr").exists() and len(list(out.iterdir())) == 1  # its temporary
            raise KeyboardInterrupt  # as a Ctrl-C during the second render
    assert not out.exists()


def test_a_command_that_commits_puts_every_file_in_place(tmp_path):
    from whitted.images.atomic import all_or_nothing, commit, write_whole

    with all_or_nothing():
        write_whole({tmp_path / "a.txt": lambda temp: temp.write_text("a")})
        write_whole({tmp_path / "b.txt": lambda temp: temp.write_text("b")})
        assert commit() == [tmp_path / "a.txt", tmp_path / "b.txt"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt", "b.txt"]
    assert (tmp_path / "b.txt").read_text() == "b"
