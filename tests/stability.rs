//! The time-step limit of the linearised packing (`World::stability_limit`): its rates against
//! the closed form of one contact, and the limit against what the integrator does, for a sphere
//! and for a cluster whose face rests on a floor with its sub-spheres in parallel (the case the
//! Rayleigh time misses: ARCHITECTURE.md, on the time step's second limit).

mod common;
use common::*;
use dem_shapes::math::{Quat, Vec3};
use dem_shapes::shape::{MultiSphere, Shape, Sphere};
use dem_shapes::world::World;

const G_P: f64 = 1e7;
const G_W: f64 = 1e10;
const NU: f64 = 0.25;

fn beta(e: f64) -> f64 {
    let l = e.ln();
    (l / (l * l + std::f64::consts::PI.powi(2)).sqrt()).abs()
}

#[test]
fn one_contact_rates_match_the_closed_form() {
    let (r, delta, e) = (1e-3, 2e-6, 0.5);
    let mut w = study_world(1e-7, Vec3::zeros(), e, 0.5, 0.15, 0.5);
    add(
        &mut w,
        Shape::Sphere(Sphere::new(r).unwrap()),
        Vec3::new(0.0, 0.0, r - delta),
        Quat::identity(),
        Vec3::zeros(),
    );
    floor(&mut w);
    w.compute_forces().unwrap();
    let s = w.stability_limit();
    // Independent of the engine's pair table: from E = 2 G (1 + ν).
    let (e_p, e_w) = (2.0 * G_P * (1.0 + NU), 2.0 * G_W * (1.0 + NU));
    let y = 1.0 / ((1.0 - NU * NU) / e_p + (1.0 - NU * NU) / e_w);
    let g = 1.0 / (2.0 * (2.0 - NU) * (1.0 + NU) / e_p + 2.0 * (2.0 - NU) * (1.0 + NU) / e_w);
    let m = 4100.0 * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let sq = (r * delta).sqrt();
    let (s_n, k_t) = (2.0 * y * sq, 8.0 * g * sq);
    // Tangential modes: the contact point (mid-overlap, a = r − δ/2 from the centre) has the
    // inverse mass 1/m + a²/(2/5 m r²), about 3.5/m.
    let a = r - 0.5 * delta;
    let w_t = 1.0 / m + a * a / (0.4 * m * r * r);
    let k_rate = (s_n / m).max(w_t * k_t);
    let c = |k: f64| 2.0 * (5.0f64 / 6.0).sqrt() * beta(e) * (k * m).sqrt();
    let c_rate = (c(s_n) / m).max(w_t * c(k_t));
    assert!(
        (s.stiffness_rate / k_rate - 1.0).abs() < 1e-9,
        "{} vs {k_rate}",
        s.stiffness_rate
    );
    assert!(
        (s.damping_rate / c_rate - 1.0).abs() < 1e-9,
        "{} vs {c_rate}",
        s.damping_rate
    );
    let dt = (-c_rate + (c_rate * c_rate + 4.0 * k_rate).sqrt()) / k_rate;
    assert!((s.dt_limit / dt - 1.0).abs() < 1e-9);
}

/// Rest `w`'s particle on the floor (small dt, then still), nudge it sideways and return its
/// kinetic energy after `steps` steps at `factor` × the limit, over the energy of the nudge.
fn growth(mut w: World, factor: f64, steps: u64) -> f64 {
    w.step(40_000).unwrap();
    let ids = [0usize];
    for &i in &ids {
        w.particles.vel[i] = Vec3::new(1e-4, 0.0, 0.0);
        w.particles.omega[i] = Vec3::zeros();
    }
    w.invalidate();
    w.compute_forces().unwrap();
    let e0 = w.kinetic_energy();
    let limit = w.stability_limit().dt_limit;
    assert!(limit.is_finite(), "no contact at rest");
    w.set_dt(factor * limit).unwrap();
    w.step(steps).unwrap();
    w.kinetic_energy() / e0
}

/// One particle of `shape` resting on a floor (centre at height `z`), wall restitution `e`.
fn on_floor(shape: Shape, z: f64, e: f64) -> World {
    // μ large: the nudge stays in stick, where the tangential spring is linear.
    let mut w = study_world(2e-7, Vec3::new(0.0, 0.0, -9.81), e, 100.0, 0.15, 0.5);
    add(
        &mut w,
        shape,
        Vec3::new(0.0, 0.0, z),
        Quat::identity(),
        Vec3::zeros(),
    );
    floor(&mut w);
    w
}

fn sphere_on_floor(e: f64) -> World {
    on_floor(Shape::Sphere(Sphere::new(1e-3).unwrap()), 1e-3, e)
}

/// MS(64) face down: 16 sub-sphere contacts with the floor in parallel.
fn cluster_on_floor(e: f64) -> World {
    let ms = MultiSphere::cube(4, 2e-3, false).unwrap();
    on_floor(Shape::MultiSphere(ms), 1e-3, e)
}

/// Decays at 0.9 × the limit, grows (energy × more than `grown`) at `above` × it.
fn check_limit(make: fn(f64) -> World, restitutions: &[f64], above: f64, grown: f64) {
    for &e in restitutions {
        let low = growth(make(e), 0.9, 3000);
        let high = growth(make(e), above, 3000);
        assert!(low < 1.0, "e {e}: 0.9 × limit, energy × {low}");
        assert!(high > grown, "e {e}: {above} × limit, energy × {high}");
    }
}

#[test]
fn a_sphere_grows_above_the_limit_and_decays_below_it() {
    check_limit(sphere_on_floor, &[0.15, 0.5, 0.9], 1.1, 1e3);
}

/// The bound pairs the largest stiffness and damping rates, which for a cluster belong to
/// different modes: it is conservative there (measured: growth from 1.1–1.2 × the limit for
/// e = 0.15 and 0.5), so "above" is 1.5 ×.
#[test]
fn a_cluster_face_on_a_floor_grows_above_the_limit_and_decays_below_it() {
    let mut w = cluster_on_floor(0.15);
    w.step(40_000).unwrap();
    assert_eq!(w.contacts.len(), 16, "the face's sub-spheres on the floor");
    check_limit(cluster_on_floor, &[0.15, 0.5], 1.5, 10.0);
}

#[test]
fn no_contacts_no_limit() {
    let mut w = sphere_on_floor(0.5);
    w.particles.pos[0].z = 1.0;
    w.invalidate();
    w.compute_forces().unwrap();
    let s = w.stability_limit();
    assert_eq!((s.damping_rate, s.stiffness_rate), (0.0, 0.0));
    assert!(s.dt_limit.is_infinite());
}
