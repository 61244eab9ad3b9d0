//! SVG figures: each parses as XML, has labelled axes with units, a legend entry for every
//! expected series, and is byte-for-byte deterministic; the CLI writes them with `--plot`.

use crate::common::repo_path;
use assert_cmd::Command;
use phugoid::aircraft;
use phugoid::flight_condition::ModelOptions;
use phugoid::modes::{self, InitialCondition};
use phugoid::plot::{self, ModelPlot, PlotError};
use phugoid::quality::{self, Category, Class, FlightPhase, Mission, Request, Standard};

/// Every text node of an SVG document, after checking that it parses.
fn texts(svg: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(svg).expect("the SVG parses as XML");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    doc.descendants()
        .filter(|n| n.is_element() && n.tag_name().name() == "text")
        .map(|n| n.text().unwrap_or("").to_string())
        .collect()
}

fn count(svg: &str, tag: &str) -> usize {
    let doc = roxmltree::Document::parse(svg).expect("the SVG parses as XML");
    doc.descendants()
        .filter(|n| n.is_element() && n.tag_name().name() == tag)
        .count()
}

#[track_caller]
fn has(texts: &[String], needle: &str) {
    assert!(
        texts.iter().any(|t| t.contains(needle)),
        "no text containing {needle:?} in {texts:#?}"
    );
}

fn a4_analyses() -> (
    Vec<phugoid::state_space::StateSpace>,
    Vec<modes::ModalAnalysis>,
) {
    let ac = aircraft::load(&repo_path("aircraft/a4-skyhawk.toml")).unwrap();
    let models = phugoid::flight_condition::prepare_models(&ac, &ModelOptions::default())
        .unwrap()
        .models;
    let analyses = models.iter().map(|m| modes::analyze(m).unwrap()).collect();
    (models, analyses)
}

#[test]
fn pole_maps_have_every_mode_and_labelled_axes() {
    let (_, analyses) = a4_analyses();
    let items: Vec<_> = analyses
        .iter()
        .map(|a| ModelPlot {
            analysis: a,
            response: None,
        })
        .collect();
    let svg = plot::modes_figure(&items, None, None).unwrap();
    let t = texts(&svg);
    has(&t, "longitudinal model: poles");
    has(&t, "lateral model: poles");
    has(&t, "1 short period: λ = -1.169 ± 3.05");
    has(&t, "2 phugoid: λ = -0.006");
    has(&t, "Dutch roll: λ =");
    has(&t, "roll: λ = -1.8");
    has(&t, "spiral: λ =");
    has(&t, "real part σ (1/s)");
    has(&t, "imaginary part ω_d (rad/s)");
    // The phugoid and spiral are 30-250 times slower than the fastest roots: zoomed panels.
    has(&t, "longitudinal model: slow poles (zoom near the origin)");
    has(&t, "lateral model: slow poles (zoom near the origin)");
    // Deterministic output.
    assert_eq!(svg, plot::modes_figure(&items, None, None).unwrap());
}

#[test]
fn argand_diagram_draws_each_state_phasor() {
    let (_, analyses) = a4_analyses();
    let items = [ModelPlot {
        analysis: &analyses[0],
        response: None,
    }];
    let svg = plot::modes_figure(&items, Some(1), None).unwrap();
    let t = texts(&svg);
    has(&t, "mode 1 (short period) eigenvector");
    for s in ["u: 1 ∠ 0.0°", "alpha: ", "q: ", "theta: "] {
        has(&t, s);
    }
    has(&t, "real part (largest component = 1)");
    // A mode no model has is a usage error, not a panic.
    assert_eq!(
        plot::modes_figure(&items, Some(9), None),
        Err(PlotError::NoSuchMode { mode: 9 })
    );
}

#[test]
fn response_has_one_labelled_trace_per_state() {
    let (models, analyses) = a4_analyses();
    let r = modes::initial_condition_response(&models[0], &InitialCondition::Mode(2), 100.0, 0.5)
        .unwrap();
    let items = [ModelPlot {
        analysis: &analyses[0],
        response: Some(&r),
    }];
    let svg = plot::modes_figure(&items, None, None).unwrap();
    let t = texts(&svg);
    has(&t, "initial-condition response");
    for s in [
        "u (ft/s)",
        "alpha (rad)",
        "q (rad/s)",
        "theta (rad)",
        "time t (s)",
    ] {
        has(&t, s);
    }
    // The pole map's axis lines, four traces and their legend samples, at least.
    assert!(count(&svg, "polyline") >= 2 + 4 + 4);
}

#[test]
fn empty_and_non_finite_inputs_are_errors() {
    assert!(matches!(
        plot::modes_figure(&[], None, None),
        Err(PlotError::Empty(_))
    ));
    let (_, mut analyses) = a4_analyses();
    analyses[0].eigenvalues[0].re = f64::NAN;
    let items = [ModelPlot {
        analysis: &analyses[0],
        response: None,
    }];
    assert!(matches!(
        plot::modes_figure(&items, None, None),
        Err(PlotError::NotFinite(_))
    ));
}

