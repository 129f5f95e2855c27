#!/usr/bin/env python3
"""Performance tracking for CI: an exact gate on the work counters, timing verdicts that survive a
shared machine, a history across commits, exports for the common trackers and a dashboard.

    perf_track.py gate [--update] [--oqbench PATH] [--baseline CSV] [--scenes DIR] [--work DIR]
    perf_track.py time [--oqbench PATH] [--reps N] [--baseline JSON | --write-baseline JSON] ...
    perf_track.py record RUN_DIR [RUN_DIR...] --history FILE [--machine NAME]
    perf_track.py export --history FILE --format gbench|bencher|gab [--out FILE] [--revision REV]
    perf_track.py html --history FILE --out DIR

`gate` runs a small fixed workload (GATE_CASES: the default room and Sibenik at small sizes, a few
frames, oq, embree-packet16 and truth, every ray type the scene needs and the OQ method's frame)
and compares what is exact and machine-independent - rays, hits, every work counter, the
agreements with the ground truth, the ray plan - with the committed baseline
(results/ci/counters.csv), row by row. Any difference fails (exit 1) with a table of what moved;
`--update` writes the new baseline, to commit with the change that moved the work. A case whose
scene is missing is skipped with a warning (its baseline rows are not checked).

The other subcommands are documented in docs/performance-tracking.md. Standard library only, but
`html` (matplotlib, scripts/requirements.txt).
"""
from __future__ import annotations

import argparse
import csv
import io
import json
import os
import pathlib
import platform
import random
import re
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import summarize  # noqa: E402 -- the sibling module: run folders, summaries, text tables

ROOT = pathlib.Path(__file__).resolve().parents[1]
DEFAULT_BASELINE = ROOT / "results" / "ci" / "counters.csv"

# The gate's workload: small, a few frames (the QPH evolves over them), every ray type. The
# secondary rays are derived from truth's hits (run.setup_tracer), not Embree's: which of two tied
# triangles Embree reports follows its ISA and the CPU, and would move the rays, so every counter
# of the OQ method and truth is the same on any x86-64 machine (docs/performance-tracking.md).
GATE_COMMON = ["--set", 'run.setup_tracer="truth"',
               "--set", "camera.frames=3", "--set", 'run.methods=["oq","embree-packet16","truth"]',
               "--set", 'run.ray_types=["primary","shadow","reflection","refraction","frame"]']
GATE_CASES = {
    "default-room": {"config": None, "scene": None,
                     "set": ["--set", "render.width=128", "--set", "render.height=96",
                             "--set", "scene.object_triangles=2000"]},
    "sibenik": {"config": ROOT / "configs" / "sibenik.toml", "scene": "sibenik/sibenik.obj",
                "set": ["--set", "render.width=128", "--set", "render.height=96"]},
    # A moving camera: the kept hierarchy meets a new view every frame (8 of the walk's 50 poses).
    "sibenik-walk": {"config": ROOT / "configs" / "sibenik-walk.toml", "scene": "sibenik/sibenik.obj",
                     "set": ["--set", "render.width=128", "--set", "render.height=96", "--set", "camera.frames=8",
                             "--set", 'run.ray_types=["primary","shadow"]']},
}
KEY = ("case", "method", "ray_type", "bounce", "frame")
# Exact outputs: integers compared as integers, agreements as the CSV writes them (6 digits).
EXACT_INT = ("rays", "hits", "queries", "queries_visible", "qph_pairs", "qph_leaves", "pairs_rendered",
             "pairs_skipped", "box_tests", "tri_tests", "nodes_visited", "pairs_culled", "splits", "merges",
             "requeries", "merges_held", "leaves_demoted", "queries_certain")
EXACT_TEXT = ("hit_agreement", "triangle_agreement", "shadow_agreement", "frame_shadow_agreement",
              "frame_shadow_agreement_exact", "plan")
COLUMNS = list(KEY) + list(EXACT_INT) + list(EXACT_TEXT)
# Embree's agreement with truth depends on which of two tied triangles it reports, and that
# follows its ISA (BVH width, packet emulation) and the CPU (its rcp approximations): Sibenik's
# embree-packet16 triangle_agreement is 0.997396 on an AVX-512 Xeon, 0.997477 on an AVX2 EPYC and
# 0.995524 there under SSE4.2. On the rows of embree-* methods these columns are compared within
# EMBREE_TIE_TOLERANCE (2.6x the largest difference measured), every other column exactly.
EMBREE_TIE_COLUMNS = ("hit_agreement", "triangle_agreement", "shadow_agreement")
EMBREE_TIE_TOLERANCE = 0.005


def same_value(method: str, column: str, old: str, new: str) -> bool:
    """Whether a baseline cell and a new one count as equal (exactly, but for Embree's ties)."""
    if old == new:
        return True
    if method.startswith("embree-") and column in EMBREE_TIE_COLUMNS and old and new:
        try:
            return abs(float(old) - float(new)) <= EMBREE_TIE_TOLERANCE
        except ValueError:
            return False
    return False


class TrackError(Exception):
    """Bad input or a failed oqbench run: one line, exit status 2."""


