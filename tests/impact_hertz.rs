//! Impacts against a wall checked against closed forms: restitution, and Hertz's contact time
//! and peak overlap for an undamped elastic impact.

mod common;
use common::*;
use dem_shapes::force::MsRule;
use dem_shapes::math::{Quat, Vec3};
use dem_shapes::shape::{MultiSphere, Shape, Sphere, Superquadric};

/// ∫_0^1 dx / sqrt(1 − x^{5/2}), by x = 1 − s² (removes the endpoint singularity) and Simpson.
fn hertz_time_integral() -> f64 {
    let f = |s: f64| -> f64 {
        if s == 0.0 {
            2.0 / 2.5f64.sqrt()
        } else {
            2.0 * s / (1.0 - (1.0 - s * s).powf(2.5)).sqrt()
        }
    };
    let n = 20000;
    let h = 1.0 / n as f64;
    let mut acc = f(0.0) + f(1.0);
    for k in 1..n {
        acc += f(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    acc * h / 3.0
}

#[test]
fn undamped_sphere_wall_impact_matches_hertz() {
    let (r, v0, dt) = (1e-3, 0.01, 2e-7);
    let mut w = study_world(dt, Vec3::zeros(), 1.0, 0.0, 1.0, 0.0);
    add(
        &mut w,
        Shape::Sphere(Sphere::new(r).unwrap()),
        Vec3::new(0.0, 0.0, r + 1e-8),
        Quat::identity(),
        Vec3::new(0.0, 0.0, -v0),
    );
    floor(&mut w);
    let m = w.particles.mass[0];
    let p = *w.materials.params(0, 1);
    let (steps, peak) = run_through_contact(&mut w, 100_000);
    let delta_max = (15.0 * m * v0 * v0 / (16.0 * p.y_eff * r.sqrt())).powf(0.4);
    let t_c = 2.0 * delta_max / v0 * hertz_time_integral();
    let t_sim = steps as f64 * dt;
    assert!(
        (peak / delta_max - 1.0).abs() < 0.02,
        "peak overlap {peak:e} vs Hertz {delta_max:e}"
    );
    assert!(
        (t_sim / t_c - 1.0).abs() < 0.02,
        "contact time {t_sim:e} vs Hertz {t_c:e}"
    );
    // Elastic: all kinetic energy comes back.
    let e = w.particles.vel[0].z / v0;
    assert!((e - 1.0).abs() < 1e-3, "elastic rebound {e}");
}

fn rebound(shape: Shape, rule: MsRule) -> f64 {
    let v0 = 0.01;
    let mut w = study_world(2e-6, Vec3::zeros(), 0.5, 0.0, 0.15, 0.0);
    w.settings.ms_rule = rule;
    let low = shape.obb_half_extents().z;
    add(
        &mut w,
        shape,
        Vec3::new(0.0, 0.0, low + 1e-7),
        Quat::identity(),
        Vec3::new(0.0, 0.0, -v0),
    );
    floor(&mut w);
    run_through_contact(&mut w, 20_000);
    w.particles.vel[0].z / v0
}

#[test]
fn sphere_wall_restitution_is_half() {
    let e = rebound(Shape::Sphere(Sphere::new(1e-3).unwrap()), MsRule::Standard);
    assert!((e - 0.5).abs() < 0.005, "sphere rebound {e}");
}

#[test]
fn sq_face_first_rebound_is_half_for_every_n() {
    for n in 2..=10 {
        let e = rebound(
            Shape::Superquadric(Superquadric::cube(1e-3, n as f64).unwrap()),
            MsRule::Standard,
        );
        assert!((e - 0.5).abs() < 0.005, "SQ(N{n}) rebound {e}");
    }
}

#[test]
fn standard_ms_rebound_falls_with_k_and_advanced_restores_it() {
    let mut last = 1.0;
    for k in 2..=5 {
        let ms = || Shape::MultiSphere(MultiSphere::cube(k, 2e-3, false).unwrap());
        let std = rebound(ms(), MsRule::Standard);
        let adv = rebound(ms(), MsRule::Advanced);
        assert!(
            std < last,
            "standard MS({}) rebound {std} did not fall below {last}",
            k * k * k
        );
        assert!(
            std < 0.45,
            "standard MS({}) rebound {std} should be well below e",
            k * k * k
        );
        assert!(
            (adv - 0.5).abs() < 0.015,
            "advanced MS({}) rebound {adv}",
            k * k * k
        );
        last = std;
    }
}

#[path = "../examples/impact.rs"]
#[allow(dead_code)]
mod impact_example;

#[test]
fn impact_example_summary() {
    let rows = impact_example::run();
    let get = |l: &str| rows.iter().find(|(k, _)| k == l).map(|r| r.1).unwrap();
    assert_eq!(rows.len(), 14);
    for (label, e) in &rows {
        if label.starts_with("SQ") || label == "sphere" {
            assert!((e - 0.5).abs() < 0.005, "{label}: {e}");
        }
        if label.ends_with("adv") {
            assert!((e - 0.5).abs() < 0.015, "{label}: {e}");
        }
    }
    assert!(get("MS(8)") > get("MS(27)") && get("MS(27)") > get("MS(64)"));
}
