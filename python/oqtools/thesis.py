"""The thesis's tables and figures (Altman 2014, chapter 6) from one command.

    oqtools thesis --out DIR [--quick] [--scene NAME=CONFIG ...] [--scenes DIR] [--oqbench PATH]
                   [--leaf-sizes 4,8,...] [--sph-depths 3,4,5,6] [--splits first_sph,relative_area]
                   [--frames N] [--resolution WxH] [--set KEY=VALUE ...] [--skip-frames K] [--sweep-arg ARG ...] [--no-images] [--pdf]
                   [--al-samples N]

Runs (through oqtools sweep, so that a rerun skips what is complete and resumes what stopped) or reads:
  DIR/sweeps/<scene>-oq      the OQ method over max triangles per leaf x SPH depth x split
                             criterion, primary and shadow rays (the thesis's Figures 6.2 and 6.4);
  DIR/sweeps/<scene>-embree  each Embree 3 tracer on the same rays (where Aila & Laine's kernels
                             stood in Table 6.1);
  DIR/sweeps/<scene>-gl      Aila & Laine's while-while and speculative while-while kernels as GLSL
                             compute shaders on the same rays and the OQ method's GL device (beside
                             their published CUDA rows);
  DIR/images/<figure>-<variant>  one-frame runs with images, for Figures 6.1, 6.3, 6.5 and 6.6;
and writes into DIR:
  table-6-1.{tex,md,csv}, table-6-2.{tex,md,csv}, figure-6-2.{pdf,png}, figure-6-4.{pdf,png},
  table-aila-laine.{tex,md,csv} (primary, AO and diffuse rays per method at Aila and Laine's views,
  beside their published figures: python/oqtools/aila_laine.py; runs DIR/sweeps/<scene>-aila-laine),
  figure-6-1/6-3/6-5/6-6.{pdf,png}, thesis.tex (inputs them all; --pdf compiles it with pdflatex).

The protocol is the thesis's: the scene's config (configs/sibenik.toml: 1024x768, one primary ray
per pixel, 50 frames of one view); --quick uses a small grid, 128x96 and 3 frames (for tests).
Best-point rule (printed in the tables): per scene and ray type, the grid point whose mean cast
time over the frames (after --skip-frames) is lowest; ties go to the earlier point of the grid.
A scene whose config or files are missing is marked "missing" in the tables, not an error.
Needs matplotlib (python/requirements.txt). Errors: one line, exit status 2.
"""
from __future__ import annotations

import argparse
import csv
import pathlib
import shutil
import signal
import subprocess
import sys

from . import aila_laine
from .common import (ROOT, agreement, check_oqbench, default_oqbench, markdown_table, obj, oqtools_command, pyplot,
                     require, run_command)
from .runs import point_is_complete
from .thesis_common import (GL_KERNEL_LABELS, ThesisError, cell, embree_device, embree_label, first_run_json, hardware,
                            latex_escape, latex_table, point_run_json, read_sweep_csv, scene_missing, short_hardware,
                            slug)

THESIS_RESULTS = ROOT.parent / "shared" / "docs" / "thesis-results.csv"
THESIS_YEAR = 2014
# The thesis's scenes, in its tables' order. FairyForest has no config: it is not available here.
THESIS_SCENES = [("Sibenik", "configs/sibenik.toml"), ("FairyForest", None), ("Conference", "configs/conference.toml")]
FULL_GRID = {"leaf": ["4", "8", "12", "16", "20", "24", "32", "44", "64"], "depth": ["3", "4", "5", "6"],
             "split": ["first_sph", "relative_area"]}
QUICK_GRID = {"leaf": ["8", "32"], "depth": ["3", "4"], "split": ["first_sph", "relative_area"]}
QUICK_FRAMES, QUICK_RESOLUTION = 3, (128, 96)
QUICK_AL_SAMPLES = 2  # AO and diffuse samples of the Aila-Laine table's runs with --quick
EMBREE_METHODS = ["embree-single", "embree-packet4", "embree-packet8", "embree-packet16"]
GL_METHODS = list(GL_KERNEL_LABELS)  # Aila & Laine's kernels on the OQ method's GL device
OQ_LABEL = "OQ method (this build)"
SPLIT_LABELS = {"first_sph": "FirstSPH", "relative_area": "RelativeArea"}
# Image figures: candidates in order (the first whose scene is there is used; the embedded default
# room, which has a mirror and glass, is the last resort) and the variants shown side by side.
DEFAULT_ROOM = ("default room", "configs/default.toml")
IMAGE_FIGURES = {
    "6.3": {"title": "Conference without and with shadows", "scenes": [("Conference", "configs/conference.toml")],
            "variants": [("without shadows", ['run.ray_types=["primary"]']),
                         ("with shadows", ['run.ray_types=["primary","shadow"]'])]},
    "6.5": {"title": "A mirror ray", "scenes": [("CornellBox-Mirror", "configs/cornellbox-mirror.toml")],
            "variants": [("no reflection rays", ["render.max_depth=0"]),
                         ("reflection rays", ['run.ray_types=["primary","shadow","reflection"]'])]},
    "6.6": {"title": "Refraction at the front face only (the thesis) against front and back faces (exact)",
            "scenes": [("CornellBox-Sphere", "configs/cornellbox-sphere.toml")],
            "variants": [("front face only", ['shading.refraction="front_only"']),
                         ("front and back faces", ['shading.refraction="front_and_back"'])]},
}


