//! The Nyquist count beside the margins (issue #14 item 4): closed-loop eigenvalues (Z),
//! open-loop right-half-plane poles (P) and the encirclements of −1 counted from the
//! frequency response (N) satisfy Z = N + P on loops with several crossovers, unstable
//! open loops and integrators.

use phugoid::transfer::{self, nyquist};

use crate::common::run;

/// (Z, P, N, stable) of L = k c(sI − A)⁻¹b.
fn loop_of(a: &[f64], b: &[f64], c: &[f64], k: f64) -> (usize, usize, Option<i64>, bool) {
    let (ss, out) = crate::common::siso(a, b, c);
    let set =
        transfer::transfer_functions(&ss, &[0], std::slice::from_ref(&out), &Default::default())
            .unwrap();
    let f = &set.functions[0];
    let closed = nyquist::closed_loop_poles(&ss, 0, &out, k).unwrap();
    let st = nyquist::loop_stability(f, k, &closed);
    assert!(st.agrees, "Z = N + P fails: {st:?}");
    (
        st.closed_loop_unstable,
        st.open_loop_unstable,
        st.encirclements,
        st.stable,
    )
}

#[test]
fn classical_loops() {
    // L = 2/(s − 1): 1 + L = (s + 1)/(s − 1), one counter-clockwise encirclement.
    assert_eq!(loop_of(&[1.0], &[1.0], &[2.0], 1.0), (0, 1, Some(-1), true));
    // L = 0.5/(s − 1): not enough gain, the closed loop keeps the unstable pole.
    assert_eq!(loop_of(&[1.0], &[1.0], &[0.5], 1.0), (1, 1, Some(0), false));
    // L = k/(s(s + 1)) (an integrator, indented around): stable for every k > 0.
    let a = [0.0, 1.0, 0.0, -1.0];
    assert_eq!(
        loop_of(&a, &[0.0, 1.0], &[1.0, 0.0], 5.0),
        (0, 0, Some(0), true)
    );
    // L = 1/(s²(s + 1)): s³ + s² + 1 has two right-half-plane roots; N = 2.
    let a3 = [0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -1.0];
    assert_eq!(
        loop_of(&a3, &[0.0, 0.0, 1.0], &[1.0, 0.0, 0.0], 1.0),
        (2, 0, Some(2), false)
    );
    // L = k/((s + 1)³): stable below k = 8, two encirclements above.
    let a4 = [0.0, 1.0, 0.0, 0.0, 0.0, 1.0, -1.0, -3.0, -3.0];
    assert_eq!(
        loop_of(&a4, &[0.0, 0.0, 1.0], &[1.0, 0.0, 0.0], 7.9),
        (0, 0, Some(0), true)
    );
    assert_eq!(
        loop_of(&a4, &[0.0, 0.0, 1.0], &[1.0, 0.0, 0.0], 8.1),
        (2, 0, Some(2), false)
    );
}

#[test]
fn several_crossovers_and_a_lightly_damped_resonance() {
    // Issue #13's resonance, L = 4e-4/(s² + 2e-4 s + 1): crossovers at 0.99983 and
    // 1.00017 rad/s, a stable loop.
    let (z, p, n, stable) = loop_of(&[0.0, 1.0, -1.0, -2e-4], &[0.0, 4e-4], &[1.0, 0.0], 1.0);
    assert_eq!((z, p, n, stable), (0, 0, Some(0), true));
    // The same resonance with an unstable pair (−2e-4 → +2e-4): P = 2, and the loop gain
    // 4e-4 is too small to move it.
    let (z, p, n, _) = loop_of(&[0.0, 1.0, -1.0, 2e-4], &[0.0, 4e-4], &[1.0, 0.0], 1.0);
    assert_eq!((z, p, n), (2, 2, Some(0)));
    // Conditionally stable L = k (s + 1)²/s³: s³ + k s² + 2k s + k is stable for k > 1/2
    // only; the Nyquist plot then crosses the negative real axis twice.
    let a = [0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0];
    let b = [0.0, 0.0, 1.0];
    let c = [1.0, 2.0, 1.0];
    assert_eq!(loop_of(&a, &b, &c, 2.0), (0, 0, Some(0), true));
    assert_eq!(loop_of(&a, &b, &c, 0.3), (2, 0, Some(2), false));
}

#[test]
fn the_a4_pitch_damper_margins_say_the_loop_is_stable() {
    // The case: `--margins --loop-gain -0.222` is Durham's pitch damper (K = +0.222
    // in u = K y + r). Its phase margin is −47° at 0.089 rad/s, yet the closed loop is
    // stable, and the table now says so with Z = N + P = 0.
    let (code, out, err) = run(&[
        "transfer",
        "aircraft/a4-skyhawk.toml",
        "--input",
        "elevator",
        "--output",
        "q",
        "--margins",
        "--loop-gain",
        "-0.222",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let header = out
        .lines()
        .find(|l| l.starts_with("model,input,output,loop_gain"))
        .unwrap();
    assert!(
        header.ends_with("closed_loop,rhp_poles_open_loop,rhp_poles_closed_loop,encirclements"),
        "{header}"
    );
    let row = out.lines().last().unwrap();
    assert!(row.contains(",-46.97"), "{row}");
    assert!(row.ends_with(",stable,0,0,0"), "{row}");
    // The opposite sign destabilizes the short period: two right-half-plane poles, two
    // encirclements.
    let (_, out, _) = run(&[
        "transfer",
        "aircraft/a4-skyhawk.toml",
        "--input",
        "elevator",
        "--output",
        "q",
        "--margins",
        "--loop-gain",
        "0.222",
        "--format",
        "csv",
    ]);
    assert!(
        out.lines().last().unwrap().ends_with(",unstable,0,2,2"),
        "{out}"
    );
}
