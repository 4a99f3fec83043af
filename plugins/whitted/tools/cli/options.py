"""What the commands share: the parser's classes (errors in one line, ``--version``) and the option
groups several commands take (``-D``, ``--variant``), each defined once.

Only the standard library: building the parser imports neither Mitsuba, Dr.Jit nor numpy.
"""

from __future__ import annotations

import argparse

from ...errors import WhittedError

DEFINES_HELP = "set the scene's <default name=NAME>; repeatable"
VARIANT_HELP = "Mitsuba variant (default: cuda_ad_rgb with a GPU, else llvm_ad_rgb)"


class Parser(argparse.ArgumentParser):
    """argparse with errors in one line, as every other mistake in the input is."""

    def error(self, message):
        command = self.prog.removeprefix("whitted").strip()
        where = f"{command}: " if command else ""
        text = " ".join(str(message).split())
        self.exit(2, f"whitted: error: {where}{text} (see {self.prog} --help)\n")


class VersionAction(argparse.Action):
    """``--version``: the versions are looked up only when asked (reading the installed
    packages' metadata costs ~0.07 s, on every command if done while building the parser)."""

    def __init__(self, option_strings, dest=argparse.SUPPRESS, default=argparse.SUPPRESS, help=None):
        super().__init__(option_strings, dest=dest, default=default, nargs=0, help=help)

    def __call__(self, parser, namespace, values, option_string=None):
        print(version_line())
        parser.exit()


def add_defines(parser: argparse.ArgumentParser, help: str = DEFINES_HELP) -> None:
    """``-D NAME=VALUE`` (repeatable) into ``args.defines``; `defines` reads them."""
    parser.add_argument("-D", dest="defines", action="append", default=[], metavar="NAME=VALUE", help=help)


def add_variant(parser: argparse.ArgumentParser, help: str = VARIANT_HELP) -> None:
    parser.add_argument("--variant", metavar="V", help=help)


def version_line() -> str:
    from importlib.metadata import PackageNotFoundError, version

    import whitted

    def installed(name: str) -> str:
        try:
            return version(name)
        except PackageNotFoundError:
            return "not installed"

    return f"whitted {whitted.__version__} (Mitsuba {installed('mitsuba')}, Dr.Jit {installed('drjit')})"


def defines(pairs: list[str]) -> dict[str, str]:
    """-D NAME=VALUE options as a dict (a name given twice must have one value)."""
    values = {}
    for pair in pairs:
        name, equals, value = pair.partition("=")
        if not equals or not name.strip():
            raise WhittedError(f"-D '{pair}': expected NAME=VALUE, like -D spp=16")
        name, value = name.strip(), value.strip()
        if name in values and values[name] != value:
            raise WhittedError(f"-D {name}={values[name]} and -D {name}={value}: give {name} once")
        values[name] = value
    return values
