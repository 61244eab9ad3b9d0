//! Multiple roots (`eigen::clusters`) and exact structural roots (balancing permutation) on
//! the bad inputs of the 2026-12-16 hardening run (shared/reference/bad-inputs:
//! ss_jordan, ss_repeated, ss_nilpotent, ss_zeroA) and on the same structures hidden by an
//! orthogonal similarity, where the computed roots are split by rounding (√ε for a double
//! defective root, ε^{1/3} for a triple one) and must be put back together.

use nalgebra::{Complex, DMatrix};
use phugoid::eigen::{self, ClusterParams, EigenError, clusters};

fn clusters_of(a: &DMatrix<f64>) -> (Vec<Complex<f64>>, Vec<eigen::Cluster>) {
    let values = eigen::eigenvalues(a).expect("eigenvalues");
    let c = clusters(a, &values, &ClusterParams::default()).expect("clusters");
    // Every index in exactly one cluster.
    let mut seen = vec![0usize; values.len()];
    for cl in &c {
        assert_eq!(cl.members.len(), cl.multiplicity);
        assert!(cl.geometric_multiplicity >= 1 && cl.geometric_multiplicity <= cl.multiplicity);
        assert_eq!(cl.defective, cl.geometric_multiplicity < cl.multiplicity);
        for &i in &cl.members {
            seen[i] += 1;
        }
    }
    assert!(seen.iter().all(|&k| k == 1), "partition: {seen:?}");
    (values, c)
}

/// Householder reflector H = I − 2 v vᵀ / vᵀv for a fixed dense v (orthogonal, symmetric):
/// H M H hides any structure from the balancing permutation.
fn hide(m: &DMatrix<f64>) -> DMatrix<f64> {
    let n = m.nrows();
    let v: Vec<f64> = (0..n)
        .map(|i| 1.0 + 0.37 * i as f64 - 0.05 * (i * i) as f64)
        .collect();
    let vtv: f64 = v.iter().map(|x| x * x).sum();
    let h = DMatrix::from_fn(n, n, |i, j| {
        (if i == j { 1.0 } else { 0.0 }) - 2.0 * v[i] * v[j] / vtv
    });
    &h * m * &h
}

fn block_diag(blocks: &[DMatrix<f64>]) -> DMatrix<f64> {
    let n: usize = blocks.iter().map(|b| b.nrows()).sum();
    let mut out = DMatrix::zeros(n, n);
    let mut k = 0;
    for b in blocks {
        out.view_mut((k, k), (b.nrows(), b.nrows())).copy_from(b);
        k += b.nrows();
    }
    out
}

fn jordan(lambda: f64, k: usize) -> DMatrix<f64> {
    DMatrix::from_fn(k, k, |i, j| {
        if i == j {
            lambda
        } else if j == i + 1 {
            1.0
        } else {
            0.0
        }
    })
}

#[test]
fn ss_jordan_is_one_defective_triple_root_exactly() {
    // bad-inputs/ss_jordan.toml: A = J₃(−1). Outcome 2026-12-16: "modal matrix singular".
    let a = jordan(-1.0, 3);
    let (values, c) = clusters_of(&a);
    assert!(
        values.iter().all(|&z| z == Complex::new(-1.0, 0.0)),
        "{values:?}"
    );
    assert_eq!(c.len(), 1);
    assert_eq!((c[0].re, c[0].im), (-1.0, 0.0));
    assert_eq!((c[0].multiplicity, c[0].geometric_multiplicity), (3, 1));
    assert!(c[0].defective);
}

#[test]
fn ss_repeated_is_one_nondefective_quadruple_root() {
    // bad-inputs/ss_repeated.toml: A = −I₄ ("eigenvalues 1 and 2 coincide" on 2026-12-16).
    let a = -DMatrix::<f64>::identity(4, 4);
    let (values, c) = clusters_of(&a);
    assert!(values.iter().all(|&z| z == Complex::new(-1.0, 0.0)));
    assert_eq!(c.len(), 1);
    assert_eq!((c[0].multiplicity, c[0].geometric_multiplicity), (4, 4));
    assert!(!c[0].defective);
}

