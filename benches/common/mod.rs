//! The cost bed of `dem-shapes bench cost`, built natively for the criterion benches.
#![allow(dead_code)]

use dem_shapes::apparatus::Wall;
use dem_shapes::material::{Material, PairSpec};
use dem_shapes::math::{Quat, Vec3};
use dem_shapes::shape::{MultiSphere, Shape, Sphere, Superquadric};
use dem_shapes::world::World;

pub fn shape(label: &str) -> Shape {
    let r = 1e-3;
    match label {
        "sphere" => {
            Shape::Sphere(Sphere::new(2e-3 * (3.0 / (4.0 * std::f64::consts::PI)).cbrt()).unwrap())
        }
        l if l.starts_with("SQ(N") => {
            let n: f64 = l[4..l.len() - 1].parse().unwrap();
            Shape::Superquadric(Superquadric::cube(r, n).unwrap())
        }
        l if l.starts_with("MS(") => {
            let n: usize = l[3..l.len() - 1].parse().unwrap();
            let k = (n as f64).cbrt().round() as usize;
            Shape::MultiSphere(MultiSphere::cube(k, 2.0 * r, false).unwrap())
        }
        _ => panic!("unknown label {label}"),
    }
}

/// nx × ny × nz lattice of spacing 2.08 bounding radii, jitter ±0.035, random orientations
/// (a fixed LCG, seeded), five plane walls, the cost study's materials.
pub fn bed(label: &str, dims: (usize, usize, usize)) -> World {
    let sh = shape(label);
    let rb = sh.bounding_radius();
    let s = 2.08 * rb;
    let mut w = World::new(2e-6, Vec3::new(0.0, 0.0, -9.81)).unwrap();
    let mp = w.add_material(Material::new(4100.0, 2.5e7, 0.25).unwrap());
    let mw = w.add_material(Material::new(4100.0, 2.5e10, 0.25).unwrap());
    let spec = PairSpec::new(0.5, 0.5).unwrap();
    w.set_pair(mp, mp, spec).unwrap();
    w.set_pair(mp, mw, spec).unwrap();
    let sid = w.add_shape(sh);
    let mut state = 12345u64;
    let mut rnd = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for i in 0..dims.0 {
        for j in 0..dims.1 {
            for k in 0..dims.2 {
                let jit = Vec3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5) * (0.07 * rb);
                let p = Vec3::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5) * s + jit;
                let q = Quat::from_quaternion(nalgebra::Quaternion::new(
                    rnd() - 0.5,
                    rnd() - 0.5,
                    rnd() - 0.5,
                    rnd() - 0.5,
                ));
                w.add_particle(sid, mp, p, q, Vec3::zeros(), Vec3::zeros())
                    .unwrap();
            }
        }
    }
    let side = dims.0.max(dims.1) as f64 * s;
    w.add_wall(Wall::plane(Vec3::zeros(), Vec3::z(), mw as u32))
        .unwrap();
    w.add_wall(Wall::plane(Vec3::zeros(), Vec3::x(), mw as u32))
        .unwrap();
    w.add_wall(Wall::plane(Vec3::zeros(), Vec3::y(), mw as u32))
        .unwrap();
    w.add_wall(Wall::plane(
        Vec3::new(side, side, 0.0),
        -Vec3::x(),
        mw as u32,
    ))
    .unwrap();
    w.add_wall(Wall::plane(
        Vec3::new(side, side, 0.0),
        -Vec3::y(),
        mw as u32,
    ))
    .unwrap();
    w
}

/// Settling steps before timing (DEM_BENCH_SETTLE, default 30 000: the cost bed's settle).
pub fn settle_steps() -> u64 {
    std::env::var("DEM_BENCH_SETTLE")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(30_000)
}

/// Bump when `bed` or the engine's physics change, so that `settled_bed` settles afresh instead
/// of loading a bed an older build settled.
pub const BED_VERSION: u32 = 1;

/// The bed of `label` settled `settle_steps()` steps. Settling takes minutes per shape, so the
/// settled bed is kept as an engine checkpoint under `target/bench_beds/` (DEM_BENCH_BEDS
/// overrides the folder) and loaded by later runs; a file that no longer loads (format change)
/// is settled again.
pub fn settled_bed(label: &str, dims: (usize, usize, usize)) -> World {
    let steps = settle_steps();
    let dir = std::env::var_os("DEM_BENCH_BEDS")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| {
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/bench_beds")
        });
    let name: String = label
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    let path = dir.join(format!(
        "{name}_{}x{}x{}_{steps}_v{BED_VERSION}.ckpt",
        dims.0, dims.1, dims.2
    ));
    if let Ok(w) = World::load_checkpoint(&path) {
        return w;
    }
    let mut w = bed(label, dims);
    w.step(steps).unwrap();
    if std::fs::create_dir_all(&dir).is_ok() {
        let _ = w.save_checkpoint(&path);
    }
    w
}

/// The settled `base` (a `bed(label, base_dims)` world, particles in their lattice order) laid
/// k × k times side by side in x and y in one box k times as wide: the same depth, packing and
/// contacts per particle at k² times the count. Step costs of different sizes then compare the
/// engine, not two beds (a deeper bed is denser, with more contacts per particle). Velocities and
/// spins are copied, contact history is not (the tangential springs start again from zero).
pub fn tiled(label: &str, base: &World, base_dims: (usize, usize, usize), k: usize) -> World {
    let (nx, ny, nz) = base_dims;
    assert_eq!(base.particles.len(), nx * ny * nz, "base holds another bed");
    let mut w = bed(label, (nx * k, ny * k, nz));
    let side = nx.max(ny) as f64 * 2.08 * shape(label).bounding_radius();
    let (bp, p) = (&base.particles, &mut w.particles);
    for a in 0..k {
        for b in 0..k {
            let shift = Vec3::new(a as f64 * side, b as f64 * side, 0.0);
            for i in 0..nx {
                for j in 0..ny {
                    for l in 0..nz {
                        let m = (i * ny + j) * nz + l;
                        let big = ((a * nx + i) * (ny * k) + (b * ny + j)) * nz + l;
                        p.pos[big] = bp.pos[m] + shift;
                        p.quat[big] = bp.quat[m];
                        p.vel[big] = bp.vel[m];
                        p.omega[big] = bp.omega[m];
                    }
                }
            }
        }
    }
    w
}
