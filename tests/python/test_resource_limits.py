"""Memory limits (docs/reliability.md): a run too large for the memory this process may use is
refused up front (exit 2, one line with the estimate, nothing written) instead of being killed
part-way; the estimate it is refused on is never below the peak resident set that
runs measure, and at most 1.6x it (run.json: memory_estimate.bytes against peak_rss_bytes)."""
import json
import os
import pathlib
import re
import subprocess

import pytest

SMALL = ["--no-progress", "--set", "camera.frames=1"]


def run(oqbench, tmp_path, *sets, out="run", preexec_fn=None):
    return subprocess.run([str(oqbench), *SMALL, *[a for s in sets for a in ("--set", s)], "--out",
                           str(tmp_path / out)], cwd=tmp_path, capture_output=True, text=True, timeout=600,
                          stdin=subprocess.DEVNULL, preexec_fn=preexec_fn)


def test_an_image_too_large_for_memory_is_refused_with_the_estimate(oqbench, tmp_path):
    # 16384 x 16384 with every method and ray type: about 850 GiB by the estimate.
    p = run(oqbench, tmp_path, "render.width=16384", "render.height=16384")
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().split("\n")
    assert len(lines) == 1, p.stderr
    m = re.fullmatch(r"oqbench: error: <builtin>: the run needs about ([0-9.]+) GiB \(([0-9.]+) GiB for 109086 "
                     r"triangles, ([0-9.]+) GiB for 16384x16384 pixels with 6 reflection/refraction levels\), more "
                     r"than the ([0-9.]+) GiB available \((.+)\); lower render.width and render.height, "
                     r"scene.object_triangles, run.ray_types or render.max_depth, or set run.memory_check = false",
                     lines[0])
    assert m, lines[0]
    assert 600 < float(m[1]) < 1200 and float(m[4]) < float(m[1])
    assert not (tmp_path / "run").exists()  # refused before anything is written


# (sets, what it exercises): the default room at two resolutions, camera rays alone, many triangles.
CASES = [
    (["render.width=320", "render.height=240"], "every method and ray type"),
    (["render.width=800", "render.height=600"], "every method and ray type, larger"),
    (["render.width=800", "render.height=600", 'run.methods=["embree-packet16"]', 'run.ray_types=["primary"]'],
     "camera rays, one method"),
    (["render.width=640", "render.height=480", 'run.ray_types=["primary","reflection"]'], "reflection rays"),
    (["render.width=160", "render.height=120", "scene.object_triangles=1000000"], "a million triangles"),
]


@pytest.mark.parametrize("sets,what", CASES, ids=[w for _, w in CASES])
def test_the_estimate_covers_the_measured_peak_by_at_most_60_percent(oqbench, tmp_path, sets, what):
    """Never below the peak (a refusal that came too late would be an out-of-memory kill) and at most
    1.6x it. Measured on 2 cores (AMD EPYC, llvmpipe): 1.10, 1.06, 1.46 (camera rays of one method:
    the fixed GL and Embree overheads weigh most there), 1.15, 1.09."""
    p = run(oqbench, tmp_path, *sets)
    assert p.returncode == 0, p.stderr
    meta = json.loads((tmp_path / "run" / "run.json").read_text())
    estimate, peak = meta["memory_estimate"]["bytes"], meta["peak_rss_bytes"]
    assert meta["memory_estimate"]["available_bytes"] > estimate
    print(f"{what}: estimate {estimate / 2**20:.0f} MiB, peak {peak / 2**20:.0f} MiB, ratio {estimate / peak:.2f}")
    assert 1.0 <= estimate / peak <= 1.6, (what, estimate / 2**20, peak / 2**20)


def memory_cgroup_dir() -> pathlib.Path | None:
    """This process's memory cgroup folder (v2 or v1), if a child can be made in it."""
    for line in pathlib.Path("/proc/self/cgroup").read_text().splitlines():
        _, controllers, path = line.split(":", 2)
        if controllers == "" and line.startswith("0::"):
            d = pathlib.Path("/sys/fs/cgroup" + path)
            if (d / "memory.max").exists() or (d / "cgroup.subtree_control").exists():
                return d
        elif "memory" in controllers.split(","):
            return pathlib.Path("/sys/fs/cgroup/memory" + path)
    return None


def test_a_cgroup_memory_limit_is_respected(oqbench, tmp_path):
    parent = memory_cgroup_dir()
    child = parent / f"oqbench-test-{os.getpid()}" if parent else None
    try:
        child.mkdir()
    except (OSError, AttributeError, TypeError):
        pytest.skip(f"cannot make a memory cgroup under {parent}")
    try:
        limit_file = child / ("memory.max" if (child / "memory.max").exists() else "memory.limit_in_bytes")
        try:
            limit_file.write_text(str(400 << 20))
        except OSError as e:
            pytest.skip(f"cannot limit {limit_file}: {e}")
        procs = str(child / "cgroup.procs")

        def enter():
            with open(procs, "w") as f:
                f.write(str(os.getpid()))
        # The default run (1024x768, every ray type: about 2.8 GiB) does not fit in 400 MiB.
        p = run(oqbench, tmp_path, preexec_fn=enter)
        assert p.returncode == 2, p.stderr
        assert f"the cgroup limit {limit_file}" in p.stderr and "more than the 0." in p.stderr, p.stderr
        # A run that fits goes ahead under the same limit.
        p = run(oqbench, tmp_path, "render.width=160", "render.height=120", out="small", preexec_fn=enter)
        assert p.returncode == 0, p.stderr
    finally:
        for _ in range(50):
            try:
                child.rmdir()
                break
            except OSError:
                import time
                time.sleep(0.1)
