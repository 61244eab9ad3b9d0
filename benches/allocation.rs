//! Control allocation (divan; issue #16): one demand on a 3 × 10 B by each method (the
//! reusing entry point `allocate_into`, no attainability verdict: the method alone), and
//! the attainable moment set of a 3 × 20 B (facets, vertices, volume). B is the formula
//! b_ij = sin(0.37 k² + 1.1 k + 0.3), k = i n + j, limits ±0.5, shared with the peer script
//! (benches/compare/allocation_peer.py: scipy lsq_linear and linprog on the same problems;
//! the two-stage LP of `Method::Lp` against two `linprog` calls).
//! Results in docs/performance.md. Run with `cargo bench --bench allocation`.

use divan::{Bencher, black_box};
use phugoid::allocation::{
    self, Allocation, Allocator, Effectiveness, Method, Params, Problem, Verdict, Workspace,
};

fn main() {
    divan::main();
}

fn problem(n: usize) -> Problem {
    let rows: Vec<Vec<f64>> = (0..3)
        .map(|i| {
            (0..n)
                .map(|j| {
                    let k = (i * n + j) as f64;
                    (0.37 * k * k + 1.1 * k + 0.3).sin()
                })
                .collect()
        })
        .collect();
    let b = Effectiveness::from_rows(&rows).unwrap();
    Problem::new(b, vec![-0.5; n], vec![0.5; n]).unwrap()
}

/// Demands: inside Φ (0.4, −0.3, 0.2) and outside it (4, −3, 2).
const DEMANDS: [[f64; 3]; 2] = [[0.4, -0.3, 0.2], [4.0, -3.0, 2.0]];

fn one(bencher: Bencher, method: Method, which: usize, verdict: Verdict) {
    let a = Allocator::new(problem(10), Params::default()).unwrap();
    let mut out = Allocation::new(10, 3);
    let mut ws = Workspace::new(10);
    let d = DEMANDS[which];
    bencher.bench_local(|| {
        a.allocate_into(method, black_box(&d), None, verdict, &mut out, &mut ws)
            .unwrap();
        out.error
    });
}

#[divan::bench(args = [0, 1])]
fn pinv_3x10(bencher: Bencher, which: usize) {
    one(bencher, Method::Pinv, which, Verdict::Skip);
}

#[divan::bench(args = [0, 1])]
fn clip_3x10(bencher: Bencher, which: usize) {
    one(bencher, Method::Clip, which, Verdict::Skip);
}

#[divan::bench(args = [0, 1])]
fn cgi_3x10(bencher: Bencher, which: usize) {
    one(bencher, Method::Cgi, which, Verdict::Skip);
}

#[divan::bench(args = [0, 1])]
fn wls_3x10(bencher: Bencher, which: usize) {
    one(bencher, Method::Wls, which, Verdict::Skip);
}

#[divan::bench(args = [0, 1])]
fn lp_3x10(bencher: Bencher, which: usize) {
    one(bencher, Method::Lp, which, Verdict::Skip);
}

#[divan::bench(args = [0, 1])]
fn direct_3x10(bencher: Bencher, which: usize) {
    one(bencher, Method::Direct, which, Verdict::Skip);
}

#[divan::bench(args = [0, 1])]
fn direct_with_verdict_3x10(bencher: Bencher, which: usize) {
    one(bencher, Method::Direct, which, Verdict::Compute);
}

#[divan::bench]
fn ams_3x20(bencher: Bencher) {
    let p = problem(20);
    bencher.bench(|| allocation::ams(black_box(&p)).volume);
}

#[divan::bench]
fn pinv_reachable_volume_3x20(bencher: Bencher) {
    let a = Allocator::new(problem(20), Params::default()).unwrap();
    bencher.bench(|| allocation::pinv_reachable_volume(black_box(&a)));
}

/// The peer's ConvexHull row works on 3 × 12 (2¹² vertices); the same size here.
#[divan::bench]
fn ams_3x12(bencher: Bencher) {
    let p = problem(12);
    bencher.bench(|| allocation::ams(black_box(&p)).volume);
}
