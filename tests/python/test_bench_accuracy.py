"""The accuracy-cost report: files exist and the errors behave as the physics says."""

import json

import reference_contact as rc

from dem_shapes.bench.accuracy import R, accuracy
from dem_shapes.cli import main


def independent_overlap(n, qa, qb, pos_b):
    """The overlap of two SQ cubes from the tests' independent high-precision solver."""
    a = rc.Body((R, R, R), n, n, (0.0, 0.0, 0.0), tuple(qa))
    b = rc.Body((R, R, R), n, n, tuple(pos_b), tuple(qb))
    return rc.contact(a, b).overlap


def test_bench_accuracy_quick_writes_the_report(tmp_path):
    accuracy(tmp_path, quick=True, reference=independent_overlap, reference_name="independent")
    doc = json.loads((tmp_path / "accuracy.json").read_text())
    assert (tmp_path / "accuracy.png").stat().st_size > 10_000
    res = doc["results"]
    assert res["newton"]["reference"] == "independent"
    rows = res["newton"]["rows"]
    # tightening the tolerance never makes the overlap worse; 1e-12 reaches ~1e-10 r
    assert rows[-1]["overlap_error_max_r"] <= rows[0]["overlap_error_max_r"] + 1e-15
    assert rows[-1]["overlap_error_max_r"] < 1e-8
    # SQ: the volume and the wall-contact deviation from the cube shrink as N grows
    sq = res["representations"]["sq"]
    assert sq[0]["volume_error"] > sq[-1]["volume_error"]
    assert sq[0]["wall_contact_error_mean_r"] > sq[-1]["wall_contact_error_mean_r"]
    # SQ(N2) is the inscribed sphere: V = (4/3)π r³ against (2r)³, exactly
    assert abs(sq[0]["volume_error"] - (1 - 3.141592653589793 / 6)) < 1e-9
    # The plate II and sliding scenes exist now: nothing is pending, and their errors (which run
    # whole scenes) are left out of the quick report.
    assert res["pending_hooks"] == {}
    assert "sliding_work_vs_1" not in res


def test_bench_accuracy_command_line_uses_the_engine_reference(tmp_path, capsys):
    """The installed command has no test files to draw on: it measures the tolerances against
    the engine at 1e-14 and says so."""
    assert main(["bench", "accuracy", "--quick", "--out", str(tmp_path)]) == 0
    doc = json.loads((tmp_path / "accuracy.json").read_text())
    assert doc["results"]["newton"]["reference"] == "engine at tolerance 1e-14"
    assert "Newton tolerance" in capsys.readouterr().out
