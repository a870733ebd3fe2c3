//! Spurious-oscillation measures of a state, checked after every accepted step of a run and
//! reported in `summary.json` (`stability`).
//!
//! - **p_f wiggles**: along the fracture network (pressure nodes joined by interface elements,
//!   wetted nodes only) a node, not the injection node and not an end of the wetted network,
//!   whose pressure exceeds all its wetted neighbours' (a maximum) or is below all of them (a
//!   minimum) and that has a neighbour which is an extremum of the other kind. A lone extremum
//!   (fluid rushing into a newly broken element) is transient physics; a maximum next to a
//!   minimum is a wiggle.
//! - **p_m extrema**: the matrix pore pressure has no interior extremum away from sources
//!   (diffusion with Biot coupling in the shipped geometries, where the Mandel–Cryer peak lies
//!   on a symmetry boundary): an interior node (not on the outer boundary, not on a fracture face)
//!   whose p_m exceeds, or is below, all its neighbours' (nodes sharing a triangle). In a scene
//!   with fractures the deformation is a source too (α ∂ε_v/∂t, singular at a crack tip: the
//!   undrained suction ahead of a propagating tip is a physical minimum), so there only p_m
//!   *wiggles* count, as for p_f. The
//!   undrained first step of a consolidation problem with an unstable element pair overshoots
//!   below the drained boundary and shows one at once (Terzaghi without stabilisation:
//!   `tests/poro.rs`, and the control scene of `monofrac stress-test`).
//!
//! Extrema count when they stand out by more than `TOL` of the field's range over the set
//! checked and by more than `FLOOR` of the largest |p| seen so far in the run (round-off in a
//! uniform or fully drained field does not count).
//! A scene with an interior matrix source (a Cryer sphere's centre) would have a physical p_m
//! extremum: the counts are a diagnostic, reported with the time where they were largest;
//! `monofrac stress-test` fails scenes whose counts are nonzero.

use std::collections::BTreeSet;

use serde::Serialize;

use crate::model::Model;

/// Relative size beyond which an extremum counts: of the range of the field over the set
/// checked, and at least `FLOOR` of the largest |p| of the run (so round-off in a field that is
/// uniform or drained to zero does not count).
pub const TOL: f64 = 1e-4;
/// See [`TOL`].
pub const FLOOR: f64 = 1e-6;

/// Worst counts seen over a run.
#[derive(Clone, Debug, Default, Serialize)]
pub struct StabilityReport {
    /// Largest number of p_f extrema in one accepted state, and the time of that state.
    pub pf_extrema: usize,
    pub pf_extrema_time_s: f64,
    /// Largest number of p_m extrema (wiggles, in scenes with fractures) in one accepted state,
    /// and the time of that state.
    pub pm_extrema: usize,
    pub pm_extrema_time_s: f64,
    /// Whether any unknown was ever non-finite in an accepted state (never expected: Newton
    /// rejects such iterates).
    pub nonfinite: bool,
}

/// Neighbour graphs of the pressure unknowns of a model.
pub struct StabilityProbe {
    /// For each pressure node: its neighbours along interface elements, and its variable.
    pf_adj: Vec<Vec<usize>>,
    pf_var: Vec<usize>,
    inj_pnode: Option<usize>,
    /// The cavitation limit: the check looks at the fluid's pressure (p_c in a cavity), not at
    /// the fill variable a cavity's unknown becomes.
    cavitation: Option<crate::terms::Cavitation>,
    /// Largest |p_f| and |p_m| seen so far: the pressure scale of the run, for the round-off
    /// floor (a fully drained matrix has p_m ≈ 0 and only round-off left).
    pf_scale: f64,
    pm_scale: f64,
    /// Whether the scene has interface elements (then p_m is checked for wiggles only).
    has_fractures: bool,
    /// The interior p_m variables checked, and the neighbours (p_m variables sharing a
    /// triangle) of every variable, indexed by variable (empty where not checked).
    pm_interior: Vec<usize>,
    pm_nb: Vec<Vec<usize>>,
    pub report: StabilityReport,
}

