"""`oqtools perf check` (oqtools.perf.check) on synthetic run folders: pass and fail on slower,
faster, less accurate, incomplete and other-resolution runs, a regression at one bounce only, a
ray type cast now but not in the baseline, triangle agreement, the PSNR verdict, and an old
baseline without the bounce column."""
import csv

import pytest

from conftest import oqtools
from oqtools import common, runs
from oqtools.perf import check as perf_check
from synthetic import META, row, scaled_rows, whitted_rows, WHITTED_META, write_run


def test_perf_check_pass_and_fail(tmp_path):
    baseline = tmp_path / "results" / "baseline-room.csv"
    base_run = write_run(tmp_path / "base", scaled_rows())
    p = oqtools("perf", "check", base_run, "--baseline", baseline, "--write-baseline")
    assert p.returncode == 0, p.stderr
    rows = list(csv.DictReader(open(baseline)))
    assert len(rows) == 4 and rows[0]["git_revision"] == META["oqbench"]["git_revision"]

    p = oqtools("perf", "check", base_run, "--baseline", baseline)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "ok: 4 rows" in p.stdout

    slower = write_run(tmp_path / "slower", scaled_rows(factor=0.8))  # MRays/s -20%
    p = oqtools("perf", "check", slower, "--baseline", baseline)
    assert p.returncode == 1 and "FAIL" in p.stdout and "20.0% lower" in p.stdout
    p = oqtools("perf", "check", slower, "--baseline", baseline, "--tolerance", "0.25")
    assert p.returncode == 0, p.stdout

    faster = write_run(tmp_path / "faster", scaled_rows(factor=1.5))
    p = oqtools("perf", "check", faster, "--baseline", baseline)
    assert p.returncode == 0 and "consider --write-baseline" in p.stdout

    worse = write_run(tmp_path / "worse", scaled_rows(agreement=0.999))
    p = oqtools("perf", "check", worse, "--baseline", baseline)
    assert p.returncode == 1 and "hit agreement 0.999000 below the baseline's 1.000000" in p.stdout

    missing = write_run(tmp_path / "missing", scaled_rows(drop=("oq", "shadow")))
    p = oqtools("perf", "check", missing, "--baseline", baseline)
    assert p.returncode == 1 and "missing from the run" in p.stdout


def test_perf_check_compare_details(tmp_path):
    base = runs.summarize_run(runs.load_run(write_run(tmp_path / "b", scaled_rows())))
    baseline = tmp_path / "b.csv"
    perf_check.write_baseline(baseline, runs.load_run(tmp_path / "b"), base)
    rows = perf_check.read_baseline(baseline)
    # 10% slower passes at 15%; a method the baseline lacks is listed, not failed.
    extra = scaled_rows(factor=1 / 1.1) + [row("truth", "primary", f, 32, 1.0) for f in range(4)]
    run = runs.summarize_run(runs.load_run(write_run(tmp_path / "r", extra)))
    results = perf_check.compare(rows, run, 0.15)
    assert all(r["ok"] for r in results)
    assert results[0]["change"] == pytest.approx(1 / 1.1 - 1)
    assert results[-1]["method"] == "truth" and results[-1]["why"] == "not in the baseline"
    # Another resolution is another workload.
    other = [dict(r, width=16) for r in scaled_rows()]
    results = perf_check.compare(rows, runs.summarize_run(runs.load_run(write_run(tmp_path / "o", other))),
                                 0.15)
    assert not any(r["ok"] for r in results) and "resolution 16x4, baseline 8x4" in results[0]["why"]


def test_perf_check_compares_psnr(tmp_path):
    flat = [dict(r, psnr_db=40.0) for r in scaled_rows()]
    base = runs.summarize_run(runs.load_run(write_run(tmp_path / "b", flat)))
    baseline = tmp_path / "b.csv"
    perf_check.write_baseline(baseline, runs.load_run(tmp_path / "b"), base)
    rows = perf_check.read_baseline(baseline)

    def verdicts(psnr, tolerance=perf_check.DEFAULT_PSNR_TOLERANCE):
        run = [dict(r, psnr_db=psnr) for r in scaled_rows()]
        name = f"p{psnr}-{tolerance}".replace(".", "_")
        return perf_check.compare(rows, runs.summarize_run(runs.load_run(write_run(tmp_path / name, run))),
                                  0.15, tolerance)
    assert all(r["ok"] for r in verdicts(39.6))  # within 0.5 dB
    assert all(r["ok"] for r in verdicts("inf"))  # identical images are no regression
    worse = verdicts(39.4)
    assert not any(r["ok"] for r in worse)
    assert "PSNR 39.40 dB below the baseline's 40.00 dB (tolerance 0.5 dB)" in worse[0]["why"]
    assert all(r["ok"] for r in verdicts(39.4, tolerance=1.0))
    missing = verdicts("")
    assert not any(r["ok"] for r in missing) and "PSNR not measured" in missing[0]["why"]


