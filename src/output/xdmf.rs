//! XDMF 3 + HDF5 time series writer (cargo feature `hdf5`).
//!
//! # Files written
//!
//! One `NAME.xdmf` (small XML, rewritten after every output time) and one `NAME.h5` (the data)
//! side by side. The XML holds one *temporal collection* per part (`bulk`, and `fracture` when
//! the scene has interface elements); each output time is one `Uniform` grid of every collection
//! whose `Topology`/`Geometry` point at the mesh datasets, written once, and whose `Attribute`s
//! point at that time's field datasets:
//!
//! ```text
//! <Xdmf Version="3.0">
//!   <Domain>
//!     <Grid Name="fracture" GridType="Collection" CollectionType="Temporal">   (if any)
//!       <Grid Name="fracture_0000" GridType="Uniform"> ... </Grid> ...
//!     </Grid>
//!     <Grid Name="bulk" GridType="Collection" CollectionType="Temporal">       (always last)
//!       <Grid Name="bulk_0000" GridType="Uniform">
//!         <Time Value="0"/>
//!         <Topology TopologyType="Triangle_6" NumberOfElements="M" NodesPerElement="6">
//!           <DataItem DataType="Int" Precision="8" Dimensions="M 6" Format="HDF">fields.h5:/bulk/mesh0/topology</DataItem>
//!         </Topology>
//!         <Geometry GeometryType="XYZ">
//!           <DataItem DataType="Float" Precision="8" Dimensions="N 3" Format="HDF">fields.h5:/bulk/mesh0/geometry</DataItem>
//!         </Geometry>
//!         <Attribute Name="displacement" AttributeType="Vector" Center="Node">
//!           <DataItem DataType="Float" Precision="8" Dimensions="N 3" Format="HDF">fields.h5:/bulk/step0000/displacement</DataItem>
//!         </Attribute>
//!         ...
//!       </Grid>
//!     </Grid>
//!   </Domain>
//! </Xdmf>
//! ```
//!
//! HDF5 layout: `/PART/meshK/{geometry,topology}` (K = 0, and a new K only if a part's mesh ever
//! changes) and `/PART/stepNNNN/FIELD`. Field values and components are those of the VTU writer
//! ([`super::vtu`]): points and vectors get `z = 0` (3 components), symmetric tensors are full
//! row-major 3x3 (`AttributeType="Tensor"`, 9 components), integer fields are 32-bit ints.
//!
//! Node order of the cells is VTK's, which is also XDMF's: `Triangle_6` is corners then
//! mid(01), mid(12), mid(20); `Edge_3` is ends then middle. Parts whose cells are of more than one
//! kind get a `Mixed` topology (XDMF type id before each cell, plus the node count for
//! `Polyvertex`/`Polyline`).
//!
//! The bulk collection is the last grid of the domain because `meshio.xdmf.TimeSeriesReader`
//! reads the last temporal collection it finds; ParaView (`Xdmf3ReaderT`) shows both parts as a
//! multiblock dataset.
//!
//! # Safety of the output
//!
//! Every step is validated like a VTU file (finite values, lengths, node indices) before anything
//! is written. The `.h5` is opened, written and closed at every output time, so between outputs
//! it is a complete HDF5 file (and not locked), and the `.xdmf` is rewritten atomically (temp
//! file + rename) afterwards: a run that stops mid-way leaves a readable series of the times
//! written so far.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use hdf5_metno as h5;

use super::vtu::{fmt_f64, validate, write_atomic, xml_escape, CellKind, Field, FieldData};
use super::vtu::{OutputError, VtuMesh};

/// One part (grid) of an output time: a name (`bulk`, `fracture`), its mesh and its fields.
#[derive(Debug, Clone, Copy)]
pub struct Part<'a> {
    pub name: &'a str,
    pub mesh: VtuMesh<'a>,
    pub point_data: &'a [Field<'a>],
    pub cell_data: &'a [Field<'a>],
}

/// XDMF topology name and XDMF topology id of a cell kind.
fn xdmf_type(kind: CellKind) -> (&'static str, u8) {
    match kind {
        CellKind::Vertex => ("Polyvertex", 0x1),
        CellKind::Line => ("Polyline", 0x2),
        CellKind::QuadraticLine => ("Edge_3", 0x22),
        CellKind::Triangle => ("Triangle", 0x4),
        CellKind::QuadraticTriangle => ("Triangle_6", 0x24),
    }
}

