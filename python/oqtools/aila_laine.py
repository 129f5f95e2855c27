"""The Aila–Laine table of `oqtools thesis`: MRays/s of primary, AO and diffuse rays per method on
Sibenik and Conference at Aila and Laine's benchmark views, beside the figures they published.

Runs (through oqtools sweep, so that a rerun skips what is complete) DIR/sweeps/<scene>-aila-laine:
the scene's configs/*-aila-laine.toml (1024x768, their five views, AO radius 5 of their units),
every method of METHODS in one run on the same rays (the OQ method, the Embree tracers, Aila and
Laine's while-while and speculative while-while kernels as GLSL compute shaders on the OQ method's GL
device, truth), ray types primary, ao and diffuse, one frame per view (5 frames, or --frames when it
is more), --al-samples AO and diffuse samples a pixel (default FRAMEWORK_SAMPLES, the framework's 32).
Writes DIR/table-aila-laine.{tex,md,csv}.

The published figures (data/aila-laine-published.csv) are the framework's own results.txt,
"Published results, in millions of rays per second" (Fast GPU Ray Traversal 1.4, NVIDIA
2009-2012; read in the copy of DPHPC-BVH/BVH-Traversal at commit 3c3e409): the HPG 2009 paper's
GTX 285 kernels and the 2012 Kepler and Fermi addendum's (NVR-2012-02) fermi_speculative_while_while
and kepler_dynamic_fetch, which its README says are hand-tuned for the GTX 480 and the GTX 680. Their
protocol: 1024x768, the mean over five views, 32 secondary rays per primary hit, secondary rays in
batches of 2^20 sorted in 6D Morton order (oqbench keeps the screen order), ray generation and
sorting not timed.
"""
from __future__ import annotations

import csv
import json
import pathlib

from .common import ROOT, agreement, markdown_table
from .thesis_common import (GL_KERNEL_LABELS, cell, embree_label, first_run_json, hardware, latex_table,
                            read_sweep_csv, scene_missing, short_hardware, slug)

PUBLISHED = pathlib.Path(__file__).resolve().parent / "data" / "aila-laine-published.csv"
SCENES = [("Sibenik", "configs/sibenik-aila-laine.toml"), ("Conference", "configs/conference-aila-laine.toml")]
METHODS = ["oq", "embree-single", "embree-packet4", "embree-packet8", "embree-packet16", *GL_KERNEL_LABELS, "truth"]
RAY_TYPES = ("primary", "ao", "diffuse")
VIEWS = 5
FRAMEWORK_SAMPLES = 32  # their secondary rays per primary hit
LABELS = {"oq": "OQ method (this build)", "truth": "truth (double-precision single rays)", **GL_KERNEL_LABELS}
CSV_FIELDS = ["scene", "method", "hardware", "status", "resolution", "frames", "samples", "primary_mrays_s",
              "ao_mrays_s", "diffuse_mrays_s", "primary_agreement", "ao_agreement", "diffuse_agreement",
              "ao_queries_per_ray", "diffuse_queries_per_ray", "primary_queries_per_ray", "note"]


def sweep_dir(args, name: str) -> pathlib.Path:
    return args.out / "sweeps" / f"{slug(name)}-aila-laine"


def scenes(args) -> list[dict]:
    return [{"name": n, "config": ROOT / c, "missing": scene_missing(ROOT / c, args.scenes)} for n, c in SCENES]


def frames(args) -> int:
    return max(VIEWS, args.frames or VIEWS)


def run_sweeps(args, al_scenes: list[dict], run_sweep) -> None:
    """One sweep point per scene: every method, the three ray types, --al-samples samples."""
    for s in al_scenes:
        if s["missing"] or args.no_run:
            continue
        sets = [f"run.methods={json.dumps(METHODS)}", 'run.ray_types=["primary","ao","diffuse"]',
                "run.frame_path=false", f"camera.frames={frames(args)}"]
        grid = [f"render.ao_samples={args.al_samples}", f"render.diffuse_samples={args.al_samples}"]
        run_sweep(args, s["config"], sweep_dir(args, s["name"]), grid, sets, with_frames=False)


def published() -> list[dict]:
    with open(PUBLISHED, newline="") as f:
        return list(csv.DictReader(f))


def per_ray(r: dict | None, counter: str) -> float | None:
    """A counter's mean per frame (the sweep.csv column of its name) over the rays per frame."""
    if not r or not r.get("rays_per_frame") or r.get(counter) in (None, ""):
        return None
    return float(r[counter]) / r["rays_per_frame"]


