//! Case files: the TOML schema, `--set` overrides, validation with ranges, and the expansion of a
//! scene's keys into the fields and terms it needs ([`physics`]).
//!
//! Every key is documented in `cases/README.md` with its unit. Unknown keys are rejected with their
//! name (`#[serde(deny_unknown_fields)]` everywhere). SI units; stresses named `*_compressive`
//! are positive in compression, every other stress is positive in tension.

pub mod overrides;
pub mod physics;

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

/// A case-file error: one line naming the file, and the key or line.
#[derive(Debug, thiserror::Error)]
#[error("{file}: {message}")]
pub struct CaseError {
    pub file: PathBuf,
    pub message: String,
}

fn d_order() -> usize {
    2
}
fn d_one() -> f64 {
    1.0
}
fn d_density_rock() -> f64 {
    2600.0
}
fn d_density_fluid() -> f64 {
    1000.0
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Free text shown in the summary.
    #[serde(default)]
    pub title: String,
    pub mesh: MeshKeys,
    pub rock: Rock,
    #[serde(default)]
    pub stress: Stress,
    #[serde(default)]
    pub fluid: Fluid,
    pub injection: Option<Injection>,
    /// Several perforation clusters on one wellbore (instead of `[injection]`).
    pub wellbore: Option<Wellbore>,
    /// Perforation friction of each cluster (`wellbore.split = "friction"`); absent:
    /// frictionless perforations.
    pub perforation: Option<Perforation>,
    #[serde(default)]
    pub cohesive: Cohesive,
    #[serde(default)]
    pub fracture: Fracture,
    #[serde(default)]
    pub leakoff: Leakoff,
    pub time: Time,
    #[serde(default)]
    pub solver: Solver,
    /// Which linear solver the Newton iterations use.
    #[serde(default)]
    pub linear_solver: LinearSolverKeys,
    #[serde(default)]
    pub bc: Vec<BoundaryCondition>,
    /// Matrix pore pressure: initial state and gravity (scenes with matrix flow).
    #[serde(default)]
    pub pore_pressure: PorePressure,
    /// Prescribed loads of the verification scenes (Terzaghi, Mandel).
    #[serde(default)]
    pub loads: Loads,
    /// Per-region material overrides of `[rock]`.
    #[serde(default)]
    pub regions: Vec<RegionMaterial>,
    /// Point probes: one history.csv column each.
    #[serde(default)]
    pub probes: Vec<Probe>,
    #[serde(default)]
    pub output: Output,
    pub verify: Option<Verify>,
    /// The file the case was read from (error messages name it); not a key.
    #[serde(skip)]
    pub source: PathBuf,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MeshKeys {
    /// Gmsh mesh, relative to the case file.
    pub file: PathBuf,
    /// Bulk element order: 1 (linear) or 2 (quadratic, default).
    #[serde(default = "d_order")]
    pub element_order: usize,
    /// Uniform refinements applied after reading (each halves h).
    #[serde(default)]
    pub refine: usize,
    /// Physical lines along which cohesive interfaces are inserted.
    #[serde(default)]
    pub fracture_paths: Vec<String>,
    /// Physical surfaces in which cohesive interfaces are inserted on every internal edge, so
    /// fractures choose their own paths along the mesh edges (FDEM style).
    #[serde(default)]
    pub fracturable_regions: Vec<String>,
    /// When the interfaces of the fracturable regions enter the system: `"all"` (default) from
    /// the start, every node of a region split once per triangle around it; `"on_demand"` each
    /// edge when the traction the bulk puts on it reaches `insertion_threshold` of the cohesive
    /// onset criterion (until then its faces share their unknowns: the unsplit mesh).
    #[serde(default)]
    pub insertion: Insertion,
    /// Fraction (0, 1] of the onset criterion `(⟨T_n⟩/σ_t)² + (T_s/τ_max)²` (Mohr–Coulomb shear
    /// strength in compression), evaluated on the bulk's traction, at which an edge of a
    /// fracturable region gets its interface under `insertion = "on_demand"` (−).
    #[serde(default = "d_insertion_threshold")]
    pub insertion_threshold: f64,
    /// Under `insertion = "on_demand"`, the edges within this many vertex rings of a damaged
    /// interface point are inserted as well, so the neighbourhood a process zone advances into
    /// is free to deform before any of it reaches the threshold (−).
    #[serde(default = "d_insertion_rings")]
    pub insertion_rings: usize,
}

fn d_insertion_threshold() -> f64 {
    0.9
}

fn d_insertion_rings() -> usize {
    2
}

/// When the interfaces of fracturable regions are inserted (`mesh.insertion`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Insertion {
    #[default]
    All,
    OnDemand,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Rock {
    /// Young's modulus E (Pa).
    pub youngs_modulus: f64,
    /// Poisson's ratio ν (−).
    pub poisson_ratio: f64,
    /// Bulk density (kg/m³): P-wave speed for the explicit dt_crit reported beside the implicit dt.
    #[serde(default = "d_density_rock")]
    pub density: f64,
    /// Intrinsic permeability k (m²): a number (isotropic), `[kxx, kyy]` or `[kxx, kyy, kxy]`.
    /// Giving it switches the matrix pore pressure p_m on (0 = undrained rock).
    pub permeability: Option<Permeability>,
    /// Biot coefficient α (−), in (φ, 1]. Default: 1 − K_dry/K_s with `grain_bulk_modulus`, else 1.
    pub biot_coefficient: Option<f64>,
    /// Biot modulus M_b (Pa). Default: 1/M_b = φ/K_l + (α − φ)/K_s from `porosity`,
    /// `fluid.bulk_modulus` and `grain_bulk_modulus`.
    pub biot_modulus: Option<f64>,
    /// Porosity φ (−), in (0, 1).
    pub porosity: Option<f64>,
    /// Bulk modulus of the solid grains K_s (Pa); absent = incompressible grains.
    pub grain_bulk_modulus: Option<f64>,
}

/// Permeability: isotropic or a tensor.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(untagged)]
pub enum Permeability {
    Isotropic(f64),
    Tensor(Vec<f64>),
}

impl Permeability {
    /// `[kxx, kyy, kxy]` (m²).
    pub fn tensor(&self) -> [f64; 3] {
        match self {
            Permeability::Isotropic(k) => [*k, *k, 0.0],
            Permeability::Tensor(v) => [
                v.first().copied().unwrap_or(f64::NAN),
                v.get(1).copied().unwrap_or(f64::NAN),
                v.get(2).copied().unwrap_or(0.0),
            ],
        }
    }
}

/// Material overrides for one physical surface.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RegionMaterial {
    /// Physical surface name.
    pub name: String,
    pub youngs_modulus: Option<f64>,
    pub poisson_ratio: Option<f64>,
    pub permeability: Option<Permeability>,
    pub biot_coefficient: Option<f64>,
    pub biot_modulus: Option<f64>,
    pub porosity: Option<f64>,
}

