"""The cost bench (Fig. 15) in its quick variant: the bed and the output convention."""

import json
from pathlib import Path

import numpy as np
import pytest

from dem_shapes.bench import cost, cost_bed
from dem_shapes.bench.cost import CostConfig, CostResult, Target
from dem_shapes.errors import InvalidParameterError

DOCS_COST = Path(__file__).resolve().parents[2] / "docs" / "results" / "cost"


def test_cost_bed_is_overlap_free_and_seeded():
    w = cost_bed("SQ(N6)", dims=(4, 4, 3))
    w.compute_forces()
    assert w.contacts()["i"].size == 0  # lattice spacing 2.08 bounding radii
    w2 = cost_bed("SQ(N6)", dims=(4, 4, 3))
    np.testing.assert_array_equal(w.positions, w2.positions)
    np.testing.assert_array_equal(w.quaternions, w2.quaternions)
    assert w.n_particles == 48


def test_the_two_spheres_have_distinct_names():
    """The cost baseline is the sphere of the cube's volume; the study label "sphere" is the
    sphere of diameter = edge (SQ(N2)), smaller by π/6 in volume."""
    from dem_shapes.bench.cost import BASELINE, _shape
    from dem_shapes.shapes import EDGE

    assert BASELINE == "sphere_volume_equivalent"
    assert _shape(BASELINE).volume == pytest.approx(EDGE**3, rel=1e-12)
    assert _shape("sphere").radius == EDGE / 2
    assert _shape("sphere").volume == pytest.approx(np.pi / 6 * EDGE**3, rel=1e-12)


def test_quick_cost_run_writes_its_table_and_figure(tmp_path):
    from dem_shapes.bench.cost import BASELINE

    res = cost(quick=True, progress=False)
    assert list(res.cases) == [BASELINE, "SQ(N4)", "MS(8)"]
    j, p = res.save(tmp_path)
    doc = json.loads(j.read_text())
    r = doc["results"]
    assert r[BASELINE]["relative_to_sphere"] == 1.0
    for k in ("SQ(N4)", "MS(8)"):
        assert r[k]["us_per_particle_step"] > 0
        assert r[k]["relative_to_sphere"] > 0
    assert r["SQ(N4)"]["newton_iterations_mean"] > 0  # SQ contacts did need Newton solves
    assert r[BASELINE]["contacts_per_particle"] > 0  # the bed has settled into contact
    assert p.stat().st_size > 10_000
    # The typed config is what the file holds; the targets are saved keyed by name.
    assert res.config.quick and res.config.size == "quick" and res.config.dims == (4, 4, 3)
    assert doc["config"] == res.config.to_dict()
    assert doc["targets"] == {t.name: t.to_dict() for t in res.targets()}
    assert doc["timing"]["particles"] == 48
    # What save wrote reads back as the same result.
    back = CostResult.from_json(j)
    assert back.table() == res.table()
    assert back == res


def test_effect_variants_are_timed_on_the_same_bed():
    res = cost(quick=True, progress=False, labels=["SQ(N4)"], effects=True)
    keys = set(res.cases)
    assert keys == {
        "SQ(N4)",
        "SQ(N4) [frictionless]",
        "SQ(N4) [no_rotation]",
        "SQ(N4) [epsd]",
    }
    # Same packing: the contact count barely changes between the variants.
    n = [c.contacts_per_particle for c in res.cases.values()]
    assert max(n) - min(n) <= 0.25 * max(n) + 0.1


def _doc(results, particles=2025):
    rows = {
        k: {"relative_to_sphere": rel, "sub_spheres": sub, "blockiness": n}
        for k, (rel, sub, n) in results.items()
    }
    return {"scene": "cost", "results": rows, "timing": {"particles": particles}}


def test_combined_figure_keeps_each_runs_own_sphere_ratio(tmp_path):
    from dem_shapes.bench import plot_files
    from dem_shapes.cli import main

    sq = _doc({"sphere": (1.0, 1, 0.0), "SQ(N4)": (7.0, 1, 4.0), "SQ(N2)": (5.0, 1, 2.0)})
    ms = _doc(
        {
            "sphere": (1.0, 1, 0.0),
            "MS(27)": (6.7, 27, 0.0),
            "MS(8)": (3.7, 8, 0.0),
            "MS(27) hollow": (6.0, 26, 0.0),
            "MS(8) [no_rotation]": (3.0, 8, 0.0),
        }
    )
    files = []
    for name, doc in (("sq.json", sq), ("ms.json", ms)):
        files.append(tmp_path / name)
        files[-1].write_text(json.dumps(doc))
    fig = plot_files(files)
    ms_ax, sq_ax = fig.axes
    full, hollow = ms_ax.lines
    # Sorted by sub-sphere count / blockiness; effect variants left out; ratios as saved.
    np.testing.assert_array_equal(full.get_xdata(), [8, 27])
    np.testing.assert_array_equal(full.get_ydata(), [3.7, 6.7])
    np.testing.assert_array_equal(hollow.get_ydata(), [6.0])
    np.testing.assert_array_equal(sq_ax.lines[0].get_xdata(), [2.0, 4.0])
    np.testing.assert_array_equal(sq_ax.lines[0].get_ydata(), [5.0, 7.0])
    # One family only: one panel, no empty one.
    assert len(plot_files(files[:1]).axes) == 1
    out = tmp_path / "fig"
    assert main(["bench", "cost", "--combine", *map(str, files), "--out", str(out)]) == 0
    assert (out / "cost.png").stat().st_size > 10_000


