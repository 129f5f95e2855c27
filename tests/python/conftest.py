import concurrent.futures
import json
import os
import pathlib
import stat
import subprocess
import sys

import pytest

import synthetic

ROOT = pathlib.Path(__file__).resolve().parents[2]
# The package's console entry as a user runs it: the `oqtools` script that scripts/bootstrap.sh
# installs beside this Python (.venv/bin), else `python -m oqtools` (test_oqtools.py checks that
# the script is there).
CONSOLE_SCRIPT = pathlib.Path(sys.executable).with_name("oqtools")
OQTOOLS = [str(CONSOLE_SCRIPT)] if CONSOLE_SCRIPT.is_file() else [sys.executable, "-m", "oqtools"]


def oqtools(*args, timeout=600, **kw):
    """Runs `oqtools ARGS...`; returns the CompletedProcess (text output captured)."""
    return subprocess.run([*OQTOOLS, *map(str, args)], capture_output=True, text=True, timeout=timeout,
                          stdin=subprocess.DEVNULL, **kw)


@pytest.fixture(scope="session")
def oqbench():
    exe = pathlib.Path(os.environ.get("OQBENCH_BIN", ROOT / "build" / "release" / "oqbench"))
    if not exe.exists():
        pytest.fail(f"{exe} not built: run scripts/bootstrap.sh first")
    return exe


@pytest.fixture
def fake_oqbench(tmp_path):
    """A stand-in oqbench (synthetic.FAKE_OQBENCH) and an empty config: (executable, config,
    invocations() -> the --out folder names it was run with since the last call)."""
    log = tmp_path / "invocations.log"
    exe = tmp_path / "fake-oqbench"
    exe.write_text(synthetic.FAKE_OQBENCH.format(python=sys.executable, log=str(log)))
    exe.chmod(exe.stat().st_mode | stat.S_IXUSR)
    cfg = tmp_path / "c.toml"
    cfg.write_text("")

    def invocations():
        names = log.read_text().split() if log.exists() else []
        log.unlink(missing_ok=True)
        return names
    return exe, cfg, invocations


@pytest.fixture
def run(oqbench, tmp_path):
    """Runs oqbench with arguments; returns the CompletedProcess."""

    def _run(*args, timeout=600):
        return subprocess.run([str(oqbench), *map(str, args)], cwd=tmp_path, capture_output=True,
                              text=True, timeout=timeout, stdin=subprocess.DEVNULL)

    return _run


# ---- real scenes: every shipped config, run once per pytest session -------------------------

# The real scenes (third-party, not in the repository): $OQBENCH_SCENES, else ../shared/scenes beside
# the checkout, where oqbench itself looks for "scenes:" paths. CI has them.
SCENES = pathlib.Path(os.environ.get("OQBENCH_SCENES") or ROOT.parent / "shared" / "scenes")
SCENE_FILES = ("conference/conference.obj.xz", "cornell_box/CornellBox-Mirror.obj", "cornell_box/CornellBox-Sphere.obj",
               "cornell_box/CornellBox-Water.obj", "sibenik/sibenik.obj")
TINY_W, TINY_H = 32, 24
ALL_RAY_TYPES = '["primary","shadow","reflection","refraction"]'
EMBREE_ALL = ["embree-single", "embree-packet4", "embree-packet8", "embree-packet16"]
GL_KERNELS = ["gl-while-while", "gl-speculative-while-while"]  # docs/gl-kernels.md
# Every shipped config (configs/*.toml) at a tiny size: name -> (config, frames, methods). The
# signature cameras show each of their 5 views for frames / 5 frames, so they need 5.
REAL_RUNS = {
    "conference": ("conference", 2, ["oq", *EMBREE_ALL, *GL_KERNELS, "truth"]),
    "conference-walk": ("conference-walk", 2, ["oq", "embree-packet16", "truth"]),
    "conference-aila-laine": ("conference-aila-laine", 5, ["oq", "embree-packet16", "truth"]),
    "cornellbox-mirror": ("cornellbox-mirror", 2, ["oq", "embree-packet16", "truth"]),
    "cornellbox-sphere": ("cornellbox-sphere", 2, ["oq", "embree-packet16", "truth"]),
    "cornellbox-water": ("cornellbox-water", 2, ["oq", "embree-single", "embree-packet16", "truth"]),
    "sibenik": ("sibenik", 2, ["oq", *EMBREE_ALL, *GL_KERNELS, "truth"]),
    "sibenik-glass": ("sibenik-glass", 2, ["oq", "embree-packet16", "truth"]),
    "sibenik-walk": ("sibenik-walk", 2, ["oq", "embree-packet16", "truth"]),
    "sibenik-aila-laine": ("sibenik-aila-laine", 5, ["oq", "embree-packet16", "truth"]),
    "default": ("default", 2, ["oq", "embree-single", "embree-packet16", "truth"]),
}
KILLED_RUN = ("conference", 3, "frame:3")  # SIGKILL at the start of frame 2: 2 frames done


