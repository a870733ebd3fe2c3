//! The poroelastic matrix: Biot coupling, Biot storage and Darcy flow of the pore pressure p_m.
//!
//! Taylor–Hood pair: quadratic displacement, linear pore pressure on the corner nodes (the
//! inf-sup stable pair, so the undrained limit k → 0, Δt → 0 has no spurious pressure modes;
//! `tests/poro.rs` checks the first step of Terzaghi at Δt/T_c = 1e-5). Per triangle, with
//! `m = [1, 1, 0]`:
//! ```text
//! Biot (u rows)   −∫ Bᵀ m α N_p dA (p_m − p_m0)                         N/m
//! Biot (p rows)   +∫ N_p α mᵀ B dA (u − u_n)/Δt                         m²/s
//! storage         +∫ N_p N_p / M_b dA (p_m − p_m,n)/Δt                   m²/s
//! Darcy           +∫ ∇N_p · (k/μ) (∇p_m − ρ_l g) dA                      m²/s
//! ```
//! Backward Euler; all three are linear, so their element matrices are computed once. The mass
//! rows sum to `d(content)/dt − sources`, so the matrix fluid content changes exactly by what
//! enters through the boundary and from the fractures (the mass balance closes to round-off).

use std::sync::Arc;

use super::{Ctx, Term};
use crate::fem::{quadrature::tri_rule, tri_gradients};
use crate::mesh::Mesh;

/// Poroelastic constants of one region.
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct PoroMaterial {
    /// Biot coefficient α.
    pub alpha: f64,
    /// Biot modulus M_b (Pa).
    pub biot_modulus: f64,
    /// Mobility tensor k/μ `[xx, yy, xy]` (m²/(Pa·s)).
    pub mobility: [f64; 3],
    /// Storage of one-dimensional (laterally confined) diffusion, `1/M_b + α²/(K_dry + 4G/3)`
    /// (1/Pa): the matrix diffusivity normal to a fracture face is `c = (k/μ) / storage`.
    pub storage_1d: f64,
}

/// Element matrices of the poroelastic terms, shared by the three terms.
pub struct PoroElements {
    npe: usize,
    /// Displacement variables of each triangle (`2·npe`).
    pub u_vars: Vec<usize>,
    /// Pore-pressure variables of each triangle's corners.
    pub p_vars: Vec<[usize; 3]>,
    /// Initial pore pressure at each triangle's corners.
    pub p0: Vec<[f64; 3]>,
    /// `Q[i][k] = ∫ α (∇·N_i) N_k dA`, row-major `(2·npe) × 3`.
    q: Vec<f64>,
    /// `S[k][l] = ∫ N_k N_l / M_b dA`.
    s: Vec<[[f64; 3]; 3]>,
    /// Storage stabilization `S_eff (M_L − M_c)` (see [`PoroElements::new`]).
    stab: Vec<[[f64; 3]; 3]>,
    /// `H[k][l] = ∫ ∇N_k · (k/μ) ∇N_l dA`.
    h: Vec<[[f64; 3]; 3]>,
    /// Gravity load `∫ ∇N_k · (k/μ) ρ_l g dA`.
    g: Vec<[f64; 3]>,
}

