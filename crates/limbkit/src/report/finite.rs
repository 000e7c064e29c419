//! The last guard before a result is printed or written: every number in it is finite.
//!
//! [`first_non_finite`] walks any `Serialize` value (an outcome, a summary) with a serializer
//! that only looks at floating-point numbers and returns the path of the first one that is
//! infinite or NaN (`loads[2].life.runtime_h`), so that an input which made a result overflow
//! is refused instead of printed as `inf` or written to JSON as `null`. No equation of the
//! seed papers is implemented here.

use std::fmt;

use serde::ser::{self, Serialize};

/// Stops the walk at the first non-finite number, carrying its path.
#[derive(Debug)]
struct Found(Option<String>);

impl fmt::Display for Found {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.0.as_deref().unwrap_or("serialization failed"))
    }
}

impl std::error::Error for Found {}

impl ser::Error for Found {
    fn custom<T: fmt::Display>(_: T) -> Self {
        Found(None)
    }
}

/// The walker: the path of the value being visited.
struct Walk {
    path: String,
}

impl Walk {
    fn float(&self, v: f64) -> Result<(), Found> {
        if v.is_finite() {
            Ok(())
        } else {
            Err(Found(Some(if self.path.is_empty() {
                "the result".to_string()
            } else {
                self.path.clone()
            })))
        }
    }
    fn child<T: Serialize + ?Sized>(&mut self, seg: &str, value: &T) -> Result<(), Found> {
        let len = self.path.len();
        if seg.starts_with('[') || self.path.is_empty() {
            self.path.push_str(seg);
        } else {
            self.path.push('.');
            self.path.push_str(seg);
        }
        let r = value.serialize(&mut *self);
        self.path.truncate(len);
        r
    }
}

/// Returns the path of the first infinite or NaN number in `value`, or `None` when every number
/// is finite (or `value` has none).
pub fn first_non_finite<T: Serialize + ?Sized>(value: &T) -> Option<String> {
    let mut w = Walk {
        path: String::new(),
    };
    match value.serialize(&mut w) {
        Ok(()) | Err(Found(None)) => None,
        Err(Found(Some(p))) => Some(p),
    }
}

/// Sequences, tuples and structs: each element with its index or field name.
struct Compound<'a> {
    w: &'a mut Walk,
    index: usize,
    key: Option<String>,
}

impl Compound<'_> {
    fn element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        let seg = format!("[{}]", self.index);
        self.index += 1;
        self.w.child(&seg, value)
    }
}

macro_rules! seq_like {
    ($trait:ident, $method:ident) => {
        impl ser::$trait for Compound<'_> {
            type Ok = ();
            type Error = Found;
            fn $method<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
                self.element(value)
            }
            fn end(self) -> Result<(), Found> {
                Ok(())
            }
        }
    };
}
seq_like!(SerializeSeq, serialize_element);
seq_like!(SerializeTuple, serialize_element);
seq_like!(SerializeTupleStruct, serialize_field);
seq_like!(SerializeTupleVariant, serialize_field);

macro_rules! struct_like {
    ($trait:ident) => {
        impl ser::$trait for Compound<'_> {
            type Ok = ();
            type Error = Found;
            fn serialize_field<T: Serialize + ?Sized>(
                &mut self,
                key: &'static str,
                value: &T,
            ) -> Result<(), Found> {
                self.w.child(key, value)
            }
            fn end(self) -> Result<(), Found> {
                Ok(())
            }
        }
    };
}
struct_like!(SerializeStruct);
struct_like!(SerializeStructVariant);

impl ser::SerializeMap for Compound<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), Found> {
        // Keys are names; a float key is checked like a value.
        self.key = Some(key_text(key));
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        let key = self.key.take().unwrap_or_default();
        self.w.child(&key, value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

/// A map key as text (through serde_json, which prints strings and numbers plainly).
fn key_text<T: Serialize + ?Sized>(key: &T) -> String {
    match serde_json::to_value(key) {
        Ok(serde_json::Value::String(s)) => s,
        Ok(v) => v.to_string(),
        Err(_) => "?".to_string(),
    }
}

impl<'a> ser::Serializer for &'a mut Walk {
    type Ok = ();
    type Error = Found;
    type SerializeSeq = Compound<'a>;
    type SerializeTuple = Compound<'a>;
    type SerializeTupleStruct = Compound<'a>;
    type SerializeTupleVariant = Compound<'a>;
    type SerializeMap = Compound<'a>;
    type SerializeStruct = Compound<'a>;
    type SerializeStructVariant = Compound<'a>;

    fn serialize_f64(self, v: f64) -> Result<(), Found> {
        self.float(v)
    }
    fn serialize_f32(self, v: f32) -> Result<(), Found> {
        self.float(f64::from(v))
    }
    fn serialize_bool(self, _: bool) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_i8(self, _: i8) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_i16(self, _: i16) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_i32(self, _: i32) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_i64(self, _: i64) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_u8(self, _: u8) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_u16(self, _: u16) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_u32(self, _: u32) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_u64(self, _: u64) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_char(self, _: char) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_str(self, _: &str) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_bytes(self, _: &[u8]) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_none(self) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), Found> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<(), Found> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        value: &T,
    ) -> Result<(), Found> {
        self.child(variant, value)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Compound<'a>, Found> {
        Ok(Compound {
            w: self,
            index: 0,
            key: None,
        })
    }
    fn serialize_tuple(self, _: usize) -> Result<Compound<'a>, Found> {
        self.serialize_seq(None)
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, Found> {
        self.serialize_seq(None)
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Compound<'a>, Found> {
        self.serialize_seq(None)
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Compound<'a>, Found> {
        self.serialize_seq(None)
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, Found> {
        self.serialize_seq(None)
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Compound<'a>, Found> {
        self.serialize_seq(None)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Serialize)]
    struct Life {
        runtime_h: f64,
        sd: Option<f64>,
    }

    #[derive(serde::Serialize)]
    struct Outcome {
        name: String,
        loads: Vec<Life>,
        table: std::collections::BTreeMap<String, [f64; 2]>,
    }

    #[test]
    fn names_the_path_of_the_first_non_finite_number() {
        let mut o = Outcome {
            name: "x".into(),
            loads: vec![
                Life {
                    runtime_h: 1.0,
                    sd: None,
                },
                Life {
                    runtime_h: 2.0,
                    sd: Some(0.5),
                },
            ],
            table: [("a".to_string(), [1.0, 2.0])].into(),
        };
        assert_eq!(first_non_finite(&o), None);
        o.loads[1].sd = Some(f64::NAN);
        assert_eq!(first_non_finite(&o).as_deref(), Some("loads[1].sd"));
        o.loads[1].sd = None;
        o.table.insert("b".into(), [0.0, f64::INFINITY]);
        assert_eq!(first_non_finite(&o).as_deref(), Some("table.b[1]"));
        assert_eq!(
            first_non_finite(&f64::NEG_INFINITY).as_deref(),
            Some("the result")
        );
        assert_eq!(first_non_finite(&[1e308, 1e-320]), None);
    }
}
