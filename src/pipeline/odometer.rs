//! Each particle's odometer: the length of the path any of its points has travelled, summed
//! over the force evaluations (|Δc| + r θ per evaluation: Δc the centre's displacement, θ the
//! rotation angle, r the bounding radius). It only grows, so for any two evaluations t0 < t the
//! difference of a particle's readings bounds how far any of its points moved between them,
//! whatever happened in between (neighbour-list rebuilds included). The SQ–SQ separation budgets
//! are kept against it (see `contact/separation.rs`).

use super::task_size::PARTICLES_PER_TASK;
use crate::apparatus::periodic::Periodic;
use crate::math::{Quat, Vec3};
use crate::world::particles::Particles;
use rayon::prelude::*;

/// The odometers and the poses of the last reading. Not checkpointed: a loaded world starts
/// them afresh (and with them its budgets).
#[derive(Clone, Debug, Default)]
pub(crate) struct Odometer {
    pub reading: Vec<f64>,
    last_pos: Vec<Vec3>,
    last_quat: Vec<Quat>,
}

/// An upper bound on the rotation angle of the unit quaternion `r` = (w, v): 2 atan(|v| / |w|)
/// ≤ 2 |v| / |w| (tan x ≥ x), and π at most.
#[inline]
fn angle_bound(r: &Quat) -> f64 {
    let (w, v) = (r.scalar().abs(), r.imag().norm());
    if w > 0.5 {
        (2.0 * v / w).min(std::f64::consts::PI)
    } else {
        std::f64::consts::PI
    }
}

impl Odometer {
    /// Read the world's current poses: each odometer grows by the particle's move since the
    /// last reading. Returns false when the odometers started afresh (no earlier reading, or the
    /// particle count changed): readings from before are then void, and so are budgets kept
    /// against them.
    /// `bounding_radius[s]` is shape s's.
    pub fn advance(&mut self, p: &Particles, per: &Periodic, bounding_radius: &[f64]) -> bool {
        let n = p.len();
        if self.last_pos.len() != n || self.reading.len() != n {
            self.reading = vec![0.0; n];
            self.last_pos = p
                .pos
                .iter()
                .zip(&p.image)
                .map(|(x, im)| per.unwrap(x, im))
                .collect();
            self.last_quat = p.quat.clone();
            return false;
        }
        // One task per PARTICLES_PER_TASK particles, a plain loop each (`verlet_pass`).
        const C: usize = PARTICLES_PER_TASK;
        (
            p.pos.par_chunks(C),
            p.image.par_chunks(C),
            p.quat.par_chunks(C),
            p.shape.par_chunks(C),
            self.reading.par_chunks_mut(C),
            self.last_pos.par_chunks_mut(C),
            self.last_quat.par_chunks_mut(C),
        )
            .into_par_iter()
            .for_each(|(pos, image, quat, shape, reading, last_pos, last_quat)| {
                let now = pos.iter().zip(image).zip(quat).zip(shape);
                let last = reading.iter_mut().zip(last_pos).zip(last_quat);
                for ((((x, im), q), s), ((odo, x0), q0)) in now.zip(last) {
                    let x = per.unwrap(x, im);
                    let rb = bounding_radius[*s as usize];
                    *odo += (x - *x0).norm() + rb * angle_bound(&(q0.inverse() * q));
                    *x0 = x;
                    *q0 = *q;
                }
            });
        true
    }
}
