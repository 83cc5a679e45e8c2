//! Step cost against particle count, ~1e3 … 2e5 particles (issue 3, item 1):
//!     cargo run --release --example scaling -- [label] [relax steps] [timed steps] [k,k,...] [rounds]
//! The 10 × 10 × 9 cost bed of `label` (spheres by default) is settled once (30 000 steps, kept
//! under target/bench_beds) and laid k × k times side by side (900 · k² particles, the same depth
//! and packing); each size relaxes `relax` steps (the seams and the contact history). Then every
//! size is timed in `rounds` interleaved rounds (default 7): one window of `timed` steps (at least
//! 2e6 particle-steps) per size and round, the sizes in a rotated order each round, and each
//! size's median over the rounds. The machine's noise comes in epochs of seconds to minutes;
//! measured one size after the other, an epoch that falls on some sizes only can show as growth
//! (or flatness) with n. Interleaved, every size sees the same epochs. Run it with RAYON_NUM_THREADS=1 and 2
//! (and two 1-thread copies at once) for the thread speed-up against the machine's own
//! two-process throughput (scripts/scaling.sh does all three).

#[path = "../benches/common/mod.rs"]
pub mod common;

use dem_shapes::world::World;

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

/// One tiled bed being timed: its world, the steps of one window, and what the windows saw.
pub struct Bed {
    pub w: World,
    pub timed: u64,
    builds: u64,
    /// µs per particle-step of each window timed so far.
    pub windows: Vec<f64>,
}

impl Bed {
    /// Tile the settled `base` k × k and relax it; a window is `timed` steps, at least
    /// `min_particle_steps` / n.
    pub fn new(
        label: &str,
        base: &World,
        dims: (usize, usize, usize),
        k: usize,
        relax: u64,
        timed: u64,
        min_particle_steps: u64,
    ) -> Bed {
        let mut w = common::tiled(label, base, dims, k);
        w.step(relax).unwrap();
        w.stats = Default::default();
        let builds = w.neighbours.builds;
        let timed = timed.max(min_particle_steps / w.particles.len() as u64);
        Bed {
            w,
            timed,
            builds,
            windows: Vec::new(),
        }
    }

    /// Time one window: µs per particle-step.
    pub fn window(&mut self) -> f64 {
        let t = std::time::Instant::now();
        self.w.step(self.timed).unwrap();
        let us =
            t.elapsed().as_secs_f64() * 1e6 / (self.w.particles.len() as f64 * self.timed as f64);
        self.windows.push(us);
        us
    }

    /// The median window, and the bed's contacts and builds per window (at least one window
    /// must have been timed).
    pub fn size(&self) -> Size {
        let mut us = self.windows.clone();
        us.sort_by(f64::total_cmp);
        let n = self.w.particles.len();
        Size {
            n,
            us: us[us.len() / 2],
            contacts_per_particle: self.w.stats.contacts as f64 / n as f64,
            builds: (self.w.neighbours.builds - self.builds) / us.len() as u64,
        }
    }
}

/// Every bed timed once per round, in an order rotated by one each round.
pub fn interleaved(beds: &mut [Bed], rounds: usize) {
    for r in 0..rounds {
        for i in 0..beds.len() {
            beds[(i + r) % beds.len()].window();
        }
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
    let rounds: usize = args.get(5).and_then(|s| s.parse().ok()).unwrap_or(7).max(1);
    let base = common::settled_bed(label, BASE);
    // Small beds step more often: every window holds at least 2e6 particle-steps.
    let mut beds: Vec<Bed> = ks
        .iter()
        .map(|&k| Bed::new(label, &base, BASE, k, relax, timed, 2_000_000))
        .collect();
    interleaved(&mut beds, rounds);
    let sizes: Vec<Size> = beds.iter().map(Bed::size).collect();
    for s in &sizes {
        println!(
            "scaling: {label} n={} us_per_particle_step={:.4} contacts_per_particle={:.2} builds={}",
            s.n, s.us, s.contacts_per_particle, s.builds
        );
    }
    let (lo, hi) = sizes.iter().fold((f64::INFINITY, 0f64), |(lo, hi), s| {
        (lo.min(s.us), hi.max(s.us))
    });
    println!(
        "scaling: {label} rounds={rounds} largest/smallest={:.3}",
        hi / lo
    );
    for b in &beds {
        let w: Vec<String> = b.windows.iter().map(|u| format!("{u:.4}")).collect();
        println!("windows: n={} {}", b.w.particles.len(), w.join(" "));
    }
}
