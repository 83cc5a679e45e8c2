"""The accuracy-cost report: files exist, the errors behave as the physics says, and the saved
report reads back."""

import json
import math

import pytest
import reference_contact as rc

from dem_shapes.bench.accuracy import (
    AccuracyConfig,
    AccuracyReport,
    BulkTimeStepKnob,
    BulkTimeStepRow,
    ContactMethodKnob,
    ContactMethodRow,
    NewtonKnob,
    NewtonRow,
    R,
    RepresentationRow,
    Representations,
    SceneError,
    TimeStepKnob,
    TimeStepRow,
    accuracy,
)
from dem_shapes.cli import main
from dem_shapes.errors import InvalidParameterError


def independent_overlap(n, qa, qb, pos_b):
    """The overlap of two SQ cubes from the tests' independent high-precision solver."""
    a = rc.Body((R, R, R), n, n, (0.0, 0.0, 0.0), tuple(qa))
    b = rc.Body((R, R, R), n, n, tuple(pos_b), tuple(qb))
    return rc.contact(a, b).overlap


def test_bench_accuracy_quick_writes_the_report(tmp_path):
    rep = accuracy(
        tmp_path, quick=True, reference=independent_overlap, reference_name="independent"
    )
    assert isinstance(rep, AccuracyReport)
    doc = json.loads((tmp_path / "accuracy.json").read_text())
    assert (tmp_path / "accuracy.png").stat().st_size > 10_000
    res = doc["results"]
    assert res["newton"]["reference"] == "independent"
    rows = res["newton"]["rows"]
    # tightening the tolerance never makes the overlap worse; 1e-12 reaches ~1e-10 r
    assert rows[-1]["overlap_error_max_r"] <= rows[0]["overlap_error_max_r"] + 1e-15
    assert rows[-1]["overlap_error_max_r"] < 1e-8
    # The contact method a step later: the full solve is exact to its tolerance; the tracked
    # method's normal errs by about its residual tolerance, its overlap (~0.01 r deep here) by
    # its quadratic model's few 1e-6 of itself, both within the contact corpus's 1e-6, and at
    # its default 1e-10 its correction (a Newton step and at most three chord steps) settles
    # every case without the full solve, most within a Newton and two chord steps.
    cm = {(r["method"], r["tracked_tolerance"]): r for r in res["contact_method"]["rows"]}
    assert cm["midway", 0.0]["overlap_error_max_r"] < 1e-9
    tracked = cm["tracked", 1e-10]
    assert tracked["overlap_error_max_r"] < 1e-7 and tracked["angle_error_max"] < 1e-6
    assert tracked["short_path_fraction"] == 1.0 and tracked["iterations_median"] <= 3
    assert cm["tracked", 1e-5]["angle_error_max"] < 1e-4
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
    # The report holds what the file holds, typed; the bulk knob says why it did not run.
    assert rep.newton.rows[-1].overlap_error_max_r == rows[-1]["overlap_error_max_r"]
    assert [r.label for r in rep.representations.sq] == [r["label"] for r in sq]
    assert rep.bulk_time_step == BulkTimeStepKnob(skipped="quick report")
    assert res["bulk_time_step"] == {"skipped": "quick report"}
    assert rep.scene_errors == {} and rep.config == AccuracyConfig(quick=True)
    # What save wrote reads back as the same report.
    back = AccuracyReport.from_json(tmp_path / "accuracy.json")
    assert back.table() == rep.table()
    assert back == rep


