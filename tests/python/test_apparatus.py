"""Apparatus from Python: box, cylinder, cone and mesh walls, STL, wall motion, servo, switching."""

import numpy as np
import pytest

import dem_shapes as ds
from dem_shapes.errors import InvalidParameterError, UnknownIndexError


def floor_mesh(n=3, half=3e-3):
    xs = np.linspace(-half, half, n + 1)
    v = np.array([[x, y, 0.0] for y in xs for x in xs])
    t = []
    for j in range(n):
        for i in range(n):
            a, b = j * (n + 1) + i, j * (n + 1) + i + 1
            c, d = b + n + 1, a + n + 1
            t += [[a, b, c], [a, c, d]]
    return v, np.array(t)


def resting_force(study_world, add_floor, xy=(0.0, 0.0)):
    w, mp, mw = study_world()
    s = w.add_shape(ds.Superquadric.cube(1e-3, 6))
    w.add_particles(s, mp, [[xy[0], xy[1], 1e-3 - 4e-6]], velocities=[[0.01, 0.0, -0.01]])
    add_floor(w, mw)
    w.step(3)
    return w.forces[0], w.wall_forces[0]


def test_mesh_floor_gives_the_plane_force_on_a_vertex_and_an_edge(study_world):
    v, t = floor_mesh()
    for xy in [(0.0, 0.0), (1e-3, 0.3e-3), (0.2e-3, 0.2e-3)]:  # vertex, grid edge, diagonal
        fp, wp = resting_force(study_world, lambda w, m: w.add_plane((0, 0, 0), (0, 0, 1), m), xy)
        fm, wm = resting_force(study_world, lambda w, m: w.add_mesh(v, t, m), xy)
        np.testing.assert_allclose(fm, fp, rtol=1e-9, atol=1e-9 * np.linalg.norm(fp))
        np.testing.assert_allclose(wm, -fp, rtol=1e-9, atol=1e-9 * np.linalg.norm(fp))


def test_ascii_stl_file_equals_the_array_mesh(study_world, tmp_path):
    v, t = floor_mesh()
    lines = ["solid floor"]
    for tri in t:
        lines += ["facet normal 0 0 1", " outer loop"]
        lines += [f"  vertex {x:.9e} {y:.9e} {z:.9e}" for x, y, z in v[tri] * 1e3]
        lines += [" endloop", "endfacet"]
    lines.append("endsolid floor")
    path = tmp_path / "floor.stl"
    path.write_text("\n".join(lines) + "\n")
    f_arr, _ = resting_force(study_world, lambda w, m: w.add_mesh(v, t, m))
    f_stl, _ = resting_force(study_world, lambda w, m: w.add_mesh_stl(str(path), m, scale=1e-3))
    np.testing.assert_allclose(f_stl, f_arr, rtol=1e-6)  # STL stores float32 vertices
    with pytest.raises(InvalidParameterError, match="path"):
        study_world()[0].add_mesh_stl(str(tmp_path / "none.stl"), 1)


def test_sphere_in_a_cylinder_and_a_funnel(study_world):
    w, mp, mw = study_world()
    s = w.add_shape(ds.Sphere(1e-3))
    r_c, d = 5e-3, 3e-6
    w.add_particles(s, mp, [[r_c - 1e-3 + d, 0.0, 4e-3]])
    w.add_cylinder((0, 0, 0), (0, 0, 1), r_c, 10e-3, mw, closed_bottom=True)
    w.compute_forces()
    c = w.contacts()
    assert c["wall"].tolist() == [0]
    assert c["overlap"][0] == pytest.approx(d, rel=1e-9)
    np.testing.assert_allclose(c["normal"][0], [1, 0, 0], atol=1e-12)
    assert w.forces[0, 0] < 0
    w2, mp2, mw2 = study_world()
    s2 = w2.add_shape(ds.Sphere(1e-3))
    w2.add_particles(s2, mp2, [[0.1e-3, 0.0, 0.3e-3]])
    w2.add_cone((0, 0, 0), (0, 0, 1), 1e-3, 6e-3, 5e-3, mw2)
    w2.compute_forces()
    # A 1 mm sphere in the 1 mm orifice of a 45° funnel rests on the rim: one contact, on the
    # rim point nearest the centre, overlap r − distance to it.
    c2 = w2.contacts()
    assert c2["wall"].size == 1
    rim = np.array([1e-3, 0.0, 0.0])
    dist = np.linalg.norm(rim - [0.1e-3, 0.0, 0.3e-3])
    assert c2["overlap"][0] == pytest.approx(1e-3 - dist, rel=1e-9)
    np.testing.assert_allclose(c2["normal"][0], (rim - [0.1e-3, 0, 0.3e-3]) / dist, atol=1e-9)


