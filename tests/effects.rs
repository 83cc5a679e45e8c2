//! Effects chosen per scene: rolling resistance against analytic motion, and "on but zero"
//! equal to "off".

mod common;
use common::*;
use dem_shapes::material::PairSpec;
use dem_shapes::math::{Quat, Vec3};
use dem_shapes::shape::{MultiSphere, Shape, Sphere, Superquadric};
use dem_shapes::world::{Effects, Rolling, Tangential, World};

const R: f64 = 1e-3;

fn rolling_world(rolling: Rolling, mu_r: f64, gravity: Vec3) -> World {
    let mut w = study_world(2e-6, gravity, 0.5, 0.9, 0.15, 0.56);
    w.set_pair(
        0,
        1,
        PairSpec::new(0.5, 0.9).unwrap().with_rolling(mu_r).unwrap(),
    )
    .unwrap();
    w.set_effects(Effects {
        tangential: Tangential::History,
        rolling,
        rotation: true,
    })
    .unwrap();
    w
}

/// Settle a sphere on the floor (its static overlap), then return the world.
fn settled_sphere(w: &mut World) {
    let m_g = 4100.0 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3) * 9.81;
    // Start at the Hertz static overlap so it barely oscillates.
    let p = *w.materials.params(0, 1);
    let delta = (m_g / (4.0 / 3.0 * p.y_eff * R.sqrt())).powf(2.0 / 3.0);
    add(
        w,
        Shape::Sphere(Sphere::new(R).unwrap()),
        Vec3::new(0.0, 0.0, R - delta),
        Quat::identity(),
        Vec3::zeros(),
    );
    floor(w);
    w.step(20_000).unwrap();
}

#[test]
fn cdt_rolling_sphere_decelerates_at_five_sevenths_mu_r_g() {
    let (mu_r, v0, g) = (0.05, 0.05, 9.81);
    let mut w = rolling_world(Rolling::Cdt, mu_r, Vec3::new(0.0, 0.0, -g));
    settled_sphere(&mut w);
    w.particles.vel[0] = Vec3::new(v0, 0.0, 0.0);
    w.particles.omega[0] = Vec3::new(0.0, v0 / R, 0.0);
    w.invalidate();
    // Let the contact transient pass, then fit v(t) over 20 ms.
    w.step(2_000).unwrap();
    let (mut ts, mut vs) = (Vec::new(), Vec::new());
    for _ in 0..100 {
        w.step(100).unwrap();
        ts.push(w.time);
        vs.push(w.particles.vel[0].x);
    }
    let n = ts.len() as f64;
    let (mt, mv) = (ts.iter().sum::<f64>() / n, vs.iter().sum::<f64>() / n);
    let slope = ts
        .iter()
        .zip(&vs)
        .map(|(t, v)| (t - mt) * (v - mv))
        .sum::<f64>()
        / ts.iter().map(|t| (t - mt).powi(2)).sum::<f64>();
    let expected = -5.0 / 7.0 * mu_r * g;
    assert!(
        (slope / expected - 1.0).abs() < 0.02,
        "deceleration {slope} vs {expected}"
    );
    // Still rolling without slip.
    assert!((w.particles.omega[0].y * R - w.particles.vel[0].x).abs() < 1e-3 * v0);
}

/// LIGGGHTS's form of the CDT, analytically: the whole ω's direction, the normal part removed,
/// so the torque is −μ_r R F ω_t / |ω| (ω_t the tangential part); with no twist it is Ai et
/// al.'s `cdt_torque`.
#[test]
fn cdt_in_liggghts_form_is_the_rolling_share_of_the_constant_torque() {
    use dem_shapes::force::{cdt_torque, cdt_torque_whole_omega};
    let (mu_r, r, f) = (0.3, 1e-3, 2.0);
    let n = Vec3::new(1.0, 2.0, 2.0) / 3.0;
    let wt = Vec3::new(2.0, -1.0, 0.0) * 7.0; // ⟂ n
    let plain = cdt_torque(mu_r, r, f, &wt);
    let same = cdt_torque_whole_omega(mu_r, r, f, &wt, &n);
    assert!((plain - same).norm() <= 1e-15 * plain.norm());
    let w = wt + n * 21.0; // |ω_t| = 7 √5, twist 21
    let m = cdt_torque_whole_omega(mu_r, r, f, &w, &n);
    let want = -wt.normalize() * (mu_r * r * f * wt.norm() / w.norm());
    assert!((m - want).norm() <= 1e-15 * want.norm(), "{m} vs {want}");
    assert!(m.dot(&n).abs() <= 1e-18);
    assert_eq!(
        cdt_torque_whole_omega(mu_r, r, f, &Vec3::zeros(), &n),
        Vec3::zeros()
    );
}