/// Initial pore pressure and gravity of the matrix flow.
#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PorePressure {
    /// Initial pore pressure p_m0 at the datum (Pa).
    #[serde(default)]
    pub initial: f64,
    /// Gravity vector g (m/s²) in Darcy's law; the initial pore pressure is then hydrostatic,
    /// p_m0(x) = initial + ρ_l g·(x − datum). Default [0, 0].
    #[serde(default)]
    pub gravity: [f64; 2],
    /// Point (m) where the pore pressure equals `initial`.
    #[serde(default)]
    pub datum: [f64; 2],
}

/// Loads of the poroelastic verification scenes, applied at t = 0⁺ and held.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Loads {
    /// Normal compressive traction on the group `top_group` (Pa, compression +).
    pub top_traction_compressive: Option<f64>,
    #[serde(default = "d_top")]
    pub top_group: String,
    /// Total compressive force 2F on a rigid, frictionless plate (N per metre of height): the
    /// u_y of every node of `plate_group` is one unknown, loaded by `plate_share · plate_force`.
    pub plate_force: Option<f64>,
    #[serde(default = "d_top")]
    pub plate_group: String,
    /// Fraction of the plate in the model: 1 for the whole slab, 0.5 for a half or quarter model
    /// cut along x = 0.
    #[serde(default = "d_one")]
    pub plate_share: f64,
}
fn d_top() -> String {
    "top".into()
}
impl Default for Loads {
    fn default() -> Self {
        Loads {
            top_traction_compressive: None,
            top_group: d_top(),
            plate_force: None,
            plate_group: d_top(),
            plate_share: 1.0,
        }
    }
}

/// A point probe: the value of one field at a point, one history.csv column.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Probe {
    /// Column name in history.csv.
    pub name: String,
    /// Point (m).
    pub point: [f64; 2],
    /// `"ux"`, `"uy"`, `"p_m"` or `"p_f"`.
    pub field: String,
}

#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Stress {
    /// Minimum horizontal stress S_hmin (Pa, compression positive).
    #[serde(default)]
    pub shmin_compressive: f64,
    /// Maximum horizontal stress S_Hmax (Pa, compression positive).
    #[serde(default)]
    pub shmax_compressive: f64,
    /// Angle of S_Hmax from the x axis, counter-clockwise (degrees). 0: S_Hmax along x.
    #[serde(default)]
    pub shmax_azimuth_deg: f64,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Fluid {
    /// Dynamic viscosity μ (Pa·s).
    #[serde(default = "d_visc")]
    pub viscosity: f64,
    /// Compressibility c_l (1/Pa); 0 = incompressible.
    #[serde(default)]
    pub compressibility: f64,
    /// Density (kg/m³).
    #[serde(default = "d_density_fluid")]
    pub density: f64,
    /// Bulk modulus K_l (Pa) of the pore fluid, for a Biot modulus derived from the porosity.
    pub bulk_modulus: Option<f64>,
    /// Cavitation pressure p_cav (Pa, absolute): the fracture fluid cannot go below it; where
    /// it would, the fracture holds a cavity (a fluid lag behind the tip) at p_cav that fills
    /// only from the fluid reaching it ([`crate::terms::Cavitation`]). None (the default): no
    /// limit.
    pub cavitation_pressure: Option<f64>,
}
fn d_visc() -> f64 {
    1e-3
}
impl Default for Fluid {
    fn default() -> Self {
        Fluid {
            viscosity: d_visc(),
            compressibility: 0.0,
            density: d_density_fluid(),
            bulk_modulus: None,
            cavitation_pressure: None,
        }
    }
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Injection {
    /// Physical point where fluid enters (must lie on a fracture path).
    pub point: String,
    /// Total injection rate Q0 into both wings, per metre of height (m²/s).
    pub rate: f64,
    /// Fraction of `rate` that enters the modelled domain: 1 for a full model, 0.5 for a half model
    /// cut along a symmetry plane through the injection point. Volumes are reported for the whole
    /// (symmetric) fracture.
    #[serde(default = "d_one")]
    pub share: f64,
    /// Time at which pumping starts and stops (s).
    #[serde(default)]
    pub start: f64,
    pub stop: Option<f64>,
}

/// How the wellbore's pump rate is split among its clusters.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Split {
    /// A common wellbore pressure p_w and each cluster's rate Q_c are unknowns of the Newton
    /// system: p_w − p_f(c) = Δp_perf(Q_c) at every cluster and Σ Q_c = the pump rate.
    #[default]
    Friction,
    /// Every cluster receives total_rate / n_clusters, whatever its fracture's resistance.
    Equal,
}

/// A horizontal wellbore with `n_clusters` perforation clusters, `cluster_spacing` apart along
/// the wellbore (direction `azimuth_deg` from x), centred on `origin`. Cluster c1 is the first
/// in the wellbore direction. Each cluster must be a node of a fracture path.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Wellbore {
    /// Number of clusters (1…50).
    pub n_clusters: usize,
    /// Distance between neighbouring clusters (m).
    #[serde(default)]
    pub cluster_spacing: f64,
    /// Pump rate into the whole wellbore (m³/s).
    pub total_rate: f64,
    /// Fracture height (m): the 2D rates are total_rate / height (m²/s).
    pub height: f64,
    /// `"friction"` (default: rates from a common wellbore pressure and perforation friction)
    /// or `"equal"` (the pump rate split equally, as in the paper).
    #[serde(default)]
    pub split: Split,
    /// Middle of the cluster row (m).
    #[serde(default)]
    pub origin: [f64; 2],
    /// Direction of the wellbore, counter-clockwise from x (degrees).
    #[serde(default)]
    pub azimuth_deg: f64,
    /// Fraction of each cluster's rate that enters the modelled domain: 0.5 for a half model cut
    /// along the wellbore axis.
    #[serde(default = "d_one")]
    pub share: f64,
    /// Time at which pumping starts and stops (s).
    #[serde(default)]
    pub start: f64,
    pub stop: Option<f64>,
}

/// Perforations of each cluster: Δp = ρ Q_c² / (2 C_d² n_perf² A_perf²), Q_c in m³/s and
/// A_perf = π d² / 4.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Perforation {
    /// Perforations per cluster n_perf.
    pub count: usize,
    /// Perforation diameter d (m).
    pub diameter: f64,
    /// Discharge coefficient C_d (−), default 0.8 (eroded perforations ≈ 0.9, sharp ≈ 0.6).
    #[serde(default = "d_cd")]
    pub discharge_coefficient: f64,
}
fn d_cd() -> f64 {
    0.8
}

impl Perforation {
    /// Coefficient a of Δp = a Q |Q| with Q the 2D rate (m²/s) of a cluster of a fracture
    /// `height` m high, fluid density `rho` (Pa s²/m⁴).
    pub fn friction_coefficient(&self, rho: f64, height: f64) -> f64 {
        let area = std::f64::consts::PI * self.diameter * self.diameter / 4.0;
        let n = self.count as f64;
        rho * height * height / (2.0 * self.discharge_coefficient.powi(2) * n * n * area * area)
    }
}