def test_box_walls_and_errors(study_world):
    w, mp, mw = study_world()
    s = w.add_shape(ds.Sphere(1e-3))
    w.add_particles(s, mp, [[1e-3 - 2e-6, 1e-3 - 2e-6, 1e-3 - 2e-6]])
    w.add_box((0, 0, 0), (10e-3, 10e-3, 10e-3), mw)
    w.compute_forces()
    assert w.contacts()["wall"].size == 3
    np.testing.assert_allclose(w.forces[0] / w.forces[0, 0], [1, 1, 1], rtol=1e-12)
    with pytest.raises(InvalidParameterError, match=r"hi\[2\]"):
        w.add_box((0, 0, 0), (1, 1, 0), mw)
    with pytest.raises(InvalidParameterError, match="axis"):
        w.add_cylinder((0, 0, 0), (0, 0, 0), 1.0, 1.0, mw)
    with pytest.raises(InvalidParameterError, match="triangles"):
        w.add_mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 5]], mw)
    with pytest.raises(UnknownIndexError):
        w.set_wall_motion(7, velocity=(1, 0, 0))
    with pytest.raises(InvalidParameterError, match="target_force"):
        w.set_wall_servo(0, (0, 0, -1), kp=0.1, v_max=0.01)
    with pytest.raises(InvalidParameterError, match=r"table\[1\].time"):
        w.set_wall_motion(0, table=[[0, 0, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0, 0]])


def test_wall_motion_table_and_rotation_from_python(study_world):
    w, mp, mw = study_world(dt=1e-4)
    a = w.add_plane((0, 0, 0), (0, 0, 1), mw)
    b = w.add_box((1, 0, 0), (2, 1, 1), mw, inside=False)
    w.set_wall_motion(a, table=[[0.0, 0, 0, 0, 0, 0, 0], [0.01, 0, 0, 1.0, 0, 0, 0]])
    w.set_wall_motion(b, angular_velocity=(0, 0, np.pi), axis_point=(0, 0.5, 0))
    w.step(200)  # t = 0.02: ramp (area 0.005) then 0.01 s at 1 m/s
    assert w.wall_positions[a, 2] == pytest.approx(0.015, rel=1e-9)
    np.testing.assert_allclose(
        w.wall_positions[b],
        [1.5 * np.cos(0.02 * np.pi), 0.5 + 1.5 * np.sin(0.02 * np.pi), 0.5],
        rtol=1e-12,
    )
    np.testing.assert_allclose(w.wall_velocities[a], [0, 0, 1.0])


def test_servo_and_switching_from_python(study_world):
    w, mp, mw = study_world(dt=1e-5, gravity=(0, 0, -9.81))
    s = w.add_shape(ds.Sphere(1e-3))
    w.add_particles(s, mp, [[0, 0, 1e-3]])
    floor = w.add_plane((0, 0, 0), (0, 0, 1), mw)
    lid = w.add_plane((0, 0, 2.01e-3), (0, 0, -1), mw)
    w.set_wall_servo(lid, (0, 0, -1), kp=5.0, v_max=0.02, ki=50.0, target_stress=1e3, area=1e-6)
    w.run(4000)
    st = w.wall_servo_state(lid)
    assert st is not None and st["target_force"] == pytest.approx(1e-3)
    # Lid load holds 1 mN; the floor carries it plus the sphere's weight.
    assert st["load"] == pytest.approx(1e-3, rel=0.02)
    assert -w.wall_forces[floor, 2] == pytest.approx(1e-3 + w.masses[0] * 9.81, rel=0.02)
    assert w.wall_servo_state(floor) is None
    w.remove_wall_servo(lid)
    w.set_wall_active(floor, False, time=w.time + 1e-4)
    w.set_wall_active(lid, False)
    assert w.wall_active == [True, False]
    w.run(2000)
    assert w.wall_active == [False, False]
    assert w.velocities[0, 2] < -0.1
