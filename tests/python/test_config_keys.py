"""Every [oq], [render], [shading] and [reference] key reaches what it configures.

`oqbench config-keys` lists the keys the config parser reads (bench/config.hpp, config_keys()).
KEYS has one row for each key of these four sections, so a key added without a row, or a row left
for a key that is gone, fails test_every_key_has_a_row. Each row gives its key a value that is not
the default, in a run of its own beside a run at the defaults (the same context), and asserts:
  - run.json records the value where the run used it: the resolved config ([render], [shading],
    [reference]) or the OQ method's own build_info / description ([oq]: what OqMethod was built
    with, not the config as given);
  - what the docs say the key changes moved: a counter, the rays, an accuracy column, an image.
    An exact lever's row also asserts the hits did not move.
The runs: the default room with a 2,000-triangle knot, 64x48, 3 frames, oq + embree-packet16 +
truth, every ray type (about 45 runs of 1 s each on 2 cores).
"""
import csv
import dataclasses
import json
import pathlib
import re
import subprocess
import typing

import numpy as np
import pytest
from PIL import Image

ROOT = pathlib.Path(__file__).resolve().parents[2]
SECTIONS = ("oq", "render", "shading", "reference")
W, H = 64, 48
BASE = ["--set", f"render.width={W}", "--set", f"render.height={H}", "--set", "camera.frames=3",
        "--set", "scene.object_triangles=2000", "--set", 'run.methods=["oq","embree-packet16","truth"]']
FRAME = ("run.frame_path=true",)
SAMPLED = ('run.ray_types=["primary","ao","diffuse"]', "render.ao_samples=2", "render.diffuse_samples=2")
GL_KERNEL = ('run.methods=["gl-while-while","truth"]',)
MIRROR_FLOOR = ROOT / "tests" / "data" / "scene" / "mirror_floor.obj"
# Where each section's keys are documented.
DOCS = {"oq": "docs/oq-method.md", "render": "docs/configuration.md", "reference": "docs/configuration.md",
        "shading": "docs/whitted.md"}


@dataclasses.dataclass
class Run:
    dir: pathlib.Path
    rows: list
    meta: dict

    def total(self, method: str, column: str, ray_type: str | None = None, min_frame: int = 0) -> float:
        return sum(float(r[column]) for r in self.rows if r["method"] == method and r[column] != ""
                   and (ray_type is None or r["ray_type"] == ray_type) and int(r["frame"]) >= min_frame)

    def rays(self, ray_type: str, min_bounce: int = 0) -> int:
        return sum(int(r["rays"]) for r in self.rows if r["method"] == "truth" and r["ray_type"] == ray_type
                   and int(r["bounce"]) >= min_bounce)

    def info(self, method: str = "oq") -> dict:
        return self.meta["methods"][method]["build_info"]

    def desc(self, method: str = "oq") -> dict:
        return self.meta["methods"][method]["description"]

    def config(self, key: str):
        section, name = key.split(".")
        return self.meta["config"][section].get(name)

    def image(self, name: str) -> np.ndarray:
        return np.asarray(Image.open(self.dir / "images" / name).convert("RGB"), dtype=float)


@dataclasses.dataclass
class Row:
    value: str                                         # the --set value (TOML)
    recorded: typing.Callable[[Run], bool]             # run.json records it
    moved: typing.Callable[[Run, Run], bool]           # (base, changed): what the docs say moved
    context: tuple = ()                                # set in both runs
    exact: bool = False                                # an exact lever: the hits must not move


def info_is(name, v):
    return lambda n: n.info()[name] == v


def desc_is(name, v):
    return lambda n: n.desc()[name] == v


def config_is(key, v):
    return lambda n: n.config(key) == v


def fewer(column, method="oq", **kw):
    return lambda b, n: n.total(method, column, **kw) < b.total(method, column, **kw)


def more(column, method="oq", **kw):
    return lambda b, n: n.total(method, column, **kw) > b.total(method, column, **kw)


def differs(*columns, method="oq"):
    return lambda b, n: any(n.total(method, c) != b.total(method, c) for c in columns)


def to_zero(column):
    return lambda b, n: b.total("oq", column) > 0 and n.total("oq", column) == 0


def same_hits(method):
    return lambda b, n: [r["hits"] for r in n.rows if r["method"] == method] == \
        [r["hits"] for r in b.rows if r["method"] == method] and any(r["method"] == method for r in b.rows)


def red_pixels(run: Run) -> int:
    """Pixels of truth's first image far redder than green."""
    img = run.image("mirror_floor-groundtruth-f0000.png")
    return int(((img[..., 0] - img[..., 1]) > 50).sum())


