//! Textbook loci worked by hand, and the locus against the closed loop built independently.

use super::*;

/// The loop of g(s) = 1/D(s) in controllable companion form, D monic (descending).
fn companion(den: &[f64], num: &[f64]) -> Loop {
    let n = den.len() - 1;
    let a = DMatrix::from_fn(n, n, |i, j| {
        if i + 1 < n {
            if j == i + 1 { 1.0 } else { 0.0 }
        } else {
            -den[n - j]
        }
    });
    let mut b = vec![0.0; n];
    b[n - 1] = 1.0;
    // c_j = coefficient of s^j in N (strictly proper).
    let c: Vec<f64> = (0..n)
        .map(|j| {
            let k = num.len() as isize - 1 - j as isize;
            if k >= 0 { num[k as usize] } else { 0.0 }
        })
        .collect();
    Loop {
        model: "test".into(),
        time_unit: "s".into(),
        input: Signal::new("u", "1"),
        output: Signal::new("y", "1"),
        output_definition: "y".into(),
        states: (0..n).map(|i| Signal::new(&format!("x{i}"), "1")).collect(),
        a,
        b,
        c,
        d: 0.0,
    }
}

fn locus(l: &Loop, sign: Sign) -> RootLocus {
    root_locus(l, sign, &Gains::Auto, &LocusParams::default()).unwrap()
}

#[test]
fn breakaway_of_one_over_s_s_plus_2() {
    // 1 + k/(s(s+2)) = 0: s² + 2s + k, double root at s = −1 when k = 1.
    let l = companion(&[1.0, 2.0, 0.0], &[1.0]);
    let rl = locus(&l, Sign::Negative);
    assert_eq!(rl.breakaways.len(), 1, "{:?}", rl.breakaways);
    let b = &rl.breakaways[0];
    assert!((b.point.re + 1.0).abs() < 1e-12 && b.point.im == 0.0);
    assert!((b.gain - 1.0).abs() < 1e-12);
    assert_eq!(b.kind, BreakKind::Breakaway);
    // Asymptotes ±90° from the centroid −1; departure 180° from 0 and 0° from −2.
    let asy = rl.asymptotes.as_ref().unwrap();
    assert!((asy.centroid + 1.0).abs() < 1e-12);
    assert_eq!(asy.angles_deg, vec![-90.0, 90.0]);
    for d in &rl.departures {
        let expected = if d.at.re == 0.0 { 180.0 } else { 0.0 };
        assert!((d.angles_deg[0].abs() - expected).abs() < 1e-9, "{d:?}");
    }
    // The breakaway gain is among the gains and the roots there are double.
    let g = rl.gains.iter().position(|k| *k == b.gain).unwrap();
    for r in &rl.roots[g] {
        assert!((r.re + 1.0).abs() < 1e-6 && r.im.abs() < 1e-6, "{r:?}");
    }
    // Durham's positive feedback of the same g: k = −1 in u = K y + r, so the breakaway
    // is not in 0..∞ (the locus runs along the real axis away from the poles).
    let pos = locus(&l, Sign::Positive);
    assert!(pos.breakaways.is_empty(), "{:?}", pos.breakaways);
}