/// What the XML needs to know about one data item.
#[derive(Debug, Clone)]
struct Item {
    /// `Float` or `Int`.
    data_type: &'static str,
    precision: u8,
    dims: Vec<usize>,
    /// Path inside the `.h5`.
    h5path: String,
}

#[derive(Debug, Clone)]
struct AttrEntry {
    name: String,
    /// `Scalar`, `Vector`, `Tensor`.
    attr_type: &'static str,
    /// `Node` or `Cell`.
    center: &'static str,
    item: Item,
}

#[derive(Debug, Clone)]
struct MeshEntry {
    /// `Triangle`, `Triangle_6`, `Mixed`, ...
    topology_type: &'static str,
    nodes_per_element: Option<usize>,
    num_elements: usize,
    topology: Item,
    geometry: Item,
}

#[derive(Debug, Clone)]
struct StepEntry {
    index: usize,
    time: f64,
    mesh: usize,
    attrs: Vec<AttrEntry>,
}

/// Points and cells of a part, as last written.
type MeshCopy = (Vec<[f64; 2]>, Vec<(CellKind, Vec<usize>)>);

#[derive(Debug, Clone)]
struct PartSeries {
    name: String,
    /// The last mesh written (points, cells), to write a new one only when it changes.
    last: Option<MeshCopy>,
    meshes: Vec<MeshEntry>,
    steps: Vec<StepEntry>,
}

/// Incrementally written XDMF + HDF5 time series (see the module docs).
#[derive(Debug)]
pub struct XdmfWriter {
    xdmf: PathBuf,
    h5: PathBuf,
    /// File name of the `.h5` as written in the XML (relative to the `.xdmf`).
    h5_name: String,
    parts: Vec<PartSeries>,
    count: usize,
}

fn h5err(path: &Path, what: impl std::fmt::Display, e: h5::Error) -> OutputError {
    OutputError::invalid(path, format!("HDF5 error ({what}): {e}"))
}

