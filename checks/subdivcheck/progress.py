"""Progress of a long stage on stderr: claims done of total per paper.

On a terminal one line is redrawn in place (a bar per paper); elsewhere (a CI log, a pipe) a
plain line is printed at most every ``interval`` seconds and once at the end. Progress is never
part of a result: it goes to stderr only.
"""
from __future__ import annotations

import sys
import time
from typing import TextIO

BAR = 20


class Progress:
    """Count finished items per group (``done(group)``); ``close()`` ends the display."""

    def __init__(self, stage: str, totals: dict[str, int], stream: TextIO | None = None,
                 interval: float = 10.0, enabled: bool = True):
        self.stage, self.totals, self.interval, self.enabled = stage, totals, interval, enabled
        self.stream = stream if stream is not None else sys.stderr
        self.counts = {group: 0 for group in totals}
        self.terminal = self.stream.isatty()
        self.last = time.monotonic()

    def line(self) -> str:
        def part(group: str) -> str:
            done, total = self.counts[group], self.totals[group]
            if not self.terminal:
                return f"{group} {done}/{total}"
            filled = BAR * done // max(total, 1)
            return f"{group} [{'#' * filled}{'.' * (BAR - filled)}] {done}/{total}"
        return f"{self.stage}: " + ", ".join(part(group) for group in self.totals)

    def done(self, group: str) -> None:
        self.counts[group] += 1
        if not self.enabled:
            return
        now = time.monotonic()
        if self.terminal:
            self.stream.write("\r" + self.line())
            self.stream.flush()
        elif now - self.last >= self.interval:
            self.stream.write(self.line() + "\n")
            self.stream.flush()
            self.last = now

    def close(self) -> None:
        """Clear the redrawn line (the caller prints the summary line)."""
        if self.enabled and self.terminal:
            self.stream.write("\r" + " " * len(self.line()) + "\r")
            self.stream.flush()
