//! Time stepping and Newton.
//!
//! Each step solves `R(x) = 0` for all unknowns at once (one Newton system):
//! ```text
//! predict x (linear extrapolation of the last two steps)
//! Newton: assemble R, J → scale → factor (symbolic analysis reused) → solve → line search
//! accept (commit damage, wetting times, fluid content) or cut Δt and retry
//! ```
//! The step grows after easy steps, is cut after a failure, is shortened to hit the output times,
//! and is limited so the process-zone tip advances at most `time.max_tip_advance_elements`
//! interface elements per step.

mod branches;

use std::time::Instant;

pub use branches::BranchStats;
use branches::BranchTracker;

use crate::assembly::Assembler;
use crate::case::ReuseFactorization;
use crate::dof::{Field, FIXED};
use crate::linalg::krylov::{gcr, Recycled};
use crate::linalg::{make_solver, CscRef, LinearSolver, LinearSolverError};
use crate::model::Model;
use crate::terms::{Cavitation, Ctx, History};

/// Iterations over which the residual must fall by a factor 2 before a step is given up as
/// stagnant (see the Newton loop).
pub const STALL_WINDOW: usize = 8;

/// Solver settings with their defaults resolved from the case.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Settings {
    pub max_iterations: usize,
    /// Tolerance on max |R_u| / F_ref.
    pub tol_u: f64,
    /// Tolerance on Σ |R_pf| / Q_ref (a mass-balance error per unit time).
    pub tol_p: f64,
    pub line_search: bool,
    pub predictor: bool,
    pub max_cuts: usize,
    pub dt_initial: f64,
    pub dt_min: f64,
    pub dt_max: f64,
    pub growth: f64,
    pub easy_iterations: usize,
    pub max_tip_advance: f64,
    /// Local time-error tolerance (`time.error_tolerance`; [`Simulation::time_error`]).
    pub error_tolerance: Option<f64>,
    /// Newton iterations after which the wet part of the interfaces stops following the iterate.
    pub freeze_cover_after: usize,
    /// Also freeze it when a front reverses (`solver.front_freeze_on_reversal`).
    pub freeze_cover_on_reversal: bool,
    /// A secant direction after a cut step (`solver.secant_after_cut`).
    pub secant_after_cut: bool,
    /// Krylov solves (GCR) on a reused factorization (`solver.reuse_factorization`).
    pub reuse: ReuseFactorization,
    pub reuse_max_krylov: usize,
    /// Wet the elements a step damages within that step (`solver.implicit_wetting`).
    pub implicit_wetting: bool,
}

/// Relative residual the Krylov solve must reach on the scaled system with a reused factorization. Newton's
/// next residual then carries an extra KRYLOV_TOL · ‖R‖ (inexact Newton, Dembo–Eisenstat–
/// Steihaug): far below the quadratic term C ‖R‖² until ‖R‖ is within 1e-10 of its start, and
/// below the tolerances of the fields at the last iteration.
pub const KRYLOV_TOL: f64 = 1e-10;

/// Krylov directions carried from one Newton iteration's solve to the next within a step
/// attempt (GCR recycling): in practice every direction of the step (the verified M case never
/// holds more than 45), since orthogonalizing against them (vectorized, [`gcr`]) costs less than
/// the triangular solves and factorizations they save. Measured on the M case at 10 k unknowns
/// (docs/performance.md): 15 directions 76 s, 30 60 s, 45–90 49–53 s with 14 instead of 54
/// fallbacks to a factorization.
pub const RECYCLED_DIRECTIONS: usize = 60;

impl Settings {
    pub fn from_model(m: &Model) -> Settings {
        let t = &m.case.time;
        let s = &m.case.solver;
        let dt0 = t.dt_initial.unwrap_or((t.end - t.start) / 200.0);
        Settings {
            max_iterations: s.max_newton_iterations.unwrap_or(25),
            tol_u: s.tolerance.unwrap_or(1e-8),
            tol_p: s.tolerance.map_or(1e-10, |v| v * 1e-2),
            line_search: s.line_search.unwrap_or(true),
            predictor: s.predictor.unwrap_or(true),
            max_cuts: s.max_step_cuts.unwrap_or(12),
            dt_initial: dt0,
            dt_min: t.dt_min.unwrap_or(dt0 * 1e-6),
            dt_max: t.dt_max.unwrap_or((t.end - t.start) / 20.0),
            growth: t.growth.unwrap_or(1.5),
            easy_iterations: t.easy_iterations.unwrap_or(5),
            max_tip_advance: t.max_tip_advance_elements.unwrap_or(10.0),
            error_tolerance: t.error_tolerance,
            freeze_cover_after: s.front_freeze_iterations.unwrap_or(FREEZE_COVER_AFTER),
            freeze_cover_on_reversal: s.front_freeze_on_reversal.unwrap_or(false),
            secant_after_cut: s.secant_after_cut.unwrap_or(true),
            reuse: s.reuse_factorization.unwrap_or_default(),
            reuse_max_krylov: s.reuse_max_krylov.unwrap_or(20),
            implicit_wetting: s
                .implicit_wetting
                .unwrap_or(m.case.leakoff.model == crate::case::LeakoffModel::Carter),
        }
    }
}

/// Wall time spent in each phase (s).
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct Timing {
    pub assembly_s: f64,
    pub factorization_s: f64,
    pub solve_s: f64,
    pub output_s: f64,
    pub total_s: f64,
}

/// Counters over the run.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct Counters {
    pub steps: usize,
    pub rejected_steps: usize,
    pub newton_iterations: usize,
    pub factorizations: usize,
    /// Newton iterations that reused the previous factorization (identical matrix).
    pub reused_factorizations: usize,
    /// Newton iterations solved by GCR preconditioned with an earlier factorization
    /// (`solver.reuse_factorization`), and those of them where GCR did not reach
    /// [`KRYLOV_TOL`] in `solver.reuse_max_krylov` iterations, so the iteration factorized.
    #[serde(default)]
    pub krylov_solves: usize,
    #[serde(default)]
    pub krylov_fallbacks: usize,
    pub line_search_backtracks: usize,
    /// Krylov iterations over all linear solves: those of an iterative PETSc KSP, and with a
    /// direct solver those of GCR on a reused factorization (`solver.reuse_factorization`).
    pub linear_iterations: usize,
    /// Rejected steps by reason: the tip advanced more than `time.max_tip_advance_elements`,
    /// Newton ran out of iterations, the line search found no descent, anything else (linear
    /// solver failure, non-finite residual).
    #[serde(default)]
    pub cuts_tip_advance: usize,
    #[serde(default)]
    pub cuts_max_iterations: usize,
    #[serde(default)]
    pub cuts_no_descent: usize,
    #[serde(default)]
    pub cuts_other: usize,
    /// Steps repeated because their time-error estimate exceeded 4× `time.error_tolerance`.
    #[serde(default)]
    pub cuts_time_error: usize,
    /// Newton iterations repeated with the consistent tangent because the secant direction
    /// was not a descent direction.
    #[serde(default)]
    pub secant_retries: usize,
    /// Steps retried from the last converged state because Newton failed from the predictor's
    /// extrapolated guess (before any cut of that step).
    #[serde(default)]
    pub predictor_retries: usize,
    /// Interfaces of fracturable regions inserted during the run (`mesh.insertion =
    /// "on_demand"`), and the steps repeated because an edge was found past onset.
    #[serde(default)]
    pub interfaces_inserted: usize,
    #[serde(default)]
    pub insertion_repeats: usize,
    /// Repeated solves of accepted and rejected step attempts with the elements they damaged
    /// wetted (`solver.implicit_wetting`).
    #[serde(default)]
    pub wetting_passes: usize,
    /// Branch switches of the interface points ([`BranchStats`]) over the Newton iterations of
    /// the accepted steps, the reversals among them (a point back on a branch it left in the
    /// same solve), and the reversals of the rejected attempts; the most switches of one point
    /// in one accepted step.
    #[serde(default)]
    pub branch_switches: usize,
    #[serde(default)]
    pub branch_reversals: usize,
    #[serde(default)]
    pub branch_reversals_rejected: usize,
    #[serde(default)]
    pub branch_max_point_switches: usize,
    /// The accepted steps' switches and reversals by kind: loading/unloading of the damage,
    /// open/closed contact of the damaged part, stick/slip of its friction.
    #[serde(default)]
    pub loading_switches: usize,
    #[serde(default)]
    pub loading_reversals: usize,
    #[serde(default)]
    pub contact_switches: usize,
    #[serde(default)]
    pub contact_reversals: usize,
    #[serde(default)]
    pub slide_switches: usize,
    #[serde(default)]
    pub slide_reversals: usize,
    /// Accepted steps after which `time.error_tolerance` set a smaller next step than the
    /// iteration count and the tip advance would have.
    #[serde(default)]
    pub error_limited_steps: usize,
}

/// What happened in one accepted step.
#[derive(Clone, Debug, Default)]
pub struct StepReport {
    pub t: f64,
    pub dt: f64,
    pub iterations: usize,
    /// The most iterations of one Newton solve of the attempt (the step is solved more than once
    /// with on-demand insertion or implicit wetting): what the step control calls easy.
    pub solve_iterations: usize,
    pub cuts: usize,
    pub res_u: f64,
    pub res_p: f64,
    /// Scaled residual of the matrix mass rows (0 without matrix flow).
    pub res_m: f64,
    pub factor_s: f64,
    pub newly_wet: usize,
    /// Estimated local time error of the step per field (u, p_f, p_m; [`Simulation::time_error`]).
    pub time_error: Option<[f64; 3]>,
    /// Scaled residual norms (u, p_f, p_m) at every Newton iterate of the accepted attempt.
    pub residual_history: Vec<[f64; 3]>,
    /// Branch switches of the interface points over the accepted attempt's iterations.
    pub branches: BranchStats,
}

/// The time error `time.error_tolerance` controls: the larger of the u and p_m estimates of
/// [`Simulation::time_error`] (p_f is left out: at a moving front it carries the jump of the
/// nodes the front passes).
pub fn controlled_time_error(e: [f64; 3]) -> f64 {
    e[0].max(e[2])
}

/// Factor on a step of estimated error `err` that brings it to `tol`: backward Euler's local
/// error grows as dt², so dt·√(tol/err), with a safety factor 0.9.
fn error_step_factor(tol: f64, err: f64) -> f64 {
    0.9 * (tol / err).sqrt()
}

/// Which way a step failed (what the step control and the counters act on).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FailureKind {
    /// The process-zone tip advanced more than `time.max_tip_advance_elements`.
    TipAdvance,
    /// Newton ran out of iterations.
    MaxIterations,
    /// The line search found no descent along the consistent direction, twice.
    NoDescent,
    /// A linear-solver failure or a non-finite residual.
    Other,
    /// The estimated time error exceeded 4× `time.error_tolerance` (the step is repeated once
    /// with the step the estimate asks for).
    TimeError,
    /// A stop signal arrived ([`crate::interrupt`]): not retried, not cut.
    Interrupted,
}