#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Cohesive {
    /// Tensile strength σ_t (Pa).
    pub tensile_strength: Option<f64>,
    /// Mode-I fracture toughness K_Ic (Pa·m^0.5); G_Ic = K_Ic² / E'.
    pub fracture_toughness: Option<f64>,
    /// Shear strength τ_max (Pa); default = tensile strength.
    pub shear_strength: Option<f64>,
    /// Mode-II fracture energy G_IIc (J/m²); default = G_Ic.
    pub fracture_energy_shear: Option<f64>,
    /// Exponent m of the power law (G_I/G_Ic)^m + (G_II/G_IIc)^m = 1.
    pub mixed_mode_exponent: Option<f64>,
    /// Weibull modulus of a heterogeneous strength: every interface element's σ_t and τ_max
    /// are scaled by its own factor f, Weibull distributed with this modulus and mean 1, and
    /// its fracture energies by f² (the law keeps its shape). Unset: homogeneous.
    pub weibull_modulus: Option<f64>,
    /// Seed of the strength factors (`weibull_modulus`), default 1: the same seed and mesh give
    /// the same field.
    pub random_seed: Option<u64>,
    /// Penalty stiffness k_coh (Pa/m) of intact interfaces and of contact. Default:
    /// `stiffness_factor · E' / h_f` with h_f the median interface element length.
    pub stiffness: Option<f64>,
    /// Default 1000: the artificial compliance of intact interfaces is ~1/factor of the bulk's.
    pub stiffness_factor: Option<f64>,
    /// Viscous regularisation time η (s) of the damage, default 0 (rate-independent). A
    /// process zone smaller than an element snaps open within one element, which an implicit
    /// solver cannot follow; with η > 0 the damage lags its rate-independent value by
    /// `dt/(η + dt)` per step, and the step succeeds once dt is cut to ~η. η must be small
    /// against δ_0/δ̇ (δ_0 = σ_t/k), the time a point takes from onset to half damage, not
    /// just against the run's time scale (docs/stability.md measures its effect).
    pub viscosity: Option<f64>,
    /// Friction angle φ (degrees) of damaged interfaces in contact, default 0 (frictionless):
    /// the damaged fraction carries a Coulomb shear traction up to c_r + tan φ · σ_n. It also
    /// makes the shear onset in compression Mohr–Coulomb: τ_max + tan φ · σ_n.
    pub friction_angle_deg: Option<f64>,
    /// Residual cohesion c_r (Pa) of damaged interfaces in contact, default 0.
    pub residual_cohesion: Option<f64>,
    /// Allowable elastic slip γ_c (m) of the friction's stick branch, default 0.005 × the
    /// median interface element length (Abaqus' penalty friction): below the contact pressure
    /// at which c_r + tan φ σ_n = k γ_c the stick stiffness is the limit over γ_c, not k.
    pub elastic_slip: Option<f64>,
    /// Width g (m) of the C¹ rounding of a damaged interface's contact at zero opening,
    /// default 0 (sharp penalty): a closed crack penetrates by σ/k + g/2.
    pub contact_smoothing: Option<f64>,
    /// In a scene with matrix flow: whether the matrix pore pressure p_m acts on the faces of
    /// dry interfaces (intact, or broken but not reached by the fracturing fluid), so that the
    /// law acts on the effective traction T + p_m n. Default true. false: the law of a dry
    /// interface acts on the total traction (the pore pressure does not lower the confinement
    /// the rock must overcome to break; for comparison). No effect without matrix flow.
    pub effective_stress: Option<bool>,
}

/// Default residual hydraulic aperture w_res (m), `fracture.residual_aperture`.
pub const DEFAULT_RESIDUAL_APERTURE: f64 = 1e-6;

#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Fracture {
    /// Length (m), measured along the path from the injection point, of a pre-broken, fluid-filled
    /// notch in each direction. 0: the fracture initiates from intact rock.
    #[serde(default)]
    pub initial_length: f64,
    /// Residual hydraulic aperture w_res (m): the conductivity of closed or intact parts of a
    /// path. How it combines with the opening: `hydraulic_aperture`. Default
    /// [`DEFAULT_RESIDUAL_APERTURE`]; read it with [`Fracture::w_res`].
    pub residual_aperture: Option<f64>,
    /// The hydraulic aperture w_h of the cubic law from the opening w and `residual_aperture`.
    #[serde(default)]
    pub hydraulic_aperture: HydraulicAperture,
    /// Prescribed fracture paths (names in `mesh.fracture_paths`) whose interfaces are fully
    /// broken and dry at t = 0: pre-existing closed fractures or faults, carrying compression by
    /// contact and shear by friction only (`cohesive.friction_angle_deg`).
    #[serde(default)]
    pub broken_paths: Vec<String>,
    /// The near-tip asymptote the propagation condition carries (`src/tip.rs`): `"none"` (the
    /// default: the cohesive law alone) or `"viscous"` (the viscous M asymptote enters as an
    /// apparent toughness of the elements ahead of the tip, from the tip speed and the element
    /// length). Scenes with one fracture path and no fracturable region.
    #[serde(default)]
    pub tip_asymptote: TipAsymptote,
}

/// `fracture.tip_asymptote`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TipAsymptote {
    /// The cohesive law alone: the tip propagates at K = K_Ic; on a mesh that does not resolve
    /// the viscous tip suction (w ∝ s^(2/3), p ∝ −s^(−1/3)) a viscosity-dominated crack runs
    /// long (docs/verification.md, "M vertex").
    #[default]
    None,
    /// The apparent toughness `K'_app³ = K'³ + β_m³ E'² μ' V √(h/2)` of the M asymptote at
    /// the centre of the element (length h) ahead of the tip moving at V.
    Viscous,
}

impl Fracture {
    /// The residual hydraulic aperture w_res (m), the default where the case gives none.
    pub fn w_res(&self) -> f64 {
        self.residual_aperture.unwrap_or(DEFAULT_RESIDUAL_APERTURE)
    }
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum LeakoffModel {
    #[default]
    None,
    Carter,
    Coupled,
}

/// Exchange law of coupled leak-off between a wetted fracture and the matrix node on its face.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ExchangeLaw {
    /// λ constant (`exchange_coefficient`): right once the mesh resolves the pressure diffusion
    /// layer beside the faces, √(c t) ≳ h.
    Constant,
    /// λ(t − t0) of the diffusion layer the mesh does not resolve (a sub-grid Carter law driven
    /// by p_f − p_m), becoming the constant λ once the layer has filled the node's patch.
    #[default]
    BoundaryLayer,
}

/// How the residual aperture w_res enters the cubic law (`fracture.hydraulic_aperture`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum HydraulicAperture {
    /// `w_h = w + w_res e^(−(w/(3 w_res))²)`: a floor, the offset's w_res + w up to a few w_res
    /// (so Newton sees, as with the offset, that opening a closed element lets fluid in), the
    /// opening itself beyond ten (w_h − w = 1.5e-5 w_res at w = 10 w_res).
    Floor,
    /// `w_h = w + w_res` (the default): biases the conductance of an open crack by 3 w_res/w
    /// (3 % at w = 100 µm, w_res = 1 µm). Still the default because the floor moves the
    /// reorientation scene's turn (docs/stability.md, fix 9).
    #[default]
    Offset,
}

