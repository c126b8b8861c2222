//! Tables only where tables belong.
//!
//! A struct derived with serde also accepts a sequence and binds its values to the fields by position, so
//! `inertia = [["engine", 9000.0, 730.0]]` would read as a valid `[[inertia]]` with exit 0. Every table-valued
//! key of the file formats is read through [`table`], [`tables`] or [`optional_table`], which accept a TOML
//! table only. They hand the table's own map to the struct, so the key path and the line number of an error
//! inside it are kept.

use serde::de::{Deserialize, Deserializer, MapAccess, Visitor, value::MapAccessDeserializer};
use std::marker::PhantomData;

/// A `T` read from a table (never from an array).
struct Table<T>(T);

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Table<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V<T>(PhantomData<T>);
        impl<'de, T: Deserialize<'de>> Visitor<'de> for V<T> {
            type Value = Table<T>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a table (`[section]`, `[[section]]` or `{ key = value, … }`), not an array")
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Self::Value, A::Error> {
                T::deserialize(MapAccessDeserializer::new(map)).map(Table)
            }
        }
        d.deserialize_map(V(PhantomData))
    }
}

/// A required table-valued key.
pub(crate) fn table<'de, D: Deserializer<'de>, T: Deserialize<'de>>(d: D) -> Result<T, D::Error> {
    Table::<T>::deserialize(d).map(|t| t.0)
}

/// An optional table-valued key (use with `#[serde(default)]`).
pub(crate) fn optional_table<'de, D: Deserializer<'de>, T: Deserialize<'de>>(d: D) -> Result<Option<T>, D::Error> {
    Table::<T>::deserialize(d).map(|t| Some(t.0))
}

/// An array of tables (`[[key]]`); use with `#[serde(default)]` when it may be absent.
pub(crate) fn tables<'de, D: Deserializer<'de>, T: Deserialize<'de>>(d: D) -> Result<Vec<T>, D::Error> {
    Vec::<Table<T>>::deserialize(d).map(|v| v.into_iter().map(|t| t.0).collect())
}
