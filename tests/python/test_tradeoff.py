"""`oqtools tradeoff` (oqtools.tradeoff) on synthetic sweeps: which points a setting counts for, the Pareto
front and the dominated points, the error budgets, an empty front, and the files the command
writes (the plot through matplotlib, as the pinned requirements install it)."""
import csv
import json

from conftest import oqtools
from oqtools import tradeoff
from synthetic import write_images_run

COLUMNS = ["scene", "method", "ray_type", "bounce", "frame", "rays", "cast_ms", "clock", "hit_agreement",
           "shadow_agreement", "psnr_db"]

# point -> values, and per method x ray type: (ms per frame, worst agreement, PSNR)
POINTS = {
    "exact": ({}, {("oq", "primary"): (10.0, 1.0, 60.0), ("oq", "shadow"): (8.0, 1.0, 60.0),
                   ("embree-packet16", "primary"): (1.0, 1.0, 60.0)}),
    # faster and a little wrong
    "visibility_threshold-4": ({"oq.visibility_threshold": "4"},
                               {("oq", "primary"): (5.0, 0.995, 35.0), ("oq", "shadow"): (4.0, 0.99, 35.0),
                                ("embree-packet16", "primary"): (1.1, 1.0, 60.0)}),
    # slower and wrong: dominated
    "query_stride-2": ({"oq.query_stride": "2"},
                       {("oq", "primary"): (12.0, 0.98, 30.0), ("oq", "shadow"): (9.0, 0.97, 30.0),
                        ("embree-packet16", "primary"): (0.9, 1.0, 60.0)}),
    # as exact and faster: exact is dominated on primary rays
    "invisible_requery_interval-2": ({"oq.invisible_requery_interval": "2"},
                                     {("oq", "primary"): (9.0, 1.0, 60.0), ("oq", "shadow"): (8.5, 0.9995, 55.0),
                                      ("embree-packet16", "primary"): (1.0, 1.0, 60.0)}),
    # only the Embree tracer's
    "embree_robust-false": ({"reference.embree_robust": "false"},
                            {("oq", "primary"): (3.0, 0.5, 10.0), ("oq", "shadow"): (3.0, 0.5, 10.0),
                             ("embree-packet16", "primary"): (0.8, 0.9999, 58.0)}),
}


