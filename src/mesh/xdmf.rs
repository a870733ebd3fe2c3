//! Reader for XDMF meshes written by meshio (`meshio.write("mesh.xdmf", meshio.read("mesh.msh"))`
//! or `scripts/msh-to-xdmf`), cargo feature `hdf5`. Gives the same [`RawMesh`] as the `.msh`
//! reader for the same mesh.
//!
//! # What is read
//!
//! * The first `Grid` of the `Domain` (XDMF 2 or 3), which must be a `Uniform` grid: a temporal
//!   or spatial collection (a field time series such as monofrac's own `fields.xdmf`) is refused.
//! * `Geometry` `XY` or `XYZ` (`z` dropped), `Topology` `Triangle`, `Triangle_6` (`Tri_6`),
//!   `Polyline` with 2 nodes per element, `Edge_3`, `Polyvertex` or `Mixed` (meshio writes
//!   `Mixed` as soon as the mesh has more than one cell block: XDMF type id before every cell
//!   and, for `Polyvertex`/`Polyline`, the node count). Node order is VTK's, which for these
//!   types is Gmsh's.
//! * Data items in `Format="HDF"` (`file.h5:/dataset`, relative to the `.xdmf`; gzip-compressed
//!   datasets as meshio writes them are fine) or `Format="XML"` (inline text). `Binary` is
//!   refused.
//! * Physical groups: the cell attribute `gmsh:physical` (one tag per cell, required) and
//!   `gmsh:geometrical` (the elementary entity, optional, 0 without it). meshio keeps one
//!   physical tag per cell; an element in several groups appears once per group (as in MSH 2.2,
//!   and as `scripts/msh-to-xdmf` writes it) and identical copies (same type, entity and nodes)
//!   are merged into one [`RawElement`] carrying all tags.
//! * Group names: meshio's `XdmfWriter` does not store Gmsh's physical names. They are read from
//!   an `Information` element holding `<main><map key="NAME" dim="DIM">TAG</map>...</main>`
//!   (the layout `meshio`'s XDMF reader reads into `field_data`; `scripts/msh-to-xdmf` adds it).
//!   Without it the groups have empty names, exactly like a `.msh` without `$PhysicalNames`:
//!   the mesh builder then calls them `surface_TAG`, `line_TAG` and `point_TAG`, and a case
//!   naming a group that does not exist gets an error listing these names.
//!
//! Point attributes (`gmsh:dim_tags`, ...) are ignored. Node tags are 1, 2, ... in file order
//! (meshio does not keep Gmsh's node tags, but keeps Gmsh's node order).
//!
//! # Errors
//!
//! Never a panic: bad XML (with its line), a missing or unreadable `.h5`, a missing dataset, a
//! size that does not match `Dimensions`, unsupported topologies, node indices out of range, tag
//! arrays of the wrong length are [`MeshError`]s naming the `.xdmf` (and the `.h5` and dataset
//! where one is concerned).

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use hdf5_metno as h5;

use super::gmsh::{ElementType, Location, MeshError, PhysicalGroup, RawElement, RawMesh};

const HINT: &str = "write the mesh with scripts/msh-to-xdmf (meshio) from a Gmsh .msh";

struct Ctx<'a> {
    path: &'a Path,
    doc: &'a roxmltree::Document<'a>,
    h5_files: HashMap<PathBuf, h5::File>,
    /// `"hdf5"`, `"xml"` or both, for [`RawMesh::format`].
    formats: Vec<&'static str>,
}

impl Ctx<'_> {
    fn err_at(&self, node: roxmltree::Node, msg: impl Into<String>) -> MeshError {
        let pos = self.doc.text_pos_at(node.range().start);
        MeshError {
            file: self.path.to_path_buf(),
            location: Location::Line(pos.row as usize),
            message: msg.into(),
            hint: None,
        }
    }
}

fn whole(path: &Path, msg: impl Into<String>, hint: Option<&str>) -> MeshError {
    MeshError {
        file: path.to_path_buf(),
        location: Location::None,
        message: msg.into(),
        hint: hint.map(str::to_string),
    }
}

