//! The document model of score files, as serde reads it: the text's own numbers (f64), names
//! and structure, before posture names are resolved and the score is validated.
//!
//! Unknown fields are refused everywhere (`deny_unknown_fields`), and so are repeated tier
//! names (unknown ones are refused when the score is built), so that a misspelt key is an error instead of a silently ignored line.

use serde::Deserialize;
use serde::de::{self, Deserializer, MapAccess, Visitor};
use std::fmt;
use std::marker::PhantomData;

/// A whole score file.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ScoreDoc {
    /// The gesture tiers, by name; tiers left out are empty.
    #[serde(default)]
    pub tiers: TierDocs,
    /// Fundamental-frequency breakpoints, Hz.
    #[serde(default, deserialize_with = "list_of_tables")]
    pub f0_hz: Vec<BreakpointDoc>,
    /// Lung-pressure breakpoints, Pa.
    #[serde(default, deserialize_with = "list_of_tables")]
    pub lung_pressure_pa: Vec<BreakpointDoc>,
}

impl ScoreDoc {
    /// Reads a document from a JSON object or TOML table (never an array, which serde's derived
    /// structs would also take).
    pub fn from<'de, D: Deserializer<'de>>(d: D) -> Result<ScoreDoc, D::Error> {
        Table::<ScoreDoc>::deserialize(d).map(|t| t.0)
    }
}

/// A `T` that serde may read only from a table (JSON object, TOML table): serde's derived
/// structs also accept arrays of their fields in order, which a score file must not use.
struct Table<T>(T);

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Table<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V<T>(PhantomData<T>);
        impl<'de, T: Deserialize<'de>> Visitor<'de> for V<T> {
            type Value = Table<T>;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a table of named fields")
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Table<T>, A::Error> {
                T::deserialize(de::value::MapAccessDeserializer::new(map)).map(Table)
            }
        }
        d.deserialize_map(V(PhantomData))
    }
}

/// A list of tables of `T`.
fn list_of_tables<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
) -> Result<Vec<T>, D::Error> {
    let tables = Vec::<Table<T>>::deserialize(d)?;
    Ok(tables.into_iter().map(|t| t.0).collect())
}

/// The tiers of a file, in file order: name and gestures. Names are checked when the score is
/// built, so that an unknown one can be located like any other semantic error.
#[derive(Debug, Default)]
pub(crate) struct TierDocs(pub Vec<(String, Vec<GestureDoc>)>);

impl TierDocs {
    /// The gestures of the tier called `name` (none if it is not in the file).
    pub fn get(&self, name: &str) -> &[GestureDoc] {
        self.0
            .iter()
            .find(|(n, _)| n == name)
            .map_or(&[], |(_, g)| g.as_slice())
    }
}

/// One gesture as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct GestureDoc {
    /// Onset, s.
    pub start_s: f64,
    /// Offset, s.
    pub end_s: f64,
    /// A posture name, or a number (cm²) on `velum` and `glottis`.
    pub target: TargetDoc,
    /// Transition time, s.
    pub transition_s: f64,
}

/// One contour breakpoint as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct BreakpointDoc {
    /// Time, s.
    pub t_s: f64,
    /// Value: Hz for `f0_hz`, Pa for `lung_pressure_pa`.
    pub value: f64,
}

/// A gesture's target as written.
#[derive(Debug, PartialEq)]
pub(crate) enum TargetDoc {
    /// A posture name.
    Name(String),
    /// A number, cm².
    Number(f64),
    /// A table of tract-variable values (and `weight`, `damping`), in file order.
    Table(Vec<(String, f64)>),
}

impl<'de> Deserialize<'de> for TargetDoc {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = TargetDoc;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str(
                    "a posture name (a string), on `velum` and `glottis` an area in cm² (a \
                     number), or a table of tract-variable values",
                )
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<TargetDoc, A::Error> {
                let mut entries: Vec<(String, f64)> = Vec::new();
                while let Some(key) = map.next_key::<String>()? {
                    if entries.iter().any(|(k, _)| *k == key) {
                        return Err(de::Error::custom(format!(
                            "{} appears twice in the target",
                            super::quoted(&key)
                        )));
                    }
                    let value: f64 = map.next_value()?;
                    entries.push((key, value));
                }
                Ok(TargetDoc::Table(entries))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<TargetDoc, E> {
                Ok(TargetDoc::Name(v.to_owned()))
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<TargetDoc, E> {
                Ok(TargetDoc::Number(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<TargetDoc, E> {
                Ok(TargetDoc::Number(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<TargetDoc, E> {
                Ok(TargetDoc::Number(v as f64))
            }
        }
        d.deserialize_any(V)
    }
}

impl<'de> Deserialize<'de> for TierDocs {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = TierDocs;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a table of tiers, each a list of gestures")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<TierDocs, A::Error> {
                let mut docs = TierDocs::default();
                // Names seen, for a check that stays linear in the number of tiers.
                let mut seen = std::collections::HashSet::new();
                while let Some(name) = map.next_key::<String>()? {
                    if !seen.insert(name.clone()) {
                        return Err(de::Error::custom(format!(
                            "tier {} appears twice",
                            super::quoted(&name)
                        )));
                    }
                    let gestures = map.next_value_seed(ListOfTables(PhantomData))?;
                    docs.0.push((name, gestures));
                }
                Ok(docs)
            }
        }
        d.deserialize_map(V)
    }
}

/// [`list_of_tables`] as a seed, for map values.
struct ListOfTables<T>(PhantomData<T>);

impl<'de, T: Deserialize<'de>> de::DeserializeSeed<'de> for ListOfTables<T> {
    type Value = Vec<T>;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Vec<T>, D::Error> {
        list_of_tables(d)
    }
}
