//! `phugoid modes --approximations --eigenvectors`: each approximation's eigenvector beside
//! the exact one on the same states (Durham §9.4.2, §10.1.4, §10.2.4, problem 10.5), against
//! numpy 2.4 (`tests/crosscheck/approx_eigenvectors.py`, which does the §9.4.2 reductions
//! itself; entries printed to 11 significant digits, the tolerance half a unit in the last).

use crate::common::{assert_printed, run};
use serde_json::Value;

fn modes(file: &str) -> Value {
    let (code, out, err) = run(&[
        "modes",
        file,
        "--approximations",
        "--eigenvectors",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).expect("JSON")
}

fn find<'a>(doc: &'a Value, model: &str, method: &str, states: &[&str]) -> &'a Value {
    doc["models"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["analysis"]["model"] == model)
        .expect("model")["approximation_eigenvectors"]
        .as_array()
        .unwrap()
        .iter()
        .find(|v| v["method"] == method && v["states"] == serde_json::json!(states))
        .unwrap_or_else(|| panic!("{model} {method} {states:?}"))
}

#[track_caller]
fn check(v: &Value, key: &str, numpy: &[(&str, &str)]) {
    let entries = v[key].as_array().unwrap();
    assert_eq!(entries.len(), numpy.len());
    for (k, (e, (re, im))) in entries.iter().zip(numpy).enumerate() {
        let what = format!("{} {key}[{k}]", v["method"]);
        assert_printed(&format!("{what}.re"), e["re"].as_f64().unwrap(), re, 0.0);
        assert_printed(&format!("{what}.im"), e["im"].as_f64().unwrap(), im, 0.0);
    }
}

const ONE: (&str, &str) = ("1.0000000000e+00", "0.0");

#[test]
fn a4_longitudinal_approximation_eigenvectors_against_numpy() {
    let doc = modes("aircraft/a4-skyhawk.toml");
    // Short period on (α, q): the exact vector renormalized to q = 1 (its |u| = 1 overall).
    let exact_sp = [("-3.0656066114e-02", "-3.2311113624e-01"), ONE];
    let v = find(&doc, "longitudinal", "§9.4.2", &["alpha", "q"]);
    check(v, "exact", &exact_sp);
    check(
        v,
        "approximate",
        &[("-3.0777141936e-02", "-3.2322437926e-01"), ONE],
    );
    let v = find(&doc, "longitudinal", "eq. 10.1", &["alpha", "q"]);
    check(v, "exact", &exact_sp);
    check(
        v,
        "approximate",
        &[("-1.2270555620e-02", "-3.1977975607e-01"), ONE],
    );
    // Phugoid on (u, θ): u in the file's ft/s for the SI literal matrix of eq. 10.2b too.
    let exact_ph = [ONE, ("-2.6059545108e-04", "-2.9839869415e-03")];
    let v = find(&doc, "longitudinal", "§9.4.2", &["u", "theta"]);
    check(v, "exact", &exact_ph);
    check(
        v,
        "approximate",
        &[ONE, ("-2.3435140453e-04", "-2.9813690432e-03")],
    );
    assert_eq!(v["units"], serde_json::json!(["ft/s", "rad"]));
    let v = find(&doc, "longitudinal", "eq. 10.2b", &["u", "theta"]);
    check(
        v,
        "approximate",
        &[ONE, ("-2.3550700467e-04", "-2.9812779816e-03")],
    );
}

#[test]
fn a4_dutch_roll_approximation_eigenvectors_against_numpy() {
    let doc = modes("aircraft/a4-skyhawk.toml");
    let exact = [("1.4687214440e-02", "2.7262334719e-01"), ONE];
    let v = find(&doc, "lateral", "§9.4.2", &["beta", "r"]);
    check(v, "exact", &exact);
    check(
        v,
        "approximate",
        &[("1.2847251828e-02", "2.6721573549e-01"), ONE],
    );
    let v = find(&doc, "lateral", "eq. 10.5b", &["beta", "r"]);
    check(
        v,
        "approximate",
        &[("1.2813758361e-02", "2.6772325010e-01"), ONE],
    );
    // First-order approximations: one state, trivially 1 beside 1.
    let v = find(&doc, "lateral", "eq. 10.4", &["p"]);
    check(v, "approximate", &[ONE]);
}

#[test]
fn problem_10_5_time_from_maximum_sideslip_to_maximum_yaw_rate() {
    // x = Re(v e^{λt}): an entry of phase φ peaks at ω_d t = −φ, so with v at phase 0 the
    // yaw rate peaks Δt = −arg(r/v)/ω_d after the sideslip (β = v/V has v's phase).
    // numpy: exact 83.112664° / 0.9312417591 = 1.557694 s; the §9.4.2 approximation (p fast,
    // φ slow) 85.311969° / 0.8986811742 = 1.656844 s; the book's plain (v, r) block
    // [[−0.0294, −731.1882], [0.0012, −0.1842]] 85.260268° / 0.9335068720 = 1.594067 s.
    let doc = modes("aircraft/durham-problem-10-5.toml");
    let v = find(&doc, "lateral", "§9.4.2", &["v", "r"]);
    check(
        v,
        "exact",
        &[ONE, ("1.4488443004e-04", "-1.1994831857e-03")],
    );
    check(
        v,
        "approximate",
        &[ONE, ("1.0078943980e-04", "-1.2290695804e-03")],
    );
    let lag = |key: &str| {
        let r = &v[key][1];
        -r["im"].as_f64().unwrap().atan2(r["re"].as_f64().unwrap())
    };
    let approx = doc["models"][0]["approximations"]
        .as_array()
        .unwrap()
        .iter()
        .find(|a| a["method"] == "§9.4.2" && a["kind"] == "dutch_roll")
        .expect("Dutch roll approximation");
    let wd = approx["root"]["im"].as_f64().unwrap();
    assert_printed("§9.4.2 dt", lag("approximate") / wd, "1.656844", 0.0);
    let wd_exact = approx["exact"]["im"].as_f64().unwrap();
    assert_printed("exact dt", lag("exact") / wd_exact, "1.557694", 0.0);
}

#[test]
fn csv_is_the_side_by_side_table() {
    let (code, out, err) = run(&[
        "modes",
        "aircraft/a4-skyhawk.toml",
        "--approximations",
        "--eigenvectors",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with(
        "model,mode,name,method,state,unit,scaled,approx_re,approx_im,approx_magnitude,\
         approx_phase_deg,exact_re,exact_im,exact_magnitude,exact_phase_deg\n"
    ));
    // Scaled (§10.1.3): u/V is dimensionless, and in the phugoid θ is then the larger
    // (|û| = 0.7488 beside θ = 1).
    let (code, out, _) = run(&[
        "modes",
        "aircraft/a4-skyhawk.toml",
        "--approximations",
        "--eigenvectors",
        "--scaled",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0);
    assert!(
        out.contains("longitudinal,2,phugoid,§9.4.2,u,1,yes,"),
        "{out}"
    );
    assert!(
        out.contains("longitudinal,2,phugoid,§9.4.2,theta,rad,no,1,0,1,0,1,0,1,0\n"),
        "{out}"
    );
}
