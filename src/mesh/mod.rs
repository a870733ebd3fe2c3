//! Meshes: Gmsh input, order elevation, uniform refinement and interface insertion.
//!
//! The pipeline of [`Mesh::build`] is
//! 1. read the `.msh` file ([`gmsh::read_msh`]), or with the `hdf5` feature a meshio-written
//!    `.xdmf` (`xdmf::read_xdmf`, the same [`RawMesh`]): nodes, elements, physical groups;
//! 2. keep the triangles (regions = physical surfaces), orient them counter-clockwise, reject
//!    zero-area or inverted (orientation differs inside one surface) triangles;
//! 3. split every triangle into four `refine` times (linear meshes only), for refinement ladders;
//! 4. elevate to quadratic triangles (mid-side nodes) when `order = 2` and the file is linear;
//! 5. insert zero-thickness interface elements along the fracture paths (physical lines): every
//!    node of a path is duplicated into as many copies as there are sides of the path around it
//!    ([`interface`]). A path end inside the domain keeps one node (a crack tip: the jump is zero
//!    there); a path end on the outer boundary is split (the crack cuts through).
//!
//! Fracture pressure lives on the *corner* nodes of the paths before splitting ("pressure nodes"),
//! one per crack-plane node and one at a junction of several paths.

pub mod gmsh;
pub mod interface;
#[cfg(feature = "hdf5")]
pub mod xdmf;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use crate::fem::signed_area;
use gmsh::{ElementType, MeshError, RawMesh};
pub use interface::{InterfaceElement, InterfaceSet};

/// What to build from a mesh file.
#[derive(Clone, Debug)]
pub struct MeshOptions {
    /// Element order of the bulk (1 or 2).
    pub order: usize,
    /// Number of uniform refinements (each splits a triangle into four).
    pub refine: usize,
    /// Names of physical lines along which interfaces are inserted.
    pub fracture_paths: Vec<String>,
    /// Names of physical surfaces in which interfaces are inserted on every internal edge
    /// (FDEM style: the fracture chooses its path among the mesh edges).
    pub fracturable_regions: Vec<String>,
}

/// An edge of a physical line group, after interface insertion.
#[derive(Clone, Debug)]
pub struct GroupEdge {
    /// Node ids in line order `[a, b, mid]` (mid = `usize::MAX` for order 1) as seen from the
    /// first adjacent triangle.
    pub nodes: [usize; 3],
    /// Adjacent triangles (one on the outer boundary, two inside).
    pub triangles: Vec<usize>,
}

/// A physical line group (boundary, internal line or fracture path).
#[derive(Clone, Debug)]
pub struct LineGroup {
    pub name: String,
    pub edges: Vec<GroupEdge>,
}

/// A physical point group: the node copies at each point.
#[derive(Clone, Debug)]
pub struct PointGroup {
    pub name: String,
    /// Base (pre-split) node of each point.
    pub base_nodes: Vec<usize>,
}

/// The computational mesh.
#[derive(Clone, Debug)]
pub struct Mesh {
    pub source: PathBuf,
    /// Element order of the bulk triangles (1 or 2).
    pub order: usize,
    /// Node coordinates (after elevation and splitting; copies share coordinates).
    pub nodes: Vec<[f64; 2]>,
    /// For each node, the node it was copied from (itself if not a copy).
    pub base_of: Vec<usize>,
    /// Triangle connectivity, `npe()` nodes per triangle.
    pub cells: Vec<usize>,
    /// Region index of each triangle.
    pub cell_region: Vec<usize>,
    /// Region (physical surface) names.
    pub regions: Vec<String>,
    pub line_groups: Vec<LineGroup>,
    pub point_groups: Vec<PointGroup>,
    pub interfaces: InterfaceSet,
}