/// How the Carter wetting time varies along an element (`leakoff.wetting_profile`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum WettingProfile {
    /// Each node's tributary length wetted at the node's time: the demand of the whole length
    /// starts when the front reaches the node, at a rate unbounded at wetting.
    #[default]
    Nodal,
    /// Linear between the end nodes' times, integrated exactly; the front element's far node
    /// extrapolated from the element behind. The demand at a node's wetting is finite.
    Linear,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NotchExposure {
    #[default]
    Start,
    SelfSimilar,
}

#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Leakoff {
    /// `"none"`, `"carter"` or `"coupled"` (coupled needs a poroelastic matrix).
    #[serde(default)]
    pub model: LeakoffModel,
    /// Carter coefficient C_L (m/s^0.5): q_L = 2 C_L / sqrt(t − t0) over both faces.
    #[serde(default)]
    pub carter_coefficient: f64,
    /// Opening w_c (m) below which Carter leak-off is limited to the fluid present (smooth step
    /// from 0 at w = 0 to 1 at w_c). Default: `fracture.residual_aperture`.
    pub closure_aperture: Option<f64>,
    /// Wetting history of the initial notch for Carter leak-off: `"start"` (default: wetted at
    /// `time.start`) or `"self_similar"` (wetted as by leak-off-dominated growth up to its length,
    /// t0(x) = time.start · (x/ℓ0)², so the run starts on the K̃/M̃ similarity solution instead
    /// of from a dry notch whose leak-off demand 4 C_L ℓ0/√t exceeds any finite injection at
    /// early time).
    #[serde(default)]
    pub notch_exposure: NotchExposure,
    /// How the Carter wetting time varies along an element: `"nodal"` (default: each node's
    /// tributary length wetted at the node's time) or `"linear"` (linear between the end nodes'
    /// times, integrated exactly; see `terms::leakoff`).
    #[serde(default)]
    pub wetting_profile: WettingProfile,
    /// Coupled leak-off: exchange coefficient λ (m/(Pa·s)) of q_L = λ (p_f − p_m) per unit length
    /// of wetted fracture (both faces). Default: 100 k/(μ h_f), large enough that p_m follows p_f
    /// on the wetted faces.
    pub exchange_coefficient: Option<f64>,
    /// Coupled leak-off: `"boundary_layer"` (default: the exchange through the pressure
    /// diffusion layer the mesh does not resolve, λ(τ) = 2 (k/μ) / ℓ(τ), τ = t − t0, ℓ =
    /// ℓ_d (1 − 2ℓ_d/(π a))₊ + 2 (k/μ)/λ_c, ℓ_d = √(π c τ), c the matrix diffusivity, a the
    /// patch depth of the node; see `terms::poro::BoundaryLayer`) or `"constant"` (λ =
    /// `exchange_coefficient` at all times).
    pub exchange_law: Option<ExchangeLaw>,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Time {
    /// Start time (s). Default 0. With `leakoff.notch_exposure = "self_similar"` it is the age of
    /// the notch.
    #[serde(default)]
    pub start: f64,
    /// End time (s).
    pub end: f64,
    /// First step (s). Default: (end − start) / 200.
    pub dt_initial: Option<f64>,
    /// Smallest step before the run stops (s). Default: dt_initial · 1e-6.
    pub dt_min: Option<f64>,
    /// Largest step (s). Default: (end − start) / 20.
    pub dt_max: Option<f64>,
    /// Step growth factor after an easy step.
    pub growth: Option<f64>,
    /// Newton iterations at or below which the step grows.
    pub easy_iterations: Option<usize>,
    /// Largest advance of the process-zone tip in one step, in interface elements.
    pub max_tip_advance_elements: Option<f64>,
    /// Local time-error tolerance of a step (relative, dimensionless): the backward-Euler
    /// truncation error estimated from the predictor, RMS over the displacement (and matrix
    /// pressure) unknowns relative to their change since t = 0, kept below this by choosing the
    /// next step. Off by default (steps limited by `dt_max`, growth and the tip advance only).
    pub error_tolerance: Option<f64>,
    /// Times the run must hit exactly (field output and profiles are written there).
    #[serde(default)]
    pub output_times: Vec<f64>,
}

#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Solver {
    pub max_newton_iterations: Option<usize>,
    /// Tolerance on the scaled residual of each field.
    pub tolerance: Option<f64>,
    /// Step cuts allowed in one step before the run stops.
    pub max_step_cuts: Option<usize>,
    /// Backtracking line search on the residual norm.
    pub line_search: Option<bool>,
    /// Use the previous steps to extrapolate the initial Newton guess.
    pub predictor: Option<bool>,
    /// Newton iterations after which the fluid-loaded part of the interfaces stops following the
    /// iterate (default 12). Fewer stops front-point chatter sooner (docs/verification.md).
    pub front_freeze_iterations: Option<usize>,
    /// Freeze the fluid-loaded part as soon as an element's front moves back against its
    /// previous move within a solve (the front hopping between two positions), and refresh it
    /// when the converged state would move it by more than 1 % of the element (default false:
    /// it halves the Newton iterations of the reorientation scene and adds 60 % to those of the
    /// free-path multi-cluster one, docs/stability.md).
    pub front_freeze_on_reversal: Option<bool>,
    /// Take a secant interface tangent for the Newton direction after an iteration whose step
    /// the line search cut (default true). false: keep the consistent tangent unless the
    /// interface points' loading pattern changed, which breaks the consistent-cut / secant
    /// two-cycle of the free-path scenes (−9 % Newton iterations, −20 % time at the default
    /// free-path resolution; fronts on knife-edge meshes may move by an element;
    /// docs/stability.md).
    pub secant_after_cut: Option<bool>,
    /// Lump the effective storage of the matrix pore pressure (default true): no overshoot
    /// below drained boundaries when Δt < h²/(6 c_v) (docs/verification.md).
    pub pressure_stabilization: Option<bool>,
    /// When a Newton iteration may solve with a Krylov method (GCR) preconditioned by an earlier LU
    /// factorization instead of factorizing its own Jacobian (direct solvers only): `"never"`
    /// (every iteration factorizes), `"step"` (default: the first iteration of every step
    /// attempt factorizes, the later ones reuse it; restarts stay bit-identical) or `"run"`
    /// (a factorization is kept across steps until the Krylov solve needs it refreshed).
    pub reuse_factorization: Option<ReuseFactorization>,
    /// Krylov iterations allowed with a reused factorization before the iteration factorizes
    /// its own Jacobian instead (default 20; more than half of them also refreshes it for the
    /// next iteration).
    pub reuse_max_krylov: Option<usize>,
    /// Elements a step damages for the first time join the wetted set in that same step
    /// (the step is solved again with them wet), so their leak-off since their wetting time is
    /// taken from the fracture in the step that wets them instead of the next one. Default: true
    /// with Carter leak-off, false otherwise (docs/verification.md "Implicit wetting").
    pub implicit_wetting: Option<bool>,
}

