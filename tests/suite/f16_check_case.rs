//! The Stevens & Lewis F-16 as data: table point checks (the book's Fortran table routines
//! evaluated on grids inside and beyond the breakpoints) and the state-derivative check case,
//! Table 3.5-2.

use crate::common::repo_path;
use phugoid::aircraft;
use phugoid::dynamics::{self, NonlinearModel};
use phugoid::units::{FOOT, SLUG};

fn f16() -> NonlinearModel {
    let ac = aircraft::load(&repo_path("aircraft/f16.toml")).expect("f16 loads");
    ac.nonlinear.expect("nonlinear model")
}

fn rows(path: &str) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(repo_path(path)).expect("csv");
    text.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            l.split(',')
                .map(|c| c.trim().parse::<f64>().expect("number"))
                .collect()
        })
        .collect()
}

#[test]
fn check_case_table_3_5_2() {
    let mut m = f16();
    m.geometry.x_cg_cbar = 0.40;
    // States in book order: VT, alpha, beta, phi, theta, psi, P, Q, R, north, east, alt, pow.
    let (vt, alpha, beta) = (500.0 * FOOT, 0.5, -0.2);
    let [u, v, w] = dynamics::body_velocity(vt, alpha, beta);
    let x = vec![
        u,
        v,
        w,
        0.7,
        -0.8,
        0.9,
        -1.0,
        1.0,
        -1.0,
        1000.0 * FOOT,
        900.0 * FOOT,
        10000.0 * FOOT,
        90.0,
    ];
    // Controls: thtl 0.9, el 20 deg, ail -15 deg, rdr -20 deg.
    let controls = [
        0.9,
        20f64.to_radians(),
        (-15f64).to_radians(),
        (-20f64).to_radians(),
    ];
    let e = m.evaluate(&x, &controls).expect("evaluates");
    let (vtd, ad, bd) = dynamics::wind_rates(&x, &e.xdot);
    let xd = &e.xdot;
    // (ours, published, independent double-precision re-derivation, relative tolerance)
    let checks = [
        ("VT_dot", vtd / FOOT, -75.23724, -75.20961, 1e-3),
        ("alpha_dot", ad, -0.8813491, -0.8811922, 1e-3),
        ("beta_dot", bd, -0.4759990, -0.4760058, 1e-3),
        ("phi_dot", xd[dynamics::PHI], 2.505734, 2.505735, 1e-6),
        ("theta_dot", xd[dynamics::THETA], 0.3250820, 0.3250820, 1e-6),
        ("psi_dot", xd[dynamics::PSI], 2.145926, 2.145926, 1e-6),
        ("P_dot", xd[dynamics::P], 12.62679, 12.62427, 1e-3),
        ("Q_dot", xd[dynamics::Q], 0.9649671, 0.9649047, 1e-3),
        ("R_dot", xd[dynamics::R], 0.5809759, 0.5809157, 1e-3),
        (
            "north_dot",
            xd[dynamics::NORTH] / FOOT,
            342.4439,
            342.4439,
            1e-6,
        ),
        (
            "east_dot",
            xd[dynamics::EAST] / FOOT,
            -266.7707,
            -266.7707,
            1e-6,
        ),
        (
            "alt_dot",
            xd[dynamics::ALT] / FOOT,
            248.1241,
            248.1241,
            1e-6,
        ),
        ("pow_dot", xd[12], -58.68999, -58.6900, 1e-6),
    ];
    for (name, ours, published, rederived, tol) in checks {
        let rel = (ours - published).abs() / published.abs();
        println!(
            "{name:10} ours {ours:>14.7} published {published:>12.7} rel {rel:.2e}  \
             rederived {rederived:>12.7} rel {:.2e}",
            (ours - rederived).abs() / rederived.abs()
        );
        assert!(
            rel <= tol,
            "{name}: ours {ours}, published {published}, rel {rel:.2e}"
        );
        // The double-precision re-derivation agrees to its printed digits.
        let (_, half) = crate::common::printed(&format!("{rederived}"));
        assert!(
            (ours - rederived).abs() <= half.max(rederived.abs() * 2e-7),
            "{name}: ours {ours}, rederived {rederived}"
        );
    }
}

#[test]
fn atmosphere_point_checks() {
    let m = f16();
    // vt (ft/s), alt (ft), mach, qbar (lbf/ft^2)
    let mut n = 0;
    for r in rows("tests/data/f16/pointchecks/adc.csv") {
        let air = m.atmosphere.air(r[1] * FOOT).expect("air");
        let v = r[0] * FOOT;
        let mach = v / air.speed_of_sound_m_s;
        // q̄ in lbf/ft² = ½ ρ[slug/ft³] V[ft/s]².
        let rho_slug = air.density_kg_m3 / (SLUG / (FOOT * FOOT * FOOT));
        let q_psf = 0.5 * rho_slug * r[0] * r[0];
        assert!(
            (mach - r[2]).abs() <= 1e-12 * (1.0 + r[2].abs()),
            "mach {mach} vs {}",
            r[2]
        );
        assert!(
            (q_psf - r[3]).abs() <= 1e-10 * (1.0 + r[3].abs()),
            "qbar {q_psf} vs {}",
            r[3]
        );
        n += 1;
    }
    assert!(n > 1000);
}

