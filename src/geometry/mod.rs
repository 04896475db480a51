//! Initial shapes of the tissue substrate and their sampling on a periodic grid.
//!
//! A shape is a periodic function `r(s)` of the interface parameter `s`:
//! the height `h(x)` of a trench (`s = x`) or the radius `R(θ)` of a pore (`s = θ`).
//! Corners are kept sharp: the grid samples `r` at cell centres and takes the slope
//! `σ = r_s` as the exact cell average `(r(s+) - r(s-)) / Δs`, which is what a
//! finite-volume scheme evolves and never smooths a vertex away.

pub mod outline;
mod pore;
mod quadrature;
mod trench;

pub use outline::{Outline, OutlineError, TracedFile};
pub use pore::{PoreShape, StarShapeError};

pub use trench::TrenchProfile;

/// Which parameterisation a shape uses (see `model`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// `y = h(x)`, periodic in `x`.
    Trench,
    /// `r = R(θ)` about a centre, periodic in `θ`.
    Pore,
}

crate::named! {
    /// The shapes of the manifests (and of the stored `shape` attribute).
    pub enum ShapeName as "shape" {
        Cosine = "cosine",
        Flat = "flat",
        PiecewiseLinear = "piecewise-linear",
        Circle = "circle",
        Semicircle = "semicircle",
        Polygon = "polygon",
        Triangle = "triangle",
        Square = "square",
        Hexagon = "hexagon",
        Cross = "cross",
        StarPolygon = "star-polygon",
        Outline = "outline",
    }
}

impl ShapeName {
    /// The parameterisation it uses: the three trench profiles are trenches, every other
    /// shape a pore.
    pub fn kind(self) -> Kind {
        match self {
            ShapeName::Cosine | ShapeName::Flat | ShapeName::PiecewiseLinear => Kind::Trench,
            _ => Kind::Pore,
        }
    }

    /// The `geometry` keys besides `shape` that it takes.
    pub fn keys(self) -> &'static [&'static str] {
        match self {
            ShapeName::Cosine => &["mean", "amplitude", "wavenumber", "period"],
            ShapeName::Flat => &["height", "period"],
            ShapeName::PiecewiseLinear => &["points", "period"],
            ShapeName::Circle | ShapeName::Semicircle => &["radius"],
            ShapeName::Polygon => &["sides", "perimeter", "side", "rotation"],
            ShapeName::Triangle | ShapeName::Square | ShapeName::Hexagon => {
                &["perimeter", "side", "rotation"]
            }
            ShapeName::Cross => &["arm_length", "width"],
            ShapeName::StarPolygon => &["vertices", "centre"],
            ShapeName::Outline => &["points", "file", "scale"],
        }
    }
}

/// `a`, `b` and every copy (shifted by whole periods) of the `breaks` strictly between
/// them, sorted: where a piecewise shape's arc length from `a` to `b` is cut so that each
/// part lies on one piece.
fn periodic_cuts(a: f64, b: f64, breaks: impl IntoIterator<Item = f64>, period: f64) -> Vec<f64> {
    let mut cuts = vec![a, b];
    for s in breaks {
        let mut t = s + ((a - s) / period).ceil() * period;
        while t < b {
            if t > a {
                cuts.push(t);
            }
            t += period;
        }
    }
    cuts.sort_by(f64::total_cmp);
    cuts
}

/// The parameterisation a stored shape name uses (a name this version does not know is
/// taken for a pore's).
pub fn kind_of_shape(name: &str) -> Kind {
    name.parse::<ShapeName>()
        .map_or(Kind::Pore, ShapeName::kind)
}

/// How often a shape repeats itself within its period: `r(s + period/c) = r(s)` for every
/// `c` that divides the order (any `c` for a circle or a flat trench).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Symmetry {
    Any,
    Order(usize),
}

impl Symmetry {
    /// The largest number of copies `c` of one sector that make up `cells` cells, each
    /// sector at least `min_cells` cells: `c` divides the order and `cells`.
    pub fn copies(self, cells: usize, min_cells: usize) -> usize {
        (1..=cells / min_cells.max(1))
            .rev()
            .find(|c| {
                cells % c == 0
                    && match self {
                        Symmetry::Any => true,
                        Symmetry::Order(n) => n % c == 0,
                    }
            })
            .unwrap_or(1)
    }
}

/// A closed or periodic substrate shape, `r(s)` on `[0, period)`.
pub trait Shape {
    /// The shape's own repetition within its period (a pore's rotational symmetry about
    /// its centre, a trench's repeats along x).
    fn symmetry(&self) -> Symmetry {
        Symmetry::Order(1)
    }
    /// One mirror line of the shape, `s_m` with `r(s_m + u) = r(s_m − u)` for every `u`,
    /// where the shape is known to have one; with a symmetry of order `n` the others
    /// follow every `period / 2n`.
    fn mirror_axis(&self) -> Option<f64> {
        None
    }
    fn kind(&self) -> Kind;
    fn period(&self) -> f64;
    /// The thickness function: `h(x)` or `R(θ)`.
    fn r(&self, s: f64) -> f64;
    /// The length of the curve between the parameters `a` and `b ≥ a`, exact (to
    /// round-off) through corners.
    fn arc_length(&self, a: f64, b: f64) -> f64;
    /// Centre of the polar parameterisation (pores); the origin for trenches.
    fn centre(&self) -> [f64; 2] {
        [0.0, 0.0]
    }
}

