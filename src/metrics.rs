//! Fracture metrics, defined once (DESIGN.md §6).
//!
//! - **half-length**: the tip is the farthest point, along the fracture, of the fully broken
//!   interface connected to the injection point through broken or fluid-filled elements (a
//!   stretch a neighbour's stress shadow pinches near the wellbore still feeds the fracture
//!   beyond it); within the
//!   element where breaking stops, the tip is placed where the loading ratio δ_max/δ_f reaches 1,
//!   interpolated linearly between integration points;
//! - **cohesive-tip length**: the farthest damaged point (D > 0) connected to the injection point,
//!   i.e. the half-length plus the process zone;
//! - **LEFM-equivalent length**: `4 V_w / (π w_0)`, the half-length of the uniformly pressurised
//!   (elliptic) crack with the same volume per wing `V_w` and inlet opening `w_0`. Exact for the
//!   toughness-dominated KGD (uniform pressure) and independent of how the process zone is
//!   resolved, so it is the length `monofrac verify` compares in that regime;
//! - **process zone**: interface elements with 0 < D < 1 at some point, and the distance from the
//!   tip to the farthest damaged point;
//! - **apertures**: `<δ_n>` at the integration points of wetted elements (max), and at the
//!   injection point (inlet);
//! - **cluster length** (`length_m_<cluster>`): the fully broken length so connected plus the
//!   pinched stretch linking it to the cluster, for the whole fracture (over the model's share);
//!   with several clusters the network-wide half-length, inlet values, chord and angle are those
//!   of the longest fracture, the branch count the sum over the clusters;
//! - **network length**: the summed length of fully broken elements; **failure mode**: an element
//!   is counted as a shear failure when the shear share r_s² of the state in which it broke was
//!   above 1/2, tensile otherwise.

use crate::model::Model;
use crate::terms::History;

/// Median of a sample (the upper one of the two middle values for an even count); `None` when
/// empty.
pub fn median(mut v: Vec<f64>) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    Some(v[v.len() / 2])
}

/// Metrics of one state.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct FractureMetrics {
    pub half_length_m: f64,
    pub tip_length_m: f64,
    pub equivalent_length_m: f64,
    pub max_aperture_m: f64,
    pub inlet_aperture_m: f64,
    pub inlet_pressure_pa: f64,
    pub net_pressure_pa: f64,
    pub process_zone_elements: usize,
    pub process_zone_length_m: f64,
    pub network_length_m: f64,
    /// Straight-line distance from the injection point to the farthest fully broken point
    /// connected to it (the crack's extent whatever its path), and the broken length connected
    /// to the injection point over it per wing (1 for a straight crack; the mesh bias of a free
    /// path, whose crack zig-zags along element edges).
    #[serde(default)]
    pub chord_length_m: f64,
    #[serde(default)]
    pub tortuosity: f64,
    /// Deflection: the angle (degrees, 0…90) between S_Hmax and the chord of
    /// `chord_length_m`, from the injection point to the farthest fully broken point connected
    /// to it.
    #[serde(default)]
    pub deflection_deg: f64,
    /// Ends of the broken network connected to the injection point (nodes where one broken
    /// element ends, the injection point excluded): 1 per straight wing, one more per branch.
    #[serde(default)]
    pub branch_count: usize,
    /// Angle (degrees, 0…90) between S_Hmax and the chord over the last 20 % of the longest
    /// broken path from the injection point.
    #[serde(default)]
    pub final_angle_to_shmax_deg: f64,
    pub tensile_failures: usize,
    pub shear_failures: usize,
    /// Fluid content of the modelled fracture (m² per m of height).
    pub fracture_volume_model: f64,
    /// Fully broken length connected to the injection point through broken or fluid-filled
    /// elements, plus the fluid-filled stretch that links a pinched part to it (modelled
    /// domain, m).
    #[serde(default)]
    pub connected_length_m: f64,
    /// Each cluster's fracture (scenes with several clusters; empty with one).
    #[serde(default)]
    pub clusters: Vec<ClusterMetrics>,
    /// Scenes with one injection point on a prescribed notch inside a fracturable region: the
    /// angle (degrees) by which the wings, over their first notch length beyond the notch, are
    /// turned from the notch towards S_Hmax ([`wing_turn_deg`]); unset where no wing has left
    /// the notch.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wing_turn_deg: Option<f64>,
}

