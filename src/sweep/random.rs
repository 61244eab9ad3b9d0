//! Reproducible dispersions for Monte Carlo sweeps: the SplitMix64 generator (Steele, Lea &
//! Flood, "Fast splittable pseudorandom number generators", OOPSLA 2014; the constants of
//! Vigna's reference `splitmix64.c`), seeded per row so that a row's draws depend only on
//! the seed and the row's index — not on the thread that computes it, the number of jobs or
//! the shard. Integer arithmetic only up to the uniform doubles; the normal deviates use
//! Box–Muller (`ln`, `sqrt`, `cos` of the platform's math library: IEEE `sqrt` is exact,
//! glibc's `ln` and `cos` are correctly rounded in practice).

use super::SweepError;
use super::axis::file_number;
use crate::units::{Dimension, Quantity, UnitSystem};

/// The SplitMix64 generator: a 64-bit state advanced by the golden-ratio increment and
/// mixed by two xor-shift-multiply rounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SplitMix64 {
    state: u64,
}

/// 2⁶⁴/φ, the state increment.
const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;

impl SplitMix64 {
    /// A generator with this state.
    pub fn new(seed: u64) -> SplitMix64 {
        SplitMix64 { state: seed }
    }

    /// The generator of row `index` of a sweep seeded with `seed`: the seed's stream jumped
    /// to position `index`, its output used as the row's state (so that neighbouring rows
    /// are decorrelated).
    pub fn for_row(seed: u64, index: u64) -> SplitMix64 {
        let mut jump = SplitMix64::new(seed.wrapping_add(index.wrapping_mul(GOLDEN)));
        SplitMix64::new(jump.next_u64())
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(GOLDEN);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform double in [0, 1): the top 53 bits over 2⁵³.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A standard normal deviate (Box–Muller, the cosine branch; two uniforms per draw).
    pub fn next_normal(&mut self) -> f64 {
        let u1 = 1.0 - self.next_f64(); // (0, 1]: ln is finite
        let u2 = self.next_f64();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

/// A distribution of a dispersed quantity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Distribution {
    /// Normal with this mean and standard deviation.
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation.
        sd: f64,
    },
    /// Uniform on [low, high).
    Uniform {
        /// Lower bound.
        low: f64,
        /// Upper bound.
        high: f64,
    },
}

impl Distribution {
    /// One draw.
    pub fn draw(&self, rng: &mut SplitMix64) -> f64 {
        match *self {
            Distribution::Normal { mean, sd } => mean + sd * rng.next_normal(),
            Distribution::Uniform { low, high } => low + (high - low) * rng.next_f64(),
        }
    }
}

/// How a draw changes the file's value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Apply {
    /// The draw is the value (file units).
    Absolute,
    /// The value is the file's times the draw (`normal(1,0.1)*`).
    Factor,
    /// The value is the file's times (1 + draw) (parameters in %: `uniform(-5%,+5%)`).
    Relative,
}

/// One `--vary KEY=DIST`: a numeric key of the aircraft file and its dispersion.
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    /// The dotted file key.
    pub key: String,
    /// The file's value (its nominal).
    pub nominal: f64,
    /// The distribution of the draw.
    pub distribution: Distribution,
    /// How the draw applies.
    pub apply: Apply,
}

impl Vary {
    /// Read `KEY=normal(MEAN,SD)` or `KEY=uniform(LOW,HIGH)`, with a trailing `*` for a
    /// factor on the file's value, or parameters in % for a relative change.
    pub fn parse(text: &str, doc: &toml::Table) -> Result<Vary, SweepError> {
        let bad = |why: &str| SweepError::Vary {
            text: text.to_string(),
            why: why.to_string(),
        };
        let (key, dist) = text
            .split_once('=')
            .ok_or_else(|| bad("expected KEY=normal(MEAN,SD) or KEY=uniform(LOW,HIGH)"))?;
        let key = key.trim();
        let nominal = file_number(doc, key)?;
        let mut dist = dist.trim();
        let factor = dist.ends_with('*');
        if factor {
            dist = dist[..dist.len() - 1].trim_end();
        }
        let (name, args) = dist
            .strip_suffix(')')
            .and_then(|d| d.split_once('('))
            .ok_or_else(|| bad("the distribution is normal(MEAN,SD) or uniform(LOW,HIGH)"))?;
        let params: Vec<&str> = args.split(',').map(str::trim).collect();
        let [a, b] = params.as_slice() else {
            return Err(bad("a distribution has two parameters"));
        };
        let percent = a.ends_with('%') || b.ends_with('%');
        let number = |t: &str| -> Result<f64, SweepError> {
            Quantity::parse(t)
                .and_then(|q| q.to_si(Dimension::Dimensionless, UnitSystem::Si))
                .map_err(|e| bad(&e.to_string()))
        };
        let (a, b) = (number(a)?, number(b)?);
        let distribution = match name.trim() {
            "normal" if b >= 0.0 => Distribution::Normal { mean: a, sd: b },
            "normal" => return Err(bad("the standard deviation must not be negative")),
            "uniform" if b >= a => Distribution::Uniform { low: a, high: b },
            "uniform" => return Err(bad("uniform(LOW,HIGH) needs HIGH ≥ LOW")),
            _ => {
                return Err(bad(
                    "the distributions are normal(MEAN,SD) and uniform(LOW,HIGH)",
                ));
            }
        };
        let apply = match (factor, percent) {
            (true, true) => return Err(bad("give a factor (`*`) or percentages, not both")),
            (true, false) => Apply::Factor,
            (false, true) => Apply::Relative,
            (false, false) => Apply::Absolute,
        };
        Ok(Vary {
            key: key.to_string(),
            nominal,
            distribution,
            apply,
        })
    }

    /// The file value of one draw.
    pub fn sample(&self, rng: &mut SplitMix64) -> f64 {
        let x = self.distribution.draw(rng);
        match self.apply {
            Apply::Absolute => x,
            Apply::Factor => self.nominal * x,
            Apply::Relative => self.nominal * (1.0 + x),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix64_matches_the_reference_outputs() {
        // Vigna's splitmix64.c seeded with 1234567: its first five outputs, as published
        // with the reference implementation (a Python transcription prints the same).
        let mut g = SplitMix64::new(1234567);
        let expected = [
            6457827717110365317u64,
            3203168211198807973,
            9817491932198370423,
            4593380528125082431,
            16408922859458223821,
        ];
        for e in expected {
            assert_eq!(g.next_u64(), e);
        }
    }

    #[test]
    fn uniform_and_normal_moments() {
        let mut g = SplitMix64::for_row(42, 7);
        let n = 200_000;
        let (mut s, mut s2, mut u) = (0.0, 0.0, 0.0);
        for _ in 0..n {
            let x = g.next_normal();
            s += x;
            s2 += x * x;
            u += g.next_f64();
        }
        let nf = n as f64;
        // Standard errors: mean 1/sqrt(n) = 0.0022, variance sqrt(2/n) = 0.0032, uniform
        // mean 0.29/sqrt(n) = 0.00065; five of them.
        assert!((s / nf).abs() < 0.011);
        assert!((s2 / nf - 1.0).abs() < 0.016);
        assert!((u / nf - 0.5).abs() < 0.0033);
    }
}
