//! What lies beyond the ends of the solved cells (Clawpack's boundary conditions).
//!
//! A whole interface is periodic. One sector of a symmetric scene is periodic too when
//! the scene repeats by a rotation (or a shift along x); when the sector is bounded by
//! two mirror lines of the shape instead, each end is a reflection: `r` and `eta` are even
//! about it, the slope `sigma = r_s` is odd, and no cells cross it.

/// The ends of the solved cells.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Ends {
    /// Cell `n` is cell `0` (a whole interface, or a rotational sector).
    #[default]
    Periodic,
    /// Each end is a mirror line of the shape, at the outer face of the first and of the
    /// last cell.
    Mirror,
}

/// How a field behaves under the reflection at a mirror end.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Parity {
    /// `r`, `eta`, `kf`: the ghost is the reflected cell's value.
    Even,
    /// `sigma = r_s`: the ghost is minus it.
    Odd,
}

impl Parity {
    /// The factor from a cell's value to its reflection's.
    fn sign(self) -> f64 {
        match self {
            Parity::Even => 1.0,
            Parity::Odd => -1.0,
        }
    }
}

/// Ghost cells on each side of the padded arrays: the limited slope of a cell next to
/// an end reads one cell beyond it, and the face at the far end reads that cell's slope.
pub const GHOSTS: usize = 2;

/// Copy `u` into `padded` (`padded[i + 2] = u[i]`) and fill the two ghosts each side.
pub fn pad(u: &[f64], padded: &mut [f64], ends: Ends, parity: Parity) {
    let n = u.len();
    debug_assert_eq!(padded.len(), n + 2 * GHOSTS);
    padded[GHOSTS..n + GHOSTS].copy_from_slice(u);
    fill_ghosts(padded, ends, parity);
}

/// The first four and the last four values of `u`'s padded array (`padded[0..4]` and
/// `padded[n..n + 4]`: the two ghosts and the two cells at each end) without copying the
/// cells between: a kernel that reads the cells in place takes the ends from here.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Edges {
    pub left: [f64; 4],
    pub right: [f64; 4],
}

impl Edges {
    /// For a field a kernel does not read.
    pub const ZERO: Edges = Edges {
        left: [0.0; 4],
        right: [0.0; 4],
    };
}

/// [`Edges`] of `u` (at least 2 cells): the ghosts' rule, which [`fill_ghosts`] (and so
/// [`pad`]) applies to a padded array.
pub fn edges(u: &[f64], ends: Ends, parity: Parity) -> Edges {
    let n = u.len();
    let (first, second, penultimate, last) = (u[0], u[1], u[n - 2], u[n - 1]);
    let (before, after) = match ends {
        Ends::Periodic => ([penultimate, last], [first, second]),
        Ends::Mirror => {
            let sign = parity.sign();
            (
                [sign * second, sign * first],
                [sign * last, sign * penultimate],
            )
        }
    };
    Edges {
        left: [before[0], before[1], first, second],
        right: [penultimate, last, after[0], after[1]],
    }
}

/// Fill the ghosts of a padded array whose interior (`padded[2..n + 2]`) is set.
pub fn fill_ghosts(padded: &mut [f64], ends: Ends, parity: Parity) {
    let n = padded.len() - 2 * GHOSTS;
    let e = edges(&padded[GHOSTS..n + GHOSTS], ends, parity);
    padded[..GHOSTS].copy_from_slice(&e.left[..GHOSTS]);
    padded[n + GHOSTS..].copy_from_slice(&e.right[GHOSTS..]);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn periodic_ghosts_wrap_and_mirror_ghosts_reflect() {
        let u = [1.0, 2.0, 3.0, 4.0];
        let mut p = [0.0; 8];
        pad(&u, &mut p, Ends::Periodic, Parity::Odd);
        assert_eq!(p, [3.0, 4.0, 1.0, 2.0, 3.0, 4.0, 1.0, 2.0]);
        pad(&u, &mut p, Ends::Mirror, Parity::Even);
        assert_eq!(p, [2.0, 1.0, 1.0, 2.0, 3.0, 4.0, 4.0, 3.0]);
        pad(&u, &mut p, Ends::Mirror, Parity::Odd);
        assert_eq!(p, [-2.0, -1.0, 1.0, 2.0, 3.0, 4.0, -4.0, -3.0]);
    }

    /// The edges are the padded array's ends, bit for bit, down to two cells.
    #[test]
    fn edges_are_the_padded_ends() {
        for n in [2, 3, 5, 8] {
            let u: Vec<f64> = (0..n).map(|i| 0.1 + (i as f64).sin()).collect();
            for ends in [Ends::Periodic, Ends::Mirror] {
                for parity in [Parity::Even, Parity::Odd] {
                    let mut p = vec![0.0; n + 2 * GHOSTS];
                    pad(&u, &mut p, ends, parity);
                    let e = edges(&u, ends, parity);
                    assert_eq!(e.left[..], p[..4], "{n} {ends:?} {parity:?}");
                    assert_eq!(e.right[..], p[n..], "{n} {ends:?} {parity:?}");
                }
            }
        }
    }
}
