//! Tridiagonal solves for implicit diffusion: periodic (cyclic) on a closed interface or
//! a rotational sector, plain on a sector between mirror lines.

/// Scratch space for [`solve_periodic`], reused between steps.
#[derive(Clone, Debug, Default)]
pub struct CyclicWorkspace {
    c_prime: Vec<f64>,
    z: Vec<f64>,
    u: Vec<f64>,
    b_mod: Vec<f64>,
}

/// Solve `a_i x_{i−1} + b_i x_i + c_i x_{i+1} = d_i` for `i = 0..n` with periodic
/// wrap (`x_{−1} = x_{n−1}`, `x_n = x_0`), by the Sherman–Morrison correction of one
/// Thomas sweep. Needs `n ≥ 3` and a diagonally dominant matrix (as implicit diffusion
/// gives). The solution overwrites `d`.
pub fn solve_periodic(a: &[f64], b: &[f64], c: &[f64], d: &mut [f64], ws: &mut CyclicWorkspace) {
    let n = d.len();
    assert!(n >= 3, "cyclic tridiagonal solve needs at least 3 unknowns");
    ws.c_prime.resize(n, 0.0);
    ws.z.resize(n, 0.0);
    ws.u.resize(n, 0.0);
    ws.b_mod.resize(n, 0.0);
    // A = T + u vᵀ with u = (γ, 0, …, 0, c_{n−1}), v = (1, 0, …, 0, a_0/γ).
    let gamma = -b[0];
    ws.b_mod.copy_from_slice(b);
    ws.b_mod[0] -= gamma;
    ws.b_mod[n - 1] -= c[n - 1] * a[0] / gamma;
    ws.u.iter_mut().for_each(|x| *x = 0.0);
    ws.u[0] = gamma;
    ws.u[n - 1] = c[n - 1];
    ws.z.copy_from_slice(&ws.u);
    thomas_two(a, &ws.b_mod, c, d, &mut ws.z, &mut ws.c_prime);
    let vx = d[0] + a[0] / gamma * d[n - 1];
    let vz = ws.z[0] + a[0] / gamma * ws.z[n - 1];
    let factor = vx / (1.0 + vz);
    for (x, z) in d.iter_mut().zip(&ws.z) {
        *x -= factor * z;
    }
}

/// Solve `a_i x_{i−1} + b_i x_i + c_i x_{i+1} = d_i` for `i = 0..n` with no wrap
/// (`a[0]` and `c[n−1]` are ignored), by one Thomas sweep; same needs as
/// [`solve_periodic`]. The solution overwrites `d`.
pub fn solve(a: &[f64], b: &[f64], c: &[f64], d: &mut [f64], ws: &mut CyclicWorkspace) {
    ws.c_prime.resize(d.len(), 0.0);
    thomas(a, b, c, d, &mut ws.c_prime);
}

/// A cyclic tridiagonal matrix factored once for several right-hand sides (same method
/// as [`solve_periodic`]: Sherman–Morrison on one Thomas factorisation), so that each
/// solve is two sweeps of multiplications with no division.
#[derive(Clone, Debug, Default)]
pub struct CyclicFactor {
    a: Vec<f64>,
    c_prime: Vec<f64>,
    inv_pivot: Vec<f64>,
    z: Vec<f64>,
    /// `a_0 / γ`, the last entry of the correction's `v`.
    v_last: f64,
    /// `1 + v·z`.
    denominator: f64,
}

impl CyclicFactor {
    /// Factor `a_i x_{i−1} + b_i x_i + c_i x_{i+1}` with periodic wrap; same needs as
    /// [`solve_periodic`].
    pub fn factor(&mut self, a: &[f64], b: &[f64], c: &[f64]) {
        let n = b.len();
        assert!(n >= 3, "cyclic tridiagonal solve needs at least 3 unknowns");
        self.a.clear();
        self.a.extend_from_slice(a);
        self.c_prime.resize(n, 0.0);
        self.inv_pivot.resize(n, 0.0);
        self.z.resize(n, 0.0);
        let gamma = -b[0];
        let b_at = |i: usize| {
            if i == 0 {
                b[0] - gamma
            } else if i == n - 1 {
                b[n - 1] - c[n - 1] * a[0] / gamma
            } else {
                b[i]
            }
        };
        self.inv_pivot[0] = 1.0 / b_at(0);
        self.c_prime[0] = c[0] * self.inv_pivot[0];
        for i in 1..n {
            self.inv_pivot[i] = 1.0 / (b_at(i) - a[i] * self.c_prime[i - 1]);
            self.c_prime[i] = c[i] * self.inv_pivot[i];
        }
        self.v_last = a[0] / gamma;
        self.z.iter_mut().for_each(|x| *x = 0.0);
        self.z[0] = gamma;
        self.z[n - 1] = c[n - 1];
        let mut z = std::mem::take(&mut self.z);
        self.sweep(&mut z);
        self.denominator = 1.0 + z[0] + self.v_last * z[n - 1];
        self.z = z;
    }

    /// Solve for `d` in place.
    pub fn solve(&self, d: &mut [f64]) {
        let n = d.len();
        self.sweep(d);
        let factor = (d[0] + self.v_last * d[n - 1]) / self.denominator;
        for (x, z) in d.iter_mut().zip(&self.z) {
            *x -= factor * z;
        }
    }

    fn sweep(&self, d: &mut [f64]) {
        let n = d.len();
        d[0] *= self.inv_pivot[0];
        for i in 1..n {
            d[i] = (d[i] - self.a[i] * d[i - 1]) * self.inv_pivot[i];
        }
        for i in (0..n - 1).rev() {
            d[i] -= self.c_prime[i] * d[i + 1];
        }
    }
}

