//! Control allocation (issue #16): Durham §13.3's example of eq. 13.40 and problem 9, and
//! hand-checkable cases. Durham's B is MATLAB's `2*rand(3,5)-1` with the default seed (the
//! Mersenne Twister seeded 5489, also `numpy.random.RandomState(5489)`): the printed
//! four-digit entries are those numbers rounded, and the book's printed pseudo-inverse
//! results come from the full-precision matrix, while its facet normal (eq. 13.52) and the
//! CGI moments m' were computed from the printed four-digit one. Both are tested below with
//! tolerances of half a unit in the printed digit (docs/validation.md).

use phugoid::allocation::{
    self, AllocationError, Allocator, Effectiveness, Method, Params, Problem, RateLimits,
    facet_intersection,
};

use crate::common::{assert_printed, run};

/// MATLAB `rand(3,5)` with the default seed, column-major.
const RAND: [f64; 15] = [
    0.814723686393179,
    0.905791937075619,
    0.126986816293506,
    0.913375856139019,
    0.632359246225410,
    0.097540404999410,
    0.278498218867048,
    0.546881519204984,
    0.957506835434298,
    0.964888535199277,
    0.157613081677548,
    0.970592781760616,
    0.957166948242946,
    0.485375648722841,
    0.800280468888800,
];

/// Eq. 13.40 as printed.
const B_PRINTED: [[f64; 5]; 3] = [
    [0.6294, 0.8268, -0.4430, 0.9298, 0.9143],
    [0.8116, 0.2647, 0.0938, -0.6848, -0.0292],
    [-0.7460, -0.8049, 0.9150, 0.9412, 0.6006],
];

fn b_full() -> Vec<Vec<f64>> {
    (0..3)
        .map(|i| (0..5).map(|j| 2.0 * RAND[3 * j + i] - 1.0).collect())
        .collect()
}

fn b_printed() -> Vec<Vec<f64>> {
    B_PRINTED.iter().map(|r| r.to_vec()).collect()
}

fn durham(rows: Vec<Vec<f64>>) -> Allocator {
    let b = Effectiveness::from_rows(&rows).unwrap();
    let p = Problem::new(b, vec![-1.0; 5], vec![1.0; 5]).unwrap();
    Allocator::new(p, Params::default()).unwrap()
}

#[test]
fn full_precision_b_rounds_to_the_printed_matrix() {
    let full = b_full();
    for i in 0..3 {
        for j in 0..5 {
            assert_printed("B", full[i][j], &format!("{:.4}", B_PRINTED[i][j]), 0.0);
        }
    }
}

#[test]
fn pseudo_inverse_of_eq_13_40() {
    let a = durham(b_full());
    let printed = [
        ["0.2096", "0.8126", "0.1252"],
        ["0.2676", "-0.1139", "-0.2837"],
        ["-0.1317", "0.7775", "0.6034"],
        ["0.3203", "-0.4510", "0.1062"],
        ["0.3179", "0.3790", "0.3546"],
    ];
    let p = a.pinv();
    for j in 0..5 {
        for i in 0..3 {
            assert_printed(&format!("P[{j}][{i}]"), p[j][i], printed[j][i], 0.0);
        }
    }
    // m = B·1 (2.8573, 0.4560, 0.9058), then u = P m and its saturation.
    let m = a.problem().b.times(&[1.0; 5]);
    for (x, t) in m.iter().zip(["2.8573", "0.4560", "0.9058"]) {
        assert_printed("B 1", *x, t, 0.0);
    }
    let u = a.allocate(Method::Pinv, &m, None).unwrap();
    for (x, t) in
        u.u.iter()
            .zip(["1.0829", "0.4558", "0.5247", "0.8057", "1.4023"])
    {
        assert_printed("P m_d", *x, t, 0.0);
    }
    assert!(u.reached && u.attainable == Some(true));
    let c = a.allocate(Method::Clip, &m, None).unwrap();
    for (x, t) in c.u.iter().zip(["1.0", "0.4558", "0.5247", "0.8057", "1.0"]) {
        assert_printed("u_Sat", *x, t, 0.0);
    }
    for (x, t) in c.achieved.iter().zip(["2.4372", "0.4005", "0.7261"]) {
        assert_printed("m_Sat", *x, t, 0.0);
    }
    assert!(!c.reached && c.saturated == 2);
}