/// Values of one data item.
enum Values {
    F64(Vec<f64>),
    I64(Vec<i64>),
}

struct Data {
    dims: Vec<usize>,
    values: Values,
}

impl Data {
    fn len(&self) -> usize {
        match &self.values {
            Values::F64(v) => v.len(),
            Values::I64(v) => v.len(),
        }
    }
}

/// Reads an XDMF mesh file (see the module docs).
pub fn read_xdmf(path: &Path) -> Result<RawMesh, MeshError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| whole(path, format!("cannot read file: {e}"), None))?;
    read_xdmf_str(path, &text)
}

/// Parses the text of an XDMF file; `path` anchors the `.h5` paths and names the file in errors.
pub fn read_xdmf_str(path: &Path, text: &str) -> Result<RawMesh, MeshError> {
    let doc = roxmltree::Document::parse(text).map_err(|e| MeshError {
        file: path.to_path_buf(),
        location: Location::Line(e.pos().row as usize),
        message: format!("bad XML: {e}"),
        hint: Some("an XDMF file is XML; is this the .xdmf written by meshio?".into()),
    })?;
    let mut cx = Ctx {
        path,
        doc: &doc,
        h5_files: HashMap::new(),
        formats: Vec::new(),
    };
    let root = doc.root_element();
    if root.tag_name().name() != "Xdmf" {
        return Err(cx
            .err_at(
                root,
                format!(
                    "the root element is <{}>, not <Xdmf>",
                    root.tag_name().name()
                ),
            )
            .or_hint(HINT));
    }
    if let Some(v) = root.attribute("Version") {
        let major = v.split('.').next().unwrap_or_default();
        if major != "2" && major != "3" {
            return Err(cx.err_at(
                root,
                format!("unsupported XDMF version {v:?} (2 or 3 expected)"),
            ));
        }
    }
    let domain = child(root, "Domain").ok_or_else(|| cx.err_at(root, "no <Domain> in <Xdmf>"))?;
    let grid = child(domain, "Grid")
        .ok_or_else(|| cx.err_at(domain, "no <Grid> in <Domain>").or_hint(HINT))?;
    if let Some(gt) = grid.attribute("GridType").filter(|g| *g != "Uniform") {
        let ct = grid.attribute("CollectionType").unwrap_or("?");
        return Err(cx
            .err_at(
                grid,
                format!("the first grid is a {gt} grid (CollectionType {ct}), not one mesh"),
            )
            .or_hint(
                "mesh input reads a single-grid XDMF (meshio.write); a time series such as fields.xdmf is output",
            ));
    }
    // Geometry.
    let geo =
        child(grid, "Geometry").ok_or_else(|| cx.err_at(grid, "no <Geometry> in the grid"))?;
    let gtype = geo
        .attribute("GeometryType")
        .or_else(|| geo.attribute("Type"))
        .unwrap_or("XYZ");
    let gdim = match gtype {
        "XY" => 2,
        "XYZ" => 3,
        _ => {
            return Err(cx.err_at(
                geo,
                format!("unsupported GeometryType {gtype:?} (XY or XYZ expected)"),
            ))
        }
    };
    let item = data_item(&cx, geo)?;
    let gdata = read_item(&mut cx, item)?;
    let coords = as_f64(gdata.values);
    let ncol = gdata.dims.get(1).copied().unwrap_or(gdim);
    if gdata.dims.len() > 2 || ncol != gdim || coords.len() % gdim != 0 {
        return Err(cx.err_at(
            item,
            format!(
                "geometry {gtype} needs Dimensions \"N {gdim}\", found {:?}",
                gdata.dims
            ),
        ));
    }
    let nodes: Vec<[f64; 2]> = coords.chunks_exact(gdim).map(|c| [c[0], c[1]]).collect();
    if let Some(i) = coords.iter().position(|v| !v.is_finite()) {
        return Err(cx.err_at(
            item,
            format!("node {} has a non-finite coordinate", i / gdim),
        ));
    }
    // Topology.
    let topo =
        child(grid, "Topology").ok_or_else(|| cx.err_at(grid, "no <Topology> in the grid"))?;
    if grid
        .children()
        .filter(|n| n.has_tag_name("Topology"))
        .count()
        > 1
    {
        return Err(cx.err_at(grid, "more than one <Topology> in the grid"));
    }
    let cells = read_topology(&mut cx, topo, nodes.len())?;
    // Physical and geometrical tags.
    let mut physical = None;
    let mut geometrical = None;
    for a in grid.children().filter(|n| n.has_tag_name("Attribute")) {
        let name = a.attribute("Name").unwrap_or_default();
        if name != "gmsh:physical" && name != "gmsh:geometrical" {
            continue;
        }
        if a.attribute("Center") != Some("Cell") {
            return Err(cx.err_at(a, format!("attribute {name} must have Center=\"Cell\"")));
        }
        let item = data_item(&cx, a)?;
        let d = read_item(&mut cx, item)?;
        let v = as_i64(&cx, item, d.values)?;
        if v.len() != cells.len() {
            return Err(cx.err_at(
                item,
                format!("{name} has {} values for {} cells", v.len(), cells.len()),
            ));
        }
        let v: Vec<i32> = v
            .iter()
            .map(|&x| i32::try_from(x))
            .collect::<Result<_, _>>()
            .map_err(|_| cx.err_at(item, format!("{name}: a tag does not fit in 32 bits")))?;
        if name == "gmsh:physical" {
            physical = Some(v);
        } else {
            geometrical = Some(v);
        }
    }
    let physical = physical.ok_or_else(|| {
        cx.err_at(
            grid,
            "no cell attribute gmsh:physical (the physical group of each cell)",
        )
        .or_hint("convert a .msh that has physical groups: scripts/msh-to-xdmf mesh.msh mesh.xdmf")
    })?;
    // Names.
    let mut names: BTreeMap<(u8, i32), String> = BTreeMap::new();
    for info in grid
        .children()
        .chain(domain.children())
        .filter(|n| n.has_tag_name("Information"))
    {
        let text = info.text().unwrap_or_default().trim();
        if !text.starts_with('<') {
            continue;
        }
        let idoc = roxmltree::Document::parse(text)
            .map_err(|e| cx.err_at(info, format!("bad XML inside <Information>: {e}")))?;
        for m in idoc
            .root_element()
            .children()
            .filter(|n| n.has_tag_name("map"))
        {
            let key = m.attribute("key");
            let dim = m.attribute("dim").and_then(|d| d.trim().parse::<u8>().ok());
            let tag = m.text().and_then(|t| t.trim().parse::<i32>().ok());
            match (key, dim, tag) {
                (Some(k), Some(d), Some(t)) if d <= 3 => {
                    names.insert((d, t), k.to_string());
                }
                _ => {
                    return Err(cx.err_at(
                        info,
                        "a <map> inside <Information> needs key=\"NAME\", dim=\"0..3\" and the tag as text",
                    ))
                }
            }
        }
    }
    // Elements, merging copies of one element in several groups.
    let mut elements: Vec<RawElement> = Vec::with_capacity(cells.len());
    let mut seen: HashMap<(ElementType, i32, Vec<usize>), usize> = HashMap::new();
    for (i, (kind, conn)) in cells.into_iter().enumerate() {
        let entity = geometrical
            .as_ref()
            .and_then(|g| g.get(i))
            .copied()
            .unwrap_or(0);
        let tag = physical.get(i).copied().unwrap_or(0);
        let key = (kind, entity, conn);
        match seen.get(&key) {
            Some(&k) => {
                if let Some(e) = elements.get_mut(k) {
                    if !e.physicals.contains(&tag) {
                        e.physicals.push(tag);
                    }
                }
            }
            None => {
                seen.insert(key.clone(), elements.len());
                elements.push(RawElement {
                    kind,
                    nodes: key.2,
                    physicals: vec![tag],
                    entity,
                });
            }
        }
    }
    let mut keys: Vec<(u8, i32)> = elements
        .iter()
        .flat_map(|e| e.physicals.iter().map(|&t| (e.kind.dim(), t)))
        .chain(names.keys().copied())
        .collect();
    keys.sort_unstable();
    keys.dedup();
    let groups = keys
        .into_iter()
        .map(|(dim, tag)| PhysicalGroup {
            dim,
            tag,
            name: names.get(&(dim, tag)).cloned().unwrap_or_default(),
        })
        .collect();
    cx.formats.sort_unstable();
    cx.formats.dedup();
    let format = if cx.formats.is_empty() {
        "xdmf".to_string()
    } else {
        format!("xdmf {}", cx.formats.join("+"))
    };
    Ok(RawMesh {
        source: path.to_path_buf(),
        format,
        node_tags: (1..=nodes.len() as u64).collect(),
        nodes,
        elements,
        groups,
    })
}