def default_oqbench() -> str:
    return os.environ.get("OQBENCH_BIN") or str(ROOT / "build" / "release" / "oqbench")


def scenes_dir(arg: str | None) -> pathlib.Path:
    return pathlib.Path(arg or os.environ.get("OQBENCH_SCENES") or ROOT.parent / "shared" / "scenes")


def run_oqbench(oqbench: str, args: list[str], out: pathlib.Path, env: dict | None = None) -> None:
    cmd = [oqbench, *args, "--out", str(out), "--quiet"]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, stdin=subprocess.DEVNULL, env=env)
    except OSError as e:
        raise TrackError(f"cannot run oqbench {oqbench}: {e.strerror} (build it: scripts/bootstrap.sh, "
                         "or name it with --oqbench)") from None
    if p.returncode != 0:
        last = (p.stderr.strip().splitlines() or ["(no output)"])[-1]
        raise TrackError(f"oqbench exited {p.returncode}: {last} (command: {' '.join(cmd)})")


def plan_rows(case: str, meta: dict) -> list[dict]:
    """The ray plan of run.json as rows (method "ray_plan"): which types run, at which bounces."""
    rows = []
    plan = meta.get("ray_plan", {})
    for ray_type, p in sorted(plan.get("ray_types", {}).items()):
        bounces = p.get("bounces", [])
        text = f"run={str(p.get('run')).lower()};bounces={'-'.join(str(b) for b in bounces)}"
        rows.append({"case": case, "method": "ray_plan", "ray_type": ray_type, "bounce": "", "frame": "",
                     "plan": text})
    rows.append({"case": case, "method": "ray_plan", "ray_type": "gbuffer", "bounce": "", "frame": "",
                 "plan": "+".join(plan.get("gbuffer_channels", []))})
    return rows


def exact_rows(case: str, run_dir: pathlib.Path) -> list[dict]:
    """The gate's rows of one run: every frames.csv row reduced to its exact columns, then the plan."""
    with open(run_dir / "frames.csv", newline="") as f:
        frames = list(csv.DictReader(f))
    rows = []
    for r in frames:
        row = {"case": case, **{k: r.get(k, "") for k in KEY if k != "case"}}
        for c in EXACT_INT + EXACT_TEXT[:-1]:
            row[c] = r.get(c, "")
        rows.append(row)
    meta = json.loads((run_dir / "run.json").read_text())
    return rows + plan_rows(case, meta)


def where(run_dir: pathlib.Path) -> dict:
    """What produced a run: revision, CPU, GL renderer (the gate baseline's sidecar)."""
    meta = json.loads((run_dir / "run.json").read_text())
    return {"git_revision": meta.get("oqbench", {}).get("git_revision", ""),
            "cpu_model": meta.get("machine", {}).get("cpu_model", ""),
            "gl_renderer": meta.get("methods", {}).get("oq", {}).get("description", {}).get("gl_renderer", ""),
            "embree": meta.get("libraries", {}).get("embree", ""),
            "embree_isa_used": meta.get("libraries", {}).get("embree_isa_used", "")}


def gate_workload(oqbench: str, scenes: pathlib.Path, work: pathlib.Path, env: dict | None = None,
                  warn=print, embree_isa: str | None = None) -> tuple[list[dict], list[str], dict]:
    """Runs every gate case; returns its rows, the cases skipped (scene missing) and where it ran.
    embree_isa: run Embree's kernels of that ISA ([reference] embree_isa) instead of the CPU's own."""
    rows, skipped, origin = [], [], {}
    isa = ["--set", f'reference.embree_isa="{embree_isa}"'] if embree_isa else []
    for case, spec in GATE_CASES.items():
        if spec["scene"] and not (scenes / spec["scene"]).is_file():
            skipped.append(case)
            warn(f"perf_track.py: warning: {case}: {scenes / spec['scene']} not found; case skipped")
            continue
        args = (["run", str(spec["config"])] if spec["config"] else []) + ["--scenes", str(scenes)]
        out = work / case
        run_oqbench(oqbench, args + GATE_COMMON + isa + spec["set"], out, env)
        rows += exact_rows(case, out)
        origin = where(out)
    return rows, skipped, origin


def read_text(path: pathlib.Path) -> str:
    """summarize.read_text, with its errors as TrackError."""
    try:
        return summarize.read_text(path)
    except summarize.InputError as e:
        raise TrackError(str(e)) from None


