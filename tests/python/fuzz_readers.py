"""Property-based fuzzing (hypothesis) of oqtools' CSV and JSON readers.

Targets (what scripts/fuzz.sh calls `summarize` and `perf-track`):
- summarize: a run folder (frames.csv, run.json) read by oqtools.runs, the reader that every
  command shares (sweep, thesis, tradeoff, perf check and record), then summarized and printed in
  every format by `oqtools summarize`;
- perf-track: the counters baseline of `oqtools perf gate` (read, compared with the committed
  one, printed), and the JSON-lines history of `oqtools perf record`/`export`/`html`.
The inputs are mutations of a real run (tests/python/data/fuzz_run, 2 frames of the default room
at 32x24: `oqbench run configs/default.toml --set render.width=32 --set render.height=24
--set camera.frames=2 --set 'run.methods=["oq","embree-packet16"]'`) and of the committed
baseline: cells replaced by odd numbers and text, rows dropped, doubled or cut, bytes inserted,
JSON values replaced by any JSON, or raw bytes.
The property: the command's main() returns 0, or returns 2 after one line "oqtools <command>:
error: ..." on stderr. Any exception, or another exit status, is a bug.

  python tests/python/fuzz_readers.py TARGET SECONDS [--report FILE]
runs batches of examples (a fresh seed each) until SECONDS have passed and prints the count;
tests/python/test_fuzz_readers.py runs each target briefly as part of the test suite.
"""
from __future__ import annotations

import argparse
import contextlib
import csv
import io
import json
import pathlib
import random
import sys
import tempfile
import time
import traceback

from hypothesis import HealthCheck, Phase, given, settings, strategies as st

from oqtools import perf, summarize
from oqtools.common import ToolError
from oqtools.perf import gate, history

ROOT = pathlib.Path(__file__).resolve().parents[2]

TEMPLATE = pathlib.Path(__file__).resolve().parent / "data" / "fuzz_run"
FRAMES = (TEMPLATE / "frames.csv").read_text()
RUN_JSON = json.loads((TEMPLATE / "run.json").read_text())
BASELINE = (ROOT / "results" / "ci" / "counters.csv").read_text().splitlines(keepends=True)[:24]

SPECIAL = ["", "0", "-0", "1", "-1", "inf", "-inf", "nan", "NaN", "1e309", "-1e309", "9" * 30, "1.5", "0x10",
           "  3", "3 ", "true", "null", "\u00e9", "\x00", "\"", ",", "\r\n", "oq", "primary", "frame"]
cell = st.one_of(st.sampled_from(SPECIAL), st.text(max_size=10), st.integers().map(str),
                 st.floats().map(repr))
json_value = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=12),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner, max_size=4),
    max_leaves=12)
raw = st.binary(max_size=200)

EXAMPLES = 0  # examples run in this process


def mutate_csv(data: st.DataObject, text: str) -> bytes:
    """A CSV text with some cells, rows or bytes changed."""
    rows = list(csv.reader(io.StringIO(text)))
    for _ in range(data.draw(st.integers(0, 6), label="edits")):
        op = data.draw(st.sampled_from(["cell", "cell", "cell", "drop", "dup", "short", "long", "header"]))
        if not rows:
            break
        r = data.draw(st.integers(0, len(rows) - 1))
        if op == "cell" and rows[r]:
            rows[r][data.draw(st.integers(0, len(rows[r]) - 1))] = data.draw(cell)
        elif op == "drop":
            del rows[r]
        elif op == "dup":
            rows.insert(r, list(rows[r]))
        elif op == "short" and rows[r]:
            rows[r] = rows[r][: data.draw(st.integers(0, len(rows[r]) - 1))]
        elif op == "long":
            rows[r] = rows[r] + [data.draw(cell)]
        elif op == "header" and rows[0]:
            rows[0][data.draw(st.integers(0, len(rows[0]) - 1))] = data.draw(cell)
    out = io.StringIO()
    if data.draw(st.booleans(), label="quoted"):
        csv.writer(out, lineterminator="\n").writerows(rows)
    else:
        out.write("".join(",".join(r) + "\n" for r in rows))
    b = out.getvalue().encode("utf-8", "surrogatepass")
    if data.draw(st.integers(0, 4)) == 0:
        at = data.draw(st.integers(0, len(b)))
        b = b[:at] + data.draw(raw) + b[at:]
    if data.draw(st.integers(0, 4)) == 0:
        b = b[: data.draw(st.integers(0, len(b)))]
    return b


def mutate_json(data: st.DataObject, doc) -> bytes:
    """The document with some values replaced, keys removed, or raw bytes instead."""
    if data.draw(st.integers(0, 15)) == 0:
        return data.draw(raw)
    doc = json.loads(json.dumps(doc))
    for _ in range(data.draw(st.integers(0, 4), label="edits")):
        parent, key = None, None
        node = doc
        for _depth in range(data.draw(st.integers(0, 5))):
            if isinstance(node, dict) and node:
                k = data.draw(st.sampled_from(sorted(node)))
            elif isinstance(node, list) and node:
                k = data.draw(st.integers(0, len(node) - 1))
            else:
                break
            parent, key, node = node, k, node[k]
        if parent is None:
            doc = data.draw(json_value) if data.draw(st.integers(0, 9)) == 0 else doc
        elif data.draw(st.booleans()) and isinstance(parent, dict):
            del parent[key]
        else:
            parent[key] = data.draw(json_value)
    return json.dumps(doc).encode()


