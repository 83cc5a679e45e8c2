//! One step of a ~2000-particle bed per shape, the same bed with leaner effect sets, and the
//! price of the time-step stability limit against a step.
//!
//!     cargo bench --bench step
//!
//! The beds are settled 30 000 steps (DEM_BENCH_SETTLE) once and kept under
//! target/bench_beds/ (see `common::settled_bed`): the first run settles them (minutes per
//! shape), later runs load them.

mod common;
use criterion::{criterion_group, criterion_main, Criterion};
use dem_shapes::world::{Effects, Rolling, Tangential};

fn bench_shapes(c: &mut Criterion) {
    let mut g = c.benchmark_group("step_2025");
    g.sample_size(20);
    for label in ["sphere", "SQ(N2)", "SQ(N4)", "SQ(N8)", "MS(8)", "MS(27)"] {
        let mut w = common::settled_bed(label, (15, 15, 9));
        g.bench_function(label, |b| b.iter(|| w.step(1).unwrap()));
    }
    g.finish();
}

fn bench_effects(c: &mut Criterion) {
    let mut g = c.benchmark_group("effects_2025");
    g.sample_size(20);
    for label in ["sphere", "SQ(N4)"] {
        let base = common::settled_bed(label, (15, 15, 9));
        let variants = [
            ("full", Effects::default()),
            (
                "frictionless",
                Effects {
                    tangential: Tangential::None,
                    ..Effects::default()
                },
            ),
            (
                "no_rotation",
                Effects {
                    rotation: false,
                    ..Effects::default()
                },
            ),
            (
                "epsd",
                Effects {
                    rolling: Rolling::Epsd { damping: 0.3 },
                    ..Effects::default()
                },
            ),
        ];
        for (name, eff) in variants {
            let mut w = base.clone();
            w.set_effects(eff).unwrap();
            g.bench_function(format!("{label}/{name}"), |b| b.iter(|| w.step(1).unwrap()));
        }
    }
    g.finish();
}

/// The stability limit's price (`World::stability_limit`: two power iterations over the live
/// contacts) against one step of the same bed: the Python `World.step` pays it once per 1000
/// steps, and so does a scene with the automatic step (`StageRunner.ADAPT_EVERY`).
fn bench_stability_limit(c: &mut Criterion) {
    let mut g = c.benchmark_group("stability_limit_2025");
    g.sample_size(20);
    for label in ["sphere", "SQ(N4)", "MS(27)"] {
        let mut w = common::settled_bed(label, (15, 15, 9));
        w.step(1).unwrap();
        g.bench_function(format!("{label}/step"), |b| b.iter(|| w.step(1).unwrap()));
        g.bench_function(format!("{label}/stability_limit"), |b| {
            b.iter(|| w.stability_limit())
        });
    }
    g.finish();
}

criterion_group!(benches, bench_shapes, bench_effects, bench_stability_limit);
criterion_main!(benches);
