"""Timing verdicts that survive a shared machine (`oqtools perf time`).

    oqtools perf time [--case default-room|sibenik ...] [--methods M1,M2] [--reps N] [--frames N]
                      [--baseline JSON | --against OQBENCH] [--out JSON] [--threshold 0.075]
                      [--normalize METHOD] [--as MEASURED=AS]

Repeated oqbench runs give samples per case x method x ray type (the fastest frame, or the median
ratio to a yardstick method in the same frames with --normalize); against a baseline of earlier
samples, or against another oqbench run beside it (--against: paired repetitions), each gets a
verdict from the median time ratio and its bootstrap interval: regression, improvement, no change
or too noisy. Never part of the unit tests: run it on a quiet machine.
Standard library only; see docs/performance-tracking.md.
"""
from __future__ import annotations

import csv
import json
import pathlib
import platform
import random
import shutil
import statistics
import tempfile

from ..common import ROOT, ToolError, default_oqbench, obj, run_oqbench, scenes_dir, text_table, utc_now
from ..runs import provenance, read_meta

TIME_CASES = {
    "default-room": {"config": None, "scene": None, "set": ["--set", "scene.object_triangles=20000"]},
    "sibenik": {"config": ROOT / "configs" / "sibenik.toml", "scene": "sibenik/sibenik.obj", "set": []},
}
RATIOS = (("oq", "embree-packet16"), ("embree-packet16", "embree-single"))
TOTAL = "all"  # the per-case sample key of a method's summed ray types


def frame_times(rows: list[dict], skip: int) -> dict:
    """Per method x ray type x bounce, and per method for all of them (bounce TOTAL): frame -> cast_ms,
    for the frames after the first `skip` (rows of ray types that were not cast left out)."""
    by = {}
    for r in rows:
        if r["clock"] == "none" or int(r["frame"]) < skip:
            continue
        f, ms = int(r["frame"]), float(r["cast_ms"])
        by.setdefault((r["method"], r["ray_type"], int(r["bounce"])), {})[f] = ms
        total = by.setdefault((r["method"], TOTAL, -1), {})
        total[f] = total.get(f, 0.0) + ms
    return by


def repetition_sample(times: dict, key: tuple, normalize: str | None) -> float | None:
    """One repetition's figure: the fastest frame (a static view repeats the same work every frame,
    and interference from a shared machine only ever adds time), divided, when normalizing, by the
    `normalize` method's fastest frame in the same run (a slow process, all of whose frames a busy
    neighbour or an unlucky placement slows, slows both). The fastest frames, not the median of the
    frame-by-frame ratios: interference comes in bursts that hit one method's frame and not the
    other's, and on the 2-core EPYC of results/reports/2026-12-22-epyc-2core-timing-verdicts.md the
    ratio of the fastest frames spread half as much between processes."""
    fastest = min(times[key].values())
    if not normalize:
        return fastest
    ref = times.get((normalize, key[1], key[2]))
    if not ref or min(ref.values()) <= 0:
        return None
    return fastest / min(ref.values())


def sample_key(case: str, method: str, ray_type: str, bounce: int) -> str:
    return f"{case}/{method}/{TOTAL}" if ray_type == TOTAL else f"{case}/{method}/{ray_type}/{bounce}"


def check_cases(args) -> tuple[pathlib.Path, list[str]]:
    scenes = scenes_dir(args.scenes)
    cases = args.cases or ["default-room"]
    for c in cases:
        if c not in TIME_CASES:
            raise ToolError(f"--case {c}: unknown (known: {', '.join(TIME_CASES)})")
        spec = TIME_CASES[c]
        if spec["scene"] and not (scenes / spec["scene"]).is_file():
            raise ToolError(f"--case {c}: {scenes / spec['scene']} not found")
    return scenes, cases