#[test]
fn ss_nilpotent_and_zero_a_give_exact_zeros() {
    // bad-inputs/ss_nilpotent.toml (chain of integrators) and ss_zeroA.toml (A = 0).
    let nil = jordan(0.0, 3);
    let (values, c) = clusters_of(&nil);
    assert!(
        values.iter().all(|&z| z == Complex::new(0.0, 0.0)),
        "{values:?}"
    );
    assert_eq!(c.len(), 1);
    assert_eq!(
        (c[0].re, c[0].multiplicity, c[0].geometric_multiplicity),
        (0.0, 3, 1)
    );
    assert!(c[0].defective);

    let zero = DMatrix::<f64>::zeros(2, 2);
    let (values, c) = clusters_of(&zero);
    assert!(values.iter().all(|&z| z == Complex::new(0.0, 0.0)));
    assert_eq!(
        (c.len(), c[0].multiplicity, c[0].geometric_multiplicity),
        (1, 2, 2)
    );
    assert!(!c[0].defective);
}

#[test]
fn decoupled_integrators_are_exact_zeros_in_a_coupled_model() {
    // A 6-state model whose last two states (position-like) integrate the others but feed
    // nothing back: their roots are structurally zero and must come out as 0, not ±1e-17.
    let mut a = DMatrix::from_row_slice(
        6,
        6,
        &[
            -0.5, 2.0, 0.1, 0.0, 0.0, 0.0, //
            -3.0, -0.4, 0.0, 0.2, 0.0, 0.0, //
            0.3, 0.0, -1.2, 1.0, 0.0, 0.0, //
            0.0, 0.1, -2.0, -0.3, 0.0, 0.0, //
            1.0, 0.0, 0.5, 0.0, 0.0, 0.0, //
            0.0, 1.0, 0.0, 0.7, 0.0, 0.0,
        ],
    );
    // Shuffle the state order so the structure is not at the end already.
    a.swap_rows(1, 4);
    a.swap_columns(1, 4);
    let values = eigen::eigenvalues(&a).unwrap();
    let zeros = values
        .iter()
        .filter(|z| **z == Complex::new(0.0, 0.0))
        .count();
    assert_eq!(zeros, 2, "{values:?}");
    let eig = eigen::eigen(&a).unwrap();
    assert_eq!(
        eig.values
            .iter()
            .filter(|z| **z == Complex::new(0.0, 0.0))
            .count(),
        2
    );
    assert!(eig.residual(&a) < 1e-13);
    let (_, c) = clusters_of(&a);
    let zero = c
        .iter()
        .find(|c| c.re == 0.0 && c.im == 0.0)
        .expect("zero root");
    assert_eq!((zero.multiplicity, zero.geometric_multiplicity), (2, 2));
}

#[test]
fn hidden_jordan_blocks_are_regrouped_with_their_multiplicity() {
    // J₂(−1) ⊕ J₃(0.5) ⊕ (−3) under an orthogonal similarity: the permutation finds
    // nothing, the computed roots split by ~√ε and ~ε^{1/3} (relative to ‖A‖).
    let a = hide(&block_diag(&[
        jordan(-1.0, 2),
        jordan(0.5, 3),
        DMatrix::from_element(1, 1, -3.0),
    ]));
    let (values, c) = clusters_of(&a);
    let spread_raw = values
        .iter()
        .filter(|z| (z.re - 0.5).abs() < 0.1)
        .map(|z| (z - Complex::new(0.5, 0.0)).norm())
        .fold(0.0, f64::max);
    assert!(
        spread_raw > 1e-9,
        "roots were not split ({spread_raw:e}): test is moot"
    );
    assert_eq!(c.len(), 3, "{c:#?}");
    let find = |x: f64| c.iter().find(|c| (c.re - x).abs() < 1e-6).expect("cluster");
    let triple = find(0.5);
    assert_eq!((triple.multiplicity, triple.geometric_multiplicity), (3, 1));
    assert_eq!(triple.im, 0.0);
    assert!(
        (triple.re - 0.5).abs() < 1e-12,
        "mean {:e}",
        triple.re - 0.5
    );
    let double = find(-1.0);
    assert_eq!((double.multiplicity, double.geometric_multiplicity), (2, 1));
    assert!((double.re + 1.0).abs() < 1e-12);
    assert_eq!(find(-3.0).multiplicity, 1);
}

