//! The stability limit of the time step (damping and stiffness), from the live contacts.
//!
//! The Rayleigh time bounds the elastic part of the time step by one sphere's wave speed. It
//! does not see damping, and damping has its own explicit limit: in velocity Verlet the
//! damping force is evaluated at the half-kicked velocity, so a mode damped at rate λ (1/s) is
//! multiplied by 1 − λ dt each step and grows, alternating in sign, once λ dt > 2. A cluster
//! has many sub-sphere contacts in parallel (a face of MS(64) holds 16 against a neighbour's
//! face), each damped with the cluster pair's effective mass, so its rate is the sum of all of
//! them; with the study's e = 0.15 (β = −0.52) a loaded MS(64) packing crossed the limit at
//! 0.18 of the sub-sphere's Rayleigh time, and a cluster spun up to 1000 rad/s in 100 steps
//! (ARCHITECTURE.md, on the time step's second limit).
//!
//! The estimate: each contact c acts on the relative velocity (or displacement) at its point
//! with γ_n n nᵀ + γ_t (1 − n nᵀ) (damping) or S_n n nᵀ + k_t (1 − n nᵀ) (stiffness), the
//! LIGGGHTS coefficients of the normal model (`force::normal_model`, the one the force kernel
//! uses) and of `force::mindlin` at the contact's overlap.
//! Summed over the contacts and mapped to the particles' six velocities, that is the damping
//! operator C and the stiffness operator K of the linearised packing; the largest eigenvalues
//! λ_C of M⁻¹C (1/s) and λ_K of M⁻¹K (ω², 1/s²) come from power iteration (their vectors are
//! similar to symmetric ones, so the Rayleigh quotient in the mass norm converges from below).
//! For one mode ẍ = −ω² x − c ẋ the velocity-Verlet step (force at the half-kicked velocity)
//! has the amplification matrix [[1, dt], [−ω² dt, 1 − c dt − ω² dt²]]; Jury's test gives
//! stability iff c dt < 2 and ω² dt² + 2 c dt < 4. With λ_K and λ_C in place of ω² and c
//! (each the largest over all modes, so the pair is a bound for any one mode) the limit is
//! the positive root of λ_K dt² + 2 λ_C dt = 4.

use super::narrow::is_ms;
use crate::force::damping::damping;
use crate::force::mindlin::tangential_stiffness;
use crate::force::ms_rule::ms_scale;
use crate::force::normal_model::{Hertz, NormalModel};
use crate::force::reduced::reduced;
use crate::math::Vec3;
use crate::world::effects::Tangential;
use crate::world::world::World;

/// The largest rates of the linearised packing at the last force evaluation and the time step
/// they allow (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StabilityLimit {
    /// λ_C, the largest damping rate (1/s); 0 without contacts.
    pub damping_rate: f64,
    /// λ_K, the largest squared angular frequency (1/s²); 0 without contacts.
    pub stiffness_rate: f64,
    /// The positive root of λ_K dt² + 2 λ_C dt = 4 (∞ without contacts).
    pub dt_limit: f64,
}

/// One contact as the linearised operators see it.
struct Link {
    i: usize,
    /// None for a wall.
    j: Option<usize>,
    ri: Vec3,
    rj: Vec3,
    n: Vec3,
    /// (normal, tangential) coefficients: damping, stiffness.
    c: (f64, f64),
    k: (f64, f64),
}

/// A vector over the particles' velocities: (linear, angular) per particle.
type Gen = Vec<[Vec3; 2]>;

const ITERATIONS: usize = 60;

impl World {
    /// The contacts of the last force evaluation as links, with the coefficients of the normal
    /// model `N` (the force kernel's, `pipeline/step.rs`).
    fn stability_links<N: NormalModel>(&self) -> Vec<Link> {
        let p = &self.particles;
        let tangential = !matches!(self.effects.tangential, Tangential::None);
        let recs: Vec<_> = self.contacts.iter().collect();
        let mut links = Vec::with_capacity(recs.len());
        let mut k = 0;
        while k < recs.len() {
            // The records of one pair are adjacent (key order): scaled as the force pass does.
            let (a, b) = (recs[k].key.a, recs[k].key.b);
            let end = k + recs[k..]
                .iter()
                .take_while(|r| r.key.a == a && r.key.b == b)
                .count();
            let ms_pair =
                is_ms(self, a as usize) || (!recs[k].key.is_wall() && is_ms(self, b as usize));
            let scale = ms_scale(self.settings.ms_rule, ms_pair, end - k);
            for r in &recs[k..end] {
                let i = r.key.a as usize;
                let g = &r.geom;
                let wall = r.key.is_wall();
                let (mat_b, m_b, j) = if wall {
                    let wi = r.key.wall_index();
                    (self.walls[wi].material, f64::INFINITY, None)
                } else {
                    let j = r.key.b as usize;
                    (p.material[j], p.mass[j], Some(j))
                };
                let params = self
                    .materials
                    .params(p.material[i] as usize, mat_b as usize);
                let m_eff = reduced(p.mass[i], m_b);
                let sqrt_rd = (g.effective_radius() * g.overlap.max(0.0)).sqrt();
                // The force laws' own stiffnesses (the normal model's incremental one) and damping.
                let k_n = N::stiffness(params, sqrt_rd);
                let k_t = if tangential {
                    tangential_stiffness(params, sqrt_rd)
                } else {
                    0.0
                };
                let c_n = N::damping(params, k_n, m_eff);
                let c_t = damping(params.beta, k_t, m_eff);
                let rj = match j {
                    Some(j) => {
                        let mut d = g.point - p.pos[j];
                        if self.periodic.any() {
                            d += self.periodic.shift(&d);
                        }
                        d
                    }
                    None => Vec3::zeros(),
                };
                links.push(Link {
                    i,
                    j,
                    ri: g.point - p.pos[i],
                    rj,
                    n: g.normal,
                    c: (c_n * scale, c_t * scale),
                    k: (k_n * scale, k_t * scale),
                });
            }
            k = end;
        }
        links
    }

