"""Bad input raises a ValueError (an InvalidParameterError) that names the parameter, in its
message and as its ``parameter`` attribute (also where the engine raised it)."""

import pickle

import numpy as np
import pytest

import dem_shapes as ds
from dem_shapes.errors import DemShapesError, InvalidParameterError


def check(fn, name):
    with pytest.raises(ValueError) as e:
        fn()
    assert isinstance(e.value, InvalidParameterError)
    assert isinstance(e.value, DemShapesError)
    assert name in str(e.value), str(e.value)
    assert e.value.parameter == name, (e.value.parameter, str(e.value))


def test_shape_parameters():
    check(lambda: ds.Sphere(-1.0), "radius")
    check(lambda: ds.Sphere(float("nan")), "radius")
    check(lambda: ds.Superquadric((1, 0, 1), (4, 4)), "half_lengths[1]")
    check(lambda: ds.Superquadric((1, 1, 1), (1.5, 4)), "blockiness[0]")
    check(lambda: ds.Superquadric((1, 1, 1), (4, 80)), "blockiness[1]")
    check(lambda: ds.Superquadric.cube(1, 1.0), "blockiness[0]")
    check(lambda: ds.MultiSphere(np.zeros((2, 3)), np.ones(3)), "radii")
    check(lambda: ds.MultiSphere(np.zeros((1, 3)), np.array([-1.0])), "radii[0]")
    check(lambda: ds.MultiSphere.cube(0, 2e-3), "k")
    check(lambda: ds.MultiSphere.cube(2, -1.0), "edge")
    check(lambda: ds.parse_label("cube"), "label")


def test_world_parameters(study_world):
    check(lambda: ds.World(dt=0.0), "dt")
    check(lambda: ds.World(dt=1e-6, gravity=(0, float("inf"), 0)), "gravity")
    w, mp, mw = study_world()
    check(lambda: w.add_material(density=-1, poisson=0.25, young=1e7), "density")
    check(lambda: w.add_material(density=1, poisson=0.7, young=1e7), "poisson")
    check(lambda: w.add_material(density=1, poisson=0.2), "young/shear_modulus")
    check(lambda: w.set_pair(mp, mw, 0.0, 0.5), "restitution")
    check(lambda: w.set_pair(mp, mw, 0.5, -0.1), "friction")
    check(lambda: w.set_pair(mp, 7, 0.5, 0.1), "material_b")
    sid = w.add_shape(ds.Sphere(1e-3))
    check(lambda: w.add_particles(sid, mp, np.zeros((2, 2))), "positions")
    check(lambda: w.add_particles(sid, mp, [[0, 0, float("nan")]]), "positions")
    check(lambda: w.add_particles(sid, 9, [[0, 0, 0]]), "material")
    check(lambda: w.add_particles(3, mp, [[0, 0, 0]]), "shape")
    check(lambda: w.add_particles(sid, mp, [[0, 0, 0]], quaternions=[[0, 0, 0, 0]]), "quaternions")
    check(lambda: w.add_particles(sid, mp, [[0, 0, 0]], velocities=np.zeros((2, 3))), "velocities")
    check(lambda: w.add_plane((0, 0, 0), (0, 0, 0), mw), "normal")
    check(lambda: w.add_plane((0, 0, 0), (0, 0, 1), 5), "material")
    w.add_particles(sid, mp, [[0, 0, 0]])
    check(lambda: w.set_velocities([3], [[0, 0, 0]]), "ids")
    check(lambda: w.set_locks([-1], (True, False, False)), "ids")
    check(lambda: setattr(w, "ms_rule", "fancy"), "ms_rule")
    check(lambda: w.set_curvature("median", 1.0), "mode")
    check(lambda: w.set_curvature("mean", -1.0), "limit_factor")
    check(lambda: w.set_newton(0.0), "tolerance")
    check(lambda: w.set_newton(1e-10, 0), "max_iterations")
    check(lambda: w.run(-5), "n_steps")
    check(lambda: setattr(w, "dt", -1.0), "dt")