/// `solver.reuse_factorization`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ReuseFactorization {
    Never,
    #[default]
    Step,
    Run,
}

/// Backends of `linear_solver.backend`.
pub const LINEAR_SOLVER_BACKENDS: [&str; 2] = ["faer", "petsc"];

#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct LinearSolverKeys {
    /// `"faer"` (default: sparse LU, pure Rust) or `"petsc"` (KSP; needs the `petsc` feature).
    pub backend: Option<String>,
    /// PETSc options, e.g. `"-ksp_type preonly -pc_type lu -pc_factor_mat_solver_type mumps"`
    /// (backend `"petsc"`; options given after `--` on the command line are applied after these).
    #[serde(default)]
    pub petsc_options: String,
}

impl LinearSolverKeys {
    pub fn backend(&self) -> &str {
        self.backend.as_deref().unwrap_or("faer")
    }
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BoundaryCondition {
    /// Physical line or point group.
    pub group: String,
    /// Prescribed displacement x (m).
    pub ux: Option<f64>,
    /// Prescribed displacement y (m).
    pub uy: Option<f64>,
    /// Traction: `"in_situ"` (σ0·n: the far field in equilibrium) or `[tx, ty]` (Pa) added to it.
    pub traction: Option<TractionSpec>,
    /// Prescribed matrix pore pressure (Pa) on the group's nodes.
    pub p_m: Option<f64>,
    /// Drained: p_m held at its initial value on the group (`true`). `false` (default) is
    /// undrained / no flux.
    #[serde(default)]
    pub drained: bool,
    /// Fluid flux into the matrix through the group (m/s: volume per unit area and time).
    pub inflow: Option<f64>,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(untagged)]
pub enum TractionSpec {
    Named(String),
    Vector([f64; 2]),
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// Field formats: `"vtu"` (default).
    #[serde(default = "d_formats")]
    pub formats: Vec<String>,
    /// Also write fields every N accepted steps (0: only at `time.output_times` and the end).
    #[serde(default)]
    pub every: usize,
    /// Write PNG figures.
    #[serde(default = "d_true")]
    pub figures: bool,
}
fn d_formats() -> Vec<String> {
    vec!["vtu".into()]
}
fn d_true() -> bool {
    true
}
impl Default for Output {
    fn default() -> Self {
        Output {
            formats: d_formats(),
            every: 0,
            figures: true,
        }
    }
}

/// Analytic solutions a case's `[verify]` may name.
pub const VERIFY_SOLUTIONS: [&str; 7] = [
    "sneddon",
    "kgd_toughness",
    "kgd_viscosity",
    "kgd_leakoff_toughness",
    "kgd_leakoff_viscosity",
    "terzaghi",
    "mandel",
];

/// Which analytic solution `monofrac verify` compares this case with.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Verify {
    /// One of [`VERIFY_SOLUTIONS`].
    pub solution: String,
    /// Times at which the metrics are compared (s).
    pub times: Vec<f64>,
}

impl Case {
    /// Reads a case file, applies `--set` overrides (`key.path=value`) and validates it.
    ///
    /// # Errors
    /// One-line [`CaseError`]s naming the file and the line (TOML syntax, unknown or misspelled
    /// keys, wrong types), the override, or the key whose value is out of range.
    pub fn load(path: &Path, sets: &[String]) -> Result<Case, CaseError> {
        let text = std::fs::read_to_string(path).map_err(|e| CaseError {
            file: path.to_path_buf(),
            message: format!("cannot read: {e}"),
        })?;
        Self::from_str_with(path, &text, sets)
    }

    /// As [`Case::load`], from text (`path` names the file in messages and anchors `mesh.file`).
    pub fn from_str_with(path: &Path, text: &str, sets: &[String]) -> Result<Case, CaseError> {
        let cerr = |message: String| CaseError {
            file: path.to_path_buf(),
            message,
        };
        // First pass on the text itself, so errors carry the line number.
        let parsed: Result<Case, toml::de::Error> = toml::from_str(text);
        if let Err(e) = &parsed {
            return Err(cerr(toml_error_line(text, e)));
        }
        let mut case = if sets.is_empty() {
            parsed.map_err(|e| cerr(e.message().to_string()))?
        } else {
            let mut value: toml::Table =
                toml::from_str(text).map_err(|e| cerr(toml_error_line(text, &e)))?;
            for s in sets {
                overrides::apply(&mut value, s).map_err(|m| cerr(format!("--set {s}: {m}")))?;
            }
            match Case::deserialize(toml::Value::Table(value)) {
                Ok(c) => c,
                Err(e) => {
                    // name the override that made the case invalid: the first after which it
                    // no longer deserializes
                    let mut t: toml::Table = toml::from_str(text).unwrap_or_default();
                    let culprit = sets.iter().find(|s| {
                        overrides::apply(&mut t, s).is_ok()
                            && Case::deserialize(toml::Value::Table(t.clone())).is_err()
                    });
                    return Err(cerr(match culprit {
                        Some(s) => format!("--set {s}: {}", e.message()),
                        None => format!("after --set: {}", e.message()),
                    }));
                }
            }
        };
        case.mesh.file = resolve(path, &case.mesh.file);
        case.source = path.to_path_buf();
        case.validate().map_err(cerr)?;
        Ok(case)
    }