/// Why Newton stopped without converging.
#[derive(Clone, Debug)]
pub struct NewtonFailure {
    pub kind: FailureKind,
    pub reason: String,
    pub res_u: f64,
    pub res_p: f64,
    pub res_m: f64,
}

struct NewtonResult {
    iterations: usize,
    /// The most iterations of one solve when several are merged.
    max_iterations: usize,
    history: Vec<[f64; 3]>,
    res_u: f64,
    res_p: f64,
    res_m: f64,
    factor_s: f64,
    branches: BranchStats,
}

/// Everything of a [`Simulation`] that evolves from step to step: what a checkpoint stores
/// (the model is rebuilt from the case). Restoring it continues the run exactly where it was.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct SimState {
    pub x: Vec<f64>,
    pub x_prev: Vec<f64>,
    pub hist: History,
    /// The fluid-loaded part of each interface element at the last iterate (not part of the
    /// serialized `History`, which skips it).
    pub wet_cover: Vec<[f64; 2]>,
    pub t: f64,
    pub dt: f64,
    pub dt_prev: f64,
    pub timing: Timing,
    pub counters: Counters,
    pub dts: Vec<f64>,
    pub injected: f64,
    pub initial_volume: f64,
    pub initial_matrix: f64,
    pub leaked: f64,
    pub leaked_coupled: f64,
    pub boundary_inflow: f64,
    pub front: f64,
    /// Inserted interface elements (`mesh.insertion = "on_demand"`; empty in checkpoints from
    /// before it: every element then counts as inserted where its faces have separated).
    #[serde(default)]
    pub iface_on: Vec<bool>,
}

/// The evolving solution of a model.
pub struct Simulation {
    pub model: Model,
    pub settings: Settings,
    pub assembler: Assembler,
    pub solver: Box<dyn LinearSolver>,
    /// Committed state at `t`.
    pub x: Vec<f64>,
    /// Committed state of the previous step (predictor).
    pub x_prev: Vec<f64>,
    pub hist: History,
    pub t: f64,
    pub dt: f64,
    pub dt_prev: f64,
    pub timing: Timing,
    pub counters: Counters,
    /// Accepted step sizes.
    pub dts: Vec<f64>,
    /// Cumulative injected and leaked volumes of the modelled domain (m²).
    pub injected: f64,
    /// Fluid stored in the fracture at t = 0 (m²; zero for a closed notch), subtracted in the
    /// mass balance.
    pub initial_volume: f64,
    /// Matrix fluid content at t = 0 relative to the reference state (nonzero where a boundary
    /// prescribes a pore pressure other than the initial one), subtracted in the balance.
    pub initial_matrix: f64,
    pub leaked: f64,
    /// Fluid moved from the fractures into the matrix by coupled leak-off (m²).
    pub leaked_coupled: f64,
    /// Cumulative fluid entering the matrix through its boundary, drained and prescribed-flux
    /// (m²; negative = outflow).
    pub boundary_inflow: f64,
    step_boundary_inflow: f64,
    /// Set by [`Simulation::advance_to`] for a step's first attempt: a step whose time-error
    /// estimate exceeds 4× `time.error_tolerance` is rejected (before commit), and the
    /// estimate kept here.
    error_reject: bool,
    rejected_error: f64,
    /// Position of the damage front (distance from the injection point) at `t`.
    pub front: f64,
    /// Interface elements whose fluid terms (flow, storage, pressure load) are assembled in the
    /// next step, and the pressure nodes they touch (the others are held by `dry_pressure`).
    /// On prescribed lines: every element connected to an injection point along lines. In fracturable
    /// regions: the wetted elements and the ring of intact ones touching their pressure nodes,
    /// into which the fluid front can advance within a step (intact rock does not conduct).
    pub active: Vec<bool>,
    pub pnode_active: Vec<bool>,
    /// Inserted interface elements: all, except under `mesh.insertion = "on_demand"` the edges
    /// of fracturable regions not reached yet (their faces share their unknowns).
    pub iface_on: Vec<bool>,
    scale_col: Vec<f64>,
    row_scale: Vec<f64>,
    /// Scaled Jacobian values of the current factorization, and its row scaling.
    factored_values: Vec<f64>,
    factored_row_scale: Vec<f64>,
    /// The last Krylov solve needed more than half of `reuse_max_krylov`: factorize next.
    refresh_factorization: bool,
    /// Krylov directions of the earlier solves of this step attempt (GCR recycling).
    recycled: Recycled,
    /// Branch switches of the interface points in the current Newton solve.
    branch_tracker: BranchTracker,
    /// Print Newton iterations (environment variable `MONOFRAC_DEBUG`).
    pub debug: bool,
}

impl Simulation {
    /// A simulation with the case's linear solver (`[linear_solver]`).
    ///
    /// # Panics
    /// If the linear solver cannot be set up; [`Simulation::try_new`] returns the error instead.
    pub fn new(model: Model) -> Simulation {
        Self::try_new(model, &[]).unwrap_or_else(|e| panic!("{e}"))
    }

    /// A simulation with the case's linear solver; `solver_options` are extra PETSc options
    /// (from the command line).
    pub fn try_new(
        model: Model,
        solver_options: &[String],
    ) -> Result<Simulation, LinearSolverError> {
        let solver = make_solver(&model.case.linear_solver, solver_options)?;
        Self::with_solver(model, solver)
    }

    /// A simulation that uses the given linear solver.
    pub fn with_solver(
        model: Model,
        mut solver: Box<dyn LinearSolver>,
    ) -> Result<Simulation, LinearSolverError> {
        let t0 = Instant::now();
        let settings = Settings::from_model(&model);
        let skip: Vec<bool> = if model.on_demand.is_some() {
            model.iface_on0.iter().map(|&on| !on).collect()
        } else {
            Vec::new()
        };
        let assembler = Assembler::with_skip(&model.terms, &model.dofs, skip);
        solver.set_field_layout(&model.dofs.dof_field);
        solver.analyze(assembler.n, &assembler.col_ptr, &assembler.row_idx)?;
        let scale_col = model
            .dofs
            .dof_field
            .iter()
            .map(|&f| model.scales.unknown(f))
            .collect();
        let x = model.x0.clone();
        let hist = model.hist0.clone();
        let iface_on = model.iface_on0.clone();
        let n = assembler.n;
        let dt = settings.dt_initial;
        let t_start = model.case.time.start;
        let mut sim = Simulation {
            model,
            settings,
            assembler,
            solver,
            x_prev: x.clone(),
            x,
            hist,
            t: t_start,
            dt,
            dt_prev: dt,
            timing: Timing::default(),
            counters: Counters::default(),
            dts: Vec::new(),
            injected: 0.0,
            initial_volume: 0.0,
            initial_matrix: 0.0,
            leaked: 0.0,
            leaked_coupled: 0.0,
            boundary_inflow: 0.0,
            step_boundary_inflow: 0.0,
            error_reject: false,
            rejected_error: 0.0,
            front: 0.0,
            active: Vec::new(),
            pnode_active: Vec::new(),
            iface_on: Vec::new(),
            scale_col,
            row_scale: vec![1.0; n],
            factored_values: Vec::new(),
            factored_row_scale: Vec::new(),
            refresh_factorization: false,
            recycled: Recycled::default(),
            branch_tracker: BranchTracker::default(),
            debug: std::env::var_os("MONOFRAC_DEBUG").is_some(),
        };
        sim.iface_on = iface_on;
        sim.front = sim.front_position(&sim.hist.wet.clone());
        sim.update_active();
        // fluid already stored at t = 0 (storage history and the mass balance start from it)
        if let Some(st) = &sim.model.storage {
            for e in 0..sim.hist.mass.len() {
                if sim.active[e] {
                    sim.hist.mass[e] = st.content(e, &sim.x);
                }
            }
        }
        sim.initial_volume = sim.fracture_volume();
        sim.initial_matrix = sim.model.matrix_content(&sim.x);
        sim.timing.assembly_s += t0.elapsed().as_secs_f64();
        Ok(sim)
    }

    /// The evolving state (for a checkpoint).
    pub fn state(&self) -> SimState {
        SimState {
            x: self.x.clone(),
            x_prev: self.x_prev.clone(),
            hist: self.hist.clone(),
            wet_cover: self.hist.wet_cover.clone(),
            t: self.t,
            dt: self.dt,
            dt_prev: self.dt_prev,
            timing: self.timing.clone(),
            counters: self.counters.clone(),
            dts: self.dts.clone(),
            injected: self.injected,
            initial_volume: self.initial_volume,
            initial_matrix: self.initial_matrix,
            leaked: self.leaked,
            leaked_coupled: self.leaked_coupled,
            boundary_inflow: self.boundary_inflow,
            front: self.front,
            iface_on: self.iface_on.clone(),
        }
    }

    /// Inserts the interface elements `elems` (`mesh.insertion = "on_demand"`): unties their
    /// faces, renumbers the unknowns and redoes the symbolic analysis of the new pattern.
    pub fn insert_interfaces(&mut self, elems: &[usize]) -> Result<(), LinearSolverError> {
        let Some(od) = &self.model.on_demand else {
            return Ok(());
        };
        for &e in elems {
            if !self.iface_on[e] {
                self.iface_on[e] = true;
                self.counters.interfaces_inserted += 1;
            }
        }
        if self.debug {
            eprintln!(
                "      inserting {} interfaces at t = {:.6e} s: {:?}",
                elems.len(),
                self.t,
                &elems[..elems.len().min(12)]
            );
        }
        let (dofs, _) = od.dofs(&self.model.dofs, &self.model.mesh, &self.iface_on);
        self.model.dofs = dofs;
        let skip: Vec<bool> = self.iface_on.iter().map(|&on| !on).collect();
        let ta = Instant::now();
        self.assembler = Assembler::with_skip(&self.model.terms, &self.model.dofs, skip);
        self.solver.set_field_layout(&self.model.dofs.dof_field);
        self.solver.analyze(
            self.assembler.n,
            &self.assembler.col_ptr,
            &self.assembler.row_idx,
        )?;
        self.timing.assembly_s += ta.elapsed().as_secs_f64();
        self.scale_col = self
            .model
            .dofs
            .dof_field
            .iter()
            .map(|&f| self.model.scales.unknown(f))
            .collect();
        self.row_scale = vec![1.0; self.assembler.n];
        self.factored_values.clear();
        self.recycled.clear();
        Ok(())
    }

