"""A run against a committed performance baseline (`oqtools perf check`).

    oqtools perf check RUN_DIR --baseline results/baseline-NAME.csv [--tolerance 0.15] [--skip-frames K]
    oqtools perf check RUN_DIR --baseline results/baseline-NAME.csv --write-baseline

Compares every scene x method x ray type x bounce of the baseline with the run (a baseline
written before the bounce column counts as bounce 0): FAIL where MRays/s dropped by more than the
tolerance (default 15%), where an agreement with the ground truth fell below the baseline's
minimum, where the image's minimum PSNR against the ground truth fell more than --psnr-tolerance
dB (default 0.5) below the baseline's (inf, identical images, counts as above any finite value),
where the baseline's row is missing from the run, or where the run's resolution or rays per frame
differ (another workload, not comparable; this includes a ray type cast in one and not in the
other). Rows of a ray type the scene cannot produce (0 rays) pass when they have 0 rays in both.
Exit status 0 when every row passes, 1 on a regression, 2 on bad input. Prints a table either
way. Standard library only.
"""
from __future__ import annotations

import csv
import io
import pathlib

from ..common import InputError, agreement, atomic_write, csv_cell, fmt_value, read_text, text_table, utc_now
from ..runs import Run, load_run, provenance, summarize_run

BASELINE_FIELDS = ("scene", "method", "ray_type", "bounce", "width", "height", "rays_per_frame", "frames",
                   "clock", "mrays_s", "cast_ms_mean", "min_hit_agreement", "min_triangle_agreement",
                   "min_shadow_agreement", "min_psnr_db", "git_revision", "cpu_model", "gl_renderer",
                   "embree_isa", "created_utc")
AGREEMENTS = ("hit", "triangle", "shadow")  # min_<kind>_agreement, each checked where the baseline has it
DEFAULT_PSNR_TOLERANCE = 0.5  # dB: the exact methods repeat their images bit for bit
AGREEMENT_EPSILON = 1e-9  # agreements are ray fractions: equal runs give equal numbers


def baseline_provenance(run: Run) -> dict:
    """The baseline's record of what produced a run (runs.provenance; embree_isa: the ISA of
    Embree's kernels, as another one emulates other packet widths, docs/reference-tracers.md)."""
    info = provenance(run.meta)
    return {"git_revision": info["git_revision"], "cpu_model": info["cpu_model"],
            "gl_renderer": info["gl_renderer"], "embree_isa": info["embree_isa_used"]}


def write_baseline(path: pathlib.Path, run: Run, records: list[dict]) -> None:
    if run.meta.get("status") not in (None, "complete"):
        raise InputError(f"{run.path}: run is {run.meta.get('status')}; a baseline needs a complete run")
    info = dict(baseline_provenance(run), created_utc=utc_now())
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_write(path, newline="") as f:
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow(BASELINE_FIELDS)
        for rec in records:
            writer.writerow([csv_cell(info.get(k, rec.get(k))) for k in BASELINE_FIELDS])


def _float(text: str, where: str, column: str) -> float | None:
    if text in ("", None):
        return None
    try:
        return float(text)
    except ValueError:
        raise InputError(f"{where}: {column}: {text!r} is not a number") from None


def _bounce(text: str | None, where: str) -> int:
    if text in ("", None):
        return 0  # a baseline from before the bounce column: primary and shadow rays, bounce 0
    try:
        return int(text)
    except ValueError:
        raise InputError(f"{where}: bounce: {text!r} is not an integer") from None


def read_baseline(path: pathlib.Path) -> list[dict]:
    if not path.is_file():
        raise InputError(f"{path}: no such baseline (write one with --write-baseline)")
    reader = csv.DictReader(io.StringIO(read_text(path), newline=""))
    try:
        missing = [c for c in ("scene", "method", "ray_type", "mrays_s") if c not in (reader.fieldnames or [])]
        if missing:
            raise InputError(f"{path}:1: missing column(s) {', '.join(missing)}")
        rows = []
        for line_no, row in enumerate(reader, start=2):
            where = f"{path}:{line_no}"
            for column in ("width", "height", "rays_per_frame", "mrays_s", "min_hit_agreement",
                           "min_triangle_agreement", "min_shadow_agreement", "min_psnr_db", "cast_ms_mean"):
                row[column] = _float(row.get(column), where, column)
            row["bounce"] = _bounce(row.get("bounce"), where)
            # Only a ray type that was not cast (0 rays per frame) has no rate.
            if row["mrays_s"] is None and row["rays_per_frame"] != 0:
                raise InputError(f"{where}: mrays_s is empty")
            rows.append(row)
    except csv.Error as e:
        raise InputError(f"{path}:{reader.line_num}: {e}") from None
    if not rows:
        raise InputError(f"{path}: no rows")
    return rows


