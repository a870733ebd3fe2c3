//! Right-preconditioned GCR with recycled directions, written by hand: faer has no Krylov
//! solvers and the PETSc backend is optional. Used by the Newton loop to solve with the current
//! Jacobian while a factorization of an earlier one serves as the preconditioner
//! (`solver.reuse_factorization`): the Jacobian changes little between Newton iterations (a
//! few interface points switch, the apertures move), so `A M⁻¹` is a low-rank perturbation of
//! the identity, and the directions that resolve that perturbation in one iteration's solve are
//! recycled into the next one's at the cost of a matrix product each.

use super::{CscRef, LinearSolverError};

/// What a Krylov solve achieved.
#[derive(Clone, Copy, Debug)]
pub struct KrylovOutcome {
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

/// Products A pₖ of several vectors at once: one pass over the matrix, the k products of each
/// entry contiguous (the vectors interleaved row by row), so the inner loop vectorizes where k
/// separate [`csc_matvec`]s each stream the whole matrix through a scalar scatter. Each product
/// sums in the same order as [`csc_matvec`], so the results are the same (to the bit, but for
/// the sign of a zero: [`csc_matvec`] skips the zero entries of x). Holds two n × k blocks.
pub fn csc_matmat(a: &CscRef<'_>, xs: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let k = xs.len();
    let n = a.n;
    if k == 0 {
        return Vec::new();
    }
    let mut b = vec![0.0; n * k];
    for (i, x) in xs.iter().enumerate() {
        for (j, &v) in x.iter().enumerate().take(n) {
            b[j * k + i] = v;
        }
    }
    let mut y = vec![0.0; n * k];
    for j in 0..n {
        let bj = &b[j * k..(j + 1) * k];
        for e in a.col_ptr[j]..a.col_ptr[j + 1] {
            let (r, v) = (a.row_idx[e], a.values[e]);
            y[r * k..(r + 1) * k]
                .iter_mut()
                .zip(bj)
                .for_each(|(yi, bi)| *yi += v * bi);
        }
    }
    (0..k)
        .map(|i| (0..n).map(|r| y[r * k + i]).collect())
        .collect()
}

/// Dot product with eight partial sums: a single running sum is a chain of dependent
/// additions the compiler may not reorder (one element per add latency), and the Gram–Schmidt
/// loops of [`gcr`] are made of these.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let (ca, cb) = (a.chunks_exact(8), b.chunks_exact(8));
    let tail: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    let mut acc = [0.0f64; 8];
    for (x, y) in ca.zip(cb) {
        for i in 0..8 {
            acc[i] += x[i] * y[i];
        }
    }
    ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7])) + tail
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

/// Search directions kept from earlier solves ([`gcr`]): preconditioned vectors p (M⁻¹ already
/// applied), re-used with the next matrix at the cost of one product A p each, no
/// preconditioner application.
#[derive(Clone, Debug, Default)]
pub struct Recycled {
    pub directions: Vec<Vec<f64>>,
}

impl Recycled {
    pub fn clear(&mut self) {
        self.directions.clear();
    }
}

