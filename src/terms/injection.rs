//! Point injection into pressure nodes: `−Q̄/n` at each of the `n` injection nodes, with
//! `Q̄ = (1/Δt) ∫_{t_n}^{t_{n+1}} Q(t) dt` the exact volume pumped during the step (m² per m of
//! height), so the mass balance closes. One node for `[injection]`; the clusters of a wellbore
//! with `split = "equal"` (each receives the same share of the pump rate).

use super::{Ctx, Term};

#[derive(Clone)]
pub struct Injection {
    /// Variable of each injection node's pressure.
    pub vars: Vec<usize>,
    /// Rate into the modelled domain (m²/s) while pumping, summed over the nodes.
    pub rate: f64,
    pub start: f64,
    pub stop: f64,
}

impl Injection {
    /// Volume pumped between `t0` and `t1` (m²), summed over the nodes.
    pub fn volume(&self, t0: f64, t1: f64) -> f64 {
        pumped_volume(self.rate, self.start, self.stop, t0, t1)
    }
}

/// Volume `rate · |[t0, t1] ∩ [start, stop]|` pumped at a constant rate between `start` and
/// `stop` (m²).
pub fn pumped_volume(rate: f64, start: f64, stop: f64, t0: f64, t1: f64) -> f64 {
    let a = t0.max(start);
    let b = t1.min(stop);
    if b > a {
        rate * (b - a)
    } else {
        0.0
    }
}

impl Term for Injection {
    fn name(&self) -> &'static str {
        "injection"
    }
    fn num_elements(&self) -> usize {
        self.vars.len()
    }
    fn element_vars(&self, e: usize, vars: &mut Vec<usize>) {
        vars.push(self.vars[e]);
    }
    fn has_jacobian(&self) -> bool {
        false
    }
    fn evaluate(
        &self,
        _e: usize,
        ctx: &Ctx,
        _vars: &[usize],
        r: &mut [f64],
        _k: Option<&mut [f64]>,
    ) {
        r[0] -= self.volume(ctx.t - ctx.dt, ctx.t) / ctx.dt / self.vars.len() as f64;
    }
}
