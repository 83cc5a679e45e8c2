"""sweep(): local processes, in-process, and a Dask LocalCluster; failures keep the others."""

import numpy as np
import pytest

import dem_shapes as ds
from dem_shapes.errors import InvalidParameterError

G = 9.81


def fall(height, steps=200, dt=1e-4):
    """A sphere falling freely: returns its height and vertical speed after ``steps``."""
    w = ds.World(dt=dt, gravity=(0.0, 0.0, -G))
    mp, _ = ds.materials.setup(w)
    s = w.add_shape(ds.Sphere(1e-3))
    w.add_particles(s, mp, [[0.0, 0.0, height]])
    w.step(steps)
    return {"z": float(w.positions[0, 2]), "vz": float(w.velocities[0, 2]), "t": w.time}


def check_table(res, heights):
    cols = res.columns()
    ok = cols["ok"]
    assert ok.dtype == bool and ok.sum() == len(heights)
    t = cols["t"][ok]
    # velocity Verlet is exact for a constant acceleration
    np.testing.assert_allclose(cols["vz"][ok], -G * t, rtol=1e-12)
    np.testing.assert_allclose(cols["z"][ok], cols["height"][ok] - 0.5 * G * t**2, rtol=1e-12)
    assert np.all(np.isnan(cols["z"][~ok]))
    (bad,) = res.failures
    assert bad.params == {"height": 0.1, "dt": -1.0}
    assert "InvalidParameterError" in bad.error and "dt" in bad.error
    rec = res.table()
    assert rec.shape == (len(heights) + 1,) and rec["height"].dtype == float
    assert list(rec["error"][ok]) == [""] * len(heights)


HEIGHTS = [0.05, 0.1, 0.2]
CASES = [{"height": h} for h in HEIGHTS] + [{"height": 0.1, "dt": -1.0}]


def test_sweep_local_processes():
    res = ds.sweep(fall, CASES, processes=2)
    check_table(res, HEIGHTS)
    # order of the table is the order of the cases
    assert [r["height"] for r in res.rows] == [0.05, 0.1, 0.2, 0.1]


def test_sweep_in_process_and_non_dict_results():
    res = ds.sweep(lambda x: x * x, [{"x": 2}, {"x": 3}], processes=1)
    np.testing.assert_array_equal(res.columns()["result"], [4, 9])
    with pytest.raises(InvalidParameterError, match="pickled"):
        ds.sweep(lambda x: x, [{"x": 1}], processes=2)
    with pytest.raises(InvalidParameterError, match="cases"):
        ds.sweep(fall, [0.1])
    with pytest.raises(InvalidParameterError, match="processes"):
        ds.sweep(fall, CASES, processes=0)


def test_sweep_on_dask_local_cluster():
    distributed = pytest.importorskip("dask.distributed")
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        res = ds.sweep(fall, CASES, client=client)
    check_table(res, HEIGHTS)
