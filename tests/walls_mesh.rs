//! Triangle-mesh walls against the analytic plane: same contact, including at edges and
//! vertices; no force doubling or spike at seams; STL loading.

mod common;
use common::*;
use dem_shapes::apparatus::{MeshWall, Wall};
use dem_shapes::contact::SqPose;
use dem_shapes::contact::SupportGauge;
use dem_shapes::math::{Quat, Vec3};
use dem_shapes::shape::{MultiSphere, Shape, Sphere, Superquadric};
use dem_shapes::world::World;

fn rot(axis: Vec3, angle: f64) -> Quat {
    Quat::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle)
}

/// The square [−L, L]² at height z, cut into an n × n grid of cells, each split on a diagonal
/// (alternating direction, so vertices join 4, 6 or 8 triangles).
fn grid_floor(l: f64, n: usize, z: f64) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let h = 2.0 * l / n as f64;
    let mut v = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            v.push(Vec3::new(-l + h * i as f64, -l + h * j as f64, z));
        }
    }
    let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    let mut t = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            if (i + j) % 2 == 0 {
                t.push([a, b, c]);
                t.push([a, c, d]);
            } else {
                t.push([a, b, d]);
                t.push([b, c, d]);
            }
        }
    }
    (v, t)
}

/// Force and torque on particle 0 over a few steps, on a plane or on the mesh floor.
fn history(shape: Shape, q: Quat, pos: Vec3, mesh: bool) -> (Vec<(Vec3, Vec3)>, usize) {
    let mut w = study_world(2e-6, Vec3::new(0.0, 0.0, -9.81), 0.5, 0.45, 0.15, 0.56);
    add(&mut w, shape, pos, q, Vec3::new(0.02, -0.01, -0.01));
    w.particles.omega[0] = Vec3::new(2.0, -1.0, 3.0);
    if mesh {
        let (v, t) = grid_floor(4e-3, 4, 0.0);
        w.add_wall(Wall::mesh(MeshWall::new(v, t).unwrap(), 1))
            .unwrap();
    } else {
        floor(&mut w);
    }
    let mut out = Vec::new();
    let mut max_contacts = 0;
    w.compute_forces().unwrap();
    for _ in 0..20 {
        out.push((w.particles.force[0], w.particles.torque[0]));
        max_contacts = max_contacts.max(w.contacts.len());
        w.step(1).unwrap();
    }
    (out, max_contacts)
}

fn assert_same(shape: impl Fn() -> Shape, q: Quat, pos: Vec3, what: &str) {
    let (plane, n_plane) = history(shape(), q, pos, false);
    let (mesh, n_mesh) = history(shape(), q, pos, true);
    assert_eq!(n_mesh, n_plane, "{what}: contact count mesh vs plane");
    let scale = plane[0].0.norm();
    assert!(scale > 1e-4, "{what}: no contact force ({scale})");
    for (k, ((fp, tp), (fm, tm))) in plane.iter().zip(&mesh).enumerate() {
        assert!(
            (fp - fm).norm() <= 1e-9 * fp.norm(),
            "{what} step {k}: force {fm:?} vs plane {fp:?}"
        );
        assert!(
            (tp - tm).norm() <= 1e-9 * fp.norm() * 1e-3 + 1e-9 * tp.norm(),
            "{what} step {k}: torque {tm:?} vs plane {tp:?}"
        );
    }
}

/// Centre that puts the particle's lowest point (support in −z) over (x, y), 5 µm deep.
fn centre_over(sq: &Superquadric, q: &Quat, x: f64, y: f64) -> Vec3 {
    let pose = SqPose {
        shape: sq,
        pos: Vec3::zeros(),
        rot: *q.to_rotation_matrix().matrix(),
    };
    let s = pose.support(&(-Vec3::z()));
    Vec3::new(x - s.x, y - s.y, -s.z - 5e-6)
}

#[test]
fn sphere_on_mesh_floor_equals_plane_on_face_edge_and_vertex() {
    let sp = || Shape::Sphere(Sphere::new(1e-3).unwrap());
    // Grid spacing 2 mm: (0.3, 0.7) mm is inside a triangle, (1, 0.4) on a grid edge,
    // (0.5, 0.5) on a diagonal, (0, 0) a vertex of 8 triangles, (2, 0) one of 4 or 6.
    for (x, y, what) in [
        (0.3e-3, 0.7e-3, "face"),
        (1e-3, 0.4e-3, "grid edge"),
        (0.5e-3, 0.5e-3, "diagonal"),
        (0.0, 0.0, "vertex"),
        (2e-3, 0.0, "vertex 2"),
    ] {
        assert_same(sp, Quat::identity(), Vec3::new(x, y, 1e-3 - 5e-6), what);
    }
}

