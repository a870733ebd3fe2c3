//! Right-preconditioned GMRES (no restart), written by hand: faer has no Krylov solvers and the
//! PETSc backend is optional. Used by the Newton loop to solve with the current Jacobian while
//! a factorization of an earlier one serves as the preconditioner (`solver.reuse_factorization`):
//! the Jacobian changes little between Newton iterations (a few interface points switch, the
//! apertures move), so `A M⁻¹` is a low-rank perturbation of the identity and GMRES converges in
//! a few iterations, each costing one pair of triangular solves instead of a factorization.

use super::{CscRef, LinearSolverError};

/// What a GMRES solve achieved.
#[derive(Clone, Copy, Debug)]
pub struct GmresOutcome {
    /// Krylov iterations (preconditioner applications).
    pub iterations: usize,
    /// ‖b − A x‖ / ‖b‖ of the returned x, recomputed from A (not the recurrence).
    pub relative_residual: f64,
    /// Whether `relative_residual ≤ tol`.
    pub converged: bool,
}

/// y = A x for a compressed-column matrix.
pub fn csc_matvec(a: &CscRef<'_>, x: &[f64], y: &mut [f64]) {
    y.iter_mut().for_each(|v| *v = 0.0);
    for (j, &xj) in x.iter().enumerate().take(a.n) {
        if xj == 0.0 {
            continue;
        }
        for k in a.col_ptr[j]..a.col_ptr[j + 1] {
            y[a.row_idx[k]] += a.values[k] * xj;
        }
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

/// Solves `A x = b` from x = 0 with right preconditioning, `precond(v)` overwriting v with
/// M⁻¹ v, to ‖b − A x‖ ≤ tol ‖b‖ in at most `max_iterations` iterations (modified Gram–Schmidt,
/// Givens rotations). Returns the best x found either way; `converged` says whether it met tol.
pub fn gmres(
    a: &CscRef<'_>,
    mut precond: impl FnMut(&mut [f64]) -> Result<(), LinearSolverError>,
    b: &[f64],
    x: &mut [f64],
    tol: f64,
    max_iterations: usize,
) -> Result<GmresOutcome, LinearSolverError> {
    let n = a.n;
    x.iter_mut().for_each(|v| *v = 0.0);
    let beta = norm(b);
    if beta == 0.0 {
        return Ok(GmresOutcome {
            iterations: 0,
            relative_residual: 0.0,
            converged: true,
        });
    }
    let m = max_iterations.max(1);
    let mut v: Vec<Vec<f64>> = vec![b.iter().map(|bi| bi / beta).collect()];
    let mut z: Vec<Vec<f64>> = Vec::with_capacity(m);
    // Hessenberg columns after the rotations (upper triangular R), rotations, rhs g.
    let mut r: Vec<Vec<f64>> = Vec::with_capacity(m);
    let mut cs: Vec<(f64, f64)> = Vec::with_capacity(m);
    let mut g = vec![beta];
    let mut w = vec![0.0; n];
    let mut k = 0;
    while k < m {
        let mut zk = v[k].clone();
        precond(&mut zk)?;
        csc_matvec(a, &zk, &mut w);
        z.push(zk);
        let mut h = Vec::with_capacity(k + 2);
        for vi in &v {
            let hij = dot(&w, vi);
            w.iter_mut().zip(vi).for_each(|(wi, vij)| *wi -= hij * vij);
            h.push(hij);
        }
        let hn = norm(&w);
        h.push(hn);
        for (i, &(c, s)) in cs.iter().enumerate() {
            let (a0, a1) = (h[i], h[i + 1]);
            h[i] = c * a0 + s * a1;
            h[i + 1] = -s * a0 + c * a1;
        }
        let (hk, hk1) = (h[k], h[k + 1]);
        let d = hk.hypot(hk1);
        let (c, s) = if d == 0.0 {
            (1.0, 0.0)
        } else {
            (hk / d, hk1 / d)
        };
        h[k] = d;
        h.truncate(k + 1);
        cs.push((c, s));
        let gk = g[k];
        g[k] = c * gk;
        g.push(-s * gk);
        r.push(h);
        k += 1;
        if !hn.is_finite() || g[k].abs() <= tol * beta || hn == 0.0 {
            break;
        }
        v.push(w.iter().map(|wi| wi / hn).collect());
    }
    // back substitution R y = g, x = Σ y_j z_j
    let mut y = vec![0.0; k];
    for i in (0..k).rev() {
        let mut s = g[i];
        for (j, yj) in y.iter().enumerate().take(k).skip(i + 1) {
            s -= r[j][i] * yj;
        }
        y[i] = if r[i][i] != 0.0 { s / r[i][i] } else { 0.0 };
    }
    for (yj, zj) in y.iter().zip(&z) {
        x.iter_mut().zip(zj).for_each(|(xi, zji)| *xi += yj * zji);
    }
    csc_matvec(a, x, &mut w);
    let res = w
        .iter()
        .zip(b)
        .map(|(ax, bi)| (bi - ax) * (bi - ax))
        .sum::<f64>()
        .sqrt()
        / beta;
    if !res.is_finite() || x.iter().any(|v| !v.is_finite()) {
        return Err(LinearSolverError::NonFinite);
    }
    Ok(GmresOutcome {
        iterations: k,
        relative_residual: res,
        converged: res <= tol,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Tridiagonal nonsymmetric test matrix (−1 − ε, 2 + d_i, −1 + ε) in CSC form.
    fn tridiag(
        n: usize,
        eps: f64,
        shift: impl Fn(usize) -> f64,
    ) -> (Vec<usize>, Vec<usize>, Vec<f64>) {
        let (mut cp, mut ri, mut va) = (vec![0], Vec::new(), Vec::new());
        for j in 0..n {
            if j > 0 {
                ri.push(j - 1);
                va.push(-1.0 + eps);
            }
            ri.push(j);
            va.push(2.0 + shift(j));
            if j + 1 < n {
                ri.push(j + 1);
                va.push(-1.0 - eps);
            }
            cp.push(ri.len());
        }
        (cp, ri, va)
    }

    #[test]
    fn converges_in_one_iteration_with_the_exact_inverse_and_in_rank_plus_one_with_a_stale_one() {
        // The preconditioner is the exact inverse of A0 (a dense solve); A = A0 + two entries
        // changed, so A M⁻¹ − I has rank 2 and GMRES must finish in at most 3 iterations.
        let n = 40;
        let (cp, ri, v0) = tridiag(n, 0.3, |_| 0.1);
        let dense = |vals: &[f64]| {
            let mut d = vec![vec![0.0; n]; n];
            for j in 0..n {
                for k in cp[j]..cp[j + 1] {
                    d[ri[k]][j] = vals[k];
                }
            }
            d
        };
        let solve_dense = |d: &Vec<Vec<f64>>, rhs: &mut [f64]| {
            // Gaussian elimination with partial pivoting (test only)
            let mut a = d.clone();
            let mut b = rhs.to_vec();
            for c in 0..n {
                let p = (c..n)
                    .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
                    .unwrap();
                a.swap(c, p);
                b.swap(c, p);
                for i in c + 1..n {
                    let f = a[i][c] / a[c][c];
                    for k in c..n {
                        a[i][k] -= f * a[c][k];
                    }
                    b[i] -= f * b[c];
                }
            }
            for i in (0..n).rev() {
                let s: f64 = (i + 1..n).map(|k| a[i][k] * b[k]).sum();
                b[i] = (b[i] - s) / a[i][i];
            }
            rhs.copy_from_slice(&b);
        };
        let d0 = dense(&v0);
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin() + 0.2).collect();
        let a0 = CscRef {
            n,
            col_ptr: &cp,
            row_idx: &ri,
            values: &v0,
        };
        let mut x = vec![0.0; n];
        let out = gmres(
            &a0,
            |v| {
                solve_dense(&d0, v);
                Ok(())
            },
            &b,
            &mut x,
            1e-12,
            30,
        )
        .unwrap();
        assert!(out.converged && out.iterations == 1, "{out:?}");
        let mut v1 = v0.clone();
        v1[5] *= 1.7; // two entries of the Jacobian change
        v1[60] += 0.9;
        let a1 = CscRef {
            n,
            col_ptr: &cp,
            row_idx: &ri,
            values: &v1,
        };
        let out = gmres(
            &a1,
            |v| {
                solve_dense(&d0, v);
                Ok(())
            },
            &b,
            &mut x,
            1e-12,
            30,
        )
        .unwrap();
        assert!(out.converged && out.iterations <= 3, "{out:?}");
        // the answer is that of A1
        let mut ax = vec![0.0; n];
        csc_matvec(&a1, &x, &mut ax);
        let err = ax
            .iter()
            .zip(&b)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-10, "{err}");
    }

    #[test]
    fn reports_failure_when_the_iteration_limit_is_too_small() {
        // Unpreconditioned on a 200-node Laplacian-like matrix: 5 iterations cannot reach 1e-10.
        let n = 200;
        let (cp, ri, va) = tridiag(n, 0.0, |i| if i == 0 { 1.0 } else { 0.0 });
        let a = CscRef {
            n,
            col_ptr: &cp,
            row_idx: &ri,
            values: &va,
        };
        let b = vec![1.0; n];
        let mut x = vec![0.0; n];
        let out = gmres(&a, |_| Ok(()), &b, &mut x, 1e-10, 5).unwrap();
        assert!(!out.converged && out.iterations == 5, "{out:?}");
        assert!(
            out.relative_residual < 1.0,
            "GMRES minimises the residual: {out:?}"
        );
    }
}