fn child<'a, 'i>(n: roxmltree::Node<'a, 'i>, tag: &str) -> Option<roxmltree::Node<'a, 'i>> {
    n.children().find(|c| c.has_tag_name(tag))
}

fn data_item<'a, 'i>(
    cx: &Ctx,
    parent: roxmltree::Node<'a, 'i>,
) -> Result<roxmltree::Node<'a, 'i>, MeshError> {
    let items: Vec<_> = parent
        .children()
        .filter(|c| c.has_tag_name("DataItem"))
        .collect();
    match items.as_slice() {
        [one] => Ok(*one),
        [] => Err(cx.err_at(
            parent,
            format!("<{}> has no <DataItem>", parent.tag_name().name()),
        )),
        _ => Err(cx.err_at(
            parent,
            format!(
                "<{}> has more than one <DataItem>",
                parent.tag_name().name()
            ),
        )),
    }
}

fn as_f64(v: Values) -> Vec<f64> {
    match v {
        Values::F64(v) => v,
        Values::I64(v) => v.into_iter().map(|x| x as f64).collect(),
    }
}

fn as_i64(cx: &Ctx, item: roxmltree::Node, v: Values) -> Result<Vec<i64>, MeshError> {
    match v {
        Values::I64(v) => Ok(v),
        Values::F64(v) => v
            .into_iter()
            .map(|x| {
                if x.fract() == 0.0 && x.abs() < 9.0e15 {
                    Ok(x as i64)
                } else {
                    Err(cx.err_at(item, format!("expected integers, found {x}")))
                }
            })
            .collect(),
    }
}