#[test]
fn sq_on_mesh_floor_equals_plane_on_face_edge_and_vertex() {
    for (n, q) in [
        (4.0, rot(Vec3::new(1.0, 2.0, 0.5), 0.5)),
        (8.0, rot(Vec3::new(-0.3, 1.0, 0.2), 0.3)),
        (2.0, Quat::identity()),
    ] {
        let sq = Superquadric::cube(1e-3, n).unwrap();
        for (x, y, what) in [
            (0.3e-3, 0.7e-3, "face"),
            (1e-3, 0.4e-3, "grid edge"),
            (0.5e-3, 0.5e-3, "diagonal"),
            (0.0, 0.0, "vertex"),
        ] {
            let pos = centre_over(&sq, &q, x, y);
            let s = sq.clone();
            assert_same(
                move || Shape::Superquadric(s.clone()),
                q,
                pos,
                &format!("SQ(N{n}) {what}"),
            );
        }
    }
}

#[test]
fn ms_on_mesh_floor_equals_plane() {
    let ms = || Shape::MultiSphere(MultiSphere::cube(2, 2e-3, false).unwrap());
    // Sub-sphere centres at ±0.5 mm: with the cluster centred at (0.5, 0.5) mm sub-spheres sit
    // on a vertex, on a grid edge and on a diagonal.
    let q = Quat::identity();
    assert_same(ms, q, Vec3::new(0.5e-3, 0.5e-3, 1e-3 - 5e-6), "MS(8)");
}

/// A particle held at constant depth (locked translation, prescribed velocity) sliding with
/// friction across the mesh: force magnitude over time.
fn slide(shape: Shape, q: Quat, z: f64, n_cells: usize) -> Vec<Vec3> {
    let mut w = study_world(2e-6, Vec3::zeros(), 0.5, 0.45, 0.15, 0.56);
    // Slow enough that the tangential spring takes ~50 steps to reach the Coulomb cap, so a
    // contact that lost its history at a seam would show as a dip.
    let i = add(
        &mut w,
        shape,
        Vec3::new(-0.21e-3, 0.037e-3, z),
        q,
        Vec3::new(0.05, 0.0, 0.0),
    );
    w.particles.locks[i] =
        dem_shapes::dynamics::DofLocks(0b111 | dem_shapes::dynamics::DofLocks::ROT);
    let (v, t) = grid_floor(4e-3, n_cells, 0.0);
    w.add_wall(Wall::mesh(MeshWall::new(v, t).unwrap(), 1))
        .unwrap();
    let mut f = Vec::new();
    // 0.4 mm at 0.05 m/s: crosses grid lines and diagonals (cells 8/n mm).
    for _ in 0..4000 {
        w.step(1).unwrap();
        f.push(w.particles.force[0]);
    }
    f
}

fn assert_smooth(f: &[Vec3], what: &str) {
    let tail = &f[200..]; // after the tangential spring has reached the Coulomb cap
    let mags: Vec<f64> = tail.iter().map(|v| v.norm()).collect();
    let mean = mags.iter().sum::<f64>() / mags.len() as f64;
    let worst = mags.iter().map(|m| (m - mean).abs()).fold(0.0, f64::max);
    assert!(mean > 1e-3, "{what}: no force");
    assert!(
        worst <= 0.01 * mean,
        "{what}: force spike {worst:.3e} vs mean {mean:.3e}"
    );
}

#[test]
fn sliding_over_mesh_seams_has_no_force_spike() {
    let z = 1e-3 - 5e-6;
    assert_smooth(
        &slide(
            Shape::Sphere(Sphere::new(1e-3).unwrap()),
            Quat::identity(),
            z,
            40,
        ),
        "sphere",
    );
    let sq = Superquadric::cube(1e-3, 6.0).unwrap();
    let q = rot(Vec3::new(0.2, 1.0, 0.4), 0.35);
    let c = centre_over(&sq, &q, 0.0, 0.0);
    assert_smooth(&slide(Shape::Superquadric(sq), q, c.z, 40), "SQ(N6)");
}

fn write_stl_files(v: &[Vec3], t: &[[u32; 3]], dir: &std::path::Path) -> (String, String) {
    let tris: Vec<stl_io::Triangle> = t
        .iter()
        .map(|f| {
            let p = f.map(|i| v[i as usize]);
            let n = (p[1] - p[0]).cross(&(p[2] - p[0])).normalize();
            stl_io::Triangle {
                normal: stl_io::Vector::new([n.x as f32, n.y as f32, n.z as f32]),
                vertices: p.map(|x| stl_io::Vector::new([x.x as f32, x.y as f32, x.z as f32])),
            }
        })
        .collect();
    let bin = dir.join("floor_bin.stl");
    let mut f = std::fs::File::create(&bin).unwrap();
    stl_io::write_stl(&mut f, tris.iter()).unwrap();
    // ASCII by hand (the format is plain text).
    let asc = dir.join("floor_ascii.stl");
    let mut s = String::from("solid floor\n");
    for tr in &tris {
        s += &format!(
            "facet normal {} {} {}\n outer loop\n",
            tr.normal[0], tr.normal[1], tr.normal[2]
        );
        for p in &tr.vertices {
            s += &format!("  vertex {:e} {:e} {:e}\n", p[0], p[1], p[2]);
        }
        s += " endloop\nendfacet\n";
    }
    s += "endsolid floor\n";
    std::fs::write(&asc, s).unwrap();
    (bin.to_string_lossy().into(), asc.to_string_lossy().into())
}