#[test]
fn breakaway_with_a_zero() {
    // g = (s+3)/(s(s+1)(s+2)): N'D − N D' = 0 is s³ + 6s² + 9s + 3 = 0 (by hand); its root
    // in (−1, 0) is the breakaway, with k = −D/N there.
    let l = companion(&[1.0, 3.0, 2.0, 0.0], &[1.0, 3.0]);
    let rl = locus(&l, Sign::Negative);
    let cubic = |s: f64| ((s + 6.0) * s + 9.0) * s + 3.0;
    let (mut lo, mut hi) = (-1.0, 0.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if (cubic(mid) > 0.0) == (cubic(hi) > 0.0) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let s = 0.5 * (lo + hi);
    let k = -(s * (s + 1.0) * (s + 2.0)) / (s + 3.0);
    let found: Vec<_> = rl.breakaways.iter().filter(|b| b.gain > 0.0).collect();
    assert_eq!(found.len(), 1, "{:?}", rl.breakaways);
    assert!(
        (found[0].point.re - s).abs() < 1e-12,
        "{:?} vs {s}",
        found[0]
    );
    assert!((found[0].gain - k).abs() < 1e-12);
    // Relative degree 2: asymptotes ±90° about (0 − 1 − 2 + 3)/2 = 0.
    let asy = rl.asymptotes.unwrap();
    assert!(asy.centroid.abs() < 1e-12);
}

#[test]
fn jw_crossing_of_one_over_s_s1_s2() {
    // 1 + k/(s(s+1)(s+2)) = 0: s³ + 3s² + 2s + k; at s = jω, 2ω − ω³ = 0 and k = 3ω²:
    // ω = √2, k = 6 (Routh).
    let l = companion(&[1.0, 3.0, 2.0, 0.0], &[1.0]);
    let rl = locus(&l, Sign::Negative);
    let c: Vec<_> = rl.crossings.iter().filter(|c| c.omega > 0.0).collect();
    assert_eq!(c.len(), 1, "{:?}", rl.crossings);
    assert!((c[0].omega - 2f64.sqrt()).abs() < 1e-12);
    assert!((c[0].gain - 6.0).abs() < 1e-12);
    // The default range passes the crossing: the last roots are unstable.
    assert!(rl.roots.last().unwrap().iter().any(|r| r.re > 0.0));
    // Asymptotes at ±60° and 180° about −1.
    let asy = rl.asymptotes.unwrap();
    assert!((asy.centroid + 1.0).abs() < 1e-12);
    for (a, e) in asy.angles_deg.iter().zip([-60.0, 60.0, 180.0]) {
        assert!((a - e).abs() < 1e-9, "{:?}", asy.angles_deg);
    }
}

#[test]
fn locus_points_are_the_poles_of_the_closed_loop_law() {
    // Every point is an eigenvalue of control::close_loop with the gain as a law.
    let l = companion(&[1.0, 3.0, 7.0, 5.0, 2.0], &[2.0, 1.0, 4.0]);
    let ss = StateSpace {
        name: "test".into(),
        states: (0..4).map(|i| Signal::new(&format!("x{i}"), "1")).collect(),
        inputs: vec![Signal::new("u", "1")],
        a: l.a.clone(),
        b: DMatrix::from_column_slice(4, 1, &l.b),
        time_unit: "s".into(),
        outputs: Vec::new(),
    };
    // u = k c x as one path per state x_j with gain k c_j.
    let rl = root_locus(
        &l,
        Sign::Positive,
        &Gains::Range {
            from: -3.0,
            to: 3.0,
        },
        &LocusParams::default(),
    )
    .unwrap();
    for (k, roots) in rl.gains.iter().zip(&rl.roots).step_by(7) {
        let law = crate::control::Law {
            feedback: (0..4)
                .filter(|&j| l.c[j] != 0.0)
                .map(|j| crate::control::Feedback {
                    input: "u".into(),
                    output: format!("x{j}"),
                    gain: k * l.c[j],
                    filter: None,
                })
                .collect(),
            actuators: vec![],
            interconnects: Vec::new(),
        };
        let ctx = OutputContext {
            airspeed: None,
            g: 9.80665,
            gamma_ref_rad: 0.0,
            pilot_x: None,
            speed_unit: "m/s".into(),
            alpha_ref_rad: 0.0,
            curved_reference: None,
        };
        let cl = crate::control::close_loop(&ss, &law, &ctx).unwrap();
        let mut exact = crate::eigen::eigenvalues(&cl.a).unwrap();
        for r in roots {
            let s = Complex::new(r.re, r.im);
            let (i, d) = exact
                .iter()
                .enumerate()
                .map(|(i, e)| (i, (e - s).norm()))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap();
            assert!(d <= 1e-9 * (1.0 + s.norm()), "k = {k}: {s} vs {exact:?}");
            exact.remove(i);
        }
    }
}

#[test]
fn branches_are_continuous_and_start_at_the_poles() {
    let l = companion(&[1.0, 3.0, 7.0, 5.0, 2.0], &[2.0, 1.0, 4.0]);
    let rl = locus(&l, Sign::Negative);
    assert_eq!(rl.gains[0], 0.0);
    let size = 10.0;
    for g in 1..rl.gains.len() {
        for (a, b) in rl.roots[g - 1].iter().zip(&rl.roots[g]) {
            let step = (a.re - b.re).hypot(a.im - b.im);
            let scale = a.re.hypot(a.im).max(b.re.hypot(b.im)).max(0.01 * size);
            assert!(
                step <= 0.06 * scale || rl.gains[g] - rl.gains[g - 1] < 1e-6,
                "{g}"
            );
        }
    }
    // Departure: the first step from each complex pole leaves at the departure angle.
    for d in rl.departures.iter().filter(|d| d.at.im > 0.0) {
        let i = rl.roots[0]
            .iter()
            .position(|r| (r.re - d.at.re).abs() < 1e-12 && (r.im - d.at.im).abs() < 1e-12)
            .unwrap();
        let mut cl = ClosedLoop::new(&l, Sign::Negative);
        let near = cl.roots(1e-7).unwrap();
        let moved = matched(
            &rl.roots[0]
                .iter()
                .map(|r| Complex::new(r.re, r.im))
                .collect::<Vec<_>>(),
            near,
        )[i];
        let angle = (moved - Complex::new(d.at.re, d.at.im)).arg().to_degrees();
        assert!((angle - d.angles_deg[0]).abs() < 1e-3, "{angle} vs {d:?}");
    }
}

#[test]
fn gain_selection_hits_its_target() {
    let l = companion(&[1.0, 3.0, 2.0, 0.0], &[1.0]);
    let rl = locus(&l, Sign::Negative);
    let sel = select(&rl, &l, &Target::Zeta(0.5)).unwrap();
    assert!(!sel.is_empty());
    for s in &sel {
        let z = -s.root.re / s.root.re.hypot(s.root.im);
        assert!((z - 0.5).abs() < 1e-9, "{s:?}");
    }
    // The rlocfind of the crossing point gives k = 6.
    let at = select(&rl, &l, &Target::At(Complex::new(0.0, 2f64.sqrt()))).unwrap();
    assert!((at[0].gain - 6.0).abs() < 1e-6, "{at:?}");
    assert!(at[0].distance.unwrap() < 1e-6);
    let wn = select(&rl, &l, &Target::Wn(1.0)).unwrap();
    assert!(
        wn.iter()
            .all(|s| (s.root.re.hypot(s.root.im) - 1.0).abs() < 1e-9)
    );
    let tau = select(&rl, &l, &Target::Tau(1.0 / 2.5)).unwrap();
    assert!(
        tau.iter()
            .all(|s| (s.root.re + 2.5).abs() < 1e-9 && s.root.im == 0.0),
        "{tau:?}"
    );
    assert!(matches!(
        select(&rl, &l, &Target::Zeta(1.5)),
        Err(LocusError::BadTarget(_))
    ));
    // τ = 0.9 is a root at −1.11, between the poles −1 and −2: not on the locus.
    assert!(matches!(
        select(&rl, &l, &Target::Tau(0.9)),
        Err(LocusError::Unreached { .. })
    ));
}

#[test]
fn bad_ranges_and_points() {
    let l = companion(&[1.0, 2.0, 0.0], &[1.0]);
    for (from, to) in [(1.0, 1.0), (2.0, 1.0), (0.0, f64::NAN)] {
        let e = root_locus(
            &l,
            Sign::Positive,
            &Gains::Range { from, to },
            &LocusParams::default(),
        )
        .unwrap_err();
        assert!(matches!(e, LocusError::BadRange { .. }), "{e}");
        assert_eq!(e.kind(), ErrorKind::Input);
    }
    for (text, s) in [
        ("-2+2j", Complex::new(-2.0, 2.0)),
        ("-2 - 2j", Complex::new(-2.0, -2.0)),
        ("-0.5", Complex::new(-0.5, 0.0)),
        ("3j", Complex::new(0.0, 3.0)),
        ("-1e-1+j", Complex::new(-0.1, 1.0)),
    ] {
        assert_eq!(Target::parse_point(text).unwrap(), s, "{text}");
    }
    assert!(Target::parse_point("abc").is_err());
    assert!(Target::parse_point("").is_err());
}

#[test]
fn assignment_is_optimal() {
    let prev = [
        Complex::new(0.0, 0.0),
        Complex::new(1.0, 0.0),
        Complex::new(5.0, 0.0),
    ];
    let next = vec![
        Complex::new(5.1, 0.0),
        Complex::new(0.9, 0.0),
        Complex::new(0.1, 0.0),
    ];
    let m = matched(&prev, next);
    assert_eq!(m[0].re, 0.1);
    assert_eq!(m[1].re, 0.9);
    assert_eq!(m[2].re, 5.1);
}
