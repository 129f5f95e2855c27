"""`oqtools summarize` on synthetic run folders (synthetic.py): the header, the text, markdown and
CSV formats, one-line errors, the ray plan and the 0-ray rows of a ray type not cast, and old
frames.csv files without the bounce column."""
import csv
import statistics

import pytest

from conftest import oqtools
from oqtools import runs
from synthetic import META, NO_GLASS, OLD_COLUMNS, OQ_MS, OQ_QUERIES, WHITTED_META, row, standard_rows, whitted_rows, write_run


def test_summarize_cli_text_markdown_csv(tmp_path):
    run_dir = write_run(tmp_path / "r", standard_rows())
    p = oqtools("summarize", run_dir)
    assert p.returncode == 0, p.stderr
    out = p.stdout
    assert "0123456789ab" in out and "Test CPU" in out and "Test GPU/PCIe" in out
    assert "embree-packet16" in out and "Temporal coherence" in out and "Passes" in out
    assert "0.750000" in out  # min agreement of oq primary
    p = oqtools("summarize", run_dir, "--format", "markdown")
    assert p.returncode == 0 and "| scene | method |" in p.stdout and "|---:|" in p.stdout.replace(":---|", "")
    p = oqtools("summarize", run_dir, run_dir, "--format", "csv")
    assert p.returncode == 0, p.stderr
    rows = list(csv.DictReader(p.stdout.splitlines()))
    assert len(rows) == 8  # 2 runs x 2 methods x 2 ray types
    oq = next(r for r in rows if r["method"] == "oq" and r["ray_type"] == "primary")
    assert float(oq["mrays_s"]) == pytest.approx(4 * 32 / (sum(OQ_MS) * 1e3))
    assert oq["pass_merge_ms"] == "" and float(oq["queries"]) == statistics.mean(OQ_QUERIES)


def test_summarize_errors_are_one_line(tmp_path):
    p = oqtools("summarize", tmp_path / "missing")
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1 and "missing" in p.stderr
    bad = write_run(tmp_path / "bad", [row("truth", "primary", 0, 10, 1.0)])
    text = (bad / "frames.csv").read_text().replace(",1.0,1.0,", ",fast,1.0,", 1)
    (bad / "frames.csv").write_text(text)
    p = oqtools("summarize", bad)
    assert p.returncode == 2 and "frames.csv:2: cast_ms: 'fast'" in p.stderr
    empty = write_run(tmp_path / "empty", [])
    p = oqtools("summarize", empty)
    assert p.returncode == 2 and "no frames" in p.stderr
    p = oqtools("summarize", write_run(tmp_path / "ok", standard_rows()), "--skip-frames", "9")
    assert p.returncode == 2 and "leaves no frames" in p.stderr


def test_summarize_warns_about_incomplete_runs(tmp_path):
    meta = dict(META, status="interrupted", frames_done=2)
    p = oqtools("summarize", write_run(tmp_path / "r", standard_rows(), meta=meta))
    assert p.returncode == 0 and "run is interrupted" in p.stdout


def test_summarize_prints_the_ray_plan_and_not_cast_rows(tmp_path):
    run_dir = write_run(tmp_path / "r", whitted_rows(), meta=WHITTED_META)
    p = oqtools("summarize", run_dir)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    assert any(x.startswith("ray plan") and x.endswith(
        "max depth 1; cast: primary (bounce 0), shadow (bounces 0-1), reflection (bounce 0)") for x in lines)
    assert any(x.startswith("not cast") and x.endswith("refraction: " + NO_GLASS) for x in lines)
    assert any(x.startswith("warning") and "cannot produce any" in x for x in lines)
    table = [x.split() for x in lines if x.startswith("room ")]
    assert ["room", "oq", "shadow", "1", "3"] == table[7][:5]
    not_cast = [x for x in lines if x.startswith("room ") and " refraction " in x]
    assert len(not_cast) == 2 and all(x.split()[3:6] == ["0", "3", "0"] and x.endswith("0 rays: " + NO_GLASS)
                                      for x in not_cast)
    assert "tri agree" in p.stdout
    p = oqtools("summarize", run_dir, "--format", "csv")
    assert p.returncode == 0, p.stderr
    rows = list(csv.DictReader(p.stdout.splitlines()))
    assert list(rows[0])[:6] == ["run", "scene", "method", "ray_type", "bounce", "clock"]
    assert len(rows) == 10
    nc = next(r for r in rows if r["method"] == "oq" and r["ray_type"] == "refraction")
    assert (nc["bounce"], nc["rays_per_frame"], nc["mrays_s"], nc["clock"]) == ("0", "0", "", "none")
    assert nc["note"] == "0 rays: " + NO_GLASS
    oq1 = next(r for r in rows if (r["method"], r["ray_type"], r["bounce"]) == ("oq", "shadow", "1"))
    assert float(oq1["vs_embree-packet16"]) == pytest.approx(0.125)


def test_summarize_reads_frames_csv_without_bounce_as_bounce_0(tmp_path):
    new = runs.summarize_run(runs.load_run(write_run(tmp_path / "new", standard_rows())))
    old_run = runs.load_run(write_run(tmp_path / "old", standard_rows(), columns=OLD_COLUMNS))
    old = runs.summarize_run(old_run)
    assert [r["bounce"] for r in old] == [0] * 4
    assert old == new  # the same figures, bounce 0 throughout
    p = oqtools("summarize", tmp_path / "old")
    assert p.returncode == 0, p.stderr
    assert "tri agree" not in p.stdout and "ray plan" not in p.stdout  # no such figures in old runs


def test_summarize_rejects_an_empty_bounce(tmp_path):
    run_dir = write_run(tmp_path / "r", [row("truth", "primary", 0, 10, 1.0, bounce="")])
    p = oqtools("summarize", run_dir)
    assert p.returncode == 2 and "frames.csv:2: bounce must not be empty" in p.stderr