    /// Continues from a saved state; refuses one whose sizes do not fit this model.
    pub fn restore(&mut self, mut s: SimState) -> Result<(), String> {
        let n = self.x.len();
        let h = &self.hist;
        // Checkpoints from before the Carter state became the paid volume per element end
        // (checkpoint version 1) have no entries: zero is the state of a run without Carter
        // leak-off; the old per-node clocks of a run with it do not convert.
        if s.hist.leak_paid.is_empty() && !h.leak_paid.is_empty() {
            if self.model.leakoff.is_some() {
                return Err("the checkpoint holds Carter leak-off in the format before \
                     2026-12-24 (a clock per pressure node); this \
                     monofrac keeps the volume paid per element end: continue it with the \
                     monofrac that wrote it, or run the case again from the start"
                    .into());
            }
            s.hist.leak_paid = vec![[0.0; 2]; h.leak_paid.len()];
        }
        if self.model.apparent.is_some() && s.hist.toughness.len() != h.toughness.len() {
            return Err(format!(
                "the checkpoint has {} apparent-toughness factors, the model {} (fracture.tip_asymptote = \"viscous\"): it was written without the tip asymptote; continue it with the case it was written with, or run this one from the start",
                s.hist.toughness.len(),
                h.toughness.len()
            ));
        }
        let sizes = [
            ("unknowns", s.x.len(), n),
            ("previous unknowns", s.x_prev.len(), n),
            (
                "interface damage points",
                s.hist.damage.len(),
                h.damage.len(),
            ),
            ("interface elements", s.hist.wet.len(), h.wet.len()),
            ("pressure nodes", s.hist.t_wet.len(), h.t_wet.len()),
            (
                "leak-off entries",
                s.hist.leak_paid.len(),
                h.leak_paid.len(),
            ),
            ("fluid storage entries", s.hist.mass.len(), h.mass.len()),
        ];
        for (what, got, want) in sizes {
            if got != want {
                return Err(format!(
                    "the checkpoint has {got} {what}, the model {want}: not a state of this case and mesh"
                ));
            }
        }
        if !(s.t.is_finite() && s.dt > 0.0 && s.dt_prev > 0.0) {
            return Err(format!("bad time state t = {}, dt = {}", s.t, s.dt));
        }
        if !s.wet_cover.is_empty() && s.wet_cover.len() != self.hist.damage.len() {
            return Err(format!(
                "the checkpoint has {} fluid-loaded interface parts, the model {}",
                s.wet_cover.len(),
                self.hist.damage.len()
            ));
        }
        self.x = s.x;
        self.x_prev = s.x_prev;
        self.hist = s.hist;
        self.hist.wet_cover = s.wet_cover;
        // checkpoints from before friction have no plastic slip: start it at zero
        let ne = self.hist.damage.len();
        if self.hist.slip_p.len() != ne {
            self.hist.slip_p = vec![[0.0; 3]; ne];
        }
        self.t = s.t;
        self.dt = s.dt;
        self.dt_prev = s.dt_prev;
        self.timing = s.timing;
        self.counters = s.counters;
        self.dts = s.dts;
        self.injected = s.injected;
        self.initial_volume = s.initial_volume;
        self.initial_matrix = s.initial_matrix;
        self.leaked = s.leaked;
        self.leaked_coupled = s.leaked_coupled;
        self.boundary_inflow = s.boundary_inflow;
        self.front = s.front;
        self.factored_values.clear();
        self.recycled.clear();
        if self.model.on_demand.is_some() {
            let ne = self.iface_on.len();
            let on: Vec<usize> = if s.iface_on.len() == ne {
                (0..ne).filter(|&e| s.iface_on[e]).collect()
            } else {
                // a checkpoint without the set: the elements whose faces have separated
                let g = &self.model.geo;
                (0..ne)
                    .filter(|&e| {
                        (0..g.elems[e].npt).any(|k| {
                            let (p, m) = (g.elems[e].plus[k], g.elems[e].minus[k]);
                            self.x[2 * p] != self.x[2 * m] || self.x[2 * p + 1] != self.x[2 * m + 1]
                        }) || self.hist.damage[e].iter().any(|&d| d > 0.0)
                    })
                    .collect()
            };
            // the restored counters already count these insertions
            let counted = self.counters.interfaces_inserted;
            self.insert_interfaces(&on).map_err(|e| e.to_string())?;
            self.counters.interfaces_inserted = counted;
        }
        // the active set of the restored wetting, without the pressure a node takes when it
        // joins the set: the checkpoint's x already holds it (re-initialising from the fresh
        // model's set would move the restarted run off the uninterrupted one)
        self.pnode_active.clear();
        self.update_active();
        Ok(())
    }

    /// Recomputes [`Simulation::active`] and [`Simulation::pnode_active`] from the committed
    /// wetting. A pressure node that joins the set takes the mean pressure of the active nodes it
    /// is joined to (fluid enters a newly reached interface at the pressure of the network, not
    /// at the value its dry row held).
    fn update_active(&mut self) {
        let m = &self.model;
        let ne = m.hydraulic.len();
        let np = m.dofs.n_pnodes;
        let wet_p = self.pnode_wet(&self.hist.wet);
        let active: Vec<bool> = (0..ne)
            .map(|e| {
                m.hydraulic[e]
                    && self.iface_on.get(e).copied().unwrap_or(true)
                    && (m.line_hydraulic[e]
                        || self.hist.wet[e]
                        || m.geo.elems[e].pnodes.iter().any(|&p| wet_p[p]))
            })
            .collect();
        let pa = self.pnode_wet(&active);
        if self.pnode_active.len() == np {
            for (v, p) in self.joined_pressures(&self.x, &active, &self.pnode_active, &pa) {
                self.x[v] = p;
                if let Some(q) = self.x_prev.get_mut(v) {
                    *q = p;
                }
            }
        }
        self.active = active;
        self.pnode_active = pa;
    }

    /// The pressure each node joining the active pressure set (`now` but not `was`) takes in
    /// state `x`: the mean over the active elements joining it to a node that was active
    /// (fluid enters a newly reached interface at the pressure of the network). Returns
    /// (variable, pressure) pairs.
    fn joined_pressures(
        &self,
        x: &[f64],
        active: &[bool],
        was: &[bool],
        now: &[bool],
    ) -> Vec<(usize, f64)> {
        let m = &self.model;
        let mut sum = vec![(0.0, 0usize); m.dofs.n_pnodes];
        for (e, g) in m.geo.elems.iter().enumerate() {
            if !active[e] {
                continue;
            }
            let [a, b] = g.pnodes;
            for (i, j) in [(a, b), (b, a)] {
                if now[i] && !was[i] && was[j] {
                    sum[i].0 += x[m.dofs.pf_var(j)];
                    sum[i].1 += 1;
                }
            }
        }
        sum.iter()
            .enumerate()
            .filter(|(_, &(_, n))| n > 0)
            .map(|(i, &(s, n))| (m.dofs.pf_var(i), s / n as f64))
            .collect()
    }

    fn pnode_wet(&self, wet: &[bool]) -> Vec<bool> {
        let mut pw = vec![false; self.model.dofs.n_pnodes];
        if pw.is_empty() {
            return pw;
        }
        for (e, g) in self.model.geo.elems.iter().enumerate() {
            if wet[e] {
                pw[g.pnodes[0]] = true;
                pw[g.pnodes[1]] = true;
            }
        }
        pw
    }

    /// Farthest wetted pressure node from the injection point.
    fn front_position(&self, wet: &[bool]) -> f64 {
        let pw = self.pnode_wet(wet);
        pw.iter()
            .enumerate()
            .filter(|(_, &w)| w)
            .map(|(i, _)| self.model.dist_inj.get(i).copied().unwrap_or(0.0))
            .filter(|d| d.is_finite())
            .fold(0.0, f64::max)
    }

    /// Scaled residual norms: max |R_u| / F_ref, Σ |R_pf| / Q_ref and Σ |R_pm| / Q_m.
    fn norms(&self, r: &[f64]) -> (f64, f64, f64) {
        let (mut ru, mut rp, mut rm) = (0.0f64, 0.0f64, 0.0f64);
        for (d, f) in self.model.dofs.dof_field.iter().enumerate() {
            match f {
                Field::U => ru = ru.max(r[d].abs()),
                Field::Pf | Field::Qc | Field::Pw => rp += r[d].abs(),
                Field::Pm => rm += r[d].abs(),
            }
        }
        (
            ru / self.model.scales.force,
            rp / self.model.scales.q,
            rm / self.model.scales.q_m,
        )
    }

    fn merit(&self, r: &[f64]) -> f64 {
        (0..self.model.dofs.dof_field.len())
            .map(|d| {
                let v = r[d] / self.residual_scale(d);
                v * v
            })
            .sum()
    }

    /// The scale of the residual of dof `d` in the merit: force for momentum, flux for the
    /// mass rows of the fracture (and the wellbore) and of the matrix.
    fn residual_scale(&self, d: usize) -> f64 {
        let sc = &self.model.scales;
        match self.model.dofs.dof_field[d] {
            Field::U => sc.force,
            Field::Pf | Field::Qc | Field::Pw => sc.q,
            Field::Pm => sc.q_m,
        }
    }

    fn add_step(&self, x: &mut [f64], dx: &[f64], alpha: f64) {
        for (v, &d) in self.model.dofs.var_dof.iter().enumerate() {
            if d != FIXED {
                x[v] += alpha * dx[d];
            }
        }
        self.project_cavities(x);
    }

    /// With a cavitation limit the fill fraction of a cavity is at least 0: an iterate that
    /// overshoots into the cavity branch (a first step into a closed notch asks for −5e8 Pa at a
    /// fine path's first node), or a node joining the wet network with the pressure it held
    /// while dry, is projected onto the empty state. The solution lies inside (the regularising
    /// slope feeds every cavity a little), so near convergence nothing is projected.
    fn project_cavities(&self, x: &mut [f64]) {
        if let Some(c) = self.model.cavitation() {
            let base = 2 * self.model.dofs.n_nodes;
            let empty = c.pressure - Cavitation::MODULUS;
            for v in &mut x[base..base + self.model.dofs.n_pnodes] {
                *v = v.max(empty);
            }
        }
    }

    /// Debugging aid (`MONOFRAC_DEBUG_ROWS=1` with `MONOFRAC_DEBUG`): the fracture-pressure rows
    /// that carry most of the fluid residual of the last assembly, with their node's position,
    /// pressure, opening of the adjacent elements and their wet cover.
    fn debug_fluid_rows(&self, x: &[f64]) {
        let dofs = &self.model.dofs;
        let geo = &self.model.geo;
        let base = 2 * dofs.n_nodes;
        let mut rows: Vec<(f64, usize)> = (0..dofs.n_pnodes)
            .filter_map(|k| {
                let d = dofs.var_dof[base + k];
                (d != FIXED).then(|| (self.assembler.residual[d].abs() / self.model.scales.q, k))
            })
            .collect();
        rows.sort_by(|a, b| b.0.total_cmp(&a.0));
        for &(r, k) in rows.iter().take(4) {
            let mut info = String::new();
            for (e, g) in geo.elems.iter().enumerate() {
                // the ends a, b are the Lobatto points 0 and 1
                for end in 0..2 {
                    if g.pnodes[end] == k {
                        let w = geo.jump(e, end, x)[1];
                        let c = self.hist.wet_cover.get(e).copied().unwrap_or([1.0, -1.0]);
                        info.push_str(&format!(
                            " [e{e} end{end} at ({:.3},{:.3}) w={w:.3e} D={:.3} wet={} cover=({:.3},{:.3})]",
                            g.x[end][0], g.x[end][1], self.hist.damage[e][end], self.hist.wet[e], c[0], c[1]
                        ));
                    }
                }
            }
            let p = x[base + k];
            let tw = self.hist.t_wet.get(k).copied().unwrap_or(f64::INFINITY);
            eprintln!(
                "      row p{k}: |R|={r:.3e} p={p:.6e} active={} t_wet={tw:.6e}{info}",
                self.pnode_active.get(k).copied().unwrap_or(true)
            );
        }
    }

