"""oqtools.runs on synthetic run folders (synthetic.py): the figures of summarize_run (MRays/s =
sum rays / sum time and not the mean of rates, medians, minima, ratios to embree-packet16, pass and
counter means, temporal coherence, --skip-frames), grouping and order by ray type and bounce, the
0-ray rows of a ray type not cast, and a run folder's status."""
import json
import math
import statistics

import pytest

from oqtools import common, runs
from oqtools.common import InputError
from synthetic import (OQ_MS, OQ_QUERIES, P16_MS, P16_SHADOW1_MS, OQ_SHADOW1_MS, NO_GLASS, WHITTED_META,
                       records_by_key, row, standard_rows, whitted_rows, write_run)


def test_summarize_figures(tmp_path):
    run = runs.load_run(write_run(tmp_path / "r", standard_rows()))
    recs = records_by_key(runs.summarize_run(run))
    p16 = recs[("embree-packet16", "primary")]
    assert p16["frames"] == 4 and p16["rays_per_frame"] == 32
    assert p16["mrays_s"] == pytest.approx(4 * 32 / (sum(P16_MS) * 1e3))
    assert p16["mrays_s"] != pytest.approx(statistics.mean(32 / (t * 1e3) for t in P16_MS))
    assert p16["cast_ms_mean"] == pytest.approx(2.0)
    assert p16["cast_ms_median"] == pytest.approx(1.5)
    assert (p16["cast_ms_min"], p16["cast_ms_max"]) == (1.0, 4.0)
    assert p16["cast_ms_stdev"] == pytest.approx(statistics.stdev(P16_MS))
    assert p16["vs_embree-packet16"] == pytest.approx(1.0)
    assert p16["min_hit_agreement"] == 1.0 and p16["min_shadow_agreement"] is None
    shadow = recs[("embree-packet16", "shadow")]
    assert shadow["rays_per_frame"] == pytest.approx(21.5)
    assert shadow["mrays_s"] == pytest.approx((20 + 21 + 22 + 23) / (sum(P16_MS) / 2 * 1e3))
    assert shadow["min_shadow_agreement"] == 1.0 and shadow["min_hit_agreement"] is None

    oq = recs[("oq", "primary")]
    assert oq["clock"] == "timer_query"
    assert oq["vs_embree-packet16"] == pytest.approx(sum(P16_MS) / sum(OQ_MS))
    assert oq["min_hit_agreement"] == 0.75
    assert oq["min_psnr_db"] == 30.0
    assert oq["queries"] == pytest.approx(statistics.mean(OQ_QUERIES))
    assert oq["pass_query_ms"] == pytest.approx(statistics.mean(OQ_MS) / 2)
    assert oq["pass_gbuffer_ms"] == pytest.approx(0.5)
    assert oq["pass_merge_ms"] is None and oq["tri_tests"] is None
    assert oq["box_tests_per_ray"] == pytest.approx(8.5)
    assert oq["pairs_rendered"] == pytest.approx(11.5)
    # Temporal coherence: the first frame against the mean of the others.
    assert oq["first_frame_queries"] == 900 and oq["later_queries_mean"] == pytest.approx(200 / 3)
    assert oq["first_frame_cast_ms"] == 10.0 and oq["later_cast_ms_mean"] == pytest.approx(4.0)
    assert p16["first_frame_queries"] is None and p16["queries"] is None


def test_summarize_skip_frames_keeps_temporal_figures(tmp_path):
    run = runs.load_run(write_run(tmp_path / "r", standard_rows()))
    recs = records_by_key(runs.summarize_run(run, skip_frames=1))
    p16 = recs[("embree-packet16", "primary")]
    assert p16["frames"] == 3
    assert p16["mrays_s"] == pytest.approx(3 * 32 / (sum(P16_MS[1:]) * 1e3))
    oq = recs[("oq", "primary")]
    assert oq["min_hit_agreement"] == 0.75 and oq["min_psnr_db"] == math.inf
    assert oq["queries"] == pytest.approx(statistics.mean(OQ_QUERIES[1:]))
    assert oq["first_frame_queries"] == 900  # temporal coherence always compares with frame 0
    with pytest.raises(InputError, match="leaves no frames"):
        runs.summarize_run(run, skip_frames=4)


