"""ParaView output: files read back with meshio (the writer) and with a second reader (plain
xml.etree + base64/zlib decoding written from the VTK XML format description, and the vtk
package when it is installed)."""

import base64
import xml.etree.ElementTree as ET
import zlib

import meshio
import numpy as np
import pytest

import dem_shapes as ds
from dem_shapes.errors import InvalidParameterError
from dem_shapes.io import vtk as dvtk

VTK_TYPES = {"Float64": "<f8", "Float32": "<f4", "Int64": "<i8", "Int32": "<i4", "UInt8": "u1"}


def read_arrays(path):
    """name -> array of every DataArray of a .vtu, ascii or zlib-compressed binary."""
    root = ET.parse(path).getroot()
    header = {"UInt32": "<u4", "UInt64": "<u8"}[root.get("header_type", "UInt32")]
    hsize = np.dtype(header).itemsize
    out = {}
    for da in root.iter("DataArray"):
        dt = np.dtype(VTK_TYPES[da.get("type")])
        text = (da.text or "").strip()
        if da.get("format") == "ascii":
            a = np.array(text.split(), dtype=dt)
        else:
            assert root.get("compressor") == "vtkZLibDataCompressor"
            first = base64.b64decode(text[: 4 * -(-3 * hsize // 3)])  # enough for nblocks
            nblocks = int(np.frombuffer(first[:hsize], dtype=header)[0])
            hlen = 4 * -(-(3 + nblocks) * hsize // 3)  # base64 length of the header
            head = np.frombuffer(base64.b64decode(text[:hlen]), dtype=header)
            raw = base64.b64decode(text[hlen:])
            sizes = head[3 : 3 + nblocks]
            chunks, pos = [], 0
            for s in sizes:
                chunks.append(zlib.decompress(raw[pos : pos + int(s)]))
                pos += int(s)
            a = np.frombuffer(b"".join(chunks), dtype=dt)
        nc = int(da.get("NumberOfComponents", "1"))
        out[da.get("Name")] = a.reshape(-1, nc) if nc > 1 else a
    return out


def random_state(rng, n=7):
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return rng.uniform(size=(n, 3)), q, rng.normal(size=(n, 3)), rng.normal(size=(n, 3))


def test_rotation_matrices_are_rotations(rng):
    _, q, _, _ = random_state(rng, 20)
    r = ds.quaternions.matrices(q)
    np.testing.assert_allclose(
        r @ np.swapaxes(r, 1, 2), np.broadcast_to(np.eye(3), r.shape), atol=1e-14
    )
    np.testing.assert_allclose(np.linalg.det(r), 1.0)
    # 90 degrees about z maps x to y
    c = np.cos(np.pi / 4)
    np.testing.assert_allclose(
        ds.quaternions.matrices([[c, 0, 0, c]])[0] @ [1, 0, 0], [0, 1, 0], atol=1e-15
    )


def test_quaternion_product_rotation_and_angle_agree_with_scipy(rng):
    """The package's one quaternion helper against scipy's rotations (x, y, z, w order)."""
    from scipy.spatial.transform import Rotation

    quat = ds.quaternions
    _, a, _, _ = random_state(rng, 30)
    _, b, _, _ = random_state(rng, 30)
    v = rng.normal(size=(30, 3))

    def sp(q):
        return Rotation.from_quat(np.asarray(q)[..., [1, 2, 3, 0]])

    ab = quat.multiply(a, b)
    np.testing.assert_allclose(sp(ab).as_matrix(), (sp(a) * sp(b)).as_matrix(), atol=1e-12)
    np.testing.assert_allclose(quat.rotate(a, v), sp(a).apply(v), atol=1e-12)
    np.testing.assert_allclose(quat.rotate(quat.conjugate(a), quat.rotate(a, v)), v, atol=1e-12)
    np.testing.assert_allclose(quat.angle(ab), sp(ab).magnitude(), atol=1e-7)
    assert quat.angle([1.0, 0, 0, 0]) == 0.0
    with pytest.raises(InvalidParameterError) as e:
        quat.multiply(a[:, :3], b)
    assert e.value.parameter == "a"


@pytest.mark.parametrize("binary", [True, False])
def test_particles_round_trip(tmp_path, rng, binary):
    pos, q, v, w = random_state(rng)
    shapes = [ds.Sphere(1e-3), ds.Superquadric.cube(1e-3, 6), ds.MultiSphere.cube(2, 2e-3)]
    sid = np.array([0, 1, 2, 1, 1, 0, 2])
    mesh = dvtk.particles_mesh(pos, q, v, w, sid, shapes, point_data={"T": np.arange(7.0)})
    f = dvtk.write(tmp_path / "p.vtu", mesh, binary=binary)
    back = meshio.read(f)
    np.testing.assert_allclose(back.points, pos)
    np.testing.assert_allclose(back.point_data["velocity"], v)
    np.testing.assert_allclose(back.point_data["quaternion"], q)
    arr = read_arrays(f)  # the second reader
    np.testing.assert_allclose(arr["Points"], pos)
    np.testing.assert_allclose(arr["angular_velocity"], w)
    rot = arr["rotation"].reshape(-1, 3, 3)
    # the tensor maps the body x axis to the quaternion-rotated one: q (1,0,0) q*
    qw, qx, qy, qz = q.T
    xr = np.c_[1 - 2 * (qy**2 + qz**2), 2 * (qx * qy + qw * qz), 2 * (qx * qz - qw * qy)]
    np.testing.assert_allclose(rot[:, :, 0], xr, atol=1e-14)
    np.testing.assert_array_equal(arr["shape_id"], sid)
    np.testing.assert_array_equal(arr["kind"], [0, 1, 2, 1, 1, 0, 2])
    np.testing.assert_allclose(arr["blockiness"][1], [6, 6])
    np.testing.assert_allclose(arr["half_lengths"][1], [1e-3] * 3)
    np.testing.assert_allclose(arr["T"], np.arange(7.0))


@pytest.mark.parametrize("n", [2, 4, 8])
def test_superquadric_surface_lies_on_the_shape_and_has_its_volume(n):
    sq = ds.Superquadric((1.0, 0.7, 0.5), (n, n))
    v, t = dvtk.superquadric_surface(sq.half_lengths, sq.blockiness, resolution=48)
    # every vertex on the surface (the engine's shape function, an independent evaluation)
    assert np.max(np.abs(sq.shape_function(v))) < 1e-9
    # closed and outward: the divergence-theorem volume approaches the Beta-function volume
    vol = np.einsum("ij,ij->i", v[t[:, 0]], np.cross(v[t[:, 1]], v[t[:, 2]])).sum() / 6
    assert vol == pytest.approx(sq.volume, rel={2: 2e-3, 4: 1e-2, 8: 3e-2}[n])
    edges = np.sort(np.r_[t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]], axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    assert np.all(counts == 2)  # watertight: every edge shared by two triangles


def test_surfaces_mesh_places_and_rotates(tmp_path, rng):
    shapes = [ds.Superquadric((2e-3, 1e-3, 1e-3), (4, 4)), ds.MultiSphere.cube(2, 2e-3)]
    c = np.cos(np.pi / 4)
    pos = np.array([[0.0, 0, 0], [0.01, 0, 0], [0, 0.01, 0]])
    q = np.array([[c, 0, 0, c], [1, 0, 0, 0], [1, 0, 0, 0]])  # first turned 90 deg about z
    m = dvtk.surfaces_mesh(pos, q, [0, 1, 0], shapes, resolution=8)
    back = meshio.read(dvtk.write(tmp_path / "s.vtu", m))
    pid = back.cell_data["id"][0]
    tri = back.cells_dict["triangle"]
    p0 = back.points[np.unique(tri[pid == 0])]
    # the long axis (2 mm) of particle 0 now lies along y
    np.testing.assert_allclose(np.ptp(p0, axis=0), [2e-3, 4e-3, 2e-3], rtol=1e-12)
    p1 = back.points[np.unique(tri[pid == 1])]  # 8 sub-spheres of radius 0.5 mm in a 2 mm cube
    np.testing.assert_allclose(p1.min(0), [0.01 - 1e-3, -1e-3, -1e-3], atol=1e-12)
    assert np.sum(pid == 1) == 8 * np.sum(pid == 2)


def test_contacts_and_walls_round_trip(tmp_path):
    pos = np.array([[0.0, 0, 0], [1.0, 0, 0], [0, 1.0, 0]])
    c = {
        "i": np.array([0, 1, 2]),
        "j": np.array([1, -1, -1]),
        "wall": np.array([-1, 0, 3]),
        "point": np.array([[0.5, 0, 0], [1, 0, -0.5], [0, 1, -0.5]]),
        "normal": np.array([[1.0, 0, 0], [0, 0, -1], [0, 0, -1]]),
        "force": np.array([[-3.0, 4, 0], [0, 0, 2], [0, 1, 5]]),
        "overlap": np.array([1e-4, 2e-4, 3e-4]),
    }
    f = dvtk.write(tmp_path / "c.vtu", dvtk.contacts_mesh(pos, c), binary=False)
    back = meshio.read(f)
    lines = back.cells_dict["line"]
    # a wall contact's line ends at its contact point
    np.testing.assert_allclose(back.points[lines[:, 1]], [[1, 0, 0], [1, 0, -0.5], [0, 1, -0.5]])
    arr = read_arrays(f)
    np.testing.assert_allclose(arr["force_magnitude"], [5, 2, np.sqrt(26)])
    np.testing.assert_allclose(arr["normal_force"], [3, 2, 5])
    np.testing.assert_array_equal(arr["wall"], [-1, 0, 3])
    np.testing.assert_array_equal(arr["connectivity"], lines.ravel())
    v = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0.0]])
    t = np.array([[0, 1, 2], [0, 2, 3]])
    fw = dvtk.write(tmp_path / "w.vtu", dvtk.walls_mesh(v, t, {"wall": [0, 0]}))
    np.testing.assert_array_equal(meshio.read(fw).cells_dict["triangle"], t)
    np.testing.assert_array_equal(read_arrays(fw)["connectivity"], t.ravel())


def test_empty_contacts_frame_reads_back_with_meshio_and_vtk(tmp_path):
    """A frame without contacts (a bed before anything touches) is readable by both readers: one
    zero-length placeholder line (placeholder 1, zero force), the frame's arrays all there."""
    vtk = pytest.importorskip("vtk")
    from vtk.util.numpy_support import vtk_to_numpy

    none = {"i": [], "j": [], "force": np.zeros((0, 3)), "normal": np.zeros((0, 3))}
    none["overlap"] = np.zeros(0)
    full = {"i": [0], "j": [1], "force": [[1.0, 0, 0]], "normal": [[1.0, 0, 0]], "overlap": [1e-6]}
    pos = np.array([[0.0, 0, 0], [1, 0, 0]])
    empty = dvtk.write(tmp_path / "c0.vtu", dvtk.contacts_mesh(pos, none))
    one = dvtk.write(tmp_path / "c1.vtu", dvtk.contacts_mesh(pos, full))
    back = meshio.read(empty)
    np.testing.assert_array_equal(back.points, pos)
    np.testing.assert_array_equal(back.cells_dict["line"], [[0, 0]])
    assert back.cell_data["placeholder"][0].tolist() == [1]
    assert back.cell_data["force_magnitude"][0].tolist() == [0.0]
    assert set(back.cell_data) == set(meshio.read(one).cell_data)  # the same arrays as a frame
    assert meshio.read(one).cell_data["placeholder"][0].tolist() == [0]
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(str(empty))
    r.Update()
    out = r.GetOutput()
    assert out.GetNumberOfPoints() == 2 and out.GetNumberOfCells() == 1
    assert vtk_to_numpy(out.GetCellData().GetArray("placeholder")).tolist() == [1]
    # no particles at all: still a point to hang the placeholder on
    nobody = dvtk.write(tmp_path / "c2.vtu", dvtk.contacts_mesh(np.zeros((0, 3)), none))
    assert meshio.read(nobody).points.shape == (1, 3)


def test_series_writer_pvd(tmp_path, rng):
    sw = dvtk.SeriesWriter(tmp_path / "out", "silo")
    for k in range(3):
        pos, q, v, _ = random_state(rng)
        sw.add(0.01 * k, "particles", dvtk.particles_mesh(pos, q, v))
    root = ET.parse(sw.pvd("particles")).getroot()
    ds_ = root.find("Collection").findall("DataSet")
    assert [float(d.get("timestep")) for d in ds_] == [0.0, 0.01, 0.02]
    for d in ds_:
        f = tmp_path / "out" / d.get("file")
        assert meshio.read(f).points.shape == (7, 3)
    with pytest.raises(InvalidParameterError, match="after the last frame"):
        sw.add(0.01, "particles", dvtk.particles_mesh(pos))


def test_second_reader_vtk_package(tmp_path, rng):
    vtk = pytest.importorskip("vtk")  # optional: ~140 MB wheel, not in the dev extra
    from vtk.util.numpy_support import vtk_to_numpy

    pos, q, v, w = random_state(rng)
    f = dvtk.write(tmp_path / "p.vtu", dvtk.particles_mesh(pos, q, v, w))
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(str(f))
    r.Update()
    out = r.GetOutput()
    np.testing.assert_allclose(vtk_to_numpy(out.GetPoints().GetData()), pos)
    np.testing.assert_allclose(vtk_to_numpy(out.GetPointData().GetArray("velocity")), v)
    rot = out.GetPointData().GetArray("rotation")
    assert rot.GetNumberOfComponents() == 9
    np.testing.assert_allclose(vtk_to_numpy(rot).reshape(-1, 3, 3), ds.quaternions.matrices(q))


def test_bad_input(tmp_path):
    with pytest.raises(InvalidParameterError, match="vtu"):
        dvtk.write(tmp_path / "x.vtk", dvtk.particles_mesh(np.zeros((1, 3))))
    with pytest.raises(InvalidParameterError, match="contacts"):
        dvtk.contacts_mesh(np.zeros((2, 3)), {"i": [0], "j": [5], "force": np.zeros((1, 3))})
    with pytest.raises(InvalidParameterError, match="blockiness"):
        dvtk.superquadric_surface([1, 1, 1], [1, 2])
