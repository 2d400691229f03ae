//! Structs from JSON objects only: [`Objects`] wraps a deserializer (at
//! every level: the values of maps, sequences and enums are wrapped too)
//! and refuses a JSON array where a struct or a struct variant is read,
//! which serde_json reads as the fields in order.
//!
//! The api documents objects only, and every `Deserialize` that serde
//! derives for a struct has a sequence visitor besides its map visitor:
//! as large again, and compiled for every struct read through serde_json
//! (BENCHMARKS.md, "Shipped size"). Through [`Objects`] no sequence
//! visitor of a struct is ever called, and none is compiled, with one
//! exception: the structs under a `#[serde(flatten)]` field (the `meta`
//! of a `SweepResult`) are read by serde from its own buffered values,
//! which `Objects` does not wrap, so they still take an array (no
//! request holds one; the plot inputs read `SweepResult`s). Everything
//! else is handed through unchanged, errors included: a struct read from
//! anything but an array or an object fails with serde_json's own message
//! and position.

use std::fmt;

use serde::de::{self, DeserializeSeed, Deserializer, EnumAccess, MapAccess, SeqAccess, VariantAccess, Visitor};

/// A deserializer, its structs read from objects only: what
/// [`from_json`](super::from_json) reads through (`Objects(&mut
/// serde_json::Deserializer::from_str(text))`).
pub struct Objects<D>(
    /// The deserializer wrapped.
    pub D,
);

/// A visitor whose maps, sequences, enums and nested values are read
/// through [`Objects`].
struct Visit<V>(V);

/// A struct's visitor: refuses a sequence, as its own `visit_seq` would
/// a value of the wrong type, without calling it.
struct StructVisit<V>(V);

/// A seed whose value is read through [`Objects`].
struct Seed<S>(S);

macro_rules! forward_deserialize {
    ($($method:ident),*) => {$(
        fn $method<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, D::Error> {
            self.0.$method(Visit(visitor))
        }
    )*};
}

impl<'de, D: Deserializer<'de>> Deserializer<'de> for Objects<D> {
    type Error = D::Error;

    forward_deserialize!(
        deserialize_any,
        deserialize_bool,
        deserialize_i8,
        deserialize_i16,
        deserialize_i32,
        deserialize_i64,
        deserialize_i128,
        deserialize_u8,
        deserialize_u16,
        deserialize_u32,
        deserialize_u64,
        deserialize_u128,
        deserialize_f32,
        deserialize_f64,
        deserialize_char,
        deserialize_str,
        deserialize_string,
        deserialize_bytes,
        deserialize_byte_buf,
        deserialize_option,
        deserialize_unit,
        deserialize_seq,
        deserialize_map,
        deserialize_identifier,
        deserialize_ignored_any
    );

    fn deserialize_unit_struct<V: Visitor<'de>>(self, name: &'static str, visitor: V) -> Result<V::Value, D::Error> {
        self.0.deserialize_unit_struct(name, Visit(visitor))
    }
    fn deserialize_newtype_struct<V: Visitor<'de>>(self, name: &'static str, visitor: V) -> Result<V::Value, D::Error> {
        self.0.deserialize_newtype_struct(name, Visit(visitor))
    }
    fn deserialize_tuple<V: Visitor<'de>>(self, len: usize, visitor: V) -> Result<V::Value, D::Error> {
        self.0.deserialize_tuple(len, Visit(visitor))
    }
    fn deserialize_tuple_struct<V: Visitor<'de>>(
        self,
        name: &'static str,
        len: usize,
        visitor: V,
    ) -> Result<V::Value, D::Error> {
        self.0.deserialize_tuple_struct(name, len, Visit(visitor))
    }
    /// Read as a map (for a self-describing format such as JSON, where a
    /// struct is an object): serde_json then refuses anything else at its
    /// first byte, before reading into it, as it refuses a value of the
    /// wrong type for a map; a struct variant's value, which serde_json
    /// reads as a struct itself, is refused by its visitor instead.
    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        _fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, D::Error> {
        self.0.deserialize_map(StructVisit(visitor))
    }
    fn deserialize_enum<V: Visitor<'de>>(
        self,
        name: &'static str,
        variants: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, D::Error> {
        self.0.deserialize_enum(name, variants, Visit(visitor))
    }
    fn is_human_readable(&self) -> bool {
        self.0.is_human_readable()
    }
}

