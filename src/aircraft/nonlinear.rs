//! The `[nonlinear]` section of an aircraft file (tabular/build-up aerodynamics as data,
//! propulsion, atmosphere, c.g.) and the conversion of a derivative aircraft into a global
//! nonlinear model. Documented in docs/aircraft-format.md, "Nonlinear models".

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;

use super::{Checked, Context, DerivativeAircraft, LoadError};
use crate::aero::buildup::{BoundTable, ForceAxes, Term, VARIABLE_NAMES, Var};
use crate::aero::derivatives::ThrottleEffectiveness;
use crate::aero::{AeroModel, BuildUp, DerivativeAero};
use crate::atmosphere::AirModel;
use crate::dynamics::{Geometry, NonlinearModel, ReferenceState, RigidBody};
use crate::effector::{ControlDef, ControlKind, ControlRole};
use crate::propulsion::{Engine, ThrustModel};
use crate::tables::{Edge, Table, parse_csv_grid};
use crate::units::{Dimension, G0, UnitSystem};

use crate::suggest::did_you_mean;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NonlinearSchema {
    #[serde(default)]
    pub atmosphere: Option<String>,
    #[serde(default)]
    pub gravity: Option<f64>,
    #[serde(default)]
    pub force_axes: Option<String>,
    #[serde(default)]
    pub engine_angular_momentum: f64,
    #[serde(default)]
    pub x_ref_cbar: f64,
    #[serde(default)]
    pub x_cg_cbar: Option<f64>,
    pub controls: BTreeMap<String, NonlinearControlSchema>,
    #[serde(default)]
    pub tables: BTreeMap<String, TableSchema>,
    pub coefficients: BTreeMap<String, Vec<TermSchema>>,
    #[serde(default)]
    pub engines: BTreeMap<String, EngineSchema>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NonlinearControlSchema {
    pub kind: String,
    #[serde(default)]
    pub role: Option<String>,
    #[serde(default)]
    pub min: Option<f64>,
    #[serde(default)]
    pub max: Option<f64>,
    #[serde(default)]
    pub default: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TableSchema {
    pub inputs: Vec<String>,
    #[serde(default)]
    pub edge: Option<String>,
    /// CSV grid beside the aircraft file (rows: first input, columns: second input).
    #[serde(default)]
    pub file: Option<String>,
    /// Use one labelled row of the CSV grid as a 1-D table over the columns.
    #[serde(default)]
    pub row: Option<String>,
    /// Inline breakpoints, one array per input.
    #[serde(default)]
    pub breakpoints: Option<Vec<Vec<f64>>>,
    /// Inline values, row-major (last input fastest).
    #[serde(default)]
    pub values: Option<Vec<f64>>,
    /// Multiply every value (e.g. a unit conversion); default 1.
    #[serde(default)]
    pub scale: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TermSchema {
    #[serde(default)]
    pub gain: Option<f64>,
    #[serde(default)]
    pub factors: Vec<String>,
    #[serde(default)]
    pub tables: Vec<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EngineSchema {
    pub model: String,
    #[serde(default)]
    pub throttle: Option<String>,
    #[serde(default)]
    pub max_thrust: Option<f64>,
    #[serde(default)]
    pub density_exponent: f64,
    #[serde(default)]
    pub speed_exponent: f64,
    #[serde(default)]
    pub reference_altitude: f64,
    #[serde(default)]
    pub reference_speed: Option<f64>,
    #[serde(default)]
    pub table: Option<String>,
    #[serde(default)]
    pub idle: Option<String>,
    #[serde(default)]
    pub mil: Option<String>,
    #[serde(default)]
    pub max: Option<String>,
    #[serde(default)]
    pub position: Option<[f64; 3]>,
    #[serde(default)]
    pub angle_deg: f64,
    #[serde(default = "yes")]
    pub operating: bool,
    #[serde(default)]
    pub time_constant_s: Option<f64>,
}

fn yes() -> bool {
    true
}

const COEFFICIENTS_BODY: [&str; 6] = ["CX", "CY", "CZ", "Cl", "Cm", "Cn"];
const COEFFICIENTS_STABILITY: [&str; 6] = ["CD", "CY", "CL", "Cl", "Cm", "Cn"];

impl Context<'_> {
    fn order_of(&self, path: &[&str], keys: impl Iterator<Item = String>) -> Vec<String> {
        let mut v: Vec<(usize, String)> = keys
            .map(|k| {
                let mut p: Vec<&str> = path.to_vec();
                p.push(&k);
                let pos =
                    super::key_span_of(self.doc.get_ref(), &p).map_or(usize::MAX, |s| s.start);
                (pos, k.clone())
            })
            .collect();
        v.sort();
        v.into_iter().map(|(_, k)| k).collect()
    }

    fn unknown_name(&self, path: &[&str], what: &str, word: &str, valid: &[&str]) -> LoadError {
        let mut diag = super::Diagnostic::at(
            self.path,
            self.text,
            super::span_of(self.doc.get_ref(), path),
            format!("unknown {what} `{word}`"),
        );
        diag = match did_you_mean(word, valid) {
            Some(s) => diag.with_help(format!("did you mean `{s}`?")),
            None => diag.with_help(format!("valid: {}", valid.join(", "))),
        };
        LoadError::Invalid(Box::new(diag))
    }

    /// Build the nonlinear model of a `[nonlinear]` section.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn nonlinear_model(
        &self,
        units: UnitSystem,
        nl: NonlinearSchema,
        mass: Option<&super::schema::MassSchema>,
        geometry: Option<&super::schema::GeometrySchema>,
    ) -> Checked<NonlinearModel> {
        let missing = |table: &str| {
            self.error(
                super::key_span_of(self.doc.get_ref(), &["nonlinear"]),
                format!("a nonlinear model needs a [{table}] table"),
            )
        };
        let m = mass.ok_or_else(|| missing("mass"))?;
        let g = geometry.ok_or_else(|| missing("geometry"))?;
        let gravity = match nl.gravity {
            Some(gv) => units.value_to_si(
                self.positive(&["nonlinear", "gravity"], gv, "gravity")?,
                Dimension::Acceleration,
            ),
            None => G0,
        };
        let (mass_kg, ixx, iyy, izz, ixz) = self.nonlinear_mass(units, m, gravity)?;
        if !mass_kg.is_finite() {
            // A weight over a subnormal gravity: W/g overflows.
            return Err(self.error_at(
                &["nonlinear", "gravity"],
                format!(
                    "the mass W/g with `nonlinear.gravity` = {:e} is beyond the range of \
                     floating-point numbers",
                    nl.gravity.unwrap_or(G0)
                ),
            ));
        }
        let atmosphere = match nl.atmosphere.as_deref() {
            None | Some("ussa1976") => AirModel::Ussa1976,
            Some("stevens-lewis") => AirModel::StevensLewis,
            Some(other) => {
                return Err(self.unknown_name(
                    &["nonlinear", "atmosphere"],
                    "atmosphere",
                    other,
                    &["ussa1976", "stevens-lewis"],
                ));
            }
        };
        let axes = match nl.force_axes.as_deref() {
            None | Some("body") => ForceAxes::Body,
            Some("stability") => ForceAxes::Stability,
            Some(other) => {
                return Err(self.unknown_name(
                    &["nonlinear", "force_axes"],
                    "force axes",
                    other,
                    &["body", "stability"],
                ));
            }
        };
        let len = |v: f64| units.value_to_si(v, Dimension::Length);
        let geometry = Geometry {
            wing_area_m2: units.value_to_si(
                self.positive(&["geometry", "wing_area"], g.wing_area, "wing area")?,
                Dimension::Area,
            ),
            span_m: len(self.positive(&["geometry", "span"], g.span, "span")?),
            chord_m: len(self.positive(&["geometry", "chord"], g.chord, "chord")?),
            x_ref_cbar: self.finite(&["nonlinear", "x_ref_cbar"], nl.x_ref_cbar)?,
            x_cg_cbar: match nl.x_cg_cbar {
                Some(x) => self.finite(&["nonlinear", "x_cg_cbar"], x)?,
                None => nl.x_ref_cbar,
            },
        };

        // Controls, in file order.
        let mut controls = Vec::new();
        let names = self.order_of(&["nonlinear", "controls"], nl.controls.keys().cloned());
        let mut control_specs = nl.controls;
        for name in &names {
            let Some(c) = control_specs.remove(name) else {
                continue;
            };
            let at = |k: &'static str| ["nonlinear", "controls", name.as_str(), k];
            let kind = match c.kind.as_str() {
                "angle" => ControlKind::Angle,
                "fraction" => ControlKind::Fraction,
                other => {
                    return Err(self.unknown_name(
                        &at("kind"),
                        "control kind",
                        other,
                        &["angle", "fraction"],
                    ));
                }
            };
            let role = match c.role.as_deref() {
                None => None,
                Some("thrust") => Some(ControlRole::Thrust),
                Some("pitch") => Some(ControlRole::Pitch),
                Some("roll") => Some(ControlRole::Roll),
                Some("yaw") => Some(ControlRole::Yaw),
                Some(other) => {
                    return Err(self.unknown_name(
                        &at("role"),
                        "control role",
                        other,
                        &["thrust", "pitch", "roll", "yaw"],
                    ));
                }
            };
            let conv = |v: f64| match kind {
                ControlKind::Angle => v.to_radians(),
                _ => v,
            };
            let min = c.min.map(|v| self.finite(&at("min"), v)).transpose()?;
            let max = c.max.map(|v| self.finite(&at("max"), v)).transpose()?;
            if let (Some(lo), Some(hi)) = (min, max)
                && lo >= hi
            {
                return Err(self.error_at(
                    &at("max"),
                    format!("control `{name}`: max ({hi}) must exceed min ({lo})"),
                ));
            }
            controls.push(ControlDef {
                name: name.clone(),
                kind,
                role,
                min: min.map(conv),
                max: max.map(conv),
                default: conv(self.finite(&at("default"), c.default)?),
            });
        }

        // Variables: built-ins plus controls.
        let var_of = |path: &[&str], name: &str| -> Checked<Var> {
            if let Some(v) = Var::builtin(name) {
                return Ok(v);
            }
            for (i, c) in controls.iter().enumerate() {
                match c.kind {
                    ControlKind::Angle => {
                        if name == format!("{}_deg", c.name) {
                            return Ok(Var::Control {
                                index: i,
                                scale: 180.0 / std::f64::consts::PI,
                            });
                        }
                        if name == format!("{}_rad", c.name) {
                            return Ok(Var::Control {
                                index: i,
                                scale: 1.0,
                            });
                        }
                    }
                    _ => {
                        if name == c.name {
                            return Ok(Var::Control {
                                index: i,
                                scale: 1.0,
                            });
                        }
                    }
                }
            }
            let mut valid: Vec<String> = VARIABLE_NAMES.iter().map(|s| s.to_string()).collect();
            for c in &controls {
                match c.kind {
                    ControlKind::Angle => {
                        valid.push(format!("{}_deg", c.name));
                        valid.push(format!("{}_rad", c.name));
                    }
                    _ => valid.push(c.name.clone()),
                }
            }
            let refs: Vec<&str> = valid.iter().map(String::as_str).collect();
            Err(self.unknown_name(path, "variable", name, &refs))
        };

        // Tables.
        let base_dir = Path::new(self.path).parent().map(Path::to_path_buf);
        let mut tables: Vec<BoundTable> = Vec::new();
        let mut table_names: Vec<String> = Vec::new();
        for (name, t) in nl.tables {
            let at = |k: &'static str| ["nonlinear", "tables", name.as_str(), k];
            let edge = match t.edge.as_deref() {
                None => Edge::Error,
                Some(e) => Edge::from_name(e).ok_or_else(|| {
                    self.unknown_name(&at("edge"), "edge policy", e, &["clamp", "linear", "error"])
                })?,
            };
            let inputs = t
                .inputs
                .iter()
                .map(|v| var_of(&at("inputs"), v))
                .collect::<Checked<Vec<Var>>>()?;
            let (breakpoints, mut values) = match (&t.file, &t.breakpoints, &t.values) {
                (Some(file), None, None) => {
                    let full = match &base_dir {
                        Some(d) => d.join(file),
                        None => Path::new(file).to_path_buf(),
                    };
                    let text = std::fs::read_to_string(&full).map_err(|e| {
                        self.error_at(&at("file"), format!("cannot read {}: {e}", full.display()))
                    })?;
                    let grid = parse_csv_grid(&text).map_err(|e| {
                        self.error_at(&at("file"), format!("{}: {e}", full.display()))
                    })?;
                    match &t.row {
                        Some(row) => {
                            let Some(i) = grid.row_labels.iter().position(|l| l == row) else {
                                let labels: Vec<&str> =
                                    grid.row_labels.iter().map(String::as_str).collect();
                                return Err(self.unknown_name(&at("row"), "row", row, &labels));
                            };
                            (vec![grid.columns.clone()], grid.rows[i].clone())
                        }
                        None => {
                            let rows = grid
                                .row_labels
                                .iter()
                                .map(|l| l.parse::<f64>())
                                .collect::<Result<Vec<f64>, _>>()
                                .map_err(|_| {
                                    self.error_at(
                                        &at("file"),
                                        format!(
                                            "{}: row labels must be breakpoints (numbers); \
                                             use `row = \"NAME\"` to pick one named row",
                                            full.display()
                                        ),
                                    )
                                })?;
                            (
                                vec![rows, grid.columns.clone()],
                                grid.rows.iter().flatten().copied().collect(),
                            )
                        }
                    }
                }
                (None, Some(bp), Some(v)) => (bp.clone(), v.clone()),
                _ => {
                    return Err(self.error_at(
                        &["nonlinear", "tables", name.as_str()],
                        format!(
                            "table `{name}`: give either `file` (CSV grid) or both \
                             `breakpoints` and `values`"
                        ),
                    ));
                }
            };
            if let Some(s) = t.scale {
                let s = self.finite(&at("scale"), s)?;
                values.iter_mut().for_each(|v| *v *= s);
            }
            if inputs.len() != breakpoints.len() {
                return Err(self.error_at(
                    &at("inputs"),
                    format!(
                        "table `{name}` has {} dimensions but {} inputs are named",
                        breakpoints.len(),
                        inputs.len()
                    ),
                ));
            }
            let inline = t.values.is_some();
            let table = Table::new(&name, breakpoints, values, edge).map_err(|e| {
                let key = match e {
                    crate::tables::TableError::WrongSize { .. } if inline => "values",
                    crate::tables::TableError::NotIncreasing { .. } if inline => "breakpoints",
                    _ => "",
                };
                let mut path = vec!["nonlinear", "tables", name.as_str()];
                if !key.is_empty() {
                    path.push(key);
                }
                self.error_at(&path, e.to_string())
            })?;
            table_names.push(name.clone());
            tables.push(BoundTable { table, inputs });
        }
        let table_index = |path: &[&str], name: &str| -> Checked<usize> {
            table_names.iter().position(|n| n == name).ok_or_else(|| {
                let refs: Vec<&str> = table_names.iter().map(String::as_str).collect();
                self.unknown_name(path, "table", name, &refs)
            })
        };

        // Coefficients.
        let coeff_names = match axes {
            ForceAxes::Body => COEFFICIENTS_BODY,
            ForceAxes::Stability => COEFFICIENTS_STABILITY,
        };
        let mut coefficients: [Vec<Term>; 6] = Default::default();
        for (name, terms) in &nl.coefficients {
            let path = ["nonlinear", "coefficients", name.as_str()];
            let Some(k) = coeff_names.iter().position(|c| c == name) else {
                return Err(self.unknown_name(&path, "coefficient", name, &coeff_names));
            };
            for t in terms {
                coefficients[k].push(Term {
                    gain: self.finite(&path, t.gain.unwrap_or(1.0))?,
                    factors: t
                        .factors
                        .iter()
                        .map(|f| var_of(&path, f))
                        .collect::<Checked<Vec<_>>>()?,
                    tables: t
                        .tables
                        .iter()
                        .map(|n| table_index(&path, n))
                        .collect::<Checked<Vec<_>>>()?,
                });
            }
        }

        // Engines.
        let mut engines = Vec::new();
        let names = self.order_of(&["nonlinear", "engines"], nl.engines.keys().cloned());
        let mut engine_specs = nl.engines;
        for name in &names {
            let Some(e) = engine_specs.remove(name) else {
                continue;
            };
            let at = |k: &'static str| ["nonlinear", "engines", name.as_str(), k];
            let throttle = match &e.throttle {
                None => None,
                Some(t) => Some(controls.iter().position(|c| &c.name == t).ok_or_else(|| {
                    let refs: Vec<&str> = controls.iter().map(|c| c.name.as_str()).collect();
                    self.unknown_name(&at("throttle"), "control", t, &refs)
                })?),
            };
            let need_table = |k: &'static str, v: &Option<String>| -> Checked<BoundTable> {
                let Some(n) = v else {
                    return Err(self.error_at(
                        &["nonlinear", "engines", name.as_str()],
                        format!("engine `{name}` (model \"{}\") needs `{k}`", e.model),
                    ));
                };
                Ok(tables[table_index(&at(k), n)?].clone())
            };
            let thrust = match e.model.as_str() {
                "law" => {
                    let tmax = e.max_thrust.ok_or_else(|| {
                        self.error_at(
                            &["nonlinear", "engines", name.as_str()],
                            format!("engine `{name}` (model \"law\") needs `max_thrust`"),
                        )
                    })?;
                    let h_ref = units.value_to_si(e.reference_altitude, Dimension::Length);
                    let rho_ref = atmosphere
                        .air(h_ref)
                        .map_err(|err| self.error_at(&at("reference_altitude"), err.to_string()))?;
                    ThrustModel::Law {
                        max_thrust_n: units.value_to_si(
                            self.positive(&at("max_thrust"), tmax, "maximum thrust")?,
                            Dimension::Force,
                        ),
                        density_exponent: self
                            .finite(&at("density_exponent"), e.density_exponent)?,
                        speed_exponent: self.finite(&at("speed_exponent"), e.speed_exponent)?,
                        reference_density_kg_m3: rho_ref.density_kg_m3,
                        reference_speed_m_s: match e.reference_speed {
                            Some(v) => units.value_to_si(
                                self.positive(&at("reference_speed"), v, "reference speed")?,
                                Dimension::Speed,
                            ),
                            None if e.speed_exponent != 0.0 => {
                                return Err(self.error_at(
                                    &["nonlinear", "engines", name.as_str()],
                                    format!(
                                        "engine `{name}`: a speed exponent needs `reference_speed`"
                                    ),
                                ));
                            }
                            None => 1.0,
                        },
                    }
                }
                "table" => {
                    let mut t = need_table("table", &e.table)?;
                    let f = units.to_si(Dimension::Force);
                    t.table.values.iter_mut().for_each(|v| *v *= f);
                    ThrustModel::Table { table: Box::new(t) }
                }
                "stevens-lewis" => {
                    let f = units.to_si(Dimension::Force);
                    let conv = |k: &'static str, v: &Option<String>| -> Checked<BoundTable> {
                        let mut t = need_table(k, v)?;
                        t.table.values.iter_mut().for_each(|v| *v *= f);
                        Ok(t)
                    };
                    ThrustModel::StevensLewis {
                        idle: Box::new(conv("idle", &e.idle)?),
                        mil: Box::new(conv("mil", &e.mil)?),
                        max: Box::new(conv("max", &e.max)?),
                    }
                }
                other => {
                    return Err(self.unknown_name(
                        &at("model"),
                        "engine model",
                        other,
                        &["law", "table", "stevens-lewis"],
                    ));
                }
            };
            let pos = e.position.unwrap_or([0.0; 3]);
            for v in pos {
                self.finite(&at("position"), v)?;
            }
            let angle = self.finite(&at("angle_deg"), e.angle_deg)?;
            if angle.abs() >= 90.0 {
                return Err(self.error_at(
                    &at("angle_deg"),
                    format!("thrust-line angle must be within ±90 deg, got {angle}"),
                ));
            }
            let tau = e
                .time_constant_s
                .map(|t| self.positive(&at("time_constant_s"), t, "time constant"))
                .transpose()?;
            engines.push(Engine {
                name: name.clone(),
                thrust,
                throttle,
                position_m: pos.map(len),
                angle_rad: angle.to_radians(),
                operating: e.operating,
                time_constant_s: tau,
            });
        }
        Ok(NonlinearModel {
            body: RigidBody {
                mass_kg,
                ixx_kg_m2: ixx,
                iyy_kg_m2: iyy,
                izz_kg_m2: izz,
                ixz_kg_m2: ixz,
                gravity_m_s2: gravity,
            },
            geometry,
            atmosphere,
            aero: AeroModel::BuildUp(BuildUp::new(tables, axes, coefficients)),
            engines,
            engine_momentum_kg_m2_s: units.value_to_si(
                self.finite(
                    &["nonlinear", "engine_angular_momentum"],
                    nl.engine_angular_momentum,
                )?,
                Dimension::Inertia,
            ),
            controls,
            reference: None,
            envelope: Default::default(),
        })
    }

    fn nonlinear_mass(
        &self,
        units: UnitSystem,
        m: &super::schema::MassSchema,
        gravity: f64,
    ) -> Checked<(f64, f64, f64, f64, f64)> {
        let mp = self.mass_properties(units, m, gravity)?;
        if m.ixy != 0.0 || m.iyz != 0.0 {
            return Err(self.error_at(
                &["mass", "ixy"],
                "the nonlinear model assumes a plane of symmetry: ixy and iyz must be 0",
            ));
        }
        Ok((
            mp.mass_kg,
            mp.ixx_kg_m2,
            mp.iyy_kg_m2,
            mp.izz_kg_m2,
            mp.ixz_kg_m2,
        ))
    }
}

