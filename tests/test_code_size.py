"""The house stays readable: no module of the package over 400 lines of code, no function over
100 of its own (CONTRIBUTING.md). A line of code holds a token that is neither a comment nor part
of a docstring; a function's own lines leave out the functions and classes nested in it, which
are counted apart."""

from __future__ import annotations

import ast
import io
import tokenize
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "plugins" / "whitted"
MAX_FILE_LINES = 400
MAX_FUNCTION_LINES = 100
SCOPES = (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)
LAYOUT = (tokenize.COMMENT, tokenize.NL, tokenize.NEWLINE, tokenize.INDENT, tokenize.DEDENT, tokenize.ENDMARKER)


def code_lines(source: str) -> set[int]:
    """The numbers of the lines of code of ``source``."""
    docstrings = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, (ast.Module, *SCOPES)) and node.body:
            first = node.body[0]
            if isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant):
                if isinstance(first.value.value, str):
                    docstrings.update(range(first.lineno, first.end_lineno + 1))
    lines = set()
    for token in tokenize.generate_tokens(io.StringIO(source).readline):
        if token.type not in LAYOUT:
            lines.update(n for n in range(token.start[0], token.end[0] + 1) if n not in docstrings)
    return lines


def own_lines(function, lines: set[int]) -> int:
    """Lines of code of ``function`` outside the functions and classes nested in it."""
    nested = set()
    for node in ast.walk(function):
        if node is not function and isinstance(node, SCOPES):
            nested.update(range(node.lineno - len(node.decorator_list), node.end_lineno + 1))
    return sum(1 for n in lines if function.lineno <= n <= function.end_lineno and n not in nested)


def test_the_counter_counts_code_not_comments_docstrings_or_nested_functions():
    source = '"""doc\nmore"""\n\n# a comment\ndef f():\n    """doc"""\n    x = 1  # note\n\n    def g():\n        return x\n    return g\n'
    lines = code_lines(source)
    assert sorted(lines) == [5, 7, 9, 10, 11]
    function = ast.parse(source).body[1]
    assert own_lines(function, lines) == 3  # def f, x = 1, return g


@pytest.mark.parametrize("path", sorted(PACKAGE.rglob("*.py")), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_no_module_or_function_is_too_long_to_read(path):
    source = path.read_text()
    lines = code_lines(source)
    assert len(lines) <= MAX_FILE_LINES, f"{len(lines)} lines of code"
    long = {
        node.name: own
        for node in ast.walk(ast.parse(source))
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef))
        and (own := own_lines(node, lines)) > MAX_FUNCTION_LINES
    }
    assert not long, long
