//! Fixed-length number arrays in files (`xyz`, `wpr`, `home`, `joints`, …) read so that
//! a wrong length is a data error naming the field: `targets[3].xyz: invalid length 4,
//! expected an array of 3 numbers`. serde's own arrays stop after the N-th element and
//! leave the JSON reader to fail on the rest with "trailing characters", which carries
//! no field path.
//!
//! Use with `#[serde(deserialize_with = "crate::fixed_array::exact")]` on a `[f64; N]`
//! field, or `exact_opt` (with `#[serde(default)]`) on an `Option<[f64; N]>`.

use serde::de::{Error, IgnoredAny, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer};
use std::fmt;

struct Exact<const N: usize>;

impl<'de, const N: usize> Visitor<'de> for Exact<N> {
    type Value = [f64; N];

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "an array of {N} numbers")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<[f64; N], A::Error> {
        let mut out = [0.0; N];
        for (i, slot) in out.iter_mut().enumerate() {
            *slot = seq.next_element()?.ok_or_else(|| A::Error::invalid_length(i, &self))?;
        }
        // Count what is left, so the message says how many there were.
        let mut n = N;
        while seq.next_element::<IgnoredAny>()?.is_some() {
            n += 1;
        }
        if n > N {
            return Err(A::Error::invalid_length(n, &self));
        }
        Ok(out)
    }
}

/// Reads exactly `N` numbers.
pub fn exact<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<[f64; N], D::Error> {
    d.deserialize_seq(Exact::<N>)
}

/// Reads `null` or exactly `N` numbers.
pub fn exact_opt<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<Option<[f64; N]>, D::Error> {
    #[derive(Deserialize)]
    struct Wrap<const M: usize>(#[serde(deserialize_with = "exact")] [f64; M]);
    Ok(Option::<Wrap<N>>::deserialize(d)?.map(|w| w.0))
}

#[cfg(test)]
mod tests {
    #[derive(serde::Deserialize, Debug)]
    struct Doc {
        #[serde(deserialize_with = "super::exact")]
        xyz: [f64; 3],
        #[serde(default, deserialize_with = "super::exact_opt")]
        home: Option<[f64; 6]>,
    }

    fn read(text: &str) -> Result<Doc, String> {
        let de = &mut serde_json::Deserializer::from_str(text);
        serde_path_to_error::deserialize(de).map_err(|e| format!("{}: {}", e.path(), e.inner()))
    }

    #[test]
    fn a_wrong_length_names_the_field_and_both_counts() {
        assert_eq!(read(r#"{"xyz": [1, 2, 3]}"#).unwrap().xyz, [1.0, 2.0, 3.0]);
        let e = read(r#"{"xyz": [1, 2, 3, 4]}"#).unwrap_err();
        assert!(e.starts_with("xyz: invalid length 4, expected an array of 3 numbers"), "{e}");
        let e = read(r#"{"xyz": [1, 2]}"#).unwrap_err();
        assert!(e.starts_with("xyz: invalid length 2"), "{e}");
        let e = read(r#"{"xyz": [1, 2, 3], "home": [0, 0, 0, 0, 0, 0, 0]}"#).unwrap_err();
        assert!(e.starts_with("home: invalid length 7, expected an array of 6 numbers"), "{e}");
        assert_eq!(read(r#"{"xyz": [1, 2, 3]}"#).unwrap().home, None);
        assert_eq!(read(r#"{"xyz": [1, 2, 3], "home": null}"#).unwrap().home, None);
    }
}
