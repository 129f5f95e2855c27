"""`oqtools thesis --quick` end to end with the real oqbench: the sweeps, Tables 6.1/6.2 (best
point, both shadow conventions, published rows, the GL kernels on the OQ method's device, missing
scenes), Figures 6.1-6.6, and thesis.tex compiled by pdflatex and looked at through pdftoppm."""
import csv
import json
import shutil
import subprocess

import matplotlib.image as mpimg
import numpy as np
import pytest

from conftest import OQTOOLS, ROOT

THESIS = [*OQTOOLS, "thesis"]
PUBLISHED = """table,scene,scene_triangles,method,rays,mrays_s,time_ms,hardware,source_note
6.1,Sibenik,75283,oq (thesis),primary,6.4,122.01,GeForce GTX 470 + Core 2 Quad Q9550,best configuration: max 20 triangles per leaf; SPH depth 4
6.1,Sibenik,75283,AL09 Kepler dynamic fetch,primary,120.8,6.52,GeForce GTX 470,
6.2,Sibenik,75283,oq (thesis),shadow,5.4,140,GeForce GTX 470 + Core 2 Quad Q9550,printed as 0.14 s
"""


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


EMBREE_NAMES = {"embree-single": "Embree 3, single rays (rtcIntersect1)",
                "embree-packet4": "Embree 3, 4-wide packets (rtcIntersect4)",
                "embree-packet8": "Embree 3, 8-wide packets (rtcIntersect8)",
                "embree-packet16": "Embree 3, 16-wide packets (rtcIntersect16)"}
GL_NAMES = {"gl-while-while": "While-while kernel, GLSL compute (this build, same GL device as OQ)",
            "gl-speculative-while-while":
                "Speculative while-while kernel, GLSL compute (this build, same GL device as OQ)"}
SAME_DEVICE = "ran on the same GL device and clock"


def expected_embree_labels(sweep_dir):
    """method -> the label Tables 6.1/6.2 must give it, from the run.json of the sweep point that
    ran it: a packet width Embree emulated on this machine's ISA (build_info.embree_packet_native
    = 0, e.g. 16 on AVX2) says so and how; a native one (and runs without the field) does not."""
    labels = {}
    for path in sorted(sweep_dir.glob("*/run.json")):
        meta = json.loads(path.read_text())
        for method in meta["config"]["run"]["methods"]:
            if method not in EMBREE_NAMES:  # the Aila-Laine runs' oq and truth
                continue
            info = meta["methods"][method]["build_info"]
            label = EMBREE_NAMES[method]
            if info.get("embree_packet_native") == 0:
                width, kernel = int(info["embree_packet_width"]), int(info["embree_kernel_width"])
                label += f", emulated as {width // kernel} x {kernel}-wide ({meta['libraries']['embree_isa_used']})"
            labels[method] = label
    assert set(labels) == set(EMBREE_NAMES), labels
    return labels


@pytest.fixture(scope="module")
def quick(oqbench, tmp_path_factory):
    for tool in ("pdflatex", "pdftoppm"):
        if not shutil.which(tool):
            pytest.fail(f"{tool} not installed: run scripts/bootstrap.sh --test-deps")
    out = tmp_path_factory.mktemp("thesis")
    published = out / "published.csv"
    published.write_text(PUBLISHED)
    empty = out / "no-scenes"
    empty.mkdir()
    cmd = [*THESIS, "--quick", "--out", str(out / "thesis"), "--scenes", str(empty),
           "--scene", f"Room=configs/default.toml", "--set", "scene.object_triangles=3000",
           "--thesis-results", str(published), "--oqbench", str(oqbench), "--pdf"]
    done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stdout + done.stderr
    return out / "thesis", done


