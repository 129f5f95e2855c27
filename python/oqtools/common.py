"""What every part of the package shares: where the checkout and its oqbench are, the one error
that becomes a one-line message with exit status 2, text and table formatting, atomic writes, and
the optional plotting and image packages. Python 3.11's standard library only; imports nothing of
the package (the bottom layer)."""
from __future__ import annotations

import contextlib
import datetime
import importlib
import math
import os
import pathlib
import re
import subprocess
import sys
import typing

# python/oqtools/common.py: the checkout is two folders up (the package runs from it, installed
# editable by scripts/bootstrap.sh).
ROOT = pathlib.Path(__file__).resolve().parents[2]
REQUIREMENTS = ROOT / "python" / "requirements.txt"


class ToolError(Exception):
    """Bad input or an unusable environment: the command prints `<prog>: error: <message>` (one
    line) and exits with status 2."""


class InputError(ToolError):
    """A run folder or one of its files (frames.csv, run.json, a baseline, a history) is missing
    or malformed."""


def default_oqbench() -> str:
    """$OQBENCH_BIN, else the release build of this checkout."""
    return os.environ.get("OQBENCH_BIN") or str(ROOT / "build" / "release" / "oqbench")


def scenes_dir(arg: str | None) -> pathlib.Path:
    """Where oqbench looks "scenes:" paths up: --scenes, $OQBENCH_SCENES, else ../shared/scenes
    beside the checkout."""
    return pathlib.Path(arg or os.environ.get("OQBENCH_SCENES") or ROOT.parent / "shared" / "scenes")


def check_oqbench(oqbench: str) -> None:
    """ToolError unless `oqbench` is an executable file."""
    if not (os.path.isfile(oqbench) and os.access(oqbench, os.X_OK)):
        raise ToolError(f"{oqbench}: oqbench not found or not executable (build it, or give --oqbench PATH)")


def run_oqbench(oqbench: str, args: list[str], out: pathlib.Path, env: dict | None = None) -> None:
    """`oqbench ARGS --out OUT --quiet`, its output captured; ToolError naming the command and
    oqbench's last line when it cannot start or fails."""
    cmd = [oqbench, *args, "--out", str(out), "--quiet"]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, stdin=subprocess.DEVNULL, env=env)
    except OSError as e:
        raise ToolError(f"cannot run oqbench {oqbench}: {e.strerror} (build it: scripts/bootstrap.sh, "
                        "or name it with --oqbench)") from None
    if p.returncode != 0:
        last = (p.stderr.strip().splitlines() or ["(no output)"])[-1]
        raise ToolError(f"oqbench exited {p.returncode}: {last} (command: {' '.join(cmd)})")


def oqtools_command() -> list[str]:
    """How a child process runs this package's console entry: the `oqtools` script beside this
    Python (a virtual environment's bin/), else `python -m oqtools`."""
    script = pathlib.Path(sys.executable).with_name("oqtools")
    return [str(script)] if script.is_file() else [sys.executable, "-m", "oqtools"]


def run_command(prog: str, body: typing.Callable[[], int]) -> int:
    """body()'s exit status; a ToolError is printed as one line `<prog>: error: ...` and gives 2.
    A reader that closed the pipe early (`oqtools ... | head`) ends the command quietly with 141,
    the status of a process killed by SIGPIPE, instead of a traceback."""
    try:
        return body()
    except ToolError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # no second error at exit's flush
        return 141


def require(name: str, error: type[ToolError] = ToolError):
    """The module `name` (a package of python/requirements.txt), or `error` saying how to install it."""
    try:
        return importlib.import_module(name)
    except ImportError as e:
        raise error(f"{e.name} is missing: pip install -r {REQUIREMENTS}") from None


def pyplot():
    """matplotlib.pyplot, drawing into files only (the Agg backend)."""
    require("matplotlib").use("Agg")
    return require("matplotlib.pyplot")


def utc_now() -> str:
    return datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")