class Samples:
    """One oqbench's repetitions: per case x method x ray type the repetition samples, their
    absolute fastest frames, the in-process ratios, and the last run's metadata."""

    def __init__(self):
        self.samples, self.ratios, self.absolute, self.meta = {}, {}, {}, {}

    def add_run(self, args, case: str, out: pathlib.Path) -> None:
        with open(out / "frames.csv", newline="") as f:
            times = frame_times(list(csv.DictReader(f)), args.skip_frames)
        # Every method x ray type x bounce, and each method's whole frame (TOTAL: the case's
        # verdict); the normalizing method itself is only a yardstick when normalizing.
        for key in times:
            method, ray_type, bounce = key
            if method == args.normalize:
                continue
            value = repetition_sample(times, key, args.normalize)
            if value is not None:
                name = sample_key(case, args.rename.get(method, method), ray_type, bounce)
                self.samples.setdefault(name, []).append(value)
                self.absolute.setdefault(name, []).append(repetition_sample(times, key, None))
        for a, b in RATIOS:
            for (method, ray_type, bounce) in times:
                if method == a and (b, ray_type, bounce) in times:
                    self.ratios.setdefault(sample_key(case, f"{a}/{b}", ray_type, bounce), []).append(
                        repetition_sample(times, (a, ray_type, bounce), b))
        self.meta = read_meta(out) or {}

    def result(self, args) -> dict:
        origin, machine = provenance(self.meta), obj(self.meta.get("machine"))
        return {"samples": self.samples, "ratios": self.ratios, "absolute_ms": self.absolute, "reps": args.reps,
                "frames": args.frames, "normalize": args.normalize or "", "skip_frames": args.skip_frames,
                "size": [args.width, args.height], "git_revision": origin["git_revision"],
                "machine": machine.get("cpu_model", platform.processor()), "hostname": machine.get("hostname", ""),
                "gl_renderer": origin["gl_renderer"], "date_utc": utc_now()}


def measure(args, binaries: list[str]) -> list[dict]:
    """Runs the timing workload args.reps times with each oqbench of `binaries`, the cases
    interleaved (rep 1 of every case, then rep 2, ...) and, with two binaries, the binaries too, in
    the order A B, B A, A B, ... (so that neither always runs first, in a warmer or cooler phase of
    the machine); returns each binary's samples (Samples.result)."""
    scenes, cases = check_cases(args)
    common = ["--set", f"render.width={args.width}", "--set", f"render.height={args.height}",
              "--set", f"camera.frames={args.frames}", "--set", "run.validate=false",
              "--set", "run.methods=" + json.dumps(args.methods),
              "--set", "run.ray_types=" + json.dumps(args.ray_types)]
    acc = [Samples() for _ in binaries]
    with tempfile.TemporaryDirectory(prefix="perf-time-") as tmp:
        for rep in range(args.reps):
            order = list(range(len(binaries)))
            if rep % 2:
                order.reverse()
            for case in cases:
                spec = TIME_CASES[case]
                run_args = (["run", str(spec["config"])] if spec["config"] else []) + ["--scenes", str(scenes)]
                for i in order:
                    out = pathlib.Path(tmp) / f"{case}-{rep}-{i}"
                    run_oqbench(binaries[i], run_args + common + spec["set"], out)
                    acc[i].add_run(args, case, out)
                    shutil.rmtree(out, ignore_errors=True)
    return [a.result(args) for a in acc]


def mad(values: list[float]) -> float:
    m = statistics.median(values)
    return statistics.median(abs(v - m) for v in values)


def bootstrap_ratio(base: list[float], new: list[float], paired: bool = False, resamples: int = 4000,
                    seed: int = 1) -> tuple:
    """A percentile bootstrap 95% interval of the time ratio (fixed seed: the same samples give the
    same interval): of median(new) / median(base), or, paired, of the median of new[i] / base[i],
    the pairs resampled together."""
    rng = random.Random(seed)
    if paired:
        pairs = [n / b for b, n in zip(base, new)]
        ratios = sorted(statistics.median(rng.choices(pairs, k=len(pairs))) for _ in range(resamples))
    else:
        ratios = sorted(statistics.median(rng.choices(new, k=len(new))) /
                        statistics.median(rng.choices(base, k=len(base))) for _ in range(resamples))
    return ratios[int(0.025 * resamples)], ratios[int(0.975 * resamples) - 1]


