//! The contacts one particle of a world has, found outside a step as the contact detector finds
//! them: its neighbours from a cell grid of particles (periodic-aware), bounding spheres first,
//! then the narrow phase (`pair_geometry`, `wall_geometry`). Random insertion tests candidates
//! with it; the initial-overlap check measures added particles with it.

use crate::contact::sub_contact::Sub;
use crate::math::Vec3;
use crate::pipeline::grid::{Cell, Grid};
use crate::pipeline::history::Cursor;
use crate::pipeline::narrow::{pair_geometry, wall_geometry};
use crate::world::settings::StepStats;
use crate::world::world::World;
use std::collections::HashMap;
use std::ops::ControlFlow;

/// Particles of a world filed by the cell of their centre, on a grid whose cells are at least
/// twice the largest bounding radius wide: a particle's bounding sphere can only meet those of
/// the particles in the 3 × 3 × 3 block around its cell.
pub(crate) struct ProbeCells {
    grid: Grid,
    cells: HashMap<Cell, Vec<u32>>,
}

impl ProbeCells {
    /// An empty filing for particles of bounding radius at most `rmax`.
    pub fn new(w: &World, rmax: f64) -> Self {
        ProbeCells {
            grid: Grid::new(2.0 * rmax, &w.periodic),
            cells: HashMap::new(),
        }
    }

    /// File particle `k` of `w`.
    pub fn insert(&mut self, w: &World, k: usize) {
        let cell = self.grid.cell(&w.particles.pos[k]);
        self.cells.entry(cell).or_default().push(k as u32);
    }

    /// For each filed particle k < m whose bounding sphere meets particle m's and that the
    /// narrow phase finds in contact with m, call `f(k, subs)` with the pair's sub-contacts
    /// (`pair_geometry` for the pair (k, m)), cell by cell in the block's sorted order, each
    /// cell in filing order, until `f` breaks. `subs` is scratch.
    pub fn for_each_contact(
        &self,
        w: &World,
        m: usize,
        subs: &mut Vec<Sub>,
        stats: &mut StepStats,
        mut f: impl FnMut(usize, &[Sub]) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        let p = &w.particles;
        let xm = p.pos[m];
        let rm = w.shapes[p.shape[m] as usize].bounding_radius;
        let (block, nb) = self.grid.block(&self.grid.cell(&xm));
        for key in &block[..nb] {
            let Some(list) = self.cells.get(key) else {
                continue;
            };
            for &k in list {
                let k = k as usize;
                if k >= m {
                    continue;
                }
                let rk = w.shapes[p.shape[k] as usize].bounding_radius;
                let mut d = xm - p.pos[k];
                let shift = w.periodic.shift(&d);
                d += shift;
                if d.norm() >= rm + rk {
                    continue;
                }
                subs.clear();
                pair_geometry(
                    w,
                    &mut Cursor::new(&[]),
                    // A lookup per pair (the pairs come in no key order).
                    &mut Cursor::shared(&w.separations),
                    k,
                    m,
                    &shift,
                    subs,
                    stats,
                    None,
                );
                if !subs.is_empty() {
                    f(k, subs)?;
                }
            }
        }
        ControlFlow::Continue(())
    }
}

/// For each active wall the narrow phase finds in contact with particle m, in wall order, call
/// `f(wall, subs)` with the sub-contacts (`wall_geometry`), until `f` breaks. `subs` is scratch.
pub(crate) fn for_each_wall_contact(
    w: &World,
    m: usize,
    subs: &mut Vec<Sub>,
    mut f: impl FnMut(usize, &[Sub]) -> ControlFlow<()>,
) -> ControlFlow<()> {
    let x: Vec3 = w.particles.pos[m];
    let r = w.shapes[w.particles.shape[m] as usize].bounding_radius;
    for wi in 0..w.walls.len() {
        if w.walls[wi].may_touch(&x, r) {
            subs.clear();
            wall_geometry(w, m, wi, subs);
            if !subs.is_empty() {
                f(wi, subs)?;
            }
        }
    }
    ControlFlow::Continue(())
}
