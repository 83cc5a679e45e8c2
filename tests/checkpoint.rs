//! Checkpoint and restart: a run resumed from a checkpoint is bit-identical to the run that never
//! stopped; a truncated or altered checkpoint is refused with a clear error.

mod common;
use common::*;
use dem_shapes::apparatus::{Servo, Wall, WallMotion};
use dem_shapes::error::DemError;
use dem_shapes::math::Vec3;
use dem_shapes::world::World;

/// A mixed bed (SQ, MS, spheres) in a box, a servo-driven lid and a sliding floor: contacts with
/// spring histories and warm starts, a moving wall and servo state all matter to the future.
fn scene() -> World {
    let mut w = study_world(2e-6, Vec3::new(0.0, 0.0, -9.81), 0.5, 0.45, 0.15, 0.56);
    mixed_lattice(&mut w, 3, 2.1e-3, 1.2e-3);
    let floor = w
        .add_wall(Wall::plane(Vec3::zeros(), Vec3::z(), 1))
        .unwrap();
    for (p, n) in [
        (Vec3::zeros(), Vec3::x()),
        (Vec3::zeros(), Vec3::y()),
        (Vec3::repeat(8.6e-3), -Vec3::x()),
        (Vec3::repeat(8.6e-3), -Vec3::y()),
    ] {
        w.add_wall(Wall::plane(p, n, 1)).unwrap();
    }
    let lid = w
        .add_wall(Wall::plane(Vec3::new(0.0, 0.0, 7.5e-3), -Vec3::z(), 1))
        .unwrap();
    w.set_wall_servo(
        lid,
        Some(Servo::new(-Vec3::z(), 0.05, 1.0, 50.0, 0.0, 0.05).unwrap()),
    )
    .unwrap();
    w.set_wall_motion(
        floor,
        WallMotion::constant(Vec3::new(2e-3, 0.0, 0.0), Vec3::zeros()),
        Vec3::zeros(),
    )
    .unwrap();
    w
}

fn state(w: &World) -> Vec<u64> {
    let p = &w.particles;
    let mut v: Vec<u64> = Vec::new();
    for k in 0..p.len() {
        v.extend(p.pos[k].iter().map(|x| x.to_bits()));
        v.extend(p.quat[k].coords.iter().map(|x| x.to_bits()));
        v.extend(p.vel[k].iter().map(|x| x.to_bits()));
        v.extend(p.omega[k].iter().map(|x| x.to_bits()));
        v.extend(p.force[k].iter().map(|x| x.to_bits()));
    }
    for wall in &w.walls {
        v.extend(wall.pose.translation.vector.iter().map(|x| x.to_bits()));
        v.extend(wall.force.iter().map(|x| x.to_bits()));
    }
    v.push(w.time.to_bits());
    v.push(w.steps);
    v.push(w.contacts.len() as u64);
    v
}