/// [`thomas`] for two right-hand sides `d` and `z` of one matrix at once, each the same
/// numbers as its own sweep: the pivots, a division each on the sweep's critical path,
/// are computed once for both.
fn thomas_two(a: &[f64], b: &[f64], c: &[f64], d: &mut [f64], z: &mut [f64], c_prime: &mut [f64]) {
    let n = d.len();
    c_prime[0] = c[0] / b[0];
    d[0] /= b[0];
    z[0] /= b[0];
    for i in 1..n {
        let m = 1.0 / (b[i] - a[i] * c_prime[i - 1]);
        c_prime[i] = c[i] * m;
        d[i] = (d[i] - a[i] * d[i - 1]) * m;
        z[i] = (z[i] - a[i] * z[i - 1]) * m;
    }
    for i in (0..n - 1).rev() {
        d[i] -= c_prime[i] * d[i + 1];
        z[i] -= c_prime[i] * z[i + 1];
    }
}

/// Non-periodic Thomas algorithm; `a[0]` and `c[n−1]` are ignored.
fn thomas(a: &[f64], b: &[f64], c: &[f64], d: &mut [f64], c_prime: &mut [f64]) {
    let n = d.len();
    c_prime[0] = c[0] / b[0];
    d[0] /= b[0];
    for i in 1..n {
        let m = 1.0 / (b[i] - a[i] * c_prime[i - 1]);
        c_prime[i] = c[i] * m;
        d[i] = (d[i] - a[i] * d[i - 1]) * m;
    }
    for i in (0..n - 1).rev() {
        d[i] -= c_prime[i] * d[i + 1];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A diagonally dominant tridiagonal matrix of `n` rows, as `(a, b, c)`.
    fn dominant(n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let a = (0..n).map(|i| -0.3 - 0.01 * i as f64).collect();
        let b = (0..n).map(|i| 1.5 + 0.1 * (i % 4) as f64).collect();
        let c = (0..n).map(|i| -0.2 + 0.02 * (i % 3) as f64).collect();
        (a, b, c)
    }

    #[test]
    fn solves_a_plain_tridiagonal_system_ignoring_the_corners() {
        let n = 9;
        let a: Vec<f64> = (0..n).map(|i| -0.4 + 0.03 * i as f64).collect();
        let c: Vec<f64> = (0..n).map(|i| -0.25 - 0.01 * (i % 2) as f64).collect();
        let b: Vec<f64> = (0..n).map(|i| 1.2 + 0.05 * (i % 3) as f64).collect();
        let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.9).cos()).collect();
        let mut d: Vec<f64> = (0..n)
            .map(|i| {
                let left = if i > 0 { a[i] * x[i - 1] } else { 0.0 };
                let right = if i + 1 < n { c[i] * x[i + 1] } else { 0.0 };
                left + b[i] * x[i] + right
            })
            .collect();
        solve(&a, &b, &c, &mut d, &mut CyclicWorkspace::default());
        for (got, want) in d.iter().zip(&x) {
            assert!((got - want).abs() < 1e-13);
        }
    }

    #[test]
    fn a_factored_cyclic_matrix_solves_like_solve_periodic() {
        let n = 11;
        let (a, b, c) = dominant(n);
        let mut f = CyclicFactor::default();
        f.factor(&a, &b, &c);
        for k in 0..3 {
            let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7 + k as f64).sin()).collect();
            let d: Vec<f64> = (0..n)
                .map(|i| a[i] * x[(i + n - 1) % n] + b[i] * x[i] + c[i] * x[(i + 1) % n])
                .collect();
            let (mut got, mut plain) = (d.clone(), d);
            f.solve(&mut got);
            solve_periodic(&a, &b, &c, &mut plain, &mut CyclicWorkspace::default());
            for ((g, p), want) in got.iter().zip(&plain).zip(&x) {
                // Measured: 2.2e-16 from x, 1.1e-16 from solve_periodic.
                assert!((g - want).abs() < 2e-15 && (g - p).abs() < 2e-15);
            }
        }
    }

    /// Two right-hand sides swept at once are each the numbers of its own sweep.
    #[test]
    fn two_sweeps_at_once_are_each_sweep_to_the_bit() {
        let n = 13;
        let (a, b, c) = dominant(n);
        let d0: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin()).collect();
        let z0: Vec<f64> = (0..n).map(|i| (i as f64 * 0.3).cos() * 1e-3).collect();
        let (mut d, mut z, mut cp) = (d0.clone(), z0.clone(), vec![0.0; n]);
        thomas_two(&a, &b, &c, &mut d, &mut z, &mut cp);
        let (mut d1, mut z1) = (d0, z0);
        thomas(&a, &b, &c, &mut d1, &mut cp);
        thomas(&a, &b, &c, &mut z1, &mut cp);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&d), bits(&d1));
        assert_eq!(bits(&z), bits(&z1));
    }

    #[test]
    fn solves_a_random_diagonally_dominant_cyclic_system() {
        let n = 11;
        let (a, b, c) = dominant(n);
        let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin()).collect();
        let mut d: Vec<f64> = (0..n)
            .map(|i| a[i] * x[(i + n - 1) % n] + b[i] * x[i] + c[i] * x[(i + 1) % n])
            .collect();
        solve_periodic(&a, &b, &c, &mut d, &mut CyclicWorkspace::default());
        for (got, want) in d.iter().zip(&x) {
            assert!((got - want).abs() < 1e-13);
        }
    }
}
