//! A world's periodic cell: making axes periodic or not, the period check, and wrapping the
//! positions into the cell.

use crate::error::{DemError, DemResult};
use crate::math::Vec3;
use crate::pipeline::task_size::PARTICLES_PER_TASK;
use crate::world::world::World;
use rayon::prelude::*;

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
            .with_min_len(PARTICLES_PER_TASK)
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
