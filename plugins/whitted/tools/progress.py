"""Progress of a long command on stderr: a bar on a terminal (tqdm), plain lines in a log.

A log that is not a terminal gets one line a step, ``whitted: study 3/35 (2.1 s): aa = 2``,
never a carriage return (with ``min_seconds``: only for steps that took at least that long, so
that a quick command says nothing but its result); a terminal gets tqdm's bar.
``Progress(total, ..., enabled=False)`` shows nothing (library use, tests).
"""

from __future__ import annotations

import re
import sys
import time

# The line a log gets for a step (``Progress.step``): whether it comes depends on how long the
# step took, so a reader of the log (a test) sets such lines apart by this pattern
LINE = "whitted: {task} {done}/{total} ({seconds:.1f} s): {label}"
LINE_PATTERN = re.compile(r"whitted: [a-z]+ \d+/\d+ \(\d+\.\d s\): ")


class Progress:
    """Steps of a task: ``step(label)`` after each; ``close()`` (or ``with``) at the end."""

    def __init__(self, total: int, task: str, stream=None, enabled: bool = True, min_seconds: float = 0.0):
        self.total, self.task, self.done = total, task, 0
        self.stream = stream if stream is not None else sys.stderr
        self.enabled, self.min_seconds = enabled, min_seconds
        self.start = self.last = time.perf_counter()
        self.bar = None
        if enabled and _is_terminal(self.stream):
            from tqdm import tqdm

            self.bar = tqdm(
                total=total,
                desc=task,
                file=self.stream,
                leave=False,
                bar_format="{desc} {bar} {n_fmt}/{total_fmt} [{elapsed}] {postfix}",
            )

    def show(self, label: str) -> None:
        """What is being done now (a terminal's bar shows it; a log waits for the step)."""
        if self.bar is not None:
            self.bar.set_postfix_str(label)

    def step(self, label: str, count: bool = True) -> None:
        """A step done (``count`` False: progress within one, such as a strip of a render)."""
        self.done += int(count)
        if self.bar is not None:
            self.bar.set_postfix_str(label, refresh=not count)
            if count:
                self.bar.update(1)
        elif self.enabled:
            now = time.perf_counter()
            if now - self.last >= self.min_seconds:
                print(
                    LINE.format(
                        task=self.task, done=self.done, total=self.total, seconds=now - self.start, label=label
                    ),
                    file=self.stream,
                    flush=True,
                )
            self.last = now

    def write(self, text: str) -> None:
        """A result line on stdout (above the bar on a terminal)."""
        if self.bar is not None:
            self.bar.write(text, file=sys.stdout)
        else:
            print(text, flush=True)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None

    def __enter__(self):
        return self

    def __exit__(self, *exc_info):
        self.close()
        return False


def is_progress_line(line: str) -> bool:
    """Whether ``line`` is one that ``Progress.step`` writes to a log."""
    return LINE_PATTERN.match(line) is not None


def _is_terminal(stream) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False