/// Cell-centred periodic grid on `[0, period)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    pub cells: usize,
    pub period: f64,
    /// Cell width `Δs`.
    pub ds: f64,
}

impl Grid {
    pub fn new(cells: usize, period: f64) -> Self {
        Grid {
            cells,
            period,
            ds: period / cells as f64,
        }
    }
    /// Cell centre `s_i = (i + 1/2) Δs`: symmetric under `s -> period - s` for any
    /// cell count, and under `s -> period/2 - s` for an even one, so that mirror
    /// symmetric shapes are sampled mirror symmetrically.
    pub fn centre(&self, i: usize) -> f64 {
        (i as f64 + 0.5) * self.ds
    }
    pub fn centres(&self) -> Vec<f64> {
        (0..self.cells).map(|i| self.centre(i)).collect()
    }
}

/// A shape sampled on a grid: `r` at cell centres, `sigma = r_s` as exact cell averages.
#[derive(Clone, Debug)]
pub struct Sampled {
    pub r: Vec<f64>,
    pub sigma: Vec<f64>,
    /// Where asked for ([`Sampled::with_arcs`]), each cell's exact arc length over its
    /// width: the exact cell average of the metric `g`, from which a finite-volume
    /// scheme can start its cells.
    pub arc: Option<Vec<f64>>,
}

impl Sampled {
    /// The same sample with each cell's exact arc length ([`Shape::arc_length`]) over
    /// the grid shifted by `origin`, as [`sample_from`].
    pub fn with_arcs(mut self, shape: &dyn Shape, grid: &Grid, origin: f64) -> Self {
        let face = |i: usize| origin + i as f64 * grid.ds;
        self.arc = Some(
            (0..grid.cells)
                .map(|i| shape.arc_length(face(i), face(i + 1)) / grid.ds)
                .collect(),
        );
        self
    }
}

pub fn sample(shape: &dyn Shape, grid: &Grid) -> Sampled {
    sample_from(shape, grid, 0.0)
}

/// [`sample`] of the shape shifted by `origin`: the grid's `s` is the shape's `origin + s`
/// (one sector of a symmetric shape that starts at a mirror line).
pub fn sample_from(shape: &dyn Shape, grid: &Grid, origin: f64) -> Sampled {
    let n = grid.cells;
    let faces: Vec<f64> = (0..=n)
        .map(|i| shape.r(origin + i as f64 * grid.ds))
        .collect();
    let r = (0..n).map(|i| shape.r(origin + grid.centre(i))).collect();
    let sigma = (0..n)
        .map(|i| (faces[i + 1] - faces[i]) / grid.ds)
        .collect();
    Sampled {
        r,
        sigma,
        arc: None,
    }
}

/// The substrate of one run: a trench profile, a pore shape, or a pore known only by an
/// outline that is not star-shaped.
#[derive(Clone, Debug, PartialEq)]
pub enum Substrate {
    Trench(TrenchProfile),
    Pore(PoreShape),
    /// Only `scheme: curve` runs it: no centre sees all of it, so it has no `R(θ)`.
    Outline(OutlinePore),
}

/// A pore given by an outline that is not star-shaped about its centroid.
#[derive(Clone, Debug, PartialEq)]
pub struct OutlinePore {
    pub outline: Outline,
    /// The outline file it was traced from, if any.
    pub traced: Option<std::sync::Arc<TracedFile>>,
}

impl Substrate {
    /// The interface as a graph over a parameter (`h(x)`, `R(θ)`), which `kt` and `fd`
    /// solve on; `None` for an outline that is not one.
    pub fn shape(&self) -> Option<&dyn Shape> {
        match self {
            Substrate::Trench(t) => Some(t),
            Substrate::Pore(p) => Some(p),
            Substrate::Outline(_) => None,
        }
    }

    /// The period of the interface's parameter (one turn for every pore).
    pub fn period(&self) -> f64 {
        self.shape().map_or(std::f64::consts::TAU, |s| s.period())
    }

    /// The symmetry a reduction may use (none known for a general outline).
    pub fn symmetry(&self) -> Symmetry {
        self.shape().map_or(Symmetry::Order(1), |s| s.symmetry())
    }

    /// The outline file the pore was traced from, if any.
    pub fn traced(&self) -> Option<&TracedFile> {
        match self {
            Substrate::Pore(p) => p.traced.as_deref(),
            Substrate::Outline(o) => o.traced.as_deref(),
            Substrate::Trench(_) => None,
        }
    }
}
