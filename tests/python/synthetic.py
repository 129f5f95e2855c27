"""Synthetic run folders and a stand-in oqbench for the package's tests (no oqbench needed): the
frames.csv columns as bench/csv_schema.cpp writes them, a run.json, rows of a standard run (two
methods, primary and shadow rays, four frames) and of a Whitted run (shadow rays at bounces 0 and
1, reflection rays, refraction not producible), and FAKE_OQBENCH, a script that writes what
oqbench writes for a sweep point (conftest.py's fake_oqbench fixture)."""
import csv
import json
import textwrap

# frames.csv columns as bench/csv_schema.cpp writes them.
PASSES = ["gbuffer", "shading", "ray_init", "upload", "merge", "render_visible", "query", "render_new",
          "composite", "query_wait", "readback"]
COUNTERS = ["queries", "queries_visible", "qph_pairs", "qph_leaves", "pairs_rendered", "box_tests", "tri_tests",
            "nodes_visited"]
COLUMNS = (["scene", "method", "ray_type", "bounce", "frame", "width", "height", "rays", "hits", "cast_ms",
            "wall_ms", "mrays_s", "clock", "build_ms", "hit_agreement", "triangle_agreement", "shadow_agreement",
            "rmse", "psnr_db"]
           + [f"pass_{p}_ms" for p in PASSES] + COUNTERS + ["box_tests_per_ray", "tri_tests_per_ray"])
# frames.csv before the Whitted ray tree: no bounce, no triangle agreement.
OLD_COLUMNS = [c for c in COLUMNS if c not in ("bounce", "triangle_agreement")]

META = {
    "status": "complete", "frames_done": 4, "frames_planned": 4, "started_utc": "2026-01-01T00:00:00Z",
    "oqbench": {"git_revision": "0123456789abcdef0123", "git_dirty": False, "build_type": "Release",
                "compiler": "GNU-12.2.0"},
    "machine": {"cpu_model": "Test CPU", "hardware_threads": 2, "memory_gib": 8.0, "os": "Linux", "hostname": "h"},
    "libraries": {"embree": "3.13.5"},
    "scene": {"name": "room", "triangles": 1234, "source": "builtin:default-room"},
    "config": {"render": {"width": 8, "height": 4}, "oq": {"sph_depth": 4}},
    "methods": {"embree-packet16": {"build_ms": 1.0, "description": {}},
                "oq": {"build_ms": 2.0, "description": {"gl_renderer": "Test GPU/PCIe", "gl_vendor": "V",
                                                       "gl_version": "4.6", "gl_software": "false"}}},
}


def row(method, ray_type, frame, rays, cast_ms, bounce=0, **extra):
    r = {c: "" for c in COLUMNS}
    r.update(scene="room", method=method, ray_type=ray_type, bounce=bounce, frame=frame, width=8, height=4,
             rays=rays, hits=rays, cast_ms=cast_ms, wall_ms=cast_ms, mrays_s=rays / (cast_ms * 1e3) if cast_ms else 0.0,
             clock="cpu_wall", build_ms=1.5, psnr_db=40.0)
    r["hit_agreement" if ray_type != "shadow" else "shadow_agreement"] = 1.0
    r.update(extra)
    return r


def not_cast_row(method, ray_type, frame):
    """A ray type the scene cannot produce, as oqbench writes it: 0 rays, clock "none"."""
    return row(method, ray_type, frame, 0, 0.0, mrays_s=0.0, clock="none", hit_agreement="", psnr_db=40.0)


