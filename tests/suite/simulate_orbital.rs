//! Etkin's lifting vehicle flown by the 6-DOF simulator over the spherical Earth (issue #17):
//! the circular flight of Markopoulos, Mease & Vinh holds, and a small speed disturbance shows
//! the phugoid and height-mode roots that `phugoid orbital`'s 5×5 linearization predicts.

use nalgebra::{Complex, DMatrix, DVector};
use phugoid::orbital::linear::{ModeName, Root};
use phugoid::orbital::{self, ThrustLaw};
use phugoid::simulate::{
    self, Dopri5Options, EarthModel, Integrator, OrbitalVehicle, SimulationOptions, TimeResponse,
};
use phugoid::units::UnitSystem;

use crate::common::repo_path;

const ALTITUDE_M: f64 = 50_000.0;

fn etkin() -> orbital::Vehicle {
    orbital::file::load(&repo_path("aircraft/etkin-vehicle.toml")).unwrap()
}

/// Fly the equilibrium with the speed scaled by 1 + `du`, output every `dt` s.
fn fly(law: ThrustLaw, du: f64, duration_s: f64, dt: f64) -> TimeResponse {
    let v = OrbitalVehicle::new(&etkin(), ALTITUDE_M, law).unwrap();
    let mut ic = v.equilibrium();
    ic.velocity_ned_m_s[1] *= 1.0 + du;
    fly_from(&v, &ic, duration_s, dt)
}

/// Fly `v` from `ic` over its sphere, DOPRI5 at rtol 1e-11, output every `dt` s.
fn fly_from(
    v: &OrbitalVehicle,
    ic: &simulate::InitialCondition,
    duration_s: f64,
    dt: f64,
) -> TimeResponse {
    let options = SimulationOptions {
        earth: EarthModel::Sphere(v.earth()),
        atmosphere: v.atmosphere(),
        integrator: Integrator::Dopri5(Dopri5Options {
            rtol: 1e-11,
            atol: 1e-9,
            ..Default::default()
        }),
        duration_s,
        output_interval_s: dt,
        ground_altitude_m: None,
        units: UnitSystem::Si,
        ..Default::default()
    };
    let r = simulate::simulate(v, ic, &[], &options).unwrap();
    assert!(r.termination.reached_end(), "{:?}", r.termination);
    r
}

fn values<'a>(r: &'a TimeResponse, name: &str) -> &'a [f64] {
    &r.channel(name)
        .unwrap_or_else(|| {
            panic!(
                "{name}: {:?}",
                r.outputs.iter().map(|c| &c.name).collect::<Vec<_>>()
            )
        })
        .values
}

/// The `order` roots s of the samples x[k] (interval h) by Prony's linear prediction:
/// x[k + n] = Σ c_i x[k + i] by least squares (SVD), z the roots of zⁿ − Σ c_i zⁱ, s = ln z/h.
fn prony(x: &[f64], h: f64, order: usize) -> Vec<Complex<f64>> {
    let rows = x.len() - order;
    let a = DMatrix::from_fn(rows, order, |i, j| x[i + j]);
    let b = DVector::from_fn(rows, |i, _| x[i + order]);
    let c = a.svd(true, true).solve(&b, 1e-15).unwrap();
    let companion = DMatrix::from_fn(order, order, |i, j| {
        if i == order - 1 {
            c[j]
        } else if j == i + 1 {
            1.0
        } else {
            0.0
        }
    });
    phugoid::eigen::eigenvalues(&companion)
        .unwrap()
        .into_iter()
        .map(|z| z.ln() / h)
        .collect()
}

fn root(set: &[Root], m: ModeName) -> Complex<f64> {
    let r = set.iter().find(|r| r.mode == m).unwrap();
    Complex::new(r.real_per_s, r.imag_rad_s)
}

/// The identified root nearest `target`.
fn nearest(roots: &[Complex<f64>], target: Complex<f64>) -> Complex<f64> {
    *roots
        .iter()
        .min_by(|a, b| (*a - target).norm().total_cmp(&(*b - target).norm()))
        .unwrap()
}

/// Worst relative distance of the height-mode and phugoid roots identified (Prony, order 5,
/// on the altitude every 2 s over 3000 s) in a run disturbed by `du` from the 5×5 roots.
fn root_errors(law: ThrustLaw, du: f64) -> [f64; 2] {
    let a = orbital::linear::analyze(&etkin(), ALTITUDE_M, &law).unwrap();
    let dt = 2.0;
    let r = fly(law, du, 3000.0, dt);
    let x: Vec<f64> = values(&r, "altitudeMsl_m")
        .iter()
        .map(|h| h - ALTITUDE_M)
        .collect();
    let roots = prony(&x, dt, 5);
    [ModeName::Height, ModeName::Phugoid].map(|m| {
        let linear = root(&a.modes.full, m);
        let found = nearest(&roots, linear);
        (found - linear).norm() / linear.norm()
    })
}

