//! Periodic boundaries: the period of each axis, minimum-image shifts, wrapping with image
//! counters, and the cell grid shared by the broad phase and insertion (periodic axes wrap their
//! cell index).
//!
//! Convention: for a pair i < j, body B = j is seen at `pos[j] + shift`, with `shift` the
//! minimum-image multiple of the periods. Positions are wrapped into [lo, hi) after each drift
//! and `image` counts the periods a particle has crossed, so `pos + image · L` is continuous.
//! The period must be at least 2 × (2 r_max + skin), so that the minimum image of every pair
//! that can be in the neighbour list is unique.

use super::World;
use crate::error::{DemError, DemResult};
use crate::math::Vec3;
use rayon::prelude::*;

/// The periodic axes of a world: `Some((lo, hi))` per periodic axis.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Periodic {
    pub axes: [Option<(f64, f64)>; 3],
}

impl Periodic {
    pub fn any(&self) -> bool {
        self.axes.iter().any(|a| a.is_some())
    }

    /// The period of axis `k` (None if not periodic).
    #[inline]
    pub fn length(&self, k: usize) -> Option<f64> {
        self.axes[k].map(|(lo, hi)| hi - lo)
    }

    /// The shift to add to B so that `d + shift` (d = x_B − x_A) is the minimum image.
    #[inline]
    pub fn shift(&self, d: &Vec3) -> Vec3 {
        let mut s = Vec3::zeros();
        for k in 0..3 {
            if let Some(l) = self.length(k) {
                s[k] = -l * (d[k] / l).round();
            }
        }
        s
    }

    /// The unwrapped position of a particle at `x` with image counter `image`.
    #[inline]
    pub fn unwrap(&self, x: &Vec3, image: &[i32; 3]) -> Vec3 {
        let mut u = *x;
        for k in 0..3 {
            if let Some(l) = self.length(k) {
                u[k] += image[k] as f64 * l;
            }
        }
        u
    }

    /// Wrap `x` into [lo, hi) on the periodic axes, counting the crossings in `image`.
    #[inline]
    pub fn wrap(&self, x: &mut Vec3, image: &mut [i32; 3]) {
        for k in 0..3 {
            if let Some((lo, hi)) = self.axes[k] {
                if x[k] < lo || x[k] >= hi {
                    let l = hi - lo;
                    let m = ((x[k] - lo) / l).floor();
                    x[k] -= m * l;
                    // Round-off can land exactly on hi.
                    if x[k] >= hi {
                        x[k] = lo;
                    }
                    image[k] += m as i32;
                }
            }
        }
    }
}

/// A uniform cell grid with cells at least `h` wide; a periodic axis has an integer number of
/// cells per period and wraps its index.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Grid {
    inv_h: [f64; 3],
    lo: [f64; 3],
    /// Cells per period (0: not periodic).
    count: [i64; 3],
}

pub(crate) type Cell = [i64; 3];

impl Grid {
    pub fn new(h: f64, per: &Periodic) -> Self {
        let mut g = Grid {
            inv_h: [1.0 / h; 3],
            lo: [0.0; 3],
            count: [0; 3],
        };
        for k in 0..3 {
            if let Some((lo, hi)) = per.axes[k] {
                let n = (((hi - lo) / h).floor() as i64).max(1);
                g.count[k] = n;
                g.lo[k] = lo;
                g.inv_h[k] = n as f64 / (hi - lo);
            }
        }
        g
    }

    #[inline]
    pub fn cell(&self, x: &Vec3) -> Cell {
        let mut c = [0i64; 3];
        for k in 0..3 {
            let i = ((x[k] - self.lo[k]) * self.inv_h[k]).floor() as i64;
            c[k] = if self.count[k] > 0 {
                i.rem_euclid(self.count[k])
            } else {
                i
            };
        }
        c
    }