def _workload_problems(b: dict, r: dict) -> list[str]:
    """Why the run's row is another workload than the baseline's: resolution, rays per frame."""
    if (b["width"], b["height"]) != (None, None) and (b["width"], b["height"]) != (r["width"], r["height"]):
        return [f"resolution {r['width']}x{r['height']}, baseline {b['width']:.0f}x{b['height']:.0f}"]
    if b["rays_per_frame"] is not None and abs(r["rays_per_frame"] - b["rays_per_frame"]) > 0.5:
        return [f"{r['rays_per_frame']:.0f} rays/frame, baseline {b['rays_per_frame']:.0f}"]
    return []


def _accuracy_problems(b: dict, r: dict, psnr_tolerance: float) -> list[str]:
    """Agreements below the baseline's minimum; a PSNR more than psnr_tolerance dB below its."""
    problems = []
    for kind in AGREEMENTS:
        base, run = b[f"min_{kind}_agreement"], r[f"min_{kind}_agreement"]
        if base is None:
            continue
        if run is None:
            problems.append(f"{kind} agreement not measured (run.validate off?)")
        elif run < base - AGREEMENT_EPSILON:
            problems.append(f"{kind} agreement {run:.6f} below the baseline's {base:.6f}")
    base_psnr, run_psnr = b["min_psnr_db"], r["min_psnr_db"]
    if base_psnr is not None:
        if run_psnr is None:
            problems.append("PSNR not measured (run.validate off?)")
        elif run_psnr < base_psnr - psnr_tolerance:
            problems.append(f"PSNR {run_psnr:.2f} dB below the baseline's {base_psnr:.2f} dB "
                            f"(tolerance {psnr_tolerance:g} dB)")
    return problems


def _verdict(res: dict, b: dict, r: dict, tolerance: float, psnr_tolerance: float) -> None:
    """Fills res (the verdict of the baseline's row b) from the run's row r."""
    problems = _workload_problems(b, r)
    res["run_mrays_s"] = r["mrays_s"]
    if b["mrays_s"] is None or not r["rays_per_frame"]:
        # No rays in the baseline or in the run (a ray type the scene cannot produce, or a
        # bounce no ray reaches): passes only when both have none (else the rays per frame
        # differ, reported above).
        res["ok"] = not problems
        res["why"] = "; ".join(problems) or "0 rays per frame in the run and the baseline"
        return
    if r["mrays_s"] is not None and b["mrays_s"] > 0:
        res["change"] = r["mrays_s"] / b["mrays_s"] - 1.0
        if res["change"] < -tolerance:
            problems.append(f"MRays/s {-res['change']:.1%} lower (tolerance {tolerance:.0%})")
    elif r["mrays_s"] is None:
        problems.append("no cast time")
    problems += _accuracy_problems(b, r, psnr_tolerance)
    # The agreement that fits the ray type (hits, or occlusion for shadow rays) is shown.
    res["base_agreement"], res["run_agreement"] = agreement(b), agreement(r)
    res["ok"] = not problems
    notes = []
    if b.get("clock") and r["clock"] != b["clock"]:
        notes.append(f"clock {r['clock']}, baseline {b['clock']}")
    if not problems and res["change"] is not None and res["change"] > tolerance:
        notes.append(f"{res['change']:.0%} faster: consider --write-baseline")
    res["why"] = "; ".join(problems + notes)


def compare(baseline: list[dict], records: list[dict], tolerance: float,
            psnr_tolerance: float = DEFAULT_PSNR_TOLERANCE) -> list[dict]:
    """One verdict per baseline row, then one per run row the baseline lacks. Each: the key,
    base/run MRays/s, change, base/run agreement, ok (bool) and why (text)."""
    by_key = {(r["scene"], r["method"], r["ray_type"], r["bounce"]): r for r in records}
    results = []
    for b in baseline:
        key = (b["scene"], b["method"], b["ray_type"], b["bounce"])
        r = by_key.pop(key, None)
        res = {"scene": key[0], "method": key[1], "ray_type": key[2], "bounce": key[3],
               "base_mrays_s": b["mrays_s"], "run_mrays_s": None, "change": None, "base_agreement": None,
               "run_agreement": None, "ok": False, "why": ""}
        if r is None:
            res["why"] = "missing from the run"
        else:
            _verdict(res, b, r, tolerance, psnr_tolerance)
        results.append(res)
    for key, r in by_key.items():
        results.append({"scene": key[0], "method": key[1], "ray_type": key[2], "bounce": key[3],
                        "base_mrays_s": None, "run_mrays_s": r["mrays_s"], "change": None, "base_agreement": None,
                        "run_agreement": agreement(r), "ok": True, "why": "not in the baseline"})
    return results