def measured_rows(args, s: dict) -> list[dict]:
    d = sweep_dir(args, s["name"])
    rows = read_sweep_csv(d)
    meta = first_run_json(d)
    plan = (meta.get("ray_plan") or {}).get("ray_types") or {}
    out = []
    for m in METHODS:
        by_type = {t: next((r for r in rows if r["method"] == m and r["ray_type"] == t), None) for t in RAY_TYPES}
        if not any(by_type.values()):
            continue
        any_row = next(r for r in by_type.values() if r)
        on_gl = m == "oq" or m in GL_KERNEL_LABELS  # hardware: the GL renderer and the CPU
        row = {"scene": s["name"], "status": "measured",
               "method": LABELS.get(m) or embree_label(meta, m), "hardware": hardware(meta, on_gl),
               "resolution": f"{any_row['width']}x{any_row['height']}", "frames": any_row["frames"],
               "samples": (plan.get("ao") or {}).get("samples")}
        for t, r in by_type.items():
            row[f"{t}_mrays_s"] = r["mrays_s"] if r else None
            row[f"{t}_agreement"] = agreement(r) if r else None
            row[f"{t}_queries_per_ray"] = per_ray(r, "queries") if m == "oq" else None
        out.append(row)
    return out


def table_rows(args, al_scenes: list[dict]) -> list[dict]:
    out = []
    pub = published()
    for s in al_scenes:
        mine = [] if s["missing"] else measured_rows(args, s)
        if not mine:
            out.append({"scene": s["name"], "method": "this build", "status": "missing",
                        "note": s["missing"] or f"no complete point in {sweep_dir(args, s['name'])}"})
        out += mine
        for r in pub:
            if r["scene"] != s["name"]:
                continue
            out.append({"scene": s["name"], "method": f"{r['kernel']} (published)", "status": "published",
                        "hardware": f"{r['gpu']}, {r['year']}", "resolution": "1024x768", "frames": VIEWS,
                        "samples": 32, "note": f"{r['source']}{'; ' + r['note'] if r['note'] else ''}",
                        **{f"{t}_mrays_s": float(r[f"{t}_mrays_s"]) for t in RAY_TYPES}})
    return out


def kernels_note(measured: list[dict]) -> str:
    """The caption's word on the GL kernels' rows, where there are any (runs before them have none)."""
    if not any(r["method"] in GL_KERNEL_LABELS.values() for r in measured):
        return ""
    return ("; the GLSL compute rows are Aila and Laine's while-while and speculative while-while kernels in "
            "this build, on the OQ method's GL device and clock")


def write(args, rows: list[dict]) -> list[pathlib.Path]:
    head = ["Scene", "Method", "Hardware", "Resolution", "Samples", "Primary", "AO", "Diffuse"]
    body = []
    for r in rows:
        if r["status"] == "missing":
            body.append([r["scene"], f"missing: {r['note']}", "", "", "", "", "", ""])
            continue
        body.append([r["scene"], r["method"], short_hardware(r["hardware"]), r["resolution"], str(r.get("samples") or ""),
                     *(cell(r.get(f"{t}_mrays_s"), ".4g") for t in RAY_TYPES)])
    measured = [r for r in rows if r["status"] == "measured"]
    samples = sorted({r.get("samples") for r in measured if r.get("samples")})
    text = ("Table A-L: MRays/s of primary, AO and diffuse rays at Aila and Laine's five views "
            f"(the mean over {frames(args)} frames, one view each; "
            f"{', '.join(map(str, samples)) or 'no'} AO and diffuse samples a pixel here, their 32); "
            "each method of this build casts the same rays, a sampled type's rays summed over its samples"
            f"{kernels_note(measured)}. "
            "Published: their framework's results.txt (HPG 2009, GTX 285; NVR-2012-02, GTX 480 and GTX 680), "
            "on their GPUs, with their secondary rays sorted in Morton order")
    stem = args.out / "table-aila-laine"
    paths = {ext: stem.with_name(stem.name + ext) for ext in (".tex", ".md", ".csv")}
    with open(paths[".csv"], "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=CSV_FIELDS, extrasaction="ignore", lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow({k: "" if r.get(k) is None else r.get(k) for k in CSV_FIELDS})
    paths[".md"].write_text(f"**{text}**\n\n" + markdown_table(head, ["<"] * 5 + [">"] * 3, body) + "\n")
    paths[".tex"].write_text(latex_table(head, body, text.split(": ", 1)[1], "tab:aila-laine"))
    return list(paths.values())