@pytest.fixture(scope="session")
def real_scenes():
    """The real scene folder; the test is skipped (with the reason) where it is not there."""
    missing = [f for f in SCENE_FILES if not (SCENES / f).is_file()]
    if missing:
        pytest.skip(f"real scenes not found in {SCENES} ({', '.join(missing)}); set OQBENCH_SCENES or see "
                    "docs/scenes.md")
    return SCENES


def tiny_args(config, frames, methods, scenes, out):
    return [*(["run", str(ROOT / "configs" / f"{config}.toml")]), "--scenes", str(scenes), "--out", str(out),
            "--no-progress", "--quiet", "--set", f"render.width={TINY_W}", "--set", f"render.height={TINY_H}",
            "--set", f"camera.frames={frames}", "--set", "run.methods=" + json.dumps(methods),
            "--set", f"run.ray_types={ALL_RAY_TYPES}", "--set", "run.frame_path=true"]


@pytest.fixture(scope="session")
def real_runs(oqbench, real_scenes, tmp_path_factory):
    """Real oqbench output of every shipped config at 32x24 (REAL_RUNS), every ray type and the OQ
    method's frame, plus "killed": a Conference run killed by SIGKILL after 2 of 3 frames
    (OQBENCH_FAILPOINT, as test_kill.py). name -> run folder. Two runs at a time (about 10 s on 2
    cores)."""
    base = tmp_path_factory.mktemp("real-scenes")
    jobs = {name: (tiny_args(cfg, frames, methods, real_scenes, base / name), {}, 0)
            for name, (cfg, frames, methods) in REAL_RUNS.items()}
    cfg, frames, failpoint = KILLED_RUN
    jobs["killed"] = (tiny_args(cfg, frames, ["oq", "embree-packet16", "truth"], real_scenes, base / "killed"),
                      {"OQBENCH_FAILPOINT": failpoint}, -9)

    def run_one(item):
        name, (args, env, expected) = item
        p = subprocess.run([str(oqbench), *args], capture_output=True, text=True, timeout=600,
                           stdin=subprocess.DEVNULL, env={**os.environ, **env})
        return name, p, expected

    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        for name, p, expected in pool.map(run_one, jobs.items()):
            assert p.returncode == expected, f"{name}: oqbench exited {p.returncode}: {p.stderr}"
    return {name: base / name for name in jobs}


SWEEP_GRID = ["render.max_depth=0,1", "oq.query_stride=1,2"]


@pytest.fixture(scope="session")
def real_sweep(oqbench, real_scenes, tmp_path_factory):
    """A real `oqtools sweep` (local backend) of CornellBox-Mirror at 32x24, 2 frames, over
    render.max_depth = 0, 1 (at 0 the mirror's reflection rays are not cast: 0-ray rows with a
    note) x oq.query_stride = 1, 2, every ray type and the frame, with the last frame's images.
    Returns (sweep folder, the CompletedProcess)."""
    out = tmp_path_factory.mktemp("real-sweep") / "sweep"
    cmd = [*OQTOOLS, "sweep", str(ROOT / "configs" / "cornellbox-mirror.toml"),
           "--out", str(out), "--oqbench", str(oqbench), "--scenes", str(real_scenes)]
    for g in SWEEP_GRID:
        cmd += ["--grid", g]
    for s in (f"render.width={TINY_W}", f"render.height={TINY_H}", "camera.frames=2",
              'run.methods=["oq","embree-packet16","truth"]', f"run.ray_types={ALL_RAY_TYPES}", "run.frame_path=true", "run.images=true",
              "run.image_frames=[-1]"):
        cmd += ["--set", s]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=600, stdin=subprocess.DEVNULL)
    assert p.returncode == 0, p.stdout + p.stderr
    return out, p
