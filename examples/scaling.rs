//! Step cost against particle count, ~1e3 … 2e5 particles (issue 3, item 1):
//!     cargo run --release --example scaling -- [label] [relax steps] [timed steps] [k,k,...]
//! The 10 × 10 × 9 cost bed of `label` (spheres by default) is settled once (30 000 steps, kept
//! under target/bench_beds) and laid k × k times side by side (900 · k² particles, the same depth
//! and packing); each size relaxes `relax` steps (the seams and the contact history) and is then
//! timed (median of three windows of `timed` steps, at least 2e6 particle-steps each). Run it
//! with RAYON_NUM_THREADS=1 and 2 (and two 1-thread copies at once) for the thread speed-up
//! against the machine's own two-process throughput (scripts/scaling.sh does all three).

#[path = "../benches/common/mod.rs"]
pub mod common;

/// The base bed of the size study.
pub const BASE: (usize, usize, usize) = (10, 10, 9);

/// One size: particles, µs per particle-step, contacts per particle, neighbour-list builds per
/// timed window.
pub struct Size {
    pub n: usize,
    pub us: f64,
    pub contacts_per_particle: f64,
    pub builds: u64,
}

/// Tile the settled `base` k × k, relax, time three windows of `timed` steps (at least
/// `min_particle_steps` / n each; the median).
pub fn run(
    label: &str,
    base: &dem_shapes::world::World,
    dims: (usize, usize, usize),
    k: usize,
    relax: u64,
    timed: u64,
    min_particle_steps: u64,
) -> Size {
    let mut w = common::tiled(label, base, dims, k);
    w.step(relax).unwrap();
    w.stats = Default::default();
    let builds = w.neighbours.builds;
    let n = w.particles.len();
    let timed = timed.max(min_particle_steps / n as u64);
    let mut us: Vec<f64> = (0..3)
        .map(|_| {
            let t = std::time::Instant::now();
            w.step(timed).unwrap();
            t.elapsed().as_secs_f64() / (n as f64 * timed as f64) * 1e6
        })
        .collect();
    us.sort_by(f64::total_cmp);
    let us = us[1];
    Size {
        n,
        us,
        contacts_per_particle: w.stats.contacts as f64 / n as f64,
        builds: (w.neighbours.builds - builds) / 3,
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let label = args.get(1).map(String::as_str).unwrap_or("sphere");
    let relax: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(2000);
    let timed: u64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(500);
    let ks: Vec<usize> = match args.get(4) {
        Some(s) => s.split(',').filter_map(|x| x.trim().parse().ok()).collect(),
        None => vec![1, 2, 3, 5, 7, 10, 15],
    };
    let base = common::settled_bed(label, BASE);
    for k in ks {
        // Small beds step more often: every window holds at least 2e6 particle-steps.
        let s = run(label, &base, BASE, k, relax, timed, 2_000_000);
        println!(
            "scaling: {label} n={} us_per_particle_step={:.4} contacts_per_particle={:.2} builds={}",
            s.n, s.us, s.contacts_per_particle, s.builds
        );
    }
}
