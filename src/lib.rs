#![warn(missing_docs)]
//! phugoid — aircraft flight dynamics from the command line.
//!
//! Data flow one way, through layers (lowest first); a module uses only modules of its own
//! layer or below, and `tests/suite/layering.rs` fails on any cycle or upward edge:
//!
//! 1. vocabulary with no domain imports: [`units`] (unit systems, the quantity and range
//!    grammar, number formatting), [`state_space`] (signals, [`state_space::StateSpace`],
//!    the one [`state_space::TimeResponse`] and zero-order-hold discretization),
//!    [`effector`] (control roles and kinds), [`choice`] (named choices), [`error`] (the
//!    input/analysis kind of every error), [`suggest`], [`tables`] (breakpoint tables),
//!    [`eigen`] (the eigen-solver);
//! 2. [`atmosphere`] (USSA 1976 and 1962, the air models of aircraft files);
//! 3. [`aero`] (Durham's derivative model and the table build-up), then [`propulsion`];
//! 4. [`dynamics`] (the nonlinear 6-DOF equations of motion);
//! 5. [`aircraft`] (the TOML file format, units, validation: builds derivative, nonlinear
//!    and state-space models);
//! 6. [`linear`] (Durham ch. 8 and app. A/B linearization and transformations), then
//!    [`trim`] (trim and numerical linearization);
//! 7. analyses: [`modes`], [`transfer`], [`quality`], [`orbital`], [`allocation`] (control
//!    allocation and the attainable moment set, Durham §13.3), then [`inversion`] (linear
//!    dynamic inversion, Durham §13.2, over the control laws);
//! 8. [`flight_condition`]: a file and a flight condition to the linear models the
//!    analyses read — what the command line calls;
//! 9. [`sweep`]: many conditions (envelopes, tables of cases, Monte Carlo), in parallel and
//!    in a deterministic order;
//! 10. presentation: [`report`] (every table, CSV and JSON) and [`plot`] (SVG).
//!
//! The command-line front end (`src/cli`, in the binary) maps arguments to library calls
//! and renders their results; the library never sees the command line (no argument-parser
//! types, no flag names in messages) and never prints. New work lands in folders named after
//! the field's concepts: `control/` (laws, loops and design), `inversion/`,
//! `simulate/` (with `kinematics/` below it), `sweep/`.
//!
//! ```
//! use phugoid::{aircraft, flight_condition, modes};
//! let a4 = aircraft::load(std::path::Path::new("aircraft/a4-skyhawk.toml")).unwrap();
//! let models = flight_condition::prepare_models(&a4, &Default::default()).unwrap().models;
//! let longitudinal = modes::analyze(&models[0]).unwrap();
//! // Durham Table 10.1: the A-4's short period, λ = −1.169 ± 3.06j (as printed).
//! let sp = longitudinal.eigenvalues[0];
//! assert!((sp.re + 1.169).abs() < 5e-4 && (sp.im.abs() - 3.06).abs() < 5e-3);
//! ```
pub mod aero;
pub mod aircraft;
pub mod allocation;
pub mod atmosphere;
pub mod choice;
pub mod control;
pub mod dynamics;
pub mod effector;
pub mod eigen;
pub mod error;
pub mod flight_condition;
pub mod inversion;
pub mod kinematics;
pub mod linear;
pub mod modes;
pub mod orbital;
pub mod plot;
pub mod propulsion;
pub mod quality;
pub mod report;
pub mod simulate;
pub mod state_space;
pub mod suggest;
pub mod sweep;
pub mod tables;
pub mod transfer;
pub mod trim;
pub mod units;