# ---------------------------------------------------------------------------------------------
# Scenes


def parse_scene(text: str) -> tuple[str, pathlib.Path]:
    name, eq, config = text.partition("=")
    if not eq or not name.strip() or not config.strip():
        raise ThesisError(f"--scene {text!r}: expected NAME=CONFIG (e.g. FairyForest=configs/fairyforest.toml)")
    return name.strip(), pathlib.Path(config.strip()).resolve()


def table_scenes(args) -> list[dict]:
    """The thesis's scenes, then the user's (--scene replaces one of the same name)."""
    scenes = {name: (ROOT / cfg if cfg else None) for name, cfg in THESIS_SCENES}
    for text in args.scene:
        name, cfg = parse_scene(text)
        scenes[name] = cfg
    return [{"name": n, "config": c, "missing": scene_missing(c, args.scenes)} for n, c in scenes.items()]


# ---------------------------------------------------------------------------------------------
# Running the sweeps


def protocol_sets(args, with_frames: bool = True) -> list[str]:
    """The overrides of every run: --set, then the protocol's frames (unless the caller sets its own)
    and resolution."""
    sets = list(args.set)
    if args.frames and with_frames:
        sets.append(f"camera.frames={args.frames}")
    if args.resolution:
        sets += [f"render.width={args.resolution[0]}", f"render.height={args.resolution[1]}"]
    return sets


def run_sweep(args, config: pathlib.Path, out: pathlib.Path, grid: list[str], sets: list[str],
              with_frames: bool = True) -> None:
    cmd = [*oqtools_command(), "sweep", str(config), "--out", str(out), "--oqbench", args.oqbench]
    for g in grid:
        cmd += ["--grid", g]
    for s in sets + protocol_sets(args, with_frames):
        cmd += ["--set", s]
    if args.scenes:
        cmd += ["--scenes", args.scenes]
    if args.skip_frames:
        cmd += ["--skip-frames", str(args.skip_frames)]
    cmd += args.sweep_arg
    print(f"{args.prog}: sweep {out}", flush=True)
    rc = subprocess.run(cmd).returncode
    if rc == 130:
        raise KeyboardInterrupt
    if rc != 0:
        raise ThesisError(f"oqtools sweep exited {rc} for {out} (see its output above; rerun to resume)")


def oq_grid(args) -> list[str]:
    return [f"oq.max_leaf_triangles={','.join(args.leaf_sizes)}", f"oq.sph_depth={','.join(args.sph_depths)}",
            f"oq.split={','.join(args.splits)}"]


def method_grid(methods: list[str]) -> list[str]:
    """A sweep grid of one point per method (each method measured in a process of its own)."""
    return ["run.methods=" + ",".join(f'["{m}"]' for m in methods)]


def run_sweeps(args, scenes: list[dict]) -> None:
    for s in scenes:
        if s["missing"] or args.no_run:
            continue
        base = args.out / "sweeps"
        run_sweep(args, s["config"], base / f"{slug(s['name'])}-oq", oq_grid(args),
                  ['run.methods=["oq"]', 'run.ray_types=["primary","shadow"]'])
        run_sweep(args, s["config"], base / f"{slug(s['name'])}-embree", method_grid(EMBREE_METHODS),
                  ['run.ray_types=["primary","shadow"]'])
        # The config's [gl] settings as the OQ method's sweep: the same device and clock.
        run_sweep(args, s["config"], base / f"{slug(s['name'])}-gl", method_grid(GL_METHODS),
                  ['run.ray_types=["primary","shadow"]'])


# ---------------------------------------------------------------------------------------------
# Reading the sweeps


