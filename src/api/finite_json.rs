//! The guard against non-finite numbers, applied while a serializer
//! runs: [`to_json`] refuses the first NaN or infinite number while
//! serde_json writes the text, instead of writing `null`; a JSON response
//! is then walked once. `to_json_with_nulls` (wasm) writes what
//! `serde_json::to_string` writes (`null` for such a number) through the
//! same serializer with the guard off, so that each type's `Serialize` is
//! compiled once for the wasm module, whatever writes it (BENCHMARKS.md,
//! "Shipped size").
//! [`first_non_finite`](super::finite::first_non_finite) runs the same
//! guard over a serializer that writes nothing.

use std::cell::RefCell;

use serde::ser::{self, Serialize};

use super::finite::Segment;

/// Why [`to_json`] gave no text.
pub(crate) enum Refused {
    /// A non-finite number at this path (as
    /// [`first_non_finite`](super::finite::first_non_finite) gives it).
    NonFinite(String),
    /// serde_json's own error.
    Json(serde_json::Error),
}

/// `serde_json::to_string(value)`, refusing the first non-finite number
/// instead of writing `null`.
pub(crate) fn to_json<T: Serialize + ?Sized>(value: &T) -> Result<String, Refused> {
    write(value, true)
}

/// `serde_json::to_string(value)`, the same text to the byte (a
/// non-finite number written as `null`), by [`to_json`]'s serializer:
/// for what may hold such a number and is not a response (the draw
/// exports' frames, an error), or is checked apart (the packed sweep's
/// meta).
///
/// # Errors
///
/// serde_json's error (none for the api's types, whose map keys are
/// strings).
#[cfg(any(target_arch = "wasm32", test))]
pub(crate) fn to_json_with_nulls<T: Serialize + ?Sized>(value: &T) -> Result<String, serde_json::Error> {
    write(value, false).map_err(|e| match e {
        Refused::Json(e) => e,
        // The guard off refuses nothing.
        Refused::NonFinite(path) => ser::Error::custom(format!("non-finite number at {path}")),
    })
}

/// The text of `value`; `refuse`: the guard refuses a non-finite number.
/// One function for both, so that both write through one serializer type.
fn write<T: Serialize + ?Sized>(value: &T, refuse: bool) -> Result<String, Refused> {
    let mut out = Vec::with_capacity(128);
    match guarded(value, &mut serde_json::Serializer::new(&mut out), refuse) {
        // serde_json writes only UTF-8.
        Ok(Ok(())) => Ok(String::from_utf8(out).unwrap_or_default()),
        Ok(Err(e)) => Err(Refused::Json(e)),
        Err(path) => Err(Refused::NonFinite(path)),
    }
}

/// `value` serialised by `ser` through the guard: `Err(path)` of the first
/// non-finite number (in serialisation order) when `refuse`, else what
/// `ser` answered (with `refuse` false, every number goes through to
/// `ser`). The one home of the rule;
/// [`first_non_finite`](super::finite::first_non_finite) runs it over a
/// serializer that writes nothing.
pub(super) fn guarded<T: Serialize + ?Sized, S: ser::Serializer>(
    value: &T,
    ser: S,
    refuse: bool,
) -> Result<Result<S::Ok, S::Error>, String> {
    let state = Path { refuse, found: RefCell::default() };
    let r = value.serialize(Guard { ser, path: &state });
    match state.into_path() {
        Some(path) => Err(path),
        None => Ok(r),
    }
}

/// The path of the first non-finite number, gathered as its error unwinds
/// through the wrappers of every level (serde hands each level its own
/// serializer): nothing is kept on the way down, so the walk costs the
/// text nothing until a number is refused.
struct Path {
    /// Whether a non-finite number is refused (else it goes through).
    refuse: bool,
    /// Innermost first; `Some` once a number is refused.
    found: RefCell<Option<Vec<Segment>>>,
}

