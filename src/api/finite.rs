//! A guard on every response: the path of the first NaN or infinite
//! number, because serde_json would silently turn such a number into
//! `null`. The rule lives in one place, `finite_json`'s guard: it rides on
//! serde_json as a JSON response is written, and on [`Discard`] here to
//! check a response that is handed over as a value (`run`). The packed
//! sweep's meta, handed over as a value too, is checked by writing it
//! (`run::meta_finite`): the wasm face writes it by that serializer
//! anyway, and a second instance of its `Serialize` would cost the module
//! more than the short text costs the sweep.

use serde::ser::{self, Serialize};

use super::finite_json::guarded;

/// Path of the first non-finite number in `value`, if any.
pub(crate) fn first_non_finite<T: Serialize>(value: &T) -> Option<String> {
    guarded(value, Discard, true).err()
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

/// A serializer that writes nothing: it visits every value (so that the
/// guard around it sees every number) and keeps none.
pub(super) struct Discard;

/// [`Discard`]'s error: only the guard stops it.
#[derive(Debug)]
pub(super) struct Stop;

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

macro_rules! ok_scalars {
    ($($f:ident: $t:ty),*) => { $(fn $f(self, _: $t) -> Result<(), Stop> { Ok(()) })* };
}

impl ser::Serializer for Discard {
    type Ok = ();
    type Error = Stop;
    type SerializeSeq = Discard;
    type SerializeTuple = Discard;
    type SerializeTupleStruct = Discard;
    type SerializeTupleVariant = Discard;
    type SerializeMap = Discard;
    type SerializeStruct = Discard;
    type SerializeStructVariant = Discard;

    ok_scalars!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32, serialize_i64: i64,
        serialize_i128: i128, serialize_u8: u8, serialize_u16: u16, serialize_u32: u32, serialize_u64: u64,
        serialize_u128: u128, serialize_f32: f32, serialize_f64: f64, serialize_char: char, serialize_str: &str,
        serialize_bytes: &[u8], serialize_unit_struct: &'static str);

    fn serialize_none(self) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, v: &T) -> Result<(), Stop> {
        v.serialize(Discard)
    }
    fn serialize_unit(self) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(self, _: &'static str, v: &T) -> Result<(), Stop> {
        v.serialize(Discard)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        v: &T,
    ) -> Result<(), Stop> {
        v.serialize(Discard)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Discard, Stop> {
        Ok(Discard)
    }
    fn serialize_tuple(self, _: usize) -> Result<Discard, Stop> {
        Ok(Discard)
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Discard, Stop> {
        Ok(Discard)
    }
    fn serialize_tuple_variant(self, _: &'static str, _: u32, _: &'static str, _: usize) -> Result<Discard, Stop> {
        Ok(Discard)
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Discard, Stop> {
        Ok(Discard)
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Discard, Stop> {
        Ok(Discard)
    }
    fn serialize_struct_variant(self, _: &'static str, _: u32, _: &'static str, _: usize) -> Result<Discard, Stop> {
        Ok(Discard)
    }
}

macro_rules! discard_elements {
    ($($tr:ident :: $m:ident),*) => {$(
        impl ser::$tr for Discard {
            type Ok = ();
            type Error = Stop;
            fn $m<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Stop> {
                v.serialize(Discard)
            }
            fn end(self) -> Result<(), Stop> {
                Ok(())
            }
        }
    )*};
}
discard_elements!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field
);

impl ser::SerializeMap for Discard {
    type Ok = ();
    type Error = Stop;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, k: &T) -> Result<(), Stop> {
        k.serialize(Discard)
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Stop> {
        v.serialize(Discard)
    }
    fn end(self) -> Result<(), Stop> {
        Ok(())
    }
}

macro_rules! discard_fields {
    ($($tr:ident),*) => {$(
        impl ser::$tr for Discard {
            type Ok = ();
            type Error = Stop;
            fn serialize_field<T: Serialize + ?Sized>(&mut self, _: &'static str, v: &T) -> Result<(), Stop> {
                v.serialize(Discard)
            }
            fn end(self) -> Result<(), Stop> {
                Ok(())
            }
        }
    )*};
}
discard_fields!(SerializeStruct, SerializeStructVariant);

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    /// A struct with a number and an array of optional numbers, for the
    /// guards' tests (this walk's and `finite_json`'s).
    #[derive(serde::Serialize)]
    pub(in crate::api) struct Inner {
        pub(in crate::api) ok: f64,
        pub(in crate::api) bad: Vec<Option<f64>>,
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
