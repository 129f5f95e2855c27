"""End-to-end checks of the oqbench command line: output shape, metadata, errors, interruption."""
import csv
import json
import pathlib
import signal
import subprocess
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]

SMALL = ["--set", "render.width=64", "--set", "render.height=48", "--set", "scene.object_triangles=2000",
         "--set", "camera.frames=3", "--no-progress"]


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_default_run_writes_rows_and_metadata(run, tmp_path):
    out = tmp_path / "out"
    p = run(*SMALL, "--out", out, "--set", 'run.methods=["embree-single","embree-packet16","truth"]')
    assert p.returncode == 0, p.stderr
    rows = read_csv(out / "frames.csv")
    assert len(rows) == 3 * 3 * 2  # frames x methods x ray types
    assert {r["method"] for r in rows} == {"embree-single", "embree-packet16", "truth"}
    assert {r["ray_type"] for r in rows} == {"primary", "shadow"}
    for r in rows:
        assert r["scene"] == "default-room"
        assert int(r["width"]) == 64 and int(r["height"]) == 48
        assert float(r["cast_ms"]) > 0 and float(r["mrays_s"]) > 0
        assert r["clock"] == "cpu_wall"
        if r["ray_type"] == "primary":
            assert int(r["rays"]) == 64 * 48
            assert float(r["hit_agreement"]) >= 0.99
        else:
            assert 0 < int(r["rays"]) <= 64 * 48
            assert float(r["shadow_agreement"]) >= 0.99
        assert float(r["psnr_db"]) > 30
    truth = [r for r in rows if r["method"] == "truth"]
    assert all(int(r["box_tests"]) > 0 and int(r["tri_tests"]) > 0 for r in truth)
    meta = json.loads((out / "run.json").read_text())
    assert meta["status"] == "complete" and meta["frames_done"] == 3
    for key in ("oqbench", "machine", "libraries", "config", "scene", "methods", "summary", "csv_columns"):
        assert key in meta
    assert meta["oqbench"]["git_revision"]
    assert meta["machine"]["hardware_threads"] >= 1 and meta["machine"]["cpu_model"]
    assert meta["libraries"]["embree"].startswith("3.")
    assert meta["scene"]["triangles"] > 2000
    assert meta["config"]["render"]["width"] == 64
    assert set(meta["methods"]) == {"embree-single", "embree-packet16", "truth"}
    assert meta["csv_columns"] == list(rows[0].keys())


def test_images_are_written_on_request(run, tmp_path):
    out = tmp_path / "img"
    p = run(*SMALL, "--out", out, "--set", "run.images=true", "--set", 'run.methods=["embree-packet8"]')
    assert p.returncode == 0, p.stderr
    names = sorted(x.name for x in (out / "images").iterdir())
    assert "default-room-embree-packet8-f0000.png" in names
    assert "default-room-embree-packet8-f0002.exr" in names
    assert "default-room-groundtruth-f0000.png" in names


def test_bad_config_is_one_line_error(run, tmp_path):
    cfg = tmp_path / "bad.toml"
    cfg.write_text("[render]\nwidth = 64\nheigth = 48\n")
    p = run("run", cfg)
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1, p.stderr
    assert "bad.toml:3:" in lines[0] and "render.heigth" in lines[0]


def test_unknown_method_and_missing_scene(run, tmp_path):
    p = run(*SMALL, "--set", 'run.methods=["embree-packet32"]')
    assert p.returncode == 2 and "embree-packet32" in p.stderr and "known:" in p.stderr
    p = run(*SMALL, "--set", "scene.path=/nonexistent/scene.obj")
    assert p.returncode == 2 and "/nonexistent/scene.obj" in p.stderr
    assert len(p.stderr.strip().splitlines()) == 1


def test_interrupt_keeps_completed_frames(oqbench, tmp_path):
    out = tmp_path / "int"
    args = [str(oqbench), "--out", str(out), "--no-progress", "--set", "render.width=160", "--set",
            "render.height=120", "--set", "scene.object_triangles=2000", "--set", "camera.frames=100000",
            "--set", 'run.methods=["truth"]']
    proc = subprocess.Popen(args, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    csv_path = out / "frames.csv"
    deadline = time.time() + 120
    while time.time() < deadline:
        if csv_path.exists() and len(csv_path.read_text().splitlines()) >= 5:
            break
        time.sleep(0.1)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    rows = read_csv(csv_path)
    assert len(rows) >= 4 and len(rows) % 2 == 0  # whole frames only
    meta = json.loads((out / "run.json").read_text())
    assert meta["status"] == "interrupted"
    assert meta["frames_done"] == len(rows) // 2