/// Metrics of one cluster's fracture.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct ClusterMetrics {
    pub name: String,
    /// The fracture's length, whole fracture (both wings: the modelled `connected_length_m` /
    /// share), m.
    pub length_m: f64,
    /// Half-length along the fracture from the cluster (modelled wing), m.
    pub half_length_m: f64,
    /// Cohesive-tip distance along the fracture from the cluster (modelled wing): the farthest
    /// damaged point connected to it, m. Beside the broken length it shows a fracture that is
    /// open and carrying fluid in a long process zone before it separates (a confined middle
    /// fracture).
    #[serde(default)]
    pub tip_length_m: f64,
    pub inlet_pressure_pa: f64,
    pub net_pressure_pa: f64,
    pub inlet_aperture_m: f64,
    pub branch_count: usize,
    /// Angle (degrees, 0…90) between S_Hmax and the chord from the cluster to the farthest
    /// fully broken point of its fracture: how far the fracture deflected.
    #[serde(default)]
    pub deflection_deg: f64,
    /// Fluid stored in the cluster's fracture, whole fracture (m² per m of height).
    pub volume_m2: f64,
}

/// How interface element `e` (with `npt` points) has failed: not fully broken, or broken in
/// tension or in shear (the shear share r_s² of the states in which its points broke, averaged,
/// above 1/2). The one classification of the metrics, the `failure` field and the figures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Failure {
    Intact = 0,
    Tensile = 1,
    Shear = 2,
}

pub fn failure(h: &History, e: usize, npt: usize) -> Failure {
    if !(0..npt).all(|k| h.ratio[e][k] >= 1.0) {
        return Failure::Intact;
    }
    let sh: f64 = (0..npt).map(|k| h.failure_shear[e][k]).sum::<f64>() / npt as f64;
    if sh > 0.5 {
        Failure::Shear
    } else {
        Failure::Tensile
    }
}

/// Computes the metrics of state `x` with history `h` (damage already committed or trial).
pub fn fracture_metrics(model: &Model, x: &[f64], h: &History) -> FractureMetrics {
    let mut m = FractureMetrics::default();
    let geo = &model.geo;
    let ne = geo.elems.len();
    if ne == 0 {
        return m;
    }
    let broken = |e: usize| failure(h, e, geo.elems[e].npt) != Failure::Intact;
    for e in 0..ne {
        let g = &geo.elems[e];
        match failure(h, e, g.npt) {
            Failure::Intact => {}
            Failure::Tensile => m.tensile_failures += 1,
            Failure::Shear => m.shear_failures += 1,
        }
        if broken(e) {
            m.network_length_m += g.length;
        }
        if (0..g.npt).any(|k| h.damage[e][k] > 0.0 && h.damage[e][k] < 1.0) {
            m.process_zone_elements += 1;
        }
        if h.wet[e] {
            for k in 0..g.npt {
                m.max_aperture_m = m.max_aperture_m.max(geo.aperture(e, k, x));
            }
            if let Some(st) = &model.storage {
                let c = st.content(e, x);
                m.fracture_volume_model += c[0] + c[1];
            }
        }
    }
    if model.clusters.is_empty() {
        return m;
    }
    if model.clusters.len() == 1 {
        cluster_metrics(model, x, h, &broken, &|_| true, 0, &mut m);
        let ifs = &model.mesh.interfaces;
        if ifs.n_lines > 0 && (0..ne).any(|e| !ifs.on_line(e)) {
            let notch: f64 = (0..ne)
                .filter(|&e| ifs.on_line(e))
                .map(|e| geo.elems[e].length)
                .sum();
            m.wing_turn_deg = wing_turn_deg(model, h, notch);
        }
        return m;
    }
    // several clusters: each fracture's own metrics; the network-wide fields are those of the
    // longest fracture, with the branch count summed over the clusters
    let owner = network_owner(model, h, &broken);
    let mut per = Vec::new();
    for c in 0..model.clusters.len() {
        let mut mc = FractureMetrics {
            fracture_volume_model: cluster_volume(model, x, h, &owner, c),
            ..Default::default()
        };
        cluster_metrics(model, x, h, &broken, &|e| owner[e] == c, c, &mut mc);
        per.push(mc);
    }
    let share = model.share();
    m.clusters = per
        .iter()
        .zip(&model.clusters)
        .map(|(mc, ip)| ClusterMetrics {
            name: ip.name.clone(),
            length_m: mc.connected_length_m / share,
            half_length_m: mc.half_length_m,
            tip_length_m: mc.tip_length_m,
            inlet_pressure_pa: mc.inlet_pressure_pa,
            net_pressure_pa: mc.net_pressure_pa,
            inlet_aperture_m: mc.inlet_aperture_m,
            branch_count: mc.branch_count,
            deflection_deg: mc.deflection_deg,
            volume_m2: mc.fracture_volume_model / share,
        })
        .collect();
    let branches = per.iter().map(|mc| mc.branch_count).sum();
    if let Some(longest) = per
        .into_iter()
        .max_by(|a, b| a.half_length_m.total_cmp(&b.half_length_m))
    {
        m.half_length_m = longest.half_length_m;
        m.tip_length_m = longest.tip_length_m;
        m.process_zone_length_m = longest.process_zone_length_m;
        m.inlet_aperture_m = longest.inlet_aperture_m;
        m.inlet_pressure_pa = longest.inlet_pressure_pa;
        m.net_pressure_pa = longest.net_pressure_pa;
        m.chord_length_m = longest.chord_length_m;
        m.tortuosity = longest.tortuosity;
        m.deflection_deg = longest.deflection_deg;
        m.final_angle_to_shmax_deg = longest.final_angle_to_shmax_deg;
        m.equivalent_length_m = longest.equivalent_length_m;
        m.connected_length_m = longest.connected_length_m;
    }
    m.branch_count = branches;
    m
}

