//! U.S. Standard Atmosphere 1976, 0–86 km: `phugoid::atmosphere::ussa1976` against the CSV
//! vectors in `tests/data/atmosphere/` (copied from `shared/reference/atmosphere/`).
//!
//! Tolerances follow the printed precision:
//! * "computed here" exact columns: relative 1e-6, and also half a unit in the last printed digit;
//! * published values (the standard's Table I, as quoted): T and ρ to half a unit in the last
//!   printed digit. The quoted pressures are truncated, not rounded — every one of the 20 is
//!   below the exact value by 0.05–0.92 of a unit in its last digit — so for p the check is
//!   `0 ≤ ours − published < 1 unit`, an interval of the same width.
//!
//! Run with `cargo test --test atmosphere -- --nocapture` to see the largest errors.

use std::collections::HashMap;
use std::path::PathBuf;

use phugoid::atmosphere::{
    AtmosphereError, AtmosphereState, MAX_ALTITUDE_M, MIN_ALTITUDE_M, R0_M, ussa1976,
};

/// A parsed CSV file: column name → index, and the data rows as raw strings.
struct Csv {
    columns: HashMap<String, usize>,
    rows: Vec<Vec<String>>,
}

impl Csv {
    /// Tiny reader for the reference files: no quoting, `#` lines are comments, the first
    /// other line is the header.
    fn read(name: &str) -> Csv {
        let path: PathBuf = [
            env!("CARGO_MANIFEST_DIR"),
            "tests",
            "data",
            "atmosphere",
            name,
        ]
        .iter()
        .collect();
        let text = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
        let mut lines = text
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty() && !l.starts_with('#'));
        let header = lines.next().expect("CSV has a header line");
        let columns = header
            .split(',')
            .enumerate()
            .map(|(i, c)| (c.trim().to_string(), i))
            .collect();
        let rows = lines
            .map(|l| l.split(',').map(|f| f.trim().to_string()).collect())
            .collect();
        Csv { columns, rows }
    }

    /// Raw field `column` of `row` (empty string if the row is short).
    fn field<'a>(&self, row: &'a [String], column: &str) -> &'a str {
        let i = *self
            .columns
            .get(column)
            .unwrap_or_else(|| panic!("no column {column}"));
        row.get(i).map(String::as_str).unwrap_or("")
    }
}

/// A printed number: its value and half a unit in its last printed digit.
#[derive(Debug, Clone, Copy)]
struct Printed {
    value: f64,
    half_unit: f64,
}

/// Parse a printed decimal ("284.9003", "1.2249992e+00", "95461") and find half a unit in its
/// last digit. `None` for an empty field.
fn printed(s: &str) -> Option<Printed> {
    if s.is_empty() {
        return None;
    }
    let value: f64 = s
        .parse()
        .unwrap_or_else(|e| panic!("bad number {s:?}: {e}"));
    let (mantissa, exponent) = match s.find(['e', 'E']) {
        Some(i) => (&s[..i], s[i + 1..].parse::<i32>().expect("exponent")),
        None => (s, 0),
    };
    let decimals = mantissa.find('.').map_or(0, |i| mantissa.len() - i - 1) as i32;
    Some(Printed {
        value,
        half_unit: 0.5 * 10f64.powi(exponent - decimals),
    })
}

impl Printed {
    /// `value` as printed to `n` significant figures.
    fn significant(value: f64, n: i32) -> Printed {
        let exponent = value.abs().log10().floor() as i32;
        Printed {
            value,
            half_unit: 0.5 * 10f64.powi(exponent - (n - 1)),
        }
    }

    /// `value` as printed with `n` decimals.
    fn decimals(value: f64, n: i32) -> Printed {
        Printed {
            value,
            half_unit: 0.5 * 10f64.powi(-n),
        }
    }
}

/// Largest errors seen for one quantity, for the summary printed with `--nocapture`.
#[derive(Default)]
struct MaxError {
    relative: f64,
    relative_at: String,
    /// |error| in units of the last printed digit.
    digits: f64,
    digits_at: String,
}