/// Durham's derivative aircraft as a global nonlinear model about its reference: body axes
/// are the reference stability axes, the aerodynamics are [`DerivativeAero`], the thrust is
/// the thrust-coefficient model of app. B.1/B.3 along the thrust line ε_T, gravity is g₀, and
/// the atmosphere is the 1976 standard scaled to the file's reference density and speed of
/// sound. Controls: the throttle (absolute, its reference setting δ_T,Ref = T_Ref/T_δT) when
/// the file gives C_T_δT or a maximum thrust, otherwise a thrust increment ΔT (N); then the
/// pitch, roll and yaw controls (rad), departures from reference.
pub fn from_derivatives(
    ac: &DerivativeAircraft,
) -> Result<NonlinearModel, crate::atmosphere::AtmosphereError> {
    let r = &ac.reference;
    let atm = crate::atmosphere::ussa1976(r.altitude_m)?;
    let s = ac.geometry.wing_area_m2;
    let qs = r.dynamic_pressure_pa() * s;
    let (ct_ref, ct_v) = ac.thrust_coefficients();
    let mut controls = Vec::new();
    let (thrust_per_throttle_n, ct_dt) = match ac.derivatives.ct_dt {
        Some(ThrottleEffectiveness::MaxThrust(t)) => (t, 0.0),
        Some(ThrottleEffectiveness::Coefficient(c)) => (0.0, c),
        None => (1.0, 0.0),
    };
    let t_dt_ref = thrust_per_throttle_n + qs * ct_dt;
    let t_ref = ct_ref * qs;
    let c = ac.control(ControlRole::Thrust);
    let has_throttle = ac.derivatives.ct_dt.is_some();
    controls.push(ControlDef {
        name: if has_throttle {
            c.name.clone()
        } else {
            "thrust".to_string()
        },
        kind: if has_throttle {
            ControlKind::Fraction
        } else {
            ControlKind::Force
        },
        role: Some(ControlRole::Thrust),
        min: if has_throttle { c.min } else { None },
        max: if has_throttle { c.max } else { None },
        default: if has_throttle { t_ref / t_dt_ref } else { 0.0 },
    });
    let reference_throttle = controls[0].default;
    for role in [ControlRole::Pitch, ControlRole::Roll, ControlRole::Yaw] {
        let c = ac.control(role);
        controls.push(ControlDef {
            name: c.name,
            kind: ControlKind::Angle,
            role: Some(role),
            min: c.min,
            max: c.max,
            default: 0.0,
        });
    }
    let engine = Engine {
        name: "engine".to_string(),
        thrust: ThrustModel::Coefficient {
            ct_ref,
            ct_v,
            reference_speed_m_s: r.airspeed_m_s,
            thrust_per_throttle_n,
            ct_dt,
            wing_area_m2: s,
            reference_throttle,
        },
        throttle: Some(0),
        position_m: [0.0; 3],
        angle_rad: ac.geometry.thrust_angle_rad,
        operating: true,
        time_constant_s: None,
    };
    let mp = &ac.mass;
    Ok(NonlinearModel {
        body: RigidBody {
            mass_kg: mp.mass_kg,
            ixx_kg_m2: mp.ixx_kg_m2,
            iyy_kg_m2: mp.iyy_kg_m2,
            izz_kg_m2: mp.izz_kg_m2,
            ixz_kg_m2: mp.ixz_kg_m2,
            gravity_m_s2: ac.gravity_m_s2,
        },
        geometry: Geometry {
            wing_area_m2: s,
            span_m: ac.geometry.span_m,
            chord_m: ac.geometry.chord_m,
            x_ref_cbar: 0.0,
            x_cg_cbar: 0.0,
        },
        atmosphere: AirModel::ScaledUssa1976 {
            density_factor: r.density_kg_m3 / atm.density_kg_m3,
            speed_of_sound_factor: r.speed_of_sound_m_s / atm.speed_of_sound_m_s,
        },
        aero: AeroModel::Derivatives(DerivativeAero {
            d: ac.derivatives.clone(),
            cl_ref: r.cl,
            cd_ref: r.cd,
            mach_ref: r.mach,
            pitch: Some(1),
            roll: Some(2),
            yaw: Some(3),
        }),
        engines: vec![engine],
        engine_momentum_kg_m2_s: 0.0,
        controls,
        reference: Some(ReferenceState {
            airspeed_m_s: r.airspeed_m_s,
            altitude_m: r.altitude_m,
            gamma_rad: r.gamma_rad,
        }),
        envelope: Default::default(),
    })
}