def verdict(base: list[float], new: list[float], threshold: float,
            paired: bool = False) -> tuple[str, float, float, float]:
    """From the time ratio r and its 95% bootstrap interval [lo, hi] (r = median(new) / median(base);
    paired, for repetitions run side by side with --against, the median of new[i] / base[i]):
      regression   r > 1 + threshold and lo > 1 (slower by more than the threshold, and surely slower)
      improvement  r < 1 - threshold and hi < 1
      no change    |r - 1| <= threshold, measured precisely enough to have seen a change of the
                   threshold (hi - lo <= 2 threshold)
      too noisy    anything else (the samples cannot tell); also with fewer than 3 samples a side."""
    if len(base) < 3 or len(new) < 3 or (paired and len(base) != len(new)):
        return "too noisy", float("nan"), float("nan"), float("nan")
    if paired:
        r = statistics.median(n / b for b, n in zip(base, new))
    else:
        r = statistics.median(new) / statistics.median(base)
    lo, hi = bootstrap_ratio(base, new, paired)
    if r > 1 + threshold and lo > 1:
        return "regression", r, lo, hi
    if r < 1 - threshold and hi < 1:
        return "improvement", r, lo, hi
    if abs(r - 1) <= threshold and hi - lo <= 2 * threshold:
        return "no change", r, lo, hi
    return "too noisy", r, lo, hi


def timing_table(result: dict, baseline: dict | None, threshold: float,
                 paired: bool = False) -> tuple[str, list[str]]:
    judged = "time ratio" if result.get("normalize") else "ms"
    headers = ["case/method/rays/bounce (all: the case)", "median ms", f"median {judged}", "MAD", "n"]
    if baseline:
        headers += ["base median", "new/base", "95% interval", "verdict"]
    rows, verdicts = [], []
    for key, v in sorted(result["samples"].items()):
        ms = result.get("absolute_ms", {}).get(key) or v
        row = [key, f"{statistics.median(ms):.3f}", f"{statistics.median(v):.4g}", f"{mad(v):.3g}", str(len(v))]
        if baseline:
            b = baseline["samples"].get(key)
            if b:
                name, r, lo, hi = verdict(b, v, threshold, paired)
                row += [f"{statistics.median(b):.3f}", f"{r:.3f}", f"[{lo:.3f}, {hi:.3f}]", name]
                verdicts.append((key, name))
            else:
                row += ["-", "-", "-", "not in the baseline"]
        rows.append(row)
    for key, v in sorted(result["ratios"].items()):
        row = [key + " (in-process ratio)", "", f"{statistics.median(v):.4g}", f"{mad(v):.3g}", str(len(v))]
        if baseline:
            b = baseline["ratios"].get(key)
            row += [f"{statistics.median(b):.3f}" if b else "-", "", "", ""]
        rows.append(row)
    return text_table(headers, ["<"] + [">"] * (len(headers) - 2) + ["<"], rows), verdicts