#[test]
fn cascaded_generalized_inverse_of_eq_13_60() {
    let a = durham(b_full());
    let m = a.problem().b.times(&[1.0; 5]);
    let r = a.allocate(Method::Cgi, &m, None).unwrap();
    // Two pseudo-inverses (5 columns, then B_1 of 3), result u = 1, on the boundary.
    assert_eq!(r.iterations, 2);
    for x in &r.u {
        assert!((x - 1.0).abs() < 1e-12, "{:?}", r.u);
    }
    assert!(r.reached);
    let c = r.scale.unwrap();
    assert!(
        (c - 1.0).abs() < 1e-9,
        "u = 1 is on the boundary of Φ: c = {c}"
    );
    // m' = B[:, (1, 5)] (1, 1), computed in the book from the printed B.
    let p = b_printed();
    for (i, t) in ["1.5437", "0.7824", "-0.1454"].iter().enumerate() {
        assert_printed("m'", p[i][0] + p[i][4], t, 0.0);
    }
    // m_d1 = m_d − m': the book prints MATLAB's unrounded difference (2 of 3 entries
    // differ in the last digit from the difference of the printed numbers).
    let full = b_full();
    for (i, t) in ["1.3136", "-0.3263", "1.0513"].iter().enumerate() {
        let ours = m[i] - full[i][0] - full[i][4];
        assert_printed("m_d1", ours, t, 1e-4);
    }
}

#[test]
fn facet_normal_of_eq_13_52() {
    // Computed from the printed B: t = [0.9036 0.2184 1], tB = [0 0 0.5352 1.6318 1.4204].
    let a = durham(b_printed());
    let phi = allocation::ams(a.problem());
    let f = phi
        .facets
        .iter()
        .find(|f| f.free == [0, 1] && f.limits[2..].iter().all(|&l| l == 1))
        .expect("the facet with u3, u4, u5 at their upper limits");
    let t: Vec<f64> = f.normal.iter().map(|x| x / f.normal[2]).collect();
    assert_printed("t11", t[0], "0.9036", 0.0);
    assert_printed("t12", t[1], "0.2184", 0.0);
    let b = &a.problem().b.columns;
    let tb: Vec<f64> = b
        .iter()
        .map(|c| t[0] * c[0] + t[1] * c[1] + t[2] * c[2])
        .collect();
    for (x, s) in tb.iter().zip(["0", "0", "0.5352", "1.6318", "1.4204"]) {
        assert_printed("tB", *x, s, 1e-12);
    }
    // From the full-precision B the same facet has t11 = 0.9037 and (tB)_4 = 1.6319.
    let full = allocation::ams(durham(b_full()).problem());
    let g = full
        .facets
        .iter()
        .find(|g| g.free == [0, 1] && g.limits[2] == 1)
        .unwrap();
    assert_printed("t11 (full B)", g.normal[0] / g.normal[2], "0.9037", 0.0);
    // Facets: n(n − 1) = 20 for five surfaces (the book's 2n(n − 1) = 40 double counts).
    assert_eq!(phi.facets.len(), 20);
    assert_eq!(phi.vertices.len(), 5 * 4 + 2);
    assert!((phi.volume - phi.volume_check).abs() < 1e-12 * phi.volume);
    // Eq. 13.56 on this facet for d toward its centre: 0 ≤ a, b ≤ 1, c ≥ 1 (eq. 13.57).
    let v = &f.vertices;
    let centre: [f64; 3] = std::array::from_fn(|i| 0.25 * (v[0][i] + v[1][i] + v[2][i] + v[3][i]));
    let d: [f64; 3] = std::array::from_fn(|i| 0.5 * centre[i]);
    let (fa, fb, fc) = facet_intersection(&v[0], &v[1], &v[2], &d).unwrap();
    assert!((fa - 0.5).abs() < 1e-12 && (fb - 0.5).abs() < 1e-12 && (fc - 2.0).abs() < 1e-12);
    let r = a.allocate(Method::Direct, &d, None).unwrap();
    assert!(r.reached && (r.scale.unwrap() - 2.0).abs() < 1e-9);
}