/// Reads a `<DataItem>`: its `Dimensions`, number type and the values (HDF or XML).
fn read_item(cx: &mut Ctx, item: roxmltree::Node) -> Result<Data, MeshError> {
    if item.attribute("ItemType").is_some_and(|t| t != "Uniform")
        || item.attribute("Reference").is_some()
    {
        return Err(cx.err_at(
            item,
            "only plain data items are supported (no ItemType functions or hyperslabs, no references)",
        ));
    }
    let dims_s = item
        .attribute("Dimensions")
        .ok_or_else(|| cx.err_at(item, "<DataItem> without Dimensions"))?;
    let dims: Vec<usize> = dims_s
        .split_whitespace()
        .map(|d| d.parse::<usize>())
        .collect::<Result<_, _>>()
        .map_err(|_| cx.err_at(item, format!("bad Dimensions {dims_s:?}")))?;
    let count = dims
        .iter()
        .try_fold(1usize, |a, &d| a.checked_mul(d))
        .filter(|_| !dims.is_empty())
        .ok_or_else(|| cx.err_at(item, format!("bad Dimensions {dims_s:?}")))?;
    let dtype = item
        .attribute("DataType")
        .or_else(|| item.attribute("NumberType"))
        .unwrap_or("Float");
    let is_float = match dtype {
        "Float" => true,
        "Int" | "UInt" | "Char" | "UChar" => false,
        _ => return Err(cx.err_at(item, format!("unsupported DataType {dtype:?}"))),
    };
    let format = item.attribute("Format").unwrap_or("XML");
    let text = item.text().unwrap_or_default().trim();
    let values = match format {
        "XML" => {
            cx.formats.push("xml");
            let toks: Vec<&str> = text.split_whitespace().collect();
            if toks.len() != count {
                return Err(cx.err_at(
                    item,
                    format!(
                        "inline data has {} values, Dimensions {dims_s:?} needs {count}",
                        toks.len()
                    ),
                ));
            }
            if is_float {
                let v: Result<Vec<f64>, _> = toks.iter().map(|t| t.parse::<f64>()).collect();
                Values::F64(
                    v.map_err(|e| cx.err_at(item, format!("bad number in inline data: {e}")))?,
                )
            } else {
                let v: Result<Vec<i64>, _> = toks.iter().map(|t| t.parse::<i64>()).collect();
                Values::I64(
                    v.map_err(|e| cx.err_at(item, format!("bad integer in inline data: {e}")))?,
                )
            }
        }
        "HDF" => {
            cx.formats.push("hdf5");
            let (file, dset) = text.rsplit_once(':').ok_or_else(|| {
                cx.err_at(
                    item,
                    format!("HDF data item {text:?} is not FILE.h5:/DATASET"),
                )
            })?;
            let h5path = cx
                .path
                .parent()
                .unwrap_or_else(|| Path::new(""))
                .join(file.trim());
            if !cx.h5_files.contains_key(&h5path) {
                if !h5path.is_file() {
                    return Err(cx
                        .err_at(item, format!("HDF5 file {} not found", h5path.display()))
                        .or_hint("keep the .h5 written with the .xdmf beside it"));
                }
                let f = h5::File::open(&h5path).map_err(|e| {
                    cx.err_at(
                        item,
                        format!("cannot open HDF5 file {}: {e}", h5path.display()),
                    )
                })?;
                cx.h5_files.insert(h5path.clone(), f);
            }
            let f = cx
                .h5_files
                .get(&h5path)
                .ok_or_else(|| cx.err_at(item, "internal: HDF5 file not cached"))?;
            let dset = dset.trim();
            let ds = f.dataset(dset).map_err(|e| {
                cx.err_at(
                    item,
                    format!("{}: no dataset {dset} ({e})", h5path.display()),
                )
            })?;
            if ds.size() != count {
                return Err(cx.err_at(
                    item,
                    format!(
                        "{}:{dset} has {} values (shape {:?}), Dimensions {dims_s:?} needs {count}",
                        h5path.display(),
                        ds.size(),
                        ds.shape()
                    ),
                ));
            }
            let rerr = |e: h5::Error| {
                cx.err_at(
                    item,
                    format!("{}:{dset}: cannot read: {e}", h5path.display()),
                )
            };
            if is_float {
                Values::F64(ds.read_raw::<f64>().map_err(rerr)?)
            } else {
                Values::I64(ds.read_raw::<i64>().map_err(rerr)?)
            }
        }
        _ => {
            return Err(cx.err_at(
                item,
                format!("unsupported data Format {format:?} (HDF or XML)"),
            ))
        }
    };
    let d = Data { dims, values };
    if d.len() != count {
        return Err(cx.err_at(item, "data size differs from Dimensions"));
    }
    Ok(d)
}