/// Reads a mesh file by its extension: `.xdmf` / `.xmf` (meshio XDMF, `hdf5` feature), anything
/// else as a Gmsh `.msh`.
pub fn read_mesh_file(path: &Path) -> Result<RawMesh, MeshError> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    if matches!(ext.as_deref(), Some("xdmf" | "xmf")) {
        #[cfg(feature = "hdf5")]
        return xdmf::read_xdmf(path);
        #[cfg(not(feature = "hdf5"))]
        return Err(err(
            path,
            "XDMF mesh input needs the `hdf5` cargo feature, not built in",
            Some(
                "cargo build --release --features hdf5 (needs Debian libhdf5-dev), or use the .msh",
            ),
        ));
    }
    gmsh::read_msh(path)
}

fn err(path: &Path, msg: impl Into<String>, hint: Option<&str>) -> MeshError {
    MeshError {
        file: path.to_path_buf(),
        location: gmsh::Location::None,
        message: msg.into(),
        hint: hint.map(str::to_string),
    }
}

fn fmt_pt(p: [f64; 2]) -> String {
    format!("({:.6}, {:.6})", p[0], p[1])
}

/// Linear or quadratic triangle soup with edge mid nodes, before interface insertion.
struct TriMesh {
    nodes: Vec<[f64; 2]>,
    /// corners (3) per triangle
    tri: Vec<[usize; 3]>,
    /// mid nodes (edges 01, 12, 20) if quadratic input
    mids: Option<Vec<[usize; 3]>>,
    region: Vec<usize>,
    /// line group edges (corner pairs, with mid if any)
    lines: Vec<(String, Vec<[usize; 3]>)>,
    points: Vec<(String, Vec<usize>)>,
}

impl Mesh {
    /// Reads `path` and builds the mesh described by `opts`.
    ///
    /// # Errors
    /// A [`MeshError`] naming the file (and line, for syntax errors) when the file cannot be read or
    /// parsed, holds unsupported elements, has no triangles, zero-area or inverted triangles, a
    /// fracture path that is not a physical line or runs along the outer boundary, or line elements
    /// that are not edges of the triangulation.
    pub fn build(path: &Path, opts: &MeshOptions) -> Result<Mesh, MeshError> {
        let raw = read_mesh_file(path)?;
        Self::from_raw(&raw, opts)
    }

