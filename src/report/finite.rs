//! The last check before output: no non-finite number reaches a table, a JSON document or a CSV file.
//!
//! serde_json writes NaN and ±inf as `null`, so a non-finite value would pass unseen. [`first_non_finite`]
//! walks a result through serde, the same path the JSON takes, and names the first offending field.

use serde::ser::{self, Serialize};

/// The JSON path (e.g. `modes[3].frequency_hz`) of the first NaN or ±inf in `value`, if any.
///
/// Input: any serialisable result.
/// Output: `None` when every floating-point number in it is finite.
///
/// # Examples
/// ```
/// # use torvib::report::finite::first_non_finite;
/// #[derive(serde::Serialize)]
/// struct Point { x: f64, y: Vec<f64> }
/// assert_eq!(first_non_finite(&Point { x: 1.0, y: vec![2.0, f64::NAN] }), Some("y[1]".to_string()));
/// assert_eq!(first_non_finite(&Point { x: 1.0, y: vec![] }), None);
/// ```
pub fn first_non_finite<T: Serialize + ?Sized>(value: &T) -> Option<String> {
    let mut path = Vec::new();
    match value.serialize(Checker { path: &mut path }) {
        Err(Stop::NonFinite(p)) => Some(p),
        _ => None,
    }
}

/// One step of a path: a field or variant name, a map key, or a position. Names and positions are kept as they
/// come (no allocation: a result of 10⁷ numbers is walked in a fraction of the time its JSON takes to write);
/// the path is spelled out only when a non-finite number is found.
enum Segment {
    Name(&'static str),
    Key(String),
    Index(usize),
}

#[derive(Debug)]
enum Stop {
    NonFinite(String),
    /// The value's own serialisation failed; the real serialiser will report that.
    Other,
}

impl std::fmt::Display for Stop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Stop::NonFinite(p) => write!(f, "non-finite number at `{p}`"),
            Stop::Other => f.write_str("serialisation failed"),
        }
    }
}

impl std::error::Error for Stop {}

impl ser::Error for Stop {
    fn custom<T: std::fmt::Display>(_: T) -> Self {
        Stop::Other
    }
}

fn joined(path: &[Segment]) -> String {
    let mut s = String::new();
    for p in path {
        match p {
            Segment::Index(i) => s += &format!("[{i}]"),
            Segment::Name(name) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(name);
            }
            Segment::Key(key) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(key);
            }
        }
    }
    if s.is_empty() { "(document)".into() } else { s }
}

struct Checker<'a> {
    path: &'a mut Vec<Segment>,
}

impl Checker<'_> {
    fn float(self, finite: bool) -> Result<(), Stop> {
        if finite { Ok(()) } else { Err(Stop::NonFinite(joined(self.path))) }
    }
}

/// A sequence, map or struct being walked; `index` counts the elements.
struct Compound<'a> {
    path: &'a mut Vec<Segment>,
    index: usize,
}

impl Compound<'_> {
    fn child<T: Serialize + ?Sized>(&mut self, segment: Segment, value: &T) -> Result<(), Stop> {
        self.path.push(segment);
        let r = value.serialize(Checker { path: self.path });
        self.path.pop();
        r
    }

    fn element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Stop> {
        let i = self.index;
        self.index += 1;
        self.child(Segment::Index(i), value)
    }
}

macro_rules! plain {
    ($($f:ident: $t:ty),*) => {$(fn $f(self, _: $t) -> Result<(), Stop> { Ok(()) })*};
}

impl<'a> ser::Serializer for Checker<'a> {
    type Ok = ();
    type Error = Stop;
    type SerializeSeq = Compound<'a>;
    type SerializeTuple = Compound<'a>;
    type SerializeTupleStruct = Compound<'a>;
    type SerializeTupleVariant = Compound<'a>;
    type SerializeMap = Compound<'a>;
    type SerializeStruct = Compound<'a>;
    type SerializeStructVariant = Compound<'a>;

    plain!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32, serialize_i64: i64,
        serialize_u8: u8, serialize_u16: u16, serialize_u32: u32, serialize_u64: u64, serialize_char: char,
        serialize_str: &str, serialize_bytes: &[u8], serialize_unit_struct: &'static str);