def write_sweep(path, points=POINTS, frames=3, incomplete=()):
    path.mkdir(parents=True, exist_ok=True)
    index = {"points": []}
    for name, (values, figures) in points.items():
        index["points"].append({"name": name, "values": values, "status": "complete"})
        d = path / name
        d.mkdir(exist_ok=True)
        (d / "run.json").write_text(json.dumps({"status": "interrupted" if name in incomplete else "complete"}))
        with open(d / "frames.csv", "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(COLUMNS)
            for frame in range(frames):
                for (method, ray_type), (ms, agreement, psnr) in figures.items():
                    # the worst frame is the last; shadow rays in two bounces that add up to ms
                    ag = agreement if frame == frames - 1 else 1.0
                    bounces = [(0, ms / 2), (1, ms / 2)] if ray_type == "shadow" else [(0, ms)]
                    for bounce, bms in bounces:
                        w.writerow(["room", method, ray_type, bounce, frame, 100, bms, "cpu_wall",
                                    ag if ray_type != "shadow" else "", ag if ray_type == "shadow" else "", psnr])
    (path / "sweep.json").write_text(json.dumps(index))
    return path


def series_of(tmp_path, **kw):
    points = tradeoff.load_points(write_sweep(tmp_path / "sw"))
    return tradeoff.build_series(points, kw.get("skip_frames", 0), kw.get("max_error"))


def by_point(entries):
    return {e["point"]: e for e in entries}


def test_settings_count_only_for_the_methods_they_reach(tmp_path):
    series = series_of(tmp_path)
    assert set(series) == {("room", "oq", "primary"), ("room", "oq", "shadow"), ("room", "embree-packet16", "primary")}
    assert set(by_point(series[("room", "oq", "primary")])) == {
        "exact", "visibility_threshold-4", "query_stride-2", "invisible_requery_interval-2"}
    assert set(by_point(series[("room", "embree-packet16", "primary")])) == {"exact", "embree_robust-false"}
    assert tradeoff.affects("oq", "frame", "oq.frame_depth") and not tradeoff.affects("oq", "primary", "oq.frame_depth")
    assert tradeoff.affects("truth", "primary", "render.max_depth") and not tradeoff.affects("oq", "shadow", "reference.x")
    # the sampled rays' keys reach their own ray types only
    assert tradeoff.affects("oq", "ao", "render.ao_samples") and not tradeoff.affects("oq", "diffuse", "render.ao_samples")
    assert not tradeoff.affects("oq", "shadow", "render.sample_rotation")
    assert tradeoff.affects("embree-packet16", "diffuse", "render.sample_rotation")


def test_front_dominated_points_cost_and_speedup(tmp_path):
    oq = by_point(series_of(tmp_path)[("room", "oq", "primary")])
    assert not oq["invisible_requery_interval-2"]["dominated"]  # as exact, faster
    assert not oq["visibility_threshold-4"]["dominated"]  # fastest, a little wrong
    assert oq["exact"]["dominated"]  # the interval-2 point is as exact and faster
    assert oq["query_stride-2"]["dominated"]  # slower and wrong
    assert oq["visibility_threshold-4"]["speedup"] == 2.0
    assert abs(oq["visibility_threshold-4"]["error"] - 0.005) < 1e-12  # the worst frame
    shadow = by_point(series_of(tmp_path)[("room", "oq", "shadow")])
    assert shadow["exact"]["cost_ms"] == 8.0  # bounces summed per frame
    assert not shadow["exact"]["dominated"]  # the only error-free point
    assert shadow["invisible_requery_interval-2"]["dominated"]


def test_budgets_pick_the_fastest_within(tmp_path):
    oq = series_of(tmp_path)[("room", "oq", "primary")]
    choices = {b["budget"]: b["best"] and b["best"]["point"]
               for b in tradeoff.budget_choices(oq, [0.9999, 0.99, 0.999999], [50, 30, 100])}
    assert choices == {"agreement >= 0.9999": "invisible_requery_interval-2", "agreement >= 0.99": "visibility_threshold-4",
                       "agreement >= 0.999999": "invisible_requery_interval-2", "PSNR >= 50 dB": "invisible_requery_interval-2",
                       "PSNR >= 30 dB": "visibility_threshold-4", "PSNR >= 100 dB": None}


def test_skip_frames_and_max_error(tmp_path):
    series = series_of(tmp_path, skip_frames=2)  # the last (worst) frame only
    assert by_point(series[("room", "oq", "primary")])["query_stride-2"]["agreement"] == 0.98
    series = series_of(tmp_path, max_error=0.001)
    oq = by_point(series[("room", "oq", "primary")])
    assert oq["visibility_threshold-4"]["beyond"] and oq["visibility_threshold-4"]["dominated"] is None
    assert not oq["exact"]["beyond"]


def test_the_exact_point_can_be_named(tmp_path):
    points = tradeoff.load_points(write_sweep(tmp_path / "sw"))
    series = tradeoff.build_series(points, 0, None, exact_point="query_stride-2")
    oq = by_point(series[("room", "oq", "primary")])
    assert oq["query_stride-2"]["exact"] and oq["query_stride-2"]["speedup"] == 1.0
    assert oq["visibility_threshold-4"]["speedup"] == 12.0 / 5.0
    assert "exact" not in oq  # the preset's exact point is now one setting among others: it sets none


def test_an_empty_front(tmp_path):
    series = series_of(tmp_path, max_error=-1.0)  # every point beyond
    text = tradeoff.markdown(series, [0.999], [40])
    assert "The front is empty" in text and "| agreement >= 0.999 | none | | |" in text
    assert "No validated point" in tradeoff.markdown({}, [0.999], [40])


def run_tradeoff(*args):
    return oqtools("tradeoff", *args, timeout=120)


def test_command_writes_the_report(tmp_path):
    sw = write_sweep(tmp_path / "sw", incomplete=("query_stride-2",))
    p = run_tradeoff(sw, "--out", tmp_path / "rep")
    assert p.returncode == 0, p.stderr
    with open(tmp_path / "rep" / "front.csv") as f:
        front = list(csv.DictReader(f))
    assert {(r["method"], r["ray_type"], r["point"]) for r in front} == {
        ("oq", "primary", "invisible_requery_interval-2"), ("oq", "primary", "visibility_threshold-4"),
        ("oq", "shadow", "exact"), ("oq", "shadow", "visibility_threshold-4"),
        ("embree-packet16", "primary", "exact"), ("embree-packet16", "primary", "embree_robust-false")}
    with open(tmp_path / "rep" / "tradeoff.csv") as f:
        every = list(csv.DictReader(f))
    assert "query_stride-2" not in {r["point"] for r in every}  # its run did not complete
    md = (tmp_path / "rep" / "front.md").read_text()
    assert "## room: oq, primary rays" in md and "| agreement >= 0.99 | oq.visibility_threshold=4 | 5.00 | 2.00 |" in md
    for name in ("pareto.png", "pareto.pdf"):
        assert (tmp_path / "rep" / name).stat().st_size > 1000


def test_command_errors_are_one_line(tmp_path):
    p = run_tradeoff(tmp_path / "nothing")
    assert p.returncode == 2 and p.stderr.count("\n") == 1 and "no sweep.json" in p.stderr
    sw = write_sweep(tmp_path / "sw", incomplete=tuple(POINTS))
    p = run_tradeoff(sw)
    assert p.returncode == 2 and "no complete point" in p.stderr
    p = run_tradeoff(sw, "--agreement-budgets", "high")
    assert p.returncode == 2 and "--agreement-budgets" in p.stderr


def test_render_settings_are_measured_against_the_reference(tmp_path):
    # truth casts the same leaking rays (shadow_agreement 1), the reference's lit decisions and
    # image see the leak: the point's error and PSNR come from those.
    sw = tmp_path / "sw"
    sw.mkdir()
    index = {"points": []}
    cols = COLUMNS + ["psnr_ref_db", "ref_false_occlusion", "ref_false_light"]
    for name, values, ref_light, ref_psnr in (("exact", {}, 0.0, 60.0),
                                              ("ray_offset_scale-100", {"render.ray_offset_scale": "100"}, 0.01, 25.0)):
        index["points"].append({"name": name, "values": values})
        d = sw / name
        d.mkdir()
        (d / "run.json").write_text(json.dumps({"status": "complete"}))
        with open(d / "frames.csv", "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(cols)
            w.writerow(["room", "embree-packet16", "shadow", 0, 0, 100, 1.0, "cpu_wall", "", 1.0, 60.0, ref_psnr, 0.0,
                        ref_light])
            w.writerow(["room", "embree-packet16", "primary", 0, 0, 100, 0.5 if values else 1.0, "cpu_wall", 1.0, "",
                        60.0, ref_psnr, "", ""])
    (sw / "sweep.json").write_text(json.dumps(index))
    series = tradeoff.build_series(tradeoff.load_points(sw), 0, None)
    leak = by_point(series[("room", "embree-packet16", "shadow")])["ray_offset_scale-100"]
    assert abs(leak["agreement"] - 0.99) < 1e-12 and leak["psnr_db"] == 25.0
    # Primary rays have no per-pixel reference agreement: the same-ray agreement (1: truth casts
    # the same approximate rays) does not count; the point is judged by PSNR alone.
    primary = by_point(series[("room", "embree-packet16", "primary")])
    assert primary["ray_offset_scale-100"]["agreement"] is None and primary["ray_offset_scale-100"]["dominated"] is None
    choices = {b["budget"]: b["best"] and b["best"]["point"]
               for b in tradeoff.budget_choices(list(primary.values()), [0.999], [20, 50])}
    assert choices == {"agreement >= 0.999": "exact", "PSNR >= 20 dB": "ray_offset_scale-100", "PSNR >= 50 dB": "exact"}


def test_the_worst_flip_of_each_point(tmp_path):
    # The worst FLIP of each point's images (oqtools images; image_metrics.csv caches it).
    sw = write_sweep(tmp_path / "sw")
    for name in ("exact", "visibility_threshold-4"):
        (sw / name / "run.json").unlink()
        write_images_run(sw / name, spot=name != "exact")
        (sw / name / "run.json").write_text(json.dumps({"status": "complete", "scene": {"name": "room"},
                                                       "methods": {"oq": {}}}))
    series = tradeoff.build_series(tradeoff.load_points(sw), 0, None)
    oq = by_point(series[("room", "oq", "primary")])
    assert oq["exact"]["flip"] == 0.0 and oq["visibility_threshold-4"]["flip"] > 0.0
    assert (sw / "exact" / "image_metrics.csv").is_file()
    assert {b["budget"] for b in tradeoff.budget_choices(list(oq.values()), [], [], [0.05])} == {"FLIP <= 0.05"}
