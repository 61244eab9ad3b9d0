//! The inversion law as a `[control_law.NAME]` table (docs/aircraft-format.md).
//!
//! The format's references r enter where the airframe inputs do (u = K y + r), so the law
//! written is the static state feedback u = K x + r; the command gain G = B₁⁻¹ Ω (from
//! x₁,cmd to r) is not expressible in the format and is written as a comment. The closed
//! loop `--law` gives has the same A (eigenvalues, zero dynamics) as the inversion's; its
//! input matrix is B where the inversion's is B G.

use super::Inversion;
use crate::state_space::StateSpace;

/// Shortest round-trip decimal (no exponent, which the equation grammar reads).
fn number(v: f64) -> String {
    let v = if v == 0.0 { 0.0 } else { v };
    format!("{v}")
}

fn escape(text: &str) -> String {
    text.replace('\\', "\\\\").replace('"', "\\\"")
}

/// `u = K x` of `inv` around `ss` as a `[control_law.NAME]` TOML table, with the command
/// gain and the specification in comments.
pub fn law_toml(inv: &Inversion, ss: &StateSpace, name: &str, description: &str) -> String {
    let mut out = String::new();
    out.push_str(&format!(
        "# Dynamic inversion of the {} model (Durham §13.2), written by `phugoid inversion`.\n\
         # u = K x + G x1_cmd; this law is u = K x + r: the references r are the airframe\n\
         # inputs, and r = G x1_cmd with G = B1^-1 Omega (rows: inputs; columns: commands):\n",
        inv.model
    ));
    for (i, input) in ss.inputs.iter().enumerate() {
        let mut row = String::new();
        for (j, &c) in inv.controlled.iter().enumerate() {
            let g = inv.command_gain[(i, j)];
            let term = format!("{}*{}_c", number(g.abs()), ss.states[c].name);
            row = match (row.is_empty(), g < 0.0) {
                (true, false) => term,
                (true, true) => format!("-{term}"),
                (false, neg) => format!("{row} {} {term}", if neg { '-' } else { '+' }),
            };
        }
        out.push_str(&format!("#   r_{} = {row}\n", input.name));
    }
    out.push_str(&format!("[control_law.{name}]\n"));
    out.push_str(&format!("description = \"{}\"\n", escape(description)));
    out.push_str("source = \"Durham §13.2 (phugoid inversion)\"\n");
    out.push_str("feedback = [\n");
    for (i, input) in ss.inputs.iter().enumerate() {
        let mut text = String::new();
        for (j, s) in ss.states.iter().enumerate() {
            let g = inv.feedback[(i, j)];
            if g == 0.0 {
                continue;
            }
            if text.is_empty() {
                text = format!("{}*{}", number(g), s.name);
            } else {
                let sign = if g < 0.0 { '-' } else { '+' };
                text.push_str(&format!(" {sign} {}*{}", number(g.abs()), s.name));
            }
        }
        if text.is_empty() {
            text = format!("0*{}", ss.states[0].name);
        }
        out.push_str(&format!("    \"{} = {}\",\n", input.name, escape(&text)));
    }
    out.push_str("]\n");
    out
}