    /// Debugging aid (`MONOFRAC_DEBUG_TERMS=1` with `MONOFRAC_DEBUG`): how far each term's
    /// residual is from linear along the Newton direction, `r(x + α dx) − r(x) − α D r(x)[dx]`
    /// at α = 1/2 (the derivative by a difference at 1e-6), in the merit's scaling and relative
    /// to the merit at `x`, with the dof where it is largest. The term that makes a full step
    /// overshoot is the one to look at.
    #[allow(clippy::too_many_arguments)]
    fn debug_term_nonlinearity(
        &mut self,
        x: &[f64],
        x_old: &[f64],
        t: f64,
        dt: f64,
        secant: bool,
        dx: &[f64],
        phi0: f64,
    ) {
        let (alpha, eps) = (0.5, 1e-6);
        let mut out = Vec::new();
        for i in 0..self.model.terms.len() {
            let at = |s: &mut Self, a: f64| {
                let mut trial = x.to_vec();
                s.add_step(&mut trial, dx, a);
                s.assemble_terms_at(i..i + 1, &trial, x_old, t, dt, secant, false);
                s.assembler.residual.clone()
            };
            let r0 = at(self, 0.0);
            let re = at(self, eps);
            let ra = at(self, alpha);
            let d: Vec<f64> = (0..r0.len())
                .map(|k| ra[k] - r0[k] - alpha / eps * (re[k] - r0[k]))
                .collect();
            let m = self.merit(&d);
            let w = |k: usize| (d[k] / self.residual_scale(k)).abs();
            let worst = (0..d.len())
                .max_by(|&a, &b| w(a).total_cmp(&w(b)))
                .unwrap_or(0);
            out.push((m / phi0, self.model.terms[i].name(), worst));
        }
        // the wet interface point whose opening the direction changes most against its own
        let mut full = x.to_vec();
        self.add_step(&mut full, dx, 1.0);
        let w_res = self.model.case.fracture.w_res();
        let mut big = (0.0, 0, 0, 0.0, 0.0);
        for e in 0..self.model.geo.elems.len() {
            if !self.active.get(e).copied().unwrap_or(false) {
                continue;
            }
            for k in 0..self.model.geo.elems[e].npt {
                let w0 = self.model.geo.jump(e, k, x)[1];
                let w1 = self.model.geo.jump(e, k, &full)[1];
                let ratio = (w1.max(0.0) - w0.max(0.0)).abs() / (w0.max(0.0) + w_res);
                if ratio > big.0 {
                    big = (ratio, e, k, w0, w1);
                }
            }
        }
        eprintln!(
            "      largest opening change along dx: element {} point {} from {:.3e} to {:.3e} m at α = 1 ({:.1}× its hydraulic aperture; damage {:.4})",
            big.1,
            big.2,
            big.3,
            big.4,
            big.0,
            self.hist.damage.get(big.1).map_or(0.0, |d| d[big.2])
        );
        out.sort_by(|a, b| b.0.total_cmp(&a.0));
        for (v, name, k) in out.iter().take(4) {
            eprintln!(
                "      nonlinearity at 1/2: {name:<24} {v:.3e} of the merit (largest at dof {k}, {:?})",
                self.model.dofs.dof_field[*k]
            );
        }
    }

    /// Assembles the residual (and the Jacobian when `jacobian`) at `x` for the step `(t − dt, t]`.
    fn assemble_at(
        &mut self,
        x: &[f64],
        x_old: &[f64],
        t: f64,
        dt: f64,
        secant: bool,
        jacobian: bool,
    ) {
        let all = 0..self.model.terms.len();
        self.assemble_terms_at(all, x, x_old, t, dt, secant, jacobian);
    }

    /// [`Self::assemble_at`] for the terms `terms` of the model only.
    #[allow(clippy::too_many_arguments)]
    fn assemble_terms_at(
        &mut self,
        terms: std::ops::Range<usize>,
        x: &[f64],
        x_old: &[f64],
        t: f64,
        dt: f64,
        secant: bool,
        jacobian: bool,
    ) {
        let ta = Instant::now();
        let ctx = Ctx {
            x,
            x_old,
            t,
            dt,
            hist: &self.hist,
            wet: &self.active,
            pnode_wet: &self.pnode_active,
            t_wet: &self.hist.t_wet,
            dry_scale: self.model.scales.q / self.model.scales.p,
            secant,
        };
        self.assembler
            .assemble(&self.model.terms[terms], &self.model.dofs, &ctx, jacobian);
        self.timing.assembly_s += ta.elapsed().as_secs_f64();
    }

