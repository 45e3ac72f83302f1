//! The task: a part, the friction at each palm, the palms' usable lengths, and the start and
//! goal resting edges (docs/MECHANICS.md §9), read exactly from JSON and validated.
//!
//! ```
//! use twopalm::task::Task;
//! let json = r#"{
//!   "part": { "vertices_mm": [[0, 0], [83, 0], [83, 18], [0, 18]] },
//!   "friction": { "palm1": 0.287, "palm2": 0.810 },
//!   "start_edge": 0,
//!   "goal_edge": 3
//! }"#;
//! let task = Task::from_json(json, "block").unwrap();
//! assert_eq!(task.friction[0].to_string(), "287/1000");
//! assert!(task.part.edge_stability(3).stable);
//! assert!(Task::from_json(&json.replace("0.287", "-1"), "block").is_err());
//! ```

mod file;
mod part;

use std::path::Path;

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{Signed, Zero};

pub(crate) use file::{object, objects, optional_object, Object};
pub use file::{
    Decimal, MarginsFile, PartFile, PerPalm, TableFile, TaskFile, MAX_DECIMAL_EXPONENT, XY,
};
pub use part::{EdgeStability, Part, Point, BARELY_STABLE_DEG};

/// The most vertices a part may have.
pub const MAX_VERTICES: usize = 1000;
/// The largest coordinate magnitude, mm (100 m).
pub const MAX_COORDINATE_MM: i64 = 100_000;
/// The largest angle magnitude accepted from input (scene files, the command line), degrees:
/// ten turns. Far beyond it an angle reduced in f64 would lose its meaning (10³⁰° is no angle).
pub const MAX_ANGLE_DEG: i64 = 3600;
/// The largest friction coefficient accepted.
pub const MAX_FRICTION: i64 = 10;
/// The default usable palm length, mm (the paper gives no size).
pub const DEFAULT_PALM_LENGTH_MM: i64 = 100;
/// The default TILT margin past palm 1's friction angle, degrees (the paper's choice).
pub const DEFAULT_TILT_MARGIN_DEG: i64 = 3;

/// Why a task could not be read.
#[derive(Debug, thiserror::Error)]
pub enum TaskError {
    /// The file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The path as given.
        path: String,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The JSON is malformed, or a field has the wrong type or an unreadable number.
    #[error("{field}: {message}")]
    Json {
        /// The field's path, such as `part.vertices_mm[2][0]`, or `(document)`.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// The JSON is well formed but the task is not valid.
    #[error("{field}: {reason}")]
    Invalid {
        /// The field at fault.
        field: String,
        /// What is wrong, and what is expected.
        reason: String,
    },
}

impl TaskError {
    /// The field the error names.
    pub fn field(&self) -> &str {
        match self {
            TaskError::Io { .. } => "(file)",
            TaskError::Json { field, .. } | TaskError::Invalid { field, .. } => field,
        }
    }

    pub(crate) fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Self {
        TaskError::Invalid {
            field: field.into(),
            reason: reason.into(),
        }
    }
}

/// Planning margins, validated.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Margins {
    /// How far past palm 1's friction angle the TILT goes, degrees.
    pub tilt_deg: BigRational,
    /// Angular distance every planned configuration keeps from a label boundary, degrees.
    pub boundary_deg: BigRational,
    /// Labels must hold for friction between `μ / f` and `μ · f`.
    pub friction_factor: BigRational,
}

/// A validated task.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Task {
    /// A short name for reports.
    pub name: String,
    /// Free text from the file.
    pub description: Option<String>,
    /// The part.
    pub part: Part,
    /// μ₁ and μ₂, the friction coefficients at palm 1 and palm 2. Exact.
    pub friction: [BigRational; 2],
    /// Usable length of each palm, mm. Exact.
    pub palm_length_mm: [BigRational; 2],
    /// The start edge: the part rests on palm 1 on it.
    pub start_edge: usize,
    /// The goal edge.
    pub goal_edge: usize,
    /// Planning margins.
    pub margins: Margins,
    /// The table the part starts on, when it does not start on palm 1.
    pub table: Option<Table>,
}

/// A fixed horizontal table the part starts lying on, validated.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Table {
    /// Coulomb friction between the part and the table. Exact.
    pub mu: BigRational,
    /// The gap between the table's edge and the part's nearest point at the start, mm. Exact.
    pub x_mm: BigRational,
}

/// The default [`Table::x_mm`], mm.
pub const DEFAULT_TABLE_X_MM: i64 = 20;