    /// Builds the mesh from an already parsed file.
    pub fn from_raw(raw: &RawMesh, opts: &MeshOptions) -> Result<Mesh, MeshError> {
        let path = raw.source.as_path();
        if opts.order != 1 && opts.order != 2 {
            return Err(err(
                path,
                format!("element order {} not supported", opts.order),
                Some("use 1 or 2"),
            ));
        }
        let mut tm = collect(raw)?;
        if opts.refine > 0 {
            if tm.mids.is_some() {
                return Err(err(
                    path,
                    "mesh.refine needs a linear (3-node triangle) mesh",
                    Some("save the mesh with Mesh.ElementOrder = 1; monofrac elevates it to order 2 itself"),
                ));
            }
            for _ in 0..opts.refine {
                tm = refine(&tm);
            }
        }
        // Order elevation.
        let mut nodes = tm.nodes.clone();
        let mut edge_mid: HashMap<(usize, usize), usize> = HashMap::new();
        if opts.order == 2 {
            for (t, c) in tm.tri.iter().enumerate() {
                for k in 0..3 {
                    let (a, b) = (c[k], c[(k + 1) % 3]);
                    let key = (a.min(b), a.max(b));
                    if let std::collections::hash_map::Entry::Vacant(e) = edge_mid.entry(key) {
                        let id = match &tm.mids {
                            Some(m) => m[t][k],
                            None => {
                                let p = [
                                    0.5 * (nodes[a][0] + nodes[b][0]),
                                    0.5 * (nodes[a][1] + nodes[b][1]),
                                ];
                                nodes.push(p);
                                nodes.len() - 1
                            }
                        };
                        e.insert(id);
                    }
                }
            }
        }
        let npe = if opts.order == 2 { 6 } else { 3 };
        let mut cells = Vec::with_capacity(tm.tri.len() * npe);
        for c in &tm.tri {
            cells.extend_from_slice(c);
            if opts.order == 2 {
                for k in 0..3 {
                    let (a, b) = (c[k], c[(k + 1) % 3]);
                    cells.push(edge_mid[&(a.min(b), a.max(b))]);
                }
            }
        }
        // Drop nodes that no cell references (quadratic input meshed as linear, etc.).
        let mut used = vec![usize::MAX; nodes.len()];
        let mut compact = Vec::new();
        for &n in &cells {
            if used[n] == usize::MAX {
                used[n] = compact.len();
                compact.push(nodes[n]);
            }
        }
        for n in cells.iter_mut() {
            *n = used[*n];
        }
        let remap = |n: usize| used.get(n).copied().unwrap_or(usize::MAX);
        let mut line_groups = Vec::new();
        for (name, edges) in &tm.lines {
            let mut out = Vec::new();
            for e in edges {
                let (a, b) = (remap(e[0]), remap(e[1]));
                let mid = if opts.order == 2 {
                    edge_mid
                        .get(&(e[0].min(e[1]), e[0].max(e[1])))
                        .map(|&m| remap(m))
                        .unwrap_or(usize::MAX)
                } else {
                    usize::MAX
                };
                if a == usize::MAX || b == usize::MAX {
                    return Err(err(
                        path,
                        format!(
                            "line element of group '{name}' from {} to {} is not an edge of the triangle mesh",
                            fmt_pt(tm.nodes[e[0]]),
                            fmt_pt(tm.nodes[e[1]])
                        ),
                        Some("embed the line in the surface (Line{..} In Surface{..}) before meshing"),
                    ));
                }
                out.push(GroupEdge {
                    nodes: [a, b, mid],
                    triangles: Vec::new(),
                });
            }
            line_groups.push(LineGroup {
                name: name.clone(),
                edges: out,
            });
        }
        let mut point_groups = Vec::new();
        for (name, pts) in &tm.points {
            let mut base = Vec::new();
            for &p in pts {
                let q = remap(p);
                if q == usize::MAX {
                    return Err(err(
                        path,
                        format!("physical point '{name}' at {} is not a node of any triangle", fmt_pt(tm.nodes[p])),
                        Some("embed the point in the surface (Point{..} In Surface{..}) before meshing"),
                    ));
                }
                base.push(q);
            }
            point_groups.push(PointGroup {
                name: name.clone(),
                base_nodes: base,
            });
        }
        let nn = compact.len();
        let mut mesh = Mesh {
            source: path.to_path_buf(),
            order: opts.order,
            nodes: compact,
            base_of: (0..nn).collect(),
            cells,
            cell_region: tm.region.clone(),
            regions: Vec::new(),
            line_groups,
            point_groups,
            interfaces: InterfaceSet::default(),
        };
        mesh.regions = region_names(raw, &tm);
        mesh.attach_edges_to_triangles()?;
        interface::insert(&mut mesh, &opts.fracture_paths, &opts.fracturable_regions)?;
        Ok(mesh)
    }

    /// Nodes per triangle (3 or 6).
    pub fn npe(&self) -> usize {
        if self.order == 2 {
            6
        } else {
            3
        }
    }

    pub fn num_cells(&self) -> usize {
        self.cell_region.len()
    }

    /// Node ids of triangle `t`.
    pub fn cell(&self, t: usize) -> &[usize] {
        let n = self.npe();
        &self.cells[t * n..(t + 1) * n]
    }

    /// Coordinates of the nodes of triangle `t` (up to 6).
    pub fn cell_coords(&self, t: usize) -> [[f64; 2]; 6] {
        let mut xy = [[0.0; 2]; 6];
        for (k, &n) in self.cell(t).iter().enumerate() {
            xy[k] = self.nodes[n];
        }
        xy
    }

    pub fn line_group(&self, name: &str) -> Option<&LineGroup> {
        self.line_groups.iter().find(|g| g.name == name)
    }

