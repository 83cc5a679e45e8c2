//! The uniform cell grid of the broad phase and of insertion; a periodic axis wraps its cell
//! index.

use crate::apparatus::periodic::Periodic;
use crate::math::Vec3;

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
