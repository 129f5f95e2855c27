"""The exact gate on the work counters (`oqtools perf gate`).

    oqtools perf gate [--update] [--oqbench PATH] [--baseline CSV] [--scenes DIR] [--work DIR] [--embree-isa ISA]

It runs a small fixed workload (GATE_CASES: the default room and Sibenik at small sizes, a few
frames, oq, embree-packet16 and truth, every ray type the scene needs and the OQ method's frame;
the room again with the approximate settings on and with the exact levers off)
and compares what is exact and machine-independent - rays, hits, every work counter, the
agreements with the ground truth, wrong_hits and the hit distance's t_rel_err_max (within
T_REL_ERR_FACTOR), the ray plan - with the committed baseline (results/ci/counters.csv), row by
row. Any difference fails (exit 1) with a table of what moved; `--update` writes the new baseline,
to commit with the change that moved the work. A case whose scene is missing is skipped with a
warning (its baseline rows are not checked). Standard library only; see
docs/performance-tracking.md.
"""
from __future__ import annotations

import csv
import io
import json
import pathlib
import re
import sys
import tempfile

from ..common import (ROOT, InputError, ToolError, default_oqbench, read_text, run_oqbench, scenes_dir, text_table,
                      utc_now)
from ..runs import provenance, read_meta

DEFAULT_BASELINE = ROOT / "results" / "ci" / "counters.csv"
UPDATE_COMMAND = ".venv/bin/oqtools perf gate --update"

# The gate's workload: small, a few frames (the QPH evolves over them), every ray type. The
# secondary rays are derived from truth's hits (run.setup_tracer), not Embree's: which of two tied
# triangles Embree reports follows its ISA and the CPU, and would move the rays, so every counter
# of the OQ method and truth is the same on any x86-64 machine (docs/performance-tracking.md).
GATE_COMMON = ["--set", 'run.setup_tracer="truth"',
               "--set", "camera.frames=3", "--set", 'run.methods=["oq","embree-packet16","truth"]',
               "--set", 'run.ray_types=["primary","shadow","reflection","refraction"]',
               "--set", "run.frame_path=true"]
GATE_CASES = {
    "default-room": {"config": None, "scene": None,
                     "set": ["--set", "render.width=128", "--set", "render.height=96",
                             "--set", "scene.object_triangles=2000"]},
    "sibenik": {"config": ROOT / "configs" / "sibenik.toml", "scene": "sibenik/sibenik.obj",
                "set": ["--set", "render.width=128", "--set", "render.height=96"]},
    # A moving camera: the kept hierarchy meets a new view every frame (8 of the walk's 50 poses).
    "sibenik-walk": {"config": ROOT / "configs" / "sibenik-walk.toml", "scene": "sibenik/sibenik.obj",
                     "set": ["--set", "render.width=128", "--set", "render.height=96", "--set", "camera.frames=8",
                             "--set", 'run.ray_types=["primary","shadow"]', "--set", "run.frame_path=false"]},
    # Beyond the defaults: the approximate settings on (their saving and their error are held too),
    # and the exact levers off (the thesis's method as written), so that a regression in either
    # path moves a row. 4 frames: the requery interval defers queries from the second frame on.
    "default-room-approximate": {"config": None, "scene": None,
                                 "set": ["--set", "render.width=128", "--set", "render.height=96",
                                         "--set", "scene.object_triangles=2000", "--set", "camera.frames=4",
                                         "--set", 'run.methods=["oq","truth"]',
                                         "--set", 'run.ray_types=["primary","shadow","reflection"]',
                                         "--set", "oq.query_stride=2", "--set", "oq.visibility_threshold=2",
                                         "--set", "oq.invisible_requery_interval=3",
                                         "--set", "oq.robust_numerics=false", "--set", 'oq.frame_depth="depth24"']},
    "default-room-levers-off": {"config": None, "scene": None,
                                "set": ["--set", "render.width=128", "--set", "render.height=96",
                                        "--set", "scene.object_triangles=2000", "--set", 'run.methods=["oq","truth"]',
                                        "--set", 'run.ray_types=["primary","shadow","reflection"]',
                                        "--set", "oq.cull_pairs=false", "--set", "oq.demote_stale_leaves=false",
                                        "--set", "oq.max_merge_hold=0", "--set", "oq.early_out_rounds=0",
                                        "--set", "oq.query_wave=0", "--set", "oq.batched_queries=false",
                                        "--set", "oq.certain_visibility=false", "--set", "oq.clip_footprint=false"]},
    # Aila and Laine's AO and diffuse rays (docs/sampled-rays.md): one ray set per sample, each
    # with its own pairing kept across frames; 8 samples each, the rows summed over them.
    "default-room-sampled": {"config": None, "scene": None,
                             "set": ["--set", "render.width=128", "--set", "render.height=96",
                                     "--set", "scene.object_triangles=2000", "--set", 'run.methods=["oq","truth"]',
                                     "--set", 'run.ray_types=["primary","ao","diffuse"]',
                                     "--set", "render.ao_samples=8", "--set", "render.diffuse_samples=8",
                                     "--set", "run.frame_path=false"]},
}
KEY = ("case", "method", "ray_type", "bounce", "frame")
# Exact outputs: integers compared as integers, agreements as the CSV writes them (6 digits).
EXACT_INT = ("rays", "hits", "queries", "queries_visible", "qph_pairs", "qph_leaves", "pairs_rendered",
             "pairs_skipped", "box_tests", "tri_tests", "nodes_visited", "pairs_culled", "splits", "merges",
             "requeries", "merges_held", "leaves_demoted", "queries_certain")