macro_rules! forward_visit {
    ($($method:ident: $t:ty),*) => {$(
        fn $method<E: de::Error>(self, v: $t) -> Result<V::Value, E> {
            self.0.$method(v)
        }
    )*};
}

impl<'de, V: Visitor<'de>> Visitor<'de> for Visit<V> {
    type Value = V::Value;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.expecting(f)
    }
    forward_visit!(visit_bool: bool, visit_i8: i8, visit_i16: i16, visit_i32: i32, visit_i64: i64,
        visit_i128: i128, visit_u8: u8, visit_u16: u16, visit_u32: u32, visit_u64: u64, visit_u128: u128,
        visit_f32: f32, visit_f64: f64, visit_char: char, visit_str: &str, visit_borrowed_str: &'de str,
        visit_string: String, visit_bytes: &[u8], visit_borrowed_bytes: &'de [u8], visit_byte_buf: Vec<u8>);
    fn visit_none<E: de::Error>(self) -> Result<V::Value, E> {
        self.0.visit_none()
    }
    fn visit_unit<E: de::Error>(self) -> Result<V::Value, E> {
        self.0.visit_unit()
    }
    fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<V::Value, D::Error> {
        self.0.visit_some(Objects(d))
    }
    fn visit_newtype_struct<D: Deserializer<'de>>(self, d: D) -> Result<V::Value, D::Error> {
        self.0.visit_newtype_struct(Objects(d))
    }
    fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<V::Value, A::Error> {
        self.0.visit_seq(Objects(seq))
    }
    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<V::Value, A::Error> {
        self.0.visit_map(Objects(map))
    }
    fn visit_enum<A: EnumAccess<'de>>(self, data: A) -> Result<V::Value, A::Error> {
        self.0.visit_enum(Objects(data))
    }
}

impl<'de, V: Visitor<'de>> Visitor<'de> for StructVisit<V> {
    type Value = V::Value;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.expecting(f)
    }
    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<V::Value, A::Error> {
        self.0.visit_map(Objects(map))
    }
    // Every other `visit_*` is serde's default: the invalid type error
    // with this visitor's (the struct's) `expecting`, `visit_seq` included.
}

impl<'de, S: DeserializeSeed<'de>> DeserializeSeed<'de> for Seed<S> {
    type Value = S::Value;

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<S::Value, D::Error> {
        self.0.deserialize(Objects(d))
    }
}

impl<'de, A: SeqAccess<'de>> SeqAccess<'de> for Objects<A> {
    type Error = A::Error;

    fn next_element_seed<T: DeserializeSeed<'de>>(&mut self, seed: T) -> Result<Option<T::Value>, A::Error> {
        self.0.next_element_seed(Seed(seed))
    }
    fn size_hint(&self) -> Option<usize> {
        self.0.size_hint()
    }
}

impl<'de, A: MapAccess<'de>> MapAccess<'de> for Objects<A> {
    type Error = A::Error;

    fn next_key_seed<K: DeserializeSeed<'de>>(&mut self, seed: K) -> Result<Option<K::Value>, A::Error> {
        self.0.next_key_seed(Seed(seed))
    }
    fn next_value_seed<T: DeserializeSeed<'de>>(&mut self, seed: T) -> Result<T::Value, A::Error> {
        self.0.next_value_seed(Seed(seed))
    }
    fn size_hint(&self) -> Option<usize> {
        self.0.size_hint()
    }
}

impl<'de, A: EnumAccess<'de>> EnumAccess<'de> for Objects<A> {
    type Error = A::Error;
    type Variant = Objects<A::Variant>;

    fn variant_seed<T: DeserializeSeed<'de>>(self, seed: T) -> Result<(T::Value, Self::Variant), A::Error> {
        self.0.variant_seed(Seed(seed)).map(|(value, variant)| (value, Objects(variant)))
    }
}

