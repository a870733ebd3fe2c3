//! Sparse LU of faer (pure Rust): COLAMD ordering, supernodal or simplicial, partial pivoting.
//! Sequential: on this 2-core machine `Par::rayon(2)` measured slower than `Par::Seq`.

use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};

use super::{CscRef, LinearSolver, LinearSolverError};

/// faer sparse LU with the symbolic factorization reused while the pattern holds.
#[derive(Default)]
pub struct FaerLu {
    symbolic_mat: Option<SymbolicSparseColMat<usize>>,
    symbolic: Option<SymbolicLu<usize>>,
    lu: Option<Lu<usize, f64>>,
}

impl FaerLu {
    pub fn new() -> Self {
        faer::set_global_parallelism(faer::Par::Seq);
        Self::default()
    }
}

impl LinearSolver for FaerLu {
    fn name(&self) -> &'static str {
        "faer-lu"
    }

    fn analyze(
        &mut self,
        n: usize,
        col_ptr: &[usize],
        row_idx: &[usize],
    ) -> Result<(), LinearSolverError> {
        let sym = SymbolicSparseColMat::<usize>::new_checked(
            n,
            n,
            col_ptr.to_vec(),
            None,
            row_idx.to_vec(),
        );
        let slu = SymbolicLu::try_new(sym.as_ref())
            .map_err(|e| LinearSolverError::Symbolic(format!("{e:?}")))?;
        self.symbolic_mat = Some(sym);
        self.symbolic = Some(slu);
        self.lu = None;
        Ok(())
    }

    fn factor(&mut self, a: &CscRef<'_>) -> Result<(), LinearSolverError> {
        let (Some(sym), Some(slu)) = (&self.symbolic_mat, &self.symbolic) else {
            return Err(LinearSolverError::Symbolic(
                "factor called before analyze".into(),
            ));
        };
        let mat = SparseColMatRef::new(sym.as_ref(), a.values);
        let lu = Lu::try_new_with_symbolic(slu.clone(), mat)
            .map_err(|e| LinearSolverError::Factor(format!("{e:?}")))?;
        self.lu = Some(lu);
        Ok(())
    }

    fn solve_in_place(&self, rhs: &mut [f64]) -> Result<(), LinearSolverError> {
        let lu = self
            .lu
            .as_ref()
            .ok_or(LinearSolverError::Factor("no factorization".into()))?;
        let n = rhs.len();
        lu.solve_in_place(faer::MatMut::from_column_major_slice_mut(rhs, n, 1));
        if rhs.iter().any(|r| !r.is_finite()) {
            return Err(LinearSolverError::NonFinite);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_small_nonsymmetric_system_with_a_zero_diagonal() {
        // [[0, 2, 0], [1, 0, 3], [0, 4, 5]] x = b  (needs pivoting)
        let col_ptr = [0, 1, 3, 5];
        let row_idx = [1, 0, 2, 1, 2];
        let vals = [1.0, 2.0, 4.0, 3.0, 5.0];
        let x = [1.0, -2.0, 0.5];
        let mut b = [2.0 * x[1], x[0] + 3.0 * x[2], 4.0 * x[1] + 5.0 * x[2]];
        let mut s = FaerLu::new();
        s.analyze(3, &col_ptr, &row_idx).unwrap();
        s.factor(&CscRef {
            n: 3,
            col_ptr: &col_ptr,
            row_idx: &row_idx,
            values: &vals,
        })
        .unwrap();
        s.solve_in_place(&mut b).unwrap();
        for i in 0..3 {
            assert!((b[i] - x[i]).abs() < 1e-12);
        }
    }
}