impl XdmfWriter {
    /// Starts the series `xdmf` (its data goes to the same path with extension `.h5`): creates
    /// (truncates) the `.h5` and removes a stale `.xdmf` of an earlier run. The `.xdmf` itself is
    /// written by the first [`write_step`](Self::write_step).
    pub fn new(xdmf: impl AsRef<Path>) -> Result<XdmfWriter, OutputError> {
        let xdmf = xdmf.as_ref().to_path_buf();
        let h5 = xdmf.with_extension("h5");
        let h5_name = h5
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .ok_or_else(|| OutputError::invalid(&xdmf, "no file name"))?;
        if h5_name.contains(':') {
            return Err(OutputError::invalid(
                &h5,
                "the HDF5 file name must not contain ':' (XDMF separates file and dataset by it)",
            ));
        }
        match std::fs::remove_file(&xdmf) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(OutputError::io(&xdmf, e)),
        }
        let f = h5::File::create(&h5).map_err(|e| h5err(&h5, "creating the file", e))?;
        f.close().map_err(|e| h5err(&h5, "closing", e))?;
        Ok(XdmfWriter {
            xdmf,
            h5,
            h5_name,
            parts: Vec::new(),
            count: 0,
        })
    }

    /// The `.xdmf` path.
    pub fn path(&self) -> &Path {
        &self.xdmf
    }

    /// The `.h5` path.
    pub fn h5_path(&self) -> &Path {
        &self.h5
    }

    /// Number of output times written.
    pub fn len(&self) -> usize {
        self.count
    }

    /// True before the first output time.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// Writes one output time: every part's fields (and its mesh, the first time or when it
    /// changed) into the `.h5`, then rewrites the `.xdmf`. Parts are kept in the order they
    /// first appear, except that `bulk` is always written last (see the module docs).
    pub fn write_step(&mut self, time: f64, parts: &[Part]) -> Result<(), OutputError> {
        if !time.is_finite() {
            return Err(OutputError::invalid(
                &self.xdmf,
                format!("time value is not finite ({time})"),
            ));
        }
        for (k, p) in parts.iter().enumerate() {
            if p.name.is_empty()
                || !p
                    .name
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_')
            {
                return Err(OutputError::invalid(
                    &self.xdmf,
                    format!("part name {:?} must be non-empty [A-Za-z0-9_]", p.name),
                ));
            }
            if parts[..k].iter().any(|q| q.name == p.name) {
                return Err(OutputError::invalid(
                    &self.xdmf,
                    format!("duplicate part name {:?}", p.name),
                ));
            }
            validate(&self.xdmf, &p.mesh, p.point_data, p.cell_data, Some(time))?;
        }
        let file = h5::File::append(&self.h5).map_err(|e| h5err(&self.h5, "opening", e))?;
        let index = self.count;
        // Updated on a copy, kept only once everything is written.
        let mut series_all = self.parts.clone();
        for p in parts {
            let pi = match series_all.iter().position(|s| s.name == p.name) {
                Some(i) => i,
                None => {
                    series_all.push(PartSeries {
                        name: p.name.to_string(),
                        last: None,
                        meshes: Vec::new(),
                        steps: Vec::new(),
                    });
                    series_all.len() - 1
                }
            };
            let h5path = self.h5.clone();
            let series = &mut series_all[pi];
            let same = series
                .last
                .as_ref()
                .is_some_and(|(pts, cells)| pts == p.mesh.points && cells == p.mesh.cells);
            if !same {
                let k = series.meshes.len();
                let entry = write_mesh(&file, &h5path, &format!("/{}/mesh{k}", p.name), &p.mesh)?;
                series.meshes.push(entry);
                series.last = Some((p.mesh.points.to_vec(), p.mesh.cells.to_vec()));
            }
            let group = format!("/{}/step{index:04}", p.name);
            let mut attrs = Vec::new();
            for (center, fields) in [("Node", p.point_data), ("Cell", p.cell_data)] {
                for f in fields {
                    attrs.push(write_field(&file, &h5path, &group, center, f)?);
                }
            }
            series.steps.push(StepEntry {
                index,
                time,
                mesh: series.meshes.len() - 1,
                attrs,
            });
        }
        file.flush().map_err(|e| h5err(&self.h5, "flushing", e))?;
        file.close().map_err(|e| h5err(&self.h5, "closing", e))?;
        self.parts = series_all;
        self.count += 1;
        let xml = self.xml();
        write_atomic(&self.xdmf, xml.as_bytes())
    }

    /// The complete XML document for the steps written so far.
    fn xml(&self) -> String {
        let mut s = String::new();
        s.push_str("<?xml version=\"1.0\"?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n");
        let order = self
            .parts
            .iter()
            .filter(|p| p.name != "bulk")
            .chain(self.parts.iter().filter(|p| p.name == "bulk"));
        for p in order {
            let _ = writeln!(
                s,
                "    <Grid Name=\"{}\" GridType=\"Collection\" CollectionType=\"Temporal\">",
                p.name
            );
            for st in &p.steps {
                let m = &p.meshes[st.mesh];
                let _ = writeln!(
                    s,
                    "      <Grid Name=\"{}_{:04}\" GridType=\"Uniform\">",
                    p.name, st.index
                );
                let _ = writeln!(s, "        <Time Value=\"{}\"/>", fmt_f64(st.time));
                let npe = m
                    .nodes_per_element
                    .map(|n| format!(" NodesPerElement=\"{n}\""))
                    .unwrap_or_default();
                let _ = writeln!(
                    s,
                    "        <Topology TopologyType=\"{}\" NumberOfElements=\"{}\"{npe}>",
                    m.topology_type, m.num_elements
                );
                self.item(&mut s, &m.topology);
                s.push_str("        </Topology>\n");
                s.push_str("        <Geometry GeometryType=\"XYZ\">\n");
                self.item(&mut s, &m.geometry);
                s.push_str("        </Geometry>\n");
                for a in &st.attrs {
                    let _ = writeln!(
                        s,
                        "        <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"{}\">",
                        xml_escape(&a.name),
                        a.attr_type,
                        a.center
                    );
                    self.item(&mut s, &a.item);
                    s.push_str("        </Attribute>\n");
                }
                s.push_str("      </Grid>\n");
            }
            s.push_str("    </Grid>\n");
        }
        s.push_str("  </Domain>\n</Xdmf>\n");
        s
    }

    fn item(&self, s: &mut String, it: &Item) {
        let dims: Vec<String> = it.dims.iter().map(|d| d.to_string()).collect();
        let _ = writeln!(
            s,
            "          <DataItem DataType=\"{}\" Precision=\"{}\" Dimensions=\"{}\" Format=\"HDF\">{}:{}</DataItem>",
            it.data_type,
            it.precision,
            dims.join(" "),
            xml_escape(&self.h5_name),
            xml_escape(&it.h5path)
        );
    }
}

