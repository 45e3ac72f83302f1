//! The task file as written on disk (JSON), before validation.
//!
//! Numbers are read exactly from their decimal text: serde_json keeps the text of every number
//! (its `arbitrary_precision` feature) and [`Decimal`] parses it into a rational, so `0.287` is
//! `287/1000`, never the nearest f64.

use num_rational::BigRational;
use serde::{Deserialize, Deserializer, Serialize};

use crate::algebra::parse_decimal;

/// The largest power of ten a task number may carry (`1e30`, `1e-30`). Larger ones are
/// rejected while parsing, before any big number is built.
pub const MAX_DECIMAL_EXPONENT: u32 = 30;

/// An exact decimal number read from its JSON text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Decimal(pub BigRational);

impl<'de> Deserialize<'de> for Decimal {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let n = serde_json::Number::deserialize(d)?;
        parse_decimal(&n.to_string(), MAX_DECIMAL_EXPONENT)
            .map(Decimal)
            .map_err(serde::de::Error::custom)
    }
}

impl Serialize for Decimal {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.0.to_string())
    }
}

/// A point `[x, y]` in mm.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct XY(pub [Decimal; 2]);

impl<'de> Deserialize<'de> for XY {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = XY;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                write!(f, "a point [x, y] of two numbers")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<XY, A::Error> {
                let mut xy = Vec::with_capacity(2);
                while let Some(c) = seq.next_element::<Decimal>()? {
                    xy.push(c);
                    if xy.len() > 2 {
                        return Err(serde::de::Error::custom(
                            "a point is [x, y]: two numbers, but more were given",
                        ));
                    }
                }
                match <[Decimal; 2]>::try_from(xy) {
                    Ok(a) => Ok(XY(a)),
                    Err(v) => Err(serde::de::Error::custom(format!(
                        "a point is [x, y]: two numbers, but {} were given",
                        v.len()
                    ))),
                }
            }
        }
        d.deserialize_seq(V)
    }
}

/// Deserializes a struct from a JSON object only. serde's derive would also take an array of
/// the field values in order (`"friction": [0.3, 0.8]`), which a task file never means.
pub(crate) fn object<'de, D, T>(d: D) -> Result<T, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    struct V<T>(std::marker::PhantomData<T>);
    impl<'de, T: Deserialize<'de>> serde::de::Visitor<'de> for V<T> {
        type Value = T;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            write!(f, "an object")
        }
        fn visit_map<A: serde::de::MapAccess<'de>>(self, map: A) -> Result<T, A::Error> {
            T::deserialize(serde::de::value::MapAccessDeserializer::new(map))
        }
    }
    d.deserialize_map(V(std::marker::PhantomData))
}

/// [`object`] for an optional field: `null` or absent is `None`.
pub(crate) fn optional_object<'de, D, T>(d: D) -> Result<Option<T>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    struct V<T>(std::marker::PhantomData<T>);
    impl<'de, T: Deserialize<'de>> serde::de::Visitor<'de> for V<T> {
        type Value = Option<T>;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            write!(f, "an object or null")
        }
        fn visit_none<E: serde::de::Error>(self) -> Result<Option<T>, E> {
            Ok(None)
        }
        fn visit_some<D2: Deserializer<'de>>(self, d: D2) -> Result<Option<T>, D2::Error> {
            object(d).map(Some)
        }
    }
    d.deserialize_option(V(std::marker::PhantomData))
}

/// [`object`] for each element of an array.
pub(crate) fn objects<'de, D, T>(d: D) -> Result<Vec<T>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    Ok(Vec::<Object<T>>::deserialize(d)?
        .into_iter()
        .map(|Object(t)| t)
        .collect())
}

/// A document's top level, read from a JSON object only (see [`object`]).
pub(crate) struct Object<T>(pub(crate) T);

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Object<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        object(d).map(Object)
    }
}

/// The top level of a task file. Unknown fields are errors.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskFile {
    /// A short name for reports; defaults to the file name.
    #[serde(default)]
    pub name: Option<String>,
    /// Free text, echoed in reports.
    #[serde(default)]
    pub description: Option<String>,
    /// The part.
    #[serde(deserialize_with = "object")]
    pub part: PartFile,
    /// Coulomb friction between the part and each palm.
    #[serde(deserialize_with = "object")]
    pub friction: PerPalm,
    /// Usable length of each palm's surface, mm. Default 100 mm each.
    #[serde(default, deserialize_with = "optional_object")]
    pub palm_length_mm: Option<PerPalm>,
    /// The edge the part starts resting on, on palm 1.
    pub start_edge: usize,
    /// The edge the part should end resting on, on palm 1.
    pub goal_edge: usize,
    /// Planning margins.
    #[serde(default, deserialize_with = "optional_object")]
    pub margins: Option<MarginsFile>,
    /// When given, the part starts lying on a fixed table on the start edge, and the plan
    /// begins by picking it up.
    #[serde(default, deserialize_with = "optional_object")]
    pub table: Option<TableFile>,
}

/// A fixed horizontal table the part starts on. Palm 1 waits beside the table's edge, its
/// surface just below the table top, for palm 2 to push the part onto it.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TableFile {
    /// Coulomb friction between the part and the table.
    pub mu: Decimal,
    /// How far the part lies from the table's edge (the gap between the edge and the part's
    /// nearest point), mm. Default 20.
    #[serde(default)]
    pub x_mm: Option<Decimal>,
}

/// The part: a convex polygon and its mass properties.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PartFile {
    /// Vertices `[x, y]` in mm, counter-clockwise.
    pub vertices_mm: Vec<XY>,
    /// The centre of mass in mm, in the same frame. Default: the centroid (uniform density).
    #[serde(default)]
    pub center_of_mass_mm: Option<XY>,
    /// Moment of inertia about the centre of mass per unit mass, mm². Default: that of the
    /// uniform polygon.
    #[serde(default)]
    pub inertia_mm2: Option<Decimal>,
}

/// One value per palm.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PerPalm {
    /// Palm 1 (the left palm).
    pub palm1: Decimal,
    /// Palm 2 (the right palm).
    pub palm2: Decimal,
}

/// Planning margins; every field is optional.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MarginsFile {
    /// How far past palm 1's friction angle the TILT goes, degrees. Default 3.
    #[serde(default)]
    pub tilt_deg: Option<Decimal>,
    /// Angular distance every planned configuration keeps from a label boundary, degrees.
    /// Default 0.
    #[serde(default)]
    pub boundary_deg: Option<Decimal>,
    /// Every planned configuration must keep its label for friction coefficients between
    /// `μ / f` and `μ · f`. Default 1 (no margin).
    #[serde(default)]
    pub friction_factor: Option<Decimal>,
}