    /// The distinct cells of the 3 × 3 × 3 block around `c`, sorted (a period of one or two
    /// cells would otherwise list a cell twice).
    pub fn block(&self, c: &Cell) -> ([Cell; 27], usize) {
        let mut out = [[0i64; 3]; 27];
        let mut n = 0;
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    let mut d = [c[0] + dx, c[1] + dy, c[2] + dz];
                    for (dk, &nk) in d.iter_mut().zip(&self.count) {
                        if nk > 0 {
                            *dk = dk.rem_euclid(nk);
                        }
                    }
                    out[n] = d;
                    n += 1;
                }
            }
        }
        out.sort_unstable();
        let mut m = 0;
        for k in 0..n {
            if m == 0 || out[k] != out[m - 1] {
                out[m] = out[k];
                m += 1;
            }
        }
        (out, m)
    }
}

impl World {
    /// Make `axis` (0, 1, 2 = x, y, z) periodic with period [lo, hi). Particles are wrapped into
    /// the period now (their image counters record it). Walls are not periodic.
    pub fn set_periodic(&mut self, axis: usize, lo: f64, hi: f64) -> DemResult<()> {
        if axis > 2 {
            return Err(DemError::invalid(
                "axis",
                axis,
                "must be 0, 1 or 2 (x, y, z)",
            ));
        }
        if !(lo.is_finite() && hi.is_finite() && hi > lo) {
            return Err(DemError::invalid(
                "hi",
                hi,
                &format!("must be finite and > lo = {lo}"),
            ));
        }
        let old = self.periodic.axes[axis];
        self.periodic.axes[axis] = Some((lo, hi));
        if let Err(e) = self.check_period() {
            self.periodic.axes[axis] = old;
            return Err(e);
        }
        self.wrap_positions();
        self.invalidate();
        Ok(())
    }

    /// Make `axis` non-periodic again (positions stay wrapped; the image counters are folded
    /// into the positions, so the unwrapped positions are kept).
    pub fn clear_periodic(&mut self, axis: usize) -> DemResult<()> {
        if axis > 2 {
            return Err(DemError::invalid(
                "axis",
                axis,
                "must be 0, 1 or 2 (x, y, z)",
            ));
        }
        if let Some(l) = self.periodic.length(axis) {
            let p = &mut self.particles;
            for (x, im) in p.pos.iter_mut().zip(p.image.iter_mut()) {
                x[axis] += im[axis] as f64 * l;
                im[axis] = 0;
            }
        }
        self.periodic.axes[axis] = None;
        self.invalidate();
        Ok(())
    }

    /// The interaction cut-off of the neighbour list: 2 r_max + skin.
    pub(crate) fn cutoff(&self) -> (f64, f64) {
        let rmax = self
            .particles
            .shape
            .iter()
            .map(|&s| self.shapes[s as usize].bounding_radius)
            .fold(0.0, f64::max);
        let skin = self.settings.skin_factor * rmax;
        (rmax, skin)
    }

    /// Refuse a period shorter than 2 × (2 r_max + skin): the minimum image would be ambiguous.
    pub(crate) fn check_period(&self) -> DemResult<()> {
        let (rmax, skin) = self.cutoff();
        let need = 2.0 * (2.0 * rmax + skin);
        for k in 0..3 {
            if let Some(l) = self.periodic.length(k) {
                if l < need {
                    return Err(DemError::invalid(
                        "period",
                        format!("{l} (axis {k})"),
                        &format!(
                            "must be >= 2 (2 r_max + skin) = {need} for the largest particle \
                             (bounding radius {rmax}, skin {skin})"
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// Wrap every position into the periodic box (after the drift).
    pub(crate) fn wrap_positions(&mut self) {
        if !self.periodic.any() {
            return;
        }
        let per = self.periodic;
        let p = &mut self.particles;
        p.pos
            .par_iter_mut()
            .zip(p.image.par_iter_mut())
            .with_min_len(super::step::PARTICLES_PER_TASK)
            .for_each(|(x, im)| per.wrap(x, im));
    }

    /// Positions with the periodic crossings undone (continuous in time).
    pub fn unwrapped_positions(&self) -> Vec<Vec3> {
        let p = &self.particles;
        p.pos
            .iter()
            .zip(&p.image)
            .map(|(x, im)| self.periodic.unwrap(x, im))
            .collect()
    }
}