impl<'de, A: VariantAccess<'de>> VariantAccess<'de> for Objects<A> {
    type Error = A::Error;

    fn unit_variant(self) -> Result<(), A::Error> {
        self.0.unit_variant()
    }
    fn newtype_variant_seed<T: DeserializeSeed<'de>>(self, seed: T) -> Result<T::Value, A::Error> {
        self.0.newtype_variant_seed(Seed(seed))
    }
    fn tuple_variant<V: Visitor<'de>>(self, len: usize, visitor: V) -> Result<V::Value, A::Error> {
        self.0.tuple_variant(len, Visit(visitor))
    }
    fn struct_variant<V: Visitor<'de>>(
        self,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, A::Error> {
        self.0.struct_variant(fields, StructVisit(visitor))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::de::DeserializeOwned;

    #[derive(Debug, PartialEq, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Axis {
        min: f64,
        #[serde(default)]
        count: Option<u8>,
    }

    #[derive(Debug, PartialEq, serde::Deserialize)]
    #[serde(rename_all = "camelCase")]
    enum Task {
        Modes {},
        Sweep(Axis),
        Pair(f64, Axis),
        Unit,
    }

    #[derive(Debug, PartialEq, serde::Deserialize)]
    struct Outer {
        task: Task,
        axes: Vec<Option<Axis>>,
        pair: (u8, [Axis; 1]),
    }

    /// `T` read from `text` through [`Objects`], or the error's text.
    fn read<T: DeserializeOwned>(text: &str) -> Result<T, String> {
        let mut de = serde_json::Deserializer::from_str(text);
        T::deserialize(Objects(&mut de)).map_err(|e| e.to_string())
    }

    #[test]
    fn structs_and_struct_variants_come_from_objects_only() {
        assert!(serde_json::from_str::<Axis>("[0.5, 3]").is_ok());
        assert_eq!(
            read::<Axis>("[0.5, 3]").unwrap_err(),
            "invalid type: sequence, expected struct Axis at line 1 column 0"
        );
        let text = r#"{"task": {"modes": {}}, "axes": [[0.5]], "pair": [1, [{"min": 0}]]}"#;
        assert!(serde_json::from_str::<Outer>(text).is_ok());
        assert!(read::<Outer>(text).unwrap_err().starts_with("invalid type: sequence, expected struct Axis"));
        assert!(serde_json::from_str::<Task>(r#"{"modes": []}"#).is_ok());
        assert!(read::<Task>(r#"{"modes": []}"#)
            .unwrap_err()
            .starts_with("invalid type: sequence, expected struct variant"));
    }

    #[test]
    fn everything_else_reads_as_serde_json_reads_it() {
        fn same<T: DeserializeOwned + PartialEq + fmt::Debug>(text: &str) {
            assert_eq!(read::<T>(text), serde_json::from_str::<T>(text).map_err(|e| e.to_string()), "{text}");
        }
        for text in [
            r#"{"task": {"modes": {}}, "axes": [null, {"min": 1e-3, "count": 7}], "pair": [1, [{"min": 0}]]}"#,
            r#"{"task": {"sweep": {"min": -0}}, "axes": [], "pair": [255, [{"min": 0.5, "count": null}]]}"#,
            r#"{"task": {"pair": [0.5, {"min": 2}]}, "axes": [], "pair": [0, [{"min": 0}]]}"#,
            r#"{"task": "unit", "axes": [], "pair": [0, [{"min": 0}]]}"#,
            r#"{"task": "modes", "axes": [], "pair": [0, [{"min": 0}]]}"#,
            r#"{"task": {"sweep": 5}, "axes": [], "pair": [0, [{"min": 0}]]}"#,
            r#"{"task": {"bogus": {}}, "axes": [], "pair": [0, [{"min": 0}]]}"#,
            r#"{"task": {"unit": null}, "axes": [{"min": 1, "mni": 2}], "pair": [0, []]}"#,
            r#"{"task": {"modes": {}}, "axes": [{"min": 1, "count": 300}], "pair": [0, [{"min": 0}]]}"#,
            r#"{"task": {"modes": {}}, "axes": [{"min": "1"}], "pair": [0, [{"min": 0}]]}"#,
            r#"{"task": {"modes": {}}, "axes": {}, "pair": [0, [{"min": 0}]]}"#,
            r#"{"task": {"modes": {}}, "axes": [], "pair": [0, [{"min": 0}], 1]}"#,
            r#"{"task": {"modes": {}}, "axes": [], "pair": [0, [{"min": 0}]], "task": 1}"#,
            r#"{"task": {"modes": {}}, "axes": [], "pair": [0, [{"min": 0}]}"#,
            r#"{"task": {"modes": {}}, "axes": [5 6]"#,
            r#"{"task": {"modes": {}}}"#,
            "7",
            "",
        ] {
            same::<Outer>(text);
        }
    }
}
