"""`oqtools perf record`, `export` and `html` (oqtools.perf.history): the history of two real runs,
the three exports' fields, and the dashboard in a real browser (headless Chromium, when it and
matplotlib are installed)."""
import json
import shutil
import subprocess

import pytest

from conftest import oqtools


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
        p = oqtools("perf", "record", out, "--history", hist, "--case", "room", "--machine", f"m{i}")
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
    p = oqtools("perf", "record", tmp / "run1", "--history", hist, "--case", "room", "--machine", "m1")
    assert p.returncode == 0 and len(hist.read_text().splitlines()) == 2
    p = oqtools("perf", "record", tmp / "nope", "--history", hist)
    assert p.returncode == 2 and "nope" in p.stderr


def test_exports_load_with_the_fields_their_readers_use(history, tmp_path):
    hist, _ = history
    docs = {}
    for fmt in ("gbench", "bencher", "gab"):
        out = tmp_path / f"{fmt}.json"
        p = oqtools("perf", "export", "--history", hist, "--format", fmt, "--out", out)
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
    p = oqtools("perf", "export", "--history", hist, "--format", "gbench", "--revision", "0000000")
    assert p.returncode == 2 and "not in the history" in p.stderr


def test_dashboard_renders_its_plots_in_a_browser(history, tmp_path):
    pytest.importorskip("matplotlib")
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if not chromium:
        pytest.skip("chromium is not installed")
    hist, _ = history
    p = oqtools("perf", "html", "--history", hist, "--out", tmp_path / "dash")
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