impl StabilityProbe {
    pub fn new(m: &Model) -> StabilityProbe {
        let np = m.dofs.n_pnodes;
        let mut pf_adj: Vec<BTreeSet<usize>> = vec![BTreeSet::new(); np];
        for g in &m.geo.elems {
            let [a, b] = g.pnodes;
            if a != b {
                pf_adj[a].insert(b);
                pf_adj[b].insert(a);
            }
        }
        let pf_var = (0..np).map(|k| m.dofs.pf_var(k)).collect();
        let inj_pnode = (0..np).find(|&k| m.dist_inj[k] == 0.0);
        let mut pm_interior = Vec::new();
        let mut pm_nb = Vec::new();
        if m.poro.is_some() {
            let mesh = &m.mesh;
            let nv = m.dofs.n_vars();
            let mut adj: std::collections::BTreeMap<usize, BTreeSet<usize>> = Default::default();
            let mut edges: std::collections::HashMap<(usize, usize), usize> = Default::default();
            for t in 0..mesh.num_cells() {
                let c = mesh.cell(t);
                let v = [0, 1, 2].map(|k| m.pm_var_of_node[c[k]]);
                for i in 0..3 {
                    for j in 0..3 {
                        if i != j {
                            adj.entry(v[i]).or_default().insert(v[j]);
                        }
                    }
                    let (a, b) = (v[i], v[(i + 1) % 3]);
                    *edges.entry((a.min(b), a.max(b))).or_default() += 1;
                }
            }
            let mut excluded = vec![false; nv];
            for ((a, b), n) in edges {
                if n == 1 {
                    excluded[a] = true;
                    excluded[b] = true;
                }
            }
            for g in &m.geo.elems {
                for k in 0..g.npt {
                    for node in [g.plus[k], g.minus[k]] {
                        if let Some(&v) = m.pm_var_of_node.get(node) {
                            if v < nv {
                                excluded[v] = true;
                            }
                        }
                    }
                }
            }
            pm_nb = vec![Vec::new(); nv];
            for (v, nb) in adj {
                if !excluded[v] {
                    pm_interior.push(v);
                    pm_nb[v] = nb.into_iter().collect();
                }
            }
        }
        StabilityProbe {
            pf_adj: pf_adj
                .into_iter()
                .map(|s| s.into_iter().collect())
                .collect(),
            pf_var,
            inj_pnode,
            cavitation: m.cavitation(),
            pf_scale: 0.0,
            pm_scale: 0.0,
            has_fractures: !m.geo.elems.is_empty(),
            pm_interior,
            pm_nb,
            report: StabilityReport::default(),
        }
    }

    /// Counts the extrema of the accepted state `x` (wetting times `t_wet`) at time `t` and
    /// keeps the worst.
    pub fn check(&mut self, x: &[f64], t_wet: &[f64], t: f64) {
        if x.iter().any(|v| !v.is_finite()) {
            self.report.nonfinite = true;
        }
        let pf = self.pf_extrema(x, t_wet);
        if pf > self.report.pf_extrema {
            self.report.pf_extrema = pf;
            self.report.pf_extrema_time_s = t;
        }
        let pm = self.pm_extrema(x);
        if pm > self.report.pm_extrema {
            self.report.pm_extrema = pm;
            self.report.pm_extrema_time_s = t;
        }
    }