impl Path {
    fn number<E: ser::Error>(&self, v: f64) -> Result<(), E> {
        if v.is_finite() || !self.refuse {
            Ok(())
        } else {
            *self.found.borrow_mut() = Some(Vec::new());
            Err(E::custom("non-finite number"))
        }
    }
    fn nested<R, E>(&self, key: Segment, r: Result<R, E>) -> Result<R, E> {
        if r.is_err() {
            self.unwind(key);
        }
        r
    }
    /// Out of line, as only a refused number comes here.
    #[cold]
    #[inline(never)]
    fn unwind(&self, key: Segment) {
        if let Some(segments) = self.found.borrow_mut().as_mut() {
            segments.push(key);
        }
    }
    fn into_path(self) -> Option<String> {
        self.found.into_inner().map(|s| s.iter().rev().map(ToString::to_string).collect())
    }
}

/// A serde_json serializer (or one of its compounds' serializers) that
/// checks every number on its way through.
struct Guard<'p, S> {
    ser: S,
    path: &'p Path,
}

/// A value handed to serde_json's compounds: serialised through a
/// [`Guard`] around the serializer serde_json gives it.
struct Wrap<'p, 'v, T: ?Sized> {
    value: &'v T,
    path: &'p Path,
}

impl<T: Serialize + ?Sized> Serialize for Wrap<'_, '_, T> {
    fn serialize<S: ser::Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        self.value.serialize(Guard { ser, path: self.path })
    }
}

/// One of serde_json's compounds, its elements and fields wrapped.
struct GuardCompound<'p, C> {
    c: C,
    path: &'p Path,
    index: usize,
    /// The key of the map value to come, when it is a string.
    key: Option<String>,
}

impl<'p, C> GuardCompound<'p, C> {
    fn new(c: C, path: &'p Path) -> Self {
        GuardCompound { c, path, index: 0, key: None }
    }
    fn next_index(&mut self) -> Segment {
        let key = Segment::Index(self.index);
        self.index += 1;
        key
    }
}

macro_rules! delegate_scalars {
    ($($f:ident: $t:ty),*) => { $(fn $f(self, v: $t) -> Result<S::Ok, S::Error> { self.ser.$f(v) })* };
}

impl<'p, S: ser::Serializer> ser::Serializer for Guard<'p, S> {
    type Ok = S::Ok;
    type Error = S::Error;
    type SerializeSeq = GuardCompound<'p, S::SerializeSeq>;
    type SerializeTuple = GuardCompound<'p, S::SerializeTuple>;
    type SerializeTupleStruct = GuardCompound<'p, S::SerializeTupleStruct>;
    type SerializeTupleVariant = GuardCompound<'p, S::SerializeTupleVariant>;
    type SerializeMap = GuardCompound<'p, S::SerializeMap>;
    type SerializeStruct = GuardCompound<'p, S::SerializeStruct>;
    type SerializeStructVariant = GuardCompound<'p, S::SerializeStructVariant>;

