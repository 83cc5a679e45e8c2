"""Bad input raises a ValueError (an InvalidParameterError) that names the parameter."""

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


def test_shape_parameters():
    check(lambda: ds.Sphere(-1.0), "radius")
    check(lambda: ds.Sphere(float("nan")), "radius")
    check(lambda: ds.Superquadric((1, 0, 1), (4, 4)), "half_lengths[1]")
    check(lambda: ds.Superquadric((1, 1, 1), (1.5, 4)), "n1")
    check(lambda: ds.Superquadric((1, 1, 1), (4, 80)), "n2")
    check(lambda: ds.Superquadric.cube(1, 1.0), "n1")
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
