//! `phugoid design`: state-feedback design by LQR and by pole placement, and single-input
//! output-feedback placement (issue #15 part 2). Parsing and rendering only: the gain comes
//! from `phugoid::control::design` or `phugoid::control::place`, the closed loop from
//! `phugoid::control::close_loop` (the designed law as `--feedback` would give it) and its
//! modes from `phugoid::modes`. `--write-law` writes the law as a `[control_law.NAME]` file
//! that `--law FILE` reads back.

use clap::Args;
use nalgebra::DMatrix;
use serde::Serialize;

use super::{Failure, ModelArgs, finite, flight_condition_line, load_models};
use nalgebra::Complex;
use phugoid::control::design::{self, Lqr};
use phugoid::control::place::{self, OutputPlacement, PlaceError, Placement};
use phugoid::control::{self, Feedback, Law};
use phugoid::linear::Form;
use phugoid::report::{self, DataTable, Format, Value};
use phugoid::units::UnitSystem;

#[derive(Args)]
pub struct DesignArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Use only the model with this name (e.g. longitudinal, lateral).
    #[arg(long)]
    model_name: Option<String>,
    /// Linear-quadratic regulator u = -K x minimizing the integral of x'Qx + u'Ru.
    #[arg(long, conflicts_with = "place")]
    lqr: bool,
    /// Pole placement u = -K x (Ackermann for one input, Kautsky-Nichols-Van Dooren for
    /// several): give every closed-loop pole with --poles.
    #[arg(long)]
    place: bool,
    /// The closed-loop poles for --place, complex numbers with conjugates in pairs, e.g.
    /// "-2+2j,-2-2j,-0.5,-0.1" (all n of them; with --measure, as many as the gains place).
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        value_name = "POLES"
    )]
    poles: Vec<String>,
    /// The inputs --place designs for (default: every input of the model).
    #[arg(long, value_delimiter = ',', value_name = "INPUT")]
    inputs: Vec<String>,
    /// Output feedback for --place: gains only on these measured states, one input
    /// (e.g. --measure alpha,q --inputs elevator); exact when the gains match the pole
    /// equations, least squares otherwise (the report says which).
    #[arg(long, value_delimiter = ',', value_name = "STATE")]
    measure: Vec<String>,
    /// Write the designed law as a [control_law.NAME] file (read back with --law FILE).
    #[arg(long, value_name = "FILE")]
    write_law: Option<std::path::PathBuf>,
    /// The name of the written law (default: lqr or place).
    #[arg(long, value_name = "NAME", requires = "write_law")]
    law_name: Option<String>,
    /// Overwrite an existing --write-law file (never the input file).
    #[arg(long, requires = "write_law")]
    force: bool,
    /// State weights, diagonal of Q: NAME=W, comma-separated (states not named weigh 0;
    /// none given: Q = I), e.g. alpha=10,q=1.
    #[arg(long, value_delimiter = ',', value_name = "STATE=W")]
    q: Vec<String>,
    /// Input weights, diagonal of R: NAME=W (these are the inputs designed for; none given:
    /// every input of the model with weight 1), e.g. elevator=1.
    #[arg(long, value_delimiter = ',', value_name = "INPUT=W")]
    r: Vec<String>,
}

#[derive(Serialize)]
struct DesignJson<'a> {
    aircraft: &'a str,
    units: UnitSystem,
    model: &'a str,
    states: Vec<&'a str>,
    inputs: Vec<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    lqr: Option<&'a Lqr>,
    #[serde(skip_serializing_if = "Option::is_none")]
    place: Option<&'a Placement>,
    #[serde(skip_serializing_if = "Option::is_none")]
    output_feedback: Option<&'a OutputPlacement>,
    /// The law in `--feedback` form (Durham's u = K y + r, K = −K_lqr).
    feedback: &'a [String],
    closed_loop: &'a phugoid::modes::ModalAnalysis,
    /// The file --write-law wrote.
    #[serde(skip_serializing_if = "Option::is_none")]
    law_file: Option<String>,
}

