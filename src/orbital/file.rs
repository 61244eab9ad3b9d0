//! The `[orbital]` table of an aircraft file (docs/aircraft-format.md): the vehicle data of
//! the paper's appendix B, in the file's unit system, validated with located diagnostics
//! (`file:line:column`) like every other input error.

use crate::choice::Choice;
use toml::{Table, Value};

use super::{DEFAULT_EARTH_RADIUS_M, DEFAULT_SURFACE_GRAVITY_M_S2, ThrustLaw, Vehicle};
use crate::atmosphere::AtmosphereModel;
use crate::units::{Dimension, UnitSystem};

/// Why an orbital vehicle could not be read: the aircraft file's error, located.
pub type FileError = crate::aircraft::LoadError;

/// Keys of `[orbital]`.
const KEYS: [&str; 17] = [
    "wing_loading",
    "mass_per_area",
    "mass",
    "reference_area",
    "length",
    "radius_of_gyration",
    "inertia_ratio",
    "CL0",
    "CD0",
    "CL_alpha",
    "CD_alpha",
    "Cm_alpha",
    "Cm_q",
    "atmosphere",
    "earth_radius",
    "surface_gravity",
    "thrust",
];
/// Keys of `[orbital.thrust]`.
const THRUST_KEYS: [&str; 6] = [
    "law",
    "speed_exponent",
    "density_exponent",
    "x_u",
    "x_r",
    "alpha_derivative",
];
/// Top-level keys this reader understands; other top-level tables are left to `aircraft`.
const TOP_KEYS: [&str; 4] = ["name", "description", "source", "units"];

/// Read and validate the `[orbital]` vehicle of an aircraft file.
pub fn load(path: &std::path::Path) -> Result<Vehicle, FileError> {
    let text = crate::aircraft::read_text(path)?;
    parse(&path.display().to_string(), &text)
}

struct Ctx<'a> {
    path: &'a str,
    text: &'a str,
}

impl Ctx<'_> {
    fn err(&self, key_path: &[&str], message: impl Into<String>) -> FileError {
        crate::aircraft::error_at(self.path, self.text, key_path, message)
    }
}

/// Closest key by edit distance (for "did you mean").
fn suggest<'k>(word: &str, keys: &[&'k str]) -> Option<&'k str> {
    fn distance(a: &str, b: &str) -> usize {
        let a: Vec<char> = a.to_lowercase().chars().collect();
        let b: Vec<char> = b.to_lowercase().chars().collect();
        let mut row: Vec<usize> = (0..=b.len()).collect();
        for i in 1..=a.len() {
            let mut prev = row[0];
            row[0] = i;
            for j in 1..=b.len() {
                let cur = row[j];
                let cost = usize::from(a[i - 1] != b[j - 1]);
                row[j] = (row[j] + 1).min(row[j - 1] + 1).min(prev + cost);
                prev = cur;
            }
        }
        row[b.len()]
    }
    keys.iter()
        .map(|k| (distance(word, k), *k))
        .filter(|(d, k)| *d <= 2.max(k.len() / 3))
        .min()
        .map(|(_, k)| k)
}

