//! Named outputs y = C x + D u in state-space files (issue #14 item 1): read with located
//! errors, one output vocabulary with the states and derived outputs, carried through
//! closed loops and `--combine`.

use nalgebra::Complex;
use phugoid::control;
use phugoid::{aircraft, flight_condition, transfer};

use crate::common::run;

/// ẋ₁ = x₂, ẋ₂ = −2x₁ − 3x₂ + u: G₁ = 1/((s + 1)(s + 2)); y = 4x₁ + x₂ + 0.5u.
const FILE: &str = r#"name = "outputs"
units = "si"
[state_space.sys]
states = ["x1", "x2"]
state_units = ["1", "1"]
inputs = ["u", "w"]
input_units = ["1", "1"]
A = [[0.0, 1.0], [-2.0, -3.0]]
B = [[0.0, 0.0], [1.0, 2.0]]
outputs = ["y"]
output_units = ["1"]
C = [[4.0, 1.0]]
D = [[0.5, 0.0]]
"#;

fn write(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("phugoid-outputs-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// y/u = (s + 4)/((s + 1)(s + 2)) + 0.5, by hand.
fn g(s: Complex<f64>) -> Complex<f64> {
    (s + 4.0) / ((s + 1.0) * (s + 2.0)) + 0.5
}

#[test]
fn a_file_output_is_an_output_like_any_other() {
    let path = write("ok.toml", FILE);
    let a = aircraft::load(&path).unwrap();
    let models = flight_condition::prepare_models(&a, &Default::default())
        .unwrap()
        .models;
    let ss = &models[0];
    assert_eq!(ss.outputs[0].c, vec![4.0, 1.0]);
    let ctx = transfer::output_context(&a, a.units, None, None);
    let y = transfer::output(ss, "y", &ctx).unwrap();
    let set = transfer::transfer_functions(ss, &[0], std::slice::from_ref(&y), &Default::default())
        .unwrap();
    let f = &set.functions[0];
    // (s + 4)/(s² + 3s + 2) + 0.5 = (0.5 s² + 2.5 s + 5)/(s² + 3s + 2).
    for (got, want) in f.numerator.iter().zip([0.5, 2.5, 5.0]) {
        assert!((got - want).abs() < 1e-12, "{:?}", f.numerator);
    }
    assert!((f.dc_gain.unwrap() - 2.5).abs() < 1e-12);
    // Listed with the states when no output is asked for.
    let (code, out, err) = run(&["transfer", path.to_str().unwrap(), "--format", "csv"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.lines().any(|l| l.contains(",y,1,")), "{out}");
}

#[test]
fn feedback_from_a_file_output_with_feedthrough_and_its_closed_loop_output() {
    // u = k y + r with y = c x + d u: u = (r + k c x)/(1 − k d); the closed loop's y/r is
    // G/(1 − k G) (positive feedback), which the carried output must reproduce.
    let path = write("fb.toml", FILE);
    let a = aircraft::load(&path).unwrap();
    let models = flight_condition::prepare_models(&a, &Default::default())
        .unwrap()
        .models;
    let ctx = transfer::output_context(&a, a.units, None, None);
    let k = -0.8;
    let law = control::Law {
        feedback: control::parse_feedback(&format!("u = {k}*y")).unwrap(),
        ..Default::default()
    };
    let cl = control::close_loop(&models[0], &law, &ctx).unwrap();
    // A + b k c/(1 − k d) by hand.
    let den = 1.0 - k * 0.5;
    let want = [0.0, 1.0, -2.0 + k * 4.0 / den, -3.0 + k / den];
    for (got, w) in cl.a.transpose().iter().zip(want) {
        assert!((got - w).abs() < 1e-12, "{}", cl.a);
    }
    let y = transfer::output(&cl, "y", &ctx).unwrap();
    assert_eq!(y.c.len(), 2);
    for w in [0.1, 1.0, 7.0] {
        let s = Complex::new(0.0, w);
        let n = cl.n_states();
        let m = nalgebra::DMatrix::from_fn(n, n, |i, j| {
            (if i == j { s } else { Complex::new(0.0, 0.0) }) - Complex::new(cl.a[(i, j)], 0.0)
        });
        let b = nalgebra::DVector::from_fn(n, |i, _| Complex::new(cl.b[(i, 0)], 0.0));
        let x = m.lu().solve(&b).unwrap();
        let ours: Complex<f64> = (0..n).map(|i| x[i] * y.c[i]).sum::<Complex<f64>>() + y.d[0];
        let exact = g(s) / (1.0 - k * g(s));
        assert!(
            (ours - exact).norm() < 1e-12 * exact.norm(),
            "ω {w}: {ours} vs {exact}"
        );
    }
    // Through --combine the output's D gains the combined input's column.
    let comb =
        transfer::with_combined_input(&models[0], "both", &[("u".into(), 1.0), ("w".into(), -2.0)])
            .unwrap();
    assert_eq!(comb.outputs[0].d, vec![0.5, 0.0, 0.5]);
}

#[test]
fn output_mistakes_are_located() {
    let cases = [
        (
            FILE.replace("C = [[4.0, 1.0]]", "C = [[4.0, 1.0, 2.0]]"),
            "C row 1 has 3 entries",
        ),
        (
            FILE.replace("D = [[0.5, 0.0]]", "D = [[0.5]]"),
            "D row 1 has 1 entries",
        ),
        (
            FILE.replace("outputs = [\"y\"]", "outputs = [\"x1\"]"),
            "named twice",
        ),
        (
            FILE.replace("C = [[4.0, 1.0]]\n", ""),
            "`outputs` needs `C`",
        ),
        (
            FILE.replace("outputs = [\"y\"]\noutput_units = [\"1\"]\n", ""),
            "`C` needs `outputs`",
        ),
        (
            FILE.replace("output_units = [\"1\"]", "output_units = [\"furlong\"]"),
            "unknown unit",
        ),
    ];
    for (i, (text, needle)) in cases.into_iter().enumerate() {
        let p = write(&format!("bad{i}.toml"), &text);
        let (code, _, err) = run(&["modes", p.to_str().unwrap()]);
        assert_eq!(code, 2, "{needle}: {err}");
        assert!(err.contains(needle), "{needle}: {err}");
        assert!(err.contains(&format!("bad{i}.toml:")), "{err}");
    }
}