def best(rows: list[dict], ray_type: str) -> dict | None:
    """The best-point rule: the lowest mean cast time of the ray type; ties to the earlier point."""
    candidates = [r for r in rows if r["ray_type"] == ray_type and r["cast_ms_mean"] is not None]
    return min(candidates, key=lambda r: r["cast_ms_mean"]) if candidates else None


def configuration(r: dict) -> str:
    return (f"{r['oq.max_leaf_triangles']} tris/leaf, SPH depth {r['oq.sph_depth']}, "
            f"{SPLIT_LABELS.get(r['oq.split'], r['oq.split'])}")


def published(path: pathlib.Path) -> list[dict]:
    if not path.is_file():
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def published_label(method: str) -> str:
    if method.startswith("AL09 "):
        return f"Aila & Laine 2009 kernel: {method[5:]} (published)"
    return "OQ method (published)" if method.startswith("oq") else f"{method} (published)"


# ---------------------------------------------------------------------------------------------
# Tables


def table_rows(args, scenes: list[dict], ray_type: str) -> list[dict]:
    """The rows of Table 6.1 (primary) or 6.2 (shadow): per scene ours (OQ best point, the Embree
    tracers), the thesis's published figures, and the GL kernels beside the published CUDA kernels
    (before the first; after ours where the table has none)."""
    thesis_rows = [r for r in published(args.thesis_results) if r["rays"] == ray_type]
    out = []
    for s in scenes:
        name = s["name"]
        pub = [r for r in thesis_rows if r["scene"].lower() == name.lower()]
        pub_triangles = int(pub[0]["scene_triangles"]) if pub else None
        oq_dir = args.out / "sweeps" / f"{slug(name)}-oq"
        oq_rows = [] if s["missing"] else [r for r in read_sweep_csv(oq_dir) if r["method"] == "oq"]
        meta = first_run_json(oq_dir) if oq_rows else {}
        triangles = (meta.get("scene") or {}).get("triangles") or pub_triangles
        base = {"scene": name, "triangles": triangles, "thesis_triangles": pub_triangles}
        kernels = []
        if s["missing"] or not oq_rows:
            out.append({**base, "method": OQ_LABEL, "status": "missing",
                        "note": s["missing"] or f"no complete point in {oq_dir}"})
        else:
            b = best(oq_rows, ray_type)
            out.append({**base, **measured(b), "method": OQ_LABEL, "hardware": hardware(meta, True),
                        "configuration": configuration(b), "status": "measured"})
            out += embree_rows(args, name, base, ray_type)
            kernels = gl_rows(args, name, base, ray_type)
        pub_rows = [published_row(base, r) for r in pub]
        at = next((i for i, r in enumerate(pub_rows) if r["published_kernel"]), 0)
        out += pub_rows[:at] + kernels + pub_rows[at:]
    return out


def sweep_points(args, name: str, suffix: str, methods: list[str], ray_type: str):
    """(method, sweep row, the run.json of its point) for each of `methods` with a row of `ray_type`
    in DIR/sweeps/<scene>-<suffix>; a method without one (or a folder written before it) is left out."""
    folder = args.out / "sweeps" / f"{slug(name)}-{suffix}"
    first = first_run_json(folder)
    rows = read_sweep_csv(folder)
    for m in methods:
        r = next((r for r in rows if r["method"] == m and r["ray_type"] == ray_type), None)
        if r:
            yield m, r, point_run_json(folder, r) or first


def embree_rows(args, name: str, base: dict, ray_type: str) -> list[dict]:
    """The Embree tracers' rows from DIR/sweeps/<scene>-embree."""
    return [{**base, **measured(r), "method": embree_label(meta, m), "hardware": hardware(meta, False),
             "configuration": "", "status": "measured", **embree_device(meta, m)}
            for m, r, meta in sweep_points(args, name, "embree", EMBREE_METHODS, ray_type)]


def gl_rows(args, name: str, base: dict, ray_type: str) -> list[dict]:
    """The GL kernels' rows from DIR/sweeps/<scene>-gl, with the GL renderer as the OQ row's hardware."""
    return [{**base, **measured(r), "method": GL_KERNEL_LABELS[m], "hardware": hardware(meta, True),
             "configuration": kernel_configuration(meta, m), "status": "measured", "gl_kernel": m}
            for m, r, meta in sweep_points(args, name, "gl", GL_METHODS, ray_type)]


