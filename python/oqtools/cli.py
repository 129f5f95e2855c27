"""The console entry, `oqtools COMMAND [ARGS...]`: one subcommand per module, each imported only
when it runs (so that the standard-library commands start without the plotting packages).
`oqtools COMMAND --help` gives a command's options."""
from __future__ import annotations

import argparse
import importlib
import sys

# command -> (module, what it does)
COMMANDS = {
    "summarize": ("oqtools.summarize", "what runs measured: a table per scene x method x ray type x bounce"),
    "sweep": ("oqtools.sweep", "run oqbench over a parameter grid, resumably, here or as a Slurm job array"),
    "thesis": ("oqtools.thesis", "the thesis's Tables 6.1/6.2 and Figures 6.1-6.6 from sweeps, in one command"),
    "tradeoff": ("oqtools.tradeoff", "the speed/accuracy trade of a sweep: Pareto plot, front, error budgets"),
    "perf": ("oqtools.perf", "performance tracking: counters gate, timing verdicts, history, exports, "
                             "dashboard, baseline check"),
    "plot": ("oqtools.plot", "figures of a sweep (thesis Figures 6.2/6.4) or of one run"),
    "images": ("oqtools.images", "a perceptual error of a run's images: NVIDIA's FLIP"),
    "embree-overhead": ("oqtools.embree_overhead", "the harness's embree-packet16 against the bare Embree loop"),
}


def parser() -> argparse.ArgumentParser:
    """The top level, for its help and its errors: the commands and what each does."""
    p = argparse.ArgumentParser(prog="oqtools", description="oqbench's analysis and workflow tools. "
                                "`oqtools COMMAND --help` gives a command's options.")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, (_, help_text) in COMMANDS.items():
        sub.add_parser(name, help=help_text, add_help=False)
    return p


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv and argv[0] in COMMANDS:
        module = importlib.import_module(COMMANDS[argv[0]][0])
        return module.main(argv[1:], prog=f"oqtools {argv[0]}")
    parser().parse_args(argv[:1])  # --help (exit 0), or a missing or unknown command (exit 2)
    return 2
