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
    thomas(a, &ws.b_mod, c, d, &mut ws.c_prime);
    ws.z.copy_from_slice(&ws.u);
    thomas(a, &ws.b_mod, c, &mut ws.z, &mut ws.c_prime);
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
    fn solves_a_random_diagonally_dominant_cyclic_system() {
        let n = 11;
        let a: Vec<f64> = (0..n).map(|i| -0.3 - 0.01 * i as f64).collect();
        let c: Vec<f64> = (0..n).map(|i| -0.2 + 0.02 * (i % 3) as f64).collect();
        let b: Vec<f64> = (0..n).map(|i| 1.5 + 0.1 * (i % 4) as f64).collect();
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