impl Table {
    fn from_file(file: &TableFile) -> Result<Table, TaskError> {
        let mu = check_friction("table.mu", &file.mu.0)?;
        let x_mm = match &file.x_mm {
            None => int(DEFAULT_TABLE_X_MM),
            Some(x) if x.0.is_negative() || x.0 > int(MAX_COORDINATE_MM) => {
                return Err(TaskError::invalid(
                    "table.x_mm",
                    format!(
                        "the part's distance from the table's edge must be between 0 and \
                         {MAX_COORDINATE_MM} mm, got {}",
                        decimal_text(&x.0)
                    ),
                ))
            }
            Some(x) => x.0.clone(),
        };
        Ok(Table { mu, x_mm })
    }
}

fn int(n: i64) -> BigRational {
    BigRational::from_integer(BigInt::from(n))
}

impl Task {
    /// Reads and validates a task file.
    pub fn load(path: &Path) -> Result<Task, TaskError> {
        let text = read_file(path)?;
        let default_name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "task".to_string());
        Task::from_json(&text, &default_name)
    }

    /// Parses and validates task JSON; `default_name` is used when the file has no `name`.
    pub fn from_json(text: &str, default_name: &str) -> Result<Task, TaskError> {
        let file::Object(file) = parse_json(text)?;
        Task::from_file(file, default_name)
    }

    /// Validates a parsed task file.
    pub fn from_file(file: TaskFile, default_name: &str) -> Result<Task, TaskError> {
        let part = Part::from_file(&file.part)?;
        let friction = [
            check_friction("friction.palm1", &file.friction.palm1.0)?,
            check_friction("friction.palm2", &file.friction.palm2.0)?,
        ];
        let palm_length_mm = match &file.palm_length_mm {
            Some(p) => [
                check_length("palm_length_mm.palm1", &p.palm1.0)?,
                check_length("palm_length_mm.palm2", &p.palm2.0)?,
            ],
            None => [int(DEFAULT_PALM_LENGTH_MM), int(DEFAULT_PALM_LENGTH_MM)],
        };
        let n = part.len();
        for (field, k) in [
            ("start_edge", file.start_edge),
            ("goal_edge", file.goal_edge),
        ] {
            if k >= n {
                return Err(TaskError::invalid(
                    field,
                    format!("edge {k} does not exist: the part has edges 0 to {}", n - 1),
                ));
            }
            let s = part.edge_stability(k);
            if !s.stable {
                let where_ = if s.class() == "balanced" {
                    "projects exactly onto one of its ends".to_string()
                } else {
                    format!("projects {:.3} mm outside it", -s.margin_mm)
                };
                return Err(TaskError::invalid(
                    field,
                    format!(
                        "edge {k} is {}: the centre of mass {where_}, so the part cannot rest on it",
                        s.class(),
                    ),
                ));
            }
        }
        if file.start_edge == file.goal_edge {
            return Err(TaskError::invalid(
                "goal_edge",
                format!(
                    "equals start_edge ({}): there is nothing to reorient",
                    file.start_edge
                ),
            ));
        }
        let margins = validate_margins(file.margins.as_ref())?;
        let table = file.table.as_ref().map(Table::from_file).transpose()?;
        Ok(Task {
            name: file.name.unwrap_or_else(|| default_name.to_string()),
            description: file.description,
            part,
            friction,
            palm_length_mm,
            start_edge: file.start_edge,
            goal_edge: file.goal_edge,
            margins,
            table,
        })
    }
}

/// Parses JSON into `T`, naming the field of any error (`part.vertices_mm[2][0]`) or
/// `(document)` for errors of the document as a whole.
pub fn parse_json<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, TaskError> {
    let de = &mut serde_json::Deserializer::from_str(text);
    let value = serde_path_to_error::deserialize(&mut *de).map_err(|e| {
        let field = field_name(e.path());
        let inner = e.into_inner();
        let message = if inner.is_eof() {
            format!("the JSON ends too early ({inner}); is the file truncated?")
        } else {
            inner.to_string()
        };
        TaskError::Json { field, message }
    })?;
    // Only whitespace may follow the document: `{…} }` is a damaged file, not a task.
    de.end().map_err(|e| TaskError::Json {
        field: "(document)".into(),
        message: e.to_string(),
    })?;
    Ok(value)
}

/// A JSON path as an error names it: `part.vertices_mm[2][0]`; `(document)` for the document
/// as a whole; `?` for a key that could not be read; `""` for the empty key.
fn field_name(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut out = String::new();
    for segment in path.iter() {
        match segment {
            Segment::Seq { index } => out.push_str(&format!("[{index}]")),
            Segment::Map { key } | Segment::Enum { variant: key } => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(if key.is_empty() { "\"\"" } else { key });
            }
            Segment::Unknown => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push('?');
            }
        }
    }
    match out.as_str() {
        "" | "?" => "(document)".to_string(),
        _ => out,
    }
}

