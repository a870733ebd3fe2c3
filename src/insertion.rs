//! Interfaces inserted on demand in fracturable regions (`mesh.insertion = "on_demand"`).
//!
//! The mesh carries an interface on every internal edge of a fracturable region, each node split
//! once per triangle around it. An edge that is not inserted yet has its two faces **tied**: the
//! displacement variables of its plus and minus nodes share one unknown ([`DofMap`] ties), so the
//! Newton system is that of the unsplit mesh there, and the per-interface terms leave the element
//! out ([`crate::terms::Term::per_interface`]; with tied faces their contributions would cancel
//! exactly). A node is split only between the triangles an inserted edge separates: a union-find
//! over the faces of the tied edges rebuilds the connectivity of the unsplit mesh around every
//! node, and an inserted edge whose end is surrounded by tied ones keeps that end whole (a crack
//! tip). Nothing else changes: the state, the history, the output and the metrics stay those of
//! the split mesh, whose tied copies simply carry equal values.
//!
//! After every converged step two rules insert edges ([`OnDemand::due`]):
//! - **rings**: every edge within `mesh.insertion_rings` vertex rings of a damaged point or of a
//!   wetted element (a perforation the fluid loads before it breaks), so a process zone always
//!   advances into inserted edges and a notch tip sees its whole fan of candidates. Without them
//!   the bulk stress at a notch tip (a P2 field beside a singularity) does not show which edge
//!   breaks first, and the crack took other edges or stalled (docs/verification.md);
//! - **threshold**: any other edge whose traction from the bulk reaches `mesh.insertion_threshold`
//!   of the cohesive law's onset criterion ([`crate::constitutive::cohesive::CohesiveLaw::onset_index`]),
//!   evaluated at the edge's nodes from the stress of the two triangles beside it (averaged), for
//!   onset away from any crack. An edge found past onset (index ≥ 1) was needed during the step:
//!   the solver inserts it and repeats the step. Below onset the step stands and the interface
//!   starts in the next step from the in-situ jump of the model (the difference from the current
//!   traction, a penalty stretch of |ΔT|/k, is taken up by the next Newton solve).
//!
//! Against `"all"`, the tied edges lack the elastic compliance of the intact penalty interfaces
//! (h/k per edge, 1e-3 of the element's for the default k = 1000 E'/h). Single fractures take the
//! same edges in both modes; where several fractures compete on a coarse mesh the outcome is
//! sensitive to that compliance (docs/verification.md, "On-demand insertion").

use crate::constitutive::elastic::traction;
use crate::dof::DofMap;
use crate::fem::TRI_REF_NODES;
use crate::model::Model;

/// What on-demand insertion needs beside the model.
#[derive(Clone, Debug)]
pub struct OnDemand {
    /// Interface elements subject to insertion (edges of fracturable regions; the prescribed
    /// lines are always inserted).
    pub insertable: Vec<bool>,
    /// `mesh.insertion_threshold`.
    pub threshold: f64,
    /// Dirichlet variables and ties of the split mesh (before tying faces).
    pub fixed: Vec<bool>,
    pub ties: Vec<Vec<usize>>,
    /// Triangle on the plus and on the minus side of each insertable element, and the local
    /// index in it of each of the element's points.
    pub sides: Vec<[(usize, [usize; 3]); 2]>,
    /// Whether the cohesive law acts on the effective traction T + p_m n.
    pub pore_on_faces: bool,
    /// `mesh.insertion_rings`: the edges within this many vertex rings of a damaged point are
    /// inserted.
    pub rings: usize,
    /// End vertices (unsplit mesh) of each interface element, and the insertable elements at
    /// each vertex.
    ends: Vec<[usize; 2]>,
    at_vertex: Vec<Vec<usize>>,
}

/// Union-find with path halving.
fn find(parent: &mut [usize], mut a: usize) -> usize {
    while parent[a] != a {
        parent[a] = parent[parent[a]];
        a = parent[a];
    }
    a
}