/// XDMF topology name → element type (single-type topologies).
fn single_type(name: &str, npe: Option<usize>) -> Option<ElementType> {
    match name {
        "Triangle" => Some(ElementType::Tri3),
        "Triangle_6" | "Tri_6" => Some(ElementType::Tri6),
        "Edge_3" => Some(ElementType::Line3),
        "Polyline" if npe.unwrap_or(2) == 2 => Some(ElementType::Line2),
        "Polyvertex" if npe.unwrap_or(1) == 1 => Some(ElementType::Point),
        _ => None,
    }
}

fn read_topology(
    cx: &mut Ctx,
    topo: roxmltree::Node,
    num_nodes: usize,
) -> Result<Vec<(ElementType, Vec<usize>)>, MeshError> {
    let ttype = topo
        .attribute("TopologyType")
        .or_else(|| topo.attribute("Type"))
        .ok_or_else(|| cx.err_at(topo, "<Topology> without TopologyType"))?;
    let npe_attr = match topo.attribute("NodesPerElement") {
        Some(s) => Some(
            s.trim()
                .parse::<usize>()
                .map_err(|_| cx.err_at(topo, format!("bad NodesPerElement {s:?}")))?,
        ),
        None => None,
    };
    let item = data_item(cx, topo)?;
    let d = read_item(cx, item)?;
    let dims = d.dims.clone();
    let flat = as_i64(cx, item, d.values)?;
    let node = |v: i64| -> Result<usize, MeshError> {
        usize::try_from(v)
            .ok()
            .filter(|&n| n < num_nodes)
            .ok_or_else(|| {
                cx.err_at(
                    item,
                    format!("a cell references node {v} but there are {num_nodes} nodes"),
                )
            })
    };
    let mut cells = Vec::new();
    if ttype == "Mixed" {
        let mut i = 0;
        while i < flat.len() {
            let id = flat[i];
            i += 1;
            let (kind, count_given) = match id {
                0x1 => (ElementType::Point, true),
                0x2 => (ElementType::Line2, true),
                0x4 => (ElementType::Tri3, false),
                0x22 => (ElementType::Line3, false),
                0x24 => (ElementType::Tri6, false),
                _ => return Err(cx
                    .err_at(
                        item,
                        format!(
                            "Mixed topology: unsupported XDMF cell type id {id} (cell {})",
                            cells.len()
                        ),
                    )
                    .or_hint(
                        "monofrac meshes are triangles (3 or 6 nodes), lines (2 or 3) and points",
                    )),
            };
            let n = kind.num_nodes();
            if count_given {
                let c = flat.get(i).copied();
                if c != Some(n as i64) {
                    return Err(cx.err_at(
                        item,
                        format!(
                            "Mixed topology: cell {} of type {id} has node count {c:?}, expected {n}",
                            cells.len()
                        ),
                    ));
                }
                i += 1;
            }
            let conn = flat.get(i..i + n).ok_or_else(|| {
                cx.err_at(
                    item,
                    format!("Mixed topology ends inside cell {}", cells.len()),
                )
            })?;
            i += n;
            let conn = conn
                .iter()
                .map(|&v| node(v))
                .collect::<Result<Vec<_>, _>>()?;
            cells.push((kind, conn));
        }
    } else {
        let kind = single_type(ttype, npe_attr).ok_or_else(|| {
            cx.err_at(
                topo,
                format!(
                    "unsupported TopologyType {ttype:?}{}",
                    npe_attr.map(|n| format!(" with {n} nodes per element")).unwrap_or_default()
                ),
            )
            .or_hint("monofrac meshes are Triangle, Triangle_6, Polyline (2 nodes), Edge_3, Polyvertex or Mixed of these")
        })?;
        let n = kind.num_nodes();
        if dims.len() > 2 || dims.get(1).is_some_and(|&c| c != n) || flat.len() % n != 0 {
            return Err(cx.err_at(
                item,
                format!("{ttype} needs Dimensions \"M {n}\", found {dims:?}"),
            ));
        }
        for c in flat.chunks_exact(n) {
            let conn = c.iter().map(|&v| node(v)).collect::<Result<Vec<_>, _>>()?;
            cells.push((kind, conn));
        }
    }
    if let Some(ne) = topo.attribute("NumberOfElements") {
        if ne.trim().parse::<usize>().ok() != Some(cells.len()) {
            return Err(cx.err_at(
                topo,
                format!(
                    "NumberOfElements is {ne} but the data holds {} cells",
                    cells.len()
                ),
            ));
        }
    }
    Ok(cells)
}

#[cfg(test)]
mod tests;
