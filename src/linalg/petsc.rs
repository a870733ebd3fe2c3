//! PETSc KSP backend (feature `petsc`): being written.