def read_rows(path: pathlib.Path) -> list[dict]:
    if not path.is_file():
        raise TrackError(f"{path}: no such baseline (write one with `perf_track.py gate --update`)")
    reader = csv.DictReader(io.StringIO(read_text(path), newline=""))
    rows, seen = [], {}
    try:
        missing = [c for c in KEY if c not in (reader.fieldnames or [])]
        if missing:
            raise TrackError(f"{path}:1: missing column(s) {', '.join(missing)}")
        for r in reader:
            where = f"{path}:{reader.line_num}"
            extra = r.pop(None, None)
            if extra is not None or None in r.values():
                n = len(reader.fieldnames) + len(extra) if extra is not None else sum(v is not None for v in r.values())
                raise TrackError(f"{where}: {n} fields, the header has {len(reader.fieldnames)}")
            row = {c: r.get(c) or "" for c in COLUMNS}
            for c in EXACT_INT:
                if row[c] and not re.fullmatch(r"-?[0-9]+", row[c]):
                    raise TrackError(f"{where}: {c}: {row[c]!r} is not an integer")
            key = key_of(row)
            if key in seen:
                raise TrackError(f"{where}: the row of {', '.join(key)} again (first on line {seen[key]})")
            seen[key] = reader.line_num
            rows.append(row)
    except csv.Error as e:
        raise TrackError(f"{path}:{reader.line_num}: {e}") from None
    return rows