    /// Newton on all unknowns for the step ending at `t`.
    fn newton(&mut self, x: &mut [f64], t: f64, dt: f64) -> Result<NewtonResult, NewtonFailure> {
        let x_old = self.x.clone();
        self.project_cavities(x);
        if self.settings.reuse != ReuseFactorization::Run {
            self.recycled.clear();
        }
        let mut factor_s = 0.0;
        let mut it = 0;
        let n = self.assembler.n;
        let mut dx = vec![0.0; n];
        let mut last_dx = f64::INFINITY;
        let mut floor_p = 0.0;
        let mut floor_m = 0.0;
        let mut bad_dirs = 0;
        let mut last_alpha = 1.0;
        let mut prev_pattern: Vec<u8> = Vec::new();
        // Set when a secant direction was not a descent direction: the iteration is repeated
        // from the same iterate with the consistent tangent, whose direction always is (its
        // directional derivative of the merit is exactly −2 φ).
        let mut force_consistent = false;
        let mut history = Vec::new();
        // The wet part of each interface element (its cover, the front located inside it)
        // follows the iterate, but the Jacobian holds it fixed, so a front that hops between
        // two positions is chased by Newton. It is frozen after `freeze_cover_after` iterations;
        // with `freeze_cover_on_reversal` also as soon as a front moves back against its last
        // move, and then refreshed from the converged state if that moves it by more than
        // COVER_TOL, at most COVER_REFRESHES times (docs/stability.md "Fronts that hop").
        let on_reversal = self.settings.freeze_cover_on_reversal;
        let mut cover_frozen = false;
        let mut cover_refreshes = 0;
        let mut cover_move: Vec<[f64; 2]> = Vec::new();
        self.hist
            .wet_cover
            .resize(self.hist.damage.len(), [1.0, -1.0]);
        update_cover(
            &self.model,
            &mut self.hist.wet_cover,
            &self.hist.damage,
            &self.hist.toughness,
            x,
        );
        loop {
            // Tangent: consistent (quadratic convergence) once the loading pattern of the
            // interface points has settled and full steps are accepted; secant while points are
            // still switching between elastic, softening, unloading and broken (robust).
            let pattern = self.branch_pattern(x);
            let loading_changed = pattern.len() != prev_pattern.len()
                || pattern
                    .iter()
                    .zip(&prev_pattern)
                    .any(|(a, b)| (a ^ b) & branches::LOADING != 0);
            let cut = last_alpha < 1.0 && self.settings.secant_after_cut;
            let secant = !force_consistent && it > 0 && (loading_changed || cut);
            force_consistent = false;
            if it == 0 {
                self.branch_tracker.start(&pattern);
            } else {
                self.branch_tracker.observe(&pattern);
            }
            self.assemble_at(x, &x_old, t, dt, secant, true);
            let (ru, rp, rm) = self.norms(&self.assembler.residual);
            history.push([ru, rp, rm]);
            if self.debug {
                eprintln!("    newton t={t:.5e} dt={dt:.3e} it={it} |R_u|={ru:.3e} |R_p|={rp:.3e}");
                if std::env::var_os("MONOFRAC_DEBUG_ROWS").is_some() {
                    self.debug_fluid_rows(x);
                }
                let same_points = pattern.len() == prev_pattern.len();
                if let Some(law) = self.model.law.filter(|_| same_points) {
                    // the points that changed branch since the last iterate
                    let geo = &self.model.geo;
                    let mut i = 0;
                    for e in 0..geo.elems.len() {
                        for k in 0..geo.elems[e].npt {
                            if pattern[i] != prev_pattern[i] {
                                let j = geo.jump(e, k, x);
                                let d = law
                                    .at_with(&self.model.strength, &self.hist.toughness, e)
                                    .respond(j[0], j[1], self.hist.damage[e][k]);
                                eprintln!(
                                    "      switch e={e} k={k} {} -> {}  jump=({:.3e},{:.3e}) D={:.6}",
                                    branches::describe(prev_pattern[i]),
                                    branches::describe(pattern[i]),
                                    j[0],
                                    j[1],
                                    d.damage
                                );
                            }
                            i += 1;
                        }
                    }
                }
            }
            prev_pattern = pattern;
            if let Some(sig) = crate::interrupt::requested() {
                return Err(NewtonFailure {
                    kind: FailureKind::Interrupted,
                    reason: format!("interrupted by {}", crate::interrupt::name(sig)),
                    res_u: ru,
                    res_p: rp,
                    res_m: rm,
                });
            }
            if !ru.is_finite() || !rp.is_finite() || !rm.is_finite() {
                return Err(NewtonFailure {
                    kind: FailureKind::Other,
                    reason: "non-finite residual".into(),
                    res_u: ru,
                    res_p: rp,
                    res_m: rm,
                });
            }
            // Converged, or stagnating at round-off: the last correction was negligible and the
            // residual is within a small factor of the tolerance. The fluid rows cannot be
            // closed below round-off of their largest terms (a conductance times the pressure
            // scale: huge for an inviscid fluid), estimated from the last row scaling.
            let tol_p = self.settings.tol_p.max(floor_p);
            let tol_m = self.settings.tol_p.max(floor_m);
            let stalled = it > 0
                && last_dx <= 1e-10
                && ru <= 1e3 * self.settings.tol_u
                && rp <= 1e3 * tol_p
                && rm <= 1e3 * tol_m;
            if (ru <= self.settings.tol_u && rp <= tol_p && rm <= tol_m) || stalled {
                if cover_frozen && cover_refreshes < COVER_REFRESHES {
                    let mut c = self.hist.wet_cover.clone();
                    update_cover(
                        &self.model,
                        &mut c,
                        &self.hist.damage,
                        &self.hist.toughness,
                        x,
                    );
                    let moved = c
                        .iter()
                        .zip(&self.hist.wet_cover)
                        .map(|(a, b)| (a[0] - b[0]).abs().max((a[1] - b[1]).abs()))
                        .fold(0.0, f64::max);
                    if self.debug {
                        eprintln!(
                            "      frozen cover: the converged state moves it by {moved:.3e}"
                        );
                    }
                    if moved > COVER_TOL {
                        self.hist.wet_cover = c;
                        cover_refreshes += 1;
                        cover_frozen = false;
                        history.clear();
                        continue;
                    }
                }
                return Ok(NewtonResult {
                    iterations: it,
                    max_iterations: it,
                    history,
                    res_u: ru,
                    res_p: rp,
                    res_m: rm,
                    factor_s,
                    branches: self.branch_tracker.stats(),
                });
            }
            // Stagnation: no factor 2 on the residual (relative to its tolerance) over the
            // last STALL_WINDOW iterations. A point cycling between two branches (loading and
            // unloading at the neutral threshold, a contact kink) holds the residual flat to the
            // iteration limit; cutting the step at once saves the rest of the iterations.
            let score = |h: &[f64; 3]| (h[0] / self.settings.tol_u).max(h[1].max(h[2]) / tol_p);
            let stagnant = history.len() > 2 * STALL_WINDOW && {
                let (before, recent) = history.split_at(history.len() - STALL_WINDOW);
                let best = |hs: &[[f64; 3]]| hs.iter().map(score).fold(f64::INFINITY, f64::min);
                best(recent) >= 0.5 * best(before)
            };
            if it >= self.settings.max_iterations || stagnant {
                let why = if stagnant && it < self.settings.max_iterations {
                    format!(" (stagnant over the last {STALL_WINDOW})")
                } else {
                    String::new()
                };
                return Err(NewtonFailure {
                    kind: FailureKind::MaxIterations,
                    reason: format!("no convergence in {it} Newton iterations{why}"),
                    res_u: ru,
                    res_p: rp,
                    res_m: rm,
                });
            }
            it += 1;
            self.counters.newton_iterations += 1;
            // Scale: columns by field magnitude, rows equilibrated (max norm).
            let a = &mut self.assembler;
            self.row_scale.iter_mut().for_each(|s| *s = 0.0);
            for j in 0..n {
                for k in a.col_ptr[j]..a.col_ptr[j + 1] {
                    a.values[k] *= self.scale_col[j];
                    let i = a.row_idx[k];
                    self.row_scale[i] = self.row_scale[i].max(a.values[k].abs());
                }
            }
            floor_p = 0.0;
            floor_m = 0.0;
            for (i, f) in self.model.dofs.dof_field.iter().enumerate() {
                match f {
                    Field::Pf | Field::Qc | Field::Pw => {
                        floor_p += 64.0 * f64::EPSILON * self.row_scale[i]
                    }
                    Field::Pm => floor_m += 64.0 * f64::EPSILON * self.row_scale[i],
                    Field::U => {}
                }
            }
            floor_p /= self.model.scales.q;
            floor_m /= self.model.scales.q_m;
            for s in self.row_scale.iter_mut() {
                *s = if *s > 0.0 { 1.0 / *s } else { 1.0 };
            }
            for j in 0..n {
                for k in a.col_ptr[j]..a.col_ptr[j + 1] {
                    a.values[k] *= self.row_scale[a.row_idx[k]];
                }
            }
            // The matrix changes little from one Newton iteration to the next: solve with it by
            // GCR (minimal residual, as GMRES) over the directions of this step's earlier solves
            // and then with the factorization of an earlier matrix as preconditioner (scaled the
            // same way: Â ≈ diag(s / s₀) Â₀, so Â⁻¹ ≈ Â₀⁻¹ diag(s₀ / s)). Not on the first
            // iteration of an attempt under "step", nor when the last solve was slow or after a
            // new pattern.
            let same_values = self.factored_values.as_slice() == a.values.as_slice();
            let have = self.factored_values.len() == a.values.len() && !same_values;
            let try_krylov = have
                && self.solver.is_direct()
                && !self.refresh_factorization
                && match self.settings.reuse {
                    ReuseFactorization::Never => false,
                    ReuseFactorization::Step => it > 1,
                    ReuseFactorization::Run => true,
                };
            let mut krylov_done = false;
            if try_krylov {
                let ts = Instant::now();
                let b: Vec<f64> = (0..n).map(|i| -a.residual[i] * self.row_scale[i]).collect();
                let ratio: Vec<f64> = (0..n)
                    .map(|i| self.factored_row_scale[i] / self.row_scale[i])
                    .collect();
                let solver = &self.solver;
                let out = gcr(
                    &CscRef {
                        n,
                        col_ptr: &a.col_ptr,
                        row_idx: &a.row_idx,
                        values: &a.values,
                    },
                    |v| {
                        v.iter_mut().zip(&ratio).for_each(|(vi, r)| *vi *= r);
                        solver.solve_in_place(v)
                    },
                    &b,
                    &mut dx,
                    KRYLOV_TOL,
                    self.settings.reuse_max_krylov,
                    &mut self.recycled,
                    RECYCLED_DIRECTIONS,
                );
                self.timing.solve_s += ts.elapsed().as_secs_f64();
                self.counters.krylov_solves += 1;
                if let Ok(o) = &out {
                    self.counters.linear_iterations += o.iterations;
                    self.refresh_factorization = 2 * o.iterations > self.settings.reuse_max_krylov;
                }
                match out {
                    Ok(o) if o.converged => krylov_done = true,
                    _ => self.counters.krylov_fallbacks += 1,
                }
            }
            if !krylov_done {
                self.refresh_factorization = false;
                // The scaled matrix of a linear scene (poroelastic consolidation) repeats exactly
                // while Δt does: reuse the factorization of the same values.
                let fac = if same_values {
                    self.counters.reused_factorizations += 1;
                    Ok(())
                } else {
                    let tf = Instant::now();
                    let fac = self.solver.factor(&CscRef {
                        n,
                        col_ptr: &a.col_ptr,
                        row_idx: &a.row_idx,
                        values: &a.values,
                    });
                    let el = tf.elapsed().as_secs_f64();
                    factor_s += el;
                    self.timing.factorization_s += el;
                    self.counters.factorizations += 1;
                    if fac.is_ok() {
                        self.factored_values.clone_from(&a.values);
                        self.factored_row_scale.clone_from(&self.row_scale);
                    } else {
                        self.factored_values.clear();
                    }
                    fac
                };
                let solver_failure = |e: LinearSolverError| NewtonFailure {
                    kind: FailureKind::Other,
                    reason: e.to_string(),
                    res_u: ru,
                    res_p: rp,
                    res_m: rm,
                };
                fac.map_err(solver_failure)?;
                for i in 0..n {
                    dx[i] = -a.residual[i] * self.row_scale[i];
                }
                let ts = Instant::now();
                let solved = self.solver.solve_in_place(&mut dx);
                // Failed (iterative) solves count too: their time and iterations were spent.
                self.timing.solve_s += ts.elapsed().as_secs_f64();
                self.counters.linear_iterations += self.solver.last_iterations().unwrap_or(0);
                solved.map_err(solver_failure)?;
            }
            for i in 0..n {
                dx[i] *= self.scale_col[i];
            }
            // Line search on the scaled residual norm.
            let phi0 = self.merit(&self.assembler.residual);
            if self.debug {
                let mut trial = x.to_vec();
                let mut line = String::new();
                for a in [1e-8, 1e-6, 1e-4, 1e-2, 0.1, 0.5, 1.0] {
                    trial.copy_from_slice(x);
                    self.add_step(&mut trial, &dx, a);
                    self.assemble_at(&trial, &x_old, t, dt, secant, false);
                    let phi = self.merit(&self.assembler.residual);
                    line.push_str(&format!(" {a:.0e}:{:.6}", phi / phi0));
                }
                eprintln!("      merit ratio along dx:{line}");
                if std::env::var_os("MONOFRAC_DEBUG_TERMS").is_some() {
                    self.debug_term_nonlinearity(x, &x_old, t, dt, secant, &dx, phi0);
                }
            }
            let mut alpha = 1.0;
            if self.settings.line_search {
                let mut best = (f64::INFINITY, 1.0);
                let mut trial = x.to_vec();
                for ls in 0..8 {
                    trial.copy_from_slice(x);
                    self.add_step(&mut trial, &dx, alpha);
                    self.assemble_at(&trial, &x_old, t, dt, secant, false);
                    let phi = self.merit(&self.assembler.residual);
                    if phi.is_finite() && phi < best.0 {
                        best = (phi, alpha);
                    }
                    if phi.is_finite() && phi <= (1.0 - 1e-4 * alpha) * phi0 {
                        break;
                    }
                    if ls < 7 {
                        self.counters.line_search_backtracks += 1;
                        alpha *= 0.5;
                    }
                }
                // No sufficient decrease: take the best trial if it improves the merit. If none
                // does, the direction is not a descent direction (a kink of the interface laws
                // between the iterates); take the shortest step once, fail on the second time
                // so the step is cut.
                if best.0 < phi0 {
                    alpha = best.1;
                    bad_dirs = 0;
                } else if secant {
                    self.counters.secant_retries += 1;
                    if self.debug {
                        eprintln!("      secant direction: no descent, retried with the consistent tangent");
                    }
                    force_consistent = true;
                    continue;
                } else {
                    bad_dirs += 1;
                    if bad_dirs >= 2 {
                        return Err(NewtonFailure {
                            kind: FailureKind::NoDescent,
                            reason: "line search found no descent".into(),
                            res_u: ru,
                            res_p: rp,
                            res_m: rm,
                        });
                    }
                    alpha = 1.0 / 128.0;
                }
            }
            if self.debug {
                eprintln!(
                    "      alpha = {alpha}{}",
                    if secant { " (secant)" } else { "" }
                );
            }
            last_alpha = alpha;
            self.add_step(x, &dx, alpha);
            // The wet part follows the iterate until it is frozen (above).
            if it <= self.settings.freeze_cover_after && !cover_frozen {
                if on_reversal {
                    let old = self.hist.wet_cover.clone();
                    update_cover(
                        &self.model,
                        &mut self.hist.wet_cover,
                        &self.hist.damage,
                        &self.hist.toughness,
                        x,
                    );
                    cover_move.resize(old.len(), [0.0; 2]);
                    let mut reversed = false;
                    for (e, (a, b)) in self.hist.wet_cover.iter().zip(&old).enumerate() {
                        for s in 0..2 {
                            let d = a[s] - b[s];
                            if d.abs() > REVERSAL_TOL {
                                if d * cover_move[e][s] < 0.0 {
                                    reversed = true;
                                }
                                cover_move[e][s] = d;
                            }
                        }
                    }
                    if reversed {
                        cover_frozen = true;
                    }
                } else {
                    update_cover(
                        &self.model,
                        &mut self.hist.wet_cover,
                        &self.hist.damage,
                        &self.hist.toughness,
                        x,
                    );
                }
            }
            last_dx = (0..n)
                .map(|i| (alpha * dx[i] / self.scale_col[i]).abs())
                .fold(0.0, f64::max);
        }
    }

