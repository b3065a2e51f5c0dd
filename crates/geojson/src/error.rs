//! What can be wrong with a GeoJSON field or a geographic reference: [`GeoJsonError`], and for
//! one feature, [`FeatureProblem`] with the feature named by [`FeatureRef`].

use std::fmt;

/// A feature of the input, named for people: its position (1-based) and its `id` or `name`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FeatureRef {
    /// Position in the collection's `features`, 0-based (shown 1-based).
    pub index: usize,
    /// The feature's `id` property (or member), else its `name` property, if any.
    pub label: Option<String>,
}

impl fmt::Display for FeatureRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "feature {}", self.index + 1)?;
        match &self.label {
            Some(label) => write!(f, " (`{label}`)"),
            None => Ok(()),
        }
    }
}

/// Why one feature cannot be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FeatureProblem {
    /// The feature has `"geometry": null`: give it a Point or a Polygon.
    #[error("has no geometry (a node is a Point, an obstacle a Polygon)")]
    NoGeometry,
    /// The geometry is of a type datamule does not read (LineString, ...).
    #[error("has a {found} geometry; a node is a Point, an obstacle a Polygon or MultiPolygon")]
    UnsupportedGeometry {
        /// The GeoJSON type found.
        found: &'static str,
    },
    /// A Point without a `role` property.
    #[error("is a Point without a `role` property (`sensor`, `start` or `end`)")]
    MissingRole,
    /// A `role` that is none of `sensor`, `start`, `end` (or `obstacle` on a Polygon).
    #[error("has role `{0}`; a Point's role is `sensor`, `start` or `end`, a Polygon's `obstacle`")]
    UnknownRole(String),
    /// A Polygon with a node's role, or a Point with role `obstacle`.
    #[error("has role `{role}` but a {found} geometry")]
    RoleGeometry {
        /// The role written.
        role: String,
        /// The GeoJSON type found.
        found: &'static str,
    },
    /// A property of the wrong JSON type or out of range.
    #[error("property `{key}` must be {expected}, got {found}")]
    PropertyType {
        /// The property.
        key: String,
        /// What it must be.
        expected: &'static str,
        /// What was written (JSON).
        found: String,
    },
    /// A property a node of this role does not have (a typo?).
    #[error("has unknown property `{key}` for a {role} node (known: {known})")]
    UnknownProperty {
        /// The property.
        key: String,
        /// The node's role.
        role: &'static str,
        /// The properties this role reads.
        known: &'static str,
    },
    /// A polygon ring with fewer than three distinct vertices.
    #[error("polygon ring has {0} distinct vertices; an obstacle needs at least 3")]
    TooFewVertices(usize),
    /// A polygon ring whose last position differs from its first (RFC 7946, 3.1.6).
    #[error("polygon ring is not closed (its last position must equal its first)")]
    RingNotClosed,
    /// A polygon whose boundary crosses itself.
    #[error("polygon crosses itself: its edges {first} and {second} intersect")]
    SelfIntersecting {
        /// 1-based edge (vertex `first` to `first + 1`).
        first: usize,
        /// 1-based edge.
        second: usize,
    },
    /// A polygon with interior rings: an obstacle is the convex hull of its outer ring.
    #[error("polygon has {0} hole(s); holes are not supported (an obstacle is its convex hull)")]
    Holes(usize),
    /// A position with a non-finite coordinate.
    #[error("has a position that is not finite: {0:?}")]
    NotFinite(Vec<f64>),
    /// A longitude/latitude position out of range: probably metres without `--crs metres`.
    #[error(
        "position [{0}, {1}] is not a longitude/latitude (|lon| <= 180, |lat| <= 90); \
         for coordinates in metres declare a projected `crs` or import with `--crs metres`"
    )]
    NotLonLat(f64, f64),
    /// The feature declares a `crs` other than the collection's.
    #[error("declares crs `{found}` but the collection's is `{expected}` (mixed CRS)")]
    MixedCrs {
        /// The feature's crs.
        found: String,
        /// The collection's crs.
        expected: String,
    },
    /// Two nodes have the same id.
    #[error("has id `{0}`, already used by another node")]
    DuplicateId(String),
    /// The projection failed for a position.
    #[error("cannot project position [{0}, {1}]")]
    Projection(f64, f64),
}

/// Why a GeoJSON field cannot be imported or a plan cannot be exported.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeoJsonError {
    /// The text is not GeoJSON (or not JSON): fix it at the given line and column.
    #[error("{origin}:{line}:{column}: {message}")]
    Parse {
        /// The file name.
        origin: String,
        /// 1-based line (0 when unknown).
        line: usize,
        /// 1-based column (0 when unknown).
        column: usize,
        /// What the parser said.
        message: String,
    },
    /// The top-level object is a Feature or a Geometry, not a FeatureCollection.
    #[error("{origin}: the top-level object is a {found}; a field is a FeatureCollection")]
    NotFeatureCollection {
        /// The file name.
        origin: String,
        /// `Feature` or `Geometry`.
        found: &'static str,
    },
    /// One feature is not valid.
    #[error("{origin}: {feature} {problem}")]
    Feature {
        /// The file name.
        origin: String,
        /// Which feature.
        feature: FeatureRef,
        /// What is wrong.
        problem: FeatureProblem,
    },
    /// The collection's `crs` member is not one datamule reads.
    #[error("{origin}: {message}")]
    Crs {
        /// The file name.
        origin: String,
        /// What is wrong with it.
        message: String,
    },
    /// Something a scenario needs is missing (no sensor, no start or no end node).
    #[error("{origin}: no Point feature with role `{role}`; a field needs at least one")]
    Missing {
        /// The file name.
        origin: String,
        /// The missing role.
        role: &'static str,
    },
    /// An option is out of range (margin, radius, chord error).
    #[error("{name} must be {expected}, got {value}")]
    Option {
        /// The option.
        name: &'static str,
        /// Its range.
        expected: &'static str,
        /// The value given.
        value: f64,
    },
    /// A scenario's `geo` reference cannot be used (no origin for a transverse Mercator, a
    /// non-finite number) or a point cannot be mapped back.
    #[error("geographic reference: {0}")]
    Reference(String),
}
