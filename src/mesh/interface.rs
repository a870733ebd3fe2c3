//! Insertion of zero-thickness interface elements along fracture paths.
//!
//! For every node `v` on a path, the triangles around `v` are grouped into the connected sets that
//! remain when the fan is cut along the path edges through `v` (union–find over the non-path edges
//! that contain `v`). Each set beyond the first gets a fresh copy of `v`. So
//! - a node inside a straight path gets two copies (one per face),
//! - a path end inside the domain gets none: both faces share it and the opening is zero there (a
//!   crack tip that cannot advance further),
//! - a path end on the outer boundary is split (the crack cuts through the boundary),
//! - a junction of `k` path branches gets `k` copies (needed when whole regions are fracturable).
//!
//! Each path edge `a → b` becomes one [`InterfaceElement`] whose *plus* face is the triangle on the
//! left of `a → b` (the side the normal `n = ẑ × s` points to) and whose *minus* face is the other.

use std::collections::HashMap;

use super::gmsh::{Location, MeshError};
use super::Mesh;

/// One interface element (a pair of coincident faces).
#[derive(Clone, Debug)]
pub struct InterfaceElement {
    /// Node ids of the minus face in line order `[a, b, mid]` (`mid = usize::MAX` for order 1).
    pub minus: [usize; 3],
    /// Node ids of the plus face, same order.
    pub plus: [usize; 3],
    /// Pressure nodes of the ends `a`, `b` (indices into [`InterfaceSet::pnode_base`]).
    pub pnodes: [usize; 2],
    /// Index of the fracture path (into [`InterfaceSet::paths`]).
    pub path: usize,
}

/// All interface elements of a mesh and their pressure nodes.
#[derive(Clone, Debug, Default)]
pub struct InterfaceSet {
    pub elements: Vec<InterfaceElement>,
    /// Base (pre-split) node of each pressure node.
    pub pnode_base: Vec<usize>,
    /// Names of the fracture paths: the prescribed lines, then the fracturable regions.
    pub paths: Vec<String>,
    /// Number of prescribed lines at the head of `paths` (the rest are fracturable regions).
    pub n_lines: usize,
}

impl InterfaceSet {
    pub fn num_pnodes(&self) -> usize {
        self.pnode_base.len()
    }

    /// Whether element `e` lies on a prescribed line (not generated in a fracturable region).
    pub fn on_line(&self, e: usize) -> bool {
        self.elements[e].path < self.n_lines
    }

    /// The pressure node sitting at base node `base`, if any.
    pub fn pnode_at_base(&self, base: usize) -> Option<usize> {
        self.pnode_base.iter().position(|&b| b == base)
    }
}

