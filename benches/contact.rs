//! One SQ–SQ contact solve (midway-point Newton + overlap + curvature), cold and warm-started,
//! for N = 2 … 10, next to the closed-form sphere pair it generalises.
//!
//!     cargo bench --bench contact

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use dem_shapes::contact::{
    contact_ball_ball, contact_convex_convex, CurvatureRule, MidwaySettings, SqPose,
};
use dem_shapes::math::{Quat, Vec3};
use dem_shapes::shape::Superquadric;
use std::hint::black_box;

fn pose(sq: &Superquadric, pos: Vec3, q: Quat) -> SqPose<'_> {
    SqPose {
        shape: sq,
        pos,
        rot: *q.to_rotation_matrix().matrix(),
    }
}

fn bench_sq_pair(c: &mut Criterion) {
    let mut g = c.benchmark_group("sq_sq_contact");
    let settings = MidwaySettings::default();
    let rule = CurvatureRule::default();
    for n in [2.0, 4.0, 6.0, 8.0, 10.0, 16.0, 20.0] {
        let sq = Superquadric::cube(1e-3, n).unwrap();
        let qa = Quat::from_scaled_axis(Vec3::new(0.3, -0.2, 0.5));
        let qb = Quat::from_scaled_axis(Vec3::new(-0.4, 0.6, 0.1));
        let pa = Vec3::zeros();
        let pb = Vec3::new(1.0, 0.4, 0.2).normalize() * 1.98e-3;
        let a = pose(&sq, pa, qa);
        let b = pose(&sq, pb, qb);
        let frame = (&a.pos, &a.rot);
        let first = contact_convex_convex(&a, &b, frame, None, &settings, &rule, 1e-3, 1e-3);
        assert!(
            first.geometry.is_some(),
            "the bench pair must overlap (N{n})"
        );
        // The next step: B moved by v dt = 0.01 m/s × 2e-6 s and turned slightly.
        let b2 = pose(
            &sq,
            pb + Vec3::new(-2e-8, 0.0, 1e-8),
            qb * Quat::from_scaled_axis(Vec3::new(1e-5, 0.0, 0.0)),
        );
        g.bench_with_input(BenchmarkId::new("cold", n as u32), &n, |bench, _| {
            bench.iter(|| {
                contact_convex_convex(
                    black_box(&a),
                    black_box(&b2),
                    frame,
                    None,
                    &settings,
                    &rule,
                    1e-3,
                    1e-3,
                )
            })
        });
        g.bench_with_input(BenchmarkId::new("warm", n as u32), &n, |bench, _| {
            bench.iter(|| {
                contact_convex_convex(
                    black_box(&a),
                    black_box(&b2),
                    frame,
                    Some(&first.warm),
                    &settings,
                    &rule,
                    1e-3,
                    1e-3,
                )
            })
        });
    }
    g.finish();
    // One MS(k³)–MS(k³) pair through the world's narrow phase (all sub-sphere pairs).
    let mut g = c.benchmark_group("ms_ms_pair");
    for k in 2..=5usize {
        let mut w = dem_shapes::world::World::new(2e-6, Vec3::zeros()).unwrap();
        let m = w.add_material(dem_shapes::material::Material::new(4100.0, 2.5e7, 0.25).unwrap());
        let s = w.add_shape(dem_shapes::shape::Shape::MultiSphere(
            dem_shapes::shape::MultiSphere::cube(k, 2e-3, false).unwrap(),
        ));
        w.add_particle(
            s,
            m,
            Vec3::zeros(),
            Quat::identity(),
            Vec3::zeros(),
            Vec3::zeros(),
        )
        .unwrap();
        let q = Quat::from_scaled_axis(Vec3::new(0.2, 0.3, 0.1));
        w.add_particle(
            s,
            m,
            Vec3::new(1.99e-3, 0.1e-3, 0.0),
            q,
            Vec3::zeros(),
            Vec3::zeros(),
        )
        .unwrap();
        g.bench_function(format!("MS({})", k * k * k), |bench| {
            bench.iter(|| w.compute_forces().unwrap())
        });
    }
    g.finish();
    c.bench_function("sphere_sphere_contact", |bench| {
        let (ca, cb) = (
            Vec3::zeros(),
            Vec3::new(1.0, 0.4, 0.2).normalize() * 1.99e-3,
        );
        bench.iter(|| contact_ball_ball(black_box(&ca), 1e-3, black_box(&cb), 1e-3))
    });
}

criterion_group!(benches, bench_sq_pair);
criterion_main!(benches);