impl PoroElements {
    /// `pm_var[node]` is the p_m variable of each corner node (usize::MAX elsewhere),
    /// `mat[region]` the constants, `d[region]` the elastic matrices, `p0[var]` the initial pore
    /// pressure by variable.
    ///
    /// With `stabilize`, the storage gets `S_eff (M_L − M_c)`, `S_eff = 1/M_b + α²/(λ + 2G)`:
    /// it turns the effective (Biot + compressibility) storage from the consistent into the
    /// lumped P1 mass matrix. Without it, Taylor–Hood is inf-sup stable but still overshoots
    /// below a drained boundary when Δt < h²/(6 c_v) (the time-step condition of Vermeer &
    /// Verruijt 1981; Rodrigo et al. 2016 show the same for P2/P1): the consistent mass couples
    /// the first interior node to the boundary layer. In 1D the term equals the artificial
    /// pressure diffusion `(S_eff h²/6) ∫ ∇q·∇(p − p_n)/Δt` of Aguilar et al. (2008): an O(h²)
    /// perturbation of the storage that vanishes at steady state and moves no fluid in or out
    /// (each row sums to zero). Measured effect in docs/verification.md.
    pub fn new(
        mesh: &Mesh,
        pm_var: &[usize],
        mat: &[PoroMaterial],
        d: &[[[f64; 3]; 3]],
        stabilize: bool,
        rho_g: [f64; 2],
        p0: &dyn Fn(usize) -> f64,
    ) -> PoroElements {
        let npe = mesh.npe();
        let nt = mesh.num_cells();
        let rule = tri_rule(mesh.order.max(2));
        let mut out = PoroElements {
            npe,
            u_vars: Vec::with_capacity(nt * 2 * npe),
            p_vars: Vec::with_capacity(nt),
            p0: Vec::with_capacity(nt),
            q: vec![0.0; nt * 2 * npe * 3],
            s: vec![[[0.0; 3]; 3]; nt],
            stab: vec![[[0.0; 3]; 3]; nt],
            h: vec![[[0.0; 3]; 3]; nt],
            g: vec![[0.0; 3]; nt],
        };
        for t in 0..nt {
            let cell = mesh.cell(t);
            for &n in cell {
                out.u_vars.push(2 * n);
                out.u_vars.push(2 * n + 1);
            }
            let pv = [pm_var[cell[0]], pm_var[cell[1]], pm_var[cell[2]]];
            out.p_vars.push(pv);
            out.p0.push([p0(pv[0]), p0(pv[1]), p0(pv[2])]);
            let m = &mat[mesh.cell_region[t]];
            let xy = mesh.cell_coords(t);
            let kk = m.mobility;
            let q = &mut out.q[t * 2 * npe * 3..(t + 1) * 2 * npe * 3];
            for &(xi, eta, w) in rule {
                let mut nu = [0.0; 6];
                let mut gu = [[0.0; 2]; 6];
                let det = tri_gradients(mesh.order, &xy[..npe], xi, eta, &mut nu, &mut gu);
                let mut np = [0.0; 6];
                let mut gp = [[0.0; 2]; 6];
                tri_gradients(1, &xy[..3], xi, eta, &mut np, &mut gp);
                let wd = w * det;
                for i in 0..npe {
                    for a in 0..2 {
                        for k in 0..3 {
                            q[(2 * i + a) * 3 + k] += wd * m.alpha * gu[i][a] * np[k];
                        }
                    }
                }
                for k in 0..3 {
                    let kg = [
                        kk[0] * gp[k][0] + kk[2] * gp[k][1],
                        kk[2] * gp[k][0] + kk[1] * gp[k][1],
                    ];
                    out.g[t][k] += wd * (kg[0] * rho_g[0] + kg[1] * rho_g[1]);
                    for l in 0..3 {
                        out.s[t][k][l] += wd * np[k] * np[l] / m.biot_modulus;
                        out.h[t][k][l] += wd * (kg[0] * gp[l][0] + kg[1] * gp[l][1]);
                    }
                }
            }
            if stabilize {
                let r = mesh.cell_region[t];
                let kv = d[r.min(d.len() - 1)][0][0];
                let s_eff = 1.0 / m.biot_modulus + m.alpha * m.alpha / kv;
                let area = 0.5
                    * ((xy[1][0] - xy[0][0]) * (xy[2][1] - xy[0][1])
                        - (xy[2][0] - xy[0][0]) * (xy[1][1] - xy[0][1]))
                        .abs();
                for k in 0..3 {
                    for l in 0..3 {
                        // M_L − M_c = A/12 [2 −1 −1; −1 2 −1; −1 −1 2]
                        let v = if k == l { 2.0 } else { -1.0 };
                        out.stab[t][k][l] = s_eff * area / 12.0 * v;
                    }
                }
            }
        }
        out
    }

