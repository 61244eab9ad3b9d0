//! `phugoid modes --modal-form`: the A-4's real modal form against numpy
//! (tests/crosscheck/modal_form_crosscheck.py, numpy 2.4 / LAPACK dgeev, printed to 10
//! decimals): M⁻¹AM in real block form and M⁻¹B.

use crate::common::run;
use serde_json::Value;

fn form(model: &str) -> Value {
    let (code, out, err) = run(&[
        "modes",
        "aircraft/a4-skyhawk.toml",
        "--modal-form",
        "--model-name",
        model,
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let doc: Value = serde_json::from_str(&out).unwrap();
    doc["models"][0]["modal_form"].clone()
}

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect()
}

#[track_caller]
fn check(what: &str, ours: &[Vec<f64>], numpy: &[&[f64]]) {
    for (i, (o, n)) in ours.iter().zip(numpy).enumerate() {
        assert_eq!(o.len(), n.len());
        for (j, (a, b)) in o.iter().zip(n.iter()).enumerate() {
            assert!(
                (a - b).abs() <= 5e-10 * b.abs().max(1.0),
                "{what}[{i}][{j}]: ours {a:.12}, numpy {b:.10}"
            );
        }
    }
}

#[test]
fn a4_longitudinal_modal_form_matches_numpy() {
    let f = form("longitudinal");
    assert_eq!(
        f["coordinates"],
        serde_json::json!(["mode 1 re", "mode 1 im", "mode 2 re", "mode 2 im"])
    );
    check(
        "M^-1 A M",
        &matrix(&f["lambda"]),
        &[
            &[-1.1692135187, 3.0580019941, 0.0, 0.0],
            &[-3.0580019941, -1.1692135187, 0.0, 0.0],
            &[0.0, 0.0, -0.0066958288, 0.0960117915],
            &[0.0, 0.0, -0.0960117915, -0.0066958288],
        ],
    );
    check(
        "M^-1 B",
        &matrix(&f["m_inv_b"]),
        &[
            &[-0.0113233534, -34.5425457598],
            &[-0.0161146493, -23.2118693765],
            &[20.5113429138, 34.5425457598],
            &[-1.429891147, 323.192516821],
        ],
    );
    assert!(f["off_block_residual"].as_f64().unwrap() < 1e-12);
}

#[test]
fn a4_lateral_modal_form_matches_numpy() {
    let f = form("lateral");
    assert_eq!(
        f["coordinates"],
        serde_json::json!(["mode 1 re", "mode 1 im", "mode 2", "mode 3"])
    );
    check(
        "M^-1 A M",
        &matrix(&f["lambda"]),
        &[
            &[-0.3395754024, 3.7000594164, 0.0, 0.0],
            &[-3.7000594164, -0.3395754024, 0.0, 0.0],
            &[0.0, 0.0, -1.8329360581, 0.0],
            &[0.0, 0.0, 0.0, -0.0075137257],
        ],
    );
    check(
        "M^-1 B",
        &matrix(&f["m_inv_b"]),
        &[
            &[-5.2881339966, -1.9468594189],
            &[3.8225900263, -0.2161185067],
            &[22.8309248732, -19.9888318318],
            &[13.3503472765, -11.0111701775],
        ],
    );
}

#[test]
fn csv_is_one_long_table_and_goes_alone() {
    let (code, out, err) = run(&[
        "modes",
        "aircraft/a4-skyhawk.toml",
        "--modal-form",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let mut lines = out.lines();
    assert_eq!(lines.next(), Some("model,matrix,row,column,value"));
    // Two models × (16 + 16 + 8) entries.
    assert_eq!(lines.count(), 80);
    let (code, _, err) = run(&[
        "modes",
        "aircraft/a4-skyhawk.toml",
        "--modal-form",
        "--eigenvectors",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("--modal-form"), "{err}");
}