impl MaxError {
    fn update(&mut self, ours: f64, reference: Printed, at: &str) {
        let err = (ours - reference.value).abs();
        if reference.value != 0.0 && err / reference.value.abs() > self.relative {
            self.relative = err / reference.value.abs();
            self.relative_at = at.to_string();
        }
        let digits = err / (2.0 * reference.half_unit);
        if digits > self.digits {
            self.digits = digits;
            self.digits_at = at.to_string();
        }
    }
}

fn report(title: &str, errors: &[(&str, MaxError)]) {
    println!("{title}");
    for (name, e) in errors {
        println!(
            "  {name:<20} max rel {:.2e} ({})   max {:.3} last-digit units ({})",
            e.relative, e.relative_at, e.digits, e.digits_at
        );
    }
}

fn state(z_m: f64) -> AtmosphereState {
    ussa1976(z_m).unwrap_or_else(|e| panic!("ussa1976({z_m}) failed: {e}"))
}

/// Geometric altitude of a geopotential altitude: z = r0 H/(r0 − H).
fn geometric_of(h_m: f64) -> f64 {
    R0_M * h_m / (R0_M - h_m)
}

/// How a printed reference was rounded to its last digit.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Digits {
    /// Rounded to nearest: |ours − printed| ≤ half a unit.
    Rounded,
    /// Truncated toward zero (positive values): 0 ≤ ours − printed < 1 unit.
    Truncated,
}

/// Check `ours` against a printed reference: within its last printed digit as `digits` says,
/// and, if `rel` is given, also within that relative error.
fn check(
    ours: f64,
    reference: Printed,
    rel: Option<f64>,
    digits: Digits,
    what: &str,
    max: &mut MaxError,
) {
    max.update(ours, reference, what);
    let err = ours - reference.value;
    if let Some(rel) = rel {
        assert!(
            err.abs() <= rel * reference.value.abs(),
            "{what}: ours {ours:.10e}, reference {}, rel error {:.3e} > {rel:e}",
            reference.value,
            err.abs() / reference.value.abs()
        );
    }
    // 1e-12 relative slack for the binary representation of the printed decimal.
    let slack = 1e-12 * reference.value.abs();
    let unit = 2.0 * reference.half_unit;
    let ok = match digits {
        Digits::Rounded => err.abs() <= reference.half_unit + slack,
        Digits::Truncated => -slack <= err && err < unit + slack,
    };
    assert!(
        ok,
        "{what}: ours {ours:.10e}, printed {} ({digits:?}), error {:+.3} last-digit units",
        reference.value,
        err / unit
    );
}

/// The exact "computed here" columns of `ussa1976_test_vectors.csv` (0–86 km).
#[test]
fn test_vectors_exact_columns() {
    let csv = Csv::read("ussa1976_test_vectors.csv");
    assert!(csv.rows.len() >= 13, "expected the 13 rows 0-86 km");
    let names = [
        "H_km",
        "T_K",
        "TM_K",
        "p_Pa",
        "rho_kg_m3",
        "a_m_s",
        "M_kg_kmol",
        "dlnrho_dz_per_km",
        "drho_dz_kg_m4",
    ];
    let mut max: Vec<(&str, MaxError)> = names.iter().map(|n| (*n, MaxError::default())).collect();
    for row in &csv.rows {
        let z_km = printed(csv.field(row, "z_km")).expect("z").value;
        let s = state(z_km * 1000.0);
        let ours = [
            s.geopotential_altitude_m / 1000.0,
            s.temperature_k,
            s.molecular_temperature_k,
            s.pressure_pa,
            s.density_kg_m3,
            s.speed_of_sound_m_s,
            // Mean molar mass M = M0 · T/T_M.
            28.9644 * s.temperature_k / s.molecular_temperature_k,
            s.density_gradient_kg_m4 / s.density_kg_m3 * 1000.0,
            s.density_gradient_kg_m4,
        ];
        for ((name, m), value) in max.iter_mut().zip(ours) {
            let reference = printed(csv.field(row, name)).expect("exact column filled");
            let what = format!("z = {z_km} km");
            // H at z = 0 is 0: the relative bound is meaningless there, the digit bound is not.
            let rel = (reference.value != 0.0).then_some(1e-6);
            check(value, reference, rel, Digits::Rounded, &what, m);
        }
    }
    report("test vectors, exact columns (0-86 km):", &max);
}