def test_perf_check_bad_input(tmp_path):
    run_dir = write_run(tmp_path / "r", scaled_rows())
    p = oqtools("perf", "check", run_dir, "--baseline", tmp_path / "none.csv")
    assert p.returncode == 2 and "no such baseline" in p.stderr
    bad = tmp_path / "bad.csv"
    bad.write_text("scene,method\nroom,oq\n")
    p = oqtools("perf", "check", run_dir, "--baseline", bad)
    assert p.returncode == 2 and "missing column" in p.stderr
    interrupted = write_run(tmp_path / "i", scaled_rows(), meta=dict(META, status="interrupted"))
    p = oqtools("perf", "check", interrupted, "--baseline", tmp_path / "x.csv", "--write-baseline")
    assert p.returncode == 2 and "complete run" in p.stderr


def test_perf_check_keys_by_ray_type_and_bounce(tmp_path):
    base_dir = write_run(tmp_path / "base", whitted_rows(), meta=WHITTED_META)
    baseline = tmp_path / "baseline.csv"
    p = oqtools("perf", "check", base_dir, "--baseline", baseline, "--write-baseline")
    assert p.returncode == 0, p.stderr
    rows = list(csv.DictReader(open(baseline)))
    assert len(rows) == 10 and list(rows[0])[:4] == ["scene", "method", "ray_type", "bounce"]
    nc = next(r for r in rows if r["method"] == "oq" and r["ray_type"] == "refraction")
    assert (nc["rays_per_frame"], nc["mrays_s"], nc["clock"]) == ("0", "", "none")
    base = perf_check.read_baseline(baseline)

    def check(rows_, name):
        return perf_check.compare(base, runs.summarize_run(
            runs.load_run(write_run(tmp_path / name, rows_, meta=WHITTED_META))), 0.15)

    same = check(whitted_rows(), "same")
    assert all(r["ok"] for r in same)
    assert [r["why"] for r in same if r["ray_type"] == "refraction"] == \
        ["0 rays per frame in the run and the baseline"] * 2
    # Only shadow rays of bounce 1 got slower: that row fails and no other.
    slower = check(whitted_rows(shadow1_factor=0.7), "slower")
    failed = [(r["method"], r["ray_type"], r["bounce"]) for r in slower if not r["ok"]]
    assert failed == [("embree-packet16", "shadow", 1), ("oq", "shadow", 1)]
    assert "30.0% lower" in next(r for r in slower if not r["ok"])["why"]
    # A ray type cast now but not in the baseline is another workload.
    cast_now = check(whitted_rows(refraction_rays=5), "cast")
    assert [r["ok"] for r in cast_now if r["ray_type"] == "refraction"] == [False, False]
    assert "5 rays/frame, baseline 0" in next(r for r in cast_now if r["ray_type"] == "refraction")["why"]
    # Triangle agreement is checked like the others.
    worse = check(whitted_rows(oq_triangle=0.25), "worse")
    bad = [r for r in worse if not r["ok"]]
    assert len(bad) == 1 and "triangle agreement 0.250000 below the baseline's 0.500000" in bad[0]["why"]


def test_perf_check_reads_a_baseline_without_bounce_as_bounce_0(tmp_path):
    run_dir = write_run(tmp_path / "r", scaled_rows())
    records = runs.summarize_run(runs.load_run(run_dir))
    old = tmp_path / "old.csv"
    fields = [f for f in perf_check.BASELINE_FIELDS if f not in ("bounce", "min_triangle_agreement")]
    with open(old, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(fields)
        for rec in records:
            w.writerow([common.csv_cell(rec.get(k)) for k in fields])
    base = perf_check.read_baseline(old)
    assert [b["bounce"] for b in base] == [0] * 4
    assert all(r["ok"] and r["why"] == "" for r in perf_check.compare(base, records, 0.15))
    p = oqtools("perf", "check", run_dir, "--baseline", old)
    assert p.returncode == 0 and "ok: 4 rows" in p.stdout, p.stdout + p.stderr
    bad = tmp_path / "bad.csv"
    perf_check.write_baseline(bad, runs.load_run(run_dir), records)
    bad.write_text(bad.read_text().replace(",primary,0,", ",primary,x,", 1))
    p = oqtools("perf", "check", run_dir, "--baseline", bad)
    assert p.returncode == 2 and "bad.csv:2: bounce: 'x' is not an integer" in p.stderr