#[test]
fn problem_9_cgi_reaches_a_vertex() {
    // d is B (1, −1, 1, −1, 1) to the printed four digits: the hint's three inverses (5
    // columns, 4, then the least-squares inverse of 2), and the vertex, on ∂Φ.
    let a = durham(b_full());
    let vertex = [1.0, -1.0, 1.0, -1.0, 1.0];
    let exact = a.problem().b.times(&vertex);
    for (x, t) in exact.iter().zip(["-0.6559", "1.2963", "0.6333"]) {
        assert_printed("B u*", *x, t, 1e-4);
    }
    let r = a.allocate(Method::Cgi, &exact, None).unwrap();
    assert_eq!(r.iterations, 3);
    for (x, v) in r.u.iter().zip(vertex) {
        assert!((x - v).abs() < 1e-9, "{:?}", r.u);
    }
    assert!((r.scale.unwrap() - 1.0).abs() < 1e-9);
    // The printed demand itself lies 1.1e-4 outside Φ (its rounding): c = 0.99989.
    let printed = a
        .allocate(Method::Cgi, &[-0.6559, 1.2963, 0.6333], None)
        .unwrap();
    assert!((printed.scale.unwrap() - 1.0).abs() < 2e-4);
    assert!(printed.error < 3e-4);
    for (x, v) in printed.u.iter().zip(vertex) {
        assert!((x - v).abs() < 1e-3);
    }
}

fn identity3() -> Allocator {
    let b = Effectiveness::from_rows(&[
        vec![1.0, 0.0, 0.0],
        vec![0.0, 1.0, 0.0],
        vec![0.0, 0.0, 1.0],
    ])
    .unwrap();
    Allocator::new(
        Problem::new(b, vec![-1.0; 3], vec![1.0; 3]).unwrap(),
        Params::default(),
    )
    .unwrap()
}

#[test]
fn identity_b_by_hand() {
    let a = identity3();
    for method in [
        Method::Pinv,
        Method::Clip,
        Method::Cgi,
        Method::Direct,
        Method::Wls,
        Method::Lp,
    ] {
        let r = a.allocate(method, &[0.5, -0.25, 0.0], None).unwrap();
        for (x, e) in r.u.iter().zip([0.5, -0.25, 0.0]) {
            assert!((x - e).abs() < 1e-5, "{method:?} {:?}", r.u);
        }
        assert!(r.reached, "{method:?}");
        // (2, 1, 0) is outside the unit cube: c = 0.5.
        let r = a.allocate(method, &[2.0, 1.0, 0.0], None).unwrap();
        assert_eq!(r.attainable, Some(false));
        assert!((r.scale.unwrap() - 0.5).abs() < 1e-12);
        let expect = match method {
            Method::Pinv => [2.0, 1.0, 0.0],
            Method::Direct => [1.0, 0.5, 0.0],
            _ => [1.0, 1.0, 0.0],
        };
        for (x, e) in r.u.iter().zip(expect) {
            assert!((x - e).abs() < 1e-5, "{method:?} {:?}", r.u);
        }
    }
    let phi = allocation::ams(a.problem());
    assert_eq!(phi.facets.len(), 6);
    assert_eq!(phi.vertices.len(), 8);
    assert!((phi.volume - 8.0).abs() < 1e-12);
    assert!((allocation::pinv_reachable_volume(&a) - 8.0).abs() < 1e-9);
}