fn weight(text: &str, what: &str) -> Result<(String, f64), Failure> {
    let (name, w) = text
        .split_once('=')
        .ok_or_else(|| Failure::input(format!("--{what} {text:?}: expected NAME=W")))?;
    let w = finite(w).map_err(|e| Failure::input(format!("--{what} {text:?}: {e}")))?;
    Ok((name.trim().to_string(), w))
}

/// A complex number: `-2`, `-2+2j`, `-2 - 2.5j`, `3j`, `-j` (`i` also works).
pub fn parse_complex(text: &str) -> Result<Complex<f64>, String> {
    let t: String = text.chars().filter(|c| !c.is_whitespace()).collect();
    let bad = || {
        format!(
            "`{}` is not a complex number (e.g. -2+2j, -0.5, 3j)",
            text.trim()
        )
    };
    let Some(body) = t.strip_suffix(['j', 'i']) else {
        return finite(&t)
            .map(|re| Complex::new(re, 0.0))
            .map_err(|_| bad());
    };
    // Split at the last + or − that is neither the leading sign nor an exponent's sign.
    let chars: Vec<(usize, char)> = body.char_indices().collect();
    let split = (1..chars.len())
        .rev()
        .find(|&i| matches!(chars[i].1, '+' | '-') && !matches!(chars[i - 1].1, 'e' | 'E'));
    let (re, im) = match split {
        Some(i) => (&body[..chars[i].0], &body[chars[i].0..]),
        None => ("0", body),
    };
    let im = match im {
        "" | "+" => "1",
        "-" => "-1",
        s => s,
    };
    let re = finite(re).map_err(|_| bad())?;
    let im = finite(im).map_err(|_| bad())?;
    Ok(Complex::new(re, im))
}