def write_run(path, rows, meta=META, columns=COLUMNS):
    path.mkdir(parents=True, exist_ok=True)
    with open(path / "frames.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns, lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow({c: r.get(c, "") for c in columns})
    if meta is not None:
        (path / "run.json").write_text(json.dumps(meta))
    return path


# Cast times chosen so that sum(rays)/sum(time) differs from the mean of the per-frame rates.
P16_MS = [1.0, 2.0, 4.0, 1.0]
OQ_MS = [10.0, 5.0, 4.0, 3.0]
OQ_QUERIES = [900, 100, 60, 40]


def standard_rows():
    rows = []
    for f in range(4):
        rows.append(row("embree-packet16", "primary", f, 32, P16_MS[f]))
        rows.append(row("embree-packet16", "shadow", f, 20 + f, P16_MS[f] / 2))
        rows.append(row("oq", "primary", f, 32, OQ_MS[f], queries=OQ_QUERIES[f], pairs_rendered=10 + f,
                        pass_query_ms=OQ_MS[f] / 2, pass_gbuffer_ms=0.5, box_tests_per_ray=7.0 + f,
                        clock="timer_query", hit_agreement=1.0 - 0.25 * (f == 2),
                        psnr_db="inf" if f else 30.0))
        rows.append(row("oq", "shadow", f, 20 + f, OQ_MS[f], queries=OQ_QUERIES[f] // 2, clock="timer_query"))
    return rows


def records_by_key(records):
    return {(r["method"], r["ray_type"]): r for r in records}


NO_GLASS = "no transparent material (MTL illum 4/6/7/9 or d < 1, or a [shading.materials] transmission)"
WHITTED_META = dict(META, frames_done=3, frames_planned=3, ray_plan={
    "max_depth": 1, "warnings": ["run.ray_types asks for 'refraction' rays, but scene 'room' cannot produce any"],
    "ray_types": {  # sorted by name, as oqbench writes them
        "primary": {"run": True, "requested": True, "producible": True, "bounces": [0, 0], "reason": ""},
        "reflection": {"run": True, "requested": True, "producible": True, "bounces": [0, 0], "reason": ""},
        "refraction": {"run": False, "requested": True, "producible": False, "bounces": [0, 0],
                       "reason": NO_GLASS},
        "shadow": {"run": True, "requested": True, "producible": True, "bounces": [0, 1], "reason": ""}}})
P16_SHADOW1_MS = [0.5, 0.25, 0.25]
OQ_SHADOW1_MS = [4.0, 2.0, 2.0]


def whitted_rows(shadow1_factor=1.0, refraction_rays=0, oq_triangle=0.5):
    rows = []
    for f in range(3):
        for method, scale in (("embree-packet16", 1.0), ("oq", 4.0)):
            shadow1 = (P16_SHADOW1_MS if method == "embree-packet16" else OQ_SHADOW1_MS)[f]
            tri = oq_triangle if (method == "oq" and f == 1) else 1.0
            rows.append(row(method, "primary", f, 32, 1.0 * scale, triangle_agreement=tri))
            rows.append(row(method, "shadow", f, 30, 0.5 * scale))
            rows.append(row(method, "reflection", f, 8, 0.1 * scale, triangle_agreement=1.0))
            rows.append(row(method, "shadow", f, 10 + f, shadow1 / shadow1_factor, bounce=1))
            rows.append(row(method, "refraction", f, refraction_rays, 0.1, hit_agreement=1.0)
                        if refraction_rays else not_cast_row(method, "refraction", f))
    return rows


def scaled_rows(factor=1.0, agreement=1.0, drop=None):
    rows = []
    for r in standard_rows():
        if drop and (r["method"], r["ray_type"]) == drop:
            continue
        r = dict(r, cast_ms=r["cast_ms"] / factor)
        if r["method"] == "embree-packet16" and r["ray_type"] == "primary":
            r["hit_agreement"] = agreement
        rows.append(r)
    return rows


FAKE_OQBENCH = textwrap.dedent("""\
    #!{python}
    # Stands in for oqbench: writes frames.csv and run.json like it (shadow rays at bounces 0 and
    # 1, refraction not producible: 0 rays), logs its --out folder, fails with exit 2 for
    # oq.sph_depth=99.
    import csv, json, pathlib, sys
    args = sys.argv[1:]
    out = pathlib.Path(args[args.index("--out") + 1])
    sets = dict(args[i + 1].split("=", 1) for i, a in enumerate(args) if a == "--set")
    with open({log!r}, "a") as f:
        f.write(out.name + "\\n")
    if sets.get("oq.sph_depth") == "99":
        print("oqbench: error: c.toml: oq.sph_depth: 99 is out of range", file=sys.stderr)
        sys.exit(2)
    out.mkdir(parents=True, exist_ok=True)
    leaf = int(sets.get("oq.max_leaf_triangles", "8"))
    with open(out / "frames.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["scene", "method", "ray_type", "bounce", "frame", "rays", "cast_ms", "clock", "hit_agreement",
                    "queries"])
        for frame in range(3):
            for method in ("embree-packet16", "oq"):
                for ray_type, bounce in (("primary", 0), ("shadow", 0), ("shadow", 1)):
                    ms = leaf * (10.0 if method == "oq" else 1.0) / (bounce + 1)
                    w.writerow(["room", method, ray_type, bounce, frame, 1000, ms, "cpu_wall", 1,
                                7 if method == "oq" else ""])
                w.writerow(["room", method, "refraction", 0, frame, 0, 0, "none", "", ""])
    plan = {{"refraction": {{"run": False, "reason": "no glass"}}}}
    (out / "run.json").write_text(json.dumps({{"status": "complete", "frames_done": 3, "frames_planned": 3,
                                              "ray_plan": {{"max_depth": 1, "ray_types": plan}}}}))
""")


def write_images_run(d, scene="room", methods=("oq",), size=(16, 8), test_size=None, reference="groundtruth",
                     spot=True):
    """A run folder with a grey reference image and, per method, the same image with a white spot."""
    from PIL import Image  # Pillow: python/requirements.txt
    images = d / "images"
    images.mkdir(parents=True)
    (d / "run.json").write_text(json.dumps({"status": "complete", "scene": {"name": scene},
                                            "methods": {m: {} for m in methods}}))
    Image.new("RGB", size, (90, 90, 90)).save(images / f"{scene}-{reference}-f0000.png")
    for m in methods:
        img = Image.new("RGB", test_size or size, (90, 90, 90))
        if spot:
            img.putpixel((2, 2), (255, 255, 255))
        img.save(images / f"{scene}-{m}-f0000.png")
        img.save(images / f"{scene}-{m}-errors-f0000.png")  # not a method image: skipped
    return d
