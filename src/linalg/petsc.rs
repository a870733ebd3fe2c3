//! PETSc KSP backend (`linear_solver.backend = "petsc"`, cargo feature `petsc`).
//!
//! The Newton loop's scaled Jacobian `J` (square CSC, nonsymmetric, saddle-point-like: the
//! displacement block couples to the fracture pressure, possibly to a matrix-pressure block) is
//! handed to a PETSc `KSP`:
//!
//! ```text
//! new      PetscInitialize (once per process) → options of the case, then of the command line,
//!          under a prefix of this solver → a throw-away KSP validates them (KSPSetFromOptions)
//! analyze  CSC pattern → CSR of this rank's rows [r0, r1) → Mat "aij" with that preallocation
//!          (Seq on 1 rank, MPI on N) → KSP, KSPSetFromOptions; fieldsplit: index sets "u", "p"
//! factor   values into the fixed pattern (MatSetValues row by row, no new nonzeros) →
//!          KSPSetOperators + KSPSetUp: the numeric factorization (MUMPS) or preconditioner
//!          setup; the symbolic analysis of the pattern is reused
//! solve    b[r0..r1) → KSPSolve → KSPConvergedReason < 0 is an error naming it and the
//!          iteration count → x gathered to every rank (VecScatterCreateToAll)
//! ```
//!
//! **MPI.** Under `mpirun -np N` every rank runs the whole simulation: the assembly is
//! deterministic, so each rank assembles the same system, inserts only its own contiguous block of
//! rows, and gets the same gathered solution back — every Newton decision is then identical on
//! all ranks. Only the matrix, the factorization and the Krylov solve are distributed.
//! [`rank`] tells [`super::is_root`] which process writes output.
//!
//! **Options.** Without any option (neither `linear_solver.petsc_options` nor options after `--`)
//! the solve is direct: `-ksp_type preonly -pc_type lu -pc_factor_mat_solver_type mumps`. PETSc's
//! own LU does not pivot and fails on the zero-diagonal pressure rows; MUMPS pivots. With options,
//! PETSc's defaults apply to what they leave out (`-ksp_type gmres` alone means GMRES + ILU on one
//! rank). Each solver's options live under a prefix of its own (`monofrac1_`, pushed with
//! `PetscOptionsPrefixPush`), so two solvers in one process (tests) do not see each other's
//! options. `PETSC_OPTIONS` in the environment is read by PetscInitialize: the place for
//! process-wide options (`-log_view`, `-options_left`, which lists misspelt solver options under
//! their prefix); a `-ksp_*` there lacks the prefix and reaches no monofrac solver. `-pc_type fieldsplit` gets two index sets from the unknowns' fields: `u`
//! (displacements) and `p` (fracture and matrix pressures), e.g.
//! `-pc_fieldsplit_type schur -fieldsplit_u_pc_type lu -fieldsplit_p_pc_type jacobi`.
//!
//! **Errors.** Every PETSc call's error code is checked; a non-zero code becomes a
//! [`LinearSolverError`] carrying PETSc's first error message (an error handler of ours records
//! it instead of printing a traceback). Nothing here panics.
//!
//! Built for PETSc 3.18 as Debian ships it (`petsc-dev`: PetscInt = i32, real double scalars;
//! build.rs refuses another configuration). The `extern "C"` block is hand-written: PETSc's
//! handles are opaque pointers and OpenMPI's `MPI_Comm` is a pointer too.

use std::cell::Cell;
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Mutex, OnceLock};

use super::{CscRef, LinearSolver, LinearSolverError};
use crate::dof::Field;

mod ffi {
    #![allow(non_upper_case_globals, non_snake_case)]
    use std::ffi::{c_char, c_int, c_void};

    pub type Code = c_int;
    pub type PetscInt = i32;
    pub type PetscBool = c_int;
    pub type Comm = *mut c_void;
    pub type Mat = *mut c_void;
    pub type Vec = *mut c_void;
    pub type Ksp = *mut c_void;
    pub type Pc = *mut c_void;
    pub type Is = *mut c_void;
    pub type Scatter = *mut c_void;
    pub type Handler = unsafe extern "C" fn(
        Comm,
        c_int,
        *const c_char,
        *const c_char,
        Code,
        c_int,
        *const c_char,
        *mut c_void,
    ) -> Code;

    pub const TRUE: PetscBool = 1;
    pub const INSERT_VALUES: c_int = 1;
    pub const MAT_FINAL_ASSEMBLY: c_int = 0;
    pub const SCATTER_FORWARD: c_int = 0;
    pub const COPY_VALUES: c_int = 0;
    pub const MAT_NO_OFF_PROC_ENTRIES: c_int = 17;
    pub const MAT_NEW_NONZERO_ALLOCATION_ERR: c_int = 19;
    pub const ERROR_INITIAL: c_int = 0;