/// The cluster each conducting (broken or wetted) interface element belongs to: the one
/// nearest to it along the conducting network (multi-source shortest paths from the clusters'
/// injection nodes; an element goes with its nearer end). Where two clusters' fractures have
/// coalesced, each keeps its own stem and the part beyond the junction goes to the nearer one,
/// so the clusters' lengths add up to the network instead of counting the merged part once per
/// cluster. `usize::MAX` for elements no cluster reaches.
fn network_owner(model: &Model, h: &History, broken: &dyn Fn(usize) -> bool) -> Vec<usize> {
    let geo = &model.geo;
    let sources: Vec<usize> = model.clusters.iter().map(|c| c.pnode).collect();
    let (dist, prev) =
        crate::model::network_distances(&model.padj, geo, &sources, |e| broken(e) || h.wet[e]);
    // label each reached node with its source, in order of distance (a node's predecessor is
    // nearer, so it is labelled first)
    let mut label = vec![usize::MAX; dist.len()];
    for (i, &s) in sources.iter().enumerate() {
        if label[s] == usize::MAX {
            label[s] = i;
        }
    }
    let mut order: Vec<usize> = (0..dist.len()).filter(|&v| dist[v].is_finite()).collect();
    order.sort_by(|&a, &b| dist[a].total_cmp(&dist[b]));
    for v in order {
        if label[v] == usize::MAX && prev[v] != usize::MAX {
            label[v] = label[prev[v]];
        }
    }
    geo.elems
        .iter()
        .enumerate()
        .map(|(e, g)| {
            if !(broken(e) || h.wet[e]) {
                return usize::MAX;
            }
            let (a, b) = (g.pnodes[0], g.pnodes[1]);
            if dist[a] <= dist[b] {
                label[a]
            } else {
                label[b]
            }
        })
        .collect()
}

/// Fluid stored in the wetted elements of cluster `c` (m², modelled): those `owner` gives it
/// ([`network_owner`]: nearest along the conducting network, the partition its length uses),
/// and wetted elements no cluster reaches through the network by the nearest cluster over all
/// interface edges. So the clusters' volumes add up to the fracture volume, and a cluster's
/// volume and length are counted over the same elements.
fn cluster_volume(model: &Model, x: &[f64], h: &History, owner: &[usize], c: usize) -> f64 {
    let Some(st) = &model.storage else {
        return 0.0;
    };
    let nearest = |p: usize| {
        (0..model.clusters.len())
            .min_by(|&a, &b| model.cluster_dist[a][p].total_cmp(&model.cluster_dist[b][p]))
            .unwrap_or(0)
    };
    let mut v = 0.0;
    for (e, g) in model.geo.elems.iter().enumerate() {
        let mine = match owner[e] {
            usize::MAX => nearest(g.pnodes[0]) == c,
            o => o == c,
        };
        if h.wet[e] && mine {
            let w = st.content(e, x);
            v += w[0] + w[1];
        }
    }
    v
}