    /// Branch of every interface point's law at `x` ([`branches::code`]): the loading state
    /// (0 elastic or unloading, 1 softening, 2 fully broken; what the choice of the secant
    /// tangent looks at), whether its damaged part is in contact and whether its friction
    /// slides.
    fn branch_pattern(&self, x: &[f64]) -> Vec<u8> {
        let Some(law) = &self.model.law else {
            return Vec::new();
        };
        let geo = &self.model.geo;
        let mut out = Vec::with_capacity(3 * geo.elems.len());
        for e in 0..geo.elems.len() {
            let law = law.at_with(&self.model.strength, &self.hist.toughness, e);
            for k in 0..geo.elems[e].npt {
                let j = geo.jump(e, k, x);
                let d0 = self.hist.damage[e][k];
                let sp = self.hist.slip_p[e][k];
                let r = law.respond_full(j[0], j[1], d0, sp, false, f64::INFINITY);
                let loading = if r.damage >= 1.0 {
                    2
                } else if r.damage > d0 {
                    1
                } else {
                    0
                };
                let closed = r.damage > 0.0 && j[1] < 0.0;
                let frictional = law.friction > 0.0 || law.residual_cohesion > 0.0;
                let sliding = closed && frictional && r.plastic_slip != sp;
                out.push(branches::code(loading, closed, sliding));
            }
        }
        out
    }

    /// Trial damage at every interface point of state `x` at the end of a step `dt` (what
    /// would be committed).
    fn trial_damage(&self, x: &[f64], dt: f64) -> Vec<[f64; 3]> {
        let Some(law) = &self.model.law else {
            return Vec::new();
        };
        let geo = &self.model.geo;
        (0..geo.elems.len())
            .map(|e| {
                let mut d = [0.0; 3];
                for (k, dk) in d.iter_mut().enumerate().take(geo.elems[e].npt) {
                    let j = geo.jump(e, k, x);
                    *dk = law
                        .at_with(&self.model.strength, &self.hist.toughness, e)
                        .respond_full(j[0], j[1], self.hist.damage[e][k], 0.0, false, dt)
                        .damage;
                }
                d
            })
            .collect()
    }

    /// Attempts one step of size `dt` from the committed state. On success the new state is
    /// committed and the report returned.
    pub fn try_step(&mut self, dt: f64) -> Result<StepReport, NewtonFailure> {
        self.try_step_with(dt, self.settings.predictor)
    }

    /// As [`Simulation::try_step`], with the predictor (linear extrapolation of the last two
    /// steps as the first Newton guess) on or off.
    pub fn try_step_with(&mut self, dt: f64, predictor: bool) -> Result<StepReport, NewtonFailure> {
        let t = self.t + dt;
        let mut x = self.initial_guess(dt, predictor);
        let mut r = self.newton_counted(&mut x, t, dt)?;
        let mut dmg = self.trial_damage(&x, dt);
        // on-demand insertion: the edges around the damaged points and those the converged
        // state brings to the threshold get their interfaces; if one is past onset the step
        // needed it, and is repeated with it
        let mut repeats = 0;
        while let Some(od) = &self.model.on_demand {
            let (due, past) = od.due(&self.model, &self.iface_on, &x, &dmg, &self.hist.wet);
            if due.is_empty() {
                break;
            }
            self.insert_interfaces(&due).map_err(|e| NewtonFailure {
                kind: FailureKind::Other,
                reason: format!("inserting {} interfaces: {e}", due.len()),
                res_u: r.res_u,
                res_p: r.res_p,
                res_m: r.res_m,
            })?;
            if !past || repeats >= MAX_INSERTION_REPEATS {
                break;
            }
            repeats += 1;
            self.counters.insertion_repeats += 1;
            x = self.initial_guess(dt, predictor);
            let (it, br) = (r.iterations, r.branches);
            r = self.newton_counted(&mut x, t, dt)?;
            r.iterations += it;
            // the step control counts an insertion repeat's iterations with the first solve's
            r.max_iterations = r.iterations;
            r.branches = r.branches.merged(br);
            dmg = self.trial_damage(&x, dt);
        }
        let wet0 = self.hist.wet.clone();
        let saved = self.settings.implicit_wetting.then(|| self.wetting_state());
        if let Some(s) = &saved {
            if let Err(f) = self.wet_within_step(&mut x, &mut r, &mut dmg, t, dt) {
                self.restore_wetting(s.clone());
                return Err(f);
            }
        }
        let newly_wet = (0..wet0.len())
            .filter(|&e| {
                // fresh damage only: an element damaged before this step but dry (a pre-broken
                // path of fracture.broken_paths, damage away from the fluid) is not an advance
                // of the process-zone tip
                !wet0[e]
                    && (dmg[e].iter().any(|&d| d > 0.0) || self.hist.wet[e])
                    && self.hist.intact(e)
            })
            .count();
        if newly_wet as f64 > self.settings.max_tip_advance && dt > self.settings.dt_min * 1.0001 {
            if let Some(s) = saved {
                self.restore_wetting(s);
            }
            self.counters.branch_reversals_rejected += r.branches.reversals;
            return Err(NewtonFailure {
                kind: FailureKind::TipAdvance,
                reason: format!(
                    "tip advanced {newly_wet} elements (limit {})",
                    self.settings.max_tip_advance
                ),
                res_u: r.res_u,
                res_p: r.res_p,
                res_m: r.res_m,
            });
        }
        // fluid entering the matrix through drained boundaries during the step (the residual of
        // the prescribed p_m rows at the converged state is the inflow they need)
        self.step_boundary_inflow = (self.assembler.fixed_sum(&self.model.dofs, Field::Pm)
            + self.model.matrix_inflow_rate)
            * dt;
        let time_error = self.time_error(&x, dt, &dmg);
        if self.debug {
            if let Some(e) = time_error {
                eprintln!(
                    "  time error t = {t:.6e} dt = {dt:.3e}: u {:.3e} p_f {:.3e} p_m {:.3e}",
                    e[0], e[1], e[2]
                );
            }
        }
        if let (true, Some(tol), Some(e)) =
            (self.error_reject, self.settings.error_tolerance, time_error)
        {
            let err = controlled_time_error(e);
            if err > 4.0 * tol && dt > self.settings.dt_min * 1.0001 {
                if let Some(s) = saved {
                    self.restore_wetting(s);
                }
                self.rejected_error = err;
                return Err(NewtonFailure {
                    kind: FailureKind::TimeError,
                    reason: format!(
                        "estimated time error {err:.2e} above 4 × time.error_tolerance = {tol:.1e}"
                    ),
                    res_u: r.res_u,
                    res_p: r.res_p,
                    res_m: r.res_m,
                });
            }
        }
        self.commit(x, dmg, dt);
        self.counters.branch_switches += r.branches.switches;
        self.counters.branch_reversals += r.branches.reversals;
        let k = &r.branches.by_kind;
        let c = &mut self.counters;
        c.loading_switches += k[0][0];
        c.loading_reversals += k[0][1];
        c.contact_switches += k[1][0];
        c.contact_reversals += k[1][1];
        c.slide_switches += k[2][0];
        c.slide_reversals += k[2][1];
        self.counters.branch_max_point_switches = self
            .counters
            .branch_max_point_switches
            .max(r.branches.max_point_switches);
        Ok(StepReport {
            t,
            dt,
            iterations: r.iterations,
            solve_iterations: r.max_iterations,
            cuts: 0,
            res_u: r.res_u,
            res_p: r.res_p,
            res_m: r.res_m,
            factor_s: r.factor_s,
            newly_wet,
            time_error,
            residual_history: r.history,
            branches: r.branches,
        })
    }

    /// [`Simulation::newton`], counting the branch reversals of a failed solve.
    fn newton_counted(
        &mut self,
        x: &mut [f64],
        t: f64,
        dt: f64,
    ) -> Result<NewtonResult, NewtonFailure> {
        self.newton(x, t, dt).inspect_err(|_| {
            self.counters.branch_reversals_rejected += self.branch_tracker.stats().reversals;
        })
    }

    /// Local truncation error of the backward-Euler step to `x_new` (size `dt`), estimated from
    /// its distance to the linear extrapolation of the last two committed states (the
    /// predictor): for backward Euler, LTE ≈ dt/(dt + dt_prev) · (x_new − x_pred). Returned per
    /// field (u, p_f, p_m) as the RMS of the estimate over the RMS of the change since t = 0
    /// (p_f over the pressure nodes active at the start of the step: a node the step wets jumps
    /// from its dry value; u without the face nodes of the interface elements whose damage the
    /// step changes, `dmg` being the damage at its end: where a point passes onset or failure
    /// the opening has a kink in time the extrapolation cannot follow, and its jump shrinks
    /// only as dt, so a control on it cuts the step wherever a front moves). `None` before two
    /// committed states exist.
    pub fn time_error(&self, x_new: &[f64], dt: f64, dmg: &[[f64; 3]]) -> Option<[f64; 3]> {
        if self.counters.steps == 0 || self.dt_prev <= 0.0 || x_new.len() != self.x.len() {
            return None;
        }
        let d = &self.model.dofs;
        let x0 = &self.model.x0;
        let f = dt / self.dt_prev;
        let c = dt / (dt + self.dt_prev);
        let mut acc = [[0.0f64; 2]; 3];
        let mut add = |k: usize, v: usize| {
            if d.var_dof[v] == FIXED || v >= x0.len() || v >= self.x_prev.len() {
                return;
            }
            let pred = self.x[v] + f * (self.x[v] - self.x_prev[v]);
            let e = c * (x_new[v] - pred);
            let s = x_new[v] - x0[v];
            acc[k][0] += e * e;
            acc[k][1] += s * s;
        };
        let mut front = vec![false; d.n_nodes];
        for (e, g) in self.model.geo.elems.iter().enumerate() {
            let before = self.hist.damage.get(e).copied().unwrap_or([0.0; 3]);
            if dmg.get(e).is_some_and(|a| *a != before) {
                for k in 0..g.npt {
                    front[g.plus[k]] = true;
                    front[g.minus[k]] = true;
                }
            }
        }
        for (node, &skip) in front.iter().enumerate() {
            if !skip {
                add(0, d.u_var(node, 0));
                add(0, d.u_var(node, 1));
            }
        }
        for k in 0..d.n_pnodes {
            if self.pnode_active.get(k).copied().unwrap_or(false) {
                add(1, d.pf_var(k));
            }
        }
        for m in 0..d.n_mnodes {
            add(2, d.pm_var(m));
        }
        Some(acc.map(|[e, s]| if s > 0.0 { (e / s).sqrt() } else { 0.0 }))
    }

    /// First Newton guess of a step of `dt`: the committed state, or with `predictor` its linear
    /// extrapolation from the last two steps.
    fn initial_guess(&self, dt: f64, predictor: bool) -> Vec<f64> {
        let mut x = self.x.clone();
        if predictor && self.counters.steps > 0 && self.dt_prev > 0.0 {
            let f = dt / self.dt_prev;
            for (v, &d) in self.model.dofs.var_dof.iter().enumerate() {
                if d != FIXED {
                    x[v] += f * (self.x[v] - self.x_prev[v]);
                }
            }
        }
        x
    }

