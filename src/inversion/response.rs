//! Transfer functions from the commands of an inversion's closed loop, reduced to their
//! minimal realizations (the "pole-zero cancellations for the rolling modes" of Durham's
//! eq. 13.27 removed structurally, not by comparing rounded roots).

use crate::state_space::{Signal, SignalKind, StateSpace};
use crate::transfer::minimal::minimal;
use crate::transfer::{self, Output, TransferError, TransferFunction};

/// Every state per every command of `cl`, each from the minimal realization of its
/// (A, b, c); a function that is identically zero keeps the full model's form (g ≡ 0).
pub fn command_transfers(cl: &StateSpace) -> Result<Vec<TransferFunction>, TransferError> {
    let inputs: Vec<usize> = (0..cl.inputs.len()).collect();
    let full = transfer::transfer_functions(
        cl,
        &inputs,
        &transfer::state_outputs(cl),
        &Default::default(),
    )?;
    let mut out = Vec::with_capacity(full.functions.len());
    for f in full.functions {
        let i = cl
            .states
            .iter()
            .position(|s| s.name == f.output.name)
            .expect("a state output");
        let j = cl
            .inputs
            .iter()
            .position(|s| s.name == f.input.name)
            .expect("a command");
        let b: Vec<f64> = cl.b.column(j).iter().copied().collect();
        let c: Vec<f64> = (0..cl.n_states())
            .map(|k| if k == i { 1.0 } else { 0.0 })
            .collect();
        let min = minimal(&cl.a, &b, &c);
        if min.order() == 0 || min.order() == cl.n_states() {
            out.push(f);
            continue;
        }
        let r = min.order();
        let reduced = StateSpace {
            name: cl.name.clone(),
            states: (1..=r)
                .map(|k| Signal {
                    name: format!("z{k}"),
                    unit: String::new(),
                    kind: SignalKind::Other,
                })
                .collect(),
            inputs: vec![f.input.clone()],
            a: min.a.clone(),
            b: nalgebra::DMatrix::from_column_slice(r, 1, &min.b),
            time_unit: cl.time_unit.clone(),
            outputs: Vec::new(),
        };
        let output = Output {
            signal: f.output.clone(),
            c: min.c.clone(),
            d: vec![0.0],
            definition: f.output_definition.clone(),
        };
        let set = transfer::transfer_functions(&reduced, &[0], &[output], &Default::default())?;
        out.extend(set.functions);
    }
    Ok(out)
}
