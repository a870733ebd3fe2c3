//! Linear solvers behind one trait.
//!
//! The Newton loop assembles into a fixed compressed-column pattern ([`crate::assembly::Pattern`])
//! and hands the values to a [`LinearSolver`]: the symbolic analysis is done once per pattern
//! (`analyze`), the numeric factorization every Newton iteration (`factor`).

mod faer_lu;
pub mod krylov;
#[cfg(feature = "petsc")]
pub mod petsc;

pub use faer_lu::FaerLu;

use crate::case::LinearSolverKeys;
use crate::dof::Field;

/// Whether this process writes output and prints progress: always, except on the ranks other
/// than 0 of an MPI run (every rank runs the whole simulation, see the `petsc` module). The
/// launcher's rank variable also counts, so a faer run started under `mpirun` (each rank
/// solving the whole system alone) still has one writer.
pub fn is_root() -> bool {
    let launcher_rank = ["OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"]
        .iter()
        .find_map(|v| std::env::var(v).ok())
        .and_then(|r| r.trim().parse::<u64>().ok())
        .unwrap_or(0);
    #[cfg(feature = "petsc")]
    let solver_rank = petsc::rank();
    #[cfg(not(feature = "petsc"))]
    let solver_rank = 0;
    launcher_rank == 0 && solver_rank == 0
}

/// Releases process-wide solver resources before exit (`PetscFinalize`, so that `mpirun` sees a
/// clean MPI exit). No solver may be used afterwards. A no-op without the `petsc` feature.
pub fn finalize() {
    #[cfg(feature = "petsc")]
    petsc::finalize();
}

/// The solver a case asks for (`[linear_solver]`). `extra_options` are PETSc options from the
/// command line (after `--`), applied after `linear_solver.petsc_options`.
pub fn make_solver(
    keys: &LinearSolverKeys,
    extra_options: &[String],
) -> Result<Box<dyn LinearSolver>, LinearSolverError> {
    match keys.backend() {
        "faer" => Ok(Box::new(FaerLu::new())),
        #[cfg(feature = "petsc")]
        "petsc" => Ok(Box::new(petsc::PetscKsp::new(
            &keys.petsc_options,
            extra_options,
        )?)),
        other => {
            let _ = extra_options;
            Err(LinearSolverError::Setup(format!(
                "linear_solver.backend = \"{other}\" is not built in"
            )))
        }
    }
}

/// Failure of a linear solve.
#[derive(Debug, thiserror::Error)]
pub enum LinearSolverError {
    #[error("symbolic analysis failed: {0}")]
    Symbolic(String),
    #[error("factorization failed (singular or ill-conditioned Jacobian): {0}")]
    Factor(String),
    #[error("linear solver setup: {0}")]
    Setup(String),
    #[error("linear solve produced non-finite values")]
    NonFinite,
    /// An iterative solver stopped without converging (reason and iteration count).
    #[error("linear solver did not converge: {0}")]
    NotConverged(String),
}

/// A square sparse matrix in compressed-column form, values in pattern order.
pub struct CscRef<'a> {
    pub n: usize,
    pub col_ptr: &'a [usize],
    pub row_idx: &'a [usize],
    pub values: &'a [f64],
}

/// A direct or iterative solver of `J Δx = b` for a fixed pattern.
pub trait LinearSolver {
    /// Name for reports (`"faer-lu"`).
    fn name(&self) -> &'static str;
    /// Symbolic analysis of the pattern (ordering, elimination structure).
    fn analyze(
        &mut self,
        n: usize,
        col_ptr: &[usize],
        row_idx: &[usize],
    ) -> Result<(), LinearSolverError>;
    /// Numeric factorization with the pattern given to `analyze`.
    fn factor(&mut self, a: &CscRef<'_>) -> Result<(), LinearSolverError>;
    /// Overwrites `rhs` with the solution of the last factorized system.
    fn solve_in_place(&self, rhs: &mut [f64]) -> Result<(), LinearSolverError>;
    /// The field of each unknown, given before `analyze` (block preconditioners use it).
    fn set_field_layout(&mut self, dof_field: &[Field]) {
        let _ = dof_field;
    }
    /// Krylov iterations of the last solve (`None` for a direct solver).
    fn last_iterations(&self) -> Option<usize> {
        None
    }
    /// Whether `solve_in_place` applies the exact inverse of the factorized matrix (a direct
    /// solver), so that an older factorization can precondition a Krylov solve on a newer matrix
    /// (`solver.reuse_factorization`). An iterative solver is not a fixed linear operator.
    fn is_direct(&self) -> bool {
        true
    }
}