    pub fn num_cells(&self) -> usize {
        self.p_vars.len()
    }

    fn q_of(&self, t: usize) -> &[f64] {
        let n = 2 * self.npe * 3;
        &self.q[t * n..(t + 1) * n]
    }

    /// Change of the matrix fluid content ∫ (α ε_v + (p_m − p_m0)/M_b) dA between the reference
    /// state (u = 0, p_m = p_m0) and `x` (m² per m of height).
    pub fn content(&self, x: &[f64]) -> f64 {
        let (v, s) = self.content_parts(x);
        v + s
    }

    /// The two parts of the fluid content: the Biot volume change α ∫ ε_v and the storage
    /// ∫ (p − p_ref)/M_b (m²). Undrained they cancel, so a balance is measured against the sum
    /// of their sizes.
    pub fn content_parts(&self, x: &[f64]) -> (f64, f64) {
        let nd = 2 * self.npe;
        let (mut c, mut st) = (0.0, 0.0);
        for t in 0..self.num_cells() {
            let q = self.q_of(t);
            let uv = &self.u_vars[t * nd..(t + 1) * nd];
            for i in 0..nd {
                let u = x[uv[i]];
                for k in 0..3 {
                    c += q[i * 3 + k] * u;
                }
            }
            let pv = self.p_vars[t];
            for k in 0..3 {
                for l in 0..3 {
                    st += self.s[t][k][l] * (x[pv[l]] - self.p0[t][l]);
                }
            }
        }
        (c, st)
    }
}

/// Biot coupling: the pore pressure in the solid's stress and the solid's volume change in the
/// fluid's mass balance.
pub struct BiotCoupling(pub Arc<PoroElements>);
/// Biot storage `(1/M_b) ∂p_m/∂t`.
pub struct MatrixStorage(pub Arc<PoroElements>);
/// Darcy flow in the matrix.
pub struct DarcyFlow(pub Arc<PoroElements>);

impl Term for BiotCoupling {
    fn name(&self) -> &'static str {
        "biot_coupling"
    }
    fn num_elements(&self) -> usize {
        self.0.num_cells()
    }
    fn element_vars(&self, e: usize, vars: &mut Vec<usize>) {
        let nd = 2 * self.0.npe;
        vars.extend_from_slice(&self.0.u_vars[e * nd..(e + 1) * nd]);
        vars.extend_from_slice(&self.0.p_vars[e]);
    }
    fn evaluate(&self, e: usize, ctx: &Ctx, vars: &[usize], r: &mut [f64], k: Option<&mut [f64]>) {
        let pe = &self.0;
        let nd = 2 * pe.npe;
        let m = nd + 3;
        let q = pe.q_of(e);
        for i in 0..nd {
            for kk in 0..3 {
                let qik = q[i * 3 + kk];
                // u rows: −Q (p − p0)
                r[i] -= qik * (ctx.x[vars[nd + kk]] - pe.p0[e][kk]);
                // p rows: Qᵀ (u − u_n)/Δt
                r[nd + kk] += qik * (ctx.x[vars[i]] - ctx.x_old[vars[i]]) / ctx.dt;
            }
        }
        if let Some(k) = k {
            for i in 0..nd {
                for kk in 0..3 {
                    let qik = q[i * 3 + kk];
                    k[i * m + nd + kk] -= qik;
                    k[(nd + kk) * m + i] += qik / ctx.dt;
                }
            }
        }
    }
}