def test_targets_are_judged_against_issue_3s_limits(tmp_path):
    from dem_shapes.bench import load_rows, targets

    sq = _doc({"sphere": (1.0, 1, 0.0), "SQ(N2)": (2.5, 1, 2.0), "SQ(N4)": (4.0, 1, 4.0)})
    sq["results"]["SQ(N2)"]["us_per_particle_step"] = 0.25
    sq["results"]["SQ(N4)"]["us_per_particle_step"] = 0.40
    ms = _doc(
        {
            "sphere": (1.0, 1, 0.0),
            "MS(8)": (3.0, 8, 0.0),
            "MS(27)": (6.8, 27, 0.0),
            "MS(64) hollow": (40.0, 56, 0.0),  # hollow: not on the slope's line
        }
    )
    files = [tmp_path / "sq.json", tmp_path / "ms.json"]
    for f, doc in zip(files, (sq, ms), strict=True):
        f.write_text(json.dumps(doc))
    ts = targets(load_rows(files)[0])
    assert all(isinstance(x, Target) for x in ts)
    t = {x.name: x for x in ts}
    # 0.40 us: exactly at the limit (met); N2 is not one of the study's N4 ... N10.
    assert t["sq_us_per_particle_step"].measured == 0.40
    assert t["sq_us_per_particle_step"].met
    assert t["sq_over_sphere"].measured == 4.0
    assert not t["sq_over_sphere"].met
    assert t["sq_over_sphere"].factor == pytest.approx(4.0 / 3.0)
    assert t["sq_over_sphere"].to_dict() == {
        "target": "SQ cost / sphere cost (max) <= 3",
        "measured": 4.0,
        "limit": 3.0,
        "met": False,
        "factor": pytest.approx(4.0 / 3.0),
    }
    assert t["sq_flat_in_n"].measured == pytest.approx(0.40 / 0.25)
    # Two full MS points: slope (6.8 - 3.0) / (27 - 8) = 0.2 sphere costs per sub-sphere.
    assert t["ms_slope"].measured == pytest.approx(0.2)
    assert t["ms_slope"].met
    # Only what the run holds: no SQ, no SQ targets.
    assert [x.name for x in targets(load_rows(files[1:])[0])] == ["ms_slope"]


def _case(label, us, sub=1, n=0.0):
    from dem_shapes.bench.cost import CostCase

    return CostCase(label, 48, us, (us, us * 1.1), 2.5, 3.0, 7, 0, sub, n, 1.5)


def test_result_round_trips_with_effect_variants_and_refuses_other_baselines(tmp_path):
    from dem_shapes.bench.cost import BASELINE

    res = CostResult(
        {
            BASELINE: _case(BASELINE, 0.2),
            "SQ(N4)": _case("SQ(N4)", 0.5, n=4.0),
            "SQ(N4) [epsd]": _case("SQ(N4)", 0.6, n=4.0),
            "MS(8)": _case("MS(8)", 0.4, sub=8),
        },
        CostConfig(size="small", labels=(BASELINE, "SQ(N4)", "MS(8)")),
        wall_seconds=12.0,
    )
    j, _ = res.save(tmp_path)
    back = CostResult.from_json(j)
    assert back == res
    assert back.table() == res.table()
    assert back.relative_costs["SQ(N4) [epsd]"] == pytest.approx(3.0)
    # A file whose ratios are not to the baseline (the one named "sphere" before it had its own
    # label) is refused rather than read with its ratios lost.
    doc = json.loads(j.read_text())
    doc["results"]["sphere"] = doc["results"].pop(BASELINE)
    j.write_text(json.dumps(doc))
    with pytest.raises(InvalidParameterError, match=r"relative_to_sphere of SQ\(N4\) = 2.5 is not"):
        CostResult.from_json(j)
    (tmp_path / "accuracy.json").write_text(json.dumps({"scene": "accuracy", "results": {}}))
    with pytest.raises(InvalidParameterError, match="expected 'cost'"):
        CostResult.from_json(tmp_path / "accuracy.json")


def test_committed_docs_results_still_combine_to_their_targets(tmp_path, capsys):
    """docs/results/cost/{sq,ms}/cost.json predate the baseline's own label (it is "sphere"
    there) and the saved targets: --combine still reads them, and gives the verdicts
    docs/results/cost/targets.txt records."""
    from dem_shapes.cli import main

    files = [str(DOCS_COST / "sq" / "cost.json"), str(DOCS_COST / "ms" / "cost.json")]
    assert main(["bench", "cost", "--combine", *files, "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    recorded = (DOCS_COST / "targets.txt").read_text().splitlines()
    verdicts = [ln for ln in recorded if ln.startswith("target ")]
    assert len(verdicts) == 4
    assert out.splitlines()[:4] == verdicts
    assert (tmp_path / "cost.png").stat().st_size > 10_000
    with pytest.raises(InvalidParameterError, match="before the baseline had its own label"):
        CostResult.from_json(files[0])
