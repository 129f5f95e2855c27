"""`oqtools perf time` (oqtools.perf.timing): the verdicts on synthetic samples, the command's
plumbing with the real oqbench, and its verdicts on real runs: a known delay (OQBENCH_SLOWDOWN,
bench/slowdown.hpp) is a regression and an unchanged rerun is no change, with --against (the runs
side by side). No test asserts a time itself."""
import json
import random
import stat

from conftest import oqtools
from oqtools.perf import timing


# ---- timing verdicts (synthetic samples) --------------------------------------------------------

def noisy(center, spread, n, seed):
    rng = random.Random(seed)
    return [center * (1 + rng.uniform(-spread, spread)) for _ in range(n)]


def test_verdicts_on_synthetic_samples():
    base = noisy(10.0, 0.02, 9, 1)
    assert timing.verdict(base, noisy(10.0, 0.02, 9, 2), 0.05)[0] == "no change"
    assert timing.verdict(base, noisy(13.0, 0.02, 9, 3), 0.05)[0] == "regression"
    assert timing.verdict(base, noisy(7.0, 0.02, 9, 4), 0.05)[0] == "improvement"
    # Wide spread: nothing can be said at a 5% threshold.
    assert timing.verdict(noisy(10.0, 0.5, 5, 5), noisy(10.5, 0.5, 5, 6), 0.05)[0] == "too noisy"
    # A change smaller than the threshold is "no change" once the interval is tight enough, even
    # when it is surely there; one beyond it but not surely there is "too noisy", and so is a small
    # change measured too loosely to have seen one of the threshold.
    name, r, lo, hi = timing.verdict(base, noisy(10.2, 0.01, 9, 7), 0.05)
    assert name == "no change" and lo < r < hi and lo > 1.0
    assert timing.verdict(noisy(10.0, 0.3, 5, 8), noisy(10.8, 0.3, 5, 9), 0.05)[0] == "too noisy"
    wide = timing.verdict(noisy(10.0, 0.2, 7, 10), noisy(10.1, 0.2, 7, 11), 0.05)
    assert wide[0] == "too noisy" and wide[3] - wide[2] > 0.10
    # Too few samples.
    assert timing.verdict([1.0, 1.1], [1.0, 1.2, 1.3], 0.05)[0] == "too noisy"
    # The interval is reproducible (fixed seed).
    assert timing.bootstrap_ratio(base, base[::-1]) == timing.bootstrap_ratio(base, base[::-1])


def test_paired_verdicts_follow_the_pairs():
    # A slow phase of the machine that hits both sides of each pair alike cancels in the pairs.
    phases = [1.0, 1.3, 0.9, 1.25, 1.0, 1.35, 0.95, 1.2, 1.05]
    base = [10.0 * f for f in phases]
    assert timing.verdict(base, [10.2 * f for f in phases], 0.05, paired=True)[0] == "no change"
    assert timing.verdict(base, [12.5 * f for f in phases], 0.05, paired=True)[0] == "regression"
    assert timing.verdict(base, [12.5 * f for f in phases], 0.05)[0] == "too noisy"  # unpaired: lost in the phases
    assert timing.verdict(base, base[:-1], 0.05, paired=True)[0] == "too noisy"  # pairs need equal counts


# The known delay's test (docs/performance-tracking.md, "Timing verdicts, tested"): 9 repetitions of
# 16 frames at 512x384 a side, packets against single rays, a 10% threshold against a 25% delay
# (an unchanged rerun measured within 0.937-1.036 under load, the slowed one 1.16-1.42). Measured on the 2-core EPYC of
# results/reports/2026-12-22-epyc-2core-timing-verdicts.md: see there how often each verdict came.
KNOWN_DELAY = ["time", "--methods", "embree-packet16,embree-single", "--reps", "9", "--frames", "16",
               "--width", "512", "--height", "384", "--threshold", "0.1"]
CASE_ROW = "default-room/embree-packet16/all "


def verdict_of(stdout: str) -> str:
    row = next(l for l in stdout.splitlines() if l.startswith(CASE_ROW))
    return next(v for v in ("regression", "improvement", "no change", "too noisy") if row.rstrip().endswith(v))