impl Term for MatrixStorage {
    fn name(&self) -> &'static str {
        "matrix_storage"
    }
    fn num_elements(&self) -> usize {
        self.0.num_cells()
    }
    fn element_vars(&self, e: usize, vars: &mut Vec<usize>) {
        vars.extend_from_slice(&self.0.p_vars[e]);
    }
    fn evaluate(&self, e: usize, ctx: &Ctx, vars: &[usize], r: &mut [f64], k: Option<&mut [f64]>) {
        let s = &self.0.s[e];
        let st = &self.0.stab[e];
        for a in 0..3 {
            for b in 0..3 {
                r[a] += (s[a][b] + st[a][b]) * (ctx.x[vars[b]] - ctx.x_old[vars[b]]) / ctx.dt;
            }
        }
        if let Some(k) = k {
            for a in 0..3 {
                for b in 0..3 {
                    k[a * 3 + b] += (s[a][b] + st[a][b]) / ctx.dt;
                }
            }
        }
    }
}

impl Term for DarcyFlow {
    fn name(&self) -> &'static str {
        "darcy_flow"
    }
    fn num_elements(&self) -> usize {
        self.0.num_cells()
    }
    fn element_vars(&self, e: usize, vars: &mut Vec<usize>) {
        vars.extend_from_slice(&self.0.p_vars[e]);
    }
    fn evaluate(&self, e: usize, ctx: &Ctx, vars: &[usize], r: &mut [f64], k: Option<&mut [f64]>) {
        let h = &self.0.h[e];
        let g = &self.0.g[e];
        for a in 0..3 {
            r[a] -= g[a];
            for b in 0..3 {
                r[a] += h[a][b] * ctx.x[vars[b]];
            }
        }
        if let Some(k) = k {
            for a in 0..3 {
                for b in 0..3 {
                    k[a * 3 + b] += h[a][b];
                }
            }
        }
    }
}

/// Prescribed fluid flux into the matrix through boundary edges: `−∫ N_p q_in ds`.
pub struct MatrixInflow {
    /// Per edge: the p_m variables of its ends and the nodal inflow rates (m²/s).
    pub edges: Vec<([usize; 2], [f64; 2])>,
}

impl Term for MatrixInflow {
    fn name(&self) -> &'static str {
        "matrix_inflow"
    }
    fn num_elements(&self) -> usize {
        self.edges.len()
    }
    fn element_vars(&self, e: usize, vars: &mut Vec<usize>) {
        vars.extend_from_slice(&self.edges[e].0);
    }
    fn has_jacobian(&self) -> bool {
        false
    }
    fn evaluate(
        &self,
        e: usize,
        _ctx: &Ctx,
        _vars: &[usize],
        r: &mut [f64],
        _k: Option<&mut [f64]>,
    ) {
        r[0] -= self.edges[e].1[0];
        r[1] -= self.edges[e].1[1];
    }
}

/// Coupled leak-off: fluid passes from the fracture into the matrix through the wetted faces,
/// `q_L = λ (p_f − p_m)` per unit length (both faces), lumped at the element ends (nodal
/// quadrature: no oscillation where p_f jumps). Removed from the fracture mass rows, added to the
/// matrix mass rows, so it moves fluid without creating or destroying any.
///
/// With a [`BoundaryLayer`] λ depends on the time since the node was wetted and is averaged over
/// the step, `Λ = (1/Δt) ∫ λ(τ − t0) dτ`; within a step it is a constant, so the term stays
/// linear in (p_f, p_m).
pub struct CoupledLeakoff {
    /// Per interface element: p_f variables and p_m variables of its two ends, half length.
    pub elems: Vec<([usize; 2], [usize; 2], f64)>,
    /// Pressure nodes (indices of the wetting times) of each element's two ends.
    pub pnodes: Vec<[usize; 2]>,
    /// λ (m/(Pa·s)): the exchange once the matrix resolves the diffusion layer.
    pub exchange: f64,
    /// The diffusion layer of `leakoff.exchange_law = "boundary_layer"`; `None`: λ constant.
    pub layer: Option<BoundaryLayer>,
    /// The cavitation limit of the fracture fluid: a cavity exchanges at its vapour pressure.
    pub cavitation: Option<super::Cavitation>,
}