    fn serialize_f32(self, v: f32) -> Result<(), Stop> {
        self.float(v.is_finite())
    }
    fn serialize_f64(self, v: f64) -> Result<(), Stop> {
        self.float(v.is_finite())
    }
    fn serialize_none(self) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, v: &T) -> Result<(), Stop> {
        v.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(self, _: &'static str, v: &T) -> Result<(), Stop> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        v: &T,
    ) -> Result<(), Stop> {
        Compound { path: self.path, index: 0 }.child(Segment::Name(variant), v)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Compound<'a>, Stop> {
        Ok(Compound { path: self.path, index: 0 })
    }
    fn serialize_tuple(self, _: usize) -> Result<Compound<'a>, Stop> {
        Ok(Compound { path: self.path, index: 0 })
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, Stop> {
        Ok(Compound { path: self.path, index: 0 })
    }
    fn serialize_tuple_variant(self, _: &'static str, _: u32, v: &'static str, _: usize) -> Result<Compound<'a>, Stop> {
        self.path.push(Segment::Name(v));
        Ok(Compound { path: self.path, index: 0 })
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Compound<'a>, Stop> {
        Ok(Compound { path: self.path, index: 0 })
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, Stop> {
        Ok(Compound { path: self.path, index: 0 })
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        v: &'static str,
        _: usize,
    ) -> Result<Compound<'a>, Stop> {
        self.path.push(Segment::Name(v));
        Ok(Compound { path: self.path, index: 0 })
    }
}

/// The positional containers: each element is the next index; a variant's container also leaves its variant name.
macro_rules! positional {
    ($trait:ident, $method:ident, $leaves_variant:expr) => {
        impl ser::$trait for Compound<'_> {
            type Ok = ();
            type Error = Stop;
            fn $method<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Stop> {
                self.element(v)
            }
            fn end(self) -> Result<(), Stop> {
                if $leaves_variant {
                    self.path.pop();
                }
                Ok(())
            }
        }
    };
}

positional!(SerializeSeq, serialize_element, false);
positional!(SerializeTuple, serialize_element, false);
positional!(SerializeTupleStruct, serialize_field, false);
positional!(SerializeTupleVariant, serialize_field, true);

impl ser::SerializeMap for Compound<'_> {
    type Ok = ();
    type Error = Stop;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, k: &T) -> Result<(), Stop> {
        // the key names the next value; a key is a string or a number in JSON
        let key = serde_json::to_value(k).map_err(|_| Stop::Other)?;
        self.path.push(Segment::Key(key.as_str().map_or_else(|| key.to_string(), str::to_string)));
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Stop> {
        let r = v.serialize(Checker { path: self.path });
        self.path.pop();
        r
    }
    fn end(self) -> Result<(), Stop> {
        Ok(())
    }
}

impl ser::SerializeStruct for Compound<'_> {
    type Ok = ();
    type Error = Stop;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, v: &T) -> Result<(), Stop> {
        self.child(Segment::Name(key), v)
    }
    fn end(self) -> Result<(), Stop> {
        Ok(())
    }
}

impl ser::SerializeStructVariant for Compound<'_> {
    type Ok = ();
    type Error = Stop;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, v: &T) -> Result<(), Stop> {
        self.child(Segment::Name(key), v)
    }
    fn end(self) -> Result<(), Stop> {
        self.path.pop();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    #[derive(serde::Serialize)]
    enum Shape {
        Circle { radius: f64 },
        Pair(f64, f64),
    }

    #[test]
    fn the_first_non_finite_number_is_found_by_its_path_in_every_kind_of_container() {
        let mut m = BTreeMap::new();
        m.insert("a", vec![Some(1.0), None, Some(f64::INFINITY)]);
        assert_eq!(first_non_finite(&m).as_deref(), Some("a[2]"));
        assert_eq!(first_non_finite(&vec![Shape::Circle { radius: f64::NAN }]).as_deref(), Some("[0].Circle.radius"));
        assert_eq!(first_non_finite(&Shape::Pair(0.0, -f64::INFINITY)).as_deref(), Some("Pair[1]"));
        assert_eq!(first_non_finite(&(1.0f32, f32::NAN)).as_deref(), Some("[1]"));
        assert_eq!(first_non_finite(&serde_json::json!({"x": [1.0, 2.0], "y": null})), None);
        assert_eq!(first_non_finite(&f64::NAN).as_deref(), Some("(document)"));
    }
}