/// Creates the groups of `path` (`/a/b/name`) that do not exist yet and returns the parent
/// group of the last component and that component.
fn parent_group(
    file: &h5::File,
    h5: &Path,
    path: &str,
) -> Result<(h5::Group, String), OutputError> {
    let mut parts: Vec<&str> = path.split('/').filter(|s| !s.is_empty()).collect();
    let last = parts
        .pop()
        .ok_or_else(|| OutputError::invalid(h5, format!("empty dataset path {path:?}")))?;
    let mut g: h5::Group = file.group("/").map_err(|e| h5err(h5, "opening /", e))?;
    for name in parts {
        g = if g.link_exists(name) {
            g.group(name)
                .map_err(|e| h5err(h5, format!("opening group {name}"), e))?
        } else {
            g.create_group(name)
                .map_err(|e| h5err(h5, format!("creating group {name}"), e))?
        };
    }
    Ok((g, last.to_string()))
}

fn write_f64(
    file: &h5::File,
    h5: &Path,
    path: &str,
    data: &[f64],
    cols: usize,
) -> Result<Item, OutputError> {
    write_data(file, h5, path, data, cols, "Float")
}

fn write_int<T: h5::H5Type + Copy>(
    file: &h5::File,
    h5: &Path,
    path: &str,
    data: &[T],
    cols: usize,
) -> Result<Item, OutputError> {
    write_data(file, h5, path, data, cols, "Int")
}

/// One dataset of `cols` columns (a vector when `cols == 1`), described for the XML.
fn write_data<T: h5::H5Type + Copy>(
    file: &h5::File,
    h5: &Path,
    path: &str,
    data: &[T],
    cols: usize,
    data_type: &'static str,
) -> Result<Item, OutputError> {
    let (g, name) = parent_group(file, h5, path)?;
    let rows = data.len().checked_div(cols).unwrap_or(0);
    let res = if cols == 1 {
        g.new_dataset_builder()
            .with_data(data)
            .create(name.as_str())
    } else {
        let view = ndarray::ArrayView2::from_shape((rows, cols), data)
            .map_err(|e| OutputError::invalid(h5, format!("{path}: {e}")))?;
        g.new_dataset_builder()
            .with_data(view)
            .create(name.as_str())
    };
    res.map_err(|e| h5err(h5, format!("writing {path}"), e))?;
    Ok(Item {
        data_type,
        precision: std::mem::size_of::<T>() as u8,
        dims: if cols == 1 {
            vec![rows]
        } else {
            vec![rows, cols]
        },
        h5path: path.to_string(),
    })
}

fn write_mesh(
    file: &h5::File,
    h5: &Path,
    group: &str,
    mesh: &VtuMesh,
) -> Result<MeshEntry, OutputError> {
    let pts: Vec<f64> = mesh.points.iter().flat_map(|p| [p[0], p[1], 0.0]).collect();
    let geometry = write_f64(file, h5, &format!("{group}/geometry"), &pts, 3)?;
    let first = mesh.cells.first().map(|c| c.0);
    let uniform = first.filter(|k| mesh.cells.iter().all(|c| c.0 == *k));
    let (topology_type, npe, topology) = match uniform {
        Some(kind) => {
            let n = kind.num_nodes();
            let conn: Vec<i64> = mesh
                .cells
                .iter()
                .flat_map(|c| c.1.iter().map(|&v| v as i64))
                .collect();
            let it = write_int(file, h5, &format!("{group}/topology"), &conn, n)?;
            (xdmf_type(kind).0, Some(n), it)
        }
        None => {
            let mut flat: Vec<i64> = Vec::new();
            for (kind, nodes) in mesh.cells {
                flat.push(i64::from(xdmf_type(*kind).1));
                if matches!(kind, CellKind::Vertex | CellKind::Line) {
                    flat.push(nodes.len() as i64);
                }
                flat.extend(nodes.iter().map(|&v| v as i64));
            }
            let it = write_int(file, h5, &format!("{group}/topology"), &flat, 1)?;
            ("Mixed", None, it)
        }
    };
    Ok(MeshEntry {
        topology_type,
        nodes_per_element: npe,
        num_elements: mesh.cells.len(),
        topology,
        geometry,
    })
}