#[test]
fn two_moments_two_equal_surfaces() {
    // Roll from two equal ailerons, yaw from a rudder: pseudo-inverse splits the roll.
    let b = Effectiveness::from_rows(&[vec![1.0, 1.0, 0.0], vec![0.0, 0.0, 1.0]]).unwrap();
    let p = Problem::new(b, vec![-1.0, -1.0, -1.0], vec![1.0, 1.0, 1.0]).unwrap();
    let a = Allocator::new(p, Params::default()).unwrap();
    let r = a.allocate(Method::Pinv, &[1.5, 0.0], None).unwrap();
    assert!((r.u[0] - 0.75).abs() < 1e-15 && (r.u[1] - 0.75).abs() < 1e-15);
    let r = a.allocate(Method::Direct, &[2.5, 0.5], None).unwrap();
    assert_eq!(r.attainable, Some(false));
    assert!((r.scale.unwrap() - 0.8).abs() < 1e-12);
    assert!((r.u[0] - 1.0).abs() < 1e-12 && (r.u[2] - 0.4).abs() < 1e-12);
    let phi = allocation::ams(a.problem());
    // A 4 × 2 rectangle: area 8 (the pseudo-inverse reaches all of it here).
    assert!((phi.volume - 8.0).abs() < 1e-12 && (phi.volume_check - 8.0).abs() < 1e-12);
    assert!((allocation::pinv_reachable_volume(&a) - 8.0).abs() < 1e-9);
}

#[test]
fn pseudo_inverse_reaches_part_of_phi() {
    // Durham's example: the pinv set {d : −1 ≤ P d ≤ 1} against Φ, exactly and by Monte
    // Carlo (the estimate within 4 standard errors of the exact share).
    let a = durham(b_full());
    let phi = allocation::ams(a.problem());
    let exact = allocation::pinv_reachable_volume(&a) / phi.volume;
    assert!(exact > 0.05 && exact < 0.9, "{exact}");
    let mc = allocation::reach_fraction(&a, &phi, Method::Pinv, 40_000, 7);
    assert!(
        (mc.fraction - exact).abs() < 4.0 * mc.std_error,
        "{mc:?} vs {exact}"
    );
    assert!(
        (mc.volume - phi.volume).abs() < 4.0 * mc.volume_std_error,
        "{mc:?}"
    );
    let direct = allocation::reach_fraction(&a, &phi, Method::Direct, 5_000, 8);
    assert_eq!(direct.reached, direct.inside);
}

#[test]
fn rate_limits_make_a_frame_box() {
    let a = identity3();
    let p = a.problem().clone().with_rates(RateLimits {
        rate: vec![1.0; 3],
        dt: 0.1,
    });
    let a = Allocator::new(p.unwrap(), Params::default()).unwrap();
    for method in [
        Method::Clip,
        Method::Cgi,
        Method::Direct,
        Method::Wls,
        Method::Lp,
    ] {
        let r = a
            .allocate(method, &[1.0, 0.0, 0.0], Some(&[0.5, 0.0, 0.0]))
            .unwrap();
        assert!((r.u[0] - 0.6).abs() < 1e-6, "{method:?} {:?}", r.u);
        assert!(!r.reached);
        let r = a
            .allocate(method, &[0.55, 0.05, 0.0], Some(&[0.5, 0.0, 0.0]))
            .unwrap();
        assert!(r.error < 1e-5, "{method:?} {r:?}");
    }
}

#[test]
fn bad_problems_are_input_errors() {
    use phugoid::error::{Classify, ErrorKind};
    let e =
        Effectiveness::from_rows(&[vec![1.0, 0.0], vec![0.0, 1.0], vec![1.0, 1.0]]).unwrap_err();
    assert!(matches!(
        e,
        AllocationError::TooFewSurfaces { rows: 3, cols: 2 }
    ));
    assert_eq!(e.kind(), ErrorKind::Input);
    // Rank 2: no surface makes a pitching moment.
    let b = Effectiveness::from_rows(&[
        vec![1.0, 0.0, 1.0],
        vec![0.0, 0.0, 0.0],
        vec![0.0, 1.0, 1.0],
    ])
    .unwrap();
    let p = Problem::new(b.clone(), vec![-1.0; 3], vec![1.0; 3]).unwrap();
    let e = Allocator::new(p, Params::default()).unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("rank 2") && text.contains("m=1.0000"),
        "{text}"
    );
    let e = Problem::new(b.clone(), vec![-1.0, 1.0, -1.0], vec![1.0, 0.0, 1.0]).unwrap_err();
    assert!(matches!(e, AllocationError::LimitsInverted { .. }), "{e}");
    assert!(e.to_string().contains("u2"));
    let a = identity3();
    let e = a
        .allocate(Method::Pinv, &[f64::NAN, 0.0, 0.0], None)
        .unwrap_err();
    assert!(e.to_string().contains("demanded l"), "{e}");
    let e = b.surface_index("aileron").unwrap_err();
    assert!(e.to_string().contains("unknown surface `aileron`"), "{e}");
}

