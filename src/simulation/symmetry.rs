//! Symmetry reduction: a symmetric scene solved on one sector, periodic or between
//! mirror lines, and unfolded into the whole interface.

use super::RunSpec;
use crate::geometry::Symmetry;

/// How one solved sector makes up the whole interface of `cells` cells.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Reduction {
    /// Rotational (or, along a trench, translational) copies of the unfolded sector.
    pub copies: usize,
    /// The solved cells are half of each copy, between two mirror lines; the other half
    /// is their reflection.
    pub mirror: bool,
    /// The whole interface's face at which the solved cells start (a mirror line).
    pub offset: usize,
}

impl Reduction {
    pub const NONE: Reduction = Reduction {
        copies: 1,
        mirror: false,
        offset: 0,
    };
    /// How many solved sectors make up the interface.
    pub fn factor(self) -> usize {
        self.copies * if self.mirror { 2 } else { 1 }
    }

    /// The whole interface's values of an even field (every field a view holds) from
    /// the solved sector's: reflected into its mirror half, repeated, and turned to start
    /// at `offset`.
    pub(super) fn unfold(self, sector: &[f64]) -> Vec<f64> {
        if self.factor() == 1 {
            return sector.to_vec();
        }
        let mut one = sector.to_vec();
        if self.mirror {
            one.extend(sector.iter().rev());
        }
        let mut whole = one.repeat(self.copies);
        whole.rotate_right(self.offset);
        whole
    }
}

/// How a run's interface is reduced: not at all unless the manifest asks for
/// `symmetry: true` and the shape repeats itself (a circle, a regular n-gon, a cross, a
/// cosine of wavenumber k, a flat trench) or has mirror lines (those and the semicircle).
/// The initial density is uniform, so the whole state keeps the shape's symmetry and one
/// sector with periodic or mirror ends is exact. Mirror ends are `kt`'s (the `fd` scheme
/// keeps periodic stencils), and need a mirror line on a face of the grid; among the
/// reductions that leave at least [`crate::numerics::MIN_CELLS`] solved cells the largest wins.
pub fn symmetry_reduction(spec: &RunSpec) -> Reduction {
    if !spec.numerics.symmetry {
        return Reduction::NONE;
    }
    let Some(shape) = spec.substrate.shape() else {
        return Reduction::NONE;
    };
    let cells = spec.numerics.cells;
    let symmetry = shape.symmetry();
    let order = match symmetry {
        // Any rotation: as many copies as the cells allow; a mirror would gain nothing.
        Symmetry::Any => {
            return Reduction {
                copies: symmetry.copies(cells, crate::numerics::MIN_CELLS),
                mirror: false,
                offset: 0,
            }
        }
        Symmetry::Order(n) => n.max(1),
    };
    // A mirror line on a face of the whole grid: one of s_m + k period / 2n.
    let offset = shape
        .mirror_axis()
        .filter(|_| spec.numerics.scheme.finite_volume())
        .and_then(|axis| {
            (0..2 * order).find_map(|k| {
                let s = axis + k as f64 * shape.period() / (2 * order) as f64;
                let face = s / shape.period() * cells as f64;
                let j = face.round();
                ((face - j).abs() < 1e-9).then(|| j.rem_euclid(cells as f64) as usize)
            })
        });
    let mut best = Reduction::NONE;
    for copies in
        (1..=cells / crate::numerics::MIN_CELLS).filter(|c| cells % c == 0 && order % c == 0)
    {
        let sector = cells / copies;
        let candidate = match offset {
            Some(offset) if sector % 2 == 0 && sector / 2 >= crate::numerics::MIN_CELLS => {
                Reduction {
                    copies,
                    mirror: true,
                    offset,
                }
            }
            _ => Reduction {
                copies,
                mirror: false,
                offset: 0,
            },
        };
        if candidate.factor() > best.factor() {
            best = candidate;
        }
    }
    best
}

/// How many solved sectors make up the run's interface (see [`symmetry_reduction`]).
pub fn symmetry_copies(spec: &RunSpec) -> usize {
    symmetry_reduction(spec).factor()
}