def kernel_configuration(meta: dict, method: str) -> str:
    """A GL kernel's BVH leaf size ("16 tris/leaf"), from run.json."""
    info = obj(obj(obj(meta.get("methods")).get(method)).get("build_info"))
    leaf = info.get("bvh_max_leaf_triangles")
    return f"{int(leaf)} tris/leaf" if isinstance(leaf, (int, float)) else ""


def published_row(base: dict, r: dict) -> dict:
    return {**base, "method": published_label(r["method"]), "hardware": f"{r['hardware']}, {THESIS_YEAR}",
            "configuration": (r["source_note"].removeprefix("best configuration: ")
                              if r["source_note"].startswith("best") else ""),
            "mrays_pixels": float(r["mrays_s"]), "time_ms": float(r["time_ms"]), "status": "published",
            "note": r["source_note"], "published_kernel": r["method"].startswith("AL09 ")}


def measured(r: dict) -> dict:
    pixels = r["width"] * r["height"]
    ms = r["cast_ms_mean"]
    return {"time_ms": ms, "frames": r["frames"], "resolution": f"{r['width']}x{r['height']}",
            "active_rays": r["rays_per_frame"], "pixels": pixels,
            "mrays_active": r["mrays_s"], "mrays_pixels": pixels / (ms * 1e3) if ms else None,
            "agreement": agreement(r), "clock": r.get("clock")}


CSV_FIELDS = ["scene", "triangles", "method", "hardware", "configuration", "status", "resolution", "frames",
              "pixels", "active_rays", "time_ms", "mrays_pixels", "mrays_active", "agreement", "note",
              "embree_isa", "embree_packets"]


def display(rows: list[dict], ray_type: str) -> tuple[list[str], list[list[str]]]:
    """The printed table: Table 6.1 as the thesis (Scene, Method, MRays/s, Time [ms]) plus the
    configuration and hardware; Table 6.2 with both shadow ray conventions and Time [s]."""
    if ray_type == "primary":
        head = ["Scene", "Method", "Configuration", "Hardware", "MRays/s", "Time [ms]"]
    else:
        head = ["Scene (triangles)", "Method", "Configuration", "Hardware", "MRays/s (per pixel)",
                "MRays/s (active rays)", "Time [s]"]
    body = []
    for r in rows:
        scene = r["scene"] if ray_type == "primary" else f"{r['scene']} ({triangles_text(r)})"
        if r["status"] == "missing":
            body.append([scene, r["method"], "missing: " + r["note"], "", "", ""] + ([""] if ray_type != "primary" else []))
            continue
        if ray_type == "primary":
            body.append([scene, r["method"], r.get("configuration", ""), short_hardware(r["hardware"]),
                         cell(r.get("mrays_pixels"), ".2f"), cell(r.get("time_ms"), ".2f")])
        else:
            body.append([scene, r["method"], r.get("configuration", ""), short_hardware(r["hardware"]),
                         cell(r.get("mrays_pixels"), ".2f"), cell(r.get("mrays_active"), ".2f"),
                         cell(r["time_ms"] / 1e3 if r.get("time_ms") else None, ".4f")])
    return head, body


def triangles_text(r: dict) -> str:
    ours, thesis = r.get("triangles"), r.get("thesis_triangles")
    if ours and thesis and ours != thesis:
        return f"{ours:,}; thesis {thesis:,}"
    return f"{ours or thesis:,}" if (ours or thesis) else "?"


def caption(ray_type: str, args, rows: list[dict]) -> str:
    protocol = (f"{args.resolution[0]}x{args.resolution[1]}, {args.frames} frames" if args.resolution
                else "the scene config's resolution and frames: the thesis protocol, 1024x768 and 50 frames")
    rule = ("OQ method: the grid point with the lowest mean cast time over the frames"
            f"{f' after the first {args.skip_frames}' if args.skip_frames else ''} ({protocol}); "
            "its configuration is printed. Published rows: the thesis's figures.")
    ours = sorted({r["hardware"] for r in rows if r["status"] == "measured"})
    rule += (" Measured on: " + "; ".join(ours) + ".") if ours else ""
    if any(r["status"] == "measured" and ", emulated as " in r["method"] for r in rows):
        rule += (" Rows marked emulated: Embree had no kernel of that packet width for the ISA it ran (in "
                 "brackets) and cast each packet as narrower ones; they measure those, not a native width.")
    if ray_type == "primary":
        return ("Table 6.1: primary rays, one per pixel. " + rule +
                " The Embree 3 tracers stand where the thesis had Aila and Laine's GPU kernels." +
                kernel_sentence(rows))
    return ("Table 6.2: hard shadows. MRays/s per pixel (width x height rays a frame, the thesis's "
            "convention: 786,432 rays / 0.14 s gives its 5.4 MRays/s) and per active ray (shadow rays "
            "actually cast: from primary hits facing the light); the tables use the per-pixel one. " + rule +
            kernel_sentence(rows))