    /// Ranges of the poroelastic keys (`[rock]`, `[[regions]]`, `[pore_pressure]`, `[loads]`,
    /// `[[probes]]`).
    fn validate_poro(&self, c: &mut Checker) {
        let r = &self.rock;
        let mut mats: Vec<PoroKeys> = vec![(
            "rock".into(),
            r.permeability.as_ref(),
            r.biot_coefficient,
            r.biot_modulus,
            r.porosity,
        )];
        for (i, m) in self.regions.iter().enumerate() {
            mats.push((
                format!("regions[{i}]"),
                m.permeability.as_ref(),
                m.biot_coefficient.or(r.biot_coefficient),
                m.biot_modulus,
                m.porosity.or(r.porosity),
            ));
            if let Some(v) = m.youngs_modulus {
                c.pos(&format!("regions[{i}].youngs_modulus"), v);
            }
            if let Some(v) = m.poisson_ratio {
                c.open_range(&format!("regions[{i}].poisson_ratio"), v, -1.0, 0.5);
            }
            if m.permeability.is_some() && r.permeability.is_none() {
                c.errors.push(format!("regions[{i}].permeability: set rock.permeability too (matrix flow is a property of the scene)"));
            }
        }
        for (who, perm, alpha, mb, phi) in mats {
            if let Some(p) = perm {
                if let Permeability::Tensor(v) = p {
                    if v.len() != 2 && v.len() != 3 {
                        c.errors.push(format!(
                            "{who}.permeability: give k, [kxx, kyy] or [kxx, kyy, kxy] (m²), not {} values",
                            v.len()
                        ));
                    }
                }
                let k = p.tensor();
                for (j, &kv) in k.iter().enumerate().take(2) {
                    let key = format!("{who}.permeability[{j}]");
                    if c.finite(&key, kv) && kv < 0.0 {
                        c.fail(&key, kv, "must be >= 0 (m²)");
                    }
                }
                if k[0] * k[1] < k[2] * k[2] {
                    c.errors.push(format!(
                        "{who}.permeability = [{:e}, {:e}, {:e}]: the tensor is not positive semi-definite (kxy² > kxx·kyy)",
                        k[0], k[1], k[2]
                    ));
                }
            }
            if let Some(v) = phi {
                if c.finite(&format!("{who}.porosity"), v) && !(v > 0.0 && v < 1.0) {
                    c.fail(&format!("{who}.porosity"), v, "must be in (0, 1)");
                }
            }
            if let Some(a) = alpha {
                let lo = phi.filter(|p| p.is_finite()).unwrap_or(0.0);
                if c.finite(&format!("{who}.biot_coefficient"), a) && !(a > lo && a <= 1.0) {
                    c.fail(
                        &format!("{who}.biot_coefficient"),
                        a,
                        &format!("must be in (φ, 1] = ({lo}, 1]"),
                    );
                }
            }
            if let Some(v) = mb {
                c.pos(&format!("{who}.biot_modulus"), v);
            }
        }
        if let Some(v) = r.grain_bulk_modulus {
            c.pos("rock.grain_bulk_modulus", v);
        }
        if let Some(v) = self.fluid.bulk_modulus {
            c.pos("fluid.bulk_modulus", v);
        }
        if r.permeability.is_some()
            && r.biot_modulus.is_none()
            && !(r.porosity.is_some() && self.fluid.bulk_modulus.is_some())
        {
            c.errors.push("rock.biot_modulus (Pa) is required for a scene with matrix flow (or give rock.porosity and fluid.bulk_modulus to derive it)".into());
        }
        let pp = &self.pore_pressure;
        c.finite("pore_pressure.initial", pp.initial);
        c.finite("pore_pressure.gravity[0]", pp.gravity[0]);
        c.finite("pore_pressure.gravity[1]", pp.gravity[1]);
        c.finite("pore_pressure.datum[0]", pp.datum[0]);
        c.finite("pore_pressure.datum[1]", pp.datum[1]);
        let l = &self.loads;
        if let Some(v) = l.top_traction_compressive {
            c.finite("loads.top_traction_compressive", v);
        }
        if let Some(v) = l.plate_force {
            c.finite("loads.plate_force", v);
        }
        c.range("loads.plate_share", l.plate_share, 0.0, 1.0, false);
        for (i, p) in self.probes.iter().enumerate() {
            if !["ux", "uy", "p_m", "p_f"].contains(&p.field.as_str()) {
                c.errors.push(format!(
                    "probes[{i}].field = \"{}\": expected \"ux\", \"uy\", \"p_m\" or \"p_f\"",
                    p.field
                ));
            }
            if p.field == "p_m" && r.permeability.is_none() {
                c.errors.push(format!(
                    "probes[{i}] ('{}'): field p_m needs matrix flow (rock.permeability)",
                    p.name
                ));
            }
            c.finite(&format!("probes[{i}].point[0]"), p.point[0]);
            c.finite(&format!("probes[{i}].point[1]"), p.point[1]);
            if p.name.is_empty() || p.name.contains(',') {
                c.errors.push(format!(
                    "probes[{i}].name = \"{}\": must be a non-empty column name without commas",
                    p.name
                ));
            }
        }
    }

    /// Whether fluid is pumped (`[injection]` or `[wellbore]`).
    pub fn pumped(&self) -> bool {
        self.injection.is_some() || self.wellbore.is_some()
    }

    /// Ranges of `[wellbore]` and `[perforation]`.
    fn validate_wellbore(&self, c: &mut Checker) {
        if let Some(w) = &self.wellbore {
            if self.injection.is_some() {
                c.errors.push("[injection] and [wellbore] are both given: a scene pumps through one point ([injection]) or through the clusters of a wellbore ([wellbore]), not both".into());
            }
            c.range("wellbore.n_clusters", w.n_clusters as f64, 1.0, 50.0, true);
            if w.n_clusters > 1 {
                c.pos("wellbore.cluster_spacing", w.cluster_spacing);
            } else {
                c.nonneg("wellbore.cluster_spacing", w.cluster_spacing);
            }
            c.nonneg("wellbore.total_rate", w.total_rate);
            c.pos("wellbore.height", w.height);
            c.finite("wellbore.origin[0]", w.origin[0]);
            c.finite("wellbore.origin[1]", w.origin[1]);
            c.finite("wellbore.azimuth_deg", w.azimuth_deg);
            c.range("wellbore.share", w.share, 0.0, 1.0, false);
            c.pumping_window("wellbore", w.start, w.stop);
        } else if self.perforation.is_some() {
            c.errors
                .push("[perforation] needs a [wellbore] (the clusters it belongs to)".into());
        }
        if let Some(p) = &self.perforation {
            c.range("perforation.count", p.count as f64, 1.0, 1000.0, true);
            c.pos("perforation.diameter", p.diameter);
            c.range(
                "perforation.discharge_coefficient",
                p.discharge_coefficient,
                0.0,
                1.0,
                false,
            );
        }
    }