/// The metrics of the fracture grown from cluster `c` (its inlet, tip, chord, branches) into
/// `m`; `m.fracture_volume_model` is the fluid it holds. Its length, tips and chord count only
/// the elements `owns` (its part of a network it shares with other clusters: [`network_owner`]).
fn cluster_metrics(
    model: &Model,
    x: &[f64],
    h: &History,
    broken: &dyn Fn(usize) -> bool,
    owns: &dyn Fn(usize) -> bool,
    c: usize,
    m: &mut FractureMetrics,
) {
    let geo = &model.geo;
    let ne = geo.elems.len();
    let ip = &model.clusters[c];
    let dist = &model.cluster_dist[c];
    let base = 2 * model.dofs.n_nodes;
    if model.dofs.n_pnodes > 0 {
        m.inlet_pressure_pa = model.fluid_pressure(x[base + ip.pnode]);
        m.net_pressure_pa = m.inlet_pressure_pa - ip.closure;
    }
    // the wings: the fully broken elements at the injection point, else the wetted ones (in a
    // fracturable region the point is a node of many intact or merely damaged edges too)
    let at_inj = |f: &dyn Fn(usize) -> bool| -> Vec<usize> {
        model.padj[ip.pnode]
            .iter()
            .map(|&(_, e)| e)
            .filter(|&e| f(e))
            .collect()
    };
    let mut inj_elems = at_inj(&|e| broken(e));
    if inj_elems.is_empty() {
        inj_elems = at_inj(&|e| h.wet[e]);
    }
    if let Some(&e) = inj_elems
        .first()
        .or(model.padj[ip.pnode].first().map(|(_, e)| e))
    {
        let k = if geo.elems[e].pnodes[0] == ip.pnode {
            0
        } else {
            1
        };
        m.inlet_aperture_m = geo.aperture(e, k, x);
    }
    // The fracture of this injection point: the fully broken elements it reaches through
    // broken or fluid-filled ones (a cluster squeezed by its neighbours' stress shadows feeds
    // its fracture through a pinched, partly damaged stretch near the wellbore).
    let conducts = |e: usize| broken(e) || h.wet[e];
    // Reachability from the injection point through conducting elements.
    let np = model.padj.len();
    let mut reached = vec![false; np];
    let mut stack = vec![ip.pnode];
    reached[ip.pnode] = true;
    while let Some(v) = stack.pop() {
        for &(w, e) in &model.padj[v] {
            if !reached[w] && conducts(e) {
                reached[w] = true;
                stack.push(w);
            }
        }
    }
    let mut tip: f64 = 0.0;
    let mut front: f64 = 0.0;
    for e in 0..ne {
        let g = &geo.elems[e];
        let (pa, pb) = (g.pnodes[0], g.pnodes[1]);
        let (da, db) = (dist[pa], dist[pb]);
        if !(reached[pa] || reached[pb]) || !da.is_finite() || !db.is_finite() || !owns(e) {
            continue;
        }
        // points ordered from the near end to the far end, with their distances
        let mut pts: Vec<(f64, f64, f64)> = (0..g.npt)
            .map(|k| {
                let s = g.np1[k][0] * da + g.np1[k][1] * db;
                (s, h.ratio[e][k], h.damage[e][k])
            })
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let near_reached = if da <= db { reached[pa] } else { reached[pb] };
        if !near_reached {
            continue;
        }
        for &(s, _, d) in &pts {
            if d > 0.0 {
                front = front.max(s);
            }
        }
        if broken(e) {
            tip = tip.max(pts.last().map_or(0.0, |p| p.0));
            continue;
        }
        for w in pts.windows(2) {
            let (s0, r0, _) = w[0];
            let (s1, r1, _) = w[1];
            if r0 >= 1.0 && r1 < 1.0 {
                let f = if r0 > r1 {
                    ((r0 - 1.0) / (r0 - r1)).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                tip = tip.max(s0 + f * (s1 - s0));
                break;
            }
            if r0 < 1.0 {
                break;
            }
        }
    }
    m.half_length_m = tip;
    m.tip_length_m = front.max(tip);
    m.process_zone_length_m = (front - tip).max(0.0);
    let wings = inj_elems.len().max(1) as f64;
    // chord and tortuosity of the broken network connected to the injection point
    let x_inj = model.mesh.nodes[model.mesh.interfaces.pnode_base[ip.pnode]];
    let mut connected_length = 0.0;
    let mut far = x_inj;
    for e in 0..ne {
        let g = &geo.elems[e];
        if !(broken(e) && reached[g.pnodes[0]] && reached[g.pnodes[1]] && owns(e)) {
            continue;
        }
        connected_length += g.length;
        for k in 0..g.npt {
            let d = ((g.x[k][0] - x_inj[0]).powi(2) + (g.x[k][1] - x_inj[1]).powi(2)).sqrt();
            if d > m.chord_length_m {
                m.chord_length_m = d;
                far = g.x[k];
            }
        }
    }
    if m.chord_length_m > 0.0 {
        m.tortuosity = connected_length / wings / m.chord_length_m;
        let chord = (far[1] - x_inj[1]).atan2(far[0] - x_inj[0]).to_degrees();
        let d = (chord - model.case.stress.shmax_azimuth_deg).rem_euclid(180.0);
        m.deflection_deg = d.min(180.0 - d);
    }
    m.connected_length_m = connected_length;
    broken_paths(model, broken, &conducts, &reached, ip.pnode, m);
    if m.inlet_aperture_m > 0.0 {
        m.equivalent_length_m =
            4.0 * m.fracture_volume_model / wings / (std::f64::consts::PI * m.inlet_aperture_m);
    }
}

/// Branch count and final angle of the broken network reached from the injection node `inj`
/// (through the elements that `conducts`: broken or fluid-filled).
fn broken_paths(
    model: &Model,
    broken: &dyn Fn(usize) -> bool,
    conducts: &dyn Fn(usize) -> bool,
    reached: &[bool],
    inj: usize,
    m: &mut FractureMetrics,
) {
    let geo = &model.geo;
    let np = model.padj.len();
    let mut degree = vec![0usize; np];
    for (e, g) in geo.elems.iter().enumerate() {
        if broken(e) && reached[g.pnodes[0]] && reached[g.pnodes[1]] {
            degree[g.pnodes[0]] += 1;
            degree[g.pnodes[1]] += 1;
        }
    }
    // shortest paths from the injection point through conducting elements
    let (dist, prev) = crate::model::network_distances(&model.padj, geo, &[inj], conducts);
    // the broken network connected to the injection point by broken elements alone
    let mut solid = vec![false; np];
    solid[inj] = true;
    let mut stack = vec![inj];
    while let Some(v) = stack.pop() {
        for &(w, e) in &model.padj[v] {
            if !solid[w] && broken(e) {
                solid[w] = true;
                stack.push(w);
            }
        }
    }
    // an end of a broken stretch that fluid reaches from the injection side only through a
    // conducting, unbroken stretch (a pinch near the wellbore) is not a branch tip
    let fed = |i: usize| {
        !solid[i]
            && model.padj[i]
                .iter()
                .any(|&(w, e)| !broken(e) && conducts(e) && dist[w] < dist[i])
    };
    m.branch_count = (0..np)
        .filter(|&i| i != inj && degree[i] == 1 && !fed(i))
        .count();
    // the pinched stretches belong to the fracture's length: walk back from each fed end to
    // the injection point along the shortest conducting path
    let mut counted = vec![false; geo.elems.len()];
    for i in (0..np).filter(|&i| i != inj && degree[i] >= 1 && fed(i)) {
        let mut v = i;
        while prev[v] != usize::MAX {
            let u = prev[v];
            let e = model.padj[v]
                .iter()
                .filter(|&&(w, e)| w == u && conducts(e))
                .map(|&(_, e)| e)
                .min_by(|&a, &b| geo.elems[a].length.total_cmp(&geo.elems[b].length));
            let Some(e) = e else { break };
            if broken(e) {
                break;
            }
            if !counted[e] {
                counted[e] = true;
                m.connected_length_m += geo.elems[e].length;
            }
            v = u;
        }
    }
    // the longest path ends at the farthest node of the broken network
    let Some(tip) = (0..np)
        .filter(|&i| dist[i].is_finite() && i != inj && degree[i] > 0)
        .max_by(|&a, &b| dist[a].total_cmp(&dist[b]))
    else {
        return;
    };
    let pos = |i: usize| model.mesh.nodes[model.mesh.interfaces.pnode_base[i]];
    let mut from = tip;
    while prev[from] != usize::MAX && dist[prev[from]] >= 0.8 * dist[tip] {
        from = prev[from];
    }
    if from == tip && prev[tip] != usize::MAX {
        from = prev[tip];
    }
    let (a, b) = (pos(from), pos(tip));
    let chord = (b[1] - a[1]).atan2(b[0] - a[0]).to_degrees();
    let az = model.case.stress.shmax_azimuth_deg;
    let d = (chord - az).rem_euclid(180.0);
    m.final_angle_to_shmax_deg = d.min(180.0 - d);
}

/// How sharply the wings of a fracture started from an inclined notch turn towards S_Hmax
/// (issue #4, verification (b)): for each side of the notch (the prescribed lines, which must
/// pass through the injection point), the chord from the notch's broken end to the farthest
/// broken point off the notch within `reach` (m) of that end, and the angle (degrees) by which
/// it is turned from the notch's direction towards S_Hmax: 0 when the wing goes on along the
/// notch, the notch's angle to S_Hmax when it runs along S_Hmax, more when it overshoots (a
/// wing crack from a slipping notch), negative when it turns away. The mean over the sides that
/// have a wing; `None` when no wing has left the notch. Measuring within a fixed reach makes
/// wings of different lengths comparable (the chord to the tip of a curving wing turns further
/// the longer the wing).
pub fn wing_turn_deg(model: &Model, h: &History, reach: f64) -> Option<f64> {
    let geo = &model.geo;
    let ifs = &model.mesh.interfaces;
    let ip = model.clusters.first()?;
    let o = model.mesh.nodes[ifs.pnode_base[ip.pnode]];
    let broken = |e: usize| failure(h, e, geo.elems[e].npt) != Failure::Intact;
    // the notch direction: the tangent of a prescribed-line element
    let dir = (0..geo.elems.len())
        .find(|&e| ifs.on_line(e))
        .map(|e| geo.elems[e].s[0])?;
    let side = |p: [f64; 2]| (p[0] - o[0]) * dir[0] + (p[1] - o[1]) * dir[1];
    let dist = |a: [f64; 2], b: [f64; 2]| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
    let ends = |e: usize| {
        let g = &geo.elems[e];
        [g.x[0], g.x[1]]
    };
    // a line's angle to S_Hmax in (−90°, 90°]
    let az = model.case.stress.shmax_azimuth_deg;
    let line_angle = |v: [f64; 2]| {
        let a = (v[1].atan2(v[0]).to_degrees() - az).rem_euclid(180.0);
        if a > 90.0 {
            a - 180.0
        } else {
            a
        }
    };
    let notch = line_angle(dir);
    let mut turns = Vec::new();
    for sgn in [1.0, -1.0] {
        // the notch's broken end on this side: the farthest broken line point from the origin
        let mut end = o;
        for e in (0..geo.elems.len()).filter(|&e| ifs.on_line(e) && broken(e)) {
            for p in ends(e) {
                if sgn * side(p) > sgn * side(end) {
                    end = p;
                }
            }
        }
        let mut far: Option<[f64; 2]> = None;
        for e in (0..geo.elems.len()).filter(|&e| !ifs.on_line(e) && broken(e)) {
            for p in ends(e) {
                let d = dist(p, end);
                if sgn * side(p) >= 0.0
                    && d <= reach
                    && far.is_none_or(|f: [f64; 2]| d > dist(f, end))
                {
                    far = Some(p);
                }
            }
        }
        if let Some(f) = far {
            let w = line_angle([f[0] - end[0], f[1] - end[1]]);
            // rotation from the notch towards S_Hmax (the sign of the notch's angle)
            turns.push((notch - w) * notch.signum());
        }
    }
    if turns.is_empty() {
        None
    } else {
        Some(turns.iter().sum::<f64>() / turns.len() as f64)
    }
}