def _full_report():
    """A full report made up (no run): the bulk knob and the scene errors present, a
    non-finite value among them."""
    return AccuracyReport(
        newton=NewtonKnob(
            "engine at tolerance 1e-14", 2, (NewtonRow(1e-8, 2e-12, 1e-12, 3e-6, 4.5),)
        ),
        contact_method=ContactMethodKnob(
            2,
            (
                ContactMethodRow("midway", 0.0, 1e-12, 1e-13, 1e-10, 3e-6, 2.0, 0.0),
                ContactMethodRow("tracked", 1e-7, 1e-11, 1e-12, 1e-8, 1.5e-6, 1.0, 1.0),
            ),
        ),
        time_step=TimeStepKnob(
            "impact SQ(N6)", 1.25e-7, 0.4999, (TimeStepRow(2e-6, 0.5001, 2e-4, 18.0),)
        ),
        bulk_time_step=BulkTimeStepKnob(
            (
                BulkTimeStepRow(2e-6, False, 1e-5, 2e-9, 300.0),
                BulkTimeStepRow(7.5e-6, True, 3e-4, math.nan, 90.0),
            ),
            "Jenike quick cell, MS(8), 10 kPa",
        ),
        representations=Representations(
            (RepresentationRow("SQ(N4)", 0.17, 0.3, 0.4, 0.001, 20.0),),
            (RepresentationRow("MS(8)", 0.48, 0.25, 0.37, 0.28, 23.0),),
        ),
        config=AccuracyConfig(quick=False),
        scene_errors={
            "rotating_plate_II_critical_angle_vs_arctan_mu": {
                "SQ(N4)": SceneError(0.8, "deg, plate II, mu_pp = 0.3", 41.0, "slide")
            },
            "sliding_work_vs_1": {"MS(8)": SceneError(0.05, "|W - 1|, sliding, mu_pp = 0.3", 12.0)},
        },
        wall_seconds=123.0,
    )


def test_full_report_round_trips_with_its_bulk_rows_and_scene_errors(tmp_path):
    rep = _full_report()
    j, p = rep.save(tmp_path)
    assert p.stat().st_size > 10_000
    doc = json.loads(j.read_text())
    res = doc["results"]
    # The JSON keeps its layout: hooks keyed by name at the top of results, mode for plate II only.
    assert res["rotating_plate_II_critical_angle_vs_arctan_mu"]["SQ(N4)"]["mode"] == "slide"
    assert "mode" not in res["sliding_work_vs_1"]["MS(8)"]
    assert res["bulk_time_step"]["rows"][1]["automatic"] is True
    assert res["bulk_time_step"]["rows"][1]["lid_creep"] is None  # NaN: null in the JSON
    assert doc["config"]["tolerances"] == [1e-4, 1e-6, 1e-8, 1e-10, 1e-12]
    back = AccuracyReport.from_json(j)
    assert back.table() == rep.table()
    assert "Time step in bulk" in back.table() and "sliding_work_vs_1" in back.table()
    assert math.isnan(back.bulk_time_step.rows[1].lid_creep)
    assert back.scene_errors == rep.scene_errors
    assert back.representations == rep.representations and back.config == rep.config


def test_from_json_refuses_another_file(tmp_path):
    (tmp_path / "cost.json").write_text(json.dumps({"scene": "cost", "results": {}}))
    with pytest.raises(InvalidParameterError, match="expected 'accuracy'"):
        AccuracyReport.from_json(tmp_path / "cost.json")
    j, _ = _full_report().save(tmp_path)
    doc = json.loads(j.read_text())
    del doc["results"]["newton"]["rows"][0]["tolerance"]
    j.write_text(json.dumps(doc))
    with pytest.raises(InvalidParameterError, match="not a complete saved scene"):
        AccuracyReport.from_json(j)


def test_bench_accuracy_command_line_uses_the_engine_reference(tmp_path, capsys):
    """The installed command has no test files to draw on: it measures the tolerances against
    the engine at 1e-14 and says so."""
    assert main(["bench", "accuracy", "--quick", "--out", str(tmp_path)]) == 0
    doc = json.loads((tmp_path / "accuracy.json").read_text())
    assert doc["results"]["newton"]["reference"] == "engine at tolerance 1e-14"
    out = capsys.readouterr().out
    assert "Newton tolerance" in out
    assert f"wrote {tmp_path / 'accuracy.json'} and {tmp_path / 'accuracy.png'}" in out