    pub fn point_group(&self, name: &str) -> Option<&PointGroup> {
        self.point_groups.iter().find(|g| g.name == name)
    }

    /// All node ids (including interface copies) that lie on line group `g`.
    pub fn line_group_nodes(&self, g: &LineGroup) -> Vec<usize> {
        let mut out = Vec::new();
        for e in &g.edges {
            let bases: Vec<usize> = e
                .nodes
                .iter()
                .filter(|&&n| n != usize::MAX)
                .map(|&n| self.base_of[n])
                .collect();
            for &t in &e.triangles {
                for &n in self.cell(t) {
                    if bases.contains(&self.base_of[n]) {
                        out.push(n);
                    }
                }
            }
        }
        out.sort_unstable();
        out.dedup();
        out
    }

    /// All node copies of the base nodes of point group `g`.
    pub fn point_group_nodes(&self, g: &PointGroup) -> Vec<usize> {
        let mut out: Vec<usize> = (0..self.nodes.len())
            .filter(|&n| g.base_nodes.contains(&self.base_of[n]))
            .collect();
        out.sort_unstable();
        out
    }

    /// Smallest altitude of any triangle divided by the order: the node spacing an explicit code
    /// would take as `h` in its stability limit `dt_crit = h / c_p`.
    pub fn h_min(&self) -> f64 {
        let mut h = f64::INFINITY;
        for t in 0..self.num_cells() {
            let c = self.cell(t);
            let (a, b, cc) = (self.nodes[c[0]], self.nodes[c[1]], self.nodes[c[2]]);
            let area = signed_area(a, b, cc).abs();
            let d =
                |p: [f64; 2], q: [f64; 2]| ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
            let lmax = d(a, b).max(d(b, cc)).max(d(cc, a));
            h = h.min(2.0 * area / lmax);
        }
        h / self.order as f64
    }