    /// y = M⁻¹ A u for the (positive semi-definite) operator A with per-contact coefficients `coef`.
    fn apply_operator(&self, links: &[Link], coef: impl Fn(&Link) -> (f64, f64), u: &Gen) -> Gen {
        let rot = self.effects.rotation;
        let at = |x: &[Vec3; 2], r: &Vec3| {
            if rot {
                x[0] + x[1].cross(r)
            } else {
                x[0]
            }
        };
        let mut y: Gen = vec![[Vec3::zeros(); 2]; u.len()];
        for l in links {
            let mut g = -at(&u[l.i], &l.ri);
            if let Some(j) = l.j {
                g += at(&u[j], &l.rj);
            }
            let (a_n, a_t) = coef(l);
            let gn = l.n * l.n.dot(&g);
            // The contact's force on B is −f, on A +f; A u is minus the generalised force.
            let f = gn * a_n + (g - gn) * a_t;
            y[l.i][0] -= f;
            y[l.i][1] -= l.ri.cross(&f);
            if let Some(j) = l.j {
                y[j][0] += f;
                y[j][1] += l.rj.cross(&f);
            }
        }
        let p = &self.particles;
        for (i, yi) in y.iter_mut().enumerate() {
            yi[0] /= p.mass[i];
            if rot {
                let q = &p.quat[i];
                yi[1] = q.transform_vector(
                    &q.inverse_transform_vector(&yi[1])
                        .component_div(&p.inertia[i]),
                );
            } else {
                yi[1] = Vec3::zeros();
            }
        }
        y
    }

    /// u · M v (the mass inner product).
    fn mass_dot(&self, u: &Gen, v: &Gen) -> f64 {
        let p = &self.particles;
        let rot = self.effects.rotation;
        u.iter()
            .zip(v)
            .enumerate()
            .map(|(i, (a, b))| {
                let mut s = p.mass[i] * a[0].dot(&b[0]);
                if rot {
                    let q = &p.quat[i];
                    let (ab, bb) = (
                        q.inverse_transform_vector(&a[1]),
                        q.inverse_transform_vector(&b[1]),
                    );
                    s += ab.component_mul(&p.inertia[i]).dot(&bb);
                }
                s
            })
            .sum()
    }

    /// The largest eigenvalue of M⁻¹ A by power iteration from a fixed start vector.
    fn largest_rate(&self, links: &[Link], coef: impl Fn(&Link) -> (f64, f64) + Copy) -> f64 {
        let n = self.particles.len();
        // A start with a component along every mode (no symmetry of the packing zeroes it).
        let mut u: Gen = (0..n)
            .map(|i| {
                let h = |k: usize| ((i * 6 + k) as f64 * 0.618_033_988_75).fract() - 0.5;
                [Vec3::new(h(0), h(1), h(2)), Vec3::new(h(3), h(4), h(5))]
            })
            .collect();
        let mut lambda = 0.0;
        for _ in 0..ITERATIONS {
            let norm = self.mass_dot(&u, &u).sqrt();
            if norm.is_nan() || norm <= 0.0 {
                return 0.0;
            }
            u.iter_mut().for_each(|x| {
                x[0] /= norm;
                x[1] /= norm;
            });
            let y = self.apply_operator(links, coef, &u);
            lambda = self.mass_dot(&u, &y);
            u = y;
        }
        lambda.max(0.0)
    }

    /// The stability limit of the time step at the contacts of the last force evaluation.
    pub fn stability_limit(&self) -> StabilityLimit {
        let links = self.stability_links::<Hertz>();
        if links.is_empty() {
            return StabilityLimit {
                damping_rate: 0.0,
                stiffness_rate: 0.0,
                dt_limit: f64::INFINITY,
            };
        }
        let c = self.largest_rate(&links, |l| l.c);
        let k = self.largest_rate(&links, |l| l.k);
        let dt_limit = if k > 0.0 {
            (-c + (c * c + 4.0 * k).sqrt()) / k
        } else if c > 0.0 {
            2.0 / c
        } else {
            f64::INFINITY
        };
        StabilityLimit {
            damping_rate: c,
            stiffness_rate: k,
            dt_limit,
        }
    }
}
