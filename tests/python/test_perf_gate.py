"""`oqtools perf gate` (oqtools.perf.gate): the exact counters gate on the real oqbench (passes on
the committed baseline, fails and names a changed counter, --update) and the moved-rows diff on
synthetic rows."""
import csv

from conftest import ROOT, oqtools
from oqtools import common
from oqtools.perf import gate


# ---- the gate ------------------------------------------------------------------------------------

def row(case="c", method="oq", ray_type="primary", bounce="0", frame="0", **values):
    r = {c: "" for c in gate.COLUMNS}
    r.update(case=case, method=method, ray_type=ray_type, bounce=bounce, frame=frame, rays="100", hits="90",
             queries="50", box_tests="1000", hit_agreement="1")
    r.update(values)
    return r


def test_diff_rows_reports_what_moved():
    old = [row(), row(frame="1"), row(method="truth", queries=""), row(case="gone")]
    new = [row(queries="75"), row(frame="1", hit_agreement="0.999"), row(method="truth", queries=""),
           row(frame="2")]
    moved = gate.diff_rows(old, new)
    by = {(m["key"], m["column"]): m for m in moved}
    q = by[(("c", "oq", "primary", "0", "0"), "queries")]
    assert (q["old"], q["new"], q["ratio"]) == ("50", "75", "1.5")
    assert by[(("c", "oq", "primary", "0", "1"), "hit_agreement")]["new"] == "0.999"
    assert by[(("gone", "oq", "primary", "0", "0"), "(row)")]["new"] == "absent"
    assert by[(("c", "oq", "primary", "0", "2"), "(row)")]["old"] == "absent"
    assert len(moved) == 4
    # Equal rows move nothing; a skipped case's rows are not compared.
    assert gate.diff_rows(old, old) == []
    assert gate.diff_rows(old, old[:3], skipped=["gone"]) == []
    table = gate.moved_table(moved)
    assert "queries" in table and "1.5" in table and "new/old" in table.splitlines()[0]


def test_the_accuracy_columns_move_as_stated():
    """wrong_hits exactly and t_rel_err_max within gate.T_REL_ERR_FACTOR on the OQ method's and
    truth's rows; on Embree's, wrong_hits within the tie tolerance of the rays, t_rel_err_max not."""
    def moved(method, column, old, new):
        return [m["column"] for m in gate.diff_rows([row(method=method, **{column: old})],
                                                    [row(method=method, **{column: new})])]
    assert moved("oq", "wrong_hits", "0", "1") == ["wrong_hits"]
    assert moved("oq", "t_rel_err_max", "4e-07", "5.9e-07") == []       # a last-bit difference
    assert moved("oq", "t_rel_err_max", "4e-07", "1.4e-06") == ["t_rel_err_max"]  # a distance off by 1e-6
    assert moved("oq", "t_rel_err_max", "4e-07", "3e-07") == []
    assert moved("oq", "t_rel_err_max", "4e-07", "2.6e-07") == ["t_rel_err_max"]
    assert moved("truth", "t_rel_err_max", "0", "1e-09") == ["t_rel_err_max"]   # truth against itself is 0
    assert moved("oq", "t_rel_err_max", "", "1e-07") == ["t_rel_err_max"]
    # 100 rays: Embree's wrong_hits may move by 0.5 (none), its t_rel_err_max any amount.
    assert moved("embree-packet16", "wrong_hits", "0", "1") == ["wrong_hits"]
    assert moved("embree-packet16", "t_rel_err_max", "4e-07", "4e-05") == []
    tied = gate.diff_rows([row(method="embree-single", rays="1000", wrong_hits="2")],
                          [row(method="embree-single", rays="1000", wrong_hits="7")])
    assert tied == []


def test_gate_passes_on_the_committed_baseline_and_fails_on_a_changed_counter(tmp_path, oqbench):
    base = ROOT / "results" / "ci" / "counters.csv"
    p = oqtools("perf", "gate", "--oqbench", oqbench)
    assert p.returncode == 0, p.stdout + p.stderr
    assert p.stdout.startswith("ok: ")
    # One counter of the baseline changed: the gate fails and names it, old and new.
    rows = list(csv.DictReader(open(base)))
    i = next(k for k, r in enumerate(rows) if r["method"] == "oq" and r["ray_type"] == "shadow" and r["queries"])
    rows[i]["queries"] = str(int(rows[i]["queries"]) + 1)
    doctored = tmp_path / "counters.csv"
    with open(doctored, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=gate.COLUMNS, lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    p = oqtools("perf", "gate", "--oqbench", oqbench, "--baseline", doctored)
    assert p.returncode == 1, p.stdout
    assert "FAIL: the work moved in 1 place(s)" in p.stdout and "queries" in p.stdout
    assert f"{rows[i]['queries']}" in p.stdout and "--update" in p.stdout
    # --update rewrites it equal to the committed one; without the real scenes it refuses, since
    # the baseline would lose their cases.
    p = oqtools("perf", "gate", "--oqbench", oqbench, "--baseline", doctored, "--update")
    if (common.scenes_dir(None) / "sibenik" / "sibenik.obj").is_file():
        # Equal as the gate compares: Embree's agreement columns follow its ISA and the CPU
        # (gate.EMBREE_TIE_COLUMNS), so on another machine they may differ within tolerance.
        assert p.returncode == 0
        assert gate.diff_rows(gate.read_rows(base), gate.read_rows(doctored)) == []
    else:
        assert p.returncode == 2 and "refusing to write a baseline without" in p.stderr


def test_gate_bad_input(tmp_path, oqbench):
    p = oqtools("perf", "gate", "--oqbench", oqbench, "--baseline", tmp_path / "none.csv")
    assert p.returncode == 2 and "no such baseline" in p.stderr
    p = oqtools("perf", "gate", "--oqbench", tmp_path / "no-oqbench", "--baseline", tmp_path / "x.csv")
    assert p.returncode == 2 and p.stderr.startswith("oqtools perf gate: error:")