    #[link(name = "petsc_real")]
    extern "C" {
        pub static PETSC_COMM_WORLD: Comm;
        pub static PetscGlobalRank: c_int;
        pub static PetscGlobalSize: c_int;

        pub fn PetscInitialize(
            argc: *mut c_int,
            argv: *mut *mut *mut c_char,
            file: *const c_char,
            help: *const c_char,
        ) -> Code;
        pub fn PetscFinalize() -> Code;
        pub fn PetscPushErrorHandler(h: Handler, ctx: *mut c_void) -> Code;
        pub fn PetscOptionsInsertString(o: *mut c_void, s: *const c_char) -> Code;
        pub fn PetscOptionsPrefixPush(o: *mut c_void, p: *const c_char) -> Code;
        pub fn PetscOptionsPrefixPop(o: *mut c_void) -> Code;

        pub fn MatCreate(c: Comm, a: *mut Mat) -> Code;
        pub fn MatSetSizes(a: Mat, m: PetscInt, n: PetscInt, gm: PetscInt, gn: PetscInt) -> Code;
        pub fn MatSetType(a: Mat, t: *const c_char) -> Code;
        pub fn MatSeqAIJSetPreallocationCSR(
            a: Mat,
            i: *const PetscInt,
            j: *const PetscInt,
            v: *const f64,
        ) -> Code;
        pub fn MatMPIAIJSetPreallocationCSR(
            a: Mat,
            i: *const PetscInt,
            j: *const PetscInt,
            v: *const f64,
        ) -> Code;
        pub fn MatSetOption(a: Mat, op: c_int, flg: PetscBool) -> Code;
        pub fn MatSetValues(
            a: Mat,
            m: PetscInt,
            im: *const PetscInt,
            n: PetscInt,
            jn: *const PetscInt,
            v: *const f64,
            mode: c_int,
        ) -> Code;
        pub fn MatAssemblyBegin(a: Mat, t: c_int) -> Code;
        pub fn MatAssemblyEnd(a: Mat, t: c_int) -> Code;
        pub fn MatCreateVecs(a: Mat, right: *mut Vec, left: *mut Vec) -> Code;
        pub fn MatDestroy(a: *mut Mat) -> Code;

        pub fn VecGetArray(v: Vec, a: *mut *mut f64) -> Code;
        pub fn VecRestoreArray(v: Vec, a: *mut *mut f64) -> Code;
        pub fn VecGetArrayRead(v: Vec, a: *mut *const f64) -> Code;
        pub fn VecRestoreArrayRead(v: Vec, a: *mut *const f64) -> Code;
        pub fn VecDestroy(v: *mut Vec) -> Code;
        pub fn VecScatterCreateToAll(v: Vec, s: *mut Scatter, out: *mut Vec) -> Code;
        pub fn VecScatterBegin(s: Scatter, x: Vec, y: Vec, mode: c_int, dir: c_int) -> Code;
        pub fn VecScatterEnd(s: Scatter, x: Vec, y: Vec, mode: c_int, dir: c_int) -> Code;
        pub fn VecScatterDestroy(s: *mut Scatter) -> Code;

        pub fn KSPCreate(c: Comm, k: *mut Ksp) -> Code;
        pub fn KSPSetOptionsPrefix(k: Ksp, p: *const c_char) -> Code;
        pub fn KSPSetFromOptions(k: Ksp) -> Code;
        pub fn KSPSetOperators(k: Ksp, a: Mat, p: Mat) -> Code;
        pub fn KSPSetUp(k: Ksp) -> Code;
        pub fn KSPSolve(k: Ksp, b: Vec, x: Vec) -> Code;
        pub fn KSPGetConvergedReason(k: Ksp, r: *mut c_int) -> Code;
        pub fn KSPGetIterationNumber(k: Ksp, n: *mut PetscInt) -> Code;
        pub fn KSPGetPC(k: Ksp, pc: *mut Pc) -> Code;
        pub fn KSPDestroy(k: *mut Ksp) -> Code;

        pub fn PCGetType(pc: Pc, t: *mut *const c_char) -> Code;
        pub fn PCGetFailedReason(pc: Pc, r: *mut c_int) -> Code;
        pub fn PCFieldSplitSetIS(pc: Pc, name: *const c_char, is: Is) -> Code;

        pub fn ISCreateGeneral(
            c: Comm,
            n: PetscInt,
            idx: *const PetscInt,
            mode: c_int,
            is: *mut Is,
        ) -> Code;
        pub fn ISDestroy(is: *mut Is) -> Code;
    }
}