EXACT_TEXT = ("hit_agreement", "triangle_agreement", "shadow_agreement", "frame_shadow_agreement",
              "frame_shadow_agreement_exact", "plan")
# Accuracy against truth: wrong_hits exactly, t_rel_err_max (the OQ method's hit distance) within
# T_REL_ERR_FACTOR. Both were bit-identical under llvmpipe's AVX2, SSE4.1 and SSE3 JIT targets;
# but one float ulp of a hit distance is 15-25% of the measured maxima (2.5e-7 .. 2.1e-6
# relative), so the factor absorbs a last-bit difference of another Mesa build, while a distance
# off by 1e-6 (3.5x the default room's primary maximum) or computed in half precision fails. The
# tight bounds are the C++ tests' (tests/oq/oq_method_test.cpp, kMaxTRelErr).
# On the rows of embree-* methods, wrong_hits is compared within EMBREE_TIE_TOLERANCE of the rays
# and t_rel_err_max not at all: both follow Embree's ISA (t_rel_err_max moved by factors 0.69-1.50
# between its sse4.2 and avx2 kernels on the same rays).
ACCURACY = ("wrong_hits", "t_rel_err_max")
T_REL_ERR_FACTOR = 1.5
COLUMNS = list(KEY) + list(EXACT_INT) + list(EXACT_TEXT) + list(ACCURACY)
COMPARED = EXACT_INT + EXACT_TEXT + ACCURACY
# Embree's agreement with truth depends on which of two tied triangles it reports, and that
# follows its ISA (BVH width, packet emulation) and the CPU (its rcp approximations): Sibenik's
# embree-packet16 triangle_agreement is 0.997396 on an AVX-512 Xeon, 0.997477 on an AVX2 EPYC and
# 0.995524 there under SSE4.2. On the rows of embree-* methods these columns are compared within
# EMBREE_TIE_TOLERANCE (2.6x the largest difference measured), every other column exactly.
EMBREE_TIE_COLUMNS = ("hit_agreement", "triangle_agreement", "shadow_agreement")
EMBREE_TIE_TOLERANCE = 0.005