    /// Bounding box `[xmin, ymin, xmax, ymax]`.
    pub fn bbox(&self) -> [f64; 4] {
        let mut b = [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        for p in &self.nodes {
            b[0] = b[0].min(p[0]);
            b[1] = b[1].min(p[1]);
            b[2] = b[2].max(p[0]);
            b[3] = b[3].max(p[1]);
        }
        b
    }

    /// Fills `GroupEdge::triangles` (and orders each edge's nodes as seen from its first triangle).
    fn attach_edges_to_triangles(&mut self) -> Result<(), MeshError> {
        let mut edge_tris: HashMap<(usize, usize), Vec<usize>> = HashMap::new();
        for t in 0..self.num_cells() {
            let c = self.cell(t);
            for k in 0..3 {
                let (a, b) = (c[k], c[(k + 1) % 3]);
                edge_tris.entry((a.min(b), a.max(b))).or_default().push(t);
            }
        }
        for g in &mut self.line_groups {
            for e in &mut g.edges {
                let key = (e.nodes[0].min(e.nodes[1]), e.nodes[0].max(e.nodes[1]));
                match edge_tris.get(&key) {
                    Some(ts) => e.triangles = ts.clone(),
                    None => {
                        return Err(err(
                            &self.source,
                            format!(
                                "line element of group '{}' from {} to {} is not an edge of the triangle mesh",
                                g.name,
                                fmt_pt(self.nodes[e.nodes[0]]),
                                fmt_pt(self.nodes[e.nodes[1]])
                            ),
                            Some("embed the line in the surface (Line{..} In Surface{..}) before meshing"),
                        ))
                    }
                }
            }
        }
        Ok(())
    }
}

fn region_names(raw: &RawMesh, tm: &TriMesh) -> Vec<String> {
    let nreg = tm.region.iter().copied().max().map_or(0, |m| m + 1);
    let mut names = vec![String::new(); nreg];
    for (tag, idx) in region_index(raw) {
        if idx < nreg {
            names[idx] = raw
                .groups
                .iter()
                .find(|g| g.dim == 2 && g.tag == tag)
                .map(|g| {
                    if g.name.is_empty() {
                        format!("surface_{tag}")
                    } else {
                        g.name.clone()
                    }
                })
                .unwrap_or_else(|| format!("entity_{}", -tag));
        }
    }
    names
}

/// Map from a triangle's region key (physical tag, or minus the entity tag when it has none) to a
/// dense region index, in order of first appearance.
fn region_index(raw: &RawMesh) -> Vec<(i32, usize)> {
    let mut out: Vec<(i32, usize)> = Vec::new();
    for e in &raw.elements {
        if matches!(e.kind, ElementType::Tri3 | ElementType::Tri6) {
            let key = region_key(e);
            if !out.iter().any(|&(k, _)| k == key) {
                let n = out.len();
                out.push((key, n));
            }
        }
    }
    out
}

fn region_key(e: &gmsh::RawElement) -> i32 {
    e.physicals
        .first()
        .copied()
        .unwrap_or(-e.entity.abs().max(1))
}

/// Gathers triangles, line groups and point groups from the raw file, oriented and checked.
fn collect(raw: &RawMesh) -> Result<TriMesh, MeshError> {
    let path = raw.source.as_path();
    let regions = region_index(raw);
    let mut tri = Vec::new();
    let mut mids: Vec<[usize; 3]> = Vec::new();
    let mut region = Vec::new();
    let mut kinds = (false, false);
    // Orientation per entity: +1 / −1 seen.
    let mut orient: HashMap<i32, (usize, usize)> = HashMap::new();
    for e in &raw.elements {
        match e.kind {
            ElementType::Tri3 | ElementType::Tri6 => {
                if e.kind == ElementType::Tri3 {
                    kinds.0 = true;
                } else {
                    kinds.1 = true;
                }
                let (a, b, c) = (e.nodes[0], e.nodes[1], e.nodes[2]);
                let area = signed_area(raw.nodes[a], raw.nodes[b], raw.nodes[c]);
                let scale = {
                    let d =
                        |p: [f64; 2], q: [f64; 2]| (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2);
                    d(raw.nodes[a], raw.nodes[b])
                        .max(d(raw.nodes[b], raw.nodes[c]))
                        .max(d(raw.nodes[c], raw.nodes[a]))
                };
                if !(area.abs() > 1e-12 * scale) {
                    return Err(err(
                        path,
                        format!(
                            "zero-area triangle with corners {} {} {}",
                            fmt_pt(raw.nodes[a]),
                            fmt_pt(raw.nodes[b]),
                            fmt_pt(raw.nodes[c])
                        ),
                        Some("remesh: degenerate elements make the stiffness singular"),
                    ));
                }
                let o = orient.entry(e.entity).or_default();
                if area > 0.0 {
                    o.0 += 1;
                } else {
                    o.1 += 1;
                }
                if o.0 > 0 && o.1 > 0 {
                    return Err(err(
                        path,
                        format!(
                            "inverted triangle with corners {} {} {} (its orientation differs from the rest of surface {})",
                            fmt_pt(raw.nodes[a]),
                            fmt_pt(raw.nodes[b]),
                            fmt_pt(raw.nodes[c]),
                            e.entity
                        ),
                        Some("the mesh is tangled; remesh the surface"),
                    ));
                }
                let key = region_key(e);
                let r = regions
                    .iter()
                    .find(|&&(k, _)| k == key)
                    .map_or(0, |&(_, i)| i);
                if area > 0.0 {
                    tri.push([a, b, c]);
                    if e.kind == ElementType::Tri6 {
                        mids.push([e.nodes[3], e.nodes[4], e.nodes[5]]);
                    }
                } else {
                    tri.push([a, c, b]);
                    if e.kind == ElementType::Tri6 {
                        mids.push([e.nodes[5], e.nodes[4], e.nodes[3]]);
                    }
                }
                region.push(r);
            }
            _ => {}
        }
    }
    if tri.is_empty() {
        return Err(err(
            path,
            "the mesh has no triangles",
            Some("monofrac needs a 2D triangle mesh (gmsh -2)"),
        ));
    }
    if kinds.0 && kinds.1 {
        return Err(err(
            path,
            "the mesh mixes 3-node and 6-node triangles",
            Some("save one element order"),
        ));
    }
    let mut lines: Vec<(String, Vec<[usize; 3]>)> = Vec::new();
    let mut points: Vec<(String, Vec<usize>)> = Vec::new();
    for g in &raw.groups {
        let name = if g.name.is_empty() {
            format!("{}_{}", if g.dim == 1 { "line" } else { "point" }, g.tag)
        } else {
            g.name.clone()
        };
        if g.dim == 1 {
            let mut edges = Vec::new();
            for e in &raw.elements {
                if matches!(e.kind, ElementType::Line2 | ElementType::Line3)
                    && e.physicals.contains(&g.tag)
                {
                    let mid = if e.kind == ElementType::Line3 {
                        e.nodes[2]
                    } else {
                        usize::MAX
                    };
                    edges.push([e.nodes[0], e.nodes[1], mid]);
                }
            }
            lines.push((name, edges));
        } else if g.dim == 0 {
            let mut pts = Vec::new();
            for e in &raw.elements {
                if e.kind == ElementType::Point && e.physicals.contains(&g.tag) {
                    pts.push(e.nodes[0]);
                }
            }
            points.push((name, pts));
        }
    }
    Ok(TriMesh {
        nodes: raw.nodes.clone(),
        tri,
        mids: if kinds.1 { Some(mids) } else { None },
        region,
        lines,
        points,
    })
}

/// Uniform refinement of a linear mesh: every triangle into four, every line edge into two.
fn refine(tm: &TriMesh) -> TriMesh {
    let mut nodes = tm.nodes.clone();
    let mut mid: HashMap<(usize, usize), usize> = HashMap::new();
    let mut get = |a: usize, b: usize, nodes: &mut Vec<[f64; 2]>| -> usize {
        *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
            nodes.push([
                0.5 * (nodes[a][0] + nodes[b][0]),
                0.5 * (nodes[a][1] + nodes[b][1]),
            ]);
            nodes.len() - 1
        })
    };
    let mut tri = Vec::with_capacity(tm.tri.len() * 4);
    let mut region = Vec::with_capacity(tm.tri.len() * 4);
    for (t, c) in tm.tri.iter().enumerate() {
        let m01 = get(c[0], c[1], &mut nodes);
        let m12 = get(c[1], c[2], &mut nodes);
        let m20 = get(c[2], c[0], &mut nodes);
        tri.extend_from_slice(&[
            [c[0], m01, m20],
            [m01, c[1], m12],
            [m20, m12, c[2]],
            [m01, m12, m20],
        ]);
        region.extend_from_slice(&[tm.region[t]; 4]);
    }
    let lines = tm
        .lines
        .iter()
        .map(|(name, edges)| {
            let mut out = Vec::with_capacity(edges.len() * 2);
            for e in edges {
                let m = get(e[0], e[1], &mut nodes);
                out.push([e[0], m, usize::MAX]);
                out.push([m, e[1], usize::MAX]);
            }
            (name.clone(), out)
        })
        .collect();
    TriMesh {
        nodes,
        tri,
        mids: None,
        region,
        lines,
        points: tm.points.clone(),
    }
}

#[cfg(all(test, not(feature = "hdf5")))]
mod no_hdf5_tests {
    #[test]
    fn xdmf_mesh_without_the_feature_is_an_error_with_a_hint() {
        let e = super::read_mesh_file(std::path::Path::new("meshes/kgd_half_coarse.xdmf"))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("meshes/kgd_half_coarse.xdmf"), "{e}");
        assert!(
            e.contains("`hdf5` cargo feature") && e.contains("--features hdf5"),
            "{e}"
        );
    }
}