def run(args) -> int:
    args.rename = {}
    for r in args.as_:
        new, eq, old = r.partition("=")
        if not eq or not new or not old:
            raise ToolError(f"--as {r!r}: expected MEASURED=AS (e.g. embree-packet8=embree-packet16)")
        args.rename[new] = old
    baseline = None
    if args.baseline and args.against:
        raise ToolError("--baseline and --against: give one (a stored baseline, or an oqbench run beside this one)")
    if args.baseline:
        try:
            baseline = json.loads(pathlib.Path(args.baseline).read_text())
        except (OSError, json.JSONDecodeError) as e:
            raise ToolError(f"{args.baseline}: {e}") from None
    if args.normalize == "auto":
        args.normalize = "embree-single" if "embree-single" in args.methods else None
    elif args.normalize == "none":
        args.normalize = None
    if args.normalize and args.normalize not in args.methods:
        raise ToolError(f"--normalize {args.normalize}: not among --methods ({','.join(args.methods)})")
    if baseline and baseline.get("normalize", "") != (args.normalize or ""):
        raise ToolError(f"{args.baseline}: normalized by {baseline.get('normalize') or 'nothing'}, this run by "
                         f"{args.normalize or 'nothing'}: the samples do not compare")
    if args.against:
        baseline, result = measure(args, [args.against, args.oqbench])
        baseline["oqbench"] = args.against
    else:
        result = measure(args, [args.oqbench])[0]
    if args.out:
        pathlib.Path(args.out).write_text(json.dumps(result, indent=1, sort_keys=True) + "\n")
    table, verdicts = timing_table(result, baseline, args.threshold, paired=bool(args.against))
    unit = f"time / {result['normalize']}'s" if result["normalize"] else "ms (fastest frame)"
    print(f"samples: {unit}; {result['reps']} repetitions x {result['frames']} frames ({result['skip_frames']} skipped), "
          f"{result['size'][0]}x{result['size'][1]}, {result['machine']}, {result['gl_renderer'] or 'no GL'}")
    if args.against:
        print(f"baseline: {args.against}, run beside {args.oqbench} (A B, B A, ...; verdicts from the paired "
              f"repetitions); threshold {args.threshold:.1%}")
    elif baseline:
        print(f"baseline {args.baseline}: revision {baseline.get('git_revision', '')[:12]}, {baseline.get('date_utc', '')}, "
              f"{baseline.get('machine', '')}; threshold {args.threshold:.1%}")
        if baseline.get("machine") != result["machine"]:
            print("warning: another CPU than the baseline's: absolute times do not compare")
    print(table)
    case_verdicts = [v for k, v in verdicts if k.endswith("/" + TOTAL)]
    if "regression" in case_verdicts:
        print(f"\nREGRESSION in {case_verdicts.count('regression')} of {len(case_verdicts)} case(s) x method(s)")
        return 1
    return 0


def add_parser(sub) -> None:
    t = sub.add_parser("time", help="timing samples, robust spreads, verdicts against a baseline",
                       description=__doc__.split("\n\n")[0])
    t.add_argument("--oqbench", default=default_oqbench(), metavar="PATH")
    t.add_argument("--scenes", metavar="DIR")
    t.add_argument("--case", dest="cases", action="append", metavar="NAME",
                   help=f"workload (repeatable; default: default-room; known: {', '.join(TIME_CASES)})")
    t.add_argument("--methods", type=lambda s: s.split(","), default=["oq", "embree-packet16", "embree-single"],
                   metavar="M1,M2", help="methods timed in each run (default: oq,embree-packet16,embree-single)")
    t.add_argument("--ray-types", type=lambda s: s.split(","), default=["primary", "shadow"], metavar="T1,T2")
    t.add_argument("--reps", type=int, default=7, help="repetitions, one oqbench process each (default 7)")
    t.add_argument("--frames", type=int, default=6, help="frames per repetition (default 6)")
    t.add_argument("--skip-frames", type=int, default=1, help="warm-up frames left out (default 1)")
    t.add_argument("--width", type=int, default=256)
    t.add_argument("--height", type=int, default=192)
    t.add_argument("--threshold", type=float, default=0.075,
                   help="smallest relative change that counts (default 0.075 = 7.5%%)")
    t.add_argument("--normalize", metavar="METHOD", default="auto",
                   help="judge times relative to this method's in the same frames, a yardstick the change "
                        "under test does not touch (default auto: embree-single when it is among --methods; "
                        "none: absolute times)")
    t.add_argument("--baseline", metavar="JSON", help="samples of an earlier `time --out`: give verdicts")
    t.add_argument("--against", metavar="PATH",
                   help="another oqbench (e.g. a build of the base revision), run beside --oqbench repetition by "
                        "repetition: verdicts from the paired repetitions, which a slow phase of a shared machine "
                        "hits alike (the robust way to compare two builds)")
    t.add_argument("--out", metavar="JSON", help="write the samples (a baseline for later runs)")
    t.add_argument("--as", dest="as_", action="append", default=[], metavar="MEASURED=AS",
                   help="file a method's samples under another name (compare one method against another)")
    t.set_defaults(func=run, prog=t.prog)
