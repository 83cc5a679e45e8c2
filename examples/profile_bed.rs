//! Steps the cost bed of one shape (for profilers):
//!     cargo run --release --example profile_bed -- SQ(N4) 3000 500
//! With `PROFILE_BED_CKPT=FILE` the settled bed is loaded from FILE if it exists (the settle
//! count is then ignored) and saved there otherwise, so that two builds can be compared from
//! the same packing (e.g. by instruction counts under `perf stat` or callgrind).
//! `PROFILE_BED_DIMS=32,32,20` steps the large (20 480-particle) bed instead; with
//! `PROFILE_BED_STATS` set the step counters and the neighbour-list builds are printed.

#[path = "../benches/common/mod.rs"]
mod common;

/// µs per particle-step, contacts per particle, Newton solves and iterations per solve in the
/// last timed step.
pub fn run(
    label: &str,
    dims: (usize, usize, usize),
    settle: u64,
    timed: u64,
) -> (f64, f64, usize, f64) {
    let ckpt = std::env::var_os("PROFILE_BED_CKPT").map(std::path::PathBuf::from);
    let mut w = match &ckpt {
        Some(p) if p.exists() => {
            let w = dem_shapes::world::World::load_checkpoint(p).unwrap();
            let n = dims.0 * dims.1 * dims.2;
            assert_eq!(
                w.particles.len(),
                n,
                "PROFILE_BED_CKPT {p:?} holds another bed ({} particles, not {n})",
                w.particles.len()
            );
            w
        }
        _ => {
            let mut w = common::bed(label, dims);
            w.step(settle).unwrap();
            if let Some(p) = &ckpt {
                w.save_checkpoint(p).unwrap();
            }
            w
        }
    };
    w.stats = Default::default();
    let t = std::time::Instant::now();
    w.step(timed).unwrap();
    let dt = t.elapsed().as_secs_f64();
    if std::env::var_os("PROFILE_BED_STATS").is_some() {
        eprintln!("{:?} builds {}", w.stats, w.neighbours.builds);
    }
    let n = w.particles.len() as f64;
    (
        dt / (n * timed as f64) * 1e6,
        w.stats.contacts as f64 / n,
        w.stats.newton_solves,
        w.stats.newton_iterations as f64 / w.stats.newton_solves.max(1) as f64,
    )
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let label = args.get(1).map(String::as_str).unwrap_or("SQ(N4)");
    let settle: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(3000);
    let timed: u64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(500);
    // PROFILE_BED_DIMS=nx,ny,nz for another lattice (the large cost bed: 32,32,20).
    let dims = match std::env::var("PROFILE_BED_DIMS") {
        Ok(s) => {
            let v: Vec<usize> = s.split(',').filter_map(|x| x.trim().parse().ok()).collect();
            assert!(v.len() == 3, "PROFILE_BED_DIMS = {s:?}: must be nx,ny,nz");
            (v[0], v[1], v[2])
        }
        Err(_) => (15, 15, 9),
    };
    let (us, cpp, solves, its) = run(label, dims, settle, timed);
    println!(
        "profile_bed: {label} {us:.3} us/particle-step, {cpp:.2} contacts/particle, {solves} newton solves, {its:.2} it/solve"
    );
}
