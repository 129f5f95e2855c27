"""scripts/perf_track.py: the exact counters gate (on the real oqbench and on synthetic rows), the
timing verdicts (on synthetic samples only: timing stays out of the unit tests), the history, the
three exports, and the dashboard in a real browser (headless Chromium, when it and matplotlib are
installed)."""
import csv
import json
import pathlib
import random
import shutil
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCRIPTS = ROOT / "scripts"
sys.path.insert(0, str(SCRIPTS))

import perf_track  # noqa: E402


def script(*args, timeout=600):
    return subprocess.run([sys.executable, str(SCRIPTS / "perf_track.py"), *map(str, args)], capture_output=True,
                          text=True, timeout=timeout)


# ---- the gate ------------------------------------------------------------------------------------

def row(case="c", method="oq", ray_type="primary", bounce="0", frame="0", **values):
    r = {c: "" for c in perf_track.COLUMNS}
    r.update(case=case, method=method, ray_type=ray_type, bounce=bounce, frame=frame, rays="100", hits="90",
             queries="50", box_tests="1000", hit_agreement="1")
    r.update(values)
    return r


def test_diff_rows_reports_what_moved():
    old = [row(), row(frame="1"), row(method="truth", queries=""), row(case="gone")]
    new = [row(queries="75"), row(frame="1", hit_agreement="0.999"), row(method="truth", queries=""),
           row(frame="2")]
    moved = perf_track.diff_rows(old, new)
    by = {(m["key"], m["column"]): m for m in moved}
    q = by[(("c", "oq", "primary", "0", "0"), "queries")]
    assert (q["old"], q["new"], q["ratio"]) == ("50", "75", "1.5")
    assert by[(("c", "oq", "primary", "0", "1"), "hit_agreement")]["new"] == "0.999"
    assert by[(("gone", "oq", "primary", "0", "0"), "(row)")]["new"] == "absent"
    assert by[(("c", "oq", "primary", "0", "2"), "(row)")]["old"] == "absent"
    assert len(moved) == 4
    # Equal rows move nothing; a skipped case's rows are not compared.
    assert perf_track.diff_rows(old, old) == []
    assert perf_track.diff_rows(old, old[:3], skipped=["gone"]) == []
    table = perf_track.moved_table(moved)
    assert "queries" in table and "1.5" in table and "new/old" in table.splitlines()[0]


