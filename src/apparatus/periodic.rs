//! Periodic boundaries: the period of each axis, minimum-image shifts, and wrapping with image
//! counters (the cell grid of the broad phase and insertion, `pipeline/grid.rs`, wraps its
//! cell index on periodic axes).
//!
//! Convention: for a pair i < j, body B = j is seen at `pos[j] + shift`, with `shift` the
//! minimum-image multiple of the periods. Positions are wrapped into [lo, hi) after each drift
//! and `image` counts the periods a particle has crossed, so `pos + image · L` is continuous.
//! The period must be at least 2 × (2 r_max + skin), so that the minimum image of every pair
//! that can be in the neighbour list is unique.

use crate::math::Vec3;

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