fn find(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

/// Splits the nodes of `mesh` along the named line groups and on every internal edge of the named
/// surfaces, and creates the interface elements.
pub(super) fn insert(
    mesh: &mut Mesh,
    paths: &[String],
    regions: &[String],
) -> Result<(), MeshError> {
    let e = |msg: String, hint: &str| MeshError {
        file: mesh.source.clone(),
        location: Location::None,
        message: msg,
        hint: Some(hint.to_string()),
    };
    // Path edges: key (min, max) of base corner ids → (path index, a, b, mid).
    let mut path_edges: Vec<(usize, [usize; 3])> = Vec::new();
    let mut names = Vec::new();
    for (pi, name) in paths.iter().enumerate() {
        let g = mesh.line_group(name).ok_or_else(|| {
            let have: Vec<&str> = mesh.line_groups.iter().map(|g| g.name.as_str()).collect();
            MeshError {
                file: mesh.source.clone(),
                location: Location::None,
                message: format!("fracture path '{name}' is not a physical line of the mesh"),
                hint: Some(format!("physical lines in the file: {}", have.join(", "))),
            }
        })?;
        if g.edges.is_empty() {
            return Err(e(
                format!("fracture path '{name}' has no line elements"),
                "mesh the line (it must be embedded in a surface)",
            ));
        }
        for ge in &g.edges {
            if ge.triangles.len() != 2 {
                let p = mesh.nodes[ge.nodes[0]];
                return Err(e(
                    format!(
                        "fracture path '{name}' runs along the outer boundary near ({:.4}, {:.4})",
                        p[0], p[1]
                    ),
                    "a fracture path must be an internal line with triangles on both sides",
                ));
            }
            path_edges.push((pi, ge.nodes));
        }
        names.push(name.clone());
    }
    let n_lines = names.len();
    let region_edges = region_edges(mesh, regions, paths.len())?;
    names.extend(regions.iter().cloned());
    let mut edge_is_path: HashMap<(usize, usize), usize> = HashMap::new();
    for (i, (_, n)) in path_edges.iter().enumerate() {
        if edge_is_path
            .insert((n[0].min(n[1]), n[0].max(n[1])), i)
            .is_some()
        {
            let p = mesh.nodes[n[0]];
            return Err(e(
                format!(
                    "an edge near ({:.4}, {:.4}) belongs to two fracture paths",
                    p[0], p[1]
                ),
                "fracture paths may meet at points but must not overlap",
            ));
        }
    }
    // Fracturable regions: every internal edge not already on a prescribed line.
    for (pi, n) in region_edges {
        let key = (n[0].min(n[1]), n[0].max(n[1]));
        if let std::collections::hash_map::Entry::Vacant(v) = edge_is_path.entry(key) {
            v.insert(path_edges.len());
            path_edges.push((pi, n));
        }
    }
    // Triangles around each node (corner nodes only).
    let nn = mesh.nodes.len();
    let npe = mesh.npe();
    let mut node_tris: Vec<Vec<usize>> = vec![Vec::new(); nn];
    for t in 0..mesh.num_cells() {
        for k in 0..3 {
            node_tris[mesh.cells[t * npe + k]].push(t);
        }
    }
    // Pressure nodes: every corner node on a path, in order of appearance.
    let mut pnode_of = vec![usize::MAX; nn];
    let mut pnode_base = Vec::new();
    for (_, n) in &path_edges {
        for &v in &n[..2] {
            if pnode_of[v] == usize::MAX {
                pnode_of[v] = pnode_base.len();
                pnode_base.push(v);
            }
        }
    }
    // Split corner nodes.
    let mut base_of = mesh.base_of.clone();
    for &v in &pnode_base {
        let tris = &node_tris[v];
        let m = tris.len();
        let mut parent: Vec<usize> = (0..m).collect();
        for i in 0..m {
            for j in (i + 1)..m {
                let (ti, tj) = (tris[i], tris[j]);
                // shared edge through v?
                let ci = &mesh.cells[ti * npe..ti * npe + 3];
                let cj = &mesh.cells[tj * npe..tj * npe + 3];
                for &w in ci {
                    if w != v
                        && cj.contains(&w)
                        && !edge_is_path.contains_key(&(v.min(w), v.max(w)))
                    {
                        let (ri, rj) = (find(&mut parent, i), find(&mut parent, j));
                        parent[ri] = rj;
                    }
                }
            }
        }
        let mut comp_node: HashMap<usize, usize> = HashMap::new();
        for i in 0..m {
            let r = find(&mut parent, i);
            let next = comp_node.len();
            let id = *comp_node.entry(r).or_insert_with(|| {
                if next == 0 {
                    v
                } else {
                    mesh.nodes.push(mesh.nodes[v]);
                    base_of.push(v);
                    mesh.nodes.len() - 1
                }
            });
            if id != v {
                let t = tris[i];
                for k in 0..3 {
                    if mesh.cells[t * npe + k] == v {
                        mesh.cells[t * npe + k] = id;
                    }
                }
            }
        }
    }
    // Interface elements; split the mid nodes of path edges (order 2).
    let mut elements = Vec::with_capacity(path_edges.len());
    for (pi, n) in &path_edges {
        let (a, b) = (n[0], n[1]);
        let ge_tris = {
            let mut ts = Vec::new();
            for &t in &node_tris[a] {
                if node_tris[b].contains(&t) {
                    ts.push(t);
                }
            }
            ts
        };
        debug_assert_eq!(ge_tris.len(), 2);
        let (xa, xb) = (mesh.nodes[a], mesh.nodes[b]);
        let mut faces = [[usize::MAX; 3]; 2]; // [plus, minus]
        for (side, &t) in ge_tris.iter().enumerate() {
            let c: Vec<usize> = mesh.cells[t * npe..(t + 1) * npe].to_vec();
            // local corner positions of a and b
            let ka = (0..3).find(|&k| base_of[c[k]] == a).unwrap_or(0);
            let kb = (0..3).find(|&k| base_of[c[k]] == b).unwrap_or(0);
            let kc = 3 - ka - kb;
            let left = crate::fem::signed_area(xa, xb, mesh.nodes[c[kc]]) > 0.0;
            let mut f = [c[ka], c[kb], usize::MAX];
            if npe == 6 {
                // mid node of edge (ka, kb): edges 01→3, 12→4, 20→5
                let kmid = match (ka.min(kb), ka.max(kb)) {
                    (0, 1) => 3,
                    (1, 2) => 4,
                    _ => 5,
                };
                let mut m = c[kmid];
                if side == 1 {
                    mesh.nodes.push(mesh.nodes[m]);
                    base_of.push(m);
                    let nm = mesh.nodes.len() - 1;
                    mesh.cells[t * npe + kmid] = nm;
                    m = nm;
                }
                f[2] = m;
            }
            faces[if left { 0 } else { 1 }] = f;
        }
        if faces[0][0] == usize::MAX || faces[1][0] == usize::MAX {
            let p = mesh.nodes[a];
            return Err(e(
                format!(
                    "could not find both sides of the fracture path near ({:.4}, {:.4})",
                    p[0], p[1]
                ),
                "check that the path is a simple internal line",
            ));
        }
        elements.push(InterfaceElement {
            plus: faces[0],
            minus: faces[1],
            pnodes: [pnode_of[a], pnode_of[b]],
            path: *pi,
        });
    }
    mesh.base_of = base_of;
    // Line group edges keep base ids in `nodes`; refresh them to the first triangle's copies.
    let npe = mesh.npe();
    for g in &mut mesh.line_groups {
        for ge in &mut g.edges {
            if let Some(&t) = ge.triangles.first() {
                let c = &mesh.cells[t * npe..(t + 1) * npe];
                for slot in ge.nodes.iter_mut() {
                    if *slot != usize::MAX {
                        let b = mesh.base_of[*slot];
                        if let Some(&n) = c.iter().find(|&&n| mesh.base_of[n] == b) {
                            *slot = n;
                        }
                    }
                }
            }
        }
    }
    mesh.interfaces = InterfaceSet {
        elements,
        pnode_base,
        paths: names,
        n_lines,
    };
    Ok(())
}

/// The internal edges of the named surfaces — both triangles in one of them — as
/// `(path index, [a, b, mid])` with path indices from `first`, in triangle order.
fn region_edges(
    mesh: &Mesh,
    regions: &[String],
    first: usize,
) -> Result<Vec<(usize, [usize; 3])>, MeshError> {
    let npe = mesh.npe();
    let mut which = vec![usize::MAX; mesh.regions.len()];
    for (i, name) in regions.iter().enumerate() {
        let r = mesh
            .regions
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| MeshError {
                file: mesh.source.clone(),
                location: Location::None,
                message: format!(
                    "fracturable region '{name}' is not a physical surface of the mesh"
                ),
                hint: Some(format!(
                    "physical surfaces in the file: {}",
                    mesh.regions.join(", ")
                )),
            })?;
        which[r] = i;
    }
    // edge (min, max) → (first triangle's region slot, nodes, count of fracturable triangles)
    let mut edges: HashMap<(usize, usize), (usize, [usize; 3], usize)> = HashMap::new();
    let mut order = Vec::new();
    for t in 0..mesh.num_cells() {
        let slot = which[mesh.cell_region[t]];
        if slot == usize::MAX {
            continue;
        }
        let c = &mesh.cells[t * npe..(t + 1) * npe];
        for (i, j, m) in [(0, 1, 3), (1, 2, 4), (2, 0, 5)] {
            let (a, b) = (c[i], c[j]);
            let mid = if npe == 6 { c[m] } else { usize::MAX };
            let key = (a.min(b), a.max(b));
            let ent = edges.entry(key).or_insert_with(|| {
                order.push(key);
                (slot, [a, b, mid], 0)
            });
            ent.2 += 1;
        }
    }
    Ok(order
        .into_iter()
        .filter_map(|k| {
            let (slot, n, count) = edges[&k];
            (count == 2).then_some((first + slot, n))
        })
        .collect())
}
