//! The F-16 build-up evaluated through its compiled plan against the definition written out
//! term by term from the public tables and terms, and its thrust tables located once.

use phugoid::aero::buildup::{BoundTable, Var};
use phugoid::aero::{AirData, BuildUp};

use crate::common::repo_path;

fn f16() -> (BuildUp, usize) {
    let model = phugoid::aircraft::load(&repo_path("aircraft/f16.toml"))
        .unwrap()
        .nonlinear
        .unwrap();
    let phugoid::aero::AeroModel::BuildUp(b) = model.aero else {
        panic!("the F-16 aerodynamics are a build-up")
    };
    (b, model.controls.len())
}

fn air(alpha_deg: f64, beta_deg: f64) -> AirData {
    AirData {
        airspeed_m_s: 150.0,
        alpha_rad: alpha_deg.to_radians(),
        beta_rad: beta_deg.to_radians(),
        alpha_dot_rad_s: 0.0,
        p: 0.0,
        q: 0.0,
        r: 0.0,
        mach: 0.45,
        altitude_m: 3000.0,
        qbar_pa: 1e4,
        density_kg_m3: 0.9,
        span_m: 9.144,
        chord_m: 3.45,
    }
}

/// The build-up's coefficients in its own axes, term by term with every table evaluated on
/// its own: gain × factors, a zero product skipping the term, × tables, summed in order.
fn by_term(b: &BuildUp, a: &AirData, u: &[f64]) -> [f64; 6] {
    b.terms().clone().map(|terms| {
        let mut sum = 0.0;
        for t in &terms {
            let mut v = t.gain;
            for f in &t.factors {
                v *= f.value(a, u);
            }
            if v == 0.0 {
                continue;
            }
            for &i in &t.tables {
                v *= b.tables()[i].eval(a, u).unwrap();
            }
            sum += v;
        }
        sum
    })
}

/// Bit for bit, inside and outside the data (the F-16's edges are linear), with rates,
/// sideslip and every control, and with the zero rates and controls that skip terms.
#[test]
fn the_f16_build_up_is_its_terms_bit_for_bit() {
    let (b, n_controls) = f16();
    assert_eq!(n_controls, 4);
    assert_eq!(b.axes(), phugoid::aero::buildup::ForceAxes::Body);
    let mut all_nonzero = 0;
    for al in [-14.0, -10.0, -3.3, 0.0, 7.25, 12.5, 45.0, 51.0] {
        for be in [-35.0, -7.0, 0.0, 4.5, 30.0] {
            for rates in [(0.0, 0.0, 0.0), (0.3, -0.2, 0.45)] {
                for u in [vec![0.0; 4], vec![0.8, -0.2, 0.3, -0.45]] {
                    let mut a = air(al, be);
                    (a.p, a.q, a.r) = rates;
                    let c = b.coefficients(&a, &u).unwrap();
                    let got = [c.cx, c.cy, c.cz, c.c_roll, c.cm, c.cn];
                    let want = by_term(&b, &a, &u);
                    assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits), "{al} {be}");
                    all_nonzero += usize::from(got.iter().all(|c| *c != 0.0));
                }
            }
        }
    }
    // Most conditions exercise every coefficient.
    assert!(all_nonzero > 100, "{all_nonzero}");
}

/// The idle/military/maximum thrust tables located once give what each gives alone, inside
/// and outside the data; a table on another grid is evaluated on its own.
#[test]
fn thrust_tables_located_once_are_each_table() {
    let (b, _) = f16();
    let named =
        |name: &str| -> &BoundTable { b.tables().iter().find(|t| t.table.name == name).unwrap() };
    let (idle, mil, max, cm) = (
        named("thrust_idle"),
        named("thrust_mil"),
        named("thrust_max"),
        named("Cm"),
    );
    assert_eq!(mil.inputs, [Var::Mach, Var::AltitudeFt]);
    let u = [0.0, 3f64.to_radians(), 0.0, 0.0];
    let mut a = air(2.0, 0.0);
    for mach in [-0.1, 0.0, 0.37, 0.6, 1.0, 1.2] {
        for h_ft in [-500.0, 0.0, 10000.0, 33333.0, 50000.0, 60000.0] {
            (a.mach, a.altitude_m) = (mach, h_ft * phugoid::units::FOOT);
            for other in [idle, max] {
                let pair = mil.eval_pair(other, &a, &u).unwrap();
                let each = (mil.eval(&a, &u).unwrap(), other.eval(&a, &u).unwrap());
                assert_eq!(pair, each, "{mach} {h_ft}");
            }
            let pair = mil.eval_pair(cm, &a, &u).unwrap();
            assert_eq!(pair, (mil.eval(&a, &u).unwrap(), cm.eval(&a, &u).unwrap()));
        }
    }
}
