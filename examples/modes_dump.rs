//! Cross-check helper for tests/crosscheck/modes_crosscheck.py: reads a JSON array of
//! square matrices (each an array of rows) on stdin and prints, for each, a JSON object
//! `{"values": [[re, im], …], "residual": r}` on one line, or `{"error": "…"}`.
//! Eigenvalues are in phugoid's order (by mode, decreasing |λ|).
//!
//! `cargo run --release --example modes_dump < matrices.json`

use std::io::Read;

use nalgebra::DMatrix;
use phugoid::eigen;

fn main() {
    let mut input = String::new();
    if let Err(e) = std::io::stdin().read_to_string(&mut input) {
        eprintln!("error: reading stdin: {e}");
        std::process::exit(2);
    }
    let matrices: Vec<Vec<Vec<f64>>> = match serde_json::from_str(&input) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("error: stdin is not a JSON array of matrices: {e}");
            std::process::exit(2);
        }
    };
    for rows in matrices {
        let n = rows.len();
        if rows.iter().any(|r| r.len() != n) {
            println!("{}", serde_json::json!({"error": "not square"}));
            continue;
        }
        let a = DMatrix::from_fn(n, n, |i, j| rows[i][j]);
        match eigen::eigen(&a) {
            Ok(e) => {
                let values: Vec<[f64; 2]> = e.values.iter().map(|c| [c.re, c.im]).collect();
                println!(
                    "{}",
                    serde_json::json!({"values": values, "residual": e.residual(&a)})
                );
            }
            Err(err) => println!("{}", serde_json::json!({"error": err.to_string()})),
        }
    }
}
