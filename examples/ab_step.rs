//! Steps an engine checkpoint and reports a digest of the state it reaches, so that two builds
//! can be compared on the same bed, bit for bit and in time:
//!
//!     cargo run --release --example ab_step -- CKPT STEPS [ROUNDS]
//!
//! Each round loads CKPT afresh, steps it STEPS times and prints one line:
//! `ab_step: <crc32 of the state> <µs per particle-step> <particles> <contacts>`.
//! The state hashed is every particle's position, velocity, angular velocity and quaternion, in
//! particle order, as little-endian f64 bytes: equal digests mean bit-identical trajectories.
//! `scripts/ab.sh` runs two builds' binaries of this example interleaved and takes medians.

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 3 {
        eprintln!("usage: ab_step CKPT STEPS [ROUNDS]");
        std::process::exit(2);
    }
    let path = std::path::PathBuf::from(&args[1]);
    let steps: u64 = args[2].parse().expect("STEPS must be a whole number");
    let rounds: u32 = args
        .get(3)
        .map_or(1, |s| s.parse().expect("ROUNDS: a whole number"));
    for _ in 0..rounds {
        let mut w = dem_shapes::world::World::load_checkpoint(&path).unwrap_or_else(|e| {
            eprintln!("ab_step: cannot load {path:?}: {e}");
            std::process::exit(1)
        });
        // Steps only: no stability checks (they read the state and change nothing, but cost
        // time that a build without them would not spend).
        w.time_step_mut()
            .set_policy(dem_shapes::world::TimeStepPolicy::Fixed)
            .expect("fixed is always valid");
        let t = std::time::Instant::now();
        w.step(steps).expect("step failed");
        let secs = t.elapsed().as_secs_f64();
        let p = &w.particles;
        let mut h = crc32fast::Hasher::new();
        for i in 0..p.len() {
            for v in [&p.pos[i], &p.vel[i], &p.omega[i]] {
                for c in v.iter() {
                    h.update(&c.to_le_bytes());
                }
            }
            for c in p.quat[i].coords.iter() {
                h.update(&c.to_le_bytes());
            }
        }
        let n = p.len().max(1) as f64;
        println!(
            "ab_step: {:08x} {:.4} {} {}",
            h.finalize(),
            secs / (n * steps.max(1) as f64) * 1e6,
            p.len(),
            w.contacts.len()
        );
    }
}