def judged(oqbench, against, attempts: int = 3):
    """The case's verdict; "too noisy" is the tool declining to judge, not a wrong verdict, so it
    measures again, at most `attempts` times."""
    for _ in range(attempts):
        p = oqtools("perf", *KNOWN_DELAY, "--oqbench", oqbench, "--against", against)
        assert p.returncode in (0, 1), p.stderr
        v = verdict_of(p.stdout)
        if v != "too noisy":
            break
    return v, p


def test_a_known_delay_is_a_regression_and_an_unchanged_rerun_no_change(oqbench, tmp_path):
    slow = tmp_path / "slow-oqbench"
    slow.write_text(f'#!/bin/sh\nOQBENCH_SLOWDOWN=embree-packet16:0.25 exec "{oqbench}" "$@"\n')
    slow.chmod(slow.stat().st_mode | stat.S_IXUSR)
    v, p = judged(oqbench, oqbench)
    assert v == "no change", p.stdout
    assert p.returncode == 0 and "run beside" in p.stdout
    v, p = judged(slow, oqbench)
    assert v == "regression", p.stdout
    assert p.returncode == 1 and "REGRESSION in 1 of 1" in p.stdout
    # The delay is what the hook says: 25% of the method's own cast time (the median paired ratio
    # lands near 1.25; 1.16-1.42 here, under load).
    row = next(l for l in p.stdout.splitlines() if l.startswith(CASE_ROW)).split()
    ratio = float(row[next(i for i, t in enumerate(row) if t.startswith("[")) - 1])  # new/base, before the interval
    assert 1.1 < ratio < 1.6, row
    # --against and --baseline are one or the other.
    p = oqtools("perf", *KNOWN_DELAY, "--against", oqbench, "--baseline", tmp_path / "b.json")
    assert p.returncode == 2 and "give one" in p.stderr


def test_robust_spread():
    assert timing.mad([1.0, 2.0, 3.0, 4.0, 100.0]) == 1.0



def test_time_plumbing_without_judging_the_times(oqbench, tmp_path):
    """The time subcommand's output and files (no assertion on any time: that is not a unit test)."""
    args = ["time", "--oqbench", oqbench, "--methods", "embree-packet16,embree-single", "--reps", "3",
            "--frames", "3", "--width", "32", "--height", "24"]
    p = oqtools("perf", *args, "--out", tmp_path / "base.json")
    assert p.returncode == 0, p.stdout + p.stderr
    base = json.loads((tmp_path / "base.json").read_text())
    assert {"samples", "ratios", "reps", "git_revision", "machine", "date_utc"} <= set(base)
    assert all(len(v) == 3 for v in base["samples"].values())
    assert "default-room/embree-packet16/all" in base["samples"]  # the case's own row
    assert "default-room/embree-packet16/embree-single/primary/0" in base["ratios"]
    p = oqtools("perf", *args, "--baseline", tmp_path / "base.json")
    assert p.returncode in (0, 1), p.stderr
    verdicts = {"regression", "improvement", "no change", "too noisy"}
    rows = [l for l in p.stdout.splitlines() if l.startswith("default-room/") and "in-process ratio" not in l]
    assert rows and all(any(l.rstrip().endswith(v) for v in verdicts) for l in rows), p.stdout
    # The same samples filed under another method's name compare with its baseline.
    p = oqtools("perf", *args[:4], "embree-packet8,embree-single", *args[5:], "--as", "embree-packet8=embree-packet16",
               "--baseline", tmp_path / "base.json")
    assert p.returncode in (0, 1) and "default-room/embree-packet16/all" in p.stdout, p.stderr
    # Samples normalized differently (here: not at all) do not compare.
    p = oqtools("perf", *args, "--normalize", "none", "--baseline", tmp_path / "base.json")
    assert p.returncode == 2 and "do not compare" in p.stderr
    for bad, message in ((["--as", "nonsense"], "expected MEASURED=AS"), (["--case", "nope"], "unknown"),
                         (["--baseline", tmp_path / "none.json"], "none.json")):
        p = oqtools("perf", *args, *bad)
        assert p.returncode == 2 and message in p.stderr, (bad, p.stderr)