    delegate_scalars!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32,
        serialize_i64: i64, serialize_i128: i128, serialize_u8: u8, serialize_u16: u16, serialize_u32: u32,
        serialize_u64: u64, serialize_u128: u128, serialize_char: char, serialize_str: &str,
        serialize_bytes: &[u8]);

    fn serialize_f32(self, v: f32) -> Result<S::Ok, S::Error> {
        self.path.number(f64::from(v))?;
        self.ser.serialize_f32(v)
    }
    fn serialize_f64(self, v: f64) -> Result<S::Ok, S::Error> {
        self.path.number(v)?;
        self.ser.serialize_f64(v)
    }
    fn serialize_none(self) -> Result<S::Ok, S::Error> {
        self.ser.serialize_none()
    }
    fn serialize_some<T: Serialize + ?Sized>(self, v: &T) -> Result<S::Ok, S::Error> {
        self.ser.serialize_some(&Wrap { value: v, path: self.path })
    }
    fn serialize_unit(self) -> Result<S::Ok, S::Error> {
        self.ser.serialize_unit()
    }
    fn serialize_unit_struct(self, name: &'static str) -> Result<S::Ok, S::Error> {
        self.ser.serialize_unit_struct(name)
    }
    fn serialize_unit_variant(self, name: &'static str, index: u32, variant: &'static str) -> Result<S::Ok, S::Error> {
        self.ser.serialize_unit_variant(name, index, variant)
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(self, name: &'static str, v: &T) -> Result<S::Ok, S::Error> {
        self.ser.serialize_newtype_struct(name, &Wrap { value: v, path: self.path })
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        name: &'static str,
        index: u32,
        variant: &'static str,
        v: &T,
    ) -> Result<S::Ok, S::Error> {
        let path = self.path;
        path.nested(
            Segment::Variant(variant),
            self.ser.serialize_newtype_variant(name, index, variant, &Wrap { value: v, path }),
        )
    }
    fn serialize_seq(self, len: Option<usize>) -> Result<Self::SerializeSeq, S::Error> {
        Ok(GuardCompound::new(self.ser.serialize_seq(len)?, self.path))
    }
    fn serialize_tuple(self, len: usize) -> Result<Self::SerializeTuple, S::Error> {
        Ok(GuardCompound::new(self.ser.serialize_tuple(len)?, self.path))
    }
    fn serialize_tuple_struct(self, name: &'static str, len: usize) -> Result<Self::SerializeTupleStruct, S::Error> {
        Ok(GuardCompound::new(self.ser.serialize_tuple_struct(name, len)?, self.path))
    }
    fn serialize_tuple_variant(
        self,
        name: &'static str,
        index: u32,
        variant: &'static str,
        len: usize,
    ) -> Result<Self::SerializeTupleVariant, S::Error> {
        Ok(GuardCompound::new(self.ser.serialize_tuple_variant(name, index, variant, len)?, self.path))
    }
    fn serialize_map(self, len: Option<usize>) -> Result<Self::SerializeMap, S::Error> {
        Ok(GuardCompound::new(self.ser.serialize_map(len)?, self.path))
    }
    fn serialize_struct(self, name: &'static str, len: usize) -> Result<Self::SerializeStruct, S::Error> {
        Ok(GuardCompound::new(self.ser.serialize_struct(name, len)?, self.path))
    }
    fn serialize_struct_variant(
        self,
        name: &'static str,
        index: u32,
        variant: &'static str,
        len: usize,
    ) -> Result<Self::SerializeStructVariant, S::Error> {
        Ok(GuardCompound::new(self.ser.serialize_struct_variant(name, index, variant, len)?, self.path))
    }
    fn collect_str<T: std::fmt::Display + ?Sized>(self, v: &T) -> Result<S::Ok, S::Error> {
        self.ser.collect_str(v)
    }
    fn is_human_readable(&self) -> bool {
        self.ser.is_human_readable()
    }
}

macro_rules! guard_seq_like {
    ($($tr:ident :: $m:ident),*) => {$(
        impl<C: ser::$tr> ser::$tr for GuardCompound<'_, C> {
            type Ok = C::Ok;
            type Error = C::Error;
            fn $m<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), C::Error> {
                let path = self.path;
                let key = self.next_index();
                path.nested(key, self.c.$m(&Wrap { value: v, path }))
            }
            fn end(self) -> Result<C::Ok, C::Error> {
                self.c.end()
            }
        }
    )*};
}
guard_seq_like!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field
);

impl<C: ser::SerializeMap> ser::SerializeMap for GuardCompound<'_, C> {
    type Ok = C::Ok;
    type Error = C::Error;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), C::Error> {
        self.key = match serde_json::to_value(key) {
            Ok(serde_json::Value::String(k)) => Some(k),
            _ => None,
        };
        self.c.serialize_key(key)
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), C::Error> {
        let path = self.path;
        let key = match self.key.take() {
            Some(k) => Segment::Key(k),
            None => self.next_index(),
        };
        path.nested(key, self.c.serialize_value(&Wrap { value: v, path }))
    }
    fn end(self) -> Result<C::Ok, C::Error> {
        self.c.end()
    }
}

macro_rules! guard_struct_like {
    ($($tr:ident),*) => {$(
        impl<C: ser::$tr> ser::$tr for GuardCompound<'_, C> {
            type Ok = C::Ok;
            type Error = C::Error;
            fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, v: &T) -> Result<(), C::Error> {
                let path = self.path;
                path.nested(Segment::Field(key), self.c.serialize_field(key, &Wrap { value: v, path }))
            }
            fn skip_field(&mut self, key: &'static str) -> Result<(), C::Error> {
                self.c.skip_field(key)
            }
            fn end(self) -> Result<C::Ok, C::Error> {
                self.c.end()
            }
        }
    )*};
}
guard_struct_like!(SerializeStruct, SerializeStructVariant);