use ffi::PetscInt;

/// The options used when the case and the command line give none: a pivoting direct solve.
pub const DEFAULT_OPTIONS: &str = "-ksp_type preonly -pc_type lu -pc_factor_mat_solver_type mumps";

/// Set once PETSc is initialized (`Ok`) or failed to (`Err`).
static INIT: OnceLock<Result<(), String>> = OnceLock::new();
/// Set by [`finalize`]: PETSc objects must not be destroyed after `PetscFinalize`.
static FINALIZED: AtomicBool = AtomicBool::new(false);
/// Numbers the solvers' option prefixes.
static NEXT_PREFIX: AtomicUsize = AtomicUsize::new(1);
/// First message of the PETSc error being raised (our error handler records it).
static LAST_ERROR: Mutex<Option<String>> = Mutex::new(None);

/// Records PETSc's message of the initial error instead of printing a traceback; returns the
/// code so that PETSc unwinds as usual.
unsafe extern "C" fn record_error(
    _comm: ffi::Comm,
    _line: c_int,
    func: *const c_char,
    _file: *const c_char,
    code: ffi::Code,
    kind: c_int,
    mess: *const c_char,
    _ctx: *mut c_void,
) -> ffi::Code {
    if kind == ffi::ERROR_INITIAL {
        let text = |p: *const c_char| {
            if p.is_null() {
                String::new()
            } else {
                // SAFETY: PETSc passes NUL-terminated strings or null.
                unsafe { CStr::from_ptr(p) }
                    .to_string_lossy()
                    .trim()
                    .to_string()
            }
        };
        let msg = format!("{} (in {})", text(mess), text(func));
        if let Ok(mut g) = LAST_ERROR.lock() {
            *g = Some(msg);
        }
    }
    code
}

/// `Ok` for code 0, otherwise PETSc's error message, prefixed by `what`.
fn check(code: ffi::Code, what: &str) -> Result<(), String> {
    if code == 0 {
        return Ok(());
    }
    let msg = LAST_ERROR
        .lock()
        .ok()
        .and_then(|mut g| g.take())
        .unwrap_or_default();
    Err(format!("{what}: PETSc error {code}: {msg}"))
}

/// Initializes PETSc (and MPI) once per process.
fn init() -> Result<(), LinearSolverError> {
    INIT.get_or_init(|| {
        if FINALIZED.load(Ordering::SeqCst) {
            return Err("PETSc was finalized already".into());
        }
        // PETSc keeps argv: leak it. The program's own arguments are not passed (options reach
        // the solver through PetscOptionsInsertString under its prefix); keep Rust's own
        // SIGSEGV handling (stack overflow report).
        let args: Vec<*mut c_char> = ["monofrac", "-no_signal_handler"]
            .iter()
            .map(|s| CString::new(*s).map_or(null_mut(), |c| c.into_raw()))
            .chain(std::iter::once(null_mut()))
            .collect();
        let argv: &'static mut [*mut c_char] = Box::leak(args.into_boxed_slice());
        let mut argc: c_int = 2;
        let mut argv_ptr = argv.as_mut_ptr();
        // SAFETY: argc/argv describe NUL-terminated strings that live for the process.
        let code = unsafe { ffi::PetscInitialize(&mut argc, &mut argv_ptr, null(), null()) };
        if code != 0 {
            return Err(format!("PetscInitialize failed with error {code}"));
        }
        // SAFETY: a valid handler with PETSc's signature.
        let code = unsafe { ffi::PetscPushErrorHandler(record_error, null_mut()) };
        check(code, "PetscPushErrorHandler")
    })
    .clone()
    .map_err(LinearSolverError::Setup)
}

/// This process's MPI rank (0 when PETSc is not initialized).
pub fn rank() -> usize {
    match INIT.get() {
        // SAFETY: set by PetscInitialize, read-only afterwards.
        Some(Ok(())) => unsafe { ffi::PetscGlobalRank }.max(0) as usize,
        _ => 0,
    }
}

/// Number of MPI ranks (1 when PETSc is not initialized).
pub fn size() -> usize {
    match INIT.get() {
        // SAFETY: as in `rank`.
        Some(Ok(())) => unsafe { ffi::PetscGlobalSize }.max(1) as usize,
        _ => 1,
    }
}

/// `PetscFinalize` if PETSc was initialized; all solvers must have been dropped. Later PETSc
/// solvers cannot be created in this process.
pub fn finalize() {
    if matches!(INIT.get(), Some(Ok(()))) && !FINALIZED.swap(true, Ordering::SeqCst) {
        // SAFETY: PETSc is initialized and not finalized. Its error code is of no use at exit.
        let _ = unsafe { ffi::PetscFinalize() };
    }
}