    /// Wetting: the hydraulic elements `dmg` damages for the first time join the wetted set;
    /// their new pressure nodes get a Carter t0 interpolated between the front positions at both
    /// ends of the step (`self.front` is the front at its start). The front is the farthest
    /// wetted pressure node; with implicit wetting and Carter leak-off it is the farthest damaged
    /// point instead, and a node's clock starts only once the damage has reached it (an end point
    /// of a wet element at the node is damaged): the far node of an element the process zone has
    /// just entered is not yet wet, and starting its clock when the damage enters the element
    /// overstates the wetted history by up to one element, which shortened the K̃ length by
    /// h/ℓ (docs/verification.md "Implicit wetting"). Returns whether the wetted elements or
    /// nodes grew and the new front position.
    fn wet_damaged(&mut self, dmg: &[[f64; 3]], dt: f64) -> (bool, f64) {
        let mut grew = false;
        for e in 0..self.hist.wet.len() {
            if !self.hist.wet[e] && dmg[e].iter().any(|&d| d > 0.0) && self.model.hydraulic[e] {
                self.hist.wet[e] = true;
                grew = true;
            }
        }
        let by_arrival = self.settings.implicit_wetting && self.model.leakoff.is_some();
        let (pw, front_new) = if by_arrival {
            let geo = &self.model.geo;
            let dist = &self.model.dist_inj;
            let mut reached = vec![false; self.model.dofs.n_pnodes];
            let mut front = self.front;
            for (e, g) in geo.elems.iter().enumerate() {
                if !self.hist.wet[e] {
                    continue;
                }
                for q in 0..g.npt {
                    if dmg[e][q] <= 0.0 {
                        continue;
                    }
                    if q < 2 {
                        reached[g.pnodes[q]] = true;
                    }
                    let d: f64 = (0..2).map(|i| g.np1[q][i] * dist[g.pnodes[i]]).sum();
                    if d.is_finite() {
                        front = front.max(d);
                    }
                }
            }
            (reached, front)
        } else {
            (
                self.pnode_wet(&self.hist.wet),
                self.front_position(&self.hist.wet),
            )
        };
        for i in 0..pw.len() {
            if pw[i] && !self.hist.t_wet[i].is_finite() {
                grew = true;
                let d = self.model.dist_inj[i];
                let f = if front_new > self.front && d.is_finite() {
                    ((d - self.front) / (front_new - self.front)).clamp(0.0, 1.0)
                } else {
                    1.0
                };
                self.hist.t_wet[i] = self.t + f * dt;
            }
        }
        (grew, front_new)
    }

    /// What [`Simulation::wet_within_step`] changes, to restore when the step attempt fails.
    fn wetting_state(&self) -> WettingState {
        (
            self.hist.clone(),
            self.x.clone(),
            self.x_prev.clone(),
            self.active.clone(),
            self.pnode_active.clone(),
        )
    }

    fn restore_wetting(&mut self, s: WettingState) {
        (
            self.hist,
            self.x,
            self.x_prev,
            self.active,
            self.pnode_active,
        ) = s;
    }

    /// Implicit wetting (`solver.implicit_wetting`): solves the step again while the converged
    /// state damages elements that were dry when it was solved, with them wet (their leak-off
    /// from their wetting time on is then taken in this step), at most [`MAX_WETTING_PASSES`]
    /// times; the elements a last pass damages are wetted at the commit, as without it. A
    /// pressure node that joins the active set starts from the mean of its active neighbours.
    /// On failure the caller restores [`Simulation::wetting_state`].
    fn wet_within_step(
        &mut self,
        x: &mut [f64],
        r: &mut NewtonResult,
        dmg: &mut Vec<[f64; 3]>,
        t: f64,
        dt: f64,
    ) -> Result<(), NewtonFailure> {
        if self.model.dofs.n_pnodes == 0 {
            return Ok(());
        }
        let mut passes = 0;
        while passes < MAX_WETTING_PASSES && self.wet_damaged(dmg, dt).0 {
            passes += 1;
            self.counters.wetting_passes += 1;
            let pa0 = self.pnode_active.clone();
            self.update_active();
            for (v, p) in self.joined_pressures(x, &self.active, &pa0, &self.pnode_active) {
                x[v] = p;
            }
            let r2 = self.newton_counted(x, t, dt);
            if self.debug {
                eprintln!(
                    "      wetting pass {passes} at t = {t:.6e} s (dt {dt:.3e}): {}",
                    match &r2 {
                        Ok(r2) => format!("{} iterations", r2.iterations),
                        Err(f) => format!("failed: {}", f.reason),
                    }
                );
            }
            let r2 = r2?;
            r.iterations += r2.iterations;
            r.max_iterations = r.max_iterations.max(r2.iterations);
            r.branches = r2.branches.merged(r.branches);
            (r.res_u, r.res_p, r.res_m) = (r2.res_u, r2.res_p, r2.res_m);
            r.factor_s += r2.factor_s;
            r.history.extend(r2.history);
            *dmg = self.trial_damage(x, dt);
        }
        Ok(())
    }

    fn commit(&mut self, x: Vec<f64>, dmg: Vec<[f64; 3]>, dt: f64) {
        let t_new = self.t + dt;
        self.boundary_inflow += self.step_boundary_inflow;
        if let Some(cl) = &self.model.coupled {
            for e in 0..self.hist.wet.len() {
                if self.hist.wet[e] {
                    self.leaked_coupled +=
                        cl.rate(e, &x, t_new, dt, &self.hist.t_wet, &self.hist.wet) * dt;
                }
            }
        }
        // Leak-off of the step (with the wetting state the residual used).
        if let Some(lk) = &self.model.leakoff {
            // each end pays the fraction χ of what it owes (the rest stays owed)
            for e in 0..self.hist.wet.len() {
                if self.hist.wet[e] {
                    let v = lk.volume(e, t_new, &self.hist.t_wet, &self.hist.leak_paid, &x);
                    self.leaked += v[0] + v[1];
                    self.hist.leak_paid[e][0] += v[0];
                    self.hist.leak_paid[e][1] += v[1];
                }
            }
        }
        if let Some(inj) = &self.model.injection {
            self.injected += inj.volume(self.t, t_new);
        }
        if let Some(wb) = &self.model.wellbore {
            self.injected += wb.step_volume(&x, dt);
        }
        if let Some(law) = self.model.law {
            let geo = &self.model.geo;
            for e in 0..geo.elems.len() {
                for k in 0..geo.elems[e].npt {
                    let j = geo.jump(e, k, &x);
                    let (d0, sp) = (self.hist.damage[e][k], self.hist.slip_p[e][k]);
                    let r = law
                        .at_with(&self.model.strength, &self.hist.toughness, e)
                        .respond_full(j[0], j[1], d0, sp, false, dt);
                    self.hist.damage[e][k] = r.damage;
                    self.hist.slip_p[e][k] = r.plastic_slip;
                    if r.ratio >= 1.0 && self.hist.ratio[e][k] < 1.0 {
                        self.hist.failure_shear[e][k] = r.shear_share;
                    }
                    self.hist.ratio[e][k] = self.hist.ratio[e][k].max(r.ratio);
                }
            }
        }
        if let Some(st) = &self.model.storage {
            for e in 0..self.hist.mass.len() {
                self.hist.mass[e] = if self.active[e] {
                    st.content(e, &x)
                } else {
                    [0.0; 2]
                };
            }
        }
        if self.model.dofs.n_pnodes > 0 {
            self.front = self.wet_damaged(&dmg, dt).1;
        }
        self.x_prev = std::mem::replace(&mut self.x, x);
        self.t = t_new;
        self.dt_prev = dt;
        self.dts.push(dt);
        self.counters.steps += 1;
        self.update_active();
        self.update_apparent_toughness();
    }

    /// Records the tip of the converged step and sets the apparent toughness of the elements
    /// the tip has not reached for the next step (`fracture.tip_asymptote`, [`crate::tip`]).
    fn update_apparent_toughness(&mut self) {
        let Some(ap) = &self.model.apparent else {
            return;
        };
        let len = crate::metrics::fracture_metrics(&self.model, &self.x, &self.hist).tip_length_m;
        self.hist.tip_track.push([self.t, len]);
        let v = ap.tip_speed(&self.hist.tip_track);
        for e in 0..self.hist.toughness.len() {
            if self.hist.intact(e) {
                let f_w = self.model.strength.get(e).copied().unwrap_or(1.0);
                self.hist.toughness[e] = ap.factor(e, v, f_w);
            }
        }
    }

    /// Fluid content of the modelled fracture (m²).
    pub fn fracture_volume(&self) -> f64 {
        // the committed content of every element the storage term integrated in the last step
        // (on lines the whole hydraulic path), so the balance closes: intact interfaces
        // stretched elastically ahead of the tip hold a film δ_n ≤ σ_t/k; an element that joins
        // the set later starts from zero and its film is filled by the flow (zero without a
        // fluid: no storage term fills `mass`)
        self.hist.mass.iter().map(|m| m[0] + m[1]).sum()
    }

    /// Change of the fluid content of the matrix since t = 0 (m²).
    pub fn matrix_volume(&self) -> f64 {
        self.model.matrix_content(&self.x) - self.initial_matrix
    }

    /// Relative mass-balance error of all the fluid in the model:
    /// |injected + boundary inflow − Δ(fracture) − Δ(matrix) − Carter leak-off| over the largest
    /// of the injected volume, the boundary flow, the matrix content change and the size of the
    /// matrix content's two parts (volume change and storage, which cancel when undrained).
    pub fn mass_balance_error(&self) -> f64 {
        // against the largest volume in the ledger; for the matrix, the size of its two parts
        // (undrained they cancel and the content change alone would be a near-zero reference)
        let (vol, storage) = self.model.matrix_content_parts(&self.x);
        let dm = vol + storage - self.initial_matrix;
        let reference = self
            .injected
            .max(self.boundary_inflow.abs())
            .max(dm.abs())
            .max(vol.abs() + storage.abs());
        if reference <= 0.0 {
            return 0.0;
        }
        (self.injected + self.boundary_inflow
            - (self.fracture_volume() - self.initial_volume)
            - dm
            - self.leaked)
            .abs()
            / reference
    }