#[cfg(test)]
mod tests {
    use super::super::finite::first_non_finite;
    use super::super::finite::tests::Inner;
    use super::*;

    #[test]
    fn to_json_writes_what_serde_json_writes() {
        #[derive(serde::Serialize)]
        enum E {
            Unit,
            Newtype(Inner),
            Tuple(f64, Option<f64>),
            Struct { x: f64 },
        }
        #[derive(serde::Serialize)]
        struct Outer {
            #[serde(flatten)]
            inner: Inner,
            map: std::collections::BTreeMap<String, f64>,
            keyed: std::collections::BTreeMap<u32, Vec<f64>>,
            es: Vec<E>,
            t: (u8, i64, bool, char, String),
        }
        let v = Outer {
            inner: Inner { ok: 0.1, bad: vec![Some(1e300), None] },
            map: [("a".to_owned(), -0.0), ("b\"".to_owned(), 5e-324)].into(),
            keyed: [(3, vec![1.5]), (1, vec![])].into(),
            es: vec![E::Unit, E::Newtype(Inner { ok: 2.0, bad: vec![] }), E::Tuple(3.0, None), E::Struct { x: 4.0 }],
            t: (7, -8, true, 'é', "s".to_owned()),
        };
        assert_eq!(to_json(&v).ok(), serde_json::to_string(&v).ok());
    }

    #[test]
    fn to_json_with_nulls_writes_what_serde_json_writes() {
        let v = Inner { ok: f64::NAN, bad: vec![Some(f64::INFINITY), None, Some(-0.5)] };
        let text = to_json_with_nulls(&v).unwrap();
        assert_eq!(text, serde_json::to_string(&v).unwrap());
        assert_eq!(text, r#"{"ok":null,"bad":[null,null,-0.5]}"#);
        assert!(matches!(to_json(&v), Err(Refused::NonFinite(path)) if path == ".ok"));
    }

    #[test]
    fn to_json_refuses_where_first_non_finite_points() {
        #[derive(serde::Serialize)]
        enum E {
            Newtype(Inner),
            Tuple(f64, Option<f64>),
            Struct { x: f64 },
        }
        #[derive(serde::Serialize)]
        struct Outer {
            #[serde(flatten)]
            inner: Inner,
            map: std::collections::BTreeMap<String, f64>,
            keyed: std::collections::BTreeMap<u32, Vec<f64>>,
            es: Vec<E>,
        }
        let fine = || Outer {
            inner: Inner { ok: 0.0, bad: vec![Some(1.0)] },
            map: [("a".to_owned(), 1.0)].into(),
            keyed: [(3, vec![1.5, 2.5])].into(),
            es: vec![E::Newtype(Inner { ok: 2.0, bad: vec![None] }), E::Tuple(3.0, None), E::Struct { x: 4.0 }],
        };
        let mut cases = Vec::new();
        let mut v = fine();
        v.inner.bad[0] = Some(f64::NAN);
        cases.push(v);
        let mut v = fine();
        v.map.insert("a".to_owned(), f64::INFINITY);
        cases.push(v);
        let mut v = fine();
        v.keyed.insert(3, vec![1.5, f64::NEG_INFINITY]);
        cases.push(v);
        let mut v = fine();
        v.es[0] = E::Newtype(Inner { ok: 2.0, bad: vec![None, Some(f64::NAN)] });
        cases.push(v);
        let mut v = fine();
        v.es[1] = E::Tuple(3.0, Some(f64::NAN));
        cases.push(v);
        let mut v = fine();
        v.es[2] = E::Struct { x: f64::NAN };
        cases.push(v);
        for v in &cases {
            let want = first_non_finite(v).expect("a non-finite number");
            match to_json(v) {
                Err(Refused::NonFinite(path)) => assert_eq!(path, want),
                _ => panic!("to_json did not refuse {want}"),
            }
        }
        assert_eq!(first_non_finite(&fine()), None);
        assert!(to_json(&fine()).is_ok());
    }
}