/// PETSc's name of a KSPConvergedReason.
fn reason_name(r: c_int) -> &'static str {
    match r {
        1 => "KSP_CONVERGED_RTOL_NORMAL",
        9 => "KSP_CONVERGED_ATOL_NORMAL",
        2 => "KSP_CONVERGED_RTOL",
        3 => "KSP_CONVERGED_ATOL",
        4 => "KSP_CONVERGED_ITS",
        5 => "KSP_CONVERGED_CG_NEG_CURVE",
        6 => "KSP_CONVERGED_CG_CONSTRAINED",
        7 => "KSP_CONVERGED_STEP_LENGTH",
        8 => "KSP_CONVERGED_HAPPY_BREAKDOWN",
        0 => "KSP_CONVERGED_ITERATING",
        -2 => "KSP_DIVERGED_NULL",
        -3 => "KSP_DIVERGED_ITS",
        -4 => "KSP_DIVERGED_DTOL",
        -5 => "KSP_DIVERGED_BREAKDOWN",
        -6 => "KSP_DIVERGED_BREAKDOWN_BICG",
        -7 => "KSP_DIVERGED_NONSYMMETRIC",
        -8 => "KSP_DIVERGED_INDEFINITE_PC",
        -9 => "KSP_DIVERGED_NANORINF",
        -10 => "KSP_DIVERGED_INDEFINITE_MAT",
        -11 => "KSP_DIVERGED_PC_FAILED",
        _ => "KSP_DIVERGED_(unknown reason)",
    }
}

/// PETSc's name of a PCFailedReason.
fn pc_reason_name(r: c_int) -> &'static str {
    match r {
        -1 => "PC_SETUP_ERROR",
        0 => "PC_NOERROR",
        1 => "PC_FACTOR_STRUCT_ZEROPIVOT",
        2 => "PC_FACTOR_NUMERIC_ZEROPIVOT",
        3 => "PC_FACTOR_OUTMEMORY",
        4 => "PC_FACTOR_OTHER",
        5 => "PC_INCONSISTENT_RHS",
        6 => "PC_SUBPC_ERROR",
        _ => "PC_(unknown reason)",
    }
}