/// Right-preconditioned GCR (generalized conjugate residual, minimal residual like GMRES) that
/// first minimizes the residual over the directions of earlier solves in `recycled`, then
/// iterates with the preconditioner; the directions it ends with (at most `keep`, the latest)
/// are left in `recycled` for the next solve. Between Newton iterations the Jacobian changes
/// in the same few places (interface points switching branch), so the directions that were
/// slow to find in one solve are the ones the next needs: recycled, they cost a matrix product
/// each instead of a pair of triangular solves. `iterations` counts preconditioner applications.
#[allow(clippy::too_many_arguments)]
pub fn gcr(
    a: &CscRef<'_>,
    mut precond: impl FnMut(&mut [f64]) -> Result<(), LinearSolverError>,
    b: &[f64],
    x: &mut [f64],
    tol: f64,
    max_iterations: usize,
    recycled: &mut Recycled,
    keep: usize,
) -> Result<KrylovOutcome, LinearSolverError> {
    let n = a.n;
    x.iter_mut().for_each(|v| *v = 0.0);
    let beta = norm(b);
    let mut r = b.to_vec();
    let mut ps: Vec<Vec<f64>> = Vec::new();
    let mut qs: Vec<Vec<f64>> = Vec::new();
    // Adds direction p (q = A p) after orthogonalizing q against the kept qs (MGS, the same
    // combination applied to p; repeated once if it cancelled most of q), and steps x, r along
    // it. False if p adds nothing.
    let add = |mut p: Vec<f64>,
               mut q: Vec<f64>,
               ps: &mut Vec<Vec<f64>>,
               qs: &mut Vec<Vec<f64>>,
               x: &mut [f64],
               r: &mut [f64]|
     -> bool {
        let q0 = norm(&q);
        let mut before = q0;
        let mut nq = q0;
        for pass in 0..2 {
            for (pi, qi) in ps.iter().zip(qs.iter()) {
                let h = dot(&q, qi);
                q.iter_mut().zip(qi).for_each(|(a, b)| *a -= h * b);
                p.iter_mut().zip(pi).for_each(|(a, b)| *a -= h * b);
            }
            nq = norm(&q);
            // a second pass only where the first cancelled most of q (the DGKS criterion,
            // η = 1/√2: "twice is enough"); at 1e5 unknowns and 40 kept directions the
            // orthogonalization moves as much memory as the triangular solves
            if pass == 0 && nq > std::f64::consts::FRAC_1_SQRT_2 * before {
                break;
            }
            before = nq;
        }
        if !(nq > 1e-6 * q0) || !nq.is_finite() {
            return false;
        }
        q.iter_mut().for_each(|v| *v /= nq);
        p.iter_mut().for_each(|v| *v /= nq);
        let alpha = dot(&q, r);
        x.iter_mut().zip(&p).for_each(|(xi, pi)| *xi += alpha * pi);
        r.iter_mut().zip(&q).for_each(|(ri, qi)| *ri -= alpha * qi);
        ps.push(p);
        qs.push(q);
        true
    };
    if beta > 0.0 {
        let dirs: Vec<Vec<f64>> = std::mem::take(&mut recycled.directions)
            .into_iter()
            .filter(|p| p.len() == n)
            .collect();
        let products = csc_matmat(a, &dirs);
        for (p, q) in dirs.into_iter().zip(products) {
            add(p, q, &mut ps, &mut qs, x, &mut r);
        }
    }
    // The recurrence r ← r − α q drifts from b − A x by round-off (and a recycled basis may be
    // ill-conditioned): when it reports convergence, the true residual decides; if it falls
    // short, the iteration goes on from the true residual (twice at most).
    let mut k = 0;
    let mut restarts = 0;
    let mut w = vec![0.0; n];
    let res = loop {
        let mut stagnated = false;
        while beta > 0.0 && norm(&r) > tol * beta && k < max_iterations {
            let mut z = r.clone();
            precond(&mut z)?;
            let mut q = vec![0.0; n];
            csc_matvec(a, &z, &mut q);
            k += 1;
            if !add(z, q, &mut ps, &mut qs, x, &mut r) {
                stagnated = true;
                break;
            }
        }
        if beta == 0.0 {
            break 0.0;
        }
        csc_matvec(a, x, &mut w);
        r.iter_mut()
            .zip(b.iter().zip(&w))
            .for_each(|(ri, (bi, ax))| *ri = bi - ax);
        let res = norm(&r) / beta;
        if !res.is_finite()
            || res <= tol
            || k >= max_iterations
            || restarts >= 2
            || (stagnated && restarts >= 1)
        {
            break res;
        }
        restarts += 1;
    };
    let skip = ps.len().saturating_sub(keep);
    recycled.directions = ps.into_iter().skip(skip).collect();
    if !res.is_finite() || x.iter().any(|v| !v.is_finite()) {
        recycled.clear();
        return Err(LinearSolverError::NonFinite);
    }
    Ok(KrylovOutcome {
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
    fn the_blocked_products_are_the_single_products_and_the_dot_is_the_sum() {
        let n = 37; // not a multiple of the dot's eight partial sums
        let (cp, ri, va) = tridiag(n, 0.3, |i| (i as f64).sin());
        let a = CscRef {
            n,
            col_ptr: &cp,
            row_idx: &ri,
            values: &va,
        };
        let xs: Vec<Vec<f64>> = (0..5)
            .map(|k| (0..n).map(|i| ((i * (k + 3)) as f64).cos()).collect())
            .collect();
        let ys = csc_matmat(&a, &xs);
        assert_eq!(ys.len(), 5);
        for (x, y) in xs.iter().zip(&ys) {
            let mut y1 = vec![0.0; n];
            csc_matvec(&a, x, &mut y1);
            assert_eq!(y, &y1);
        }
        assert!(csc_matmat(&a, &[]).is_empty());
        let plain: f64 = xs[0].iter().zip(&xs[1]).map(|(p, q)| p * q).sum();
        let scale: f64 = xs[0].iter().zip(&xs[1]).map(|(p, q)| (p * q).abs()).sum();
        // reordered summation: round-off of n terms, not more
        assert!((dot(&xs[0], &xs[1]) - plain).abs() <= n as f64 * f64::EPSILON * scale);
        // shorter than eight: the tail alone, summed in order
        let short: f64 = xs[0][..3].iter().zip(&xs[1][..3]).map(|(p, q)| p * q).sum();
        assert_eq!(dot(&xs[0][..3], &xs[1][..3]), short);
    }

    #[test]
    fn converges_in_one_iteration_with_the_exact_inverse_and_in_rank_plus_one_with_a_stale_one() {
        // (GCR minimizes the residual over the same Krylov space as GMRES.)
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
        // the exact inverse of A0, a stale one for A1
        let inv0 = |v: &mut [f64]| {
            solve_dense(&d0, v);
            Ok(())
        };
        let mut v1 = v0.clone();
        v1[5] *= 1.7; // two entries of the Jacobian change
        v1[60] += 0.9;
        let a1 = CscRef {
            n,
            col_ptr: &cp,
            row_idx: &ri,
            values: &v1,
        };
        for (a, max_it) in [(&a0, 1), (&a1, 3)] {
            let out = gcr(a, inv0, &b, &mut x, 1e-12, 30, &mut Recycled::default(), 30).unwrap();
            assert!(out.converged && out.iterations <= max_it, "{out:?}");
            assert!(out.iterations >= 1, "{out:?}");
        }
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
        let out = gcr(
            &a,
            |_| Ok(()),
            &b,
            &mut x,
            1e-10,
            5,
            &mut Recycled::default(),
            30,
        )
        .unwrap();
        assert!(!out.converged && out.iterations == 5, "{out:?}");
        assert!(
            out.relative_residual < 1.0,
            "GCR minimises the residual: {out:?}"
        );
    }
    #[test]
    fn recycled_directions_save_preconditioner_applications() {
        // A stale preconditioner (the Jacobi diagonal of A0) on A1 = A0 with changed entries.
        let n = 60;
        let (cp, ri, v0) = tridiag(n, 0.2, |i| 0.05 * (i % 7) as f64);
        let diag: Vec<f64> = (0..n)
            .map(|j| {
                (cp[j]..cp[j + 1])
                    .find(|&k| ri[k] == j)
                    .map(|k| v0[k])
                    .unwrap()
            })
            .collect();
        let jacobi = |v: &mut [f64]| {
            v.iter_mut().zip(&diag).for_each(|(x, d)| *x /= d);
            Ok(())
        };
        let b: Vec<f64> = (0..n).map(|i| 1.0 + (i as f64 * 0.11).cos()).collect();
        let mut v1 = v0.clone();
        v1[10] *= 1.5;
        v1[90] -= 0.4;
        let a1 = CscRef {
            n,
            col_ptr: &cp,
            row_idx: &ri,
            values: &v1,
        };
        let (mut xg, mut xc) = (vec![0.0; n], vec![0.0; n]);
        let mut rec = Recycled::default();
        let oc = gcr(&a1, jacobi, &b, &mut xc, 1e-10, 200, &mut rec, 500).unwrap();
        assert!(oc.converged && oc.iterations > 5, "{oc:?}");
        assert_eq!(rec.directions.len(), oc.iterations);
        // the same system again: the recycled directions hold the solution, no preconditioner
        let again = gcr(&a1, jacobi, &b, &mut xc, 1e-10, 200, &mut rec, 500).unwrap();
        assert!(again.converged && again.iterations == 0, "{again:?}");
        // a slightly different matrix and right-hand side: far fewer applications than cold
        let mut v2 = v1.clone();
        v2[30] *= 1.1;
        let a2 = CscRef {
            n,
            col_ptr: &cp,
            row_idx: &ri,
            values: &v2,
        };
        let b2: Vec<f64> = b
            .iter()
            .enumerate()
            .map(|(i, v)| v + 0.1 * (i as f64).sin())
            .collect();
        let warm = gcr(&a2, jacobi, &b2, &mut xc, 1e-10, 200, &mut rec, 500).unwrap();
        let cold = gcr(
            &a2,
            jacobi,
            &b2,
            &mut xg,
            1e-10,
            200,
            &mut Recycled::default(),
            500,
        )
        .unwrap();
        assert!(warm.converged && cold.converged);
        assert!(
            2 * warm.iterations < cold.iterations,
            "warm {warm:?} cold {cold:?}"
        );
    }
}