#[test]
fn allocate_into_allocates_nothing_per_demand() {
    // Same result from the reusing entry point as from the allocating one.
    let a = durham(b_full());
    let mut out = allocation::Allocation::new(5, 3);
    let mut ws = allocation::Workspace::new(5);
    for method in [
        Method::Pinv,
        Method::Cgi,
        Method::Direct,
        Method::Wls,
        Method::Lp,
    ] {
        a.allocate_into(
            method,
            &[0.3, -0.2, 0.1],
            None,
            allocation::Verdict::Compute,
            &mut out,
            &mut ws,
        )
        .unwrap();
        assert_eq!(out, a.allocate(method, &[0.3, -0.2, 0.1], None).unwrap());
    }
}

/// B of Durham eq. 13.40 as `--matrix` takes it.
const B_13_40: &str = "[[0.6294,0.8268,-0.4430,0.9298,0.9143],[0.8116,0.2647,0.0938,-0.6848,-0.0292],[-0.7460,-0.8049,0.9150,0.9412,0.6006]]";

#[test]
fn cli_reproduces_eq_13_40() {
    let (code, out, err) = run(&[
        "allocate",
        "--matrix",
        B_13_40,
        "--limits",
        "-1..1",
        "--position-unit",
        "none",
        "--moment",
        "l=2.8573, m=0.4560, n=0.9058",
        "--method",
        "all",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let mut lines = out.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        &header[..6],
        &[
            "row", "method", "status", "l_demand", "m_demand", "n_demand"
        ]
    );
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    assert_eq!(rows.len(), 6);
    let lp = rows.iter().find(|r| r[1] == "lp").unwrap();
    assert_eq!(lp[col("reached")], "true");
    let clip = rows.iter().find(|r| r[1] == "clip").unwrap();
    let l: f64 = clip[col("l")].parse().unwrap();
    assert_printed("CLI m_Sat l", l, "2.4372", 2e-4);
    let cgi = rows.iter().find(|r| r[1] == "cgi").unwrap();
    let u5: f64 = cgi[col("u5")].parse().unwrap();
    assert!((u5 - 1.0).abs() < 1e-12);
}

#[test]
fn cli_streams_demands_and_reports_bad_rows() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("d.csv");
    std::fs::write(&csv, "l,m,n\n0.1,0,0\nNaN,0,0\n0,0.2\n0,0,0.3\n").unwrap();
    let (code, out, err) = run(&[
        "allocate",
        "--matrix",
        "[[1,0,0,1],[0,1,0,1],[0,0,1,-1]]",
        "--limits",
        "-25deg..25deg",
        "--demands",
        csv.to_str().unwrap(),
        "--method",
        "wls",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 2, "a bad row makes the exit code 2: {err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 5, "{out}");
    assert!(lines[1].contains(",ok,"), "{out}");
    assert!(lines[2].contains("not a finite number"), "{out}");
    assert!(lines[3].contains("2 values for 3"), "{out}");
    assert!(lines[4].contains(",ok,"), "{out}");
    assert!(err.contains("2 of 4 rows"), "{err}");
}

#[test]
fn cli_bad_input_exits_2() {
    for (args, needle) in [
        (
            vec![
                "--matrix",
                "[[1,0],[0,1],[1,1]]",
                "--limits",
                "-1..1",
                "--moment",
                "0,0,0",
            ],
            "at least as many surfaces",
        ),
        (
            vec![
                "--matrix",
                "[[1,0,1],[0,0,0],[0,1,1]]",
                "--limits",
                "-1..1",
                "--moment",
                "0,0,0",
            ],
            "rank 2",
        ),
        (
            vec![
                "--matrix",
                "[[1,0,0],[0,1,0],[0,0,1]]",
                "--limits",
                "1..-1",
                "--moment",
                "0,0,0",
            ],
            "lower limit",
        ),
        (
            vec![
                "--matrix",
                "[[1,0,0],[0,1,0],[0,0,1]]",
                "--limits",
                "u7=-1..1",
                "--moment",
                "0,0,0",
            ],
            "unknown surface",
        ),
    ] {
        let mut all = vec!["allocate"];
        all.extend(args);
        let (code, _, err) = run(&all);
        assert_eq!(code, 2, "{all:?}: {err}");
        assert!(err.contains(needle), "{all:?}: {err}");
    }
}

#[test]
fn cli_ams_json() {
    let (code, out, err) = run(&[
        "allocate",
        "--matrix",
        "[[1,0,0],[0,1,0],[0,0,1]]",
        "--limits",
        "-1..1",
        "--ams",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!((v["ams"]["volume"].as_f64().unwrap() - 8.0).abs() < 1e-12);
    assert_eq!(v["ams"]["facets"].as_array().unwrap().len(), 6);
}

#[test]
fn cli_builds_b_from_an_aircraft_file() {
    // The A-4's pitch, roll and yaw controls: a square B of Cm_dm, (Cl_dl, Cn_dl), (Cl_dn,
    // Cn_dn); the pseudo-inverse is the inverse, so δ_m = Cm / Cm_dm.
    let a4 =
        phugoid::aircraft::load(&crate::common::repo_path("aircraft/a4-skyhawk.toml")).unwrap();
    let phugoid::aircraft::Model::Derivatives(ac) = &a4.model else {
        panic!("derivative model")
    };
    let (code, out, err) = run(&[
        "allocate",
        "--aircraft",
        "aircraft/a4-skyhawk.toml",
        "--limits",
        "-20deg..20deg",
        "--position-unit",
        "deg",
        "--moment",
        "Cl=0.005, Cm=-0.02, Cn=0.002",
        "--method",
        "pinv",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let row = &v["allocations"][0];
    let de = row["elevator_deg"].as_f64().unwrap();
    assert!(
        (de - (-0.02 / ac.derivatives.cm_dm).to_degrees()).abs() < 1e-9,
        "{row}"
    );
    assert!(row["error"].as_f64().unwrap() < 1e-12);
}

#[test]
fn weighted_pseudo_inverse_spares_the_heavy_surface() {
    // Eq. 13.45 by hand: two equal roll surfaces with weights 1 and 3 share a roll demand
    // in the ratio 3 : 1 (u = W⁻¹Bᵀ(BW⁻¹Bᵀ)⁻¹ d); the rudder takes the yaw.
    let b = Effectiveness::from_rows(&[vec![1.0, 1.0, 0.0], vec![0.0, 0.0, 1.0]]).unwrap();
    let p = Problem::new(b, vec![-1.0; 3], vec![1.0; 3]).unwrap();
    let params = Params {
        weights: Some(vec![1.0, 3.0, 1.0]),
        ..Default::default()
    };
    let a = Allocator::new(p, params).unwrap();
    let r = a.allocate(Method::Pinv, &[1.0, 0.5], None).unwrap();
    assert!((r.u[0] - 0.75).abs() < 1e-15 && (r.u[1] - 0.25).abs() < 1e-15);
    assert!((r.u[2] - 0.5).abs() < 1e-15);
    // WLS with the same W_u: the same split, to O(1/γ).
    let r = a.allocate(Method::Wls, &[1.0, 0.5], None).unwrap();
    assert!(
        (r.u[0] - 0.75).abs() < 1e-5 && (r.u[1] - 0.25).abs() < 1e-5,
        "{:?}",
        r.u
    );
    // Two moments, three surfaces: 2n = 6 edges, but columns 1 and 2 are parallel, so the
    // edges of both lie on the same two lines; the area is Σ|det| w w = 8.
    let phi = allocation::ams(a.problem());
    assert_eq!(phi.facets.len(), 6);
    assert!((phi.volume - 8.0).abs() < 1e-12);
}

#[test]
fn coplanar_columns_make_a_degenerate_facet() {
    // Columns e1, e2, e1 + e2 lie in the l-m plane: the facets of normal ±n are hexagons
    // with three free surfaces. Direct allocation still meets demands on them exactly, and
    // the pyramid sum still equals the zonotope volume.
    let b = Effectiveness::from_rows(&[
        vec![1.0, 0.0, 1.0, 0.0],
        vec![0.0, 1.0, 1.0, 0.0],
        vec![0.0, 0.0, 0.0, 1.0],
    ])
    .unwrap();
    let p = Problem::new(b, vec![-1.0; 4], vec![1.0; 4]).unwrap();
    let a = Allocator::new(p, Params::default()).unwrap();
    let phi = allocation::ams(a.problem());
    assert!(phi.facets.iter().any(|f| f.degenerate));
    assert!((phi.volume - phi.volume_check).abs() < 1e-12 * phi.volume);
    for d in [[0.5, 0.5, 1.0], [1.5, -0.5, 0.5], [0.25, 0.25, 2.0]] {
        let r = a.allocate(Method::Direct, &d, None).unwrap();
        assert_eq!(r.attainable, Some(d[2] <= 1.0));
        if d[2] <= 1.0 {
            assert!(r.reached && r.admissible, "{d:?}: {r:?}");
        } else {
            assert!((r.scale.unwrap() - 0.5).abs() < 1e-12 && (r.achieved[2] - 1.0).abs() < 1e-12);
        }
    }
}

#[test]
fn extreme_moments_by_inspection_and_eq_13_42() {
    // §13.3.5: the largest rolling moment of eq. 13.40 is at u = sign(row 1) =
    // [1 1 −1 1 1]: the vertex of Φ with the largest l.
    let a = durham(b_printed());
    let phi = allocation::ams(a.problem());
    let top = phi
        .vertices
        .iter()
        .fold(f64::NEG_INFINITY, |m, v| m.max(v[0]));
    let by_inspection = a.problem().b.times(&[1.0, 1.0, -1.0, 1.0, 1.0]);
    assert!((top - by_inspection[0]).abs() < 1e-12);
    // Eq. 13.42: with b11 = b12 = 0 the maximum rolling moment is a whole facet, u1 and u2
    // free, the others at the limits the signs of row 1 give (−, +, +).
    let mut rows = b_printed();
    rows[0][0] = 0.0;
    rows[0][1] = 0.0;
    let phi = allocation::ams(durham(rows).problem());
    let f = phi
        .facets
        .iter()
        .find(|f| f.free == [0, 1] && f.normal[0] > 0.0)
        .unwrap();
    assert!((f.normal[0] - 1.0).abs() < 1e-12, "{:?}", f.normal);
    assert_eq!(f.limits, vec![0, 0, -1, 1, 1]);
}

#[test]
fn lp_matches_linprog_on_eq_13_40() {
    // scipy.optimize.linprog (HiGHS, tolerances 1e-10) on an independent formulation
    // (tests/crosscheck/allocation_crosscheck.py, `lp_reference`): stage 1 e* = min ‖Bu − d‖₁,
    // stage 2 min Σ W_j |u_j| with ‖Bu − d‖₁ ≤ e*, printed B, limits ±1. Two runs of the
    // reference differ by 2e-13 (its own rounding): tolerance 1e-11.
    let a = durham(b_printed());
    let weighted = {
        let b = Effectiveness::from_rows(&b_printed()).unwrap();
        let p = Problem::new(b, vec![-1.0; 5], vec![1.0; 5]).unwrap();
        let params = Params {
            weights: Some(vec![1.0, 2.0, 3.0, 4.0, 5.0]),
            ..Default::default()
        };
        Allocator::new(p, params).unwrap()
    };
    let w = [1.0, 2.0, 3.0, 4.0, 5.0];
    for (alloc, weights, d, e_ref, c_ref) in [
        (&a, None, [2.8573, 0.4560, 0.9058], 0.0, 4.999632219746548),
        (&a, None, [0.3, -0.2, 0.1], 0.0, 0.4301312778263783),
        (
            &a,
            None,
            [4.0, 1.0, -2.0],
            1.3204225759345798,
            4.068195093457943,
        ),
        (&a, None, [5.7146, 0.912, 1.8116], 4.2189, 5.0),
        (
            &weighted,
            Some(w),
            [0.3, -0.2, 0.1],
            0.0,
            1.4859918649340087,
        ),
        (
            &weighted,
            Some(w),
            [4.0, 1.0, -2.0],
            1.3204225759345798,
            11.27278037383177,
        ),
    ] {
        let r = alloc.allocate(Method::Lp, &d, None).unwrap();
        let e1: f64 = (0..3).map(|i| (r.achieved[i] - d[i]).abs()).sum();
        let c1: f64 = (0..5)
            .map(|j| weights.map_or(1.0, |w: [f64; 5]| w[j]) * r.u[j].abs())
            .sum();
        assert!((e1 - e_ref).abs() <= 1e-12, "{d:?}: e* {e1} vs {e_ref}");
        assert!(
            (c1 - c_ref).abs() <= 1e-11,
            "{d:?}: control {c1} vs {c_ref}"
        );
        assert!(r.admissible, "{r:?}");
        assert_eq!(r.reached, e_ref == 0.0);
        assert_eq!(r.attainable, Some(e_ref == 0.0));
        if e_ref == 0.0 {
            assert!(r.error <= 1e-12, "{r:?}");
        }
    }
}

#[test]
fn an_iteration_cap_reached_is_a_warning_and_the_iterate_stays_admissible() {
    // Durham eq. 13.40's demand: the LP meets it exactly in 6 pivots and flips (WLS 5
    // active-set steps); a cap of 3 stops both short. Each such demand is counted in one
    // warning per method, the positions stay within ±1, and the cap bounds the iterations.
    let cli = |cap: Option<&str>| {
        let mut args = vec![
            "allocate",
            "--matrix",
            B_13_40,
            "--limits",
            "-1..1",
            "--position-unit",
            "none",
            "--moment",
            "l=2.8573, m=0.4560, n=0.9058",
            "--moment",
            "4,1,-2",
            "--method",
            "wls,lp",
            "--format",
            "csv",
        ];
        if let Some(c) = cap {
            args.extend(["--max-iterations", c]);
        }
        run(&args)
    };
    let (code, out, err) = cli(Some("3"));
    assert_eq!(code, 0, "{err}");
    for method in ["wls", "lp"] {
        let line = format!(
            "warning: {method}: 2 demand(s) stopped before optimality (2 at the iteration cap \
             of 3), the first at demand 1"
        );
        assert!(err.contains(&line), "{err}");
    }
    let header: Vec<&str> = out.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for row in out.lines().skip(1) {
        let r: Vec<&str> = row.split(',').collect();
        assert!(r[col("iterations")].parse::<usize>().unwrap() <= 3, "{row}");
        assert_eq!(r[col("admissible")], "true", "{row}");
        if r[1] == "lp" {
            assert_eq!(r[col("reached")], "false", "{row}");
        }
        for u in ["u1", "u2", "u3", "u4", "u5"] {
            assert!(r[col(u)].parse::<f64>().unwrap().abs() <= 1.0, "{row}");
        }
    }
    // The default caps (100, 1000): no warning, and the LP meets the attainable demand.
    let (code, out, err) = cli(None);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("warning"), "{err}");
    let lp = out.lines().find(|l| l.starts_with("1,lp,")).unwrap();
    let lp: Vec<&str> = lp.split(',').collect();
    assert_eq!(lp[col("reached")], "true");
    assert_eq!(lp[col("iterations")], "6");
    // A cap of 0 is a usage error.
    let (code, _, err) = cli(Some("0"));
    assert_eq!(code, 2, "{err}");
}