fn build_up(m: &NonlinearModel) -> &phugoid::aero::BuildUp {
    match &m.aero {
        phugoid::aero::AeroModel::BuildUp(b) => b,
        other => panic!("expected a build-up, got {other:?}"),
    }
}

fn table(m: &NonlinearModel, name: &str, x: &[f64]) -> f64 {
    let b = build_up(m);
    let t = b
        .tables()
        .iter()
        .find(|t| t.table.name == name)
        .unwrap_or_else(|| panic!("table {name}"));
    t.table.eval(x).expect("in range")
}

/// Body coefficients at α, β (deg) with zero rates and the given controls (deg).
fn coefficients(
    m: &NonlinearModel,
    alpha_deg: f64,
    beta_deg: f64,
    el: f64,
    ail: f64,
    rdr: f64,
) -> phugoid::aero::BodyCoefficients {
    let a = phugoid::aero::AirData {
        airspeed_m_s: 150.0,
        alpha_rad: alpha_deg.to_radians(),
        beta_rad: beta_deg.to_radians(),
        alpha_dot_rad_s: 0.0,
        p: 0.0,
        q: 0.0,
        r: 0.0,
        mach: 0.5,
        altitude_m: 0.0,
        qbar_pa: 1.0e4,
        density_kg_m3: 1.2,
        span_m: m.geometry.span_m,
        chord_m: m.geometry.chord_m,
    };
    let u = [0.5, el.to_radians(), ail.to_radians(), rdr.to_radians()];
    m.aero.coefficients(&a, &u).expect("coefficients")
}

#[track_caller]
fn close(what: &str, ours: f64, expected: f64) {
    // Round-off only: the point checks are the book's routines in double precision.
    assert!(
        (ours - expected).abs() <= 1e-12 * (1.0 + expected.abs()),
        "{what}: ours {ours}, point check {expected}"
    );
}

#[test]
fn table_point_checks() {
    let m = f16();
    let mut n = 0;
    for r in rows("tests/data/f16/pointchecks/cx.csv") {
        close("CX", table(&m, "CX", &[r[1], r[0]]), r[2]);
        close(
            "CX build-up",
            coefficients(&m, r[0], 0.0, r[1], 0.0, 0.0).cx,
            r[2],
        );
        n += 1;
    }
    for r in rows("tests/data/f16/pointchecks/cm.csv") {
        close("Cm", coefficients(&m, r[0], 0.0, r[1], 0.0, 0.0).cm, r[2]);
        n += 1;
    }
    for r in rows("tests/data/f16/pointchecks/cz.csv") {
        close("CZ", coefficients(&m, r[0], r[1], r[2], 0.0, 0.0).cz, r[3]);
        n += 1;
    }
    for r in rows("tests/data/f16/pointchecks/cy.csv") {
        close("CY", coefficients(&m, 5.0, r[0], 0.0, r[1], r[2]).cy, r[3]);
        n += 1;
    }
    for r in rows("tests/data/f16/pointchecks/aero_coeffs.csv") {
        let (alpha, beta) = (r[0], r[1]);
        let c = coefficients(&m, alpha, beta, 0.0, 0.0, 0.0);
        close("Cl", c.c_roll, r[2]);
        close("Cn", c.cn, r[3]);
        close("dLda", table(&m, "dLda", &[beta, alpha]), r[4]);
        close("dLdr", table(&m, "dLdr", &[beta, alpha]), r[5]);
        close("dNda", table(&m, "dNda", &[beta, alpha]), r[6]);
        close("dNdr", table(&m, "dNdr", &[beta, alpha]), r[7]);
        n += 1;
    }
    let damping = [
        "CXq", "CYr", "CYp", "CZq", "Clr", "Clp", "Cmq", "Cnr", "Cnp",
    ];
    for r in rows("tests/data/f16/pointchecks/damp.csv") {
        for (k, name) in damping.iter().enumerate() {
            close(name, table(&m, name, &[r[0]]), r[k + 1]);
        }
        n += 1;
    }
    use phugoid::propulsion::{power_rate, rtau, tgear};
    for r in rows("tests/data/f16/pointchecks/tgear.csv") {
        close("tgear", tgear(r[0]), r[1]);
    }
    for r in rows("tests/data/f16/pointchecks/rtau.csv") {
        close("rtau", rtau(r[0]), r[1]);
    }
    for r in rows("tests/data/f16/pointchecks/pdot.csv") {
        close("pdot", power_rate(r[0], r[1]), r[2]);
        n += 1;
    }
    assert!(n > 19_000, "{n} point checks");
}
