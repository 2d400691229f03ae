//! A guard on every response: walks it as serde would serialise it and
//! reports the path of the first NaN or infinite number, because serde_json
//! would silently turn such a number into `null`. `finite_json` is the
//! same guard riding on serde_json as it writes the text.

use serde::ser::{self, Serialize};

/// Path of the first non-finite number in `value`, if any.
pub(crate) fn first_non_finite<T: Serialize>(value: &T) -> Option<String> {
    let mut c = Checker { path: Vec::new(), found: None };
    let _ = value.serialize(&mut c);
    c.found
}

struct Checker {
    path: Vec<Segment>,
    found: Option<String>,
}

/// One step of the path to a number, formatted only when a non-finite one
/// is found (the guard walks every number of every response).
pub(super) enum Segment {
    /// `[k]`: a sequence element, or a map value whose key is no string.
    Index(usize),
    /// `.name`: a struct field.
    Field(&'static str),
    /// `.name`: a map value under a string key (a `#[serde(flatten)]`
    /// struct's field).
    Key(String),
    /// `.name`: the variant of an externally tagged enum (its JSON key).
    Variant(&'static str),
}

impl std::fmt::Display for Segment {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Segment::Index(k) => write!(f, "[{k}]"),
            Segment::Field(name) => write!(f, ".{name}"),
            Segment::Key(name) => write!(f, ".{name}"),
            Segment::Variant(name) => write!(f, ".{name}"),
        }
    }
}

#[derive(Debug)]
struct Stop;

impl std::fmt::Display for Stop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("non-finite number")
    }
}
impl std::error::Error for Stop {}
impl ser::Error for Stop {
    fn custom<T: std::fmt::Display>(_: T) -> Self {
        Stop
    }
}

impl Checker {
    fn number(&mut self, v: f64) -> Result<(), Stop> {
        if v.is_finite() {
            Ok(())
        } else {
            self.found = Some(self.path.iter().map(ToString::to_string).collect());
            Err(Stop)
        }
    }
    fn nested<T: Serialize + ?Sized>(&mut self, key: Segment, v: &T) -> Result<(), Stop> {
        self.path.push(key);
        let r = v.serialize(&mut *self);
        self.path.pop();
        r
    }
}

/// Sequences, maps and structs all come here: one element at a time.
struct Compound<'a> {
    c: &'a mut Checker,
    index: usize,
    /// The key of the map value to come, when it is a string.
    key: Option<String>,
}

macro_rules! ok_scalars {
    ($($f:ident: $t:ty),*) => { $(fn $f(self, _: $t) -> Result<(), Stop> { Ok(()) })* };
}

impl<'a> ser::Serializer for &'a mut Checker {
    type Ok = ();
    type Error = Stop;
    type SerializeSeq = Compound<'a>;
    type SerializeTuple = Compound<'a>;
    type SerializeTupleStruct = Compound<'a>;
    type SerializeTupleVariant = Compound<'a>;
    type SerializeMap = Compound<'a>;
    type SerializeStruct = Compound<'a>;
    type SerializeStructVariant = Compound<'a>;

    ok_scalars!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32, serialize_i64: i64,
        serialize_u8: u8, serialize_u16: u16, serialize_u32: u32, serialize_u64: u64, serialize_char: char,
        serialize_str: &str, serialize_bytes: &[u8]);

    fn serialize_f32(self, v: f32) -> Result<(), Stop> {
        self.number(f64::from(v))
    }
    fn serialize_f64(self, v: f64) -> Result<(), Stop> {
        self.number(v)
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
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), Stop> {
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
        self.nested(Segment::Variant(variant), v)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Compound<'a>, Stop> {
        Ok(Compound { c: self, index: 0, key: None })
    }
    fn serialize_tuple(self, _: usize) -> Result<Compound<'a>, Stop> {
        Ok(Compound { c: self, index: 0, key: None })
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, Stop> {
        Ok(Compound { c: self, index: 0, key: None })
    }
    fn serialize_tuple_variant(self, _: &'static str, _: u32, _: &'static str, _: usize) -> Result<Compound<'a>, Stop> {
        Ok(Compound { c: self, index: 0, key: None })
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Compound<'a>, Stop> {
        Ok(Compound { c: self, index: 0, key: None })
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, Stop> {
        Ok(Compound { c: self, index: 0, key: None })
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Compound<'a>, Stop> {
        Ok(Compound { c: self, index: 0, key: None })
    }
}

impl Compound<'_> {
    fn element<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Stop> {
        let key = Segment::Index(self.index);
        self.index += 1;
        self.c.nested(key, v)
    }
    fn field<T: Serialize + ?Sized>(&mut self, key: &'static str, v: &T) -> Result<(), Stop> {
        self.c.nested(Segment::Field(key), v)
    }
}

macro_rules! seq_like {
    ($($tr:ident :: $m:ident),*) => {$(
        impl ser::$tr for Compound<'_> {
            type Ok = ();
            type Error = Stop;
            fn $m<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Stop> {
                self.element(v)
            }
            fn end(self) -> Result<(), Stop> {
                Ok(())
            }
        }
    )*};
}
seq_like!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field
);

impl ser::SerializeMap for Compound<'_> {
    type Ok = ();
    type Error = Stop;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), Stop> {
        self.key = match serde_json::to_value(key) {
            Ok(serde_json::Value::String(k)) => Some(k),
            _ => None,
        };
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Stop> {
        match self.key.take() {
            Some(k) => self.c.nested(Segment::Key(k), v),
            None => self.element(v),
        }
    }
    fn end(self) -> Result<(), Stop> {
        Ok(())
    }
}

macro_rules! struct_like {
    ($($tr:ident),*) => {$(
        impl ser::$tr for Compound<'_> {
            type Ok = ();
            type Error = Stop;
            fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, v: &T) -> Result<(), Stop> {
                self.field(key, v)
            }
            fn end(self) -> Result<(), Stop> {
                Ok(())
            }
        }
    )*};
}
struct_like!(SerializeStruct, SerializeStructVariant);

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Serialize)]
    struct Inner {
        ok: f64,
        bad: Vec<Option<f64>>,
    }

    #[test]
    fn finds_the_path_of_a_nan() {
        let v = Inner { ok: 1.0, bad: vec![Some(2.0), None, Some(f64::NAN)] };
        assert_eq!(first_non_finite(&v).as_deref(), Some(".bad[2]"));
        let w = Inner { ok: 1.0, bad: vec![Some(2.0), None] };
        assert_eq!(first_non_finite(&w), None);
        assert_eq!(first_non_finite(&[f64::INFINITY]).as_deref(), Some("[0]"));
    }

    #[test]
    fn names_the_fields_of_a_flattened_struct() {
        #[derive(serde::Serialize)]
        struct Outer {
            #[serde(flatten)]
            inner: Inner,
            after: f64,
        }
        let v = Outer { inner: Inner { ok: f64::NAN, bad: Vec::new() }, after: 0.0 };
        assert_eq!(first_non_finite(&v).as_deref(), Some(".ok"));
        let w = Outer { inner: Inner { ok: 0.0, bad: Vec::new() }, after: f64::NEG_INFINITY };
        assert_eq!(first_non_finite(&w).as_deref(), Some(".after"));
    }
}
