//! Cross-check helper for tests/crosscheck/transfer_crosscheck.py: reads a JSON array of
//! single-input single-output systems `{"a": [[…]], "b": […], "c": […], "d": x,
//! "freqs": […], "dt": h, "steps": k}` on stdin and prints, for each, one JSON line with
//! phugoid's numerator and denominator (descending powers), zeros, DC gain, g(jω) at `freqs`
//! (from the Bode magnitude and unwrapped phase) and the unit-step response y(k h), or
//! `{"error": "…"}`.
//!
//! `cargo run --release --example transfer_dump < systems.json`

use std::io::Read;

use nalgebra::DMatrix;
use phugoid::state_space::{Signal, StateSpace};
use phugoid::transfer::{self, Options, Output, freq, time};
use serde::Deserialize;

#[derive(Deserialize)]
struct System {
    a: Vec<Vec<f64>>,
    b: Vec<f64>,
    c: Vec<f64>,
    d: f64,
    freqs: Vec<f64>,
    dt: f64,
    steps: usize,
}

fn one(s: &System) -> Result<serde_json::Value, String> {
    let n = s.a.len();
    if s.a.iter().any(|r| r.len() != n) || s.b.len() != n || s.c.len() != n {
        return Err("inconsistent shapes".into());
    }
    let ss = StateSpace {
        name: "random".into(),
        states: (0..n).map(|i| Signal::new(&format!("x{i}"), "1")).collect(),
        inputs: vec![Signal::new("u", "1")],
        a: DMatrix::from_fn(n, n, |i, j| s.a[i][j]),
        b: DMatrix::from_column_slice(n, 1, &s.b),
        time_unit: "s".into(),
        outputs: Vec::new(),
    };
    let out = Output {
        signal: Signal::new("y", "1"),
        c: s.c.clone(),
        d: vec![s.d],
        definition: "c x + d u".into(),
    };
    let set =
        transfer::transfer_functions(&ss, &[0], std::slice::from_ref(&out), &Options::default())
            .map_err(|e| e.to_string())?;
    let f = &set.functions[0];
    let g: Vec<[f64; 2]> = if f.gain == 0.0 {
        s.freqs.iter().map(|_| [0.0, 0.0]).collect()
    } else {
        let b = freq::bode(f, &s.freqs).map_err(|e| e.to_string())?;
        (0..s.freqs.len())
            .map(|k| {
                let m = 10f64.powf(b.mag_db[k] / 20.0);
                let p = b.phase_deg[k].to_radians();
                [m * p.cos(), m * p.sin()]
            })
            .collect()
    };
    let r = time::time_response(
        &ss,
        &[0],
        &[out],
        &time::Excitation::Step(1.0),
        s.dt * s.steps as f64,
        s.dt,
        &[None],
    )
    .map_err(|e| e.to_string())?;
    Ok(serde_json::json!({
        "num": f.numerator,
        "den": f.denominator,
        "zeros": f.zeros.iter().map(|z| [z.re, z.im]).collect::<Vec<_>>(),
        "dc_gain": f.dc_gain,
        "g": g,
        "step": r.output_series(0).iter().map(|p| p.1).collect::<Vec<_>>(),
    }))
}

fn main() {
    let mut input = String::new();
    if let Err(e) = std::io::stdin().read_to_string(&mut input) {
        eprintln!("error: reading stdin: {e}");
        std::process::exit(2);
    }
    let systems: Vec<System> = match serde_json::from_str(&input) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: stdin is not a JSON array of systems: {e}");
            std::process::exit(2);
        }
    };
    for s in &systems {
        match one(s) {
            Ok(v) => println!("{v}"),
            Err(e) => println!("{}", serde_json::json!({ "error": e })),
        }
    }
}