fn union(parent: &mut [usize], a: usize, b: usize) {
    let (ra, rb) = (find(parent, a), find(parent, b));
    if ra != rb {
        parent[ra.max(rb)] = ra.min(rb);
    }
}

impl OnDemand {
    /// Finds the triangles beside each insertable element. `None` when an element has no
    /// triangle on one side (it would then not be an internal edge).
    pub fn new(
        mesh: &crate::mesh::Mesh,
        insertable: Vec<bool>,
        (threshold, rings): (f64, usize),
        fixed: Vec<bool>,
        ties: Vec<Vec<usize>>,
        pore_on_faces: bool,
    ) -> Result<OnDemand, String> {
        let ends: Vec<[usize; 2]> = mesh
            .interfaces
            .elements
            .iter()
            .map(|ie| [mesh.base_of[ie.plus[0]], mesh.base_of[ie.plus[1]]])
            .collect();
        let nv = ends.iter().flatten().copied().max().map_or(0, |m| m + 1);
        let mut at_vertex = vec![Vec::new(); nv];
        for (e, en) in ends.iter().enumerate() {
            if insertable[e] {
                at_vertex[en[0]].push(e);
                at_vertex[en[1]].push(e);
            }
        }
        let mut tris_of = vec![Vec::new(); mesh.nodes.len()];
        for t in 0..mesh.num_cells() {
            for &n in mesh.cell(t) {
                tris_of[n].push(t);
            }
        }
        let mut sides = vec![[(usize::MAX, [0usize; 3]); 2]; insertable.len()];
        for (e, ie) in mesh.interfaces.elements.iter().enumerate() {
            if !insertable[e] {
                continue;
            }
            let npt = if mesh.order == 2 { 3 } else { 2 };
            for (s, face) in [ie.plus, ie.minus].iter().enumerate() {
                let t = tris_of[face[0]]
                    .iter()
                    .copied()
                    .find(|&t| (0..npt).all(|k| mesh.cell(t).contains(&face[k])))
                    .ok_or_else(|| {
                        format!("interface element {e} of a fracturable region has no triangle on one face")
                    })?;
                let c = mesh.cell(t);
                let mut local = [0usize; 3];
                for k in 0..npt {
                    local[k] = c.iter().position(|&n| n == face[k]).unwrap_or(0);
                }
                sides[e][s] = (t, local);
            }
        }
        Ok(OnDemand {
            insertable,
            threshold,
            fixed,
            ties,
            sides,
            pore_on_faces,
            rings,
            ends,
            at_vertex,
        })
    }

    /// The unknowns with the faces of every insertable element that is not `on` tied, and the
    /// Dirichlet condition of any tied copy extended to the others; with it the pairs
    /// `(variable, fixed variable)` whose values must be made equal (the BC's value).
    pub fn dofs(
        &self,
        base: &DofMap,
        mesh: &crate::mesh::Mesh,
        on: &[bool],
    ) -> (DofMap, Vec<(usize, usize)>) {
        let nv = base.n_vars();
        let mut parent: Vec<usize> = (0..nv).collect();
        for t in &self.ties {
            for w in t.windows(2) {
                union(&mut parent, w[0], w[1]);
            }
        }
        for (e, ie) in mesh.interfaces.elements.iter().enumerate() {
            if !self.insertable[e] || on[e] {
                continue;
            }
            let npt = if mesh.order == 2 { 3 } else { 2 };
            for k in 0..npt {
                for c in 0..2 {
                    union(&mut parent, 2 * ie.plus[k] + c, 2 * ie.minus[k] + c);
                }
            }
        }
        // the groups of more than one variable, each in increasing order (roots are minima)
        let mut members: std::collections::BTreeMap<usize, Vec<usize>> = Default::default();
        for v in 0..nv {
            let r = find(&mut parent, v);
            if r != v {
                members.entry(r).or_insert_with(|| vec![r]).push(v);
            }
        }
        let mut fixed = self.fixed.clone();
        let mut ties = Vec::new();
        let mut copies = Vec::new();
        for (_, vs) in members {
            if let Some(&src) = vs.iter().find(|&&v| self.fixed[v]) {
                for &v in &vs {
                    if !self.fixed[v] {
                        fixed[v] = true;
                        copies.push((v, src));
                    }
                }
            } else {
                ties.push(vs);
            }
        }
        let dofs = DofMap::new(
            base.n_nodes,
            base.n_pnodes,
            base.n_mnodes,
            base.n_wvars,
            &fixed,
            &ties,
        );
        (dofs, copies)
    }