def test_summarize_rows_out_of_order_and_no_reference(tmp_path):
    rows = [row("truth", "primary", f, 10, t) for f, t in [(2, 3.0), (0, 9.0), (1, 3.0)]]
    rows[0]["queries"], rows[1]["queries"], rows[2]["queries"] = 5, 50, 5
    recs = runs.summarize_run(runs.load_run(write_run(tmp_path / "r", rows, meta=None)))
    assert len(recs) == 1
    assert recs[0]["vs_embree-packet16"] is None  # no embree-packet16 in this run
    assert recs[0]["first_frame_queries"] == 50 and recs[0]["first_frame_cast_ms"] == 9.0


def test_summarize_groups_by_ray_type_and_bounce(tmp_path):
    run = runs.load_run(write_run(tmp_path / "r", whitted_rows(), meta=WHITTED_META))
    records = runs.summarize_run(run)
    keys = [(r["method"], r["ray_type"], r["bounce"]) for r in records]
    # Ray types in order of first appearance, bounces by number (frames.csv interleaves them).
    assert keys == [(m, t, b) for m in ("embree-packet16", "oq")
                    for t, b in (("primary", 0), ("shadow", 0), ("shadow", 1), ("reflection", 0), ("refraction", 0))]
    recs = {k: r for k, r in zip(keys, records)}
    s1 = recs[("embree-packet16", "shadow", 1)]
    assert s1["frames"] == 3 and s1["rays_per_frame"] == pytest.approx(11)
    assert s1["mrays_s"] == pytest.approx(33 / (sum(P16_SHADOW1_MS) * 1e3))
    assert recs[("embree-packet16", "shadow", 0)]["mrays_s"] == pytest.approx(90 / (1.5 * 1e3))
    # vs p16 compares the same rays: shadow bounce 1 with embree-packet16's shadow bounce 1.
    assert recs[("oq", "shadow", 1)]["vs_embree-packet16"] == pytest.approx(sum(P16_SHADOW1_MS) / sum(OQ_SHADOW1_MS))
    assert recs[("oq", "shadow", 0)]["vs_embree-packet16"] == pytest.approx(0.25)
    oq = recs[("oq", "primary", 0)]
    assert oq["min_hit_agreement"] == 1.0 and oq["min_triangle_agreement"] == 0.5
    assert recs[("oq", "reflection", 0)]["min_hit_agreement"] == 1.0
    assert common.agreement(recs[("oq", "shadow", 1)]) == 1.0
    # Not cast: 0 rays with the plan's reason, and no figure that would need a time.
    nc = recs[("oq", "refraction", 0)]
    assert nc["frames"] == 3 and nc["rays_per_frame"] == 0 and nc["clock"] == "none"
    assert nc["note"] == "0 rays: " + NO_GLASS
    for field in ("cast_ms_mean", "cast_ms_median", "cast_ms_min", "mrays_s", "vs_embree-packet16",
                  "min_hit_agreement", "min_psnr_db", "first_frame_queries"):
        assert nc[field] is None, field
    assert all(r["note"] is None for r in records if r["ray_type"] != "refraction")


def test_point_is_complete(tmp_path):
    d = tmp_path / "p"
    assert not runs.point_is_complete(d)
    write_run(d, [row("truth", "primary", 0, 1, 1.0)], meta={"status": "complete"})
    assert runs.point_is_complete(d)
    (d / "run.json").write_text(json.dumps({"status": "running"}))
    assert not runs.point_is_complete(d)
    (d / "run.json").write_text(json.dumps({"status": "complete"}))
    (d / "frames.csv").unlink()
    assert not runs.point_is_complete(d)
