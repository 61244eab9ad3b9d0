//! The linearization of Durham's derivative model (ch. 8, app. A/B): dimensional and
//! non-dimensional state-space models, and their axis, state and unit transformations.

mod derivative_model;
mod derivative_table;
mod transform;

pub use derivative_model::{
    DimensionalDerivatives, LinearModels, LinearizeError, dimensional_derivatives, linearize,
    nondimensional_models,
};
pub use derivative_table::{
    DerivativeEntry, DerivativeUnit, Divisor, MassParameters, derivative_table, mass_parameters,
};
pub use transform::{
    StateSet, body_to_stability_axes, convert_units, nondimensionalize, to_alpha_beta_states,
    to_body_axes, without_ignorable_states,
};

crate::choice::choice! {
    /// Which form of Durham's linear equations to produce.
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    pub enum Form {
        /// Dimensional equations 8.11–8.12 (time in seconds).
        Dimensional = "dimensional",
        /// Non-dimensional equations 8.13–8.14 (time t̂ = t/(c̄/2V)); stability axes only.
        Nondimensional = "nondimensional",
    }
}