#[test]
fn the_circular_flight_at_50_km_holds() {
    // Eqs. 10–15: α = γ = 0, u0 = 5403.37 m/s, lift plus centrifugal relief equal to gravity,
    // thrust equal to drag, C_m = 0 at q = q0. Flown for 1000 s (four phugoid periods, 0.64
    // of the rocket's height-mode time to double), the state keeps it to the integrator's
    // tolerance (measured with rtol 1e-11: 2e-8 m in h, below 1e-11 in V/u0, 1e-8 deg in alpha).
    for law in [ThrustLaw::ROCKET, ThrustLaw::TURBOJET] {
        let v = OrbitalVehicle::new(&etkin(), ALTITUDE_M, law).unwrap();
        let u0 = v.orbit().speed_m_s;
        assert!((u0 - 5403.37).abs() < 0.005, "{u0}");
        let r = fly(law, 0.0, 1000.0, 10.0);
        for (k, _) in r.time_s.iter().enumerate() {
            let h = values(&r, "altitudeMsl_m")[k];
            let speed = values(&r, "trueAirspeed_m_s")[k];
            let alpha = values(&r, "alpha_deg")[k];
            let gamma = values(&r, "flightPathAngle_deg")[k];
            assert!((h - ALTITUDE_M).abs() < 1e-6, "h {h}");
            assert!(
                (speed / u0 - 1.0).abs() < 1e-11,
                "V {speed} {}",
                speed / u0 - 1.0
            );
            assert!(
                alpha.abs() < 1e-7 && gamma.abs() < 1e-7,
                "{alpha} {gamma} deg"
            );
        }
    }
}

#[test]
fn a_speed_disturbance_shows_the_height_mode_and_phugoid_of_the_5x5_linearization() {
    // `phugoid orbital` at 50 km, 5×5 roots (1/s): rocket, height +4.458e-4 (time to double
    // 1555 s), phugoid −4.732e-4 ± 0.025291i (period 248.4 s); turbojet, height −4.984e-4,
    // phugoid −1.1e-6 ± 0.025287i. The nonlinear run's roots approach them linearly in the
    // disturbance (the quadratic terms of the equations bias the fit by O(Δu)): measured
    // 1.1e-5 … 3.4e-5 at Δu/u0 = 1e-5 and ten times that at 1e-4.
    for law in [ThrustLaw::ROCKET, ThrustLaw::TURBOJET] {
        let small = root_errors(law, 1e-5);
        let large = root_errors(law, 1e-4);
        for (s, l) in small.iter().zip(&large) {
            assert!(*s < 5e-5 && *l < 5e-4, "{small:?} {large:?}");
            assert!((8.0..13.0).contains(&(l / s)), "{small:?} {large:?}");
        }
    }
}

#[test]
fn the_cli_flies_the_orbital_vehicle_over_its_sphere_and_agrees_with_the_library() {
    use crate::common::run;
    let file = repo_path("aircraft/etkin-vehicle.toml");
    let file = file.to_str().unwrap();
    // 0.54 m/s fast (Δu/u0 = 1e-4), the run of the test above at 10 s output interval.
    let (code, out, err) = run(&[
        "simulate",
        file,
        "--altitude",
        "50km",
        "--engine",
        "rocket",
        "--velocity-ned",
        "0,5403.910m/s,0",
        "--duration",
        "300s",
        "--dt",
        "100s",
        "--rtol",
        "1e-11",
        "--atol",
        "1e-9",
        "--format",
        "csv",
        "--signals",
        "altitudeMsl_m,trueAirspeed_m_s",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("u0 = 5403.37 m/s") && err.contains("X_u = -2"),
        "{err}"
    );
    let v = OrbitalVehicle::new(&etkin(), ALTITUDE_M, ThrustLaw::ROCKET).unwrap();
    let mut ic = v.equilibrium();
    ic.velocity_ned_m_s[1] = 5403.91;
    let r = fly_from(&v, &ic, 300.0, 100.0);
    let rows: Vec<Vec<f64>> = out
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(
        out.lines().next(),
        Some("time_s,altitudeMsl_m,trueAirspeed_m_s")
    );
    assert_eq!(rows.len(), 4);
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row[0], r.time_s[k]);
        for (j, name) in ["altitudeMsl_m", "trueAirspeed_m_s"].iter().enumerate() {
            let lib = values(&r, name)[k];
            assert!(
                (row[j + 1] / lib - 1.0).abs() < 1e-9,
                "{name} {} {lib}",
                row[j + 1]
            );
        }
    }
    // The speed disturbance climbs the vehicle: the phugoid's first quarter period (62 s).
    assert!(rows[1][1] > ALTITUDE_M + 1.0, "{rows:?}");
}

#[test]
fn the_cli_refuses_what_an_orbital_vehicle_cannot_fly() {
    use crate::common::run;
    let file = repo_path("aircraft/etkin-vehicle.toml");
    let file = file.to_str().unwrap();
    for (args, message) in [
        (vec!["--engine", "rocket"], "needs --altitude"),
        (vec!["--altitude", "50km"], "no thrust law"),
        (
            vec![
                "--altitude",
                "50km",
                "--engine",
                "rocket",
                "--earth",
                "flat",
            ],
            "spherical, non-rotating Earth of its file",
        ),
        (
            vec![
                "--altitude",
                "50km",
                "--engine",
                "rocket",
                "--input",
                "elevator=step(1deg)",
            ],
            "circular flight at --altitude",
        ),
        (
            vec!["--altitude", "5000km", "--engine", "rocket"],
            "outside",
        ),
    ] {
        let mut all = vec!["simulate", file];
        all.extend(args.iter().copied());
        let (code, out, err) = run(&all);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(out.is_empty() && err.contains(message), "{args:?}: {err}");
    }
    // The thrust flags belong to the orbital vehicle only.
    let a4 = repo_path("aircraft/a4-skyhawk.toml");
    let (code, _, err) = run(&["simulate", a4.to_str().unwrap(), "--engine", "rocket"]);
    assert_eq!(code, 2);
    assert!(err.contains("thrust law of an [orbital] vehicle"), "{err}");
}
