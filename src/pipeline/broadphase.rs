//! Broad phase: a uniform cell grid sized by the largest bounding radius plus the skin. Returns
//! the pairs (i < j) whose bounding spheres come within `skin` of each other, sorted; the
//! neighbour list (`neighbours.rs`) keeps them until a particle has moved more than skin / 2.
//! Periodic axes: the grid wraps its cell index and distances are minimum-image.

use super::grid::{Cell, Grid};
use crate::world::world::World;
use rayon::prelude::*;

pub(crate) fn candidate_pairs(world: &World, skin: f64) -> Vec<(u32, u32)> {
    let p = &world.particles;
    let n = p.len();
    if n < 2 {
        return Vec::new();
    }
    let radius: Vec<f64> = p
        .shape
        .iter()
        .map(|&s| world.shapes[s as usize].bounding_radius)
        .collect();
    let rmax = radius.iter().cloned().fold(0.0, f64::max);
    let per = &world.periodic;
    let grid = Grid::new((2.0 * rmax + skin) * (1.0 + 1e-9), per);
    let periodic = per.any();
    let mut cells: Vec<(Cell, u32)> = (0..n).map(|i| (grid.cell(&p.pos[i]), i as u32)).collect();
    cells.par_sort_unstable();
    let keys: Vec<Cell> = cells.iter().map(|c| c.0).collect();
    let per_particle: Vec<Vec<(u32, u32)>> = (0..n)
        .into_par_iter()
        .with_min_len(64)
        .map(|i| {
            let (block, nb) = grid.block(&grid.cell(&p.pos[i]));
            let mut out = Vec::new();
            for key in &block[..nb] {
                let start = keys.partition_point(|k| k < key);
                let mut s = start;
                while s < n && keys[s] == *key {
                    let j = cells[s].1 as usize;
                    if j > i {
                        let rr = radius[i] + radius[j] + skin;
                        let mut d = p.pos[j] - p.pos[i];
                        if periodic {
                            d += per.shift(&d);
                        }
                        if d.norm_squared() < rr * rr {
                            out.push((i as u32, j as u32));
                        }
                    }
                    s += 1;
                }
            }
            out.sort_unstable();
            out
        })
        .collect();
    per_particle.into_iter().flatten().collect()
}

/// Candidate (particle, wall) pairs: the bounding sphere comes within `skin` of the wall surface.
/// Parallel over particles; the result is in (particle, wall) order.
pub(crate) fn wall_candidates(world: &World, skin: f64) -> Vec<(u32, u32)> {
    let p = &world.particles;
    let per: Vec<Vec<(u32, u32)>> = (0..p.len())
        .into_par_iter()
        .with_min_len(256)
        .map(|i| {
            let r = world.shapes[p.shape[i] as usize].bounding_radius + skin;
            let mut out = Vec::new();
            for (w, wall) in world.walls.iter().enumerate() {
                if wall.may_touch(&p.pos[i], r) {
                    out.push((i as u32, w as u32));
                }
            }
            out
        })
        .collect();
    per.into_iter().flatten().collect()
}