    /// Range checks of every key, with the key named in the message.
    pub fn validate(&self) -> Result<(), String> {
        let mut c = Checker::default();
        c.range(
            "mesh.element_order",
            self.mesh.element_order as f64,
            1.0,
            2.0,
            true,
        );
        c.range("mesh.refine", self.mesh.refine as f64, 0.0, 6.0, true);
        c.range(
            "mesh.insertion_threshold",
            self.mesh.insertion_threshold,
            0.0,
            1.0,
            false,
        );
        c.range(
            "mesh.insertion_rings",
            self.mesh.insertion_rings as f64,
            0.0,
            10.0,
            true,
        );
        c.pos("rock.youngs_modulus", self.rock.youngs_modulus);
        c.open_range("rock.poisson_ratio", self.rock.poisson_ratio, -1.0, 0.5);
        c.pos("rock.density", self.rock.density);
        c.nonneg("stress.shmin_compressive", self.stress.shmin_compressive);
        c.nonneg("stress.shmax_compressive", self.stress.shmax_compressive);
        c.finite("stress.shmax_azimuth_deg", self.stress.shmax_azimuth_deg);
        c.pos("fluid.viscosity", self.fluid.viscosity);
        c.nonneg("fluid.compressibility", self.fluid.compressibility);
        if let Some(v) = self.fluid.cavitation_pressure {
            c.finite("fluid.cavitation_pressure", v);
        }
        c.pos("fluid.density", self.fluid.density);
        if let Some(inj) = &self.injection {
            c.nonneg("injection.rate", inj.rate);
            c.range("injection.share", inj.share, 0.0, 1.0, false);
            c.pumping_window("injection", inj.start, inj.stop);
        }
        self.validate_wellbore(&mut c);
        let co = &self.cohesive;
        if let Some(v) = co.tensile_strength {
            c.pos("cohesive.tensile_strength", v);
        }
        if let Some(v) = co.fracture_toughness {
            c.pos("cohesive.fracture_toughness", v);
        }
        if let Some(v) = co.shear_strength {
            c.pos("cohesive.shear_strength", v);
        }
        if let Some(v) = co.fracture_energy_shear {
            c.pos("cohesive.fracture_energy_shear", v);
        }
        if let Some(v) = co.viscosity {
            c.nonneg("cohesive.viscosity", v);
        }
        if let Some(v) = co.friction_angle_deg {
            c.range("cohesive.friction_angle_deg", v, 0.0, 89.0, true);
        }
        if let Some(v) = co.elastic_slip {
            c.nonneg("cohesive.elastic_slip", v);
        }
        if let Some(v) = co.weibull_modulus {
            c.range("cohesive.weibull_modulus", v, 1.0, 100.0, true);
        }
        if let Some(v) = co.contact_smoothing {
            c.nonneg("cohesive.contact_smoothing", v);
        }
        if let Some(v) = co.residual_cohesion {
            c.nonneg("cohesive.residual_cohesion", v);
        }
        if let Some(v) = co.mixed_mode_exponent {
            c.range("cohesive.mixed_mode_exponent", v, 0.2, 10.0, true);
        }
        if let Some(v) = co.stiffness {
            c.pos("cohesive.stiffness", v);
        }
        if let Some(v) = co.stiffness_factor {
            c.range("cohesive.stiffness_factor", v, 1.0, 1e8, true);
        }
        if !self.mesh.fracture_paths.is_empty() || !self.mesh.fracturable_regions.is_empty() {
            if co.tensile_strength.is_none() {
                c.missing("cohesive.tensile_strength");
            }
            if co.fracture_toughness.is_none() {
                c.missing("cohesive.fracture_toughness");
            }
        }
        c.nonneg("fracture.initial_length", self.fracture.initial_length);
        for name in &self.fracture.broken_paths {
            if !self.mesh.fracture_paths.contains(name) {
                c.errors.push(format!(
                    "fracture.broken_paths: '{name}' is not one of mesh.fracture_paths = {:?}",
                    self.mesh.fracture_paths
                ));
            }
        }
        if let Some(v) = self.fracture.residual_aperture {
            c.pos("fracture.residual_aperture", v);
        }
        if self.fracture.tip_asymptote == TipAsymptote::Viscous {
            let open: Vec<&String> = self
                .mesh
                .fracture_paths
                .iter()
                .filter(|p| !self.fracture.broken_paths.contains(p))
                .collect();
            if open.len() != 1 || !self.mesh.fracturable_regions.is_empty() {
                c.errors.push(format!(
                    "fracture.tip_asymptote = \"viscous\" is supported only in a scene with one fracture path and no fracturable region (the tip speed is that of one crack); this case has mesh.fracture_paths = {:?} and mesh.fracturable_regions = {:?}",
                    self.mesh.fracture_paths, self.mesh.fracturable_regions
                ));
            }
        }
        c.nonneg(
            "leakoff.carter_coefficient",
            self.leakoff.carter_coefficient,
        );
        if self.leakoff.model == LeakoffModel::Carter && self.leakoff.carter_coefficient <= 0.0 {
            c.fail(
                "leakoff.carter_coefficient",
                self.leakoff.carter_coefficient,
                "must be > 0 with leakoff.model = \"carter\"",
            );
        }
        if self.leakoff.model == LeakoffModel::Carter && self.fluid.cavitation_pressure.is_some() {
            c.errors.push("fluid.cavitation_pressure with leakoff.model = \"carter\" is not supported: Carter's law would leak from a fluid lag the fluid has not reached (use \"coupled\" or \"none\")".into());
        }
        if self.leakoff.model == LeakoffModel::Coupled && self.rock.permeability.is_none() {
            c.errors.push("leakoff.model = \"coupled\" needs matrix flow: set rock.permeability (m²), or use \"carter\" or \"none\"".into());
        }
        if let Some(v) = self.leakoff.closure_aperture {
            c.pos("leakoff.closure_aperture", v);
        }
        if let Some(v) = self.leakoff.exchange_coefficient {
            c.pos("leakoff.exchange_coefficient", v);
        }
        self.validate_poro(&mut c);
        let t = &self.time;
        c.pos("time.end", t.end);
        c.nonneg("time.start", t.start);
        if t.start >= t.end {
            c.fail("time.start", t.start, "must be before time.end");
        }
        if self.leakoff.notch_exposure == NotchExposure::SelfSimilar
            && (t.start <= 0.0 || self.fracture.initial_length <= 0.0)
        {
            c.errors.push("leakoff.notch_exposure = \"self_similar\" needs time.start > 0 (the age of the notch) and fracture.initial_length > 0".into());
        }
        for (k, v) in [
            ("time.dt_initial", t.dt_initial),
            ("time.dt_min", t.dt_min),
            ("time.dt_max", t.dt_max),
        ] {
            if let Some(v) = v {
                c.pos(k, v);
            }
        }
        if let Some(g) = t.growth {
            c.range("time.growth", g, 1.0, 10.0, true);
        }
        if let Some(v) = t.max_tip_advance_elements {
            // the advance is counted in whole elements: below 1, every step that moves the
            // front would be cut down to dt_min
            if c.finite("time.max_tip_advance_elements", v) && v < 1.0 {
                c.fail(
                    "time.max_tip_advance_elements",
                    v,
                    "must be at least 1 (the advance is counted in whole interface elements)",
                );
            }
        }
        if let Some(v) = t.error_tolerance {
            c.range("time.error_tolerance", v, 0.0, 1.0, false);
        }
        times_in_run(&mut c, "time.output_times", &t.output_times, t.start, t.end);
        if let Some(n) = self.solver.max_newton_iterations {
            c.range("solver.max_newton_iterations", n as f64, 1.0, 200.0, true);
        }
        if let Some(n) = self.solver.front_freeze_iterations {
            c.range("solver.front_freeze_iterations", n as f64, 1.0, 200.0, true);
        }
        if let Some(n) = self.solver.reuse_max_krylov {
            c.range("solver.reuse_max_krylov", n as f64, 1.0, 500.0, true);
        }
        if let Some(v) = self.solver.tolerance {
            c.range("solver.tolerance", v, 1e-15, 1e-2, true);
        }
        for (i, b) in self.bc.iter().enumerate() {
            if b.ux.is_none()
                && b.uy.is_none()
                && b.traction.is_none()
                && b.p_m.is_none()
                && !b.drained
                && b.inflow.is_none()
            {
                c.errors.push(format!(
                    "bc[{i}] (group '{}'): give ux, uy, traction, p_m, drained or inflow",
                    b.group
                ));
            }
            if b.p_m.is_some() && b.drained {
                c.errors.push(format!(
                    "bc[{i}] (group '{}'): give p_m or drained = true, not both",
                    b.group
                ));
            }
            if let Some(v) = b.p_m {
                c.finite(&format!("bc[{i}].p_m"), v);
            }
            if let Some(v) = b.inflow {
                c.finite(&format!("bc[{i}].inflow"), v);
            }
            let wants_pm = b.p_m.is_some() || b.drained || b.inflow.is_some();
            if wants_pm && self.rock.permeability.is_none() {
                c.errors.push(format!(
                    "bc[{i}] (group '{}'): p_m, drained and inflow need matrix flow (set rock.permeability)",
                    b.group
                ));
            }
            for (k, v) in [("ux", b.ux), ("uy", b.uy)] {
                if let Some(v) = v {
                    c.finite(&format!("bc[{i}].{k}"), v);
                }
            }
            if let Some(TractionSpec::Named(n)) = &b.traction {
                if n != "in_situ" {
                    c.errors.push(format!(
                        "bc[{i}].traction = \"{n}\": expected \"in_situ\" or [tx, ty]"
                    ));
                }
            }
            if let Some(TractionSpec::Vector(v)) = &b.traction {
                c.finite(&format!("bc[{i}].traction[0]"), v[0]);
                c.finite(&format!("bc[{i}].traction[1]"), v[1]);
            }
        }
        let backend = self.linear_solver.backend();
        if !LINEAR_SOLVER_BACKENDS.contains(&backend) {
            c.errors.push(format!(
                "linear_solver.backend = \"{backend}\": expected one of {LINEAR_SOLVER_BACKENDS:?}"
            ));
        } else if backend == "petsc" && !cfg!(feature = "petsc") {
            c.errors.push(
                "linear_solver.backend = \"petsc\": this build has no PETSc (hint: build with `cargo build --release --features petsc`, needs Debian petsc-dev)".into(),
            );
        }
        if backend != "petsc" && !self.linear_solver.petsc_options.trim().is_empty() {
            c.errors.push(
                "linear_solver.petsc_options: only used with linear_solver.backend = \"petsc\""
                    .into(),
            );
        }
        for f in &self.output.formats {
            if f != "vtu" && f != "xdmf" {
                c.errors.push(format!(
                    "output.formats: unknown format \"{f}\" (expected \"vtu\" or \"xdmf\")"
                ));
            }
            if f == "xdmf" && !cfg!(feature = "hdf5") {
                c.errors.push(
                    "output.formats: \"xdmf\" needs the `hdf5` cargo feature, not built in (hint: `cargo build --release --features hdf5`, needs Debian libhdf5-dev)".into(),
                );
            }
        }
        if let Some(v) = &self.verify {
            if !VERIFY_SOLUTIONS.contains(&v.solution.as_str()) {
                c.errors.push(format!(
                    "verify.solution = \"{}\": expected one of {VERIFY_SOLUTIONS:?}",
                    v.solution
                ));
            }
            if v.solution == "sneddon" && self.fracture.initial_length <= 0.0 {
                c.errors.push(
                    "verify.solution = \"sneddon\" needs a notch: fracture.initial_length must be > 0 (m)"
                        .into(),
                );
            }
            times_in_run(&mut c, "verify.times", &v.times, t.start, t.end);
        }
        if c.errors.is_empty() {
            Ok(())
        } else {
            Err(c.errors.join("; "))
        }
    }
}