/// Reads a file to text, with the path in the error.
pub fn read_file(path: &Path) -> Result<String, TaskError> {
    std::fs::read_to_string(path).map_err(|source| TaskError::Io {
        path: path.display().to_string(),
        source,
    })
}

impl Part {
    /// Validates a part as written in a file: a strictly convex counter-clockwise polygon, the
    /// centre of mass strictly inside, a positive inertia. Errors name fields under `part.`.
    pub fn from_file(file: &PartFile) -> Result<Part, TaskError> {
        let xy = |XY([x, y]): &XY| [x.0.clone(), y.0.clone()];
        Part::from_vertices(
            file.vertices_mm.iter().map(xy).collect(),
            file.center_of_mass_mm.as_ref().map(xy),
            file.inertia_mm2.as_ref().map(|d| d.0.clone()),
        )
    }

    /// Validates a part given exactly: vertices in mm, counter-clockwise and strictly convex;
    /// the centre of mass (default: the centroid) strictly inside; the inertia about it per unit
    /// mass (default: the uniform polygon's) positive.
    pub fn from_vertices(
        vertices: Vec<Point>,
        center_of_mass: Option<Point>,
        inertia_mm2: Option<BigRational>,
    ) -> Result<Part, TaskError> {
        validate_vertices(&vertices)?;
        if let Some(c) = &center_of_mass {
            check_coordinate("part.center_of_mass_mm", c)?;
            check_inside(&vertices, c)?;
        }
        if let Some(i) = &inertia_mm2 {
            if !i.is_positive() {
                return Err(TaskError::invalid(
                    "part.inertia_mm2",
                    format!("must be positive, got {i}"),
                ));
            }
        }
        Ok(Part::new(vertices, center_of_mass, inertia_mm2))
    }
}

fn check_coordinate(field: &str, p: &Point) -> Result<(), TaskError> {
    let bound = int(MAX_COORDINATE_MM);
    for (axis, c) in ["x", "y"].iter().zip(p) {
        if c.abs() > bound {
            return Err(TaskError::invalid(
                field,
                format!(
                    "{axis} = {} mm exceeds the bound of {MAX_COORDINATE_MM} mm",
                    decimal_text(c)
                ),
            ));
        }
    }
    Ok(())
}

/// A rational as short decimal text for messages.
fn decimal_text(x: &BigRational) -> String {
    let f = num_traits::ToPrimitive::to_f64(x).unwrap_or(f64::NAN);
    if !f.is_finite() {
        return format!(
            "a number of {} digits",
            x.to_integer().abs().to_string().len()
        );
    }
    if f.abs() >= 1e6 || (f != 0.0 && f.abs() < 1e-3) {
        format!("{f:e}")
    } else {
        format!("{f}")
    }
}

fn cross3(a: &Point, b: &Point, c: &Point) -> BigRational {
    (&b[0] - &a[0]) * (&c[1] - &a[1]) - (&b[1] - &a[1]) * (&c[0] - &a[0])
}

/// The half-plane of a direction, for exact angular order: 0 for angles in [0, π), 1 otherwise.
fn half(d: &Point) -> u8 {
    if d[1].is_positive() || d[1].is_zero() && d[0].is_positive() {
        0
    } else {
        1
    }
}

fn validate_vertices(v: &[Point]) -> Result<(), TaskError> {
    const FIELD: &str = "part.vertices_mm";
    let n = v.len();
    if n < 3 {
        return Err(TaskError::invalid(
            FIELD,
            format!("a part needs at least 3 vertices, got {n}"),
        ));
    }
    if n > MAX_VERTICES {
        return Err(TaskError::invalid(
            FIELD,
            format!("at most {MAX_VERTICES} vertices are accepted, got {n}"),
        ));
    }
    for (i, p) in v.iter().enumerate() {
        check_coordinate(&format!("{FIELD}[{i}]"), p)?;
    }
    for i in 0..n {
        let j = (i + 1) % n;
        if v[i] == v[j] {
            return Err(TaskError::invalid(
                format!("{FIELD}[{j}]"),
                format!("repeats vertex {i}"),
            ));
        }
    }
    let turns: Vec<BigRational> = (0..n)
        .map(|i| cross3(&v[(i + n - 1) % n], &v[i], &v[(i + 1) % n]))
        .collect();
    if let Some(i) = turns.iter().position(Zero::is_zero) {
        return Err(TaskError::invalid(
            format!("{FIELD}[{i}]"),
            format!(
                "is collinear with its neighbours {} and {}; remove it",
                (i + n - 1) % n,
                (i + 1) % n
            ),
        ));
    }
    if turns.iter().all(Signed::is_negative) {
        return Err(TaskError::invalid(
            FIELD,
            "the vertices are clockwise; list them counter-clockwise",
        ));
    }
    if let Some(i) = turns.iter().position(Signed::is_negative) {
        return Err(TaskError::invalid(
            format!("{FIELD}[{i}]"),
            "the polygon is not convex: it turns clockwise at this vertex",
        ));
    }
    // All turns are left turns; the polygon is simple exactly when the edge directions wind
    // once around the circle, i.e. their angle wraps past 0 exactly once.
    let edges: Vec<Point> = (0..n)
        .map(|i| [&v[(i + 1) % n][0] - &v[i][0], &v[(i + 1) % n][1] - &v[i][1]])
        .collect();
    let wraps = (0..n)
        .filter(|&i| {
            let (a, b) = (&edges[i], &edges[(i + 1) % n]);
            // b's angle in [0, 2π) is below a's: this left turn passed the 0 direction.
            half(b) < half(a) || half(b) == half(a) && (&b[0] * &a[1] - &b[1] * &a[0]).is_positive()
        })
        .count();
    if wraps != 1 {
        return Err(TaskError::invalid(
            FIELD,
            format!(
                "the polygon winds {wraps} times around its interior; it must be simple and convex"
            ),
        ));
    }
    Ok(())
}