def kernel_sentence(rows: list[dict]) -> str:
    """What the GL kernels' rows are against the OQ method's: the same device and clock (checked, per
    scene, from their hardware without the year and their clock) make their ratio the thesis's kind,
    which it took against Aila and Laine's CUDA kernels on its one GTX 470; "" without such rows."""
    kernels = [r for r in rows if r["status"] == "measured" and r.get("gl_kernel")]
    if not kernels:
        return ""
    oq = {r["scene"]: r for r in rows if r["status"] == "measured" and r["method"] == OQ_LABEL}

    def device(r: dict) -> tuple:
        return r["hardware"].rpartition(", ")[0], r.get("clock")

    if any(r["scene"] not in oq or device(r) != device(oq[r["scene"]]) for r in kernels):
        return (" The GLSL compute rows ran on another GL device or clock than the OQ method's (see Hardware): "
                "their ratio to it is not the thesis's kind.")
    pub_oq = {r["scene"]: r for r in rows if r["status"] == "published" and r["method"] == "OQ method (published)"}
    theirs = ratios([r for r in rows if r.get("published_kernel")], pub_oq)
    theirs = f"the published rows here: those kernels cast {theirs} its OQ method's MRays/s" if theirs \
        else "its Table 6.1"
    here = ratios(kernels, oq)
    here = f"; here the GLSL kernels cast {here} the OQ method's MRays/s" if here else ""
    clocks = ", ".join(sorted({str(r.get("clock")) for r in kernels}))
    return (" The GLSL compute rows (Aila and Laine's while-while and speculative while-while kernels in this "
            f"build) ran on the same GL device and clock ({clocks}) as the OQ method, so their ratio to it is the "
            "thesis's kind of ratio, the one it took against Aila and Laine's CUDA kernels on its own GTX 470 "
            f"({theirs}){here}.")


def ratios(rows: list[dict], oq: dict) -> str:
    """The span of the rows' MRays/s over their scene's OQ row's in `oq` ("" where none has both)."""
    found = [r["mrays_pixels"] / oq[r["scene"]]["mrays_pixels"] for r in rows
             if r.get("mrays_pixels") and r["scene"] in oq and oq[r["scene"]].get("mrays_pixels")]
    return ratio_span(found) if found else ""


def ratio_span(found: list[float]) -> str:
    """"0.52-0.8x", "12-35x", "3x": two significant digits below 10, whole numbers above."""
    lo, hi = (f"{x:.0f}" if x >= 10 else f"{x:.2g}" for x in (min(found), max(found)))
    return f"{lo}x" if lo == hi else f"{lo}-{hi}x"