def test_non_finite_state_raises_instead_of_propagating():
    w = ds.World(dt=1.0)
    mp = w.add_material(density=1e-300, poisson=0.25, young=1e30)
    mw = w.add_material(density=1.0, poisson=0.25, young=1e30)
    w.set_pair(mp, mw, 0.5, 0.0)
    sid = w.add_shape(ds.Sphere(1.0))
    w.add_particles(sid, mp, [[0, 0, 0.5]])
    w.add_plane((0, 0, 0), (0, 0, 1), mw)
    # sqrt(density / shear modulus) underflows to 0: the warning says no step is stable,
    # not "use dt <= 0"
    with pytest.raises(ds.NumericalError), pytest.warns(ds.TimeStepWarning, match="no step"):
        w.step(50)


def test_messages_say_what_is_wrong_and_where(study_world):
    w, mp, _ = study_world()
    with pytest.raises(InvalidParameterError, match="no shape yet: World.add_shape adds one"):
        w.add_particles(0, mp, [[0, 0, 0]])  # the engine's "shape id in [0, 0)", said plainly
    sid = w.add_shape(ds.Sphere(1e-3))
    with pytest.raises(InvalidParameterError, match="has 1 shape \\(ids 0 to 0\\)"):
        w.add_particles(sid + 1, mp, [[0, 0, 0]])
    rows = [[0, 0, 0], [0, 0, 1e-2], [0, float("nan"), 2e-2], [float("inf"), 0, 0]]
    with pytest.raises(InvalidParameterError, match=r"positions\[2\] = \[0.0, nan, 0.02\]") as e:
        w.add_particles(sid, mp, rows)
    assert "row 2 of 4" in str(e.value) and "1 more rows" in str(e.value)
    w.add_particles(sid, mp, rows[:2])
    with pytest.raises(InvalidParameterError, match=r"velocities\[1\]") as e:
        w.set_velocities([0, 1], [[0, 0, 0], [0, 0, float("nan")]])
    assert e.value.parameter == "velocities"
    assert w.n_particles == 2


def test_the_parameter_survives_pickling():
    """Errors of cases run on worker processes come back pickled: the name comes with them."""
    e = pickle.loads(pickle.dumps(InvalidParameterError("a message", parameter="speed")))
    assert e.parameter == "speed" and str(e) == "a message"
    assert InvalidParameterError("dt = -1 is out of range: must be > 0").parameter == "dt"
    assert InvalidParameterError("nothing named here").parameter is None


def _engine_names_rows():
    """Whether the compiled extension has the row- and entry-naming messages of
    src/python (convert.rs, world.rs); an extension built before them does not."""
    w = ds.World(dt=1e-5)
    try:
        w.set_velocities([0], [[0.0, 0.0, 0.0]])
    except InvalidParameterError as e:
        return "entry 0" in str(e)
    return False


@pytest.mark.skipif(not _engine_names_rows(), reason="needs the extension rebuilt from src/python")
def test_engine_messages_name_the_entry_and_the_count(study_world):
    w, mp, _ = study_world()
    with pytest.raises(InvalidParameterError, match="this world has no particles yet") as e:
        w.set_locks([0], (True, False, False))
    assert "entry 0 is not a particle id" in str(e.value) and e.value.parameter == "ids"
    sid = w.add_shape(ds.Sphere(1e-3))
    w.add_particles(sid, mp, [[0, 0, 0]])
    with pytest.raises(InvalidParameterError, match=r"entry 1 .*1 particle\(s\), ids 0 to 0"):
        w.set_locks([0, 5], (True, False, False))
    with pytest.raises(InvalidParameterError, match="entry 1 is not a particle id"):
        w.remove_particles([0, 2])
    assert w.n_particles == 1
