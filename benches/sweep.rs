//! Sweep throughput (divan): conditions per second of the full chain trim → numerical
//! linearization → modes → MIL-F-8785C flying qualities on the Stevens & Lewis F-16, over
//! 256 level-flight conditions (16 speeds 300–750 ft/s × 16 altitudes 0–30,000 ft), with 1
//! and 2 threads; and the trim → linearize → modes chain alone. Rows are evaluated as
//! `phugoid sweep` does (blocks of 16 with continuation) but not formatted or written.
//! Results are in docs/performance.md. Run with `cargo bench --bench sweep`.

use divan::{Bencher, counter::ItemsCount};
use phugoid::quality::{Category, Class, FlightPhase, Mission, Request, Standard};
use phugoid::sweep::{Analyses, Axis, Sweep, run_blocks};
use phugoid::units::UnitSystem;

fn main() {
    divan::main();
}

fn f16(quality: bool) -> Sweep {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("aircraft/f16.toml");
    let name = path.display().to_string();
    let text = std::fs::read_to_string(&path).expect("f16.toml");
    let doc = phugoid::aircraft::parse_table(&name, &text).expect("toml");
    let axes = vec![
        Axis::parse("altitude=0..30000ft:2000ft", &doc, UnitSystem::Imperial).expect("axis"),
        Axis::parse("speed=300..750ft/s:30ft/s", &doc, UnitSystem::Imperial).expect("axis"),
    ];
    let analyses = Analyses {
        trim: true,
        modes: true,
        quality: quality.then_some(Request {
            mission: Mission {
                standard: Standard::Mil8785C,
                class: Class::IV,
                category: Category::A,
                phase: Some(FlightPhase::Co),
            },
            speed_range: None,
            airspeed_m_s: None,
            alpha_axes_rad: 0.0,
        }),
    };
    Sweep::new(
        &name,
        &text,
        Vec::new(),
        None,
        axes,
        Vec::new(),
        0,
        1,
        analyses,
        Vec::new(),
    )
    .expect("sweep")
}

fn bench(b: Bencher, sweep: &Sweep, jobs: usize) {
    let n = sweep.len() as u64;
    assert_eq!(n, 256);
    b.counter(ItemsCount::new(n)).bench(|| {
        let mut ok = 0usize;
        run_blocks::<_, (), _, _>(
            0..n,
            jobs,
            |r| {
                sweep
                    .evaluate(r)
                    .iter()
                    .filter(|(_, o)| o.failure.is_none())
                    .count()
            },
            |k| {
                ok += k;
                Ok(true)
            },
        )
        .expect("runs");
        ok
    });
}

#[divan::bench(args = [1, 2], sample_count = 10)]
fn f16_trim_linearize_modes_flying_qualities(b: Bencher, jobs: usize) {
    let sweep = f16(true);
    bench(b, &sweep, jobs);
}

#[divan::bench(args = [1, 2], sample_count = 10)]
fn f16_trim_linearize_modes(b: Bencher, jobs: usize) {
    let sweep = f16(false);
    bench(b, &sweep, jobs);
}