/// Makes `p` relative to the directory of the case file.
fn resolve(case: &Path, p: &Path) -> PathBuf {
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        case.parent().unwrap_or(Path::new(".")).join(p)
    }
}

/// `line N: message` from a toml error, on one line.
fn toml_error_line(text: &str, e: &toml::de::Error) -> String {
    let mut msg = e.message().trim().replace('\n', " ");
    if msg.contains("duplicate key") {
        msg.push_str(" (hint: a key may appear once per table)");
    }
    match e.span() {
        Some(span) => {
            let line = text[..span.start.min(text.len())].matches('\n').count() + 1;
            let snippet = text.lines().nth(line - 1).unwrap_or("").trim();
            format!("line {line}: {msg} (at `{snippet}`)")
        }
        None => msg,
    }
}

/// (table name, permeability, α, M_b, φ) of `[rock]` or one `[[regions]]` entry.
type PoroKeys<'a> = (
    String,
    Option<&'a Permeability>,
    Option<f64>,
    Option<f64>,
    Option<f64>,
);

/// Every time of the list `key` inside the run, (start, end]: one message for the key naming
/// the times outside it (a shortened run would otherwise print one line per output time).
fn times_in_run(c: &mut Checker, key: &str, times: &[f64], start: f64, end: f64) {
    let outside: Vec<String> = times
        .iter()
        .filter(|&&v| !(v > start && v <= end * (1.0 + 1e-12)))
        .map(|v| v.to_string())
        .collect();
    if !outside.is_empty() {
        c.errors.push(format!(
            "{key}: every time must be in the run, (time.start, time.end] = ({start}, {end}] s; outside it: {} ({} of {}; a shortened run needs its own list)",
            outside.join(", "),
            outside.len(),
            times.len()
        ));
    }
}

#[derive(Default)]
struct Checker {
    errors: Vec<String>,
}

impl Checker {
    fn fail(&mut self, key: &str, v: f64, why: &str) {
        self.errors.push(format!("{key} = {v}: {why}"));
    }
    fn missing(&mut self, key: &str) {
        self.errors
            .push(format!("{key} is required for a scene with fracture paths"));
    }
    fn finite(&mut self, key: &str, v: f64) -> bool {
        if !v.is_finite() {
            self.fail(key, v, "must be a finite number");
            return false;
        }
        true
    }
    fn pos(&mut self, key: &str, v: f64) {
        if self.finite(key, v) && v <= 0.0 {
            self.fail(key, v, "must be > 0");
        }
    }
    fn nonneg(&mut self, key: &str, v: f64) {
        if self.finite(key, v) && v < 0.0 {
            self.fail(key, v, "must be >= 0");
        }
    }
    /// `v` in [lo, hi] (`closed`) or in (lo, hi].
    fn range(&mut self, key: &str, v: f64, lo: f64, hi: f64, closed: bool) {
        let below = if closed { v < lo } else { v <= lo };
        if self.finite(key, v) && (below || v > hi) {
            let why = if closed {
                format!("must be in [{lo}, {hi}]")
            } else {
                format!("must be in ({lo}, {hi}]")
            };
            self.fail(key, v, &why);
        }
    }
    /// `<table>.start` ≥ 0 and `<table>.stop`, if given, after it.
    fn pumping_window(&mut self, table: &str, start: f64, stop: Option<f64>) {
        self.nonneg(&format!("{table}.start"), start);
        if let Some(s) = stop {
            if !(s > start) {
                self.fail(
                    &format!("{table}.stop"),
                    s,
                    &format!("must be after {table}.start"),
                );
            }
        }
    }
    fn open_range(&mut self, key: &str, v: f64, lo: f64, hi: f64) {
        if self.finite(key, v) && !(v > lo && v < hi) {
            self.fail(key, v, &format!("must be in ({lo}, {hi})"));
        }
    }
}
