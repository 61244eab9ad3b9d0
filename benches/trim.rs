//! Trim and linearization benchmarks (divan): one trim of the A-4 (derivative model used as
//! a global nonlinear model) and of the Stevens & Lewis F-16 at 502 ft/s, one numerical
//! linearization of the F-16 at that trim, and sweeps (the 16 speeds of Table 3.6-2; 1,000
//! level-flight conditions over speed × altitude). Results are in docs/performance.md.
//! Run with `cargo bench --bench trim`.

use divan::{Bencher, black_box};
use phugoid::aircraft;
use phugoid::dynamics::NonlinearModel;
use phugoid::trim::{self, TrimSpec};
use phugoid::units::FOOT;

fn main() {
    divan::main();
}

fn model(path: &str) -> NonlinearModel {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
    aircraft::load(&p)
        .expect("loads")
        .nonlinear
        .expect("nonlinear")
}

#[divan::bench]
fn trim_a4_reference(b: Bencher) {
    let m = model("aircraft/a4-skyhawk.toml");
    let r = m.reference.clone().expect("reference");
    let spec = TrimSpec::level(r.airspeed_m_s, r.altitude_m);
    b.bench(|| trim::trim(black_box(&m), black_box(&spec)).expect("trims"));
}

#[divan::bench]
fn trim_f16_502_ft_s(b: Bencher) {
    let m = model("aircraft/f16.toml");
    let spec = TrimSpec::level(502.0 * FOOT, 0.0);
    b.bench(|| trim::trim(black_box(&m), black_box(&spec)).expect("trims"));
}

#[divan::bench]
fn linearize_f16_502_ft_s(b: Bencher) {
    let m = model("aircraft/f16.toml");
    let t = trim::trim(&m, &TrimSpec::level(502.0 * FOOT, 0.0)).expect("trims");
    b.bench(|| {
        trim::linearize::linearize(black_box(&m), black_box(&t.state), black_box(&t.controls))
            .expect("linearizes")
    });
}

/// The presented model alone (the halved step, no accuracy estimate): what `trim_models`,
/// `modes --trim` and `sweep` compute.
#[divan::bench]
fn jacobian_f16_502_ft_s(b: Bencher) {
    let m = model("aircraft/f16.toml");
    let t = trim::trim(&m, &TrimSpec::level(502.0 * FOOT, 0.0)).expect("trims");
    b.bench(|| {
        trim::linearize::jacobian_model(black_box(&m), black_box(&t.state), black_box(&t.controls))
            .expect("linearizes")
    });
}

#[divan::bench]
fn sweep_f16_table_3_6_2(b: Bencher) {
    let m = model("aircraft/f16.toml");
    let speeds = [
        130.0, 140.0, 150.0, 170.0, 200.0, 260.0, 300.0, 350.0, 400.0, 440.0, 500.0, 540.0, 600.0,
        640.0, 700.0, 800.0,
    ];
    let specs: Vec<TrimSpec> = speeds
        .iter()
        .map(|v| TrimSpec::level(v * FOOT, 0.0))
        .collect();
    b.bench(|| trim::sweep(black_box(&m), black_box(&specs)));
}

#[divan::bench]
fn sweep_f16_1000_conditions(b: Bencher) {
    let m = model("aircraft/f16.toml");
    let mut specs = Vec::new();
    for h in 0..10 {
        for v in 0..100 {
            specs.push(TrimSpec::level(
                (300.0 + 5.0 * v as f64) * FOOT,
                3000.0 * h as f64 * FOOT,
            ));
        }
    }
    b.bench(|| {
        let r = trim::sweep(black_box(&m), black_box(&specs));
        assert!(r.iter().all(Result::is_ok));
        r
    });
}