    /// Advances to `t_target` (exactly), adapting dt. Calls `on_step` after every accepted step.
    ///
    /// # Errors
    /// When a step cannot converge after the allowed cuts (or dt falls below `dt_min`): the
    /// committed state stays at the last converged step.
    pub fn advance_to(
        &mut self,
        t_target: f64,
        on_step: &mut dyn FnMut(&Simulation, &StepReport),
    ) -> Result<(), String> {
        let t_start = Instant::now();
        while self.t < t_target * (1.0 - 1e-12) {
            let mut cuts = 0;
            let mut predictor = self.settings.predictor;
            let mut error_retried = false;
            let report = loop {
                self.error_reject = self.settings.error_tolerance.is_some() && !error_retried;
                let remaining = t_target - self.t;
                let mut dt = self.dt.min(self.settings.dt_max).min(remaining);
                if remaining - dt < 1e-3 * dt {
                    // avoid a sliver step before the target
                    dt = remaining;
                } else if remaining < 2.0 * dt {
                    // one full step would leave a remainder shorter than itself: take two
                    // halves instead, so that landing on an output time never shortens a step
                    // by more than 2x. (With lagged wetting, a step 10x shorter than the one
                    // before it pays the Carter leak-off owed by the nodes the previous step
                    // wetted with a tenth of its injection: the K~ opening dipped by 2.6 % at
                    // an output time; docs/verification.md.)
                    dt = 0.5 * remaining;
                }
                let attempt = self.try_step_with(dt, predictor && self.counters.steps > 0);
                self.error_reject = false;
                match attempt {
                    Ok(mut rep) => {
                        rep.cuts = cuts;
                        // grow after easy steps, unless this step was shortened to hit a target
                        let easy = rep.solve_iterations <= self.settings.easy_iterations
                            && (rep.newly_wet as f64) <= 0.5 * self.settings.max_tip_advance;
                        if cuts == 0 && easy && dt >= self.dt * 0.999 {
                            self.dt = (self.dt * self.settings.growth).min(self.settings.dt_max);
                        } else if dt >= self.dt * 0.999
                            && !easy
                            && rep.newly_wet as f64 > 0.5 * self.settings.max_tip_advance
                        {
                            self.dt *= 0.8;
                        }
                        if let (Some(tol), Some(e)) =
                            (self.settings.error_tolerance, rep.time_error)
                        {
                            // a step above 4× the tolerance was repeated once (TimeError);
                            // not more: where the front crosses a node the estimate carries
                            // the jump, which shrinks only as dt, not dt²
                            let err = controlled_time_error(e);
                            if err > 0.0 {
                                let f =
                                    error_step_factor(tol, err).clamp(0.2, self.settings.growth);
                                if dt * f < self.dt {
                                    self.dt = (dt * f).max(self.settings.dt_min);
                                    self.counters.error_limited_steps += 1;
                                }
                            }
                        }
                        break rep;
                    }
                    Err(f) if f.kind == FailureKind::Interrupted => {
                        self.timing.total_s += t_start.elapsed().as_secs_f64();
                        return Err(format!(
                            "{} during the step from t = {:.6e} s (dt = {:.3e} s)",
                            f.reason, self.t, dt
                        ));
                    }
                    Err(f)
                        if predictor
                            && self.counters.steps > 0
                            && f.kind != FailureKind::TipAdvance
                            && f.kind != FailureKind::TimeError =>
                    {
                        // The extrapolated guess can land across a kink (a contact or a
                        // friction return map) Newton does not come back from; retry the same
                        // step from the last converged state before cutting it.
                        predictor = false;
                        self.counters.predictor_retries += 1;
                    }
                    Err(f) => {
                        cuts += 1;
                        self.counters.rejected_steps += 1;
                        let c = &mut self.counters;
                        *match f.kind {
                            FailureKind::TipAdvance => &mut c.cuts_tip_advance,
                            FailureKind::MaxIterations => &mut c.cuts_max_iterations,
                            FailureKind::NoDescent => &mut c.cuts_no_descent,
                            // (an interrupted attempt returned above and is never cut)
                            FailureKind::TimeError => &mut c.cuts_time_error,
                            FailureKind::Other | FailureKind::Interrupted => &mut c.cuts_other,
                        } += 1;
                        if cuts > self.settings.max_cuts || dt <= self.settings.dt_min * 1.0001 {
                            self.timing.total_s += t_start.elapsed().as_secs_f64();
                            let pz = self.model.process_zone_elements();
                            let hint = if pz < 2.0
                                && self.model.law.is_some_and(|l| l.viscosity == 0.0)
                            {
                                format!("; the cohesive process zone spans {pz:.2} interface elements, so a point snaps from onset to failure inside one element and no step follows it: refine the path, lower cohesive.tensile_strength, or regularise with cohesive.viscosity (s, small against σ_t/(k δ̇), the time a point takes from onset to half damage: docs/stability.md)")
                            } else {
                                String::new()
                            };
                            return Err(format!(
                                "step from t = {:.6e} s with dt = {:.3e} s did not converge after {} cuts: {} (residual u = {:.2e}, p_f = {:.2e}, p_m = {:.2e}){hint}",
                                self.t, dt, cuts - 1, f.reason, f.res_u, f.res_p, f.res_m
                            ));
                        }
                        let shrink = match (f.kind, self.settings.error_tolerance) {
                            (FailureKind::TipAdvance, _) => 0.4,
                            (FailureKind::TimeError, Some(tol)) => {
                                error_retried = true;
                                error_step_factor(tol, self.rejected_error).max(0.1)
                            }
                            _ => 0.5,
                        };
                        self.dt = (dt * shrink).max(self.settings.dt_min);
                    }
                }
            };
            on_step(self, &report);
        }
        self.timing.total_s += t_start.elapsed().as_secs_f64();
        Ok(())
    }
}

/// Repetitions of one step for edges found past onset after it converged (each inserts more;
/// the set only grows, so this bounds a step's cost, not its correctness).
const MAX_INSERTION_REPEATS: usize = 4;

/// The wetting, state and active sets [`Simulation::wet_within_step`] changes.
type WettingState = (History, Vec<f64>, Vec<f64>, Vec<bool>, Vec<bool>);

/// Repeated solves of one step attempt for implicit wetting (`solver.implicit_wetting`).
const MAX_WETTING_PASSES: usize = 3;

/// Default Newton iterations after which the wet part of the interface stops following the
/// iterate (`solver.front_freeze_iterations`).
const FREEZE_COVER_AFTER: usize = 12;

/// Offset of a frozen front from the converged state's (in the element's coordinate
/// ξ ∈ [−1, 1], so 0.02 is 1 % of the element) up to which the frozen front is accepted; beyond
/// it the front is refreshed and Newton goes on.
const COVER_TOL: f64 = 0.02;

/// Smallest movement of a front (in ξ) that counts as a move when looking for reversals.
const REVERSAL_TOL: f64 = 1e-3;

/// Refreshes of a frozen cover from the converged state within one solve.
const COVER_REFRESHES: usize = 2;

/// Recomputes the wet part of every interface element from the iterate `x`: the points whose
/// trial damage is positive, with each front (a wet point next to a dry one) placed where the
/// interpolated jump reaches the onset of damage (bisection on the element coordinate). So the
/// pressure front moves continuously with the solution instead of hopping from node to node,
/// which left up to half an element dry and loaded by the in-situ closure stress: an error in the
/// apparent toughness proportional to σ_0 h, measured as K_app = 1.97, 1.59, 1.28 K_Ic for
/// h = 0.1, 0.05, 0.025 m at σ_0 = 5 MPa, σ_t = 1 MPa before this front tracking.
fn update_cover(
    model: &Model,
    cover: &mut [[f64; 2]],
    damage: &[[f64; 3]],
    toughness: &[f64],
    x: &[f64],
) {
    let Some(law) = &model.law else {
        return;
    };
    let geo = &model.geo;
    for e in 0..geo.elems.len() {
        let npt = geo.elems[e].npt;
        let order = npt - 1;
        // points sorted along the element: (ξ, point index)
        let pts: &[(f64, usize)] = if npt == 3 {
            &[(-1.0, 0), (0.0, 2), (1.0, 1)]
        } else {
            &[(-1.0, 0), (1.0, 1)]
        };
        let wet: Vec<bool> = pts
            .iter()
            .map(|&(_, k)| {
                let j = geo.jump(e, k, x);
                law.at_with(&model.strength, toughness, e)
                    .respond(j[0], j[1], damage[e][k])
                    .damage
                    > 0.0
            })
            .collect();
        let (Some(i0), Some(i1)) = (wet.iter().position(|&w| w), wet.iter().rposition(|&w| w))
        else {
            cover[e] = [1.0, -1.0];
            continue;
        };
        let onset = |xi: f64| {
            let j = geo.jump_at(e, order, xi, x);
            law.at_with(&model.strength, toughness, e)
                .respond(j[0], j[1], 0.0)
                .damage
                > 0.0
        };
        // bisection between a dry and a wet coordinate
        let front = |mut dry: f64, mut wet: f64| {
            for _ in 0..40 {
                let mid = 0.5 * (dry + wet);
                if onset(mid) {
                    wet = mid;
                } else {
                    dry = mid;
                }
            }
            0.5 * (dry + wet)
        };
        let lo = if i0 == 0 {
            -1.0
        } else {
            front(pts[i0 - 1].0, pts[i0].0)
        };
        let hi = if i1 == pts.len() - 1 {
            1.0
        } else {
            front(pts[i1 + 1].0, pts[i1].0)
        };
        cover[e] = [lo, hi];
    }
}

impl Simulation {
    /// Carter volume leaked since `time.start` by the committed wetting times, without the opening
    /// limiter (m²): with the limiter inactive it equals `leaked` (a consistency check).
    pub fn carter_volume_unlimited(&self) -> f64 {
        let Some(lk) = &self.model.leakoff else {
            return 0.0;
        };
        let t0 = self.model.case.time.start;
        let tw = &self.hist.t_wet;
        (0..self.hist.wet.len())
            .filter(|&e| self.hist.wet[e])
            .map(|e| {
                let (a, b) = (lk.cumulative(e, self.t, tw), lk.cumulative(e, t0, tw));
                a[0] + a[1] - b[0] - b[1]
            })
            .sum()
    }

    /// Carter diagnostics (printed with `MONOFRAC_DEBUG`): leaked against the Carter volume of the
    /// wetting times, then (distance from the injection point, t0, opening) of every wetted node.
    pub fn wetting_report(&self) -> Vec<String> {
        if self.model.leakoff.is_none() {
            return Vec::new();
        }
        let m = &self.model;
        let mut out = vec![format!(
            "Carter leaked {:.6e} m², unlimited by the committed t0 {:.6e} m²",
            self.leaked,
            self.carter_volume_unlimited()
        )];
        let mut nodes: Vec<(f64, f64, f64)> = m
            .geo
            .elems
            .iter()
            .enumerate()
            .flat_map(|(e, g)| (0..2).map(move |k| (e, k, g.pnodes[k])))
            .filter(|&(_, _, i)| self.hist.t_wet[i].is_finite())
            .map(|(e, k, i)| {
                (
                    m.dist_inj[i],
                    self.hist.t_wet[i],
                    m.geo.jump(e, k, &self.x)[1],
                )
            })
            .collect();
        nodes.sort_by(|a, b| a.0.total_cmp(&b.0));
        nodes.dedup_by(|a, b| a.0 == b.0);
        out.extend(
            nodes
                .into_iter()
                .map(|(d, t, w)| format!("t0({d:.3}) = {t:.4} w = {w:.4e}")),
        );
        out
    }
}