#[test]
fn hidden_repeated_roots_of_a_diagonalizable_matrix_are_not_defective() {
    let d = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![
        2.0, 2.0, 2.0, -1.0, 0.25,
    ]));
    let (_, c) = clusters_of(&hide(&d));
    assert_eq!(c.len(), 3);
    let triple = c.iter().find(|c| c.multiplicity == 3).expect("triple root");
    assert!((triple.re - 2.0).abs() < 1e-13 && triple.im == 0.0);
    assert_eq!(triple.geometric_multiplicity, 3);
    assert!(!triple.defective);
}

#[test]
fn a_real_double_root_split_into_a_complex_pair_is_real() {
    // J₂(−2) hidden: rounding may make the pair −2 ± 1e-8 j (issue #13's "oscillatory with
    // a period of 1.2e7 s"); the cluster is the real double root −2.
    let a = hide(&block_diag(&[
        jordan(-2.0, 2),
        DMatrix::from_element(1, 1, 1.0),
    ]));
    let (_, c) = clusters_of(&a);
    let double = c.iter().find(|c| c.multiplicity == 2).expect("double root");
    assert_eq!(double.im, 0.0);
    assert!((double.re + 2.0).abs() < 1e-12);
    assert!(double.defective);
}

#[test]
fn a_repeated_defective_complex_pair_gives_mirror_clusters() {
    // [[C, I], [0, C]], C = [[0, 1], [−1, 0]]: ±j, each a defective double root.
    let mut m = DMatrix::<f64>::zeros(4, 4);
    for k in [0, 2] {
        m[(k, k + 1)] = 1.0;
        m[(k + 1, k)] = -1.0;
    }
    m[(0, 2)] = 1.0;
    m[(1, 3)] = 1.0;
    let (_, c) = clusters_of(&hide(&m));
    assert_eq!(c.len(), 2, "{c:#?}");
    assert_eq!(c[0].re, c[1].re);
    assert_eq!(c[0].im, -c[1].im);
    for cl in &c {
        assert_eq!((cl.multiplicity, cl.geometric_multiplicity), (2, 1));
        assert!((cl.im.abs() - 1.0).abs() < 1e-12 && cl.re.abs() < 1e-12);
    }
}

#[test]
fn close_but_distinct_roots_stay_apart() {
    // Roots 1 and 1 + 1e-5 (‖A‖ ≈ 2.4): far outside √(16 n ε) ‖A‖ ≈ 1e-7, and 1, 1.001, 1.002
    // (inside the ε^{1/3} radius 1e-4·‖A‖… no: 1e-3 is outside; and the coefficient test
    // rejects a genuine spread even where a radius would not).
    let d = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, 1.0 + 1e-5, -1.0]));
    let (_, c) = clusters_of(&hide(&d));
    assert_eq!(c.len(), 3, "{c:#?}");
    let d = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![
        1.0,
        1.0 + 2e-5,
        1.0 + 4e-5,
        1.0 + 6e-5,
    ]));
    let (_, c) = clusters_of(&hide(&d));
    assert_eq!(c.len(), 4, "{c:#?}");
}