def same_value(method: str, column: str, old: str, new: str, rays: str = "") -> bool:
    """Whether a baseline cell and a new one count as equal: exactly, but for Embree's ties and the
    hit distance's last bits (ACCURACY). `rays` is the row's ray count (for Embree's wrong_hits)."""
    if old == new:
        return True
    embree = method.startswith("embree-")
    if embree and column == "t_rel_err_max":
        return True
    if not (old and new):
        return False
    try:
        a, b = float(old), float(new)
        if embree and column in EMBREE_TIE_COLUMNS:
            return abs(a - b) <= EMBREE_TIE_TOLERANCE
        if embree and column == "wrong_hits":
            return abs(a - b) <= EMBREE_TIE_TOLERANCE * float(rays or 0)
        if column == "t_rel_err_max":
            return a > 0 and b > 0 and max(a, b) <= T_REL_ERR_FACTOR * min(a, b)
    except ValueError:
        return False
    return False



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
        for c in EXACT_INT + EXACT_TEXT[:-1] + ACCURACY:
            row[c] = r.get(c, "")
        rows.append(row)
    return rows + plan_rows(case, read_meta(run_dir) or {})


def gate_workload(oqbench: str, scenes: pathlib.Path, work: pathlib.Path, env: dict | None = None,
                  warn=print, embree_isa: str | None = None,
                  prog: str = "oqtools perf gate") -> tuple[list[dict], list[str], dict]:
    """Runs every gate case; returns its rows, the cases skipped (scene missing) and where it ran.
    embree_isa: run Embree's kernels of that ISA ([reference] embree_isa) instead of the CPU's own."""
    rows, skipped, origin = [], [], {}
    isa = ["--set", f'reference.embree_isa="{embree_isa}"'] if embree_isa else []
    for case, spec in GATE_CASES.items():
        if spec["scene"] and not (scenes / spec["scene"]).is_file():
            skipped.append(case)
            warn(f"{prog}: warning: {case}: {scenes / spec['scene']} not found; case skipped")
            continue
        args = (["run", str(spec["config"])] if spec["config"] else []) + ["--scenes", str(scenes)]
        out = work / case
        run_oqbench(oqbench, args + GATE_COMMON + isa + spec["set"], out, env)
        rows += exact_rows(case, out)
        origin = provenance(read_meta(out) or {})
    return rows, skipped, origin


def read_rows(path: pathlib.Path) -> list[dict]:
    if not path.is_file():
        raise InputError(f"{path}: no such baseline (write one with `oqtools perf gate --update`)")
    reader = csv.DictReader(io.StringIO(read_text(path), newline=""))
    rows, seen = [], {}
    try:
        missing = [c for c in KEY if c not in (reader.fieldnames or [])]
        if missing:
            raise InputError(f"{path}:1: missing column(s) {', '.join(missing)}")
        for r in reader:
            where = f"{path}:{reader.line_num}"
            extra = r.pop(None, None)
            if extra is not None or None in r.values():
                n = len(reader.fieldnames) + len(extra) if extra is not None else sum(v is not None for v in r.values())
                raise InputError(f"{where}: {n} fields, the header has {len(reader.fieldnames)}")
            row = {c: r.get(c) or "" for c in COLUMNS}
            for c in EXACT_INT + ("wrong_hits",):
                if row[c] and not re.fullmatch(r"-?[0-9]+", row[c]):
                    raise InputError(f"{where}: {c}: {row[c]!r} is not an integer")
            key = key_of(row)
            if key in seen:
                raise InputError(f"{where}: the row of {', '.join(key)} again (first on line {seen[key]})")
            seen[key] = reader.line_num
            rows.append(row)
    except csv.Error as e:
        raise InputError(f"{path}:{reader.line_num}: {e}") from None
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
        for c in COMPARED:
            if not same_value(k[1], c, a.get(c) or "", b.get(c) or "", a.get("rays") or ""):
                ratio = ""
                if c in EXACT_INT + ACCURACY and a.get(c) and b.get(c) and float(a[c]) != 0:
                    ratio = f"{float(b[c]) / float(a[c]):.6g}"
                moved.append({"key": k, "column": c, "old": a.get(c) or "-", "new": b.get(c) or "-",
                              "ratio": ratio})
    return moved