def write_rows(path: pathlib.Path, rows: list[dict]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow({c: r.get(c, "") for c in COLUMNS})


def key_of(r: dict) -> tuple:
    return tuple(r[k] for k in KEY)


def diff_rows(old: list[dict], new: list[dict], skipped: list[str] = ()) -> list[dict]:
    """What moved: one entry per (row key, column) that differs, plus rows only on one side. Rows
    of skipped cases are not compared."""
    old_by = {key_of(r): r for r in old if r["case"] not in skipped}
    new_by = {key_of(r): r for r in new}
    moved = []
    for k in list(old_by) + [k for k in new_by if k not in old_by]:
        a, b = old_by.get(k), new_by.get(k)
        if a is None or b is None:
            moved.append({"key": k, "column": "(row)", "old": "present" if a else "absent",
                          "new": "present" if b else "absent", "ratio": ""})
            continue
        for c in EXACT_INT + EXACT_TEXT:
            if not same_value(k[1], c, a.get(c) or "", b.get(c) or ""):
                ratio = ""
                if c in EXACT_INT and a.get(c) and b.get(c) and int(a[c]) != 0:
                    ratio = f"{int(b[c]) / int(a[c]):.6g}"
                moved.append({"key": k, "column": c, "old": a.get(c) or "-", "new": b.get(c) or "-",
                              "ratio": ratio})
    return moved


def moved_table(moved: list[dict], limit: int = 60) -> str:
    headers = ["case", "method", "ray_type", "bounce", "frame", "column", "old", "new", "new/old"]
    rows = [[*map(str, m["key"]), m["column"], m["old"], m["new"], m["ratio"]] for m in moved[:limit]]
    table = summarize.text_table(headers, ["<"] * 6 + [">"] * 3, rows)
    return table + (f"\n... and {len(moved) - limit} more" if len(moved) > limit else "")


def cmd_gate(args) -> int:
    scenes = scenes_dir(args.scenes)
    baseline = pathlib.Path(args.baseline)
    old = None if args.update else read_rows(baseline)
    with tempfile.TemporaryDirectory(prefix="perf-gate-") as tmp:
        work = pathlib.Path(args.work) if args.work else pathlib.Path(tmp)
        rows, skipped, origin = gate_workload(args.oqbench, scenes, work,
                                              warn=lambda m: print(m, file=sys.stderr, flush=True),
                                              embree_isa=args.embree_isa)
    sidecar = baseline.with_suffix(".json")
    if args.update:
        if skipped:
            raise TrackError(f"refusing to write a baseline without the case(s) {', '.join(skipped)} "
                             f"(scenes in {scenes})")
        write_rows(baseline, rows)
        sidecar.write_text(json.dumps(dict(origin, date_utc=time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
                                           command="python3 scripts/perf_track.py gate --update",
                                           cases=list(GATE_CASES)), indent=1) + "\n")
        print(f"wrote {baseline}: {len(rows)} rows; commit it with the change that moved the work")
        return 0
    moved = diff_rows(old, rows, skipped)
    if sidecar.is_file():
        then = json.loads(sidecar.read_text())
        for k, label in (("gl_renderer", "GL renderer"), ("embree", "Embree"), ("cpu_model", "CPU")):
            if then.get(k) and then[k] != origin.get(k):
                print(f"note: {label} differs from the baseline's ({then[k]!r} there, {origin.get(k)!r} here): "
                      "the counters are exact for one GL implementation; see docs/performance-tracking.md",
                      file=sys.stderr)
    cases = ", ".join(c for c in GATE_CASES if c not in skipped)
    if moved:
        print(f"FAIL: the work moved in {len(moved)} place(s) against {baseline} (cases: {cases}):\n")
        print(moved_table(moved))
        print("\nIf the change is intended, run `python3 scripts/perf_track.py gate --update` and commit "
              f"{baseline.relative_to(ROOT) if baseline.is_relative_to(ROOT) else baseline} with it, "
              "saying why the work moved.")
        return 1
    print(f"ok: {len(rows)} rows equal {baseline} (cases: {cases})"
          + (f"; skipped: {', '.join(skipped)}" if skipped else ""))
    return 0


# ---- timing ------------------------------------------------------------------------------------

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
    """One repetition's figure. Absolute: the fastest frame (a static view repeats the same work
    every frame, and interference from a shared machine only ever adds time). Normalized: the
    median over frames of the time divided by the `normalize` method's in the same frame (the
    methods alternate frame by frame, so a slow phase of the machine slows both)."""
    mine = times[key]
    if not normalize:
        return min(mine.values())
    ref = times.get((normalize, key[1], key[2]))
    if not ref:
        return None
    return statistics.median(ms / ref[f] for f, ms in mine.items() if f in ref and ref[f] > 0)


def sample_key(case: str, method: str, ray_type: str, bounce: int) -> str:
    return f"{case}/{method}/{TOTAL}" if ray_type == TOTAL else f"{case}/{method}/{ray_type}/{bounce}"


def measure(args) -> dict:
    """Runs the timing workload args.reps times, the cases interleaved (rep 1 of every case, then
    rep 2, ...), and returns every repetition's per-frame median per case x method x ray type, the
    in-process ratios of each repetition, and where it ran."""
    scenes = scenes_dir(args.scenes)
    cases = args.cases or ["default-room"]
    for c in cases:
        if c not in TIME_CASES:
            raise TrackError(f"--case {c}: unknown (known: {', '.join(TIME_CASES)})")
        spec = TIME_CASES[c]
        if spec["scene"] and not (scenes / spec["scene"]).is_file():
            raise TrackError(f"--case {c}: {scenes / spec['scene']} not found")
    samples, ratios, absolute = {}, {}, {}
    common = ["--set", f"render.width={args.width}", "--set", f"render.height={args.height}",
              "--set", f"camera.frames={args.frames}", "--set", "run.validate=false",
              "--set", "run.methods=" + json.dumps(args.methods),
              "--set", "run.ray_types=" + json.dumps(args.ray_types)]
    with tempfile.TemporaryDirectory(prefix="perf-time-") as tmp:
        for rep in range(args.reps):
            for case in cases:
                spec = TIME_CASES[case]
                out = pathlib.Path(tmp) / f"{case}-{rep}"
                run_args = (["run", str(spec["config"])] if spec["config"] else []) + ["--scenes", str(scenes)]
                run_oqbench(args.oqbench, run_args + common + spec["set"], out)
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
                        samples.setdefault(name, []).append(value)
                        absolute.setdefault(name, []).append(repetition_sample(times, key, None))
                for a, b in RATIOS:
                    for (method, ray_type, bounce) in times:
                        if method == a and (b, ray_type, bounce) in times:
                            ratios.setdefault(sample_key(case, f"{a}/{b}", ray_type, bounce), []).append(
                                repetition_sample(times, (a, ray_type, bounce), b))
                meta = json.loads((out / "run.json").read_text())
        machine = meta.get("machine", {})
        renderer = meta.get("methods", {}).get("oq", {}).get("description", {}).get("gl_renderer", "")
    return {"samples": samples, "ratios": ratios, "absolute_ms": absolute, "reps": args.reps, "frames": args.frames,
            "normalize": args.normalize or "",
            "skip_frames": args.skip_frames, "size": [args.width, args.height],
            "git_revision": meta.get("oqbench", {}).get("git_revision", ""),
            "machine": machine.get("cpu_model", platform.processor()), "hostname": machine.get("hostname", ""),
            "gl_renderer": renderer, "date_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}


def mad(values: list[float]) -> float:
    m = statistics.median(values)
    return statistics.median(abs(v - m) for v in values)


def bootstrap_ratio(base: list[float], new: list[float], resamples: int = 4000, seed: int = 1) -> tuple:
    """A percentile bootstrap 95% interval of median(new) / median(base) (fixed seed: the same
    samples give the same interval)."""
    rng = random.Random(seed)
    ratios = sorted(statistics.median(rng.choices(new, k=len(new))) /
                    statistics.median(rng.choices(base, k=len(base))) for _ in range(resamples))
    return ratios[int(0.025 * resamples)], ratios[int(0.975 * resamples) - 1]


def verdict(base: list[float], new: list[float], threshold: float) -> tuple[str, float, float, float]:
    """From the median time ratio r = new / base and its 95% bootstrap interval [lo, hi]:
      regression   r > 1 + threshold and lo > 1 (slower by more than the threshold, and surely slower)
      improvement  r < 1 - threshold and hi < 1
      no change    |r - 1| <= threshold, measured precisely enough to have seen a change of the
                   threshold (hi - lo <= 2 threshold)
      too noisy    anything else (the samples cannot tell); also with fewer than 3 samples a side."""
    if len(base) < 3 or len(new) < 3:
        return "too noisy", float("nan"), float("nan"), float("nan")
    r = statistics.median(new) / statistics.median(base)
    lo, hi = bootstrap_ratio(base, new)
    if r > 1 + threshold and lo > 1:
        return "regression", r, lo, hi
    if r < 1 - threshold and hi < 1:
        return "improvement", r, lo, hi
    if abs(r - 1) <= threshold and hi - lo <= 2 * threshold:
        return "no change", r, lo, hi
    return "too noisy", r, lo, hi


def timing_table(result: dict, baseline: dict | None, threshold: float) -> tuple[str, list[str]]:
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
                name, r, lo, hi = verdict(b, v, threshold)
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
    return summarize.text_table(headers, ["<"] + [">"] * (len(headers) - 2) + ["<"], rows), verdicts


def cmd_time(args) -> int:
    args.rename = {}
    for r in args.as_:
        new, eq, old = r.partition("=")
        if not eq or not new or not old:
            raise TrackError(f"--as {r!r}: expected MEASURED=AS (e.g. embree-packet8=embree-packet16)")
        args.rename[new] = old
    baseline = None
    if args.baseline:
        try:
            baseline = json.loads(pathlib.Path(args.baseline).read_text())
        except (OSError, json.JSONDecodeError) as e:
            raise TrackError(f"{args.baseline}: {e}") from None
    if args.normalize == "auto":
        args.normalize = "embree-single" if "embree-single" in args.methods else None
    elif args.normalize == "none":
        args.normalize = None
    if args.normalize and args.normalize not in args.methods:
        raise TrackError(f"--normalize {args.normalize}: not among --methods ({','.join(args.methods)})")
    if baseline and baseline.get("normalize", "") != (args.normalize or ""):
        raise TrackError(f"{args.baseline}: normalized by {baseline.get('normalize') or 'nothing'}, this run by "
                         f"{args.normalize or 'nothing'}: the samples do not compare")
    result = measure(args)
    if args.out:
        pathlib.Path(args.out).write_text(json.dumps(result, indent=1, sort_keys=True) + "\n")
    table, verdicts = timing_table(result, baseline, args.threshold)
    unit = f"time / {result['normalize']}'s" if result["normalize"] else "ms (fastest frame)"
    print(f"samples: {unit}; {result['reps']} repetitions x {result['frames']} frames ({result['skip_frames']} skipped), "
          f"{result['size'][0]}x{result['size'][1]}, {result['machine']}, {result['gl_renderer'] or 'no GL'}")
    if baseline:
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


# ---- history, exports, dashboard --------------------------------------------------------------

HISTORY_COUNTERS = ("queries", "queries_visible", "qph_pairs", "qph_leaves", "pairs_rendered", "pairs_skipped",
                    "box_tests", "tri_tests", "nodes_visited")


def history_entry(run_dir: str, case: str | None, machine: str | None, skip_frames: int) -> dict:
    """One history line for a complete oqbench run folder: where and what ran, and per method x ray
    type x bounce its figures (times, rate, agreements) and per-frame counter means."""
    try:
        run = summarize.load_run(run_dir)
    except summarize.InputError as e:
        raise TrackError(str(e)) from None
    meta = run.meta
    if meta.get("status") != "complete":
        raise TrackError(f"{run_dir}/run.json: status {meta.get('status')!r}: record only complete runs")
    records = summarize.summarize_run(run, skip_frames)
    width, height = meta.get("config", {}).get("render", {}).get("width"), meta.get("config", {}).get("render", {}).get("height")
    oq = meta.get("methods", {}).get("oq", {}).get("description", {})
    figures = []
    for r in records:
        figures.append({
            "method": r["method"], "ray_type": r["ray_type"], "bounce": r["bounce"], "frames": r["frames"],
            "rays_per_frame": r["rays_per_frame"], "cast_ms_median": r["cast_ms_median"],
            "cast_ms_mean": r["cast_ms_mean"], "cast_ms_min": r["cast_ms_min"], "mrays_s": r["mrays_s"],
            "min_hit_agreement": r["min_hit_agreement"], "min_shadow_agreement": r["min_shadow_agreement"],
            "min_psnr_db": r["min_psnr_db"] if r["min_psnr_db"] is None or r["min_psnr_db"] != float("inf") else "inf",
            "counters": {c: r[c] for c in HISTORY_COUNTERS if r.get(c) is not None}})
    return {"revision": meta.get("oqbench", {}).get("git_revision", ""),
            "dirty": meta.get("oqbench", {}).get("git_dirty"),
            "date_utc": meta.get("updated_utc") or meta.get("started_utc", ""),
            "machine": machine or meta.get("machine", {}).get("cpu_model", ""),
            "hostname": meta.get("machine", {}).get("hostname", ""),
            "gl_renderer": oq.get("gl_renderer", ""),
            "case": case or f"{meta.get('scene', {}).get('name', 'scene')}-{width}x{height}",
            "run": str(pathlib.Path(run_dir).resolve()), "figures": figures}


def read_history(path: pathlib.Path) -> list[dict]:
    if not path.is_file():
        return []
    entries = []
    for n, line in enumerate(read_text(path).split("\n"), 1):
        if not line.strip():
            continue
        try:
            entry = json.loads(line)
        except json.JSONDecodeError as e:
            raise TrackError(f"{path}:{n}: not JSON: {e.msg}") from None
        check_history_entry(entry, f"{path}:{n}")
        entries.append(entry)
    return entries


# What `record` writes on a history line, and the JSON type export and html rely on: str, int,
# "number" (int or float), "number?" (a number or null), bool? (true, false or null).
HISTORY_SHAPE = {"revision": "str", "dirty": "bool?", "date_utc": "str", "machine": "str", "hostname": "str",
                 "gl_renderer": "str", "case": "str", "run": "str", "figures": "list"}
FIGURE_SHAPE = {"method": "str", "ray_type": "str", "bounce": "int", "frames": "int", "rays_per_frame": "number?",
                "cast_ms_median": "number?", "cast_ms_mean": "number?", "cast_ms_min": "number?",
                "mrays_s": "number?", "min_hit_agreement": "number?", "min_shadow_agreement": "number?",
                "min_psnr_db": "psnr", "counters": "dict"}


# Set together by `record` (a group that cast rays) or all null (one that did not).
TIMED_FIGURES = ("cast_ms_median", "cast_ms_mean", "cast_ms_min", "mrays_s")


def _is(value, kind: str) -> bool:
    number = isinstance(value, (int, float)) and not isinstance(value, bool)
    return {"str": isinstance(value, str), "int": isinstance(value, int) and not isinstance(value, bool),
            "number": number, "number?": value is None or number, "bool?": value is None or isinstance(value, bool),
            "list": isinstance(value, list), "dict": isinstance(value, dict),
            "psnr": value is None or value == "inf" or number}[kind]


def check_history_entry(entry, where: str) -> None:
    """TrackError naming the line and key unless `entry` has the shape `record` writes."""
    def check(obj, shape, prefix):
        if not isinstance(obj, dict):
            raise TrackError(f"{where}: {prefix or 'the line'}: expected an object")
        for key, kind in shape.items():
            if key not in obj:
                raise TrackError(f"{where}: {prefix}{key}: missing")
            if not _is(obj[key], kind):
                raise TrackError(f"{where}: {prefix}{key}: {json.dumps(obj[key])[:40]} is not of type {kind}")
    check(entry, HISTORY_SHAPE, "")
    for i, f in enumerate(entry["figures"]):
        check(f, FIGURE_SHAPE, f"figures[{i}].")
        timed = [f[k] is not None for k in TIMED_FIGURES]
        if any(timed) and not all(timed):
            raise TrackError(f"{where}: figures[{i}]: {', '.join(TIMED_FIGURES)} are all numbers or all null "
                             f"(a group that cast rays, or one that did not)")
        for c, v in f["counters"].items():
            if not _is(v, "number"):
                raise TrackError(f"{where}: figures[{i}].counters.{c}: {json.dumps(v)[:40]} is not a number")


def cmd_record(args) -> int:
    path = pathlib.Path(args.history)
    history = read_history(path)
    for run_dir in args.runs:
        e = history_entry(run_dir, args.case, args.machine, args.skip_frames)
        key = (e["revision"], e["machine"], e["case"])
        history = [h for h in history if (h.get("revision"), h.get("machine"), h.get("case")) != key] + [e]
        print(f"recorded {e['case']} at {e['revision'][:12] or '?'} on {e['machine'] or '?'} ({len(e['figures'])} figures)")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("".join(json.dumps(h, sort_keys=True) + "\n" for h in history))
    return 0


def latest(history: list[dict], revision: str | None) -> list[dict]:
    """The entries of one revision (default: the last recorded), one per machine x case."""
    if not history:
        raise TrackError("the history is empty")
    rev = revision or history[-1]["revision"]
    entries = [h for h in history if h["revision"].startswith(rev)]
    if not entries:
        raise TrackError(f"revision {rev} is not in the history")
    return entries


def bench_name(e: dict, f: dict) -> str:
    return f"{e['case']}/{f['method']}/{f['ray_type']}/{f['bounce']}"


def cpu_caches() -> list[dict]:
    """Google Benchmark's context.caches, from sysfs (empty where it is not there)."""
    caches = []
    for d in sorted(pathlib.Path("/sys/devices/system/cpu/cpu0/cache").glob("index*")):
        try:
            size = (d / "size").read_text().strip()
            mult = {"K": 1024, "M": 1024 * 1024}.get(size[-1], 1)
            shared = (d / "shared_cpu_list").read_text().strip()
            sharing = sum(int(b) - int(a) + 1 for a, _, b in (p.partition("-") if "-" in p else (p, "", p)
                                                               for p in shared.split(",")))
            caches.append({"type": (d / "type").read_text().strip(), "level": int((d / "level").read_text()),
                           "size": int(size.rstrip("KM")) * mult, "num_sharing": sharing})
        except (OSError, ValueError):
            continue
    return caches


def export_gbench(entries: list[dict]) -> dict:
    """Google Benchmark's JSON: one benchmark per case/method/ray type/bounce (real_time = median cast
    ms), and every counter, rate and agreement as a benchmark of its own (compare.py and the
    trackers reading this format ignore extra keys of an entry)."""
    e0 = entries[0]
    out = {"context": {"date": e0["date_utc"], "host_name": e0["hostname"], "executable": "oqbench",
                       "num_cpus": os.cpu_count() or 1, "mhz_per_cpu": 0, "cpu_scaling_enabled": False,
                       "caches": cpu_caches(), "library_build_type": "release", "oqbench_revision": e0["revision"],
                       "machine": e0["machine"], "gl_renderer": e0["gl_renderer"]},
           "benchmarks": []}
    for e in entries:
        for f in e["figures"]:
            if f["cast_ms_median"] is None:
                continue
            name = bench_name(e, f)
            base = {"run_type": "iteration", "repetitions": 1, "repetition_index": 0, "threads": 1,
                    "iterations": f["frames"]}
            out["benchmarks"].append({"name": name, "run_name": name, **base, "real_time": f["cast_ms_median"],
                                      "cpu_time": f["cast_ms_median"], "time_unit": "ms"})
            extra = dict(f["counters"], mrays_s=f["mrays_s"])
            for k, v in extra.items():
                if v is None:
                    continue
                out["benchmarks"].append({"name": f"{name}/{k}", "run_name": f"{name}/{k}", **base, "real_time": v,
                                          "cpu_time": v, "time_unit": "ns", "label": f"{k} (a count, not a time)"})
    return out


def export_bencher(entries: list[dict]) -> dict:
    """Bencher Metric Format: a benchmark per case/method/ray type/bounce, a measure per figure."""
    out = {}
    for e in entries:
        for f in e["figures"]:
            if f["cast_ms_median"] is None:
                continue
            m = {"latency": {"value": f["cast_ms_median"] * 1e6, "lower_value": f["cast_ms_min"] * 1e6},
                 "throughput": {"value": f["mrays_s"]}}
            for k, v in f["counters"].items():
                m[k.replace("_", "-")] = {"value": v}
            out[bench_name(e, f)] = m
    return out


def export_gab(entries: list[dict]) -> list[dict]:
    """github-action-benchmark's customSmallerIsBetter: times in ms, the counters as their own entries."""
    out = []
    for e in entries:
        for f in e["figures"]:
            if f["cast_ms_median"] is None:
                continue
            name = bench_name(e, f)
            out.append({"name": name, "unit": "ms", "value": f["cast_ms_median"],
                        "extra": f"{e['machine']}; {e['gl_renderer']}; {f['frames']} frames; revision {e['revision'][:12]}"})
            for k, v in f["counters"].items():
                out.append({"name": f"{name} {k}", "unit": "count", "value": v})
    return out


def cmd_export(args) -> int:
    entries = latest(read_history(pathlib.Path(args.history)), args.revision)
    doc = {"gbench": export_gbench, "bencher": export_bencher, "gab": export_gab}[args.format](entries)
    text = json.dumps(doc, indent=1) + "\n"
    if args.out:
        pathlib.Path(args.out).write_text(text)
        print(f"wrote {args.out}: {args.format}, revision {entries[0]['revision'][:12]}, {len(entries)} case(s)")
    else:
        sys.stdout.write(text)
    return 0


HTML_HEAD = """<!doctype html><html><head><meta charset="utf-8"><title>oqbench performance</title><style>
body{font-family:sans-serif;margin:1.5em;max-width:1200px} table{border-collapse:collapse;margin:.5em 0 1.5em}
td,th{border:1px solid #ccc;padding:2px 6px;font-size:13px;text-align:right} th{background:#eee}
td:first-child,th:first-child{text-align:left} .plots{display:flex;flex-wrap:wrap;gap:1em} figure{margin:0}
</style></head><body>
"""


def svg_plot(title: str, revisions: list[str], series: dict, ylabel: str) -> str:
    """A line plot of `series` (label -> values per revision) as inline SVG (matplotlib)."""
    import io
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5.6, 3.2))
    x = list(range(len(revisions)))
    for label, values in sorted(series.items()):
        pts = [(i, v) for i, v in zip(x, values) if v is not None]
        if pts:
            ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", label=label)
    ax.set_xticks(x, [r[:7] for r in revisions], rotation=45, fontsize=7)
    ax.set_title(title, fontsize=10)
    ax.set_ylabel(ylabel, fontsize=8)
    ax.grid(alpha=0.3)
    top = max((v for vals in series.values() for v in vals if v is not None), default=1.0)
    ax.set_ylim(0, 1.08 * top if top > 0 else 1.0)  # from zero, the highest point inside the frame
    if series:
        ax.legend(fontsize=6)
    fig.tight_layout()
    buf = io.StringIO()
    fig.savefig(buf, format="svg")
    plt.close(fig)
    text = buf.getvalue()
    return text[text.index("<svg"):]