/// Parse aircraft-file text; `path` is used in messages only.
pub fn parse(path: &str, text: &str) -> Result<Vehicle, FileError> {
    let ctx = Ctx { path, text };
    let doc: Table = crate::aircraft::parse_table(path, text)?;
    let name = match doc.get("name") {
        Some(Value::String(s)) => s.clone(),
        Some(_) => return Err(ctx.err(&["name"], "`name` must be a string")),
        None => return Err(ctx.err(&[], "missing key `name` at the top level")),
    };
    let source = match doc.get("source") {
        Some(Value::String(s)) => Some(s.clone()),
        Some(_) => return Err(ctx.err(&["source"], "`source` must be a string")),
        None => None,
    };
    let units = match doc.get("units") {
        Some(Value::String(s)) if s == "si" => UnitSystem::Si,
        Some(Value::String(s)) if s == "imperial" => UnitSystem::Imperial,
        Some(_) => {
            return Err(ctx
                .err(&["units"], "`units` must be \"si\" or \"imperial\"")
                .with_help_if_invalid("units = \"si\""));
        }
        None => return Err(ctx.err(&[], "missing key `units` at the top level")),
    };
    let _ = TOP_KEYS;
    let orbital = match doc.get("orbital") {
        Some(Value::Table(t)) => t,
        Some(_) => return Err(ctx.err(&["orbital"], "`orbital` must be a table")),
        None => {
            return Err(ctx.err(
                &[],
                "this file has no [orbital] table: `phugoid orbital` needs the vehicle data of \
                 docs/aircraft-format.md (see aircraft/etkin-vehicle.toml)",
            ));
        }
    };
    for key in orbital.keys() {
        if !KEYS.contains(&key.as_str()) {
            let e = ctx.err(
                &["orbital", key],
                format!("unknown key `{key}` in [orbital]"),
            );
            return Err(match suggest(key, &KEYS) {
                Some(s) => e.with_help_if_invalid(&format!("did you mean `{s}`?")),
                None => e.with_help_if_invalid(&format!("valid keys: {}", KEYS.join(", "))),
            });
        }
    }
    let number = |key: &str| -> Result<Option<f64>, FileError> {
        match orbital.get(key) {
            None => Ok(None),
            Some(Value::Float(x)) if x.is_finite() => Ok(Some(*x)),
            Some(Value::Integer(i)) => Ok(Some(*i as f64)),
            Some(_) => Err(ctx.err(
                &["orbital", key],
                format!("`{key}` must be a finite number"),
            )),
        }
    };
    let required = |key: &str, what: &str| -> Result<f64, FileError> {
        number(key)?.ok_or_else(|| {
            ctx.err(
                &["orbital"],
                format!("missing key `{key}` ({what}) in [orbital]"),
            )
        })
    };
    let positive = |key: &str, x: f64| -> Result<f64, FileError> {
        if x > 0.0 {
            Ok(x)
        } else {
            Err(ctx.err(
                &["orbital", key],
                format!("`{key}` must be positive, got {x}"),
            ))
        }
    };
    let si = |x: f64, dim: Dimension| units.value_to_si(x, dim);

    // Mass per reference area, from one of three forms.
    let given: Vec<&str> = ["wing_loading", "mass_per_area", "mass"]
        .into_iter()
        .filter(|k| orbital.contains_key(*k))
        .collect();
    let mass_per_area = match given[..] {
        ["wing_loading"] => {
            let w = positive("wing_loading", required("wing_loading", "")?)?;
            // Weight per area at sea level over g_s: (N/m²)/(m/s²) = kg/m².
            let pressure = si(w, Dimension::Force) / si(1.0, Dimension::Area);
            pressure / crate::units::G0
        }
        ["mass_per_area"] => {
            let m = positive("mass_per_area", required("mass_per_area", "")?)?;
            si(m, Dimension::Mass) / si(1.0, Dimension::Area)
        }
        ["mass"] => {
            let m = positive("mass", required("mass", "")?)?;
            let s = positive(
                "reference_area",
                required("reference_area", "reference area S, with `mass`")?,
            )?;
            si(m, Dimension::Mass) / si(s, Dimension::Area)
        }
        [] => {
            return Err(ctx.err(
                &["orbital"],
                "[orbital] needs the mass per area: `wing_loading` (W/S at sea level), \
                 `mass_per_area` (m/S), or `mass` with `reference_area`",
            ));
        }
        [_] => return Err(ctx.err(&["orbital"], "unreachable mass form")),
        [_, second, ..] => {
            return Err(ctx.err(
                &["orbital", second],
                "give only one of `wing_loading`, `mass_per_area`, `mass`",
            ));
        }
    };
    if orbital.contains_key("reference_area") && !given.contains(&"mass") {
        return Err(ctx.err(
            &["orbital", "reference_area"],
            "`reference_area` is used only with `mass`",
        ));
    }
    let length = si(
        positive("length", required("length", "characteristic length L")?)?,
        Dimension::Length,
    );
    let k_y = si(
        positive(
            "radius_of_gyration",
            required("radius_of_gyration", "pitch radius of gyration k_y")?,
        )?,
        Dimension::Length,
    );
    let k0 = required("inertia_ratio", "k0 = (A - C)/B")?;
    if !(-1.0..=1.0).contains(&k0) {
        return Err(ctx.err(
            &["orbital", "inertia_ratio"],
            format!(
                "`inertia_ratio` (A - C)/B must be between -1 and 1 for a rigid body, got {k0}"
            ),
        ));
    }
    let cd0 = positive("CD0", required("CD0", "drag coefficient at alpha = 0")?)?;
    let cl0 = required("CL0", "lift coefficient at alpha = 0")?;
    let cl_alpha = required("CL_alpha", "lift-curve slope, 1/rad")?;
    let cd_alpha = number("CD_alpha")?.unwrap_or(0.0);
    let cm_alpha = required("Cm_alpha", "1/rad")?;
    let cm_q = required("Cm_q", "per unit q L/(2 u0)")?;
    let earth_radius = match number("earth_radius")? {
        Some(r) => si(positive("earth_radius", r)?, Dimension::Length),
        None => DEFAULT_EARTH_RADIUS_M,
    };
    let surface_gravity = match number("surface_gravity")? {
        Some(g) => si(positive("surface_gravity", g)?, Dimension::Acceleration),
        None => DEFAULT_SURFACE_GRAVITY_M_S2,
    };
    let atmosphere = match orbital.get("atmosphere") {
        None => AtmosphereModel::Ussa1976,
        Some(Value::String(s)) => AtmosphereModel::from_name(s).ok_or_else(|| {
            ctx.err(
                &["orbital", "atmosphere"],
                format!(
                    "unknown atmosphere {s:?}: use \"ussa1976\", \"ussa1962\" or \"ussa1962-refit\""
                ),
            )
        })?,
        Some(_) => return Err(ctx.err(&["orbital", "atmosphere"], "`atmosphere` must be a string")),
    };
    let thrust = match orbital.get("thrust") {
        None => None,
        Some(Value::Table(t)) => Some(thrust_law(&ctx, t)?),
        Some(_) => return Err(ctx.err(&["orbital", "thrust"], "`thrust` must be a table")),
    };
    Ok(Vehicle {
        name,
        source,
        mass_per_area_kg_m2: mass_per_area,
        length_m: length,
        radius_of_gyration_m: k_y,
        inertia_ratio: k0,
        cl0,
        cd0,
        cl_alpha,
        cd_alpha,
        cm_alpha,
        cm_q_hat: cm_q,
        earth_radius_m: earth_radius,
        surface_gravity_m_s2: surface_gravity,
        atmosphere,
        thrust,
    })
}