#[test]
fn random_matrices_have_only_simple_roots() {
    let mut state: u64 = 0x1234_5678_9ABC_DEF1;
    let mut next = move || {
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        (state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    for n in [3, 8, 20, 50] {
        let a = DMatrix::from_fn(n, n, |_, _| next());
        let (_, c) = clusters_of(&a);
        assert_eq!(c.len(), n);
        assert!(c.iter().all(|c| c.multiplicity == 1 && !c.defective));
    }
}

#[test]
fn bad_arguments_are_errors() {
    let a = DMatrix::<f64>::identity(2, 2);
    let one = [Complex::new(1.0, 0.0)];
    assert_eq!(
        clusters(&a, &one, &ClusterParams::default()),
        Err(EigenError::CountMismatch {
            values: 1,
            order: 2
        })
    );
    let nan = [Complex::new(1.0, 0.0), Complex::new(f64::NAN, 0.0)];
    assert!(matches!(
        clusters(&a, &nan, &ClusterParams::default()),
        Err(EigenError::NonFinite { row: 1, col: 0 })
    ));
    let mut b = a.clone();
    b[(0, 1)] = f64::INFINITY;
    assert!(clusters(&b, &one, &ClusterParams::default()).is_err());
}

#[test]
fn huge_and_tiny_entries_do_not_panic() {
    for scale in [1e308, 1e-308, 1e300, 5e-324] {
        let a = DMatrix::from_row_slice(3, 3, &[1.0, 0.5, 0.5, -1.0, 1.0, 0.75, 0.25, -0.5, 1.0])
            * scale;
        match eigen::eigen(&a) {
            Ok(e) => {
                assert!(
                    e.values
                        .iter()
                        .all(|z| z.re.is_finite() && z.im.is_finite())
                );
                let c = clusters(&a, &e.values, &ClusterParams::default()).unwrap();
                assert!(!c.is_empty());
            }
            Err(err) => assert!(matches!(err, EigenError::Overflow { .. }), "{err}"),
        }
        assert!(eigen::eigenvalues(&a).is_ok() || scale > 1e300);
    }
    // 1e308 everywhere: eigenvalue 3e308 overflows, an error and no panic.
    let a = DMatrix::from_element(3, 3, 1e308);
    assert!(matches!(
        eigen::eigenvalues(&a),
        Err(EigenError::Overflow { .. })
    ));
}

fn modes_of(a: DMatrix<f64>) -> phugoid::modes::ModalAnalysis {
    use phugoid::state_space::{Signal, StateSpace};
    let n = a.nrows();
    let ss = StateSpace {
        name: "m".into(),
        states: (0..n).map(|i| Signal::new(&format!("x{i}"), "1")).collect(),
        inputs: vec![Signal::new("u", "1")],
        a,
        b: DMatrix::zeros(n, 1),
        time_unit: "s".into(),
        outputs: Vec::new(),
    };
    phugoid::modes::analyze(&ss).expect("modes")
}

#[test]
fn modes_of_a_hidden_double_zero_root_are_neutral() {
    // Issue #13 item 5: a double zero root came out as +3.2e-8 "unstable" (time to double
    // 2.2e7 s) and −3.2e-8 "stable". Put back together, both are the zero root.
    let a = hide(&block_diag(&[jordan(0.0, 2), jordan(-3.0, 1)]));
    let m = modes_of(a);
    let neutral: Vec<_> = m
        .modes
        .iter()
        .filter(|md| md.metrics.stability == phugoid::modes::Stability::Neutral)
        .collect();
    assert_eq!(neutral.len(), 2, "{:?}", m.eigenvalues);
    assert!(
        neutral
            .iter()
            .all(|md| md.metrics.t_double.is_none() && !md.oscillatory)
    );
    assert!(
        m.warnings
            .iter()
            .any(|w| w.kind == phugoid::modes::WarningKind::MultipleRoot
                && w.message.contains("2-fold root")),
        "{:?}",
        m.warnings
    );
}

#[test]
fn modes_of_a_hidden_double_real_root_are_real() {
    // A defective double root at −2, split by rounding into −2 ± 1.5e-8j, was shown as an
    // "oscillatory" mode with a period of 4e8 s and ζ = 0.99999999: it is two real roots.
    let m = modes_of(hide(&block_diag(&[
        jordan(-2.0, 2),
        DMatrix::from_element(1, 1, 1.0),
    ])));
    assert_eq!(m.modes.len(), 3);
    assert!(
        m.modes
            .iter()
            .all(|md| !md.oscillatory && md.metrics.period.is_none())
    );
    let at_two = m
        .eigenvalues
        .iter()
        .filter(|r| (r.re + 2.0).abs() < 1e-6 && r.im == 0.0)
        .count();
    assert_eq!(at_two, 2, "{:?}", m.eigenvalues);
}
