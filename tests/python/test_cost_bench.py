"""The cost bench (Fig. 15) in its quick variant: the bed and the output convention."""

import json

import numpy as np

from dem_shapes.bench import cost, cost_bed


def test_cost_bed_is_overlap_free_and_seeded():
    w = cost_bed("SQ(N6)", dims=(4, 4, 3))
    w.compute_forces()
    assert w.contacts()["i"].size == 0  # lattice spacing 2.08 bounding radii
    w2 = cost_bed("SQ(N6)", dims=(4, 4, 3))
    np.testing.assert_array_equal(w.positions, w2.positions)
    np.testing.assert_array_equal(w.quaternions, w2.quaternions)
    assert w.n_particles == 48


def test_quick_cost_run_writes_its_table_and_figure(tmp_path):
    res = cost(quick=True, progress=False, labels=["sphere", "SQ(N4)", "MS(8)"])
    j, p = res.save(tmp_path)
    doc = json.loads(j.read_text())
    r = doc["results"]
    assert r["sphere"]["relative_to_sphere"] == 1.0
    for k in ("SQ(N4)", "MS(8)"):
        assert r[k]["us_per_particle_step"] > 0
        assert r[k]["relative_to_sphere"] > 0
    assert r["SQ(N4)"]["newton_iterations_mean"] > 0  # SQ contacts did need Newton solves
    assert r["sphere"]["contacts_per_particle"] > 0  # the bed has settled into contact
    assert p.stat().st_size > 10_000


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