#[test]
fn stl_binary_and_ascii_load_the_same_mesh_and_give_the_plane_force() {
    let dir = std::env::temp_dir().join(format!("dem_stl_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // Unit-scale grid (exact in f32), scaled to mm on load and shifted down by 1 mm.
    let (v, t) = grid_floor(4.0, 4, 0.0);
    let (bin, asc) = write_stl_files(&v, &t, &dir);
    let a = MeshWall::from_stl(&bin, 1e-3, Vec3::new(0.0, 0.0, -1e-3)).unwrap();
    let b = MeshWall::from_stl(&asc, 1e-3, Vec3::new(0.0, 0.0, -1e-3)).unwrap();
    assert_eq!(a.mesh.num_triangles(), 32);
    assert_eq!(
        a.mesh.vertices().len(),
        25,
        "duplicate STL vertices are merged"
    );
    assert_eq!(a.mesh.vertices(), b.mesh.vertices());
    assert_eq!(a.mesh.indices(), b.mesh.indices());
    assert!(a.patch.iter().all(|&p| p == 0), "a flat grid is one patch");
    let force = |wall: Wall| {
        let mut w: World = study_world(2e-6, Vec3::zeros(), 0.5, 0.45, 0.15, 0.56);
        add(
            &mut w,
            Shape::Sphere(Sphere::new(1e-3).unwrap()),
            Vec3::new(0.0, 0.0, -1e-5),
            Quat::identity(),
            Vec3::zeros(),
        );
        w.add_wall(wall).unwrap();
        w.compute_forces().unwrap();
        w.particles.force[0]
    };
    let fm = force(Wall::mesh(a, 1));
    let fp = force(Wall::plane(Vec3::new(0.0, 0.0, -1e-3), Vec3::z(), 1));
    assert!((fm - fp).norm() <= 1e-9 * fp.norm(), "{fm:?} vs {fp:?}");
    assert!(MeshWall::from_stl(
        dir.join("missing.stl").to_str().unwrap(),
        1.0,
        Vec3::zeros()
    )
    .is_err());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn ridge_edge_gives_one_contact_and_v_groove_two() {
    // Roof ridge along y at x = 0 (faces sloping down at 30°), and the same flipped (a groove).
    for (groove, want) in [(false, 1usize), (true, 2usize)] {
        let s = if groove { 1.0 } else { -1.0 };
        let tan = (30f64).to_radians().tan();
        let l = 3e-3;
        let v = vec![
            Vec3::new(-l, -l, s * l * tan),
            Vec3::new(0.0, -l, 0.0),
            Vec3::new(0.0, l, 0.0),
            Vec3::new(-l, l, s * l * tan),
            Vec3::new(l, -l, s * l * tan),
            Vec3::new(l, l, s * l * tan),
        ];
        let t = vec![[0, 1, 2], [0, 2, 3], [1, 4, 5], [1, 5, 2]];
        let mut w = study_world(2e-6, Vec3::zeros(), 0.5, 0.45, 0.15, 0.56);
        let r = 1e-3;
        // Ridge: sphere on top of the edge; groove: sphere resting in it touching both faces.
        let z = if groove {
            r / (60f64).to_radians().sin() - 5e-6
        } else {
            r - 5e-6
        };
        add(
            &mut w,
            Shape::Sphere(Sphere::new(r).unwrap()),
            Vec3::new(0.0, 0.1e-3, z),
            Quat::identity(),
            Vec3::zeros(),
        );
        w.add_wall(Wall::mesh(MeshWall::new(v, t).unwrap(), 1))
            .unwrap();
        w.compute_forces().unwrap();
        assert_eq!(w.contacts.len(), want, "groove = {groove}");
        // Independent reference: the sphere against the edge line (ridge) or both face planes.
        let p = *w.materials.params(0, 1);
        let f = w.particles.force[0];
        if groove {
            // Overlap with each 30°-inclined face: r − z cos 30°.
            let d = r - z * (30f64).to_radians().cos();
            let one = 4.0 / 3.0 * p.y_eff * r.sqrt() * d.powf(1.5);
            let fz = 2.0 * one * (30f64).to_radians().cos();
            assert!((f.z - fz).abs() < 1e-9 * fz, "{} vs {fz}", f.z);
        } else {
            let d = 5e-6f64;
            let one = 4.0 / 3.0 * p.y_eff * r.sqrt() * d.powf(1.5);
            assert!((f.z - one).abs() < 1e-9 * one, "{} vs {one}", f.z);
        }
    }
}