fn write_field(
    file: &h5::File,
    h5: &Path,
    group: &str,
    center: &'static str,
    f: &Field,
) -> Result<AttrEntry, OutputError> {
    let path = format!("{group}/{}", f.name.replace('/', "_"));
    let nc = f.data.components();
    let item = match (&f.data, f.data.flat_f64()) {
        (FieldData::Int(v), _) => write_int(file, h5, &path, v, 1)?,
        (_, Some(flat)) => write_f64(file, h5, &path, &flat, nc)?,
        (_, None) => {
            return Err(OutputError::invalid(
                h5,
                format!("field '{}' has no float representation", f.name),
            ))
        }
    };
    let attr_type = match nc {
        1 => "Scalar",
        3 => "Vector",
        _ => "Tensor",
    };
    Ok(AttrEntry {
        name: f.name.to_string(),
        attr_type,
        center,
        item,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmpdir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("monofrac-xdmf-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn sample() -> MeshCopy {
        let pts = crate::fem::TRI_REF_NODES.to_vec();
        let cells = vec![(CellKind::QuadraticTriangle, vec![0, 1, 2, 3, 4, 5])];
        (pts, cells)
    }

    #[test]
    fn writes_a_valid_series_after_every_step() {
        let d = tmpdir("series");
        let (pts, cells) = sample();
        let lines_pts = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [2.0, 0.0]];
        let lines = vec![(CellKind::Line, vec![0, 1]), (CellKind::Line, vec![2, 3])];
        let mut w = XdmfWriter::new(d.join("fields.xdmf")).unwrap();
        assert!(!d.join("fields.xdmf").exists());
        assert!(d.join("fields.h5").exists());
        for step in 0..3 {
            let t = 0.5 * step as f64;
            let disp: Vec<[f64; 2]> = pts.iter().map(|p| [t * p[0], -t * p[1]]).collect();
            let stress = vec![[1.0 + t, 2.0, 3.0]];
            let region = vec![7];
            let ap = vec![t; 4];
            let pf = [Field {
                name: "displacement",
                data: FieldData::Vector2(&disp),
            }];
            let cf = [
                Field {
                    name: "stress",
                    data: FieldData::Tensor2Sym(&stress),
                },
                Field {
                    name: "region",
                    data: FieldData::Int(&region),
                },
            ];
            let fp = [Field {
                name: "aperture",
                data: FieldData::Scalar(&ap),
            }];
            let parts = [
                Part {
                    name: "bulk",
                    mesh: VtuMesh {
                        points: &pts,
                        cells: &cells,
                    },
                    point_data: &pf,
                    cell_data: &cf,
                },
                Part {
                    name: "fracture",
                    mesh: VtuMesh {
                        points: &lines_pts,
                        cells: &lines,
                    },
                    point_data: &fp,
                    cell_data: &[],
                },
            ];
            w.write_step(t, &parts).unwrap();
            let xml = std::fs::read_to_string(d.join("fields.xdmf")).unwrap();
            assert!(xml.ends_with("</Xdmf>\n"));
            assert_eq!(xml.matches("<Time ").count(), 2 * (step + 1));
            // the mesh is written once: every step references mesh0
            assert!(!xml.contains("mesh1"));
            let doc = roxmltree::Document::parse(&xml).unwrap();
            let colls: Vec<_> = doc
                .descendants()
                .filter(|n| n.attribute("CollectionType") == Some("Temporal"))
                .collect();
            assert_eq!(colls.len(), 2);
            // bulk last (meshio reads the last temporal collection)
            assert_eq!(colls[1].attribute("Name"), Some("bulk"));
            assert!(xml.contains(
                "TopologyType=\"Triangle_6\" NumberOfElements=\"1\" NodesPerElement=\"6\""
            ));
            assert!(xml.contains(
                "TopologyType=\"Polyline\" NumberOfElements=\"2\" NodesPerElement=\"2\""
            ));
        }
        assert_eq!(w.len(), 3);
        let f = h5::File::open(d.join("fields.h5")).unwrap();
        let topo = f.dataset("/bulk/mesh0/topology").unwrap();
        assert_eq!(topo.shape(), vec![1, 6]);
        assert_eq!(topo.read_raw::<i64>().unwrap(), vec![0, 1, 2, 3, 4, 5]);
        let geo = f
            .dataset("/bulk/mesh0/geometry")
            .unwrap()
            .read_raw::<f64>()
            .unwrap();
        assert_eq!(geo.len(), 18);
        assert_eq!(&geo[3..6], &[1.0, 0.0, 0.0]);
        let u = f
            .dataset("/bulk/step0002/displacement")
            .unwrap()
            .read_2d::<f64>()
            .unwrap();
        assert_eq!(u.shape(), &[6, 3]);
        assert_eq!(u[[1, 0]], 1.0);
        assert_eq!(u[[2, 1]], -1.0);
        let s = f
            .dataset("/bulk/step0001/stress")
            .unwrap()
            .read_raw::<f64>()
            .unwrap();
        assert_eq!(s, vec![1.5, 3.0, 0.0, 3.0, 2.0, 0.0, 0.0, 0.0, 0.0]);
        let r = f
            .dataset("/bulk/step0000/region")
            .unwrap()
            .read_raw::<i32>()
            .unwrap();
        assert_eq!(r, vec![7]);
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn changed_mesh_gets_a_new_mesh_group_and_mixed_topology() {
        let d = tmpdir("mixed");
        let pts = vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        let tri = vec![(CellKind::Triangle, vec![0, 1, 2])];
        let mixed = vec![
            (CellKind::Triangle, vec![0, 1, 2]),
            (CellKind::Line, vec![0, 1]),
            (CellKind::Vertex, vec![2]),
        ];
        let mut w = XdmfWriter::new(d.join("f.xdmf")).unwrap();
        for cells in [&tri, &tri, &mixed] {
            let part = Part {
                name: "bulk",
                mesh: VtuMesh {
                    points: &pts,
                    cells,
                },
                point_data: &[],
                cell_data: &[],
            };
            w.write_step(w.len() as f64, &[part]).unwrap();
        }
        let xml = std::fs::read_to_string(d.join("f.xdmf")).unwrap();
        assert_eq!(xml.matches("f.h5:/bulk/mesh0/topology").count(), 2);
        assert_eq!(xml.matches("f.h5:/bulk/mesh1/topology").count(), 1);
        assert!(xml.contains("TopologyType=\"Mixed\" NumberOfElements=\"3\">"));
        let f = h5::File::open(d.join("f.h5")).unwrap();
        let flat = f
            .dataset("/bulk/mesh1/topology")
            .unwrap()
            .read_raw::<i64>()
            .unwrap();
        assert_eq!(flat, vec![4, 0, 1, 2, 2, 2, 0, 1, 1, 1, 2]);
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn bad_data_is_an_error_and_leaves_the_series_as_it_was() {
        let d = tmpdir("bad");
        let pts = vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        let tri = vec![(CellKind::Triangle, vec![0, 1, 2])];
        let good = vec![1.0, 2.0, 3.0];
        let bad = vec![1.0, f64::NAN, 3.0];
        let mut w = XdmfWriter::new(d.join("f.xdmf")).unwrap();
        let step = |w: &mut XdmfWriter, v: &[f64], name: &str| {
            let pf = [Field {
                name: "p",
                data: FieldData::Scalar(v),
            }];
            w.write_step(
                0.0,
                &[Part {
                    name,
                    mesh: VtuMesh {
                        points: &pts,
                        cells: &tri,
                    },
                    point_data: &pf,
                    cell_data: &[],
                }],
            )
        };
        step(&mut w, &good, "bulk").unwrap();
        let before = std::fs::read_to_string(d.join("f.xdmf")).unwrap();
        let e = step(&mut w, &bad, "bulk").unwrap_err().to_string();
        assert!(e.contains("'p'") && e.contains("non-finite"), "{e}");
        assert!(e.contains("f.xdmf"), "{e}");
        let e = step(&mut w, &good, "bad name").unwrap_err().to_string();
        assert!(e.contains("part name"), "{e}");
        assert_eq!(std::fs::read_to_string(d.join("f.xdmf")).unwrap(), before);
        assert_eq!(w.len(), 1);
        // an unwritable place is an error naming the file
        let e = XdmfWriter::new(d.join("no/such/dir/f.xdmf"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("f.h5"), "{e}");
        let _ = std::fs::remove_dir_all(&d);
    }
}
