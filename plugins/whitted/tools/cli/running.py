"""What every command does when it runs: its files put in place at the end (`done`), its
run-time packages checked first (`require`), its warnings said once in one line."""

from __future__ import annotations

import sys

from ...errors import WhittedError

PACKAGES = {"flip_evaluator": "flip-evaluator", "colour": "colour-science", "matplotlib": "matplotlib"}


def done() -> None:
    """The command's work is done: its files go into place, and Ctrl-C from now on is too late
    to take them back (it is ignored; the command ends as it would have)."""
    from ...images.atomic import commit
    from ...interrupts import finished

    finished()
    commit()


def require(*modules: str) -> None:
    """Refuse, before any work, a command whose run-time packages are missing (each is imported
    here, Ctrl-C held back: the command imports it anyway, and an import that fails is what
    counts)."""
    import importlib
    import warnings

    from ...interrupts import held_interrupts

    missing = []
    with held_interrupts():
        for module in modules:
            try:
                with warnings.catch_warnings():  # colour-science warns about its optional packages
                    warnings.simplefilter("ignore")
                    importlib.import_module(module)
            except ImportError:
                missing.append(PACKAGES.get(module, module))
    if missing:
        raise WhittedError(
            f"this command needs {', '.join(missing)}, which is not installed: "
            f"pip install {' '.join(missing)} (or reinstall whitted-mitsuba)"
        )


shown: set[str] = set()  # the warnings this command has said (each is said once)


def show_warning(message, category, filename, lineno, file=None, line=None):
    text = f"whitted: warning: {' '.join(str(message).split())}"
    if text not in shown:  # a command that renders a scene twice (check) warns of it once
        shown.add(text)
        print(text, file=sys.stderr)