def report(results: list[dict]) -> str:
    headers = ["scene", "method", "rays", "bounce", "base MRays/s", "run MRays/s", "change", "base agree",
               "run agree", "verdict", "note"]
    aligns = ["<", "<", "<", ">", ">", ">", ">", ">", ">", "<", "<"]
    rows = []
    for r in results:
        change = "-" if r["change"] is None else f"{r['change']:+.1%}"
        rows.append([r["scene"], r["method"], r["ray_type"], str(r["bounce"]),
                     fmt_value(r["base_mrays_s"], "rate"), fmt_value(r["run_mrays_s"], "rate"),
                     change,
                     fmt_value(r["base_agreement"], "agree"), fmt_value(r["run_agreement"], "agree"),
                     "ok" if r["ok"] else "FAIL", r["why"]])
    return text_table(headers, aligns, rows)


def check(args) -> int:
    baseline_path = pathlib.Path(args.baseline)
    run = load_run(args.run)
    records = summarize_run(run, args.skip_frames)
    if args.write_baseline:
        write_baseline(baseline_path, run, records)
        print(f"wrote {baseline_path}: {len(records)} rows from {run.path}")
        return 0
    baseline = read_baseline(baseline_path)
    results = compare(baseline, records, args.tolerance, args.psnr_tolerance)
    now = baseline_provenance(run)
    then = {k: baseline[0].get(k) or "" for k in ("git_revision", "cpu_model", "gl_renderer", "embree_isa")}
    print(f"baseline {baseline_path} (revision {then['git_revision'][:12] or '?'}, {baseline[0].get('created_utc') or '?'})")
    print(f"run      {run.path} (revision {now['git_revision'][:12] or '?'})")
    for k, label in (("cpu_model", "CPU"), ("gl_renderer", "GL renderer"), ("embree_isa", "Embree ISA")):
        if then[k] != now[k] and (k != "embree_isa" or (then[k] and now[k])):  # older baselines have no ISA
            print(f"warning: {label} differs: baseline {then[k] or '-'}, run {now[k] or '-'}; timings may not compare")
    print()
    print(report(results))
    failures = [r for r in results if not r["ok"]]
    print()
    if failures:
        print(f"FAIL: {len(failures)} of {len(results)} rows regressed (tolerance {args.tolerance:.0%})")
        return 1
    print(f"ok: {len(results)} rows within {args.tolerance:.0%} of the baseline")
    return 0


def add_parser(sub) -> None:
    c = sub.add_parser("check", help="a run's MRays/s and agreement against a committed baseline CSV",
                       description="Compare a run's MRays/s and agreement with a committed baseline CSV; "
                                   "exit 1 on a regression.")
    c.add_argument("run", metavar="RUN_DIR", help="an oqbench --out folder")
    c.add_argument("--baseline", required=True, metavar="CSV", help="e.g. results/baseline-default.csv")
    c.add_argument("--write-baseline", action="store_true", help="write the run's summary as the baseline and exit")
    c.add_argument("--tolerance", type=float, default=0.15,
                   help="allowed relative MRays/s drop (default 0.15 = 15%%)")
    c.add_argument("--psnr-tolerance", type=float, default=DEFAULT_PSNR_TOLERANCE, metavar="DB",
                   help="allowed drop of the minimum PSNR against the ground truth (default 0.5 dB)")
    c.add_argument("--skip-frames", type=int, default=0, metavar="K", help="warm-up frames to leave out")
    c.set_defaults(func=run, prog=c.prog, parser=c)


def run(args) -> int:
    if not 0 <= args.tolerance < 1:
        args.parser.error("--tolerance must be in [0, 1)")
    if not args.psnr_tolerance >= 0:
        args.parser.error("--psnr-tolerance must be >= 0")
    if args.skip_frames < 0:
        args.parser.error("--skip-frames must be >= 0")
    return check(args)