/// The pressure diffusion layer beside a fracture face that the matrix mesh does not resolve.
///
/// A face held at p_f − p_m = Δp above a matrix at rest leaks `(k/μ) Δp / √(π c τ)` per face
/// (the one-dimensional diffusion solution, c = (k/μ)/S the diffusivity, S the laterally
/// confined storage): over both faces λ(τ) = 2 (k/μ) / ℓ_d(τ), ℓ_d = √(π c τ). While ℓ_d is
/// small against the element size h beside the face the P1 matrix node is the average of a patch
/// the layer has not reached, and this λ between p_f and that node is the exchange the mesh
/// cannot represent itself. The node carries the storage of its patch, depth a per face (its
/// lumped matrix area over twice the fracture length it serves), so the fluid the layer has taken,
/// S Δp · 2ℓ_d/π per face, raises it by Δp · 2ℓ_d/(π a) and the node sees only the rest of the
/// drop: the flux stays the one-dimensional one if
/// `ℓ(τ) = ℓ_d (1 − 2ℓ_d/(π a))₊ + ℓ_c`, `λ = 2 (k/μ) / ℓ`, `ℓ_c = 2 (k/μ)/λ_c`.
/// Once the layer has filled the patch (ℓ_d = π a/2) the mesh resolves it and the exchange is the
/// constant λ_c (p_m ≈ p_f on the face); ℓ_c also caps λ at the wetting instant.
///
/// The face length a node serves counts the wetted interface elements at the node in the step
/// (a tip node serves one, a node inside a straight fracture two, a junction more), so in a
/// fracturable region, with interfaces on every edge, the patch is shared only among the edges
/// that carry fluid.
#[derive(Clone, Debug)]
pub struct BoundaryLayer {
    /// k/μ normal to the faces (m²/(Pa·s)).
    pub mobility: f64,
    /// c (m²/s).
    pub diffusivity: f64,
    /// Matrix node (index from the first p_m unknown) at each end of each interface element.
    pub node: Vec<[usize; 2]>,
    /// Lumped (P1) matrix area of each such node (m²).
    pub area: Vec<f64>,
    /// Interface elements ending at each node.
    pub elems_at: Vec<Vec<usize>>,
}

impl BoundaryLayer {
    /// λ at time τ after wetting for a node of patch depth `a`, with the resolved exchange
    /// `lambda_c`.
    pub fn lambda(&self, tau: f64, a: f64, lambda_c: f64) -> f64 {
        let ld = (std::f64::consts::PI * self.diffusivity * tau.max(0.0)).sqrt();
        let r = (1.0 - 2.0 * ld / (std::f64::consts::PI * a)).max(0.0);
        2.0 * self.mobility / (ld * r + 2.0 * self.mobility / lambda_c)
    }

    /// `∫ λ dτ` from τ_a to τ_b, exactly. In s = √τ (dτ = 2 s ds) and with κ = √(π c), s_f the
    /// s at which the layer fills the patch: before s_f the integrand is the rational
    /// 4 (k/μ) s / q(s), q = κ s (1 − s/s_f) + ℓ_c = A (s − s₁)(s − s₂) with A = −κ/s_f and the
    /// roots s₁ < 0 < s_f < s₂ (q(0) = q(s_f) = ℓ_c > 0), integrated by partial fractions; beyond
    /// s_f λ = λ_c.
    pub fn integral(&self, ta: f64, tb: f64, a: f64, lambda_c: f64) -> f64 {
        let (sa, sb) = (ta.max(0.0).sqrt(), tb.max(0.0).sqrt());
        if sb <= sa {
            return 0.0;
        }
        let kappa = (std::f64::consts::PI * self.diffusivity).sqrt();
        let s_f = 0.5 * std::f64::consts::PI * a / kappa;
        let mid = sb.min(s_f).max(sa);
        let mut v = lambda_c * (sb * sb - mid * mid);
        if mid > sa {
            let lc = 2.0 * self.mobility / lambda_c;
            let eps = lc / (kappa * s_f);
            let s2 = 0.5 * s_f * (1.0 + (1.0 + 4.0 * eps).sqrt());
            let s1 = -eps * s_f * s_f / s2;
            v += 4.0 * self.mobility * s_f / (kappa * (s2 - s1))
                * (s2 * ((mid - sa) / (s2 - mid)).ln_1p() + s1 * ((mid - sa) / (sa - s1)).ln_1p());
        }
        v
    }
}