def test_tables_hold_the_best_point_and_the_published_rows(quick):
    out, _ = quick
    rows = read_csv(out / "table-6-1.csv")
    by_scene = {}
    for r in rows:
        by_scene.setdefault(r["scene"], []).append(r)
    # Scenes that are not here are marked, not fatal: Sibenik and Conference (no scene folder),
    # FairyForest (no config at all).
    for name in ("Sibenik", "Conference", "FairyForest"):
        ours = [r for r in by_scene[name] if r["method"] == "OQ method (this build)"]
        assert [r["status"] for r in ours] == ["missing"], name
    assert "no config" in next(r["note"] for r in by_scene["FairyForest"])
    published = [r for r in by_scene["Sibenik"] if r["status"] == "published"]
    assert [r["method"] for r in published] == ["OQ method (published)",
                                                "Aila & Laine 2009 kernel: Kepler dynamic fetch (published)"]
    assert published[0]["hardware"].endswith(", 2014") and published[0]["time_ms"] == "122.01"
    room = {r["method"]: r for r in by_scene["Room"]}
    assert set(room) == {"OQ method (this build)", *expected_embree_labels(out / "sweeps" / "room-embree").values(),
                         *GL_NAMES.values()}
    oq = room["OQ method (this build)"]
    assert oq["resolution"] == "128x96" and oq["frames"] == "3"
    # The best-point rule: the lowest mean cast time of the sweep's primary rows.
    sweep = [r for r in read_csv(out / "sweeps" / "room-oq" / "sweep.csv")
             if r["ray_type"] == "primary" and r["bounce"] == "0"]
    assert len(sweep) == 8
    best = min(sweep, key=lambda r: float(r["cast_ms_mean"]))
    assert oq["configuration"].startswith(f"{best['oq.max_leaf_triangles']} tris/leaf, SPH depth {best['oq.sph_depth']}")
    assert float(oq["time_ms"]) == pytest.approx(float(best["cast_ms_mean"]), rel=1e-6)
    assert float(oq["mrays_pixels"]) == pytest.approx(128 * 96 / (float(oq["time_ms"]) * 1e3), rel=1e-6)
    assert float(oq["agreement"]) >= 0.999


def test_the_gl_kernels_run_on_the_oq_methods_device(quick):
    """Both tables hold Aila and Laine's two kernels as measured on the OQ method's GL renderer and
    clock (from DIR/sweeps/room-gl, a point each), and the caption says so: their ratio to the OQ
    method is the thesis's kind."""
    out, _ = quick
    oq_clock = {r["ray_type"]: r["clock"] for r in read_csv(out / "sweeps" / "room-oq" / "sweep.csv")}
    gl_sweep = read_csv(out / "sweeps" / "room-gl" / "sweep.csv")
    assert {r["method"] for r in gl_sweep} == set(GL_NAMES) and len(gl_sweep) == 4  # 2 kernels x primary, shadow
    oq_renderer = json.loads(next((out / "sweeps" / "room-oq").glob("*/run.json")).read_text())
    oq_renderer = oq_renderer["methods"]["oq"]["description"]["gl_renderer"]
    for point in (out / "sweeps" / "room-gl").glob("*/run.json"):
        meta = json.loads(point.read_text())
        (method,) = meta["config"]["run"]["methods"]
        assert meta["methods"][method]["description"]["gl_renderer"] == oq_renderer, point
    for number, ray_type in (("6-1", "primary"), ("6-2", "shadow")):
        rows = [r for r in read_csv(out / f"table-{number}.csv") if r["scene"] == "Room"]
        oq = next(r for r in rows if r["method"] == "OQ method (this build)")
        for method, label in GL_NAMES.items():
            r = next(r for r in rows if r["method"] == label)
            assert r["status"] == "measured" and float(r["mrays_pixels"]) > 0, r
            assert r["hardware"] == oq["hardware"] and oq_renderer in r["hardware"], (r, oq)
            assert (r["resolution"], r["frames"], r["pixels"]) == ("128x96", "3", str(128 * 96)), r
            assert r["configuration"] == "16 tris/leaf" and float(r["agreement"]) >= 0.999, r
            row = next(x for x in gl_sweep if x["method"] == method and x["ray_type"] == ray_type)
            assert row["clock"] == oq_clock[ray_type], (row, oq_clock)
            assert float(r["time_ms"]) == pytest.approx(float(row["cast_ms_mean"]), rel=1e-6)
        md = (out / f"table-{number}.md").read_text()
        assert f"{SAME_DEVICE} ({oq_clock[ray_type]}) as the OQ method" in md, md
        assert "here the GLSL kernels cast " in md, md
        # The thesis's ratio beside ours: Sibenik's published Kepler kernel, 120.8 / 6.4 MRays/s; Table
        # 6.2 has no published kernel.
        assert ("those kernels cast 19x its OQ method's MRays/s" if number == "6-1" else "(its Table 6.1)") in md, md
        assert SAME_DEVICE in (out / f"table-{number}.tex").read_text()


