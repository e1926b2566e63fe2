"""What the user sees on the terminal: warnings, details, progress bars and the summary table.

Errors and warnings are single plain lines on stderr; progress bars (rich) go to stderr and
vanish when done; the summary table goes to stdout. ``--quiet`` leaves only warnings and
errors, ``--verbose`` adds the runner's cache decisions and timings.
"""

from __future__ import annotations

import sys
from collections.abc import Iterator, Sequence
from contextlib import contextmanager

from pipeline.runner import ProgressFn

# rich (0.04 s) is imported where a bar or the table is drawn: not at all by a --quiet run.


class ConsoleReporter:
    """Terminal output of one run.

    Parameters
    ----------
    quiet : bool
        No progress bars, no summary, no details.
    verbose : bool
        Also print details (cache hits, timings).
    """

    def __init__(self, *, quiet: bool = False, verbose: bool = False) -> None:
        self.quiet = quiet
        self.verbose = verbose and not quiet

    def warn(self, message: str) -> None:
        """Print ``warning: <message>`` on stderr (even with ``--quiet``)."""
        print(f"warning: {message}", file=sys.stderr, flush=True)

    def info(self, message: str) -> None:
        """Print a line on stderr unless quiet."""
        if not self.quiet:
            print(message, file=sys.stderr, flush=True)

    def detail(self, message: str) -> None:
        """Print a line on stderr with ``--verbose`` only."""
        if self.verbose:
            print(message, file=sys.stderr, flush=True)

    @contextmanager
    def progress(self, label: str) -> Iterator[ProgressFn]:
        """Show a transient progress bar for one stage; yields its ``(done, total)`` callback.

        Only on a terminal: in logs and pipes a bar is noise.
        """
        if self.quiet:
            yield lambda done, total: None
            return
        from rich.console import Console

        console = Console(file=sys.stderr)
        if not console.is_terminal:
            yield lambda done, total: None
            return
        from rich.progress import (
            BarColumn,
            Progress,
            TaskProgressColumn,
            TextColumn,
            TimeElapsedColumn,
        )
        columns = (
            TextColumn("{task.description:<10}"),
            BarColumn(),
            TaskProgressColumn(),
            TimeElapsedColumn(),
        )
        with Progress(*columns, console=console, transient=True) as bar:
            task = bar.add_task(label, total=None)

            def update(done: float, total: float) -> None:
                bar.update(task, completed=done, total=total)

            yield update

    def table(self, title: str, rows: Sequence[tuple[str, str]]) -> None:
        """Print a two-column table on stdout unless quiet."""
        if self.quiet:
            return
        from rich.console import Console
        from rich.table import Table
        from rich.text import Text

        table = Table(title=title, show_header=False, title_justify="left")
        table.add_column("quantity", style="bold")
        table.add_column("value", overflow="fold")
        for label, value in rows:
            table.add_row(Text(label), Text(value))
        Console(file=sys.stdout, width=max(100, Console().width), highlight=False).print(table)