/// Joins command-line words into one PETSc option string (words with blanks quoted).
fn join_options(words: &[String]) -> String {
    words
        .iter()
        .map(|w| {
            if w.chars().any(char::is_whitespace) {
                format!("\"{w}\"")
            } else {
                w.clone()
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// PETSc objects of one pattern.
struct State {
    a: ffi::Mat,
    b: ffi::Vec,
    x: ffi::Vec,
    x_all: ffi::Vec,
    scatter: ffi::Scatter,
    ksp: ffi::Ksp,
    pc: ffi::Pc,
    index_sets: Vec<ffi::Is>,
    n: usize,
    /// This rank's rows `r0..r1`.
    r0: usize,
    r1: usize,
    /// Local CSR of rows `r0..r1`: row pointers, global columns, values.
    row_ptr: Vec<PetscInt>,
    cols: Vec<PetscInt>,
    vals: Vec<f64>,
    /// CSC position of each local CSR entry.
    src: Vec<usize>,
    /// Number of CSC entries of the pattern.
    nnz: usize,
}

impl State {
    fn destroy(&mut self) {
        if FINALIZED.load(Ordering::SeqCst) {
            return;
        }
        // SAFETY: each handle is null or a live PETSc object; the destroy calls null them.
        // Error codes are of no use while dropping.
        unsafe {
            for is in &mut self.index_sets {
                let _ = ffi::ISDestroy(is);
            }
            let _ = ffi::KSPDestroy(&mut self.ksp);
            let _ = ffi::VecScatterDestroy(&mut self.scatter);
            let _ = ffi::VecDestroy(&mut self.x_all);
            let _ = ffi::VecDestroy(&mut self.x);
            let _ = ffi::VecDestroy(&mut self.b);
            let _ = ffi::MatDestroy(&mut self.a);
        }
        self.index_sets.clear();
    }
}

impl Drop for State {
    fn drop(&mut self) {
        self.destroy();
    }
}

/// PETSc KSP solver of `J Δx = b` (see the module documentation).
pub struct PetscKsp {
    /// Option prefix of this solver (`monofrac1_`).
    prefix: CString,
    /// The options in force (for messages).
    options: String,
    /// Field of each unknown (fieldsplit index sets).
    dof_field: Vec<Field>,
    state: Option<State>,
    iterations: Cell<usize>,
}

impl PetscKsp {
    /// Initializes PETSc if needed and records `case_options`, then `extra_options` (applied
    /// after, so they win), or [`DEFAULT_OPTIONS`] when both are empty.
    ///
    /// # Errors
    /// [`LinearSolverError::Setup`] if PETSc cannot be initialized or rejects an option (an
    /// unknown KSP or PC type, a malformed value).
    pub fn new(case_options: &str, extra_options: &[String]) -> Result<Self, LinearSolverError> {
        init()?;
        let extra = join_options(extra_options);
        // PETSc splits the string at blanks only: a multi-line TOML string's newlines become blanks.
        let case_options = case_options.replace(char::is_whitespace, " ");
        let options = match (case_options.trim(), extra.trim()) {
            ("", "") => DEFAULT_OPTIONS.to_string(),
            (c, "") => c.to_string(),
            ("", e) => e.to_string(),
            (c, e) => format!("{c} {e}"),
        };
        let k = NEXT_PREFIX.fetch_add(1, Ordering::SeqCst);
        let setup = LinearSolverError::Setup;
        let prefix = CString::new(format!("monofrac{k}_")).map_err(|e| setup(e.to_string()))?;
        let opts = CString::new(options.clone())
            .map_err(|_| setup("PETSc options contain a NUL byte".into()))?;
        // SAFETY: PETSc is initialized; the strings are NUL-terminated and outlive the calls.
        unsafe {
            check(
                ffi::PetscOptionsPrefixPush(null_mut(), prefix.as_ptr()),
                "PetscOptionsPrefixPush",
            )
            .map_err(setup)?;
            let ins = check(
                ffi::PetscOptionsInsertString(null_mut(), opts.as_ptr()),
                "PETSc options",
            );
            let pop = check(
                ffi::PetscOptionsPrefixPop(null_mut()),
                "PetscOptionsPrefixPop",
            );
            ins.and(pop)
                .map_err(|e| setup(format!("{e} (options: {options})")))?;
            // Validate the options now (an unknown type is reported before the run starts).
            let mut ksp: ffi::Ksp = null_mut();
            check(ffi::KSPCreate(ffi::PETSC_COMM_WORLD, &mut ksp), "KSPCreate").map_err(setup)?;
            let r = check(
                ffi::KSPSetOptionsPrefix(ksp, prefix.as_ptr()),
                "KSPSetOptionsPrefix",
            )
            .and_then(|()| check(ffi::KSPSetFromOptions(ksp), "KSPSetFromOptions"));
            let _ = ffi::KSPDestroy(&mut ksp);
            r.map_err(|e| setup(format!("{e} (options: {options})")))?;
        }
        Ok(PetscKsp {
            prefix,
            options,
            dof_field: Vec::new(),
            state: None,
            iterations: Cell::new(0),
        })
    }

    /// The PETSc options in force.
    pub fn options(&self) -> &str {
        &self.options
    }

    /// Builds the matrix, vectors and KSP of a pattern.
    fn build(&self, n: usize, col_ptr: &[usize], row_idx: &[usize]) -> Result<State, String> {
        let nnz = col_ptr.get(n).copied().unwrap_or(0);
        if col_ptr.len() != n + 1 || row_idx.len() < nnz || n > i32::MAX as usize {
            return Err(format!(
                "pattern of {n} unknowns and {nnz} entries is inconsistent or too large for \
                 32-bit PETSc indices"
            ));
        }
        // Contiguous block of rows of this rank (row counts differ by at most one).
        let (rk, sz) = (rank(), size());
        let r0 = rk * (n / sz) + rk.min(n % sz);
        let r1 = r0 + n / sz + usize::from(rk < n % sz);
        let m = r1 - r0;
        // CSC → CSR of the local rows; columns come out sorted.
        let mut count = vec![0usize; m + 1];
        for &i in &row_idx[..nnz] {
            if (r0..r1).contains(&i) {
                count[i - r0 + 1] += 1;
            }
        }
        for r in 0..m {
            count[r + 1] += count[r];
        }
        let local = count[m];
        if local > i32::MAX as usize {
            return Err(format!("{local} local entries exceed 32-bit PETSc indices"));
        }
        let row_ptr: Vec<PetscInt> = count.iter().map(|&c| c as PetscInt).collect();
        let mut next = count;
        let mut cols = vec![0 as PetscInt; local];
        let mut src = vec![0usize; local];
        for j in 0..n {
            for k in col_ptr[j]..col_ptr[j + 1] {
                let i = row_idx[k];
                if (r0..r1).contains(&i) {
                    let p = next[i - r0];
                    next[i - r0] += 1;
                    cols[p] = j as PetscInt;
                    src[p] = k;
                }
            }
        }
        let mut s = State {
            a: null_mut(),
            b: null_mut(),
            x: null_mut(),
            x_all: null_mut(),
            scatter: null_mut(),
            ksp: null_mut(),
            pc: null_mut(),
            index_sets: Vec::new(),
            n,
            r0,
            r1,
            row_ptr,
            cols,
            vals: vec![0.0; local],
            src,
            nnz,
        };
        let aij = c"aij";
        let (mi, ni) = (m as PetscInt, n as PetscInt);
        // SAFETY: PETSc is initialized; every pointer passed is valid for the call; objects
        // created here are owned by `s` and destroyed by its Drop on every error path.
        unsafe {
            let w = ffi::PETSC_COMM_WORLD;
            check(ffi::MatCreate(w, &mut s.a), "MatCreate")?;
            check(ffi::MatSetSizes(s.a, mi, mi, ni, ni), "MatSetSizes")?;
            check(ffi::MatSetType(s.a, aij.as_ptr()), "MatSetType")?;
            let (i, j, v) = (s.row_ptr.as_ptr(), s.cols.as_ptr(), s.vals.as_ptr());
            // One of the two applies (Seq on one rank, MPI on several); the other is a no-op.
            check(
                ffi::MatSeqAIJSetPreallocationCSR(s.a, i, j, v),
                "MatSeqAIJSetPreallocationCSR",
            )?;
            check(
                ffi::MatMPIAIJSetPreallocationCSR(s.a, i, j, v),
                "MatMPIAIJSetPreallocationCSR",
            )?;
            check(
                ffi::MatSetOption(s.a, ffi::MAT_NEW_NONZERO_ALLOCATION_ERR, ffi::TRUE),
                "MatSetOption",
            )?;
            check(
                ffi::MatSetOption(s.a, ffi::MAT_NO_OFF_PROC_ENTRIES, ffi::TRUE),
                "MatSetOption",
            )?;
            check(ffi::MatCreateVecs(s.a, &mut s.x, &mut s.b), "MatCreateVecs")?;
            check(
                ffi::VecScatterCreateToAll(s.x, &mut s.scatter, &mut s.x_all),
                "VecScatterCreateToAll",
            )?;
            check(ffi::KSPCreate(w, &mut s.ksp), "KSPCreate")?;
            check(
                ffi::KSPSetOptionsPrefix(s.ksp, self.prefix.as_ptr()),
                "KSPSetOptionsPrefix",
            )?;
            check(ffi::KSPSetOperators(s.ksp, s.a, s.a), "KSPSetOperators")?;
            check(ffi::KSPSetFromOptions(s.ksp), "KSPSetFromOptions")?;
            check(ffi::KSPGetPC(s.ksp, &mut s.pc), "KSPGetPC")?;
            let mut ty: *const c_char = null();
            check(ffi::PCGetType(s.pc, &mut ty), "PCGetType")?;
            let is_fieldsplit = !ty.is_null() && CStr::from_ptr(ty).to_bytes() == b"fieldsplit";
            if is_fieldsplit {
                self.set_splits(&mut s)?;
            }
        }
        Ok(s)
    }

    /// Index sets `u` and `p` (fracture and matrix pressures) of this rank's rows.
    fn set_splits(&self, s: &mut State) -> Result<(), String> {
        if self.dof_field.len() != s.n {
            return Err(format!(
                "-pc_type fieldsplit needs the field of each unknown ({} known for {} unknowns)",
                self.dof_field.len(),
                s.n
            ));
        }
        for (name, is_u) in [(c"u", true), (c"p", false)] {
            let idx: Vec<PetscInt> = (s.r0..s.r1)
                .filter(|&i| (self.dof_field[i] == Field::U) == is_u)
                .map(|i| i as PetscInt)
                .collect();
            let mut is: ffi::Is = null_mut();
            // SAFETY: idx is copied by PETSc (PETSC_COPY_VALUES); s.pc is live.
            unsafe {
                check(
                    ffi::ISCreateGeneral(
                        ffi::PETSC_COMM_WORLD,
                        idx.len() as PetscInt,
                        idx.as_ptr(),
                        ffi::COPY_VALUES,
                        &mut is,
                    ),
                    "ISCreateGeneral",
                )?;
                s.index_sets.push(is);
                check(
                    ffi::PCFieldSplitSetIS(s.pc, name.as_ptr(), is),
                    "PCFieldSplitSetIS",
                )?;
            }
        }
        Ok(())
    }
}

impl LinearSolver for PetscKsp {
    fn name(&self) -> &'static str {
        "petsc-ksp"
    }

    fn set_field_layout(&mut self, dof_field: &[Field]) {
        self.dof_field = dof_field.to_vec();
    }

    fn last_iterations(&self) -> Option<usize> {
        Some(self.iterations.get())
    }

    /// A KSP with a tolerance is not a fixed linear operator (and a direct PETSc solve is
    /// already what `factor` + `solve` do): no reuse of an older factorization under GMRES.
    fn is_direct(&self) -> bool {
        false
    }

    fn analyze(
        &mut self,
        n: usize,
        col_ptr: &[usize],
        row_idx: &[usize],
    ) -> Result<(), LinearSolverError> {
        self.state = None;
        self.state = Some(self.build(n, col_ptr, row_idx).map_err(|e| {
            LinearSolverError::Symbolic(format!("{e} (options: {})", self.options))
        })?);
        Ok(())
    }

    fn factor(&mut self, a: &CscRef<'_>) -> Result<(), LinearSolverError> {
        let ferr = LinearSolverError::Factor;
        let Some(s) = self.state.as_mut() else {
            return Err(LinearSolverError::Symbolic(
                "factor called before analyze".into(),
            ));
        };
        if a.n != s.n || a.values.len() < s.nnz {
            return Err(ferr(format!(
                "matrix of {} unknowns and {} values does not match the analyzed pattern ({}, {})",
                a.n,
                a.values.len(),
                s.n,
                s.nnz
            )));
        }
        for (v, &k) in s.vals.iter_mut().zip(&s.src) {
            *v = a.values[k];
        }
        // SAFETY: the state's objects are live; row slices lie within the local CSR arrays.
        unsafe {
            for r in 0..s.r1 - s.r0 {
                let (p0, p1) = (s.row_ptr[r] as usize, s.row_ptr[r + 1] as usize);
                let row = (s.r0 + r) as PetscInt;
                check(
                    ffi::MatSetValues(
                        s.a,
                        1,
                        &row,
                        (p1 - p0) as PetscInt,
                        s.cols.as_ptr().add(p0),
                        s.vals.as_ptr().add(p0),
                        ffi::INSERT_VALUES,
                    ),
                    "MatSetValues",
                )
                .map_err(ferr)?;
            }
            check(
                ffi::MatAssemblyBegin(s.a, ffi::MAT_FINAL_ASSEMBLY),
                "MatAssemblyBegin",
            )
            .map_err(ferr)?;
            check(
                ffi::MatAssemblyEnd(s.a, ffi::MAT_FINAL_ASSEMBLY),
                "MatAssemblyEnd",
            )
            .map_err(ferr)?;
            // Same pattern: the PC keeps its symbolic factorization and refactors numerically.
            check(ffi::KSPSetOperators(s.ksp, s.a, s.a), "KSPSetOperators").map_err(ferr)?;
            // A failed factorization does not raise an error here: KSPSolve reports it
            // (KSP_DIVERGED_PC_FAILED) consistently on every rank.
            check(ffi::KSPSetUp(s.ksp), "KSPSetUp").map_err(ferr)?;
        }
        Ok(())
    }

    fn solve_in_place(&self, rhs: &mut [f64]) -> Result<(), LinearSolverError> {
        let ferr = LinearSolverError::Factor;
        let s = self
            .state
            .as_ref()
            .ok_or(LinearSolverError::Factor("no factorization".into()))?;
        if rhs.len() != s.n {
            return Err(ferr(format!(
                "right-hand side of length {} for {} unknowns",
                rhs.len(),
                s.n
            )));
        }
        let mut reason: c_int = 0;
        let mut its: PetscInt = 0;
        // SAFETY: the state's objects are live; array pointers from Vec*Array are valid for
        // the local length (b) or the global length (x_all) until restored.
        unsafe {
            let mut pb: *mut f64 = null_mut();
            check(ffi::VecGetArray(s.b, &mut pb), "VecGetArray").map_err(ferr)?;
            if !pb.is_null() {
                std::slice::from_raw_parts_mut(pb, s.r1 - s.r0).copy_from_slice(&rhs[s.r0..s.r1]);
            }
            check(ffi::VecRestoreArray(s.b, &mut pb), "VecRestoreArray").map_err(ferr)?;
            check(ffi::KSPSolve(s.ksp, s.b, s.x), "KSPSolve").map_err(ferr)?;
            check(
                ffi::KSPGetConvergedReason(s.ksp, &mut reason),
                "KSPGetConvergedReason",
            )
            .map_err(ferr)?;
            check(
                ffi::KSPGetIterationNumber(s.ksp, &mut its),
                "KSPGetIterationNumber",
            )
            .map_err(ferr)?;
            self.iterations.set(its.max(0) as usize);
            if reason < 0 {
                let mut pcr: c_int = 0;
                let _ = ffi::PCGetFailedReason(s.pc, &mut pcr);
                let pc = if pcr != 0 {
                    format!(", {}", pc_reason_name(pcr))
                } else {
                    String::new()
                };
                // A failed preconditioner (a singular LU) is a failed factorization.
                let err = if reason == -11 {
                    LinearSolverError::Factor
                } else {
                    LinearSolverError::NotConverged
                };
                return Err(err(format!(
                    "PETSc {}{pc} after {its} iterations (options: {})",
                    reason_name(reason),
                    self.options
                )));
            }
            check(
                ffi::VecScatterBegin(
                    s.scatter,
                    s.x,
                    s.x_all,
                    ffi::INSERT_VALUES,
                    ffi::SCATTER_FORWARD,
                ),
                "VecScatterBegin",
            )
            .map_err(ferr)?;
            check(
                ffi::VecScatterEnd(
                    s.scatter,
                    s.x,
                    s.x_all,
                    ffi::INSERT_VALUES,
                    ffi::SCATTER_FORWARD,
                ),
                "VecScatterEnd",
            )
            .map_err(ferr)?;
            let mut px: *const f64 = null();
            check(ffi::VecGetArrayRead(s.x_all, &mut px), "VecGetArrayRead").map_err(ferr)?;
            if !px.is_null() {
                rhs.copy_from_slice(std::slice::from_raw_parts(px, s.n));
            }
            check(
                ffi::VecRestoreArrayRead(s.x_all, &mut px),
                "VecRestoreArrayRead",
            )
            .map_err(ferr)?;
        }
        if rhs.iter().any(|v| !v.is_finite()) {
            return Err(LinearSolverError::NonFinite);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// PETSc is not thread-safe: the tests of this module take turns.
    static PETSC: Mutex<()> = Mutex::new(());

    /// The zero-diagonal system of the faer test, through the default options (MUMPS LU):
    /// PETSc's own LU would meet a zero pivot in row 0.
    #[test]
    fn solves_a_small_nonsymmetric_system_with_a_zero_diagonal() {
        let _g = PETSC.lock().unwrap_or_else(|e| e.into_inner());
        // [[0, 2, 0], [1, 0, 3], [0, 4, 5]] x = b
        let col_ptr = [0, 1, 3, 5];
        let row_idx = [1, 0, 2, 1, 2];
        let vals = [1.0, 2.0, 4.0, 3.0, 5.0];
        let x = [1.0, -2.0, 0.5];
        let b = [2.0 * x[1], x[0] + 3.0 * x[2], 4.0 * x[1] + 5.0 * x[2]];
        let mut s = PetscKsp::new("", &[]).unwrap();
        assert_eq!(s.options(), DEFAULT_OPTIONS);
        s.analyze(3, &col_ptr, &row_idx).unwrap();
        // Twice with different values: the second refactorization reuses the pattern.
        for scale in [1.0, 2.0] {
            let v: Vec<f64> = vals.iter().map(|a| a * scale).collect();
            s.factor(&CscRef {
                n: 3,
                col_ptr: &col_ptr,
                row_idx: &row_idx,
                values: &v,
            })
            .unwrap();
            let mut rhs: Vec<f64> = b.iter().map(|a| a * scale).collect();
            s.solve_in_place(&mut rhs).unwrap();
            for i in 0..3 {
                assert!((rhs[i] - x[i]).abs() < 1e-12, "{rhs:?}");
            }
        }
    }

    #[test]
    fn command_line_words_with_blanks_are_quoted() {
        let w = ["-ksp_type".to_string(), "gmres".into(), "-a b".into()];
        assert_eq!(join_options(&w), "-ksp_type gmres \"-a b\"");
    }

    /// Case options over several lines (a TOML multi-line string) and command-line options
    /// after them.
    #[test]
    fn case_options_then_command_line_options() {
        let _g = PETSC.lock().unwrap_or_else(|e| e.into_inner());
        let s = PetscKsp::new(
            "-ksp_type gmres\n  -pc_type jacobi",
            &["-ksp_rtol".into(), "1e-9".into()],
        )
        .unwrap();
        assert_eq!(
            s.options(),
            "-ksp_type gmres   -pc_type jacobi -ksp_rtol 1e-9"
        );
    }

    #[test]
    fn an_unknown_ksp_type_is_an_error_naming_it() {
        let _g = PETSC.lock().unwrap_or_else(|e| e.into_inner());
        let e = PetscKsp::new("-ksp_type no_such_krylov", &[])
            .err()
            .expect("must fail")
            .to_string();
        assert!(e.contains("no_such_krylov"), "{e}");
    }
}
