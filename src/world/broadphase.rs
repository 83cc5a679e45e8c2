//! Broad phase: a uniform cell grid sized by the largest bounding radius plus the skin. Returns
//! the pairs (i < j) whose bounding spheres come within `skin` of each other, sorted; the
//! neighbour list (`neighbours.rs`) keeps them until a particle has moved more than skin / 2.

use super::World;
use crate::math::Vec3;
use rayon::prelude::*;

fn cell_of(p: &Vec3, inv_h: f64) -> (i64, i64, i64) {
    (
        (p.x * inv_h).floor() as i64,
        (p.y * inv_h).floor() as i64,
        (p.z * inv_h).floor() as i64,
    )
}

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
    let h = (2.0 * rmax + skin) * (1.0 + 1e-9);
    let inv_h = 1.0 / h;
    let mut cells: Vec<((i64, i64, i64), u32)> = (0..n)
        .map(|i| (cell_of(&p.pos[i], inv_h), i as u32))
        .collect();
    cells.par_sort_unstable();
    let keys: Vec<(i64, i64, i64)> = cells.iter().map(|c| c.0).collect();
    let per: Vec<Vec<(u32, u32)>> = (0..n)
        .into_par_iter()
        .map(|i| {
            let c = cell_of(&p.pos[i], inv_h);
            let mut out = Vec::new();
            for dx in -1..=1 {
                for dy in -1..=1 {
                    for dz in -1..=1 {
                        let key = (c.0 + dx, c.1 + dy, c.2 + dz);
                        let start = keys.partition_point(|k| *k < key);
                        let mut s = start;
                        while s < n && keys[s] == key {
                            let j = cells[s].1 as usize;
                            if j > i {
                                let rr = radius[i] + radius[j] + skin;
                                if (p.pos[j] - p.pos[i]).norm_squared() < rr * rr {
                                    out.push((i as u32, j as u32));
                                }
                            }
                            s += 1;
                        }
                    }
                }
            }
            out.sort_unstable();
            out
        })
        .collect();
    per.into_iter().flatten().collect()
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