impl CoupledLeakoff {
    /// Patch depth a (m) of the matrix node at end `k` of element `e`: its area over the length
    /// of wetted faces it serves (both faces of half of every wetted element at the node, i.e.
    /// each element's whole length).
    fn depth(&self, b: &BoundaryLayer, e: usize, k: usize, wet: &[bool]) -> f64 {
        let v = b.node[e][k];
        let faces: f64 = b.elems_at[v]
            .iter()
            .filter(|&&f| f == e || wet.get(f).copied().unwrap_or(false))
            .map(|&f| 2.0 * self.elems[f].2)
            .sum();
        b.area[v] / faces
    }

    /// Exchange coefficient of end `k` of element `e` over the step `(t − dt, t]`: λ, or with a
    /// boundary layer its average over the step since the node's wetting time.
    pub fn coefficient(
        &self,
        e: usize,
        k: usize,
        t: f64,
        dt: f64,
        t_wet: &[f64],
        wet: &[bool],
    ) -> f64 {
        match &self.layer {
            None => self.exchange,
            Some(b) => {
                let t0 = t_wet
                    .get(self.pnodes[e][k])
                    .copied()
                    .filter(|t| t.is_finite())
                    .unwrap_or(t - dt);
                // a node wetted during the step leaks from its wetting time on
                let (ta, tb) = ((t - dt - t0).max(0.0), (t - t0).max(0.0));
                b.integral(ta, tb, self.depth(b, e, k, wet), self.exchange) / dt
            }
        }
    }

    /// Leak-off rate of element `e` at `x` over the step `(t − dt, t]` (m²/s).
    pub fn rate(&self, e: usize, x: &[f64], t: f64, dt: f64, t_wet: &[f64], wet: &[bool]) -> f64 {
        let (pf, pm, hl) = self.elems[e];
        let cav = self.cavitation.as_ref();
        (0..2)
            .map(|k| {
                let pe = super::effective_pressure(cav, x[pf[k]]).0;
                self.coefficient(e, k, t, dt, t_wet, wet) * hl * (pe - x[pm[k]])
            })
            .sum()
    }
}

impl Term for CoupledLeakoff {
    fn name(&self) -> &'static str {
        "coupled_leakoff"
    }
    fn per_interface(&self) -> bool {
        true
    }
    fn num_elements(&self) -> usize {
        self.elems.len()
    }
    fn element_vars(&self, e: usize, vars: &mut Vec<usize>) {
        vars.extend_from_slice(&self.elems[e].0);
        vars.extend_from_slice(&self.elems[e].1);
    }
    fn is_active(&self, e: usize, ctx: &Ctx) -> bool {
        ctx.hist.wet.get(e).copied().unwrap_or(false)
    }
    fn evaluate(&self, e: usize, ctx: &Ctx, vars: &[usize], r: &mut [f64], k: Option<&mut [f64]>) {
        let hl = self.elems[e].2;
        let mut k = k;
        for a in 0..2 {
            let c = self.coefficient(e, a, ctx.t, ctx.dt, ctx.t_wet, &ctx.hist.wet) * hl;
            let (pe, dpe) = super::effective_pressure(self.cavitation.as_ref(), ctx.x[vars[a]]);
            let q = c * (pe - ctx.x[vars[2 + a]]);
            r[a] += q;
            r[2 + a] -= q;
            if let Some(k) = k.as_deref_mut() {
                k[a * 4 + a] += c * dpe;
                k[a * 4 + 2 + a] -= c;
                k[(2 + a) * 4 + a] -= c * dpe;
                k[(2 + a) * 4 + 2 + a] += c;
            }
        }
    }
}

