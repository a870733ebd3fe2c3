//! Assembly into a fixed compressed-column pattern.
//!
//! The pattern is the union of the couplings of all terms' elements (every element contributes
//! a dense block over its variables), built once per topology. For each element the position of
//! each of its `(i, j)` entries in the value array is stored, so re-assembly is a scatter-add with
//! no search and no allocation, and the linear solver's symbolic analysis stays valid.
//! Terms never see unknowns: they work on variables; the assembler maps variables to unknowns
//! and drops fixed ones.

use crate::dof::{DofMap, FIXED};
use crate::terms::{Ctx, Term};

const NONE: u32 = u32::MAX;

/// Residual and Jacobian in the fixed pattern.
pub struct Assembler {
    pub n: usize,
    pub col_ptr: Vec<usize>,
    pub row_idx: Vec<usize>,
    pub values: Vec<f64>,
    pub residual: Vec<f64>,
    /// Residual of the fixed (Dirichlet) variables, by variable: the reaction they need.
    pub fixed_residual: Vec<f64>,
    /// Per term: start of each element's slot block in `slots`.
    offsets: Vec<Vec<usize>>,
    slots: Vec<u32>,
    vars: Vec<usize>,
    r_loc: Vec<f64>,
    k_loc: Vec<f64>,
    /// Interface elements left out of every [`Term::per_interface`] term (not inserted yet).
    skip: Vec<bool>,
}

impl Assembler {
    /// Builds the pattern of `terms` for the unknowns of `dofs`.
    pub fn new(terms: &[Box<dyn Term>], dofs: &DofMap) -> Assembler {
        Self::with_skip(terms, dofs, Vec::new())
    }

    /// As [`Assembler::new`], leaving out interface element `e` of the per-interface terms where
    /// `skip[e]` (absent from the pattern and never assembled).
    pub fn with_skip(terms: &[Box<dyn Term>], dofs: &DofMap, skip: Vec<bool>) -> Assembler {
        let skipped = |term: &dyn Term, e: usize| {
            term.per_interface() && skip.get(e).copied().unwrap_or(false)
        };
        let n = dofs.n_dofs();
        let mut pairs: Vec<(u32, u32)> = Vec::new();
        let mut vars = Vec::new();
        for term in terms {
            if !term.has_jacobian() {
                continue;
            }
            for e in 0..term.num_elements() {
                if skipped(term.as_ref(), e) {
                    continue;
                }
                vars.clear();
                term.element_vars(e, &mut vars);
                for &vi in &vars {
                    let di = dofs.var_dof[vi];
                    if di == FIXED {
                        continue;
                    }
                    for &vj in &vars {
                        let dj = dofs.var_dof[vj];
                        if dj != FIXED {
                            pairs.push((dj as u32, di as u32)); // (col, row)
                        }
                    }
                }
            }
        }
        // Every unknown gets its diagonal, so the matrix is structurally square-nonsingular.
        for d in 0..n {
            pairs.push((d as u32, d as u32));
        }
        pairs.sort_unstable();
        pairs.dedup();
        let mut col_ptr = vec![0usize; n + 1];
        let mut row_idx = Vec::with_capacity(pairs.len());
        for &(c, r) in &pairs {
            col_ptr[c as usize + 1] += 1;
            row_idx.push(r as usize);
        }
        for c in 0..n {
            col_ptr[c + 1] += col_ptr[c];
        }
        drop(pairs);
        // Element slots.
        let mut offsets = Vec::with_capacity(terms.len());
        let mut slots = Vec::new();
        for term in terms {
            let mut off = Vec::with_capacity(term.num_elements());
            for e in 0..term.num_elements() {
                off.push(slots.len());
                if !term.has_jacobian() || skipped(term.as_ref(), e) {
                    continue;
                }
                vars.clear();
                term.element_vars(e, &mut vars);
                for &vi in &vars {
                    let di = dofs.var_dof[vi];
                    for &vj in &vars {
                        let dj = dofs.var_dof[vj];
                        if di == FIXED || dj == FIXED {
                            slots.push(NONE);
                        } else {
                            let col = &row_idx[col_ptr[dj]..col_ptr[dj + 1]];
                            let k = col
                                .binary_search(&di)
                                .expect("pattern contains every element coupling");
                            slots.push((col_ptr[dj] + k) as u32);
                        }
                    }
                }
            }
            offsets.push(off);
        }
        let nnz = row_idx.len();
        Assembler {
            n,
            col_ptr,
            row_idx,
            values: vec![0.0; nnz],
            residual: vec![0.0; n],
            fixed_residual: vec![0.0; dofs.n_vars()],
            offsets,
            slots,
            vars: Vec::new(),
            r_loc: Vec::new(),
            k_loc: Vec::new(),
            skip,
        }
    }

    /// Sum of the residuals of the fixed variables of field `f` at the last assembly.
    pub fn fixed_sum(&self, dofs: &DofMap, f: crate::dof::Field) -> f64 {
        (0..dofs.n_vars())
            .filter(|&v| dofs.var_dof[v] == FIXED && dofs.var_field(v) == f)
            .map(|v| self.fixed_residual[v])
            .sum()
    }

    pub fn nnz(&self) -> usize {
        self.row_idx.len()
    }

    /// Assembles the residual (and the Jacobian when `jacobian` is true) of all terms at `ctx`.
    pub fn assemble(&mut self, terms: &[Box<dyn Term>], dofs: &DofMap, ctx: &Ctx, jacobian: bool) {
        self.residual.iter_mut().for_each(|r| *r = 0.0);
        self.fixed_residual.iter_mut().for_each(|r| *r = 0.0);
        if jacobian {
            self.values.iter_mut().for_each(|v| *v = 0.0);
        }
        for (ti, term) in terms.iter().enumerate() {
            let want_j = jacobian && term.has_jacobian();
            let per_interface = term.per_interface() && !self.skip.is_empty();
            for e in 0..term.num_elements() {
                if per_interface && self.skip[e] {
                    continue;
                }
                if !term.is_active(e, ctx) {
                    continue;
                }
                self.vars.clear();
                term.element_vars(e, &mut self.vars);
                let m = self.vars.len();
                self.r_loc.clear();
                self.r_loc.resize(m, 0.0);
                if want_j {
                    self.k_loc.clear();
                    self.k_loc.resize(m * m, 0.0);
                    term.evaluate(e, ctx, &self.vars, &mut self.r_loc, Some(&mut self.k_loc));
                } else {
                    term.evaluate(e, ctx, &self.vars, &mut self.r_loc, None);
                }
                for (i, &v) in self.vars.iter().enumerate() {
                    let d = dofs.var_dof[v];
                    if d != FIXED {
                        self.residual[d] += self.r_loc[i];
                    } else {
                        self.fixed_residual[v] += self.r_loc[i];
                    }
                }
                if want_j {
                    let base = self.offsets[ti][e];
                    for (q, &s) in self.slots[base..base + m * m].iter().enumerate() {
                        if s != NONE {
                            self.values[s as usize] += self.k_loc[q];
                        }
                    }
                }
            }
        }
    }
}
