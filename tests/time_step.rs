//! The time-step policy (`world/time_step.rs`) as `World::step` applies it: the adaptive step
//! keeps a packing stable that a fixed step above the limit blows up, and adapts at the same
//! steps after a restart; "refuse" refuses before stepping and changes nothing; "warn" reports
//! each finding once.

mod common;
use common::*;
use dem_shapes::math::{Quat, Vec3};
use dem_shapes::shape::{MultiSphere, Shape, Sphere};
use dem_shapes::world::{Adaptive, TimeStepNotice, TimeStepPolicy, World, CHECK_EVERY};
use dem_shapes::DemError;

/// One particle of `shape` on a floor under gravity `g`, settled at a small dt (no checks),
/// nudged sideways.
fn settled(shape: Shape, z: f64, g: f64) -> World {
    let mut w = study_world(2e-7, Vec3::new(0.0, 0.0, -g), 0.15, 100.0, 0.15, 0.5);
    w.time_step_mut().set_policy(TimeStepPolicy::Fixed).unwrap();
    add(
        &mut w,
        shape,
        Vec3::new(0.0, 0.0, z),
        Quat::identity(),
        Vec3::zeros(),
    );
    floor(&mut w);
    w.step(40_000).unwrap();
    w.particles.vel[0] = Vec3::new(1e-4, 0.0, 0.0);
    w.particles.omega[0] = Vec3::zeros();
    w.invalidate();
    w.compute_forces().unwrap();
    w
}

/// MS(64) face down on a floor: 16 damped sub-sphere contacts in parallel, pressed by 10^4 g
/// (as a packing's weight and a lid press the bottom layer of a cell) so that its stability
/// limit lies below the Rayleigh bound the adaptive step starts from.
fn cluster() -> World {
    let w = settled(
        Shape::MultiSphere(MultiSphere::cube(4, 2e-3, false).unwrap()),
        1e-3,
        9.81e4,
    );
    assert!(w.stability_limit().dt_limit < 0.9 * 0.2 * w.rayleigh_time());
    w
}

#[test]
fn adaptive_steps_keep_a_cluster_stable_where_a_fixed_step_above_the_limit_grows() {
    let w0 = cluster();
    let limit = w0.stability_limit().dt_limit;
    let e0 = w0.kinetic_energy();
    let mut fixed = w0.clone();
    fixed.set_dt(1.5 * limit).unwrap();
    fixed.step(3000).unwrap();
    assert!(
        fixed.kinetic_energy() / e0 > 10.0,
        "the fixed step must grow"
    );

    let mut adaptive = w0.clone();
    adaptive.set_dt(1.5 * limit).unwrap();
    adaptive
        .time_step_mut()
        .set_policy(TimeStepPolicy::Adaptive(Adaptive::default()))
        .unwrap();
    adaptive.step(3000).unwrap();
    let ts = adaptive.time_step();
    // Lowered at the first check (a multiple of CHECK_EVERY), to 0.7 x the limit then.
    assert!(
        adaptive.dt() <= 0.7 * limit * 1.01,
        "{} vs {limit}",
        adaptive.dt()
    );
    assert!(!ts.changes().is_empty());
    assert!(adaptive.kinetic_energy() / e0 < 1.0);
    assert!(ts.last_check().unwrap().step % CHECK_EVERY == 0);
}

#[test]
fn an_adaptive_run_restarted_from_a_checkpoint_is_bit_identical() {
    let mut w = cluster();
    let limit = w.stability_limit().dt_limit;
    w.set_dt(1.5 * limit).unwrap();
    w.time_step_mut()
        .set_policy(TimeStepPolicy::Adaptive(Adaptive::default()))
        .unwrap();
    let mut whole = w.clone();
    whole.step(4321).unwrap();
    w.step(1777).unwrap();
    let bytes = w.checkpoint_bytes().unwrap();
    let mut resumed = World::from_checkpoint_bytes(&bytes, std::path::Path::new("mem")).unwrap();
    // The policy is a run setting: the resumed world is given it again.
    resumed
        .time_step_mut()
        .set_policy(TimeStepPolicy::Adaptive(Adaptive::default()))
        .unwrap();
    resumed.step(4321 - 1777).unwrap();
    assert_eq!(resumed.dt().to_bits(), whole.dt().to_bits());
    for (a, b) in resumed.particles.pos.iter().zip(&whole.particles.pos) {
        for k in 0..3 {
            assert_eq!(a[k].to_bits(), b[k].to_bits());
        }
    }
}

#[test]
fn refuse_refuses_before_the_step_and_changes_nothing() {
    let mut w = settled(Shape::Sphere(Sphere::new(1e-3).unwrap()), 1e-3, 9.81);
    let before = w.particles.pos.clone();
    w.set_dt(10.0 * 0.2 * w.rayleigh_time()).unwrap();
    w.time_step_mut()
        .set_policy(TimeStepPolicy::Refuse)
        .unwrap();
    let steps = w.steps;
    match w.step(10) {
        Err(DemError::InvalidParameter { name, .. }) => assert_eq!(name, "dt"),
        other => panic!("expected a refusal naming dt, got {other:?}"),
    }
    assert_eq!(w.steps, steps);
    assert_eq!(w.particles.pos, before);
}

#[test]
fn warn_reports_each_finding_once_per_dt_and_changes_no_bit() {
    let w0 = settled(Shape::Sphere(Sphere::new(1e-3).unwrap()), 1e-3, 9.81);
    let limit = w0.stability_limit().dt_limit;
    let mut warned = w0.clone();
    warned.set_dt(1.2 * limit).unwrap();
    let mut fixed = warned.clone();
    fixed
        .time_step_mut()
        .set_policy(TimeStepPolicy::Fixed)
        .unwrap();
    warned
        .time_step_mut()
        .set_policy(TimeStepPolicy::Warn)
        .unwrap();
    for _ in 0..3 {
        warned.step(1500).unwrap();
        fixed.step(1500).unwrap();
    }
    let notices = warned.time_step_mut().take_notices();
    let above_limit = notices
        .iter()
        .filter(|n| matches!(n, TimeStepNotice::AboveLimit { .. }))
        .count();
    let above_rayleigh = notices
        .iter()
        .filter(|n| matches!(n, TimeStepNotice::AboveRayleigh { .. }))
        .count();
    assert_eq!((above_limit, above_rayleigh), (1, 1), "{notices:?}");
    assert!(warned.time_step().ratio_max() > 1.0);
    assert_eq!(warned.dt(), fixed.dt());
    assert_eq!(
        warned.particles.pos, fixed.particles.pos,
        "checks change no state"
    );
}