/// `T_published_K`, `p_published_Pa`, `rho_published_kg_m3` of `ussa1976_test_vectors.csv`:
/// Table I values as quoted by other packages' tests, with the digits they quote. T and ρ are
/// rounded; p is truncated (e.g. 26499 Pa at 10 km, where the exact value is 26 499.898 Pa).
#[test]
fn published_quotes_in_test_vectors() {
    let csv = Csv::read("ussa1976_test_vectors.csv");
    let mut max = [
        ("T_published_K", MaxError::default()),
        ("p_published_Pa", MaxError::default()),
        ("rho_published_kg_m3", MaxError::default()),
    ];
    let mut checked = 0;
    for row in &csv.rows {
        let z_km = printed(csv.field(row, "z_km")).expect("z").value;
        let s = state(z_km * 1000.0);
        let ours = [s.temperature_k, s.pressure_pa, s.density_kg_m3];
        for (i, ((name, m), value)) in max.iter_mut().zip(ours).enumerate() {
            if let Some(reference) = printed(csv.field(row, name)) {
                let what = format!("z = {z_km} km");
                let digits = if i == 1 {
                    Digits::Truncated
                } else {
                    Digits::Rounded
                };
                check(value, reference, None, digits, &what, m);
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 18, "published values found");
    report("test vectors, published Table I quotes (0-86 km):", &max);
}

/// The standard's Table I at 14 geopotential heights 200 m' … 84 000 m'.
///
/// The CSV stores the published values as plain floats (`98945.0`, `0.003851`), which hides the
/// printed precision; Table I prints T with 3 decimals and p, ρ with 5 significant figures
/// (`9.8945E+04`). T and ρ: half a unit in that last digit; p (truncated): `0 ≤ ours − p < 1`
/// unit. The report's exact columns (`*_calc`, 7 digits) get 1e-6 relative and half a unit;
/// `z_m` (mm) half a unit.
#[test]
fn table_i_geopotential_checkpoints() {
    let csv = Csv::read("ussa1976_tableI_geopotential_checkpoints.csv");
    assert_eq!(csv.rows.len(), 14);
    let mut max = [
        ("z_m", MaxError::default()),
        ("T_pub_K", MaxError::default()),
        ("p_pub_Pa", MaxError::default()),
        ("rho_pub_kg_m3", MaxError::default()),
        ("T_calc_K", MaxError::default()),
        ("p_calc_Pa", MaxError::default()),
        ("rho_calc_kg_m3", MaxError::default()),
    ];
    for row in &csv.rows {
        let h_m = printed(csv.field(row, "H_m")).expect("H").value;
        let z_m = geometric_of(h_m);
        let s = state(z_m);
        assert!((s.geopotential_altitude_m - h_m).abs() < 1e-6);
        // Table I's T column is T_M (equal to kinetic T below 80 km).
        let ours = [
            z_m,
            s.molecular_temperature_k,
            s.pressure_pa,
            s.density_kg_m3,
            s.molecular_temperature_k,
            s.pressure_pa,
            s.density_kg_m3,
        ];
        for (i, ((name, m), value)) in max.iter_mut().zip(ours).enumerate() {
            let raw = printed(csv.field(row, name)).expect("filled");
            let (reference, rel, digits) = match i {
                1 => (Printed::decimals(raw.value, 3), None, Digits::Rounded),
                2 => (Printed::significant(raw.value, 5), None, Digits::Truncated),
                3 => (Printed::significant(raw.value, 5), None, Digits::Rounded),
                0 => (raw, None, Digits::Rounded),
                _ => (raw, Some(1e-6), Digits::Rounded),
            };
            let what = format!("H = {h_m} m'");
            check(value, reference, rel, digits, &what, m);
        }
    }
    report("Table I geopotential checkpoints:", &max);
}

/// Layer bases: z_b, T_M,b, P_b (hydrostatic chaining), ρ_b.
#[test]
fn layer_bases() {
    let csv = Csv::read("ussa1976_layers_0_86km.csv");
    assert_eq!(csv.rows.len(), 8);
    let mut max = [
        ("Zb_km_geometric", MaxError::default()),
        ("TMb_K", MaxError::default()),
        ("Pb_Pa", MaxError::default()),
        ("rhob_kg_m3", MaxError::default()),
    ];
    for row in &csv.rows {
        let h_m = printed(csv.field(row, "Hb_km_geopotential"))
            .expect("Hb")
            .value
            * 1000.0;
        let z_m = geometric_of(h_m);
        let s = state(z_m);
        let ours = [
            z_m / 1000.0,
            s.molecular_temperature_k,
            s.pressure_pa,
            s.density_kg_m3,
        ];
        for ((name, m), value) in max.iter_mut().zip(ours) {
            let reference = printed(csv.field(row, name)).expect("filled");
            let what = format!("H_b = {h_m} m'");
            check(value, reference, Some(1e-6), Digits::Rounded, &what, m);
        }
        // The lapse rate in force from this base upward (none listed for the 84.852 km' top).
        if let Some(lapse) = printed(csv.field(row, "Lb_K_per_km")) {
            let up = state(z_m + 100.0);
            let slope = (up.molecular_temperature_k - s.molecular_temperature_k)
                / (up.geopotential_altitude_m - s.geopotential_altitude_m)
                * 1000.0;
            assert!((slope - lapse.value).abs() < 1e-6, "L at {h_m}: {slope}");
        }
    }
    report("layer bases (hydrostatic chaining):", &max);
}

/// dρ/dz against a central finite difference of ρ every 250 m from −5 km to 86 km, skipping
/// points within 2 m of a layer base (where dρ/dz jumps).
#[test]
fn density_gradient_matches_finite_difference() {
    let bases_m: Vec<f64> = [11_000.0, 20_000.0, 32_000.0, 47_000.0, 51_000.0, 71_000.0]
        .iter()
        .map(|h| geometric_of(*h))
        .collect();
    let step = 1.0;
    let mut worst = (0.0_f64, 0.0_f64);
    let mut count = 0;
    let mut z = MIN_ALTITUDE_M + step;
    while z <= MAX_ALTITUDE_M - step {
        if bases_m.iter().all(|b| (z - b).abs() > 2.0 * step) {
            let fd = (state(z + step).density_kg_m3 - state(z - step).density_kg_m3) / (2.0 * step);
            let exact = state(z).density_gradient_kg_m4;
            let rel = (fd / exact - 1.0).abs();
            assert!(
                rel < 1e-6,
                "z = {z} m: exact {exact:e}, finite difference {fd:e}"
            );
            if rel > worst.0 {
                worst = (rel, z);
            }
            count += 1;
        }
        z += 250.0;
    }
    assert!(count > 300);
    // Just above each base too, where only the right-hand layer is involved.
    for b in &bases_m {
        let z = b + 10.0;
        let fd = (state(z + step).density_kg_m3 - state(z - step).density_kg_m3) / (2.0 * step);
        let exact = state(z).density_gradient_kg_m4;
        assert!((fd / exact - 1.0).abs() < 1e-6, "above base {b} m");
        // At the base itself the value is right-continuous: the one-sided difference from above
        // agrees with it, the one from below does not.
        let at = state(*b).density_gradient_kg_m4;
        let forward = (state(b + 0.5).density_kg_m3 - state(*b).density_kg_m3) / 0.5;
        assert!(
            (forward / at - 1.0).abs() < 1e-4,
            "right-continuity at {b} m"
        );
    }
    println!(
        "density gradient vs central difference (h = 1 m, {count} points): max rel {:.2e} at z = {} m",
        worst.0, worst.1
    );
}

/// Sea level: ρ0 = P0 M0/(R* T0) = 1.2249992 kg/m³, a0 = 340.294 m/s (README §1.1).
#[test]
fn sea_level_values() {
    let s = state(0.0);
    assert!(
        (s.density_kg_m3 - 1.2249992).abs() <= 5e-8,
        "{}",
        s.density_kg_m3
    );
    assert!(
        (s.speed_of_sound_m_s - 340.294).abs() <= 5e-4,
        "{}",
        s.speed_of_sound_m_s
    );
    assert_eq!(s.pressure_pa, 101_325.0);
    assert_eq!(s.temperature_k, 288.15);
    println!(
        "sea level: rho = {:.10} kg/m^3, a = {:.6} m/s, mu = {:.6e} Pa s",
        s.density_kg_m3, s.speed_of_sound_m_s, s.dynamic_viscosity_pa_s
    );
}

/// 40 000 ft geometric (12 192 m). The test vectors have no row at this altitude, so the
/// reference is an independent implementation, `fluids` 1.3.1 (`ATMOSPHERE_1976(12192)`; the
/// README's recommended 0–86 km oracle), printed to 17 digits.
#[test]
fn forty_thousand_feet() {
    let s = state(40_000.0 * 0.3048);
    assert_eq!(s.altitude_m, 12_192.0);
    let fluids = [
        ("H (m')", s.geopotential_altitude_m, 12_168.661_038_744_485),
        ("T (K)", s.temperature_k, 216.65),
        ("p (Pa)", s.pressure_pa, 18_823.072_082_394_847),
        ("rho (kg/m^3)", s.density_kg_m3, 0.302_670_164_598_334_96),
        ("a (m/s)", s.speed_of_sound_m_s, 295.069_597_353_904_27),
        (
            "mu (Pa s)",
            s.dynamic_viscosity_pa_s,
            1.421_613_079_641_336e-5,
        ),
    ];
    println!("40 000 ft (12 192 m) vs fluids 1.3.1:");
    for (name, ours, reference) in fluids {
        let rel = (ours / reference - 1.0).abs();
        println!("  {name:<14} ours {ours:.12e}  fluids {reference:.12e}  rel {rel:.1e}");
        assert!(rel < 1e-12, "{name}: {ours} vs {reference}");
    }
    // And the geopotential-40 000 m' row of Table I, which is not 40 000 ft: z = 40 253.294 m.
    let s = state(geometric_of(40_000.0));
    assert!((s.pressure_pa - 277.52).abs() <= 0.005);
    assert!((s.density_kg_m3 - 0.003851).abs() <= 5e-7);
    assert!((s.molecular_temperature_k - 251.05).abs() <= 0.005);
}

/// At 86 km the gradient is the one from below (the CSV's convention and ours: the 0–86 km
/// formulation ends there); the standard's next region would give −0.17795 /km.
#[test]
fn top_of_range() {
    let s = state(86_000.0);
    let beta = -s.density_gradient_kg_m4 / s.density_kg_m3 * 1000.0;
    assert!((beta - 0.16748308).abs() < 5e-8, "{beta}");
    assert!((s.temperature_k - 186.8673).abs() < 1e-4);
    assert_eq!(
        ussa1976(86_000.1),
        Err(AtmosphereError::OutOfRange {
            altitude_m: 86_000.1,
            min_m: -5_000.0,
            max_m: 86_000.0
        })
    );
    assert_eq!(ussa1976(f64::NAN), Err(AtmosphereError::NotFinite));
}
