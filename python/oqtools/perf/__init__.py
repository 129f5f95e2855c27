"""Performance tracking (`oqtools perf`), one command group over four modules:

    oqtools perf gate     the exact work-counters gate against results/ci/counters.csv (CI)   gate
    oqtools perf time     timing samples and verdicts against a baseline of samples            timing
    oqtools perf record   a run's figures appended to a JSON-lines history                     history
    oqtools perf export   the history's latest revision for Google Benchmark, Bencher, gab     history
    oqtools perf html     a static dashboard of the history                                     history
    oqtools perf check    a run's MRays/s and agreements against a committed baseline CSV       check

Each module reads run folders through runs and shares common's formatting; none imports another.
See docs/performance-tracking.md.
"""
from __future__ import annotations

import argparse

from ..common import run_command
from . import check, gate, history, timing


def main(argv: list[str] | None = None, prog: str = "oqtools perf") -> int:
    parser = argparse.ArgumentParser(
        prog=prog, description="Performance tracking: an exact gate on the work counters, timing verdicts "
                               "that survive a shared machine, a history across commits, exports for the common "
                               "trackers, a dashboard, and a run against a committed baseline.")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    gate.add_parser(sub)
    timing.add_parser(sub)
    history.add_parsers(sub)
    check.add_parser(sub)
    args = parser.parse_args(argv)
    return run_command(args.prog, lambda: args.func(args))