def test_gl_rows_sit_beside_the_published_kernels(quick, oqbench, tmp_path):
    """--no-run on copies of the quick run's sweeps: Room with published rows (the GL kernels go just
    before Aila and Laine's CUDA rows; in Table 6.2, which has none, after ours), NoGL without a gl
    sweep (its rows are left out, not an error), Elsewhere whose GL renderer differs (the caption no
    longer claims the thesis's kind of ratio)."""
    out, _ = quick
    sweeps = tmp_path / "thesis" / "sweeps"
    for scene in ("room", "nogl", "elsewhere"):
        for kind in ("oq", "embree", "gl"):
            if (scene, kind) != ("nogl", "gl"):
                shutil.copytree(out / "sweeps" / f"room-{kind}", sweeps / f"{scene}-{kind}")
    for point in (sweeps / "elsewhere-gl").glob("*/run.json"):
        meta = json.loads(point.read_text())
        for info in meta["methods"].values():
            info.get("description", {})["gl_renderer"] = "Another GPU"
        point.write_text(json.dumps(meta))
    published = tmp_path / "published.csv"
    published.write_text(PUBLISHED.replace("Sibenik,75283", "Room,12042"))
    done = subprocess.run([*THESIS, "--quick", "--out", str(tmp_path / "thesis"), "--no-run", "--no-images",
                           "--scenes", str(out.parent / "no-scenes"), "--thesis-results", str(published),
                           "--oqbench", str(oqbench),
                           *(f"--scene={n}=configs/default.toml" for n in ("Room", "NoGL", "Elsewhere"))],
                          cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    embree = expected_embree_labels(out / "sweeps" / "room-embree")
    labels = [embree[m] for m in EMBREE_NAMES]  # the tables' order
    gl = list(GL_NAMES.values())
    for number, room_order in (("6-1", ["OQ method (this build)", *labels, "OQ method (published)", *gl,
                                        "Aila & Laine 2009 kernel: Kepler dynamic fetch (published)"]),
                               ("6-2", ["OQ method (this build)", *labels, *gl, "OQ method (published)"])):
        rows = read_csv(tmp_path / "thesis" / f"table-{number}.csv")
        assert [r["method"] for r in rows if r["scene"] == "Room"] == room_order, number
        assert [r["method"] for r in rows if r["scene"] == "NoGL"] == ["OQ method (this build)", *labels], number
        assert [r["method"] for r in rows if r["scene"] == "Elsewhere"][-2:] == gl, number
        md = (tmp_path / "thesis" / f"table-{number}.md").read_text()
        assert SAME_DEVICE not in md and "ran on another GL device or clock" in md, md


def test_the_aila_laine_table_marks_missing_scenes_and_holds_the_published_rows(quick):
    out, _ = quick
    rows = read_csv(out / "table-aila-laine.csv")
    for scene in ("Sibenik", "Conference"):
        mine = [r for r in rows if r["scene"] == scene]
        assert [r["status"] for r in mine if r["status"] != "published"] == ["missing"], scene
        pub = {r["method"]: r for r in mine if r["status"] == "published"}
        assert len(pub) == 5, pub  # 3 kernels of HPG 2009 and 2 of the 2012 addendum
    # As the framework's results.txt prints them (Sibenik, the addendum's Fermi kernel; HPG 2009's
    # speculative while-while on the GTX 285), every digit.
    fermi = next(r for r in rows if r["scene"] == "Sibenik" and r["method"] == "fermi_speculative_while_while (published)")
    assert (fermi["primary_mrays_s"], fermi["ao_mrays_s"], fermi["diffuse_mrays_s"]) == ("243.4", "244.1", "94.7")
    assert fermi["hardware"] == "GeForce GTX 480, 2012" and "NVR-2012-02" in fermi["note"]
    md = (out / "table-aila-laine.md").read_text()
    assert "| 117.5 | 119.6 | 46.8 |" in md and "GTX 285 (2009)" in md
    assert r"\input{table-aila-laine.tex}" in (out / "thesis.tex").read_text()


def test_shadow_table_reports_both_ray_counts(quick):
    out, _ = quick
    oq = next(r for r in read_csv(out / "table-6-2.csv") if r["scene"] == "Room" and r["status"] == "measured")
    pixels, active = int(oq["pixels"]), float(oq["active_rays"])
    assert pixels == 128 * 96 and 0 < active < pixels  # shadow rays only from hits that face the light
    ms = float(oq["time_ms"])
    assert float(oq["mrays_pixels"]) == pytest.approx(pixels / (ms * 1e3), rel=1e-6)
    assert float(oq["mrays_active"]) == pytest.approx(active / (ms * 1e3), rel=1e-3)
    md = (out / "table-6-2.md").read_text()
    assert "MRays/s (per pixel)" in md and "MRays/s (active rays)" in md and "Time [s]" in md
    tex = (out / "table-6-2.tex").read_text()
    assert r"\toprule" in tex and r"\bottomrule" in tex and "Room (" in tex


def test_figures_and_the_compiled_pdf(quick, tmp_path):
    out, _ = quick
    for n in ("6-1", "6-2", "6-3", "6-4", "6-5", "6-6"):
        assert (out / f"figure-{n}.pdf").stat().st_size > 1000
        image = mpimg.imread(out / f"figure-{n}.png")
        assert image.std() > 0.05, n  # not blank
    # Every figure's rendered image is truth's image of the same setting (the run's own
    # groundtruth image) to within one 8-bit step: measured identical in all seven runs.
    runs = sorted((out / "images").iterdir())
    assert len(runs) == 7, runs
    for run in runs:
        oq = mpimg.imread(next((run / "images").glob("*-oq-f0000.png")))[..., :3]
        truth = mpimg.imread(next((run / "images").glob("*-groundtruth-f0000.png")))[..., :3]
        assert oq.shape == truth.shape and np.abs(oq - truth).max() <= 1.5 / 255, run.name

    # And each figure's two settings give two different pictures, in truth's images too (the
    # default room stands in for every figure's scene: the fixture has no scenes).
    def truth_of(figure, variant):
        run = out / "images" / f"{figure}-default-room-{variant}"
        return mpimg.imread(run / "images" / "default-room-groundtruth-f0000.png")[..., :3]

    def pixels_apart(a, b):
        return int((np.abs(a - b).max(axis=2) > 2 / 255).sum())

    # 6.6: front-face-only refraction against the exact image: the glass sphere (measured 612 of
    # 12,288 pixels at 128x96).
    assert pixels_apart(truth_of("6.6", "front-face-only"), truth_of("6.6", "front-and-back-faces")) > 300
    # 6.3: without shadow rays every surface facing the light is lit: brighter, never darker.
    without, with_ = truth_of("6.3", "without-shadows"), truth_of("6.3", "with-shadows")
    assert pixels_apart(without, with_) > 400 and (without >= with_ - 1.5 / 255).all()  # measured 727
    # 6.5: the mirror block and the glass sphere without their rays (measured 1,185 pixels).
    assert pixels_apart(truth_of("6.5", "no-reflection-rays"), truth_of("6.5", "reflection-rays")) > 600
    pdf = out / "thesis.pdf"
    assert pdf.stat().st_size > 10000
    # Every float is in the PDF (LaTeX may put two on a page, so pages are not counted).
    text = subprocess.run(["pdftotext", "-layout", str(pdf), "-"], check=True, capture_output=True,
                          text=True).stdout
    for caption in ("Table 6.1", "Table 6.2", *(f"Figure 6.{k}" for k in range(1, 7))):
        assert caption in text, caption
    subprocess.run(["pdftoppm", "-r", "40", "-png", str(pdf), str(tmp_path / "page")], check=True)
    pages = sorted(tmp_path.glob("page-*.png"))
    assert len(pages) >= 4  # two tables and six figures take at least four pages
    first = mpimg.imread(pages[0])
    assert first.std() > 0.02  # the first page holds Table 6.1, not white
    log = (out / "thesis.log").read_text(errors="replace")
    assert "LaTeX Warning: Reference" not in log and "Overfull \\hbox" not in log.split("table-6-1.tex")[0]


def test_rerun_reads_what_is_there(quick, oqbench):
    out, _ = quick
    again = subprocess.run([*THESIS, "--quick", "--out", str(out), "--scene",
                            "Room=configs/default.toml", "--set", "scene.object_triangles=3000", "--no-run",
                            "--no-images", "--oqbench", str(oqbench), "--scenes", str(out.parent / "no-scenes"),
                            "--thesis-results", str(out.parent / "published.csv")],
                           cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert again.returncode == 0, again.stderr
    assert "image run" not in again.stdout and "wrote" in again.stdout


def test_bad_arguments_are_one_line_errors(tmp_path):
    for args, text in ((["--resolution", "big"], "--resolution 'big'"), (["--scene", "nameonly"], "NAME=CONFIG"),
                       (["--frames", "0"], "--frames")):
        done = subprocess.run([*THESIS, "--out", str(tmp_path / "t"), *args, "--no-run"],
                              capture_output=True, text=True)
        assert done.returncode == 2 and text in done.stderr, done.stderr
        assert len(done.stderr.strip().splitlines()) == 1


# ---- on the real scenes: Sibenik and Conference measured, the image figures
# from Conference and the Cornell boxes, a render.max_depth = 0 run among them ----------------


@pytest.fixture(scope="module")
def real(oqbench, real_scenes, tmp_path_factory):
    """`oqtools thesis` on the real scenes: one grid point (8 tris/leaf, SPH depth 3, FirstSPH), 32x24, 1
    frame; the Embree sweep and the image runs as always (about 25 s on 2 cores)."""
    out = tmp_path_factory.mktemp("thesis-real")
    published = out / "published.csv"
    published.write_text(PUBLISHED)
    cmd = [*THESIS, "--out", str(out / "thesis"), "--scenes", str(real_scenes),
           "--leaf-sizes", "8", "--sph-depths", "3", "--splits", "first_sph", "--resolution", "32x24",
           "--frames", "1", "--al-samples", "4", "--thesis-results", str(published), "--oqbench", str(oqbench)]
    done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stdout + done.stderr
    return out / "thesis"


def test_real_scenes_tables(real):
    for number, ray_type in (("6-1", "primary"), ("6-2", "shadow")):
        rows = read_csv(real / f"table-{number}.csv")
        for scene, slug in (("Sibenik", "sibenik"), ("Conference", "conference")):
            mine = {r["method"]: r for r in rows if r["scene"] == scene and r["status"] == "measured"}
            labels = expected_embree_labels(real / "sweeps" / f"{slug}-embree")
            assert set(mine) == {"OQ method (this build)", *labels.values(), *GL_NAMES.values()}, \
                (scene, set(mine))
            point = next((real / "sweeps" / f"{slug}-oq").glob("*/run.json"))
            meta = json.loads(point.read_text())
            sweep = [r for r in read_csv(real / "sweeps" / f"{slug}-oq" / "sweep.csv")
                     if r["ray_type"] == ray_type and r["bounce"] == "0"]
            oq = mine["OQ method (this build)"]
            assert int(oq["triangles"]) == meta["scene"]["triangles"] and meta["scene"]["name"] == slug
            assert oq["configuration"] == "8 tris/leaf, SPH depth 3, FirstSPH" and oq["resolution"] == "32x24"
            assert len(sweep) == 1 and float(oq["time_ms"]) == pytest.approx(float(sweep[0]["cast_ms_mean"]))
            assert float(oq["agreement"]) >= 0.99, oq
            for method, label in labels.items():
                r = mine[label]
                assert r["embree_isa"] and float(r["agreement"]) >= 0.99, r
                emulated = ", emulated as " in label
                assert ("emulated" in r["embree_packets"]) == emulated, r
            for label in GL_NAMES.values():
                r = mine[label]
                assert r["hardware"] == oq["hardware"] and r["resolution"] == "32x24", r
                assert float(r["mrays_pixels"]) > 0 and float(r["agreement"]) >= 0.99, r
            md = (real / f"table-{number}.md").read_text()
            assert SAME_DEVICE in md
            if any(", emulated as " in label for label in labels.values()):
                assert "Rows marked emulated" in md


def test_real_scenes_aila_laine_table(real):
    """Every method on the same primary, AO and diffuse rays of the five views (4 samples, 32x24,
    5 frames): a rate for each type, the OQ method's and truth's agreement with truth 1.000000
    (measured on both scenes), the GL kernels on the OQ method's GL renderer, and the OQ method's
    queries per ray growing from primary to AO to diffuse (Sibenik: 4.0, 11.1, 36.9)."""
    rows = read_csv(real / "table-aila-laine.csv")
    for scene, slug in (("Sibenik", "sibenik"), ("Conference", "conference")):
        mine = {r["method"]: r for r in rows if r["scene"] == scene and r["status"] == "measured"}
        labels = expected_embree_labels(real / "sweeps" / f"{slug}-aila-laine")
        assert set(mine) == {"OQ method (this build)", "truth (double-precision single rays)", *labels.values(),
                             *GL_NAMES.values()}
        for r in mine.values():
            assert r["resolution"] == "32x24" and r["frames"] == "5" and r["samples"] == "4", r
            # The OQ method and truth agree to 1.000000; the float tracers (Embree, the GL kernels) to 0.99.
            exact = r["method"] in ("OQ method (this build)", "truth (double-precision single rays)")
            for t in ("primary", "ao", "diffuse"):
                assert float(r[f"{t}_mrays_s"]) > 0, (t, r)
                assert float(r[f"{t}_agreement"]) >= (0.9999 if exact else 0.99), (t, r)
        oq = mine["OQ method (this build)"]
        for label in GL_NAMES.values():
            assert mine[label]["hardware"] == oq["hardware"], mine[label]
        q = [float(oq[f"{t}_queries_per_ray"]) for t in ("primary", "ao", "diffuse")]
        assert q[0] < q[1] < q[2], q
        sweep = read_csv(real / "sweeps" / f"{slug}-aila-laine" / "sweep.csv")
        ao = next(r for r in sweep if r["method"] == "oq" and r["ray_type"] == "ao")
        assert float(oq["ao_mrays_s"]) == pytest.approx(float(ao["mrays_s"]))
        meta = json.loads(next((real / "sweeps" / f"{slug}-aila-laine").glob("*/run.json")).read_text())
        assert meta["ray_plan"]["ray_types"]["ao"]["radius"] == (5.0 if slug == "sibenik" else 362.0)


def test_real_scenes_image_figures(real):
    """6.3 from Conference, 6.5 from CornellBox-Mirror (without reflection rays: render.max_depth =
    0, whose run `oqtools summarize` reads, with the reflection rays' note), 6.6 from CornellBox-Sphere."""
    images = real / "images"
    for run, scene in (("6.3-conference-with-shadows", "conference"), ("6.5-cornellbox-mirror-reflection-rays",
                                                                      "CornellBox-Mirror"),
                       ("6.6-cornellbox-sphere-front-face-only", "CornellBox-Sphere")):
        assert json.loads((images / run / "run.json").read_text())["scene"]["name"] == scene, run
    depth0 = images / "6.5-cornellbox-mirror-no-reflection-rays"
    assert json.loads((depth0 / "run.json").read_text())["config"]["render"]["max_depth"] == 0
    done = subprocess.run([*OQTOOLS, "summarize", str(depth0), "--format", "csv"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    notes = {r["ray_type"]: r["note"] for r in csv.DictReader(done.stdout.splitlines()) if r["note"]}
    assert notes["reflection"] == "0 rays: render.max_depth = 0", notes
    mirror = mpimg.imread(next((images / "6.5-cornellbox-mirror-reflection-rays" / "images").glob("*-oq-f0000.png")))
    flat = mpimg.imread(next((depth0 / "images").glob("*-oq-f0000.png")))
    assert np.abs(mirror - flat).max() > 0.1  # the mirror shows the room only with reflection rays
    for n in ("6-1", "6-2", "6-3", "6-4", "6-5", "6-6"):
        assert mpimg.imread(real / f"figure-{n}.png").std() > 0.05, n


def test_the_aila_laine_runs_take_the_framework_samples_by_default(tmp_path, monkeypatch):
    """Without --al-samples the table's runs cast the framework's 32 samples (and always name them in
    a grid: a sweep needs one), --quick 2."""
    from oqtools import aila_laine, thesis
    seen = []

    def fake_sweep(args, config, out, grid, sets, with_frames=True):
        seen.append((config.name, grid, sets, with_frames))

    empty = tmp_path / "none"
    empty.mkdir()
    monkeypatch.setattr(aila_laine, "scenes", lambda args: [{"name": "Sibenik", "config": tmp_path / "s.toml",
                                                             "missing": None}])
    monkeypatch.setattr(thesis, "run_sweeps", lambda args, scenes: None)
    monkeypatch.setattr(thesis, "check_oqbench", lambda path: None)
    monkeypatch.setattr(thesis, "run_sweep", fake_sweep)
    for extra, samples in (([], 32), (["--quick"], 2), (["--al-samples", "7"], 7)):
        seen.clear()
        assert thesis.main(["--out", str(tmp_path / "out"), "--scenes", str(empty), "--no-images", *extra]) == 0
        (name, grid, sets, with_frames), = seen
        assert grid == [f"render.ao_samples={samples}", f"render.diffuse_samples={samples}"], grid
        assert "camera.frames=5" in sets and not with_frames