fn a4_ground_attack() -> (quality::FlightData, quality::Assessment) {
    let ac = aircraft::load(&repo_path("aircraft/a4-skyhawk.toml")).unwrap();
    let req = Request {
        mission: Mission {
            standard: Standard::Mil8785C,
            class: Class::IV,
            category: Category::A,
            phase: Some(FlightPhase::Ga),
        },
        speed_range: None,
        airspeed_m_s: None,
        alpha_axes_rad: 0.0,
    };
    crate::common::flying_qualities(&ac, &req, None)
        .map(|(e, _)| (e.data, e.assessment))
        .unwrap()
}

#[test]
fn flying_qualities_charts_have_levels_and_the_point() {
    let (data, a) = a4_ground_attack();
    let svg = plot::flying_qualities_figure("A-4", &data, &a).unwrap();
    let t = texts(&svg);
    has(&t, "Short-period frequency, Category A");
    has(&t, "Level 1: CAP 0.28 – 3.6, ω_sp ≥ 1");
    has(&t, "Level 2: CAP 0.16 – 10, ω_sp ≥ 0.6");
    has(&t, "Level 3: CAP ≥ 0.16");
    has(&t, "A-4: n/α = 11.15, ω_sp = 3.274 rad/s, CAP = 0.9611");
    has(&t, "n/α (g/rad)");
    has(&t, "short-period frequency ω_sp (rad/s)");
    has(&t, "Dutch roll, Class IV Category A");
    // Class IV GA: ζ_d > 0.4 row; the ω²|φ/β| increment applies to the A-4 (21.7 > 20).
    has(&t, "Level 1: ζ_d > 0.4");
    has(
        &t,
        "A-4: ζ_d = 0.09139, ω_nd = 3.716 rad/s, ω²|φ/β| = 21.71",
    );
    has(&t, "Level 1: ζ_d > 0.4, ζ_d ω_nd > 0.02397, ω_nd > 1");
    has(&t, "Dutch roll damping ratio ζ_d");
    has(&t, "Dutch roll frequency ω_nd (rad/s)");
    // Three filled regions on each chart.
    assert!(count(&svg, "polygon") >= 6, "{}", count(&svg, "polygon"));
    assert_eq!(
        svg,
        plot::flying_qualities_figure("A-4", &data, &a).unwrap()
    );
}

#[test]
fn flying_qualities_chart_says_why_a_point_is_missing() {
    let ac = aircraft::load(&repo_path("aircraft/m2-f2.toml")).unwrap();
    let req = Request {
        mission: Mission {
            standard: Standard::Mil8785C,
            class: Class::IV,
            category: Category::B,
            phase: None,
        },
        speed_range: None,
        airspeed_m_s: None,
        alpha_axes_rad: 0.0,
    };
    let (data, a) = crate::common::flying_qualities(&ac, &req, None)
        .map(|(e, _)| (e.data, e.assessment))
        .unwrap();
    let t = texts(&plot::flying_qualities_figure("M2-F2", &data, &a).unwrap());
    has(&t, "M2-F2: no point (");
    has(&t, "Category B");
}

#[test]
fn cli_writes_the_figures() {
    let dir = tempfile::tempdir().unwrap();
    let modes_svg = dir.path().join("modes.svg");
    Command::cargo_bin("phugoid")
        .unwrap()
        .arg("modes")
        .arg(repo_path("aircraft/a4-skyhawk.toml"))
        .args([
            "--response",
            "1",
            "--plot-argand",
            "1",
            "--scaled",
            "--plot",
        ])
        .arg(&modes_svg)
        .assert()
        .success();
    let svg = std::fs::read_to_string(&modes_svg).unwrap();
    let t = texts(&svg);
    has(&t, "scaled states (Durham §10.1.3)");
    has(&t, "beta (rad)");

    Command::cargo_bin("phugoid")
        .unwrap()
        .arg("modes")
        .arg(repo_path("aircraft/a4-skyhawk.toml"))
        .args(["--plot-argand", "7", "--plot"])
        .arg(dir.path().join("bad.svg"))
        .assert()
        .code(2)
        .stderr(predicates::str::contains("--plot-argand 7"));

    let fq_svg = dir.path().join("fq.svg");
    Command::cargo_bin("phugoid")
        .unwrap()
        .arg("flying-qualities")
        .arg(repo_path("aircraft/a4-skyhawk.toml"))
        .args(["--class", "IV", "--phase", "GA", "--plot"])
        .arg(&fq_svg)
        .assert()
        .success();
    has(
        &texts(&std::fs::read_to_string(&fq_svg).unwrap()),
        "A-4 Skyhawk: n/α",
    );

    // An unwritable path is an input error with the path in the message.
    Command::cargo_bin("phugoid")
        .unwrap()
        .arg("modes")
        .arg(repo_path("aircraft/a4-skyhawk.toml"))
        .args(["--plot", "/nonexistent-dir/x.svg"])
        .assert()
        .code(2)
        .stderr(predicates::str::contains("/nonexistent-dir/x.svg"));
}
