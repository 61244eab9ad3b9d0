//! Statistics of a Monte Carlo sweep, and the fingerprint that ties shards to their sweep.

/// The `p`-quantile (0 ≤ p ≤ 1) of sorted values by linear interpolation between order
/// statistics (Hyndman & Fan type 7, the default of numpy and R): h = (n − 1) p,
/// x⌊h⌋ + (h − ⌊h⌋)(x⌊h⌋+1 − x⌊h⌋). `None` for no values.
pub fn quantile(sorted: &[f64], p: f64) -> Option<f64> {
    let n = sorted.len();
    if n == 0 {
        return None;
    }
    let h = (n - 1) as f64 * p.clamp(0.0, 1.0);
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(n - 1);
    Some(sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo]))
}

/// 64-bit FNV-1a hash of the parts (each followed by a 0 byte), as 16 hex digits: the
/// identity of a sweep definition, so that shards of different sweeps are not merged.
pub fn fingerprint(parts: &[&str]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for p in parts {
        for &b in p.as_bytes().iter().chain(std::iter::once(&0u8)) {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    format!("{h:016x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_match_numpy() {
        // Type 7 by hand (numpy.quantile's default) for [1, 2, 4, 8, 16] at 0, 0.1, 0.25, 0.5, 0.9, 1:
        // 1, 1.4, 2, 4, 12.8, 16.
        let x = [1.0, 2.0, 4.0, 8.0, 16.0];
        let q: Vec<f64> = [0.0, 0.1, 0.25, 0.5, 0.9, 1.0]
            .iter()
            .map(|&p| quantile(&x, p).unwrap())
            .collect();
        let expected = [1.0, 1.4, 2.0, 4.0, 12.8, 16.0];
        for (a, b) in q.iter().zip(expected) {
            assert!((a - b).abs() < 1e-12, "{a} {b}");
        }
        assert_eq!(quantile(&[], 0.5), None);
    }

    #[test]
    fn fnv1a_of_the_empty_string_and_a_word() {
        // FNV-1a 64 test vectors (Fowler, Noll & Vo): "" → cbf29ce484222325,
        // "a" → af63dc4c8601ec8c; our parts end in a 0 byte, so "a" is "a\0".
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for &b in b"a" {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
        assert_eq!(h, 0xaf63_dc4c_8601_ec8c);
        assert_ne!(fingerprint(&["a", "b"]), fingerprint(&["ab"]));
    }
}
