//! The build-up compiled for evaluation: each variable computed once, each table input the
//! terms need located once (inputs shared by tables with the same breakpoints are one), each
//! table the terms name interpolated once, the terms in one flat list. The arithmetic is the
//! term-by-term definition's, in its order: the same coefficients, bit for bit (tested
//! against `BuildUp::coefficients_by_term`). Where an input cannot be located (not finite,
//! or outside a table that refuses to extrapolate) the plan gives way to that definition,
//! which fails only if a term needs the table.

use super::{BoundTable, Term, Var};
use crate::aero::AirData;
use crate::tables::{Cell, bilinear, linear};

/// At most this many distinct variables, located inputs and tables named by terms; a larger
/// build-up is evaluated term by term.
const MAX_VARS: usize = 32;
const MAX_LOCATED: usize = 16;
const MAX_TABLES: usize = 32;

/// A table input located once per evaluation: the variable feeding it, and the table and
/// input that locate it (any of the tables sharing it gives the same cell).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Located {
    var: usize,
    table: usize,
    input: usize,
}

/// A table named by a term: its index in the build-up and how it is interpolated.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Interpolated {
    table: usize,
    kind: Kind,
}

/// How a table is interpolated from its located inputs (indices into the cells).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    /// One input with two or more breakpoints.
    Linear(usize),
    /// Two inputs with two or more breakpoints each, the second with `n1`.
    Bilinear(usize, usize, usize),
    /// One or two inputs, one of them with a single breakpoint.
    General(usize, Option<usize>),
}

/// A term of the flat list: its coefficient (0…5), gain, and ranges of `factors` and
/// `term_tables`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct FlatTerm {
    coefficient: usize,
    gain: f64,
    factors: (usize, usize),
    tables: (usize, usize),
}

/// The compiled build-up (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Plan {
    /// The distinct variables of the factors and of the located inputs.
    vars: Vec<Var>,
    /// The distinct located inputs of the tables the terms name.
    located: Vec<Located>,
    /// The tables the terms name.
    tables: Vec<Interpolated>,
    /// The terms, coefficient by coefficient, in the file's order.
    terms: Vec<FlatTerm>,
    /// Indices into `vars` of the terms' factors.
    factors: Vec<usize>,
    /// Indices into `tables` of the terms' tables.
    term_tables: Vec<usize>,
}

/// Index of `x` in `list`, appended if new.
fn index_of<T: PartialEq>(list: &mut Vec<T>, x: T) -> usize {
    match list.iter().position(|u| *u == x) {
        Some(i) => i,
        None => {
            list.push(x);
            list.len() - 1
        }
    }
}

impl Plan {
    /// The plan of a build-up whose tables have one or two inputs each, with the shared
    /// inputs `shared` (see `shared_inputs`); `None` when it does not fit the limits above
    /// (then the build-up is evaluated term by term).
    pub(super) fn new(
        tables: &[BoundTable],
        shared: &[Vec<usize>],
        coefficients: &[Vec<Term>; 6],
    ) -> Option<Plan> {
        if shared.len() != tables.len() {
            return None;
        }
        let mut vars: Vec<Var> = Vec::new();
        let mut located: Vec<Located> = Vec::new();
        let mut groups: Vec<usize> = Vec::new();
        let mut plan_tables: Vec<Interpolated> = Vec::new();
        let mut terms = Vec::new();
        let (mut factors, mut term_tables) = (Vec::new(), Vec::new());
        for (coefficient, list) in coefficients.iter().enumerate() {
            for term in list {
                let f0 = factors.len();
                for &v in &term.factors {
                    factors.push(index_of(&mut vars, v));
                }
                let t0 = term_tables.len();
                for &ti in &term.tables {
                    let (t, g) = (tables.get(ti)?, &shared[ti]);
                    let mut cell = |k: usize| {
                        let i = index_of(&mut groups, g[k]);
                        if i == located.len() {
                            located.push(Located {
                                var: index_of(&mut vars, t.inputs[k]),
                                table: ti,
                                input: k,
                            });
                        }
                        i
                    };
                    let bp = &t.table.breakpoints;
                    let kind = match g.len() {
                        1 if bp[0].len() > 1 => Kind::Linear(cell(0)),
                        2 if bp[0].len() > 1 && bp[1].len() > 1 => {
                            Kind::Bilinear(cell(0), cell(1), bp[1].len())
                        }
                        1 => Kind::General(cell(0), None),
                        2 => Kind::General(cell(0), Some(cell(1))),
                        _ => return None,
                    };
                    let entry = Interpolated { table: ti, kind };
                    term_tables.push(index_of(&mut plan_tables, entry));
                }
                terms.push(FlatTerm {
                    coefficient,
                    gain: term.gain,
                    factors: (f0, factors.len()),
                    tables: (t0, term_tables.len()),
                });
            }
        }
        if vars.len() > MAX_VARS || located.len() > MAX_LOCATED || plan_tables.len() > MAX_TABLES {
            return None;
        }
        Some(Plan {
            vars,
            located,
            tables: plan_tables,
            terms,
            factors,
            term_tables,
        })
    }

    /// The six coefficients (index order of `BuildUp::coefficients`) at this condition,
    /// before any change of axes; `None` where an input cannot be located.
    pub(super) fn eval(
        &self,
        tables: &[BoundTable],
        a: &AirData,
        controls: &[f64],
    ) -> Option<[f64; 6]> {
        let mut vals = [0.0; MAX_VARS];
        for (x, var) in vals.iter_mut().zip(&self.vars) {
            *x = var.value(a, controls);
        }
        let mut cells: [Cell; MAX_LOCATED] = [(0, 0.0, false); MAX_LOCATED];
        for (c, l) in cells.iter_mut().zip(&self.located) {
            *c = tables[l.table].table.try_locate(l.input, vals[l.var])?;
        }
        let mut values = [0.0; MAX_TABLES];
        for (x, t) in values.iter_mut().zip(&self.tables) {
            let table = &tables[t.table].table;
            *x = match t.kind {
                Kind::Linear(g) => linear(&table.values, cells[g].0, cells[g].1),
                Kind::Bilinear(g0, g1, n1) => {
                    let (c0, c1) = (cells[g0], cells[g1]);
                    bilinear(&table.values, n1, (c0.0, c0.1), (c1.0, c1.1))
                }
                Kind::General(g, None) => table.interpolate(&[cells[g]]),
                Kind::General(g0, Some(g1)) => table.interpolate(&[cells[g0], cells[g1]]),
            };
        }
        let mut c = [0.0; 6];
        for term in &self.terms {
            let mut v = term.gain;
            for &f in &self.factors[term.factors.0..term.factors.1] {
                v *= vals[f];
            }
            if v == 0.0 {
                continue;
            }
            for &t in &self.term_tables[term.tables.0..term.tables.1] {
                v *= values[t];
            }
            c[term.coefficient] += v;
        }
        Some(c)
    }
}