def expect_clean(name: str, run) -> None:
    """run() must return 0, or 2 with one '<name>: error: ...' line on stderr."""
    global EXAMPLES
    EXAMPLES += 1
    err, out = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        status = run()
    lines = err.getvalue().rstrip("\n").split("\n")
    if status == 2:
        assert len(lines) == 1 and lines[0].startswith(f"{name}: error: "), err.getvalue()
    else:
        assert status == 0, (status, err.getvalue())


def summarize_case(data: st.DataObject) -> None:
    with tempfile.TemporaryDirectory() as d:
        run = pathlib.Path(d)
        (run / "frames.csv").write_bytes(mutate_csv(data, FRAMES))
        if data.draw(st.integers(0, 9)):
            (run / "run.json").write_bytes(mutate_json(data, RUN_JSON))
        fmt = data.draw(st.sampled_from(["text", "markdown", "csv"]))
        skip = data.draw(st.sampled_from(["0", "1", "5"]))
        expect_clean("oqtools summarize", lambda: summarize.main([str(run), "--format", fmt, "--skip-frames", skip]))


def history_template() -> dict:
    with tempfile.TemporaryDirectory() as d:
        run = pathlib.Path(d)
        (run / "frames.csv").write_text(FRAMES)
        (run / "run.json").write_text(json.dumps(RUN_JSON))
        return history.history_entry(str(run), None, None, 0)


HISTORY = history_template()


def perf_track_case(data: st.DataObject) -> None:
    with tempfile.TemporaryDirectory() as d:
        work = pathlib.Path(d)
        if data.draw(st.booleans(), label="baseline"):
            old = work / "old.csv"
            new = work / "new.csv"
            old.write_text("".join(BASELINE))
            new.write_bytes(mutate_csv(data, "".join(BASELINE)))
            a, b = (old, new) if data.draw(st.booleans()) else (new, old)

            def gate_compare() -> int:
                try:
                    moved = gate.diff_rows(gate.read_rows(a), gate.read_rows(b))
                    print(gate.moved_table(moved))
                except ToolError as e:
                    print(f"oqtools perf gate: error: {e}", file=sys.stderr)
                    return 2
                return 0

            expect_clean("oqtools perf gate", gate_compare)
        else:
            history = work / "history.jsonl"
            lines = [mutate_json(data, HISTORY) for _ in range(data.draw(st.integers(1, 3)))]
            history.write_bytes(b"\n".join(lines) + b"\n")
            sub = data.draw(st.sampled_from(["gbench", "bencher", "gab", "html"]))
            argv = (["html", "--history", str(history), "--out", str(work / "html")] if sub == "html" else
                    ["export", "--history", str(history), "--format", sub, "--out", str(work / "x.json")])
            expect_clean(f"oqtools perf {argv[0]}", lambda: perf.main(argv))


TARGETS = {"summarize": summarize_case, "perf-track": perf_track_case}


def property_for(target: str, examples: int, seed: int | None = None):
    """The target's property as a hypothesis test of `examples` examples (generation and
    shrinking only: the example database stays off, so runs do not depend on earlier ones)."""
    case = TARGETS[target]
    test = settings(max_examples=examples, deadline=None, database=None, phases=[Phase.generate, Phase.shrink],
                    suppress_health_check=list(HealthCheck), derandomize=seed is None)(given(st.data())(case))
    if seed is not None:
        from hypothesis import seed as with_seed
        test = with_seed(seed)(test)
    return test


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("target", choices=sorted(TARGETS))
    p.add_argument("seconds", type=int)
    p.add_argument("--batch", type=int, help="examples per hypothesis run (default 200 for runs under a minute, "
                                             "else 2000)")
    p.add_argument("--report", metavar="FILE", help="also write the last line here")
    p.add_argument("--seed", type=int, help="seed of the batches' seeds: the same examples every time")
    args = p.parse_args(argv)
    batch = args.batch or (200 if args.seconds < 60 or args.seed is not None else 2000)
    start = time.monotonic()
    rng = random.Random(args.seed)
    batches = 0
    try:
        while time.monotonic() - start < args.seconds:
            property_for(args.target, batch, rng.getrandbits(64))()
            batches += 1
    except Exception as e:  # a falsified property: hypothesis has printed the shrunk example
        traceback.print_exc()
        line = f"fuzz.sh: {args.target}: FOUND a failure after {EXAMPLES} examples: {type(e).__name__}: {e}"
        print(line, file=sys.stderr)
        if args.report:
            pathlib.Path(args.report).write_text(line + "\n")
        return 1
    line = (f"fuzz.sh: {args.target}: {EXAMPLES} examples in {time.monotonic() - start:.0f} s "
            f"({batches} hypothesis runs), nothing found")
    print(line)
    if args.report:
        pathlib.Path(args.report).write_text(line + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
