//! Explicit strong-stability-preserving Runge–Kutta methods (Shu–Osher form).
//!
//! Each stage is a convex combination of forward-Euler steps, so any property a forward
//! Euler step keeps under its step limit (positivity, TVD, and the exact telescoping of
//! conservative fluxes) every stage keeps under the same limit.

crate::named! {
    pub enum Integrator as "integrator" {
        /// Forward Euler, first order (the paper's choice).
        Euler = "euler",
        /// Two-stage SSP-RK2 (Heun), second order.
        SspRk2 = "ssp-rk2",
        /// Three-stage SSP-RK3 (Shu–Osher), third order.
        SspRk3 = "ssp-rk3",
        /// IMEX-SSP2(2,2,2) of Pareschi and Russo: the hyperbolic part explicit (SSP), the
        /// parabolic part implicit (L-stable), second order. The step is then bounded by
        /// the hyperbolic limit alone, whatever D. Only `kt` implements it.
        ImexSsp2 = "imex-ssp2",
    }
}

impl Integrator {
    /// Right-hand-side evaluations per step (IMEX: three hyperbolic ones, the first for
    /// the step size, and two tridiagonal solves).
    pub fn stages(self) -> usize {
        match self {
            Integrator::Euler => 1,
            Integrator::SspRk2 => 2,
            Integrator::SspRk3 | Integrator::ImexSsp2 => 3,
        }
    }
    pub fn order(self) -> usize {
        match self {
            Integrator::Euler => 1,
            Integrator::SspRk2 | Integrator::ImexSsp2 => 2,
            Integrator::SspRk3 => 3,
        }
    }
}

/// Buffers for the intermediate stages.
#[derive(Clone, Debug, Default)]
pub struct Stages {
    stage: Vec<f64>,
    k1: Vec<f64>,
    k2: Vec<f64>,
}

/// Advance `u` from `t` by `dt` into `out`, given `k0 = L(t, u)` already evaluated (the
/// caller needed it to choose `dt`). `rhs(t, u, du)` evaluates `L`. Writing to a second
/// buffer, not in place, lets the caller keep the old state for a rollback by swapping
/// the two instead of copying.
///
/// The update is applied as one increment `out = u + dt Σ b_j k_j` (the Butcher form of
/// the same methods) rather than as the Shu–Osher convex combinations: every `k_j` of a
/// conservative scheme sums to zero over the cells, so the increment does too, whereas
/// products like `u/3 + 2u/3` round with a bias that drifts the conserved total.
#[allow(clippy::too_many_arguments)]
pub fn advance(
    method: Integrator,
    t: f64,
    dt: f64,
    u: &[f64],
    k0: &[f64],
    out: &mut [f64],
    st: &mut Stages,
    mut rhs: impl FnMut(f64, &[f64], &mut [f64]),
) {
    let n = u.len();
    assert!(
        method != Integrator::ImexSsp2,
        "IMEX needs the scheme's implicit solve; kt steps it itself"
    );
    if method == Integrator::Euler {
        for i in 0..n {
            out[i] = u[i] + dt * k0[i];
        }
        return;
    }
    st.stage.resize(n, 0.0);
    st.k1.resize(n, 0.0);
    for i in 0..n {
        st.stage[i] = u[i] + dt * k0[i];
    }
    rhs(t + dt, &st.stage, &mut st.k1);
    match method {
        Integrator::SspRk2 => {
            for i in 0..n {
                out[i] = u[i] + 0.5 * dt * (k0[i] + st.k1[i]);
            }
        }
        Integrator::SspRk3 => {
            st.k2.resize(n, 0.0);
            // `k1` enters both sums only as `k0 + k1`: kept in its place, summed once.
            // (`k1 + k0` is `k0 + k1` to the bit.)
            let stage = st.stage.iter_mut().zip(&mut st.k1);
            for ((s, k1), (&u, &k0)) in stage.zip(u.iter().zip(k0)) {
                *k1 += k0;
                *s = u + 0.25 * dt * *k1;
            }
            rhs(t + 0.5 * dt, &st.stage, &mut st.k2);
            let sums = st.k1.iter().zip(&st.k2);
            for ((o, &u), (&k01, &k2)) in out.iter_mut().zip(u).zip(sums) {
                *o = u + (dt / 6.0) * (k01 + 4.0 * k2);
            }
        }
        Integrator::Euler => unreachable!(),
        Integrator::ImexSsp2 => unreachable!(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// u' = −u: the error at t = 1 shrinks as dt^order.
    #[test]
    fn observed_orders_on_linear_decay() {
        for method in [Integrator::Euler, Integrator::SspRk2, Integrator::SspRk3] {
            let err = |steps: usize| {
                let dt = 1.0 / steps as f64;
                let mut u = vec![1.0];
                let mut next = vec![0.0];
                let mut st = Stages::default();
                for s in 0..steps {
                    let du0 = vec![-u[0]];
                    let rhs = |_: f64, u: &[f64], du: &mut [f64]| du[0] = -u[0];
                    advance(method, s as f64 * dt, dt, &u, &du0, &mut next, &mut st, rhs);
                    std::mem::swap(&mut u, &mut next);
                }
                (u[0] - (-1.0f64).exp()).abs()
            };
            let order = (err(40) / err(80)).log2();
            assert!(
                (order - method.order() as f64).abs() < 0.1,
                "{method:?}: {order}"
            );
        }
    }
}