fn check_inside(v: &[Point], c: &Point) -> Result<(), TaskError> {
    let n = v.len();
    for i in 0..n {
        if !cross3(&v[i], &v[(i + 1) % n], c).is_positive() {
            return Err(TaskError::invalid(
                "part.center_of_mass_mm",
                format!(
                    "must lie strictly inside the part, but it is not strictly left of edge {i}"
                ),
            ));
        }
    }
    Ok(())
}

/// Checks a friction coefficient: positive and at most [`MAX_FRICTION`].
pub fn check_friction(field: &str, mu: &BigRational) -> Result<BigRational, TaskError> {
    if !mu.is_positive() {
        return Err(TaskError::invalid(
            field,
            format!("friction must be positive, got {}", decimal_text(mu)),
        ));
    }
    if mu > &int(MAX_FRICTION) {
        return Err(TaskError::invalid(
            field,
            format!(
                "friction {} is absurd: at most {MAX_FRICTION} is accepted",
                decimal_text(mu)
            ),
        ));
    }
    Ok(mu.clone())
}

fn check_length(field: &str, l: &BigRational) -> Result<BigRational, TaskError> {
    if !l.is_positive() || l > &int(MAX_COORDINATE_MM) {
        return Err(TaskError::invalid(
            field,
            format!(
                "a palm length must be positive and at most {MAX_COORDINATE_MM} mm, got {}",
                decimal_text(l)
            ),
        ));
    }
    Ok(l.clone())
}

fn validate_margins(m: Option<&MarginsFile>) -> Result<Margins, TaskError> {
    let get = |x: Option<&Option<Decimal>>| x.and_then(|d| d.as_ref()).map(|d| d.0.clone());
    let d = Margins::default();
    let tilt = get(m.map(|m| &m.tilt_deg)).unwrap_or(d.tilt_deg);
    let boundary = get(m.map(|m| &m.boundary_deg)).unwrap_or(d.boundary_deg);
    let factor = get(m.map(|m| &m.friction_factor)).unwrap_or(d.friction_factor);
    Margins::new(tilt, boundary, factor)
}

impl Default for Margins {
    /// The paper's TILT margin ([`DEFAULT_TILT_MARGIN_DEG`]), no boundary margin, no friction
    /// factor.
    fn default() -> Self {
        Margins {
            tilt_deg: int(DEFAULT_TILT_MARGIN_DEG),
            boundary_deg: BigRational::zero(),
            friction_factor: int(1),
        }
    }
}

impl Margins {
    /// Validated margins: the tilt strictly between 0° and 45°, the boundary margin in
    /// [0°, 10°), the friction factor in [1, 2]. Errors name the task-file field.
    pub fn new(
        tilt: BigRational,
        boundary: BigRational,
        factor: BigRational,
    ) -> Result<Margins, TaskError> {
        if !tilt.is_positive() || tilt >= int(45) {
            return Err(TaskError::invalid(
                "margins.tilt_deg",
                format!(
                    "must be between 0 and 45 degrees (exclusive), got {}",
                    decimal_text(&tilt)
                ),
            ));
        }
        if boundary.is_negative() || boundary >= int(10) {
            return Err(TaskError::invalid(
                "margins.boundary_deg",
                format!(
                    "must be at least 0 and below 10 degrees, got {}",
                    decimal_text(&boundary)
                ),
            ));
        }
        if factor < int(1) || factor > int(2) {
            return Err(TaskError::invalid(
                "margins.friction_factor",
                format!("must be between 1 and 2, got {}", decimal_text(&factor)),
            ));
        }
        Ok(Margins {
            tilt_deg: tilt,
            boundary_deg: boundary,
            friction_factor: factor,
        })
    }
}