def frame_row(run: Run) -> dict:
    return [r for r in run.rows if r["method"] == "oq" and r["ray_type"] == "frame"][-1]


KEYS = {
    # [oq] (docs/oq-method.md, "Configuration"): the BVH and the SPH
    "oq.max_leaf_triangles": Row("4", info_is("bvh_max_leaf_triangles", 4), fewer("tri_tests")),
    "oq.bvh_bins": Row("4", info_is("bvh_bins", 4),
                       lambda b, n: n.info()["bvh_sah_cost"] != b.info()["bvh_sah_cost"]),
    "oq.sph_depth": Row("2", info_is("oq_sph_depth", 2), fewer("queries")),
    "oq.min_patch_pixels": Row("64", info_is("oq_min_patch_pixels", 64), fewer("queries")),
    "oq.split": Row('"first_sph"', desc_is("oq_split", "first_sph"), differs("queries")),
    # the pairing across frames
    "oq.temporal_coherence": Row("false", desc_is("oq_temporal_coherence", "false"),
                                 lambda b, n: n.total("oq", "queries", min_frame=1) > b.total("oq", "queries", min_frame=1)
                                 and n.total("oq", "requeries") == 0 and n.total("oq", "merges") == 0, exact=True),
    "oq.requery_probability": Row("1", info_is("oq_requery_probability", 1.0), more("requeries"), exact=True),
    "oq.seed": Row("7", info_is("oq_seed", 7), differs("requeries"), exact=True),
    "oq.query_batch": Row("8", info_is("oq_query_batch", 8),
                          lambda b, n: n.total("oq", "query_draws") > b.total("oq", "query_draws")
                          and n.total("oq", "queries") == b.total("oq", "queries"), exact=True),
    "oq.gpu_counters": Row("false", info_is("oq_gpu_counters", 0),
                           lambda b, n: n.total("oq", "tri_tests") != b.total("oq", "tri_tests")
                           and n.total("oq", "queries") == b.total("oq", "queries"), exact=True),
    # the exact levers ("Levers")
    "oq.cull_pairs": Row("false", info_is("oq_cull_pairs", 0), to_zero("pairs_culled"), exact=True),
    "oq.clip_footprint": Row("false", info_is("oq_clip_footprint", 0), more("box_tests", ray_type="primary"),
                             exact=True),
    "oq.demote_stale_leaves": Row("false", info_is("oq_demote_stale_leaves", 0), to_zero("leaves_demoted"),
                                  exact=True),
    "oq.max_merge_hold": Row("0", info_is("oq_max_merge_hold", 0), to_zero("merges_held"), exact=True),
    "oq.early_out_rounds": Row("0", info_is("oq_early_out_rounds", 0), more("box_tests"), exact=True),
    "oq.query_wave": Row("0", info_is("oq_query_wave", 0), differs("queries", "pairs_rendered"), exact=True),
    "oq.batched_queries": Row("false", info_is("oq_batched_queries", 0),
                              lambda b, n: n.total("oq", "query_draws") == n.total("oq", "queries")
                              > b.total("oq", "query_draws"), exact=True),
    "oq.certain_visibility": Row("false", info_is("oq_certain_visibility", 0), to_zero("queries_certain"),
                                 exact=True),
    # the approximate settings ("Approximate settings"): the saving and its price
    "oq.visibility_threshold": Row("4", info_is("oq_visibility_threshold", 4),
                                   lambda b, n: fewer("queries_visible")(b, n) and more("false_light")(b, n)),
    "oq.query_stride": Row("2", info_is("oq_query_stride", 2),
                           lambda b, n: n.total("oq", "box_tests") < 0.5 * b.total("oq", "box_tests")),
    "oq.invisible_requery_interval": Row("4", info_is("oq_invisible_requery_interval", 4),
                                         lambda b, n: n.total("oq", "queries", min_frame=1)
                                         < b.total("oq", "queries", min_frame=1)),
    "oq.robust_numerics": Row("false", info_is("oq_robust_numerics", 0), differs("box_tests", "tri_tests")),
    # the frame path (run.frame_path)
    "oq.frame_reflections": Row("2", info_is("oq_frame_reflections", 2),
                                lambda b, n: int(frame_row(n)["queries"]) > int(frame_row(b)["queries"]),
                                context=FRAME),
    "oq.frame_surface": Row('"gbuffer"', desc_is("oq_frame_surface", "gbuffer"),
                            lambda b, n: float(frame_row(n)["rmse"]) > float(frame_row(b)["rmse"]), context=FRAME),
    "oq.frame_depth": Row('"depth16"', desc_is("oq_frame_depth", "depth16"),
                          lambda b, n: float(frame_row(n)["rmse"]) > float(frame_row(b)["rmse"]),
                          context=FRAME + ('oq.frame_surface="gbuffer"',)),
    # [render] (docs/configuration.md)
    "render.width": Row("48", config_is("render.width", 48), lambda b, n: n.rays("primary") == 3 * 48 * H),
    "render.height": Row("32", config_is("render.height", 32), lambda b, n: n.rays("primary") == 3 * W * 32),
    "render.max_depth": Row("1", config_is("render.max_depth", 1),
                            lambda b, n: b.rays("reflection", 1) > 0 and n.rays("reflection", 1) == 0),
    "render.ray_offset_scale": Row("0", config_is("render.ray_offset_scale", 0.0),
                                   lambda b, n: b.total("embree-packet16", "ref_false_occlusion") == 0
                                   < n.total("embree-packet16", "ref_false_occlusion")),
    "render.resolution_scale": Row("0.5", config_is("render.resolution_scale", 0.5),
                                   lambda b, n: n.rays("primary") == 3 * (W // 2) * (H // 2)),
    "render.reconstruction": Row('"nearest"', config_is("render.reconstruction", "nearest"),
                                 lambda b, n: n.total("truth", "psnr_ref_db") != b.total("truth", "psnr_ref_db"),
                                 context=("render.resolution_scale=0.5",)),
    # the sampled rays (docs/sampled-rays.md): two samples each in both runs' context
    "render.ao_samples": Row("3", config_is("render.ao_samples", 3),
                             lambda b, n: 2 * n.rays("ao") == 3 * b.rays("ao") > 0, context=SAMPLED),
    "render.diffuse_samples": Row("3", config_is("render.diffuse_samples", 3),
                                  lambda b, n: 2 * n.rays("diffuse") == 3 * b.rays("diffuse") > 0, context=SAMPLED),
    # a shorter reach finds fewer occluders (the default: a tenth of the diagonal, 1.5 here)
    "render.ao_radius": Row("0.05", lambda n: n.config("render.ao_radius") == 0.05
                            and n.meta["ray_plan"]["ray_types"]["ao"]["radius"] == 0.05,
                            lambda b, n: 0 < n.total("truth", "hits", "ao") < b.total("truth", "hits", "ao"),
                            context=SAMPLED),
    # other directions: truth's occluded AO rays and its traversal move, the rays cast do not
    "render.sample_seed": Row("7", config_is("render.sample_seed", 7),
                              lambda b, n: n.rays("ao") == b.rays("ao")
                              and n.total("truth", "hits", "ao") != b.total("truth", "hits", "ao")
                              and n.total("truth", "box_tests", "diffuse") != b.total("truth", "box_tests", "diffuse"),
                              context=SAMPLED),
    # no rotation: a patch's rays parallel on a plane, fewer queries for the OQ method (measured
    # 17,488 -> 12,656 AO and 54,028 -> 28,910 diffuse queries in 3 frames)
    "render.sample_rotation": Row("false", config_is("render.sample_rotation", False),
                                  lambda b, n: fewer("queries", ray_type="ao")(b, n)
                                  and fewer("queries", ray_type="diffuse")(b, n), context=SAMPLED),
    # [shading] (docs/whitted.md)
    # environment: what reflection rays leaving the scene see; the default room is closed, so a
    # mirror floor in the open (tests/data/scene/mirror_floor.obj): 34 pixels of truth's image
    # turn red at 64x48, none at the default
    "shading.environment": Row("[1, 0, 0]", config_is("shading.environment", [1.0, 0.0, 0.0]),
                               lambda b, n: red_pixels(b) == 0 and red_pixels(n) >= 20,
                               context=("run.images=true", f'scene.path="{MIRROR_FLOOR}"')),
    "shading.min_throughput": Row("0.5", config_is("shading.min_throughput", 0.5),
                                  lambda b, n: n.rays("reflection", 1) < b.rays("reflection", 1)),
    "shading.refraction": Row('"front_only"', config_is("shading.refraction", "front_only"),
                              lambda b, n: n.rays("refraction", 1) < b.rays("refraction", 1)),
    "shading.materials": Row("{ mirror = { mirror = 0.0 } }", config_is("shading.materials", {"mirror": {"mirror": 0.0}}),
                             lambda b, n: n.rays("reflection") < b.rays("reflection")),
    # [reference] (docs/configuration.md)
    "reference.embree_robust": Row("false", config_is("reference.embree_robust", False),
                                   lambda b, n: b.info("embree-packet16")["embree_scene_flags"] == 4
                                   and n.info("embree-packet16")["embree_scene_flags"] == 0),
    "reference.embree_isa": Row('"sse2"', lambda n: n.config("reference.embree_isa") == "sse2"
                                and n.meta["libraries"]["embree_isa_used"] == "sse2",
                                lambda b, n: n.info("embree-packet16")["embree_kernel_width"] == 4
                                and (b.info("embree-packet16")["embree_kernel_width"] > 4
                                     or b.meta["libraries"]["embree_cpu_isa"].startswith("sse"))),
    "reference.truth_max_leaf_triangles": Row("2", config_is("reference.truth_max_leaf_triangles", 2),
                                              lambda b, n: n.info("truth")["bvh_max_leaf_triangles"] == 2
                                              and fewer("tri_tests", method="truth")(b, n)),
    # the GL traversal kernels (docs/gl-kernels.md), in runs of their own
    "reference.gl_max_leaf_triangles": Row("2", lambda n: n.config("reference.gl_max_leaf_triangles") == 2
                                           and n.info("gl-while-while")["bvh_max_leaf_triangles"] == 2,
                                           lambda b, n: b.info("gl-while-while")["bvh_max_leaf_triangles"] == 16
                                           and fewer("tri_tests", method="gl-while-while")(b, n)
                                           and same_hits("gl-while-while")(b, n), context=GL_KERNEL),
    "reference.gl_count_work": Row("false", lambda n: n.config("reference.gl_count_work") is False
                                   and n.info("gl-while-while")["gl_kernel_count_work"] == 0,
                                   lambda b, n: b.total("gl-while-while", "box_tests") > 0
                                   and all(r["box_tests"] == "" for r in n.rows if r["method"] == "gl-while-while")
                                   and same_hits("gl-while-while")(b, n), context=GL_KERNEL),
}


def oqbench_run(oqbench, out: pathlib.Path, sets) -> Run:
    args = [str(oqbench), *BASE, *[a for s in sets for a in ("--set", s)], "--out", str(out), "--quiet"]
    p = subprocess.run(args, capture_output=True, text=True, timeout=600, stdin=subprocess.DEVNULL)
    assert p.returncode == 0, (sets, p.stderr)
    with open(out / "frames.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    return Run(out, rows, json.loads((out / "run.json").read_text()))


@pytest.fixture(scope="module")
def base_runs(oqbench, tmp_path_factory):
    """The run at the defaults, one per context."""
    cache, root = {}, tmp_path_factory.mktemp("keys-base")

    def get(context: tuple) -> Run:
        if context not in cache:
            cache[context] = oqbench_run(oqbench, root / f"base{len(cache)}", context)
        return cache[context]
    return get


def test_every_key_has_a_row(oqbench):
    p = subprocess.run([str(oqbench), "config-keys"], capture_output=True, text=True, check=True)
    listed = [k for k in p.stdout.split() if k.split(".")[0] in SECTIONS]
    assert len(listed) >= 35, p.stdout  # 24 [oq], 6 [render], 4 [shading], 5 [reference] today
    assert sorted(listed) == sorted(KEYS), (
        f"keys without a row in KEYS: {sorted(set(listed) - set(KEYS))}; rows without a key: "
        f"{sorted(set(KEYS) - set(listed))}")
    for key in listed:  # and each is documented with its section
        section, name = key.split(".")
        text = (ROOT / DOCS[section]).read_text()  # in a table (`name`) or a TOML block (name = ...)
        assert re.search(rf"`{name}`|^\s*{name}\s*=|\b{section}\.{name}\b", text, re.M), f"{key}: not in {DOCS[section]}"


@pytest.mark.parametrize("key", sorted(KEYS))
def test_key_reaches_what_it_configures(key, oqbench, base_runs, tmp_path):
    row = KEYS[key]
    base = base_runs(row.context)
    new = oqbench_run(oqbench, tmp_path / "changed", (*row.context, f"{key}={row.value}"))
    assert row.recorded(new), f"{key} = {row.value}: not what run.json records"
    assert not row.recorded(base), f"{key}: the default run records the changed value too"
    assert row.moved(base, new), f"{key} = {row.value}: what the docs say it changes did not move"
    if row.exact:
        for method in ("oq", "truth"):
            assert [r["hits"] for r in new.rows if r["method"] == method] == \
                   [r["hits"] for r in base.rows if r["method"] == method], f"{key}: an exact lever moved the hits"