/// A point force on one variable (the tied u_y of a rigid plate): `−F`.
pub struct PointForce {
    pub var: usize,
    /// Force (N per m of height), applied from t = 0⁺.
    pub force: f64,
}

impl Term for PointForce {
    fn name(&self) -> &'static str {
        "plate_force"
    }
    fn num_elements(&self) -> usize {
        1
    }
    fn element_vars(&self, _e: usize, vars: &mut Vec<usize>) {
        vars.push(self.var);
    }
    fn has_jacobian(&self) -> bool {
        false
    }
    fn evaluate(
        &self,
        _e: usize,
        _ctx: &Ctx,
        _vars: &[usize],
        r: &mut [f64],
        _k: Option<&mut [f64]>,
    ) {
        r[0] -= self.force;
    }
}

#[cfg(test)]
mod tests {
    use super::BoundaryLayer;
    use std::f64::consts::PI;

    fn layer(a: f64) -> BoundaryLayer {
        BoundaryLayer {
            mobility: 1e-12,
            diffusivity: 1e-4,
            node: vec![[0, 1]],
            area: vec![a, a],
            elems_at: vec![vec![0], vec![0]],
        }
    }

    /// A patch far deeper than the layer and no exchange cap: the step integrals, over any
    /// steps, add up to the one-dimensional diffusion solution's leak-off through both faces,
    /// ∫ λ dτ = 4 (k/μ) √(τ/(π c)) per unit pressure drop (exact in s = √τ, so to round-off).
    #[test]
    fn a_deep_patch_leaks_the_one_dimensional_volume() {
        let b = layer(1e15);
        let lc = 1e30;
        let ts = [0.0, 1e-6, 3e-3, 0.1, 0.17, 2.0, 9.5, 40.0];
        let v: f64 = ts
            .windows(2)
            .map(|w| b.integral(w[0], w[1], 1e15, lc))
            .sum();
        let exact = 4.0 * b.mobility * (40.0 / (PI * b.diffusivity)).sqrt();
        assert!((v / exact - 1.0).abs() < 1e-12, "{v:e} against {exact:e}");
    }

    /// Once the layer has filled the patch (ℓ_d = π a / 2) the exchange is the constant λ_c, and
    /// λ reaches it continuously; the closed-form step integral matches a fine midpoint sum in τ
    /// on a step across that point (the sum's own error, O(Δτ²) on a kinked integrand, is ~1e-9).
    #[test]
    fn the_layer_hands_over_to_the_constant_exchange_continuously() {
        let a = 0.05;
        let b = layer(a);
        let lc = 100.0 * b.mobility / 0.15;
        let t_full = (0.5 * PI * a).powi(2) / (PI * b.diffusivity);
        assert!((b.lambda(t_full * (1.0 + 1e-9), a, lc) / lc - 1.0).abs() < 1e-6);
        assert!(b.lambda(0.25 * t_full, a, lc) < lc);
        let beyond = b.integral(2.0 * t_full, 3.0 * t_full, a, lc);
        assert!((beyond / (lc * t_full) - 1.0).abs() < 1e-14);
        let (ta, tb) = (0.3 * t_full, 1.7 * t_full);
        let n = 200_000;
        let h = (tb - ta) / n as f64;
        let fine: f64 = (0..n)
            .map(|i| h * b.lambda(ta + (i as f64 + 0.5) * h, a, lc))
            .sum();
        let v = b.integral(ta, tb, a, lc);
        assert!((v / fine - 1.0).abs() < 1e-8, "{v:e} against {fine:e}");
    }
}
