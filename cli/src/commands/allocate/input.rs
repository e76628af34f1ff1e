//! The batch file of `agon allocate`, parsed into typed cases (no JSON value tree):
//! `{"tmin": .., "tmax": .., "cases": [{"q": [x, y], "force": [fx, fy]}, ..]}`.

use std::fmt;

use serde::de::{self, DeserializeSeed, Deserializer, SeqAccess, Visitor};
use serde::Deserialize;

/// One case of a batch file.
#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a case {\"q\": [x, y], \"force\": [fx, fy]}"
)]
pub(super) struct Case {
    #[serde(deserialize_with = "de_q")]
    pub(super) q: [f64; 2],
    #[serde(deserialize_with = "de_force")]
    pub(super) force: [f64; 2],
}

/// A batch file.
#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a batch {\"tmin\": .., \"tmax\": .., \"cases\": [{\"q\": [x, y], \"force\": [fx, fy]}, ..]}"
)]
pub(super) struct Batch {
    #[serde(default, deserialize_with = "de_tmin")]
    pub(super) tmin: Option<f64>,
    #[serde(default, deserialize_with = "de_tmax")]
    pub(super) tmax: Option<f64>,
    #[serde(deserialize_with = "de_cases")]
    pub(super) cases: Vec<Case>,
}

/// One number of a named key (the key goes into serde's "expected ..." text,
/// which `JsonFile::parse` prints with the line).
struct NumSeed(&'static str);

impl<'de> DeserializeSeed<'de> for NumSeed {
    type Value = f64;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<f64, D::Error> {
        d.deserialize_f64(self)
    }
}

impl Visitor<'_> for NumSeed {
    type Value = f64;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(self.0)
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<f64, E> {
        Ok(v)
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<f64, E> {
        Ok(v as f64)
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<f64, E> {
        Ok(v as f64)
    }
}

/// `[a, b]` of a named key: exactly two numbers.
struct PairVisitor(&'static str, &'static str);

impl<'de> Visitor<'de> for PairVisitor {
    type Value = [f64; 2];
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(self.0)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<[f64; 2], A::Error> {
        let mut v = [0.0; 2];
        let mut n = 0;
        while let Some(x) = seq.next_element_seed(NumSeed(self.1))? {
            if let Some(slot) = v.get_mut(n) {
                *slot = x;
            }
            n += 1;
        }
        if n != 2 {
            return Err(de::Error::invalid_length(n, &self));
        }
        Ok(v)
    }
}

fn de_q<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
    d.deserialize_seq(PairVisitor(
        "\"q\": [x, y], two numbers (m)",
        "a number (m) in \"q\": [x, y]",
    ))
}

fn de_force<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
    d.deserialize_seq(PairVisitor(
        "\"force\": [fx, fy], two numbers (N)",
        "a number (N) in \"force\": [fx, fy]",
    ))
}

fn de_tmin<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    NumSeed("\"tmin\": a torque (N m)").deserialize(d).map(Some)
}

fn de_tmax<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    NumSeed("\"tmax\": a torque (N m)").deserialize(d).map(Some)
}

struct CasesVisitor;

impl<'de> Visitor<'de> for CasesVisitor {
    type Value = Vec<Case>;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("\"cases\": [{\"q\": [x, y], \"force\": [fx, fy]}, ..]")
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<Case>, A::Error> {
        let mut v = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(1 << 20));
        while let Some(c) = seq.next_element()? {
            v.push(c);
        }
        Ok(v)
    }
}

fn de_cases<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Case>, D::Error> {
    d.deserialize_seq(CasesVisitor)
}
