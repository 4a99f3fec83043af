"""The ``whitted`` command: ``whitted --help`` lists its commands, ``whitted COMMAND --help`` says
each one's options (`synopsis` gives every command's usage line, README's copy included).

One module a command (``render``, ``explain``, ``stages``, ``effects``, ``compare``, ``check``,
``study``), each with ``add_parser`` and ``run``; the options several take are in `options`, what
every command does when it runs in `running`. A command's module is imported only when it runs
or its help is asked for, and none of them imports Mitsuba, Dr.Jit or numpy before its ``run``:
``whitted --version`` and every ``--help`` load none of them.

A mistake in the input (file, element, parameter, option) is one line on stderr and exit status 2,
argparse's own included. A command's files are all or nothing (`whitted.images.atomic`): each is written
whole under a temporary name, and all of them are put in place together when the command has done
its work. Ctrl-C at any moment before that (start-up, loading, compiling, rendering, writing) is
one line, exit status 130, and the output folders as they were; once the files are in place it
comes too late and is ignored (the command ends as it would have). Python's own start-up, before
the first line of this module runs, is the one moment left to Python.
"""

from __future__ import annotations

import sys

from ...errors import WhittedError

# Only the standard library's smallest and this package's errors are imported here: the module is
# imported before `main` can hold Ctrl-C back, and each import is a moment Ctrl-C would cut short.

# name: (module of this package, the line ``whitted --help`` shows), in the order it lists them
COMMANDS = {
    "render": ("render", "render scenes to EXR + PNG"),
    "explain": ("explain", "why a pixel is its colour: the ray tree of its camera rays"),
    "stages": ("stages", "render every feature stage and a contact sheet"),
    "effects": ("effects", "print the effects the integrator will simulate"),
    "compare": ("compare", "compare two renders, EXR or PNG (FLIP, CIEDE2000, RMSE, ...)"),
    "check": ("check", "check your own tracer's image of a stage: PASS or FAIL, and a heat map"),
    "study": ("study", "what each accuracy knob costs in time and buys in error"),
}


def command_module(name: str):
    """The module of command ``name`` (imported now, if it was not yet)."""
    import importlib

    return importlib.import_module(f"{__name__}.{COMMANDS[name][0]}")


def parser(argv: list[str] | None = None):
    """The argument parser for ``argv``: only the command it names (its first word that is not an
    option) gets its options, so that only its module is imported; None: every command's."""
    from .options import Parser, VersionAction

    chosen = None if argv is None else next((word for word in argv if not word.startswith("-")), "")
    main = Parser(prog="whitted", description="A classic Whitted ray tracer on Mitsuba 3.")
    main.add_argument("--version", action=VersionAction, help="show the versions and exit")
    commands = main.add_subparsers(dest="command", required=True, parser_class=Parser)
    for name, (_, summary) in COMMANDS.items():
        if chosen is None or name == chosen:
            command_module(name).add_parser(commands, name, summary)
        else:
            commands.add_parser(name, help=summary)
    return main


def synopsis() -> list[str]:
    """Every command's usage, as ``whitted COMMAND --help`` prints it (less -h), wrapped at 100
    columns between options, and --version's: README's copy is this."""
    import argparse
    import re

    subparsers = next(action for action in parser()._actions if isinstance(action, argparse._SubParsersAction))
    lines = []
    for command in subparsers.choices.values():
        usage = " ".join(command.format_usage().removeprefix("usage: ").replace(" [-h]", "").split())
        words = re.findall(r"\[(?:[^\[\]]|\[[^\[\]]*\])*\]|\S+", usage)  # an [option ARG] is one word
        line = ""
        for word in words:
            if line and len(line) + 1 + len(word) > 100:
                lines.append(line)
                line = " " * len(command.prog)
            line += " " + word if line else word
        lines.append(line)
    return lines + ["whitted --version"]


def main(argv: list[str] | None = None, own_process: bool | None = None) -> int:
    """Run the command ``argv`` (None: the process's own arguments, as the ``whitted`` program;
    its SIGINT is then left ignored when main returns, for the last moments of the process).
    ``own_process`` (default: whether ``argv`` is None): the command is the whole process, which
    takes SIGINT on one thread of its own (`whitted.interrupts.install_interrupt_handler`)."""
    try:
        from ... import interrupts
        from ...images import atomic
        from . import running

        previous = interrupts.install_interrupt_handler(argv is None if own_process is None else own_process)
    except KeyboardInterrupt:  # before whitted's handler is there: Python's raised it
        return _interrupted()
    try:
        interrupts.moment("start")
        with interrupts.held_interrupts():
            import warnings

            words = sys.argv[1:] if argv is None else argv
            args = parser(words).parse_args(words)
        with warnings.catch_warnings():
            warnings.simplefilter("always", RuntimeWarning)
            warnings.showwarning = running.show_warning
            running.shown.clear()
            try:
                from ...plugin.variant import speaking_to

                with atomic.all_or_nothing(), speaking_to("cli"):
                    status = command_module(args.command).run(args)
                sys.stdout.flush()  # here, where a reader that went away is caught, not at exit
                return status
            except KeyboardInterrupt:
                return _interrupted()
            except WhittedError as exc:
                if interrupts.interrupted():  # e.g. Mitsuba's loader reporting a KeyboardInterrupt
                    return _interrupted()
                print(f"whitted: error: {exc}", file=sys.stderr)
                return 2
            except BrokenPipeError:  # the reader went away (`whitted compare ... | head -3`): stop quietly
                import os

                os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # no error at exit's flush
                return 141  # as a shell reports a process ended by SIGPIPE
            except Exception:
                if interrupts.interrupted():  # whatever a Ctrl-C cut short, it is the interruption
                    return _interrupted()
                raise
    except KeyboardInterrupt:  # in the start-up, before the command ran
        return _interrupted()
    finally:
        interrupts.restore_interrupt_handler(None if argv is None else previous)


def run_stage(script: str, argv: list[str] | None = None) -> int:
    """Entry point of scripts/stage_NN_name.py: say what the stage shows, then render its scene
    as ``whitted render`` does (its one-line errors, Ctrl-C and all-or-nothing files included)."""
    import argparse
    from pathlib import Path

    from ..stages import stage_title

    script_path = Path(script).resolve()
    name = script_path.stem.removeprefix("stage_")
    scene = script_path.parent.parent / "scenes" / "stages" / f"{name}.xml"
    parser = argparse.ArgumentParser(prog=script_path.name, description=f"Render stage {name}.")
    parser.add_argument("--size", help="WIDTHxHEIGHT (default: the scene's)")
    parser.add_argument("--variant", help="Mitsuba variant")
    parser.add_argument("--out", default="out", help="output folder (default out/)")
    args = parser.parse_args(argv)
    print(f"{name}: {stage_title(scene)}", flush=True)
    out = Path(args.out)
    made = not out.exists()
    out.mkdir(parents=True, exist_ok=True)
    command = ["render", str(scene), "-o", str(out)]
    command += ["--size", args.size] if args.size else []
    command += ["--variant", args.variant] if args.variant else []
    status = main(command, own_process=argv is None)
    if status != 0 and made and not any(out.iterdir()):
        out.rmdir()  # nothing rendered: no folder either
    return status


def _interrupted() -> int:
    interrupts = sys.modules.get("whitted.interrupts")
    if interrupts is not None:
        interrupts.finished()  # a second Ctrl-C while we stop changes nothing
    try:
        print("whitted: interrupted", file=sys.stderr, flush=True)
    except OSError:
        pass
    return 130


if __name__ == "__main__":
    sys.exit(main())