    fn pf_extrema(&mut self, x: &[f64], t_wet: &[f64]) -> usize {
        let wet = |k: usize| t_wet.get(k).is_some_and(|t| t.is_finite());
        let cav = self.cavitation;
        let p = |k: usize| crate::terms::effective_pressure(cav.as_ref(), x[self.pf_var[k]]).0;
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for k in (0..self.pf_var.len()).filter(|&k| wet(k)) {
            lo = lo.min(p(k));
            hi = hi.max(p(k));
        }
        self.pf_scale = self.pf_scale.max(lo.abs()).max(hi.abs());
        if !(hi > lo) {
            return 0;
        }
        let tol = (TOL * (hi - lo)).max(FLOOR * self.pf_scale);
        let mut kind = vec![0i8; self.pf_var.len()];
        for k in 0..self.pf_var.len() {
            if !wet(k) || Some(k) == self.inj_pnode {
                continue;
            }
            let nb: Vec<f64> = self.pf_adj[k]
                .iter()
                .filter(|&&j| wet(j))
                .map(|&j| p(j))
                .collect();
            if nb.len() < 2 {
                continue; // an end of the wetted network
            }
            kind[k] = extremum(p(k), &nb, tol);
        }
        let n = wiggles(&kind, |k| self.pf_adj[k].iter().copied(), "p_f");
        if n > 0 && std::env::var_os("MONOFRAC_DEBUG").is_some() {
            for k in (0..self.pf_var.len()).filter(|&k| wet(k)) {
                eprintln!(
                    "debug:   p_f node {k}: {:.9e} (neighbours {:?})",
                    p(k),
                    self.pf_adj[k]
                );
            }
        }
        n
    }

    fn pm_extrema(&mut self, x: &[f64]) -> usize {
        if self.pm_interior.is_empty() {
            return 0;
        }
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for &v in &self.pm_interior {
            for &w in self.pm_nb[v].iter().chain(std::iter::once(&v)) {
                lo = lo.min(x[w]);
                hi = hi.max(x[w]);
            }
        }
        self.pm_scale = self.pm_scale.max(lo.abs()).max(hi.abs());
        if !(hi > lo) {
            return 0;
        }
        let tol = (TOL * (hi - lo)).max(FLOOR * self.pm_scale);
        let mut kind = vec![0i8; self.pm_nb.len()];
        for &v in &self.pm_interior {
            let nd: Vec<f64> = self.pm_nb[v].iter().map(|&w| x[w]).collect();
            kind[v] = extremum(x[v], &nd, tol);
        }
        if self.has_fractures {
            return wiggles(&kind, |v| self.pm_nb[v].iter().copied(), "p_m");
        }
        let debug = std::env::var_os("MONOFRAC_DEBUG").is_some();
        let extrema = self.pm_interior.iter().filter(|&&v| kind[v] != 0);
        if debug {
            for &v in extrema.clone() {
                eprintln!(
                    "debug: p_m extremum at variable {v}: {:.9e}, neighbours {:?}",
                    x[v], self.pm_nb[v]
                );
            }
        }
        extrema.count()
    }
}

/// +1 if `v` exceeds every neighbour value by more than `tol`, −1 if below all by more, else 0.
fn extremum(v: f64, nb: &[f64], tol: f64) -> i8 {
    if nb.iter().all(|&q| v > q + tol) {
        1
    } else if nb.iter().all(|&q| v < q - tol) {
        -1
    } else {
        0
    }
}

/// Nodes that are an extremum next to an extremum of the other kind (a maximum beside a
/// minimum): the signature of a wiggle. A lone extremum (the pressure drop's deepest point in a
/// drainage boundary layer, the Mandel–Cryer peak) is physics and does not count.
fn wiggles<I: Iterator<Item = usize>>(
    kind: &[i8],
    neighbours: impl Fn(usize) -> I,
    what: &str,
) -> usize {
    let mut n = 0;
    for (k, &t) in kind.iter().enumerate() {
        if t != 0 && neighbours(k).any(|j| kind[j] == -t) {
            n += 1;
            if std::env::var_os("MONOFRAC_DEBUG").is_some() {
                eprintln!(
                    "debug: {what} wiggle at node/variable {k} ({})",
                    if t > 0 { "max" } else { "min" }
                );
            }
        }
    }
    n
}