def test_gate_passes_on_the_committed_baseline_and_fails_on_a_changed_counter(tmp_path, oqbench):
    base = ROOT / "results" / "ci" / "counters.csv"
    p = script("gate", "--oqbench", oqbench)
    assert p.returncode == 0, p.stdout + p.stderr
    assert p.stdout.startswith("ok: ")
    # One counter of the baseline changed: the gate fails and names it, old and new.
    rows = list(csv.DictReader(open(base)))
    i = next(k for k, r in enumerate(rows) if r["method"] == "oq" and r["ray_type"] == "shadow" and r["queries"])
    rows[i]["queries"] = str(int(rows[i]["queries"]) + 1)
    doctored = tmp_path / "counters.csv"
    with open(doctored, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=perf_track.COLUMNS, lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    p = script("gate", "--oqbench", oqbench, "--baseline", doctored)
    assert p.returncode == 1, p.stdout
    assert "FAIL: the work moved in 1 place(s)" in p.stdout and "queries" in p.stdout
    assert f"{rows[i]['queries']}" in p.stdout and "--update" in p.stdout
    # --update rewrites it equal to the committed one; without the real scenes it refuses, since
    # the baseline would lose their cases.
    p = script("gate", "--oqbench", oqbench, "--baseline", doctored, "--update")
    if (perf_track.scenes_dir(None) / "sibenik" / "sibenik.obj").is_file():
        # Equal as the gate compares: Embree's agreement columns follow its ISA and the CPU
        # (perf_track.EMBREE_TIE_COLUMNS), so on another machine they may differ within tolerance.
        assert p.returncode == 0
        assert perf_track.diff_rows(perf_track.read_rows(base), perf_track.read_rows(doctored)) == []
    else:
        assert p.returncode == 2 and "refusing to write a baseline without" in p.stderr


def test_gate_bad_input(tmp_path, oqbench):
    p = script("gate", "--oqbench", oqbench, "--baseline", tmp_path / "none.csv")
    assert p.returncode == 2 and "no such baseline" in p.stderr
    p = script("gate", "--oqbench", tmp_path / "no-oqbench", "--baseline", tmp_path / "x.csv")
    assert p.returncode == 2 and p.stderr.startswith("perf_track.py: error:")


# ---- timing verdicts (synthetic samples) --------------------------------------------------------

def noisy(center, spread, n, seed):
    rng = random.Random(seed)
    return [center * (1 + rng.uniform(-spread, spread)) for _ in range(n)]


def test_verdicts_on_synthetic_samples():
    base = noisy(10.0, 0.02, 9, 1)
    assert perf_track.verdict(base, noisy(10.0, 0.02, 9, 2), 0.05)[0] == "no change"
    assert perf_track.verdict(base, noisy(13.0, 0.02, 9, 3), 0.05)[0] == "regression"
    assert perf_track.verdict(base, noisy(7.0, 0.02, 9, 4), 0.05)[0] == "improvement"
    # Wide spread: nothing can be said at a 5% threshold.
    assert perf_track.verdict(noisy(10.0, 0.5, 5, 5), noisy(10.5, 0.5, 5, 6), 0.05)[0] == "too noisy"
    # A change smaller than the threshold is "no change" once the interval is tight enough, even
    # when it is surely there; one beyond it but not surely there is "too noisy", and so is a small
    # change measured too loosely to have seen one of the threshold.
    name, r, lo, hi = perf_track.verdict(base, noisy(10.2, 0.01, 9, 7), 0.05)
    assert name == "no change" and lo < r < hi and lo > 1.0
    assert perf_track.verdict(noisy(10.0, 0.3, 5, 8), noisy(10.8, 0.3, 5, 9), 0.05)[0] == "too noisy"
    wide = perf_track.verdict(noisy(10.0, 0.2, 7, 10), noisy(10.1, 0.2, 7, 11), 0.05)
    assert wide[0] == "too noisy" and wide[3] - wide[2] > 0.10
    # Too few samples.
    assert perf_track.verdict([1.0, 1.1], [1.0, 1.2, 1.3], 0.05)[0] == "too noisy"
    # The interval is reproducible (fixed seed).
    assert perf_track.bootstrap_ratio(base, base[::-1]) == perf_track.bootstrap_ratio(base, base[::-1])


def test_robust_spread():
    assert perf_track.mad([1.0, 2.0, 3.0, 4.0, 100.0]) == 1.0


# ---- history and exports ------------------------------------------------------------------------

@pytest.fixture(scope="module")
def history(oqbench, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("history")
    hist = tmp / "history.jsonl"
    for i, frames in enumerate((2, 3)):
        out = tmp / f"run{i}"
        p = subprocess.run([str(oqbench), "--out", str(out), "--quiet", "--set", "render.width=48",
                            "--set", "render.height=36", "--set", "scene.object_triangles=2000",
                            "--set", f"camera.frames={frames}", "--set", 'run.methods=["oq","embree-packet16","truth"]',
                            "--set", 'run.ray_types=["primary","shadow"]'], capture_output=True, text=True)
        assert p.returncode == 0, p.stderr
        p = script("record", out, "--history", hist, "--case", "room", "--machine", f"m{i}")
        assert p.returncode == 0, p.stderr
    return hist, tmp


def test_record_appends_one_line_per_commit_machine_case(history):
    hist, tmp = history
    lines = [json.loads(x) for x in hist.read_text().splitlines()]
    assert [e["machine"] for e in lines] == ["m0", "m1"]
    e = lines[-1]
    for k in ("revision", "date_utc", "machine", "gl_renderer", "case", "run", "figures"):
        assert e[k] != "", k
    assert len(e["revision"]) == 40 and e["gl_renderer"].startswith("llvmpipe")
    oq = next(f for f in e["figures"] if f["method"] == "oq" and f["ray_type"] == "primary")
    assert oq["counters"]["queries"] > 0 and oq["cast_ms_median"] > 0 and oq["min_hit_agreement"] == 1.0
    # Recording the same commit x machine x case again replaces its line.
    p = script("record", tmp / "run1", "--history", hist, "--case", "room", "--machine", "m1")
    assert p.returncode == 0 and len(hist.read_text().splitlines()) == 2
    p = script("record", tmp / "nope", "--history", hist)
    assert p.returncode == 2 and "nope" in p.stderr


def test_exports_load_with_the_fields_their_readers_use(history, tmp_path):
    hist, _ = history
    docs = {}
    for fmt in ("gbench", "bencher", "gab"):
        out = tmp_path / f"{fmt}.json"
        p = script("export", "--history", hist, "--format", fmt, "--out", out)
        assert p.returncode == 0, p.stderr
        docs[fmt] = json.loads(out.read_text())
    g = docs["gbench"]
    assert {"caches", "date", "host_name", "num_cpus"} <= set(g["context"])
    assert isinstance(g["context"]["caches"], list)
    times = [b for b in g["benchmarks"] if b["time_unit"] == "ms"]
    assert times and all({"name", "real_time", "cpu_time", "time_unit", "iterations"} <= set(b) for b in times)
    counters = {b["name"] for b in g["benchmarks"] if b["time_unit"] != "ms"}
    assert "room/oq/primary/0/queries" in counters  # a counter is an entry of its own
    b = docs["bencher"]["room/oq/primary/0"]
    assert b["latency"]["value"] > 0 and b["throughput"]["value"] > 0 and b["queries"]["value"] > 0
    gab = docs["gab"]
    assert all({"name", "unit", "value"} <= set(x) for x in gab)
    assert {"ms", "count"} == {x["unit"] for x in gab}
    p = script("export", "--history", hist, "--format", "gbench", "--revision", "0000000")
    assert p.returncode == 2 and "not in the history" in p.stderr


def test_dashboard_renders_its_plots_in_a_browser(history, tmp_path):
    pytest.importorskip("matplotlib")
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if not chromium:
        pytest.skip("chromium is not installed")
    hist, _ = history
    p = script("html", "--history", hist, "--out", tmp_path / "dash")
    assert p.returncode == 0, p.stderr
    page = (tmp_path / "dash" / "index.html").as_uri()
    flags = ["--headless", "--no-sandbox", "--disable-gpu", "--window-size=1280,1600"]
    dom = subprocess.run([chromium, *flags, "--dump-dom", page], capture_output=True, text=True, timeout=120).stdout
    # The browser's DOM holds the inline SVG plots with their drawn lines (matplotlib paths).
    assert dom.count("<svg") >= 4 and dom.count("<path") > 50, dom[:500]
    assert "room" in dom and "latest:" in dom
    shot = tmp_path / "shot.png"
    subprocess.run([chromium, *flags, f"--screenshot={shot}", page], capture_output=True, timeout=120)
    assert shot.is_file() and shot.stat().st_size > 20_000  # a blank page is a few kB


def test_time_plumbing_without_judging_the_times(oqbench, tmp_path):
    """The time subcommand's output and files (no assertion on any time: that is not a unit test)."""
    args = ["time", "--oqbench", oqbench, "--methods", "embree-packet16,embree-single", "--reps", "3",
            "--frames", "3", "--width", "32", "--height", "24"]
    p = script(*args, "--out", tmp_path / "base.json")
    assert p.returncode == 0, p.stdout + p.stderr
    base = json.loads((tmp_path / "base.json").read_text())
    assert {"samples", "ratios", "reps", "git_revision", "machine", "date_utc"} <= set(base)
    assert all(len(v) == 3 for v in base["samples"].values())
    assert "default-room/embree-packet16/all" in base["samples"]  # the case's own row
    assert "default-room/embree-packet16/embree-single/primary/0" in base["ratios"]
    p = script(*args, "--baseline", tmp_path / "base.json")
    assert p.returncode in (0, 1), p.stderr
    verdicts = {"regression", "improvement", "no change", "too noisy"}
    rows = [l for l in p.stdout.splitlines() if l.startswith("default-room/") and "in-process ratio" not in l]
    assert rows and all(any(l.rstrip().endswith(v) for v in verdicts) for l in rows), p.stdout
    # The same samples filed under another method's name compare with its baseline.
    p = script(*args[:4], "embree-packet8,embree-single", *args[5:], "--as", "embree-packet8=embree-packet16",
               "--baseline", tmp_path / "base.json")
    assert p.returncode in (0, 1) and "default-room/embree-packet16/all" in p.stdout, p.stderr
    # Samples normalized differently (here: not at all) do not compare.
    p = script(*args, "--normalize", "none", "--baseline", tmp_path / "base.json")
    assert p.returncode == 2 and "do not compare" in p.stderr
    for bad, message in ((["--as", "nonsense"], "expected MEASURED=AS"), (["--case", "nope"], "unknown"),
                         (["--baseline", tmp_path / "none.json"], "none.json")):
        p = script(*args, *bad)
        assert p.returncode == 2 and message in p.stderr, (bad, p.stderr)