def cmd_html(args) -> int:
    import html as esc
    history = read_history(pathlib.Path(args.history))
    if not history:
        raise TrackError(f"{args.history}: the history is empty")
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    parts = [HTML_HEAD, "<h1>oqbench performance</h1>",
             f"<p>{len(history)} recorded run(s), {len({h['revision'] for h in history})} revision(s).</p>"]
    for (machine, case) in sorted({(h["machine"], h["case"]) for h in history}):
        entries = [h for h in history if (h["machine"], h["case"]) == (machine, case)]
        revisions = [h["revision"] for h in entries]
        parts.append(f"<h2>{esc.escape(case)} <small>on {esc.escape(machine)}</small></h2><div class=plots>")
        keys = sorted({(f["method"], f["ray_type"], f["bounce"]) for h in entries for f in h["figures"]
                       if f["cast_ms_median"] is not None})
        times = {f"{m} {t}/{b}": [next((f["cast_ms_median"] for f in h["figures"]
                                       if (f["method"], f["ray_type"], f["bounce"]) == (m, t, b)), None)
                                 for h in entries] for m, t, b in keys}
        parts.append(f"<figure>{svg_plot('median cast ms per frame', revisions, times, 'ms')}</figure>")
        for counter in ("queries", "box_tests", "tri_tests"):
            series = {f"{m} {t}/{b}": [next((f["counters"].get(counter) for f in h["figures"]
                                            if (f["method"], f["ray_type"], f["bounce"]) == (m, t, b)), None)
                                      for h in entries] for m, t, b in keys}
            series = {k: v for k, v in series.items() if any(x is not None for x in v)}
            if series:
                parts.append(f"<figure>{svg_plot(counter + ' per frame', revisions, series, 'count')}</figure>")
        last = entries[-1]
        parts.append("</div><h3>latest: " + esc.escape(last["revision"][:12]) + f", {esc.escape(last['date_utc'])}, "
                     f"{esc.escape(last['gl_renderer'])} - <a href=\"file://{esc.escape(last['run'])}\">run folder</a></h3>")
        parts.append("<table><tr><th>method</th><th>rays</th><th>bounce</th><th>median ms</th><th>MRays/s</th>"
                     "<th>queries</th><th>box tests</th><th>tri tests</th><th>min agreement</th></tr>")
        for f in last["figures"]:
            agree = f["min_shadow_agreement"] if f["ray_type"] == "shadow" else f["min_hit_agreement"]
            cells = [f["method"], f["ray_type"], f["bounce"], f["cast_ms_median"], f["mrays_s"],
                     f["counters"].get("queries"), f["counters"].get("box_tests"), f["counters"].get("tri_tests"), agree]
            parts.append("<tr>" + "".join(f"<td>{esc.escape(summarize.fmt_value(c, 'text') if not isinstance(c, float) else f'{c:.4g}')}</td>"
                                          for c in cells) + "</tr>")
        parts.append("</table><p>runs: " + ", ".join(
            f"<a href=\"file://{esc.escape(h['run'])}\">{esc.escape(h['revision'][:7])}</a>" for h in entries) + "</p>")
    parts.append("</body></html>\n")
    (out / "index.html").write_text("\n".join(parts))
    print(f"wrote {out / 'index.html'}")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    g = sub.add_parser("gate", help="exact work counters against results/ci/counters.csv")
    g.add_argument("--update", action="store_true", help="write the baseline instead of checking it")
    g.add_argument("--oqbench", default=default_oqbench(), metavar="PATH")
    g.add_argument("--baseline", default=str(DEFAULT_BASELINE), metavar="CSV")
    g.add_argument("--scenes", metavar="DIR", help="scene folder (default: $OQBENCH_SCENES, else ../shared/scenes)")
    g.add_argument("--work", metavar="DIR", help="keep the gate's runs here (default: a temporary folder)")
    g.add_argument("--embree-isa", metavar="ISA", help="run Embree's kernels of this ISA (sse2, sse4.2, avx, avx2, "
                   "avx512; [reference] embree_isa) instead of the CPU's own: the gate must pass under each")
    g.set_defaults(func=cmd_gate)
    t = sub.add_parser("time", help="timing samples, robust spreads, verdicts against a baseline")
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
    t.add_argument("--out", metavar="JSON", help="write the samples (a baseline for later runs)")
    t.add_argument("--as", dest="as_", action="append", default=[], metavar="MEASURED=AS",
                   help="file a method's samples under another name (compare one method against another)")
    t.set_defaults(func=cmd_time)
    r = sub.add_parser("record", help="append complete runs to a JSON-lines history")
    r.add_argument("runs", nargs="+", metavar="RUN_DIR")
    r.add_argument("--history", required=True, metavar="FILE")
    r.add_argument("--case", help="case name (default: <scene>-<width>x<height>)")
    r.add_argument("--machine", help="machine name (default: run.json's CPU model)")
    r.add_argument("--skip-frames", type=int, default=0, metavar="K")
    r.set_defaults(func=cmd_record)
    e = sub.add_parser("export", help="the history's latest revision for other trackers")
    e.add_argument("--history", required=True, metavar="FILE")
    e.add_argument("--format", required=True, choices=["gbench", "bencher", "gab"])
    e.add_argument("--revision", help="a revision (prefix) of the history (default: the last)")
    e.add_argument("--out", metavar="FILE", help="default: standard output")
    e.set_defaults(func=cmd_export)
    h = sub.add_parser("html", help="a static dashboard of the history")
    h.add_argument("--history", required=True, metavar="FILE")
    h.add_argument("--out", required=True, metavar="DIR")
    h.set_defaults(func=cmd_html)
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except TrackError as e:
        print(f"perf_track.py: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