def moved_table(moved: list[dict], limit: int = 60) -> str:
    headers = ["case", "method", "ray_type", "bounce", "frame", "column", "old", "new", "new/old"]
    rows = [[*map(str, m["key"]), m["column"], m["old"], m["new"], m["ratio"]] for m in moved[:limit]]
    table = text_table(headers, ["<"] * 6 + [">"] * 3, rows)
    return table + (f"\n... and {len(moved) - limit} more" if len(moved) > limit else "")



def write_baseline(baseline: pathlib.Path, rows: list[dict], origin: dict) -> None:
    """The baseline CSV and its sidecar (baseline.json: what wrote it, when, and how to rewrite it)."""
    write_rows(baseline, rows)
    baseline.with_suffix(".json").write_text(json.dumps(dict(origin, date_utc=utc_now(), command=UPDATE_COMMAND,
                                                             cases=list(GATE_CASES)), indent=1) + "\n")


def machine_notes(sidecar: pathlib.Path, origin: dict) -> None:
    """A note on stderr for each of GL renderer, Embree and CPU that differs from the baseline's."""
    if not sidecar.is_file():
        return
    then = json.loads(sidecar.read_text())
    for k, label in (("gl_renderer", "GL renderer"), ("embree", "Embree"), ("cpu_model", "CPU")):
        if then.get(k) and then[k] != origin.get(k):
            print(f"note: {label} differs from the baseline's ({then[k]!r} there, {origin.get(k)!r} here): "
                  "the counters are exact for one GL implementation; see docs/performance-tracking.md",
                  file=sys.stderr)


def run(args) -> int:
    scenes = scenes_dir(args.scenes)
    baseline = pathlib.Path(args.baseline)
    old = None if args.update else read_rows(baseline)
    with tempfile.TemporaryDirectory(prefix="perf-gate-") as tmp:
        work = pathlib.Path(args.work) if args.work else pathlib.Path(tmp)
        rows, skipped, origin = gate_workload(args.oqbench, scenes, work,
                                              warn=lambda m: print(m, file=sys.stderr, flush=True),
                                              embree_isa=args.embree_isa, prog=args.prog)
    if args.update:
        if skipped:
            raise ToolError(f"refusing to write a baseline without the case(s) {', '.join(skipped)} "
                            f"(scenes in {scenes})")
        write_baseline(baseline, rows, origin)
        print(f"wrote {baseline}: {len(rows)} rows; commit it with the change that moved the work")
        return 0
    moved = diff_rows(old, rows, skipped)
    machine_notes(baseline.with_suffix(".json"), origin)
    cases = ", ".join(c for c in GATE_CASES if c not in skipped)
    if moved:
        print(f"FAIL: the work moved in {len(moved)} place(s) against {baseline} (cases: {cases}):\n")
        print(moved_table(moved))
        print(f"\nIf the change is intended, run `{UPDATE_COMMAND}` and commit "
              f"{baseline.relative_to(ROOT) if baseline.is_relative_to(ROOT) else baseline} with it, "
              "saying why the work moved.")
        return 1
    print(f"ok: {len(rows)} rows equal {baseline} (cases: {cases})"
          + (f"; skipped: {', '.join(skipped)}" if skipped else ""))
    return 0


def add_parser(sub) -> None:
    g = sub.add_parser("gate", help="exact work counters against results/ci/counters.csv",
                       description=__doc__.split("\n\n")[0])
    g.add_argument("--update", action="store_true", help="write the baseline instead of checking it")
    g.add_argument("--oqbench", default=default_oqbench(), metavar="PATH")
    g.add_argument("--baseline", default=str(DEFAULT_BASELINE), metavar="CSV")
    g.add_argument("--scenes", metavar="DIR", help="scene folder (default: $OQBENCH_SCENES, else ../shared/scenes)")
    g.add_argument("--work", metavar="DIR", help="keep the gate's runs here (default: a temporary folder)")
    g.add_argument("--embree-isa", metavar="ISA", help="run Embree's kernels of this ISA (sse2, sse4.2, avx, avx2, "
                   "avx512; [reference] embree_isa) instead of the CPU's own: the gate must pass under each")
    g.set_defaults(func=run, prog=g.prog)