    /// The largest onset index over the points of insertable element `e` of the traction the
    /// bulk puts on it at state `x` (the stress of the two triangles beside it, averaged).
    pub fn onset_index(&self, model: &Model, e: usize, x: &[f64]) -> f64 {
        let Some(law) = model.law else {
            return 0.0;
        };
        let law = law.at(&model.strength, e);
        let g = &model.geo.elems[e];
        let mut worst: f64 = 0.0;
        for k in 0..g.npt {
            let mut t_sum = [0.0; 2];
            let mut pm_sum = 0.0;
            for &(t, local) in &self.sides[e] {
                let [xi, eta] = TRI_REF_NODES[local[k]];
                let (s, pm) = model.total_stress(t, xi, eta, x);
                let tr = traction(s, g.n[k]);
                t_sum[0] += tr[0];
                t_sum[1] += tr[1];
                pm_sum += pm;
            }
            let t = [0.5 * t_sum[0], 0.5 * t_sum[1]];
            let ts = t[0] * g.s[k][0] + t[1] * g.s[k][1];
            let mut tn = t[0] * g.n[k][0] + t[1] * g.n[k][1];
            if self.pore_on_faces {
                tn += 0.5 * pm_sum;
            }
            worst = worst.max(law.onset_index(ts, tn));
        }
        worst
    }

    /// The elements to insert at state `x` with the (trial) damage `damage` and the wetted
    /// elements `wet`: the insertable ones not `on` within [`OnDemand::rings`] vertex rings of a
    /// damaged point or a wetted element (a perforation the fluid loads before it breaks), and
    /// those whose onset index reaches the threshold; with it whether any of the latter is past
    /// onset.
    pub fn due(
        &self,
        model: &Model,
        on: &[bool],
        x: &[f64],
        damage: &[[f64; 3]],
        wet: &[bool],
    ) -> (Vec<usize>, bool) {
        let ne = self.insertable.len();
        let mut want = vec![false; ne];
        // vertex rings around the damaged elements (breadth first over the vertices)
        if self.rings > 0 {
            let mut depth = vec![usize::MAX; self.at_vertex.len()];
            let mut front = Vec::new();
            for e in 0..ne {
                if damage[e].iter().any(|&d| d > 0.0) || wet.get(e).copied().unwrap_or(false) {
                    for &v in &self.ends[e] {
                        if v < depth.len() && depth[v] == usize::MAX {
                            depth[v] = 0;
                            front.push(v);
                        }
                    }
                }
            }
            for ring in 1..=self.rings {
                let mut next = Vec::new();
                for &v in &front {
                    for &e in &self.at_vertex[v] {
                        want[e] = true;
                        for &w in &self.ends[e] {
                            if depth[w] == usize::MAX {
                                depth[w] = ring;
                                next.push(w);
                            }
                        }
                    }
                }
                front = next;
            }
        }
        let mut past = false;
        for e in 0..ne {
            if !self.insertable[e] || on[e] || want[e] {
                continue;
            }
            let f = self.onset_index(model, e, x);
            if f >= self.threshold {
                want[e] = true;
                past |= f >= 1.0;
            }
        }
        let out = (0..ne).filter(|&e| want[e] && !on[e]).collect();
        (out, past)
    }
}
