"""oqtools.common: the formatting every command shares, the agreement that fits a ray type, and
where oqbench is."""
import pathlib
import subprocess
import sys

from oqtools import common


def test_agreement_is_rounded_down():
    assert common.fmt_value(0.9999996, "agree") == "0.999999"
    assert common.fmt_value(1.0, "agree") == "1.000000"


def test_agreement_fits_the_ray_type():
    assert common.agreement({"ray_type": "shadow", "min_hit_agreement": 0.5, "min_shadow_agreement": 0.9}) == 0.9
    assert common.agreement({"ray_type": "primary", "min_hit_agreement": 0.5, "min_shadow_agreement": 0.9}) == 0.5
    # A row without a hit agreement (the frame's) falls back to the occlusion agreement.
    assert common.agreement({"ray_type": "frame", "min_hit_agreement": None, "min_shadow_agreement": None}) is None


def test_where_oqbench_and_the_scenes_are(monkeypatch):
    monkeypatch.delenv("OQBENCH_BIN", raising=False)
    monkeypatch.delenv("OQBENCH_SCENES", raising=False)
    assert common.default_oqbench() == str(common.ROOT / "build" / "release" / "oqbench")
    assert common.scenes_dir(None) == common.ROOT.parent / "shared" / "scenes"
    assert (common.ROOT / "python" / "oqtools" / "common.py").is_file()
    monkeypatch.setenv("OQBENCH_BIN", "/x/oqbench")
    monkeypatch.setenv("OQBENCH_SCENES", "/s")
    assert common.default_oqbench() == "/x/oqbench"
    assert common.scenes_dir(None) == pathlib.Path("/s") and common.scenes_dir("/t") == pathlib.Path("/t")


def test_tables_and_names():
    table = common.text_table(["a", "bb"], ["<", ">"], [["xyz", "1"], ["q", "22"]]).splitlines()
    assert table == ["a    bb", "---  --", "xyz   1", "q    22"]
    md = common.markdown_table(["a|b", "n"], ["<", ">"], [["x|y", "1"]]).splitlines()
    assert md == ["| a\\|b | n |", "|:---|---:|", "| x\\|y | 1 |"]
    assert common.safe_name("a b/c") == "a_b_c" and common.safe_name("//") == "_"
    assert common.fmt_value(float("inf"), "ms") == "inf" and common.fmt_value(None, "ms") == "-"
    assert common.fmt_value(1234.5, "count") == "1,234" and common.fmt_value(2.0, "ratio") == "2.00x"


def test_a_reader_that_closes_the_pipe_ends_the_command_quietly():
    """`oqtools ... | head`: exit 141 (as a SIGPIPE kill) and nothing on stderr, not a traceback."""
    body = ("import sys\nfrom oqtools.common import run_command\n"
            "def body():\n    for _ in range(100000):\n        print('x' * 100)\n    return 0\n"
            "sys.exit(run_command('t', body))\n")
    p = subprocess.Popen([sys.executable, "-c", body], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    p.stdout.read(10)
    p.stdout.close()
    assert p.wait(timeout=60) == 141
    assert p.stderr.read() == b""