/// The model that has every named state and input (or the only model with inputs).
fn pick_model<'a>(
    models: &'a [phugoid::state_space::StateSpace],
    states: &[&str],
    inputs: &[&str],
) -> Result<&'a phugoid::state_space::StateSpace, Failure> {
    models
        .iter()
        .find(|m| {
            !m.inputs.is_empty()
                && inputs.iter().all(|n| m.inputs.iter().any(|s| s.name == *n))
                && states.iter().all(|n| m.states.iter().any(|s| s.name == *n))
        })
        .ok_or_else(|| {
            Failure::input(format!(
                "no model has all of the states and inputs named (states: {}; inputs: {})",
                models
                    .iter()
                    .flat_map(|m| m.states.iter().map(|s| s.name.as_str()))
                    .collect::<Vec<_>>()
                    .join(", "),
                models
                    .iter()
                    .flat_map(|m| m.inputs.iter().map(|s| s.name.as_str()))
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
        })
}

/// The law u = K_D x (Durham's convention) of gains `k_durham[input][state]` on the states
/// `states` (indices), and its lines in the --feedback grammar. Gains are written in Rust's
/// shortest round-trip decimal form, so that the law read back is the law designed.
fn law_of(
    ss: &phugoid::state_space::StateSpace,
    inputs: &[usize],
    states: &[usize],
    k_durham: &[Vec<f64>],
) -> (Law, Vec<String>) {
    let mut law = Law::default();
    let mut feedback = Vec::new();
    for (row, &j) in k_durham.iter().zip(inputs) {
        let input = &ss.inputs[j].name;
        let mut text = String::new();
        for (g, &s) in row.iter().zip(states).filter(|(g, _)| **g != 0.0) {
            let name = &ss.states[s].name;
            if text.is_empty() {
                text = format!("{g}*{name}");
            } else {
                let sign = if *g < 0.0 { '-' } else { '+' };
                text.push_str(&format!(" {sign} {}*{name}", g.abs()));
            }
        }
        if text.is_empty() {
            text = format!("0*{}", ss.states[states[0]].name);
        }
        feedback.push(format!("{input} = {text}"));
        for (g, &s) in row.iter().zip(states) {
            law.feedback.push(Feedback {
                input: input.clone(),
                output: ss.states[s].name.clone(),
                gain: *g,
                filter: None,
            });
        }
    }
    (law, feedback)
}

/// The command line, quoted for a shell where needed.
fn command_line() -> String {
    let quote = |a: String| {
        if !a.is_empty()
            && a.chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_./=,:+#@%".contains(c))
        {
            a
        } else {
            format!("'{}'", a.replace('\'', "'\\''"))
        }
    };
    std::iter::once("phugoid".to_string())
        .chain(std::env::args().skip(1).map(quote))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The `[control_law.NAME]` text of a designed law.
fn law_toml(name: &str, description: &str, feedback: &[String]) -> String {
    let s = |t: &str| toml::Value::String(t.to_string()).to_string();
    let mut out = format!(
        "# Written by `phugoid design --write-law`; read with --law FILE (or FILE#{name}).\n\
         [control_law.{name}]\ndescription = {}\nsource = {}\nconvention = \"u = K y + r\"\n\
         feedback = [\n",
        s(description),
        s(&format!("phugoid design: {}", command_line())),
    );
    for f in feedback {
        out.push_str(&format!("    {},\n", s(f)));
    }
    out.push_str("]\n");
    out
}

/// The poles of --poles.
fn poles_of(args: &DesignArgs) -> Result<Vec<Complex<f64>>, Failure> {
    if args.poles.is_empty() {
        return Err(Failure::input(
            "--place needs the closed-loop poles: --poles \"-2+2j,-2-2j,...\"",
        ));
    }
    args.poles
        .iter()
        .map(|p| parse_complex(p).map_err(|e| Failure::input(format!("--poles: {e}"))))
        .collect()
}

/// A placement error, the uncontrollable mode named by the modal analysis when it can be.
fn place_failure(e: PlaceError, ss: &phugoid::state_space::StateSpace) -> Failure {
    if let PlaceError::Uncontrollable { eigenvalue, .. } = &e
        && let Ok(modes) = phugoid::modes::analyze(ss)
        && let Some(mode) = modes.modes.iter().min_by(|a, b| {
            let d = |m: &phugoid::modes::Mode| {
                (m.eigenvalue.complex() - Complex::new(eigenvalue.re, eigenvalue.im.abs())).norm()
            };
            d(a).total_cmp(&d(b))
        })
    {
        return Failure::analysis(format!("{e}; it is the {} mode", mode.name()));
    }
    Failure::of(e)
}

enum Designed {
    Lqr(Lqr),
    Place(Placement),
    Output(OutputPlacement),
}

pub fn run(args: &DesignArgs) -> Result<String, Failure> {
    if !args.lqr && !args.place {
        return Err(Failure::input(
            "choose a design method: --lqr or --place --poles ...",
        ));
    }
    if args.lqr && !(args.poles.is_empty() && args.measure.is_empty() && args.inputs.is_empty()) {
        return Err(Failure::input(
            "--poles, --inputs and --measure go with --place (--lqr takes --q and --r)",
        ));
    }
    if args.place && !(args.q.is_empty() && args.r.is_empty()) {
        return Err(Failure::input(
            "--q and --r go with --lqr (--place takes --poles and --inputs)",
        ));
    }
    if let Some(name) = &args.law_name
        && (name.is_empty()
            || !name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-'))
    {
        return Err(Failure::input(format!(
            "--law-name {name:?}: use letters, digits, _ and - only"
        )));
    }
    let q_w: Vec<(String, f64)> = args
        .q
        .iter()
        .map(|t| weight(t, "q"))
        .collect::<Result<_, _>>()?;
    let r_w: Vec<(String, f64)> = args
        .r
        .iter()
        .map(|t| weight(t, "r"))
        .collect::<Result<_, _>>()?;
    let poles = if args.place {
        poles_of(args)?
    } else {
        Vec::new()
    };
    let (aircraft, prepared) = load_models(&args.model, Form::Dimensional)?;
    let units = args.model.units.unwrap_or(aircraft.units);
    let ctx = prepared.output_context(&aircraft, units, None, None);
    let models = super::named_models(prepared.models, args.model_name.as_deref())?;
    let (state_names, input_names): (Vec<&str>, Vec<&str>) = if args.lqr {
        (
            q_w.iter().map(|(n, _)| n.as_str()).collect(),
            r_w.iter().map(|(n, _)| n.as_str()).collect(),
        )
    } else {
        (
            args.measure.iter().map(|s| s.trim()).collect(),
            args.inputs.iter().map(|s| s.trim()).collect(),
        )
    };
    let ss = pick_model(&models, &state_names, &input_names)?;
    let n = ss.n_states();
    let position = |name: &str| ss.inputs.iter().position(|s| s.name == name).unwrap_or(0);
    let inputs: Vec<usize> = if input_names.is_empty() {
        (0..ss.inputs.len()).collect()
    } else {
        input_names.iter().map(|name| position(name)).collect()
    };
    let m = inputs.len();
    let b = DMatrix::from_fn(n, m, |i, j| ss.b[(i, inputs[j])]);
    let all_states: Vec<usize> = (0..n).collect();
    let (designed, states, k_durham): (Designed, Vec<usize>, Vec<Vec<f64>>) = if args.lqr {
        let q = if q_w.is_empty() {
            DMatrix::identity(n, n)
        } else {
            let mut q = DMatrix::zeros(n, n);
            for (name, w) in &q_w {
                let i = ss.states.iter().position(|s| &s.name == name).unwrap_or(0);
                q[(i, i)] = *w;
            }
            q
        };
        let r = DMatrix::from_fn(m, m, |i, j| {
            if i != j {
                0.0
            } else if r_w.is_empty() {
                1.0
            } else {
                r_w[i].1
            }
        });
        let lqr = design::lqr(&ss.a, &b, &q, &r).map_err(Failure::of)?;
        let kd = lqr
            .gain
            .iter()
            .map(|r| r.iter().map(|k| -k).collect())
            .collect();
        (Designed::Lqr(lqr), all_states, kd)
    } else if args.measure.is_empty() {
        let p = place::place(&ss.a, &b, &poles).map_err(|e| place_failure(e, ss))?;
        let kd = p
            .gain
            .iter()
            .map(|r| r.iter().map(|k| -k).collect())
            .collect();
        (Designed::Place(p), all_states, kd)
    } else {
        if m != 1 {
            return Err(Failure::input(format!(
                "--measure (output feedback) designs for one input: give --inputs NAME (the \
                 model has {})",
                inputs
                    .iter()
                    .map(|&j| ss.inputs[j].name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
        let measured: Vec<usize> = state_names
            .iter()
            .map(|name| ss.states.iter().position(|s| s.name == *name).unwrap_or(0))
            .collect();
        let o = place::place_output(&ss.a, &b, &measured, &poles).map_err(Failure::of)?;
        let kd = vec![o.gain.iter().map(|k| -k).collect()];
        (Designed::Output(o), measured, kd)
    };
    let (law, feedback) = law_of(ss, &inputs, &states, &k_durham);
    let closed = control::close_loop(ss, &law, &ctx).map_err(Failure::of)?;
    let modes = phugoid::modes::analyze(&closed).map_err(Failure::of)?;
    let (method, title) = match &designed {
        Designed::Lqr(l) => (
            "lqr",
            format!(
                "LQR of the {} model: u = -K x (Durham's K = -K); Riccati residual {:.1e}, \
                 {} sign iterations, {} refinements",
                ss.name, l.residual, l.iterations, l.refinements
            ),
        ),
        Designed::Place(p) => (
            "place",
            format!(
                "Pole placement ({}) of the {} model: u = -K x (Durham's K = -K); largest \
                 relative pole error {:.1e}{}",
                if p.method == "ackermann" {
                    "Ackermann".to_string()
                } else {
                    format!(
                        "Kautsky-Nichols-Van Dooren, {} sweeps, eigenvector rcond {:.2}",
                        p.sweeps, p.eigenvector_rcond
                    )
                },
                ss.name,
                p.pole_error,
                ""
            ),
        ),
        Designed::Output(o) => (
            "place",
            format!(
                "Output feedback of the {} model to {}: u = -k y (Durham's k = -k); {} \
                 ({} equations, {} gains, residual {:.1e}), largest relative pole error {:.1e}",
                ss.name,
                ss.inputs[inputs[0]].name,
                o.solution,
                o.equations,
                o.unknowns,
                o.residual,
                o.pole_error
            ),
        ),
    };
    let mut law_file = None;
    if let Some(path) = &args.write_law {
        let name = args.law_name.clone().unwrap_or_else(|| method.to_string());
        let inner = args
            .model
            .law
            .law
            .iter()
            .map(|l| format!("--law {l}"))
            .chain(
                args.model
                    .law
                    .feedback
                    .iter()
                    .map(|f| format!("--feedback {f:?}")),
            )
            .chain(
                args.model
                    .law
                    .actuator
                    .iter()
                    .map(|f| format!("--actuator {f}")),
            )
            .collect::<Vec<_>>();
        let description = format!(
            "{} of the {} model of {}{}",
            match &designed {
                Designed::Lqr(_) => "LQR".to_string(),
                Designed::Place(_) | Designed::Output(_) => format!(
                    "pole placement at {}",
                    poles
                        .iter()
                        .map(|p| place::fmt_root(*p))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            },
            ss.name,
            aircraft.name,
            if inner.is_empty() {
                String::new()
            } else {
                format!(" (designed around the inner loops {})", inner.join(" "))
            }
        );
        let text = law_toml(&name, &description, &feedback);
        super::output::write_file(path, text.as_bytes(), args.force)?;
        eprintln!("note: wrote law `{name}` to {}", path.display());
        law_file = Some(path.display().to_string());
    }
    match args.model.format {
        Format::Json => report::render_json(&DesignJson {
            aircraft: &aircraft.name,
            units,
            model: &ss.name,
            states: ss.states.iter().map(|s| s.name.as_str()).collect(),
            inputs: inputs.iter().map(|&j| ss.inputs[j].name.as_str()).collect(),
            lqr: match &designed {
                Designed::Lqr(l) => Some(l),
                _ => None,
            },
            place: match &designed {
                Designed::Place(p) => Some(p),
                _ => None,
            },
            output_feedback: match &designed {
                Designed::Output(o) => Some(o),
                _ => None,
            },
            feedback: &feedback,
            closed_loop: &modes,
            law_file,
        })
        .map_err(Failure::analysis),
        fmt => {
            let gain_col = if args.lqr { "k_lqr" } else { "k" };
            let mut k = DataTable::new(title, &["input", "state", gain_col, "k_durham"]);
            for (row, &j) in k_durham.iter().zip(&inputs) {
                for (v, &s) in row.iter().zip(&states) {
                    k.rows.push(vec![
                        ss.inputs[j].name.as_str().into(),
                        ss.states[s].name.as_str().into(),
                        Value::Number(-v),
                        Value::Number(*v),
                    ]);
                }
            }
            if fmt == Format::Csv {
                return report::render_csv(&k).map_err(Failure::analysis);
            }
            let mut tables = vec![k];
            let placed = match &designed {
                Designed::Place(p) => Some((&p.requested, &p.closed_loop_poles)),
                _ => None,
            };
            if let Some((want, got)) = placed {
                let mut t = DataTable::new(
                    "Requested and achieved closed-loop poles",
                    &["requested_re", "requested_im", "achieved_re", "achieved_im"],
                );
                for (w, g) in want.iter().zip(got) {
                    t.rows.push(vec![
                        Value::Number(w.re),
                        Value::Number(w.im),
                        Value::Number(g.re),
                        Value::Number(g.im),
                    ]);
                }
                tables.push(t);
            }
            tables.push(report::modes::modes_table(&modes));
            Ok(format!(
                "{}\n\n{}\nThe law for other commands: {}\n",
                flight_condition_line(&aircraft, units),
                report::render_tables(&tables),
                feedback
                    .iter()
                    .map(|f| format!("--feedback \"{f}\""))
                    .collect::<Vec<_>>()
                    .join(" ")
            ))
        }
    }
}