#[test]
fn a_resumed_run_is_bit_identical_to_the_uninterrupted_one() {
    let mut w = scene();
    w.step(1500).unwrap();
    assert!(w.contacts.len() > 8, "{} contacts", w.contacts.len());
    assert!(!w.history.tangential().is_empty(), "springs must be loaded");
    let dir = std::env::temp_dir().join(format!("dem_ckpt_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bed.ckpt");
    w.save_checkpoint(&path).unwrap();
    w.step(1500).unwrap();
    let mut r = World::load_checkpoint(&path).unwrap();
    assert_ne!(state(&r), state(&w), "the checkpoint is the earlier state");
    r.step(1500).unwrap();
    assert_eq!(state(&r), state(&w));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A checkpoint written in format 2 (the one before the SQ warm starts kept their last move)
/// loads in this build: the same particles, contacts, springs and warm-start points, with no
/// moves, so its next steps predict their starts from the half relative motion and agree with
/// the run resumed from the current format to the solves' tolerance, not bit for bit.
/// Versions outside the range read and written are refused.
#[test]
fn a_format_2_checkpoint_loads_and_goes_on_to_the_solves_tolerance() {
    let mut w = scene();
    w.step(1500).unwrap();
    assert!(
        w.history
            .warm()
            .iter()
            .any(|(_, ws)| ws.last_step().is_some()),
        "warm starts with a last move are what format 2 leaves out"
    );
    let at = std::path::Path::new("old.ckpt");
    let old = World::from_checkpoint_bytes(&w.checkpoint_bytes_as(2).unwrap(), at).unwrap();
    let new = World::from_checkpoint_bytes(&w.checkpoint_bytes().unwrap(), at).unwrap();
    assert_eq!(state(&old), state(&new), "the same state before any step");
    let warm = |x: &World| {
        x.history
            .warm()
            .iter()
            .map(|(k, ws)| (*k, ws.x_body_a))
            .collect::<Vec<_>>()
    };
    assert_eq!(warm(&old), warm(&new));
    assert!(old
        .history
        .warm()
        .iter()
        .all(|(_, ws)| ws.last_step().is_none()));
    assert_eq!(
        old.history.tangential().to_vec(),
        new.history.tangential().to_vec()
    );
    let (mut old, mut new) = (old, new);

    old.step(50).unwrap();
    new.step(50).unwrap();
    assert_eq!(old.contacts.len(), new.contacts.len());
    let apart = (old.particles.pos.iter().zip(&new.particles.pos))
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    // From the first step on the two runs' solves differ within their tolerance (and, along
    // flat faces, within its √tol slack): the particles (about 1 mm) stay within 2e-8 of their
    // size of each other.
    assert!(apart > 0.0 && apart < 2e-11, "positions {apart:e} m apart");
    for v in [1, 4] {
        assert!(matches!(
            w.checkpoint_bytes_as(v),
            Err(DemError::Checkpoint { .. })
        ));
    }
}

/// A resumed scene sets its material pairs and effects again, to what the checkpoint holds:
/// that changes nothing, so the resumed run stays bit-identical (a forced re-evaluation of the
/// restored forces would use the end-of-step velocities, not the half-step ones). A changed
/// pair does take effect at once.
#[test]
fn setting_a_pair_or_the_effects_to_their_values_keeps_a_resume_bit_identical() {
    let mut w = scene();
    w.step(1500).unwrap();
    let bytes = w.checkpoint_bytes().unwrap();
    let restore = || World::from_checkpoint_bytes(&bytes, std::path::Path::new("x.ckpt")).unwrap();
    w.step(400).unwrap();
    let mut r = restore();
    for (a, b) in [(0, 0), (0, 1), (1, 1)] {
        let spec = r.materials.pair_spec(a, b);
        r.set_pair(a, b, spec).unwrap();
    }
    let effects = r.effects;
    r.set_effects(effects).unwrap();
    r.step(400).unwrap();
    assert_eq!(state(&r), state(&w));
    // The check can fail: the pair set to another value and back (what setting it again did
    // before: the forces re-evaluated at the restored state) moves the run.
    let mut again = restore();
    let spec = again.materials.pair_spec(0, 0);
    let other = dem_shapes::material::PairSpec {
        friction: 0.0,
        ..spec
    };
    again.set_pair(0, 0, other).unwrap();
    again.set_pair(0, 0, spec).unwrap();
    again.step(400).unwrap();
    assert_ne!(state(&again), state(&w));
    // A changed pair takes effect at once: its first step is the step from forces evaluated
    // anew with the new pair, not from the restored ones (made with friction).
    let mut changed = restore();
    changed.set_pair(0, 0, other).unwrap();
    changed.step(1).unwrap();
    let mut fresh = restore();
    fresh.set_pair(0, 0, other).unwrap();
    fresh.compute_forces().unwrap();
    fresh.step(1).unwrap();
    assert_eq!(state(&changed), state(&fresh));
    let mut stale = restore();
    stale.step(1).unwrap();
    assert_ne!(state(&changed), state(&stale));
}

#[test]
fn truncated_or_altered_checkpoints_are_refused() {
    let mut w = scene();
    w.step(50).unwrap();
    let bytes = w.checkpoint_bytes().unwrap();
    let p = std::path::Path::new("x.ckpt");
    assert!(World::from_checkpoint_bytes(&bytes, p).is_ok());
    let msg = |r: Result<World, DemError>| match r {
        Err(DemError::Checkpoint { reason, .. }) => reason,
        Err(e) => panic!("wrong error {e}"),
        Ok(_) => panic!("accepted a bad checkpoint"),
    };
    assert!(msg(World::from_checkpoint_bytes(&bytes[..bytes.len() - 7], p)).contains("truncated"));
    assert!(msg(World::from_checkpoint_bytes(&bytes[..10], p)).contains("header"));
    let mut bad = bytes.clone();
    let mid = bad.len() / 2;
    bad[mid] ^= 0x10;
    assert!(msg(World::from_checkpoint_bytes(&bad, p)).contains("checksum"));
    let mut other = bytes.clone();
    other[8] = 99;
    assert!(msg(World::from_checkpoint_bytes(&other, p)).contains("version"));
    let missing = msg(World::load_checkpoint(std::path::Path::new(
        "/nonexistent/x.ckpt",
    )));
    assert!(missing.contains("No such file"), "{missing}");
}

/// A run is the same whether it is one `step(n)` (where the end of each step and the start of
/// the next are one pass over the particles) or n calls of `step(1)` (two passes a step): the
/// fused pass does the same arithmetic in the same order.
#[test]
fn one_call_of_n_steps_is_bit_identical_to_n_single_steps() {
    let mut a = scene();
    let mut b = scene();
    a.step(700).unwrap();
    for _ in 0..700 {
        b.step(1).unwrap();
    }
    assert!(a.contacts.len() > 8, "{} contacts", a.contacts.len());
    assert_eq!(state(&a), state(&b));
}
