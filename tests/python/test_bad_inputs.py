"""The bad-input table (README, "Exit codes"; docs/reliability.md): every bad input of a user, from
the command line, a config, --set, a scene's OBJ and MTL, an Aila-Laine signature, and the inputs
of oqtools and the shell scripts, gets its exact one-line message on stderr and exit status 2 (a
missing MTL is a warning, and the run goes on). {d} stands for the test's folder."""
import json
import os
import subprocess

import pytest

from conftest import OQTOOLS, ROOT

TRI = "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
ONE = ["--set", "camera.frames=1", "--set", "scene.object_triangles=200", "--no-progress"]


def toml(text):
    return ("toml", text)


def obj(text, mtl=None):
    return ("obj", text, mtl)


# (id, input file or None, arguments (FILE: the input file), exact stderr, exit status)
CASES = [
    # config files
    ("toml-unknown-key", toml("[render]\nheigth = 4\n"), ["run", "FILE"],
     "oqbench: error: {f}:2:10: render.heigth: unknown key (see docs/configuration.md for the keys of [render])", 2),
    ("toml-wrong-type", toml('[render]\nwidth = "wide"\n'), ["run", "FILE"],
     "oqbench: error: {f}:2:9: render.width: expected an integer, got a string", 2),
    ("toml-zero-width", toml("[render]\nwidth = 0\n"), ["run", "FILE"],
     "oqbench: error: {f}:2:9: render.width: 0 is out of range [1, 16384]", 2),
    ("toml-unknown-section", toml("[fancy]\nx = 1\n"), ["run", "FILE"],
     "oqbench: error: {f}:1:1: fancy: unknown section (known: scene, render, camera, run, shading, reference, oq, gl)",
     2),
    ("toml-syntax", toml("[render\nwidth = 4\n"), ["run", "FILE"],
     "oqbench: error: {f}:1:8: Error while parsing table header: expected ']', saw '\\n'", 2),
    ("toml-unknown-method", toml('[run]\nmethods = ["nope"]\n'), ["run", "FILE"],
     "oqbench: error: {f}:2:11: run.methods: unknown method 'nope' (known: embree-single, embree-packet4, "
     "embree-packet8, embree-packet16, truth, gl-while-while, gl-speculative-while-while, oq)", 2),
    ("toml-unknown-ray-type", toml('[run]\nray_types = ["ultraviolet"]\n'), ["run", "FILE"],
     "oqbench: error: {f}:2:13: run.ray_types: unknown ray type 'ultraviolet' (known: primary, shadow, "
     "reflection, refraction, ao, diffuse)", 2),
    ("toml-camera-type", toml('[camera]\ntype = "spline"\n'), ["run", "FILE"],
     "oqbench: error: {f}:2:8: camera.type: 'spline' is not one of: static, keyframes, orbit, signature", 2),
    ("toml-camera-fov", toml("[camera]\nfov = 0\n"), ["run", "FILE"],
     "oqbench: error: {f}:2:7: camera.fov: 0 is not a vertical field of view in (0, 180) degrees", 2),
    ("toml-camera-near", toml("[camera]\nnear = -1\n"), ["run", "FILE"],
     "oqbench: error: {f}:2:8: camera.near: must be > 0 (got -1)", 2),
    ("toml-camera-far", toml("[camera]\nnear = 1\nfar = 0.5\n"), ["run", "FILE"],
     "oqbench: error: {f}:3:7: camera.far: must be greater than near = 1 (got 0.5)", 2),
    ("toml-oq-sph-depth", toml("[oq]\nsph_depth = 99\n"), ["run", "FILE"],
     "oqbench: error: {f}:2:13: oq.sph_depth: 99 is out of range [0, 16]", 2),
    ("toml-oq-split", toml('[oq]\nsplit = "median"\n'), ["run", "FILE"],
     "oqbench: error: {f}:2:9: oq.split: 'median' is not one of: relative_area, first_sph", 2),
    ("toml-oq-requery", toml("[oq]\nrequery_probability = 2\n"), ["run", "FILE"],
     "oqbench: error: {f}:2:23: oq.requery_probability: must be within [0, 1]", 2),
    ("toml-oq-unknown", toml("[oq]\nlevers = true\n"), ["run", "FILE"],
     "oqbench: error: {f}:2:10: oq.levers: unknown key (see docs/configuration.md for the keys of [oq])", 2),
    ("toml-oq-early-out", toml("[oq]\nearly_out_rounds = 65\n"), ["run", "FILE"],
     "oqbench: error: {f}:2:20: oq.early_out_rounds: 65 is out of range [0, 64]", 2),
    ("toml-gl-backend", toml('[gl]\nbackend = "vulkan"\n'), ["run", "FILE"],
     "oqbench: error: {f}:2:11: gl.backend: 'vulkan' is not one of: auto, egl, egl-device, osmesa", 2),
    ("toml-shading-unknown", toml("[shading]\nglow = 1\n"), ["run", "FILE"],
     "oqbench: error: {f}:2:8: shading.glow: unknown key (see docs/configuration.md for the keys of [shading])", 2),
    ("toml-resolution-scale", toml("[render]\nresolution_scale = 0\n"), ["run", "FILE"],
     "oqbench: error: {f}:2:20: render.resolution_scale: must be within (0, 1]", 2),
    ("toml-scene-missing", toml('[scene]\npath = "/nonexistent/x.obj"\n'), ["run", "FILE"],
     "oqbench: error: /nonexistent/x.obj: file not found", 2),
    ("toml-file-missing", None, ["run", "/nonexistent/config.toml"],
     "oqbench: error: /nonexistent/config.toml: cannot open the config file", 2),
    # --set
    ("set-not-a-number", None, ["--set", "render.width=abc"],
     "oqbench: error: <builtin>: render.width: expected an integer, got a string", 2),
    ("set-no-dot", None, ["--set", "width=3"],
     "oqbench: error: --set 'width=3': expected section.key=value (e.g. render.width=640)", 2),
    ("set-unknown-key", None, ["--set", "render.nokey=1"],
     "oqbench: error: <builtin>:1:5: render.nokey: unknown key (see docs/configuration.md for the keys of [render])",
     2),
    ("set-no-equals", None, ["--set", "render.width"],
     "oqbench: error: --set 'render.width': expected section.key=value", 2),
    ("set-methods-not-strings", None, ["--set", "run.methods=[1,2]"],
     "oqbench: error: <builtin>:1:5: run.methods: expected an array of strings, element 0 is an integer", 2),
    # the command line
    ("cli-unknown-option", None, ["--bogus"],
     "oqbench: error: The following argument was not expected: --bogus (see oqbench --help)", 2),
    ("cli-repeated-out", None, ["--out", "a", "--out", "b"],
     "oqbench: error: --out: At Most 1 required but received 2 (see oqbench --help)", 2),
    ("cli-extra-argument", None, ["run", "x.toml", "y.toml"],
     "oqbench: error: The following argument was not expected: y.toml (see oqbench --help)", 2),
    ("cli-negative-frames", None, ["embree-loop", "--frames", "-3"],
     "oqbench: error: --frames: Value -3 not in range 0 to 16777216 (see oqbench --help)", 2),
    ("cli-unknown-command", None, ["nosuchcommand"],
     "oqbench: error: The following argument was not expected: nosuchcommand (see oqbench --help)", 2),
    ("cli-run-without-config", None, ["run"],
     "oqbench: error: run: give a CONFIG file, or --resume DIR (see oqbench run --help)", 2),
    ("cli-resume-missing", None, ["run", "--resume", "/nonexistent/run"],
     "oqbench: error: /nonexistent/run/run.json: cannot read it (is /nonexistent/run an oqbench --out folder?)", 2),
    ("cli-resume-with-set", None, ["run", "--resume", "{d}", "--set", "render.width=3"],
     "oqbench: error: run --resume DIR takes the run's own config, settings and folder: give no CONFIG, --set, "
     "--scenes or --out with it", 2),
    # scenes: OBJ and MTL
    ("obj-empty", obj(""), ["--set", 'scene.path="FILE"'], "oqbench: error: {f}: no faces ('f' lines)", 2),
    ("obj-degenerate", obj("v 0 0 0\nv 1 1 1\nv 2 2 2\nf 1 2 3\n"), ["--set", 'scene.path="FILE"'],
     "oqbench: error: {f}: the scene has no triangle of non-zero area (1 triangles, 1 degenerate): nothing for a ray "
     "to hit", 2),
    ("obj-index-out-of-range", obj(TRI + "f 1 2 9\n"), ["--set", 'scene.path="FILE"'],
     "oqbench: error: {f}:4: face corner '9': vertex index 9 is out of range (the file has 3 'v' lines)", 2),
    ("obj-bad-vertex", obj("v 1 x 3\n" + TRI + "f 1 2 3\n"), ["--set", 'scene.path="FILE"'],
     "oqbench: error: {f}:1: 'v' line: value 'x' is not a number", 2),
    ("obj-nan-vertex", obj("v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), ["--set", 'scene.path="FILE"'],
     "oqbench: error: {f}:1: 'v' line: value 'nan' is not finite", 2),
    ("obj-negative-index", obj(TRI + "f -9 -1 -2\n"), ["--set", 'scene.path="FILE"'],
     "oqbench: error: {f}:4: face corner '-9': relative vertex index -9 reaches before the first one "
     "(3 'v' lines so far)", 2),
    ("obj-zero-index", obj(TRI + "f 0 1 2\n"), ["--set", 'scene.path="FILE"'],
     "oqbench: error: {f}:4: face corner '0': vertex index 0 is invalid (OBJ indices start at 1)", 2),
    ("obj-two-vertex-face", obj(TRI + "f 1 2\n"), ["--set", 'scene.path="FILE"'],
     "oqbench: error: {f}:4: face has 2 vertices (needs at least 3)", 2),
    ("mtl-bad-kd", obj("mtllib m.mtl\nusemtl a\n" + TRI + "f 1 2 3\n", "newmtl a\nKd x 0 0\n"),
     ["--set", 'scene.path="FILE"'], "oqbench: error: {d}/m.mtl:2: 'Kd' value 'x' is not a number", 2),
    ("mtl-negative-ior", obj("mtllib m.mtl\nusemtl a\n" + TRI + "f 1 2 3\n", "newmtl a\nKd 0.5\nNi -1.5\n"),
     ["--set", 'scene.path="FILE"'], "oqbench: error: {d}/m.mtl:3: 'Ni' value '-1.5' is outside [0.001, 10] (the MTL "
     "specification's range of an index of refraction)", 2),
    ("mtl-negative-kd", obj("mtllib m.mtl\nusemtl a\n" + TRI + "f 1 2 3\n", "newmtl a\nKd 0.5 -0.2 0.5\n"),
     ["--set", 'scene.path="FILE"'], "oqbench: error: {d}/m.mtl:2: 'Kd' value '-0.2' is outside [0, 1] (a fraction of "
     "the light)", 2),
    ("mtl-illum-out-of-range", obj("mtllib m.mtl\nusemtl a\n" + TRI + "f 1 2 3\n", "newmtl a\nillum 12\n"),
     ["--set", 'scene.path="FILE"'], "oqbench: error: {d}/m.mtl:2: 'illum' value '12' is outside [0, 10] (the MTL "
     "illumination models)", 2),
    # a degenerate camera basis
    ("toml-camera-up-parallel", toml("[camera]\nposition = [0, 1, 0]\nlook_at = [0, 5, 0]\nup = [0, 2, 0]\n"),
     ["run", "FILE"], "oqbench: error: {f}:4:6: camera.up: is parallel to the view direction, which leaves the image's "
     "orientation undefined: give an up across it", 2),
    ("toml-keyframe-up-parallel", toml('[camera]\ntype = "keyframes"\n[[camera.keyframes]]\nposition = [0, 1, 3]\n'
                                       'look_at = [0, 1, 0]\n[[camera.keyframes]]\nposition = [0, 4, 0]\n'
                                       'look_at = [0, 1, 0]\nup = [0, 1, 0]\n'),
     ["run", "FILE"], "oqbench: error: {f}:9:6: camera.keyframes[1].up: is parallel to the view direction, which leaves "
     "the image's orientation undefined: give an up across it", 2),
    # names that become part of a path (docs/reliability.md, "Runs write only under --out")
    ("toml-scene-name-escapes", toml('[scene]\nname = "../../escaped"\n'), ["run", "FILE"],
     "oqbench: error: {f}:2:8: scene.name: '../../escaped' holds a path separator '/': the scene name begins the "
     "name of every image the run writes", 2),
    ("toml-scene-name-dotdot", toml('[scene]\nname = ".."\n'), ["run", "FILE"],
     "oqbench: error: {f}:2:8: scene.name: '..' is '..', which names a folder: the scene name begins the name of "
     "every image the run writes", 2),
    ("toml-scene-name-backslash", toml('[scene]\nname = "a\\\\b"\n'), ["run", "FILE"],
     "oqbench: error: {f}:2:8: scene.name: 'a\\b' holds a path separator '\\': the scene name begins the name of "
     "every image the run writes", 2),
    ("toml-scene-name-control", toml('[scene]\nname = "a\\nb"\n'), ["run", "FILE"],
     "oqbench: error: {f}:2:8: scene.name: 'a\\x0ab' holds a control character (byte 0x0a): the scene name begins "
     "the name of every image the run writes", 2),
    ("set-scene-name-escapes", None, ["--set", 'scene.name="../x"'],
     "oqbench: error: <builtin>:1:5: scene.name: '../x' holds a path separator '/': the scene name begins the name of "
     "every image the run writes", 2),
    # Aila-Laine signatures
    ("signature-bad-character", toml('[camera]\ntype = "signature"\nsignature = "!!!not a signature"\n'),
     ["run", "FILE"],
     "oqbench: error: {f}:3:13: camera.signature: Aila-Laine signature: invalid character '!' at position 1 "
     "(in position.x); digits are / 0-9 : A-Z a-z", 2),
    ("signature-short", toml('[camera]\ntype = "signature"\nsignature = "abc"\n'), ["run", "FILE"],
     "oqbench: error: {f}:3:13: camera.signature: Aila-Laine signature: ends after 3 characters, inside position.x "
     "(a signature has 10 fields: position.x/y/z, forward, up, speed, fov, near, far, keepAligned)", 2),
]

SCRIPT_CASES = [
    ("summarize-no-folder", ["summarize", "{d}/nothere"],
     "oqtools summarize: error: {d}/nothere: not a run folder (no such directory)", 2),
    ("summarize-bad-number", ["summarize", "{d}/badcsv"],
     "oqtools summarize: error: {d}/badcsv/frames.csv:2: cast_ms: 'abc' is not a number", 2),
    ("sweep-grid-without-values", ["sweep", str(ROOT / "configs" / "default.toml"), "--out", "{d}/sw", "--grid",
                                   "oq.sph_depth"],
     "oqtools sweep: error: --grid 'oq.sph_depth': expected section.key=value (e.g. oq.sph_depth=4)", 2),
    ("sweep-grid-empty-value", ["sweep", str(ROOT / "configs" / "default.toml"), "--out", "{d}/sw", "--grid",
                                "oq.sph_depth="],
     "oqtools sweep: error: --grid 'oq.sph_depth=': empty value", 2),
    ("perf-check-no-folder", ["perf", "check", "{d}/nothere", "--baseline", "{d}/none.json"],
     "oqtools perf check: error: {d}/nothere: not a run folder (no such directory)", 2),
    # What the fuzzing of the package's readers found (tests/python/fuzz_readers.py):
    ("summarize-not-utf8", ["summarize", "{d}/latin1"],
     "oqtools summarize: error: {d}/latin1/frames.csv:2: not UTF-8 text (byte 51)", 2),
    ("summarize-infinite-time", ["summarize", "{d}/inftime"],
     "oqtools summarize: error: {d}/inftime/frames.csv:2: cast_ms: 'inf' is not a time in milliseconds (finite, >= 0)", 2),
    ("summarize-nul-byte", ["summarize", "{d}/nul"], "oqtools summarize: error: {d}/nul/frames.csv:2: a NUL byte", 2),
    ("summarize-run-json-not-an-object", ["summarize", "{d}/jsonlist"],
     "oqtools summarize: error: {d}/jsonlist/run.json: the document: expected an object, not list", 2),
    ("summarize-status-not-a-string", ["summarize", "{d}/jsonstatus"],
     "oqtools summarize: error: {d}/jsonstatus/run.json: status: expected a string, not int", 2),
    ("perf-track-baseline-not-integer", ["perf", "gate", "--baseline", "{d}/counters.csv"],
     "oqtools perf gate: error: {d}/counters.csv:2: queries: '1.5' is not an integer", 2),
    ("perf-track-history-shape", ["perf", "export", "--history", "{d}/history.jsonl", "--format", "gab"],
     "oqtools perf export: error: {d}/history.jsonl:1: figures[0].frames: \"2\" is not of type int", 2),
    ("summarize-column-with-a-line-break", ["summarize", "{d}/nlcolumn"],
     "oqtools summarize: error: {d}/nlcolumn/frames.csv:3: 'cast\\nms': 'x' is not a number", 2),
    ("perf-track-history-half-timed", ["perf", "export", "--history", "{d}/halftimed.jsonl", "--format",
                                       "bencher"],
     "oqtools perf export: error: {d}/halftimed.jsonl:1: figures[0]: cast_ms_median, cast_ms_mean, cast_ms_min, mrays_s "
     "are all numbers or all null (a group that cast rays, or one that did not)", 2),
    ("fuzz-unknown-target", ["../scripts/fuzz.sh", "toml", "10"],
     "scripts/fuzz.sh: unknown target 'toml' (known: obj config signature summarize perf-track all)", 2),
    ("fuzz-bad-seconds", ["../scripts/fuzz.sh", "obj", "ten"],
     "scripts/fuzz.sh: SECONDS must be a whole number >= 1 (got 'ten')", 2),
]


def test_the_table_holds_at_least_40_bad_inputs():
    assert len(CASES) + len(SCRIPT_CASES) >= 40
    assert len({c[0] for c in CASES + SCRIPT_CASES}) == len(CASES) + len(SCRIPT_CASES)


@pytest.mark.parametrize("name,source,args,message,status", CASES, ids=[c[0] for c in CASES])
def test_oqbench_bad_input(oqbench, tmp_path, name, source, args, message, status):
    f = ""
    if source and source[0] == "toml":
        f = tmp_path / "c.toml"
        f.write_text(source[1])
    elif source:
        if source[2] is not None:
            (tmp_path / "m.mtl").write_text(source[2])
        f = tmp_path / "s.obj"
        f.write_text(source[1])
    argv = [a.replace("FILE", str(f)).replace("{d}", str(tmp_path)) for a in args]
    if "FILE" in args or args[0] == "--set":  # a run that would start: one small frame
        argv += ONE
    p = subprocess.run([str(oqbench), *argv], cwd=tmp_path, capture_output=True, text=True, timeout=120,
                       stdin=subprocess.DEVNULL)
    assert p.returncode == status, (p.returncode, p.stderr)
    assert p.stderr.strip() == message.format(f=f, d=tmp_path), p.stderr


def test_a_missing_material_library_is_a_warning_and_the_run_goes_on(oqbench, tmp_path):
    scene = tmp_path / "s.obj"
    scene.write_text("mtllib nothere.mtl\n" + TRI + "f 1 2 3\n")
    p = subprocess.run([str(oqbench), "--set", f'scene.path="{scene}"', "--set", "render.width=16", "--set",
                        "render.height=12", *ONE, "--out", str(tmp_path / "out")], capture_output=True,
                       text=True, timeout=300, stdin=subprocess.DEVNULL)
    assert p.returncode == 0, p.stderr
    assert p.stderr.strip().splitlines() == [f"warning: {scene}:1: material library 'nothere.mtl' not found "
                                             f"({tmp_path}/nothere.mtl); its materials are replaced by the default "
                                             "material"]
    assert (tmp_path / "out" / "frames.csv").exists()


def run_oqbench(oqbench, args, cwd, timeout=120):
    return subprocess.run([str(oqbench), *args], cwd=cwd, capture_output=True, text=True, timeout=timeout,
                          stdin=subprocess.DEVNULL)


def test_file_system_errors_on_inputs_exit_2_naming_the_file(oqbench, tmp_path):
    """A path the file system cannot resolve is bad input (exit 2, the file named), not exit 1 with
    libstdc++'s 'filesystem error: status: ...'."""
    loop = tmp_path / "loop.obj"
    loop.symlink_to(tmp_path / "loop.obj")
    p = run_oqbench(oqbench, ["--set", f'scene.path="{loop}"', *ONE], tmp_path)
    assert (p.returncode, p.stderr.strip()) == (
        2, f"oqbench: error: <builtin>: scene.path: {loop} cannot be resolved: Too many levels of symbolic links"), \
        p.stderr
    # A material library or a texture that is a symlink loop: an error, where a missing one is a warning.
    (tmp_path / "loop.mtl").symlink_to(tmp_path / "loop.mtl")
    (tmp_path / "m.obj").write_text("mtllib loop.mtl\n" + TRI + "f 1 2 3\n")
    p = run_oqbench(oqbench, ["--set", f'scene.path="{tmp_path}/m.obj"', *ONE], tmp_path)
    assert (p.returncode, p.stderr.strip()) == (
        2, f"oqbench: error: {tmp_path}/m.obj:1: material library 'loop.mtl' cannot be read: {tmp_path}/loop.mtl: "
           "cannot be read: Too many levels of symbolic links"), p.stderr
    (tmp_path / "loop.png").symlink_to(tmp_path / "loop.png")
    (tmp_path / "t.mtl").write_text("newmtl a\nmap_Kd loop.png\n")
    (tmp_path / "t.obj").write_text("mtllib t.mtl\nusemtl a\n" + TRI + "f 1 2 3\n")
    p = run_oqbench(oqbench, ["--set", f'scene.path="{tmp_path}/t.obj"', *ONE], tmp_path)
    assert (p.returncode, p.stderr.strip()) == (
        2, f"oqbench: error: {tmp_path}/t.mtl:2: map_Kd 'loop.png' cannot be read: {tmp_path}/loop.png: "
           "Too many levels of symbolic links"), p.stderr
    # A folder of the path is a symlink loop.
    (tmp_path / "d").symlink_to(tmp_path / "d")
    inside = tmp_path / "d" / "s.obj"
    p = run_oqbench(oqbench, ["--set", f'scene.path="{inside}"', *ONE], tmp_path)
    assert p.returncode == 2, p.stderr
    assert p.stderr.startswith("oqbench: error: <builtin>: scene.path: ") and str(inside) in p.stderr and \
        p.stderr.strip().endswith("Too many levels of symbolic links"), p.stderr
    assert len(p.stderr.strip().splitlines()) == 1
    # A file used as a folder, and a config file that is a loop or a folder.
    (tmp_path / "plain").write_text("x")
    p = run_oqbench(oqbench, ["--set", f'scene.path="{tmp_path}/plain/s.obj"', *ONE], tmp_path)
    assert p.returncode == 2 and "Not a directory" in p.stderr and len(p.stderr.strip().splitlines()) == 1, p.stderr
    (tmp_path / "c.toml").symlink_to(tmp_path / "c.toml")
    p = run_oqbench(oqbench, ["run", str(tmp_path / "c.toml")], tmp_path)
    assert (p.returncode, p.stderr.strip()) == (
        2, f"oqbench: error: {tmp_path}/c.toml: cannot read the config file: Too many levels of symbolic links")
    (tmp_path / "folder.toml").mkdir()
    p = run_oqbench(oqbench, ["run", str(tmp_path / "folder.toml")], tmp_path)
    assert (p.returncode, p.stderr.strip()) == (
        2, f"oqbench: error: {tmp_path}/folder.toml: is a directory, not a config file")
    # --out that cannot be a folder: a plain file.
    p = run_oqbench(oqbench, [*ONE, "--out", str(tmp_path / "plain")], tmp_path)
    assert p.returncode == 2 and p.stderr.startswith(f"oqbench: error: {tmp_path}/plain: cannot make the run folder: "), \
        p.stderr


def test_a_config_name_that_is_not_one_file_name_component_is_an_error(oqbench, tmp_path):
    config = tmp_path / "bad\x01name.toml"
    config.write_text("[render]\nwidth = 16\n")
    p = run_oqbench(oqbench, ["run", str(config)], tmp_path)
    assert (p.returncode, p.stderr.strip()) == (
        2, f"oqbench: error: {config}: the file's name gives the config name 'bad\\x01name', which holds a control "
           "character (byte 0x01): it names the run's folder; rename the file"), p.stderr


def test_a_run_writes_only_under_out(oqbench, tmp_path):
    """Each class of name that would leave the run folder is refused before anything is written;
    an odd but legal name (dots, spaces, a leading dash) stays inside."""
    work = tmp_path / "a" / "b"
    work.mkdir(parents=True)
    small = [*ONE, "--set", "render.width=16", "--set", "render.height=12", "--set", "run.images=true"]
    for name in ["../../escaped", "..", "/tmp/abs", "x/../../y", "a\\b", "a\tb", ""]:
        config = work / "c.toml"
        config.write_text(f"[scene]\nname = {json.dumps(name)}\n")
        p = run_oqbench(oqbench, ["run", str(config), *small, "--out", str(work / "out")], work)
        if name == "":  # empty means "the default": the builtin scene's own name
            assert p.returncode == 0, p.stderr
            continue
        assert p.returncode == 2 and "scene.name" in p.stderr, (name, p.stderr)
        assert not (work / "out").exists()
    legal = "-odd name..v2"
    (work / "c.toml").write_text(f"[scene]\nname = {json.dumps(legal)}\n")
    p = run_oqbench(oqbench, ["run", str(work / "c.toml"), *small, "--out", str(work / "odd")], work)
    assert p.returncode == 0, p.stderr
    images = sorted(f.name for f in (work / "odd" / "images").iterdir())
    assert images and all(i.startswith(legal + "-") for i in images), images
    written = {f.relative_to(tmp_path) for f in tmp_path.rglob("*") if f.is_file()}
    outside = {f for f in written if f.parts[:3] not in {("a", "b", "out"), ("a", "b", "odd")} and f.name != "c.toml"}
    assert outside == set(), outside


@pytest.mark.parametrize("name,args,message,status", SCRIPT_CASES, ids=[c[0] for c in SCRIPT_CASES])
def test_script_bad_input(oqbench, tmp_path, name, args, message, status):
    (tmp_path / "badcsv").mkdir()
    (tmp_path / "badcsv" / "frames.csv").write_text(
        "scene,method,ray_type,bounce,frame,rays,cast_ms\nx,oq,primary,0,0,10,abc\n")
    header = b"scene,method,ray_type,bounce,frame,rays,cast_ms\n"
    good = header + b"x,oq,primary,0,0,10,1.5\n"
    for d, csv_bytes, run_json in [("latin1", header + b"caf\xe9,oq,primary,0,0,10,1\n", None), ("nul", header + b"x\0\n", None),
                                   ("jsonlist", good, "[1, 2]"),
                                   ("inftime", header + b"x,oq,primary,0,0,10,inf\n", None),
                                   ("nlcolumn", header.replace(b"\n", b',"cast\nms"\n') + b"x,oq,primary,0,0,10,1,x\n",
                                    None), ("jsonstatus", good, '{"status": 3}')]:
        (tmp_path / d).mkdir()
        (tmp_path / d / "frames.csv").write_bytes(csv_bytes)
        if run_json:
            (tmp_path / d / "run.json").write_text(run_json)
    baseline = (ROOT / "results" / "ci" / "counters.csv").read_text().splitlines(keepends=True)
    cells = baseline[1].split(",")
    cells[baseline[0].split(",").index("queries")] = "1.5"
    (tmp_path / "counters.csv").write_text(baseline[0] + ",".join(cells))
    (tmp_path / "history.jsonl").write_text(json.dumps({
        "revision": "abc", "dirty": False, "date_utc": "", "machine": "m", "hostname": "h", "gl_renderer": "",
        "case": "c", "run": "r", "figures": [{"method": "oq", "ray_type": "primary", "bounce": 0, "frames": "2"}]}) + "\n")
    figure = {"method": "oq", "ray_type": "primary", "bounce": 0, "frames": 2, "rays_per_frame": 10.0,
              "cast_ms_median": 1.0, "cast_ms_mean": 1.0, "cast_ms_min": None, "mrays_s": 0.01,
              "min_hit_agreement": 1.0, "min_shadow_agreement": None, "min_psnr_db": None, "counters": {}}
    (tmp_path / "halftimed.jsonl").write_text(json.dumps({
        "revision": "abc", "dirty": False, "date_utc": "", "machine": "m", "hostname": "h", "gl_renderer": "",
        "case": "c", "run": "r", "figures": [figure]}) + "\n")
    argv = [a.replace("{d}", str(tmp_path)) for a in args]
    command = [str(ROOT / "scripts" / argv[0][len("../scripts/"):]), *argv[1:]] if argv[0].endswith(".sh") else \
        [*OQTOOLS, *argv]
    p = subprocess.run(command, cwd=tmp_path,
                       capture_output=True, text=True, timeout=120, env={**os.environ, "OQBENCH_BIN": str(oqbench)})
    assert p.returncode == status, (p.returncode, p.stderr)
    assert p.stderr.strip() == message.format(d=tmp_path), p.stderr