fn thrust_law(ctx: &Ctx<'_>, t: &Table) -> Result<ThrustLaw, FileError> {
    for key in t.keys() {
        if !THRUST_KEYS.contains(&key.as_str()) {
            let e = ctx.err(
                &["orbital", "thrust", key],
                format!("unknown key `{key}` in [orbital.thrust]"),
            );
            return Err(match suggest(key, &THRUST_KEYS) {
                Some(s) => e.with_help_if_invalid(&format!("did you mean `{s}`?")),
                None => e.with_help_if_invalid(&format!("valid keys: {}", THRUST_KEYS.join(", "))),
            });
        }
    }
    let number = |key: &str| -> Result<Option<f64>, FileError> {
        match t.get(key) {
            None => Ok(None),
            Some(Value::Float(x)) if x.is_finite() => Ok(Some(*x)),
            Some(Value::Integer(i)) => Ok(Some(*i as f64)),
            Some(_) => Err(ctx.err(
                &["orbital", "thrust", key],
                format!("`{key}` must be a finite number"),
            )),
        }
    };
    let forms = [
        t.contains_key("law"),
        t.contains_key("speed_exponent") || t.contains_key("density_exponent"),
        t.contains_key("x_u") || t.contains_key("x_r"),
    ];
    if forms.iter().filter(|f| **f).count() != 1 {
        return Err(ctx.err(
            &["orbital", "thrust"],
            "[orbital.thrust] needs exactly one of: `law`, the exponents `speed_exponent`/`density_exponent`, or the slopes `x_u` and `x_r`",
        ));
    }
    let mut law = if forms[0] {
        match t.get("law") {
            Some(Value::String(s)) if s == "rocket" => ThrustLaw::ROCKET,
            Some(Value::String(s)) if s == "turbojet" => ThrustLaw::TURBOJET,
            _ => {
                return Err(ctx.err(
                    &["orbital", "thrust", "law"],
                    "`law` must be \"rocket\" (constant thrust) or \"turbojet\" (thrust proportional to density)",
                ));
            }
        }
    } else if forms[1] {
        ThrustLaw::power_law(
            number("speed_exponent")?.unwrap_or(0.0),
            number("density_exponent")?.unwrap_or(0.0),
        )
    } else {
        let get = |k: &str| {
            number(k)?.ok_or_else(|| {
                ctx.err(
                    &["orbital", "thrust"],
                    format!("missing key `{k}` in [orbital.thrust]"),
                )
            })
        };
        ThrustLaw {
            x_u: get("x_u")?,
            x_r: get("x_r")?,
            thrust_alpha: 0.0,
        }
    };
    law.thrust_alpha = number("alpha_derivative")?.unwrap_or(0.0);
    Ok(law)
}

trait WithHelp {
    fn with_help_if_invalid(self, help: &str) -> Self;
}

impl WithHelp for FileError {
    fn with_help_if_invalid(self, help: &str) -> Self {
        match self {
            FileError::Invalid(d) => FileError::Invalid(Box::new(d.with_help(help))),
            other => other,
        }
    }
}