def write_table(args, rows: list[dict], ray_type: str, number: str) -> list[pathlib.Path]:
    head, body = display(rows, ray_type)
    stem = args.out / f"table-{number.replace('.', '-')}"
    with open(stem.with_name(stem.name + ".csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=CSV_FIELDS, extrasaction="ignore", lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow({k: cell(r.get(k)) for k in CSV_FIELDS})
    aligns = ["<"] * 4 + [">"] * (len(head) - 4)
    text = caption(ray_type, args, rows)
    md = f"**{text}**\n\n" + markdown_table(head, aligns, body) + "\n"
    with_ext = {ext: stem.with_name(stem.name + ext) for ext in (".tex", ".md", ".csv")}
    with_ext[".md"].write_text(md)
    with_ext[".tex"].write_text(latex_table(head, body, text.split(": ", 1)[1], f"tab:{number}"))
    return list(with_ext.values())


# ---------------------------------------------------------------------------------------------
# Figures 6.2 and 6.4


def sweep_figure(args, scenes: list[dict], ray_type: str, number: str) -> list[pathlib.Path]:
    """Time against max triangles per leaf, a curve per SPH depth; a row per scene, FirstSPH left."""
    data = []
    for s in scenes:
        rows = [] if s["missing"] else [r for r in read_sweep_csv(args.out / "sweeps" / f"{slug(s['name'])}-oq")
                                        if r["method"] == "oq" and r["ray_type"] == ray_type]
        if rows:
            data.append((s["name"], rows))
    splits = [x for x in ("first_sph", "relative_area") if x in args.splits] + \
             [x for x in args.splits if x not in ("first_sph", "relative_area")]
    n = max(len(data), 1)
    fig, axes = pyplot().subplots(n, len(splits), figsize=(4.2 * len(splits), 3.0 * n), squeeze=False,
                                  sharex=True)
    if not data:
        for ax in axes[0]:
            ax.text(0.5, 0.5, "no scene measured", ha="center", va="center", transform=ax.transAxes)
    for i, (name, rows) in enumerate(data):
        top = max(r["cast_ms_mean"] for r in rows)
        for j, split in enumerate(splits):
            ax = axes[i][j]
            for depth in args.sph_depths:
                pts = sorted((int(r["oq.max_leaf_triangles"]), r["cast_ms_mean"]) for r in rows
                             if r["oq.split"] == split and r["oq.sph_depth"] == depth)
                if pts:
                    ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", ms=3, label=f"SPH depth {depth}")
            ax.set_ylim(0, top * 1.08)
            ax.set_xticks(sorted({int(v) for v in args.leaf_sizes}))
            ax.set_title(f"{name}: {SPLIT_LABELS.get(split, split)}", fontsize=9)
            ax.grid(alpha=0.3)
            if j == 0:
                ax.set_ylabel("mean cast time [ms]")
            if i == n - 1:
                ax.set_xlabel("max triangles per BVH leaf")
            ax.legend(fontsize=7)
    what = "primary rays" if ray_type == "primary" else "shadow rays"
    fig.suptitle(f"Figure {number}: OQ method, {what}, mean over the frames", fontsize=10)
    fig.tight_layout()
    return save(fig, args.out / f"figure-{number.replace('.', '-')}")


def save(fig, stem: pathlib.Path) -> list[pathlib.Path]:
    paths = [stem.with_name(stem.name + ".pdf"), stem.with_name(stem.name + ".png")]
    fig.savefig(paths[0])
    fig.savefig(paths[1], dpi=150)
    pyplot().close(fig)
    return paths


# ---------------------------------------------------------------------------------------------
# Image figures (6.1, 6.3, 6.5, 6.6)


def image_run(args, config: pathlib.Path, out: pathlib.Path, sets: list[str]) -> pathlib.Path:
    """One frame of the OQ method with images (run again only when not complete); its image."""
    if not point_is_complete(out) and not args.no_run:
        if out.exists():
            shutil.rmtree(out)
        cmd = [args.oqbench, "run", str(config), "--out", str(out), "--no-progress", "--set", 'run.methods=["oq"]',
               "--set", "camera.frames=1", "--set", "run.images=true", "--set", "run.image_frames=[0]"]
        for s in sets + [x for x in protocol_sets(args) if not x.startswith("camera.frames")]:
            cmd += ["--set", s]
        if args.scenes:
            cmd += ["--scenes", args.scenes]
        print(f"{args.prog}: image run {out.name}", flush=True)
        done = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if done.returncode != 0:
            raise ThesisError(f"{out.name}: oqbench exited {done.returncode}: "
                              f"{(done.stdout.strip().splitlines() or [''])[-1]}")
    images = sorted((out / "images").glob("*-oq-f0000.png")) if out.is_dir() else []
    if not images:
        raise ThesisError(f"{out}: no image of the OQ method (run without --no-run)")
    return images[0]


def pick_scene(args, candidates: list[tuple[str, str]]) -> tuple[str, pathlib.Path]:
    for name, cfg in candidates + [DEFAULT_ROOM]:
        config = ROOT / cfg
        if scene_missing(config, args.scenes) is None:
            return name, config
    raise ThesisError("no scene for an image figure (not even configs/default.toml)")


def image_figure(panels: list[tuple[str, pathlib.Path]], title: str, stem: pathlib.Path) -> list[pathlib.Path]:
    cols = min(len(panels), 3)
    rows = (len(panels) + cols - 1) // cols
    fig, axes = pyplot().subplots(rows, cols, figsize=(4.2 * cols, 3.4 * rows), squeeze=False)
    mpimg = require("matplotlib.image")
    for ax in axes.flat:
        ax.axis("off")
    for ax, (label, image) in zip(axes.flat, panels):
        ax.imshow(mpimg.imread(image))
        ax.set_title(label, fontsize=9)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return save(fig, stem)


def image_figures(args, scenes: list[dict]) -> list[pathlib.Path]:
    base = args.out / "images"
    written = []
    shown = [s for s in scenes if not s["missing"]] or [{"name": DEFAULT_ROOM[0], "config": ROOT / DEFAULT_ROOM[1]}]
    panels = [(s["name"], image_run(args, s["config"], base / f"6.1-{slug(s['name'])}",
                                    ['run.ray_types=["primary","shadow","reflection","refraction"]']))
              for s in shown]
    written += image_figure(panels, "Figure 6.1: the scenes (OQ method, Whitted rays the scene needs)",
                            args.out / "figure-6-1")
    for number, spec in IMAGE_FIGURES.items():
        name, config = pick_scene(args, spec["scenes"])
        panels = [(f"{name}: {label}", image_run(args, config, base / f"{number}-{slug(name)}-{slug(label)}", sets))
                  for label, sets in spec["variants"]]
        written += image_figure(panels, f"Figure {number}: {spec['title']}", args.out / f"figure-{number.replace('.', '-')}")
    return written


# ---------------------------------------------------------------------------------------------
# thesis.tex


def thesis_tex(args, images: bool) -> pathlib.Path:
    figs = [("6.2", "Figure 6.2: primary rays, mean cast time against max triangles per BVH leaf"),
            ("6.4", "Figure 6.4: shadow rays, the same")]
    if images:
        figs = [("6.1", "Figure 6.1: the scenes")] + figs[:1] + \
               [("6.3", "Figure 6.3: Conference without and with shadows")] + figs[1:] + \
               [("6.5", "Figure 6.5: a mirror ray"), ("6.6", "Figure 6.6: refraction, front face only against both faces")]
    body = [r"\documentclass[a4paper]{article}", r"\usepackage[margin=1.5cm,landscape]{geometry}",
            r"\usepackage{booktabs}", r"\usepackage{graphicx}", r"\usepackage[T1]{fontenc}",
            r"\renewcommand{\thetable}{6.\arabic{table}}", r"\renewcommand{\thefigure}{6.\arabic{figure}}",
            r"\begin{document}", r"\section*{oqbench: the thesis's tables and figures}",
            r"\input{table-6-1.tex}", r"\input{table-6-2.tex}", r"\input{table-aila-laine.tex}", r"\clearpage"]
    for number, text in figs:
        body += [r"\setcounter{figure}{" + str(int(number.split(".")[1]) - 1) + "}", r"\begin{figure}[htbp]", r"\centering",
                 r"\includegraphics[width=\textwidth,height=0.8\textheight,keepaspectratio]{figure-" + number.replace(".", "-")
                 + ".pdf}",
                 r"\caption{" + latex_escape(text.split(": ", 1)[1]) + "}", r"\end{figure}", r"\clearpage"]
    body += [r"\end{document}", ""]
    path = args.out / "thesis.tex"
    path.write_text("\n".join(body))
    return path


def compile_pdf(tex: pathlib.Path) -> pathlib.Path:
    if not shutil.which("pdflatex"):
        raise ThesisError("pdflatex not found (apt-get install texlive-latex-recommended)")
    for _ in range(2):  # twice, for the float numbers
        done = subprocess.run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error", tex.name], cwd=tex.parent,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if done.returncode != 0:
            errors = [x for x in done.stdout.splitlines() if x.startswith("!")]
            raise ThesisError(f"{tex}: pdflatex failed: {errors[0] if errors else 'see ' + str(tex.with_suffix('.log'))}")
    return tex.with_suffix(".pdf")


# ---------------------------------------------------------------------------------------------


def values(text: str, option: str) -> list[str]:
    out = [v.strip() for v in text.split(",") if v.strip()]
    if not out:
        raise ThesisError(f"{option}: no values")
    return out


def resolution(text: str) -> tuple[int, int]:
    w, x, h = text.lower().partition("x")
    if not x or not w.isdigit() or not h.isdigit() or int(w) < 1 or int(h) < 1:
        raise ThesisError(f"--resolution {text!r}: expected WIDTHxHEIGHT, like 1024x768")
    return int(w), int(h)


def main(argv: list[str] | None = None, prog: str = "oqtools thesis") -> int:
    p = argparse.ArgumentParser(prog=prog, description="The thesis's Tables 6.1/6.2 and Figures 6.1-6.6 from sweeps "
                                            "(run through oqtools sweep where missing).")
    p.add_argument("--out", required=True, type=pathlib.Path, metavar="DIR", help="output folder (sweeps go to DIR/sweeps)")
    p.add_argument("--quick", action="store_true", help=f"a small grid, {QUICK_RESOLUTION[0]}x{QUICK_RESOLUTION[1]}, "
                                                        f"{QUICK_FRAMES} frames (for tests)")
    p.add_argument("--scene", action="append", default=[], metavar="NAME=CONFIG",
                   help="add a scene (or replace one of the thesis's by name), e.g. FairyForest=my/fairy.toml")
    p.add_argument("--scenes", metavar="DIR", help="scene folder (passed to oqbench --scenes)")
    p.add_argument("--oqbench", default=default_oqbench(), metavar="PATH")
    p.add_argument("--leaf-sizes", metavar="LIST", help="max triangles per BVH leaf (default: the thesis's 4..64)")
    p.add_argument("--sph-depths", metavar="LIST", help="SPH depths (default 3,4,5,6)")
    p.add_argument("--splits", metavar="LIST", help="split criteria (default first_sph,relative_area)")
    p.add_argument("--frames", type=int, metavar="N", help="frames per run (default: the config's; thesis 50)")
    p.add_argument("--resolution", metavar="WxH", help="resolution (default: the config's; thesis 1024x768)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="a config override for every run (repeatable), e.g. scene.object_triangles=5000")
    p.add_argument("--skip-frames", type=int, default=0, metavar="K", help="warm-up frames left out of the means")
    p.add_argument("--sweep-arg", action="append", default=[], metavar="ARG",
                   help="passed to oqtools sweep, e.g. --sweep-arg=--backend=slurm (repeatable)")
    p.add_argument("--al-samples", type=int, metavar="N",
                   help="AO and diffuse samples a pixel of the Aila-Laine table's runs (default: the framework's 32; "
                        f"--quick: {QUICK_AL_SAMPLES})")
    p.add_argument("--thesis-results", type=pathlib.Path, default=THESIS_RESULTS, metavar="CSV",
                   help="the thesis's published figures (default ../shared/docs/thesis-results.csv)")
    p.add_argument("--no-run", action="store_true", help="only read existing sweeps and image runs")
    p.add_argument("--no-images", action="store_true", help="leave out the image figures 6.1, 6.3, 6.5, 6.6")
    p.add_argument("--pdf", action="store_true", help="compile thesis.tex with pdflatex")
    args = p.parse_args(argv)
    args.prog = prog
    signal.signal(signal.SIGINT, signal.default_int_handler)  # Ctrl-C even if started with SIGINT ignored
    try:
        return run_command(prog, lambda: thesis(args))
    except KeyboardInterrupt:
        print(f"{prog}: interrupted; rerun the same command to resume", file=sys.stderr)
        return 130


def thesis(args) -> int:
    grid = QUICK_GRID if args.quick else FULL_GRID
    args.leaf_sizes = values(args.leaf_sizes, "--leaf-sizes") if args.leaf_sizes else grid["leaf"]
    args.sph_depths = values(args.sph_depths, "--sph-depths") if args.sph_depths else grid["depth"]
    args.splits = values(args.splits, "--splits") if args.splits else grid["split"]
    args.resolution = resolution(args.resolution) if args.resolution else (QUICK_RESOLUTION if args.quick else None)
    if args.frames is not None and args.frames < 1:
        raise ThesisError("--frames must be >= 1")
    args.frames = args.frames or (QUICK_FRAMES if args.quick else None)
    if args.al_samples is not None and args.al_samples < 1:
        raise ThesisError("--al-samples must be >= 1")
    args.al_samples = args.al_samples or (QUICK_AL_SAMPLES if args.quick else aila_laine.FRAMEWORK_SAMPLES)
    if args.skip_frames < 0 or (args.frames and args.skip_frames >= args.frames):
        raise ThesisError("--skip-frames must be >= 0 and leave at least one frame")
    if not args.no_run:
        check_oqbench(args.oqbench)
    args.out.mkdir(parents=True, exist_ok=True)
    scenes = table_scenes(args)
    for s in scenes:
        print(f"{args.prog}: {s['name']}: {'missing: ' + s['missing'] if s['missing'] else s['config']}", flush=True)
    run_sweeps(args, scenes)
    al_scenes = aila_laine.scenes(args)
    aila_laine.run_sweeps(args, al_scenes, run_sweep)
    written = []
    written += write_table(args, table_rows(args, scenes, "primary"), "primary", "6.1")
    written += write_table(args, table_rows(args, scenes, "shadow"), "shadow", "6.2")
    written += aila_laine.write(args, aila_laine.table_rows(args, al_scenes))
    written += sweep_figure(args, scenes, "primary", "6.2")
    written += sweep_figure(args, scenes, "shadow", "6.4")
    if not args.no_images:
        written += image_figures(args, scenes)
    tex = thesis_tex(args, not args.no_images)
    written.append(tex)
    if args.pdf:
        written.append(compile_pdf(tex))
    for path in written:
        print(f"wrote {path}")
    return 0