@contextlib.contextmanager
def atomic_write(path: pathlib.Path, newline: str | None = None):
    """A text file opened for writing at PATH.tmp and renamed onto PATH when the block ends
    without an error: a process killed mid-write leaves the previous file."""
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w", newline=newline) as f:
        yield f
    os.replace(tmp, path)


def safe_name(text: str) -> str:
    """`text` as a folder name: runs of characters other than letters, digits and `.+-` become `_`."""
    return re.sub(r"[^A-Za-z0-9.+-]+", "_", text).strip("_") or "_"


def obj(value) -> dict:
    """`value` if it is a JSON object, else {} (run.json's optional parts, as written by any version)."""
    return value if isinstance(value, dict) else {}


def read_text(path: pathlib.Path) -> str:
    """A CSV or JSON-lines file's text; InputError naming the file and line when it is not UTF-8 or
    holds a NUL byte, which the csv and json modules would pass on or fail on without saying where."""
    data = path.read_bytes()
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        line = data.count(b"\n", 0, e.start) + 1
        raise InputError(f"{path}:{line}: not UTF-8 text (byte {e.start})") from None
    if "\0" in text:
        raise InputError(f"{path}:{text.count(chr(10), 0, text.index(chr(0))) + 1}: a NUL byte")
    return text


def agreement(rec: dict) -> float | None:
    """The minimum agreement with the ground truth that fits the ray type of a summary record
    (min_hit_agreement, min_shadow_agreement): occlusion for shadow and AO rays, hits for the others."""
    if rec["ray_type"] in ("shadow", "ao") or rec.get("min_hit_agreement") is None:
        return rec.get("min_shadow_agreement")
    return rec["min_hit_agreement"]


# ---------------------------------------------------------------------------------------------
# Numbers and tables as text


# kind -> format of a finite number (fmt_value)
VALUE_FORMATS = {"ms": "{:.3f}", "rate": "{:.2f}", "ratio": "{:.2f}x", "db": "{:.1f}", "per_ray": "{:.1f}",
                 "count": "{:,.0f}", "int": "{:,.0f}"}


def fmt_value(value, kind: str) -> str:
    """kind: ms, rate, ratio, agree, db, count, per_ray, int, text. None is "-"."""
    if value is None:
        return "-"
    if kind == "text":
        return str(value)
    if isinstance(value, float) and math.isinf(value):
        return "inf"
    if isinstance(value, float) and math.isnan(value):
        return "nan"
    if kind == "agree":
        # Rounded down, so that a single disagreeing ray in a million never shows as 1.000000.
        return f"{math.floor(value * 1e6) / 1e6:.6f}"
    return VALUE_FORMATS[kind].format(value) if kind in VALUE_FORMATS else str(value)


def csv_cell(value) -> str:
    """A CSV cell: empty for None, floats with 10 significant digits."""
    if value is None:
        return ""
    if isinstance(value, float):
        return f"{value:.10g}"
    return str(value)


def text_table(headers: list[str], aligns: list[str], rows: list[list[str]]) -> str:
    """Columns padded to their widest cell; aligns: "<" (left) or ">" (right) per column."""
    widths = [max([len(h)] + [len(r[i]) for r in rows]) for i, h in enumerate(headers)]

    def line(cells):
        parts = [c.ljust(w) if a == "<" else c.rjust(w) for c, w, a in zip(cells, widths, aligns)]
        return "  ".join(parts).rstrip()
    return "\n".join([line(headers), line(["-" * w for w in widths])] + [line(r) for r in rows])


def markdown_table(headers: list[str], aligns: list[str], rows: list[list[str]]) -> str:
    """A Markdown table (| escaped in the cells), right-aligned where aligns says ">"."""
    def esc(s):
        return s.replace("|", "\\|")
    out = ["| " + " | ".join(esc(h) for h in headers) + " |",
           "|" + "|".join("---:" if a == ">" else ":---" for a in aligns) + "|"]
    out += ["| " + " | ".join(esc(c) for c in r) + " |" for r in rows]
    return "\n".join(out)