/// A sphere rolling and twisting on the floor under LIGGGHTS's CDT: the twist is not resisted,
/// so the rolling deceleration is 5/7 μ_r g ω_t / |ω| and falls as the sphere slows; v(t)
/// against that law integrated independently (RK4, 1 µs steps).
#[test]
fn cdt_in_liggghts_form_slows_a_twisting_sphere_by_the_rolling_share() {
    let (mu_r, v0, g, twist) = (0.05, 0.05, 9.81, 50.0);
    let mut w = rolling_world(Rolling::CdtLiggghts, mu_r, Vec3::new(0.0, 0.0, -g));
    settled_sphere(&mut w);
    w.particles.vel[0] = Vec3::new(v0, 0.0, 0.0);
    w.particles.omega[0] = Vec3::new(0.0, v0 / R, twist);
    w.invalidate();
    w.step(2_000).unwrap();
    let (t0, v_start) = (w.time, w.particles.vel[0].x);
    w.step(15_000).unwrap();
    let (t1, v_end) = (w.time, w.particles.vel[0].x);
    let a = |v: f64| -5.0 / 7.0 * mu_r * g * (v / R) / ((v / R).powi(2) + twist * twist).sqrt();
    let (mut v, h) = (v_start, 1e-6);
    for _ in 0..((t1 - t0) / h).round() as usize {
        let k1 = a(v);
        let k2 = a(v + 0.5 * h * k1);
        let k3 = a(v + 0.5 * h * k2);
        let k4 = a(v + h * k3);
        v += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    let (lost, want) = (v_start - v_end, v_start - v);
    assert!(
        (lost / want - 1.0).abs() < 0.02,
        "speed lost {lost:e} vs {want:e}"
    );
    // The twist is not resisted: it stays.
    assert!((w.particles.omega[0].z / twist - 1.0).abs() < 1e-3);
}

/// LIGGGHTS's Coulomb cap in closed form: below it the spring plus the damping (which may sum
/// above μ |F_n|), above it the spring alone rescaled to μ |F_n|, the damping dropped; the
/// engine's cap bounds the sum. Both slide at μ |F_n|.
#[test]
fn spring_capped_tangential_is_the_spring_alone_at_the_cap() {
    use dem_shapes::force::{mindlin_tangential, mindlin_tangential_spring_capped};
    use dem_shapes::material::{Material, PairParams};
    let m = Material::new(4100.0, 2.5e7, 0.25).unwrap();
    let p = PairParams::new(&m, &m, &PairSpec::new(0.5, 0.5).unwrap());
    let (sqrt_rd, m_eff, dt, fn_abs) = (1e-5, 1e-5, 1e-6, 1e-3);
    let k_t = 8.0 * p.g_eff * sqrt_rd;
    let gamma = dem_shapes::force::damping(p.beta, k_t, m_eff);
    let v = Vec3::new(0.3, 0.0, 0.0);
    // Sticking, the spring far below the cap but the damping taking the sum above it.
    let xi0 = Vec3::new(1e-7, 2e-7, 0.0);
    let mut xi = xi0;
    let f = mindlin_tangential_spring_capped(&p, sqrt_rd, m_eff, &v, fn_abs, dt, &mut xi);
    let xi1 = xi0 + v * dt;
    let want = -k_t * xi1 - gamma * v;
    assert!((f - want).norm() <= 1e-12 * want.norm(), "{f} vs {want}");
    assert_eq!(xi, xi1);
    assert!(
        want.norm() > p.friction * fn_abs,
        "the case must have the sum above the cap"
    );
    let mut xi_e = xi0;
    let f_e = mindlin_tangential(&p, sqrt_rd, m_eff, &v, fn_abs, dt, &mut xi_e);
    assert!(
        (f_e.norm() / (p.friction * fn_abs) - 1.0).abs() <= 1e-12,
        "the engine caps the sum"
    );
    // Sliding: the spring above the cap.
    let mut xi = Vec3::new(0.0, 1.0, 0.0) * (3.0 * p.friction * fn_abs / k_t);
    let f = mindlin_tangential_spring_capped(&p, sqrt_rd, m_eff, &v, fn_abs, dt, &mut xi);
    assert!((f.norm() / (p.friction * fn_abs) - 1.0).abs() <= 1e-12);
    assert!(
        (f + k_t * xi).norm() <= 1e-12 * f.norm(),
        "the force is the rescaled spring's alone"
    );
}

fn incline_drift(rolling: Rolling, mu_r: f64, angle_deg: f64) -> f64 {
    let a = angle_deg.to_radians();
    let g = Vec3::new(9.81 * a.sin(), 0.0, -9.81 * a.cos());
    let mut w = rolling_world(rolling, mu_r, g);
    settled_sphere(&mut w);
    let x0 = w.particles.pos[0].x;
    w.step(50_000).unwrap(); // 0.1 s more
    (w.particles.pos[0].x - x0).abs()
}

#[test]
fn epsd_holds_a_sphere_on_an_incline_below_its_rolling_angle() {
    let mu_r = 0.1; // rolling resistance angle atan(0.1) = 5.7°
    let held = incline_drift(Rolling::Epsd { damping: 0.3 }, mu_r, 3.0);
    let rolls = incline_drift(Rolling::Epsd { damping: 0.3 }, mu_r, 9.0);
    let free = incline_drift(Rolling::None, mu_r, 3.0);
    assert!(
        held < 1e-7,
        "EPSD below the rolling angle drifted {held:e} m"
    );
    assert!(
        rolls > 1e-4,
        "EPSD above the rolling angle should roll, moved {rolls:e} m"
    );
    assert!(
        free > 1e-4,
        "without rolling resistance the sphere rolls, moved {free:e} m"
    );
}

/// A small mixed bed; returns the final state bits.
fn bed(effects: Effects, mu: f64, mu_r: f64) -> (Vec<Vec3>, Vec<Vec3>, usize) {
    let mut w = study_world(2e-6, Vec3::new(0.0, 0.0, -9.81), 0.5, mu, 0.15, mu);
    w.set_pair(
        0,
        0,
        PairSpec::new(0.15, mu).unwrap().with_rolling(mu_r).unwrap(),
    )
    .unwrap();
    w.set_pair(
        0,
        1,
        PairSpec::new(0.5, mu).unwrap().with_rolling(mu_r).unwrap(),
    )
    .unwrap();
    w.set_effects(effects).unwrap();
    let s = [
        w.add_shape(Shape::Superquadric(Superquadric::cube(R, 6.0).unwrap())),
        w.add_shape(Shape::MultiSphere(
            MultiSphere::cube(2, 2.0 * R, false).unwrap(),
        )),
        w.add_shape(Shape::Sphere(Sphere::new(R).unwrap())),
    ];
    for k in 0..12 {
        let pos = Vec3::new(
            (k % 4) as f64 * 1.9 * R,
            (k / 4) as f64 * 1.9 * R,
            1.2 * R + (k % 3) as f64 * 1e-5,
        );
        let q = Quat::from_scaled_axis(Vec3::new(0.1 * k as f64, 0.2, -0.1));
        w.add_particle(
            s[k % 3],
            0,
            pos,
            q,
            Vec3::new(0.01, -0.02, 0.0),
            Vec3::new(1.0, 2.0, 3.0),
        )
        .unwrap();
    }
    floor(&mut w);
    w.step(300).unwrap();
    (
        w.particles.pos.clone(),
        w.particles.omega.clone(),
        w.history.tangential().len(),
    )
}

#[test]
fn effects_on_but_zero_equal_effects_off() {
    let full = Effects::default();
    let no_t = Effects {
        tangential: Tangential::None,
        ..full
    };
    let (a, wa, ha) = bed(full, 0.0, 0.0);
    let (b, wb, hb) = bed(no_t, 0.0, 0.0);
    assert!(ha > 0, "history stored when the model has it");
    assert_eq!(hb, 0, "no history without a tangential model");
    assert_eq!(
        (a, wa),
        (b, wb),
        "μ = 0 with history equals no tangential model, bit for bit"
    );
    let cdt = Effects {
        rolling: Rolling::Cdt,
        ..full
    };
    let epsd = Effects {
        rolling: Rolling::Epsd { damping: 0.3 },
        ..full
    };
    let base = bed(full, 0.5, 0.0);
    assert_eq!(
        bed(cdt, 0.5, 0.0),
        base,
        "CDT with μ_r = 0 equals no rolling model"
    );
    assert_eq!(
        bed(epsd, 0.5, 0.0),
        base,
        "EPSD with μ_r = 0 equals no rolling model"
    );
    assert_ne!(
        bed(cdt, 0.5, 0.05),
        base,
        "a non-zero μ_r changes the motion"
    );
}

#[test]
fn rotation_off_integrates_no_rotation() {
    let off = Effects {
        rotation: false,
        ..Effects::default()
    };
    let (_, w_off, _) = bed(off, 0.5, 0.0);
    // Angular velocities are never integrated: they stay at their initial values.
    assert!(w_off.iter().all(|w| *w == Vec3::new(1.0, 2.0, 3.0)));
}

/// A re-evaluation at an unchanged time (what every set_* call causes before the next step) must
/// not advance the tangential spring. A sphere held in x, y and rotation sits on a floor that
/// slides along x at v: its spring stretches by exactly v × (time elapsed), whether the run is
/// one `step(n)` or n single steps with a no-op `set_pair` before each (the spring used to
/// advance by v dt once more at each re-evaluation: twice the stretch here).
#[test]
fn re_evaluation_after_a_no_op_set_does_not_advance_the_springs() {
    let (v, steps) = (5e-5, 400);
    let run = |interrupted: bool| {
        let mut w = rolling_world(Rolling::None, 0.0, Vec3::new(0.0, 0.0, -9.81));
        settled_sphere(&mut w);
        w.set_locks(0, dem_shapes::dynamics::DofLocks(0b1011))
            .unwrap(); // x, y, rotation
        let motion =
            dem_shapes::apparatus::WallMotion::constant(Vec3::new(v, 0.0, 0.0), Vec3::zeros());
        w.set_wall_motion(0, motion, Vec3::zeros()).unwrap();
        w.step(1).unwrap(); // the spring starts from this evaluation (v_t = 0 before)
        let h0 = w.history.tangential().to_vec()[0].1.x;
        let spec = PairSpec::new(0.5, 0.9).unwrap();
        for _ in 0..steps {
            if interrupted {
                w.set_pair(0, 1, spec).unwrap();
                w.step(1).unwrap();
            }
        }
        if !interrupted {
            w.step(steps).unwrap();
        }
        (w.history.tangential().to_vec()[0].1.x - h0, w)
    };
    let expected = v * steps as f64 * 2e-6;
    for interrupted in [false, true] {
        let (stretch, w) = run(interrupted);
        assert!(
            (stretch.abs() / expected - 1.0).abs() < 1e-6,
            "interrupted = {interrupted}: spring stretch {stretch} vs v t = {expected}"
        );
        // Sticking, not sliding: the spring force stays below the Coulomb limit.
        let c = &w.contacts[0];
        assert!(c.force.x.abs() < 0.9 * c.force.z.abs());
    }
}

/// Springs are found again through each parallel task's narrowed stretch of last step's lists
/// (`block_starts`, `HistoryView::blocks`) in a scene of many tasks, not only one: 600 held sphere
/// pairs (1800 springs, 1200 wall candidates, so several blocks of the contact pass) on a floor
/// sliding along x at 2u. Each pair's sphere A moves at u and its sphere B is still, so every
/// pair spring stretches by u t, A's wall spring by u t and B's by 2u t. A spring not found again
/// would restart from zero and miss its stretch by almost all of it.
#[test]
fn springs_are_carried_over_in_every_parallel_task() {
    let (u, steps, dt) = (1e-5, 500u64, 2e-6);
    let delta = 1e-3 * R; // every overlap; u t = 1e-2 δ keeps every spring sticking
    let mut w = rolling_world(Rolling::None, 0.0, Vec3::zeros());
    let ball = Shape::Sphere(Sphere::new(R).unwrap());
    for k in 0..600 {
        let a = Vec3::new(
            (k % 25) as f64 * 4.0 * R,
            (k / 25) as f64 * 6.0 * R,
            R - delta,
        );
        let b = a + Vec3::new(0.0, 2.0 * R - delta, 0.0);
        add(
            &mut w,
            ball.clone(),
            a,
            Quat::identity(),
            Vec3::new(u, 0.0, 0.0),
        );
        add(&mut w, ball.clone(), b, Quat::identity(), Vec3::zeros());
    }
    floor(&mut w);
    for i in 0..w.particles.len() {
        // Held in every degree of freedom: the velocities stay as given.
        w.set_locks(i, dem_shapes::dynamics::DofLocks(0b1111))
            .unwrap();
    }
    let slide =
        dem_shapes::apparatus::WallMotion::constant(Vec3::new(2.0 * u, 0.0, 0.0), Vec3::zeros());
    w.set_wall_motion(0, slide, Vec3::zeros()).unwrap();
    w.step(1).unwrap(); // the springs start from this evaluation
    let start = w.history.tangential().to_vec();
    w.step(steps).unwrap();
    let end = w.history.tangential().to_vec();
    assert_eq!(start.len(), 1800, "every contact has a spring");
    assert_eq!(end.len(), 1800);
    let t = steps as f64 * dt;
    for ((k0, h0), (k1, h1)) in start.iter().zip(&end) {
        assert_eq!(k0, k1);
        let rate = match (k1.is_wall(), k1.a % 2) {
            (false, _) | (true, 0) => u,
            _ => 2.0 * u,
        };
        let stretch = (h1 - h0).norm();
        assert!(
            (stretch / (rate * t) - 1.0).abs() < 1e-3,
            "{k1:?}: spring stretched {stretch:e} m, expected {:e} m",
            rate * t
        );
    }
}
