//! VTK XML `UnstructuredGrid` (`.vtu`) writer for 2D meshes.
//!
//! # Format written
//!
//! ```text
//! <?xml version="1.0"?>
//! <VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt64">
//!   <UnstructuredGrid>
//!     <FieldData>                      (only when a time is given)
//!       <DataArray type="Float64" Name="TimeValue" NumberOfTuples="1" format=..>t</DataArray>
//!     </FieldData>
//!     <Piece NumberOfPoints="N" NumberOfCells="M">
//!       <PointData Scalars=".." Vectors=".." Tensors=".."> DataArray* </PointData>
//!       <CellData ...> DataArray* </CellData>
//!       <Points>  <DataArray type="Float64" NumberOfComponents="3" ..> x y 0 .. </Points>
//!       <Cells>
//!         <DataArray type="Int64" Name="connectivity" ..>
//!         <DataArray type="Int64" Name="offsets" ..>   (end offset of each cell)
//!         <DataArray type="UInt8" Name="types" ..>     (VTK cell type ids)
//!       </Cells>
//!     </Piece>
//!   </UnstructuredGrid>
//! </VTKFile>
//! ```
//!
//! * Points get `z = 0`; [`FieldData::Vector2`] is written with 3 components
//!   (`z = 0`) so ParaView's *Warp By Vector* works directly.
//! * Symmetric 2D tensors are written as full row-major 3x3 tensors
//!   (`NumberOfComponents="9"`: `xx xy 0  xy yy 0  0 0 zz`), which ParaView
//!   recognises as tensors (`zz = 0` for [`FieldData::Tensor2Sym`], given
//!   explicitly with [`FieldData::Tensor2SymZ`], e.g. plane-strain `σzz`).
//! * [`FieldData::Int`] is written as `Int32`.
//!
//! ## Encodings
//!
//! [`Encoding::Base64`] (the default, used by [`write_vtu`]) writes
//! `format="binary"` inline data: for every array, the little-endian raw bytes
//! are prefixed by a `UInt64` byte count (the file says `header_type="UInt64"`)
//! and header + payload are base64-encoded **as one stream**. This is what
//! VTK's own writer does for uncompressed inline data and what
//! `vtkXMLDataParser::ReadUncompressedData` (one `StartReading`, header read,
//! then `Seek(header + offset)` in the same decoded stream) and meshio's
//! reader expect. [`Encoding::Ascii`] writes `format="ascii"` text with
//! shortest round-trip float formatting.
//!
//! ## Cell node ordering (VTK convention)
//!
//! | kind | VTK id | nodes |
//! |---|---|---|
//! | [`CellKind::Vertex`] | 1 | `p` |
//! | [`CellKind::Line`] | 3 | `a b` |
//! | [`CellKind::QuadraticLine`] | 21 | `a b mid(ab)` |
//! | [`CellKind::Triangle`] | 5 | `a b c` (counter-clockwise) |
//! | [`CellKind::QuadraticTriangle`] | 22 | `a b c mid(ab) mid(bc) mid(ca)` |
//!
//! ## Safety of the output
//!
//! Everything is validated before anything touches the disk: field lengths
//! must match the number of points/cells, every float must be finite (a
//! NaN/inf is rejected with an error naming the field and the index), node
//! counts must match the cell kind and node indices must be in range, field
//! names must be non-empty and unique per section. The file is written to a
//! temporary sibling and renamed into place ([`write_atomic`]), so an
//! interrupted run never leaves a truncated `.vtu` behind.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// Errors of all output modules. Every message is one line naming the file.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// An operating-system I/O error while writing `path`.
    #[error("I/O error writing {}: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// The data handed in cannot be written (NaN, length mismatch, ...).
    #[error("invalid output data for {}: {what}", path.display())]
    Invalid { path: PathBuf, what: String },
    /// A plotting failure (no plottable data, backend error, ...).
    #[error("plot error for {}: {what}", path.display())]
    Plot { path: PathBuf, what: String },
}

impl OutputError {
    pub(super) fn invalid(path: &Path, what: impl Into<String>) -> Self {
        OutputError::Invalid {
            path: path.to_path_buf(),
            what: what.into(),
        }
    }
    pub(super) fn io(path: &Path, source: std::io::Error) -> Self {
        OutputError::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}

/// Cell types supported by the writer (2D FEM: bulk triangles, fracture lines).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CellKind {
    /// VTK_VERTEX (1), 1 node.
    Vertex,
    /// VTK_LINE (3), 2 nodes.
    Line,
    /// VTK_QUADRATIC_EDGE (21), 3 nodes: ends, then midpoint.
    QuadraticLine,
    /// VTK_TRIANGLE (5), 3 nodes.
    Triangle,
    /// VTK_QUADRATIC_TRIANGLE (22), 6 nodes: corners, then mid(01), mid(12), mid(20).
    QuadraticTriangle,
}

impl CellKind {
    /// The VTK cell type id.
    pub fn vtk_id(self) -> u8 {
        match self {
            CellKind::Vertex => 1,
            CellKind::Line => 3,
            CellKind::QuadraticLine => 21,
            CellKind::Triangle => 5,
            CellKind::QuadraticTriangle => 22,
        }
    }
    /// Number of nodes a cell of this kind has.
    pub fn num_nodes(self) -> usize {
        match self {
            CellKind::Vertex => 1,
            CellKind::Line => 2,
            CellKind::QuadraticLine => 3,
            CellKind::Triangle => 3,
            CellKind::QuadraticTriangle => 6,
        }
    }
}

/// A 2D mesh: node coordinates and cells (kind + node indices).
#[derive(Debug, Clone, Copy)]
pub struct VtuMesh<'a> {
    pub points: &'a [[f64; 2]],
    pub cells: &'a [(CellKind, Vec<usize>)],
}

/// Values of one field, one entry per point (point data) or per cell (cell data).
#[derive(Debug, Clone, Copy)]
pub enum FieldData<'a> {
    Scalar(&'a [f64]),
    /// Written with 3 components, `z = 0`.
    Vector2(&'a [[f64; 2]]),
    /// `[xx, yy, xy]`, written as a 9-component tensor with `zz = 0`.
    Tensor2Sym(&'a [[f64; 3]]),
    /// `[xx, yy, xy, zz]`, written as a 9-component tensor.
    Tensor2SymZ(&'a [[f64; 4]]),
    /// Written as `Int32` (material ids, flags, ...).
    Int(&'a [i32]),
}

impl FieldData<'_> {
    pub(super) fn len(&self) -> usize {
        match self {
            FieldData::Scalar(v) => v.len(),
            FieldData::Vector2(v) => v.len(),
            FieldData::Tensor2Sym(v) => v.len(),
            FieldData::Tensor2SymZ(v) => v.len(),
            FieldData::Int(v) => v.len(),
        }
    }
    pub(super) fn components(&self) -> usize {
        match self {
            FieldData::Scalar(_) | FieldData::Int(_) => 1,
            FieldData::Vector2(_) => 3,
            FieldData::Tensor2Sym(_) | FieldData::Tensor2SymZ(_) => 9,
        }
    }
    /// Index of the first non-finite value (entry index), if any.
    fn first_non_finite(&self) -> Option<usize> {
        fn find<const N: usize>(v: &[[f64; N]]) -> Option<usize> {
            v.iter().position(|a| a.iter().any(|x| !x.is_finite()))
        }
        match self {
            FieldData::Scalar(v) => v.iter().position(|x| !x.is_finite()),
            FieldData::Vector2(v) => find(v),
            FieldData::Tensor2Sym(v) => find(v),
            FieldData::Tensor2SymZ(v) => find(v),
            FieldData::Int(_) => None,
        }
    }
    /// Flattened float values in VTK component layout (None for `Int`).
    pub(super) fn flat_f64(&self) -> Option<Vec<f64>> {
        Some(match self {
            FieldData::Scalar(v) => v.to_vec(),
            FieldData::Vector2(v) => v.iter().flat_map(|a| [a[0], a[1], 0.0]).collect(),
            FieldData::Tensor2Sym(v) => {
                v.iter().flat_map(|t| sym9(t[0], t[1], t[2], 0.0)).collect()
            }
            FieldData::Tensor2SymZ(v) => v
                .iter()
                .flat_map(|t| sym9(t[0], t[1], t[2], t[3]))
                .collect(),
            FieldData::Int(_) => return None,
        })
    }
}

fn sym9(xx: f64, yy: f64, xy: f64, zz: f64) -> [f64; 9] {
    [xx, xy, 0.0, xy, yy, 0.0, 0.0, 0.0, zz]
}

/// A named field.
#[derive(Debug, Clone, Copy)]
pub struct Field<'a> {
    pub name: &'a str,
    pub data: FieldData<'a>,
}

/// How `DataArray` contents are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Encoding {
    /// `format="ascii"`: human readable, larger.
    Ascii,
    /// `format="binary"`: base64 of (UInt64 byte count + little-endian data).
    #[default]
    Base64,
}

/// Write a `.vtu` file with base64 binary encoding (see module docs).
pub fn write_vtu(
    path: &Path,
    mesh: &VtuMesh,
    point_data: &[Field],
    cell_data: &[Field],
    time: Option<f64>,
) -> Result<(), OutputError> {
    write_vtu_with(path, mesh, point_data, cell_data, time, Encoding::Base64)
}

/// Write a `.vtu` file with the chosen [`Encoding`].
pub fn write_vtu_with(
    path: &Path,
    mesh: &VtuMesh,
    point_data: &[Field],
    cell_data: &[Field],
    time: Option<f64>,
    encoding: Encoding,
) -> Result<(), OutputError> {
    let xml = vtu_string(path, mesh, point_data, cell_data, time, encoding)?;
    write_atomic(path, xml.as_bytes())
}

/// Build the complete `.vtu` document in memory (validating everything first).
/// `path` is only used for error messages.
pub fn vtu_string(
    path: &Path,
    mesh: &VtuMesh,
    point_data: &[Field],
    cell_data: &[Field],
    time: Option<f64>,
    encoding: Encoding,
) -> Result<String, OutputError> {
    validate(path, mesh, point_data, cell_data, time)?;
    let np = mesh.points.len();
    let nc = mesh.cells.len();

    let mut s = String::with_capacity(256 + 40 * (np + nc));
    s.push_str("<?xml version=\"1.0\"?>\n");
    s.push_str(
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" \
         header_type=\"UInt64\">\n",
    );
    s.push_str("  <UnstructuredGrid>\n");
    if let Some(t) = time {
        s.push_str("    <FieldData>\n");
        data_array(
            &mut s,
            "      ",
            "type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\"",
            Values::F64(&[t]),
            encoding,
        );
        s.push_str("    </FieldData>\n");
    }
    let _ = writeln!(
        s,
        "    <Piece NumberOfPoints=\"{np}\" NumberOfCells=\"{nc}\">"
    );
    write_section(&mut s, "PointData", point_data, encoding);
    write_section(&mut s, "CellData", cell_data, encoding);

    s.push_str("      <Points>\n");
    let pts: Vec<f64> = mesh.points.iter().flat_map(|p| [p[0], p[1], 0.0]).collect();
    data_array(
        &mut s,
        "        ",
        "type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\"",
        Values::F64(&pts),
        encoding,
    );
    s.push_str("      </Points>\n");

    s.push_str("      <Cells>\n");
    let mut conn = Vec::with_capacity(nc * 6);
    let mut offsets = Vec::with_capacity(nc);
    let mut types = Vec::with_capacity(nc);
    for (kind, nodes) in mesh.cells {
        conn.extend(nodes.iter().map(|&n| n as i64));
        offsets.push(conn.len() as i64);
        types.push(kind.vtk_id());
    }
    data_array(
        &mut s,
        "        ",
        "type=\"Int64\" Name=\"connectivity\"",
        Values::I64(&conn),
        encoding,
    );
    data_array(
        &mut s,
        "        ",
        "type=\"Int64\" Name=\"offsets\"",
        Values::I64(&offsets),
        encoding,
    );
    data_array(
        &mut s,
        "        ",
        "type=\"UInt8\" Name=\"types\"",
        Values::U8(&types),
        encoding,
    );
    s.push_str("      </Cells>\n");
    s.push_str("    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
    Ok(s)
}

pub(super) fn validate(
    path: &Path,
    mesh: &VtuMesh,
    point_data: &[Field],
    cell_data: &[Field],
    time: Option<f64>,
) -> Result<(), OutputError> {
    if let Some(t) = time {
        if !t.is_finite() {
            return Err(OutputError::invalid(
                path,
                format!("time value is not finite ({t})"),
            ));
        }
    }
    if let Some(i) = mesh
        .points
        .iter()
        .position(|p| !(p[0].is_finite() && p[1].is_finite()))
    {
        return Err(OutputError::invalid(
            path,
            format!(
                "point {i} has a non-finite coordinate ({:?})",
                mesh.points[i]
            ),
        ));
    }
    let np = mesh.points.len();
    for (ci, (kind, nodes)) in mesh.cells.iter().enumerate() {
        if nodes.len() != kind.num_nodes() {
            return Err(OutputError::invalid(
                path,
                format!(
                    "cell {ci} ({kind:?}) has {} nodes, expected {}",
                    nodes.len(),
                    kind.num_nodes()
                ),
            ));
        }
        if let Some(&n) = nodes.iter().find(|&&n| n >= np) {
            return Err(OutputError::invalid(
                path,
                format!("cell {ci} references node {n} but there are only {np} points"),
            ));
        }
    }
    let sections = [
        ("point", point_data, np),
        ("cell", cell_data, mesh.cells.len()),
    ];
    for (what, fields, n) in sections {
        for (k, f) in fields.iter().enumerate() {
            if f.name.trim().is_empty() {
                return Err(OutputError::invalid(
                    path,
                    format!("{what} field #{k} has an empty name"),
                ));
            }
            if fields[..k].iter().any(|g| g.name == f.name) {
                return Err(OutputError::invalid(
                    path,
                    format!("duplicate {what} field name '{}'", f.name),
                ));
            }
            if f.data.len() != n {
                return Err(OutputError::invalid(
                    path,
                    format!(
                        "{what} field '{}' has {} values, expected {n} (one per {what})",
                        f.name,
                        f.data.len()
                    ),
                ));
            }
            if let Some(i) = f.data.first_non_finite() {
                return Err(OutputError::invalid(
                    path,
                    format!(
                        "{what} field '{}' has a non-finite value (NaN/inf) at index {i}",
                        f.name
                    ),
                ));
            }
        }
    }
    Ok(())
}

fn write_section(s: &mut String, tag: &str, fields: &[Field], encoding: Encoding) {
    if fields.is_empty() {
        return;
    }
    // Mark the first scalar / vector / tensor as the active attribute.
    let mut attrs = String::new();
    let first = |pred: fn(&FieldData) -> bool| fields.iter().find(|f| pred(&f.data));
    if let Some(f) = first(|d| matches!(d, FieldData::Scalar(_) | FieldData::Int(_))) {
        let _ = write!(attrs, " Scalars=\"{}\"", xml_escape(f.name));
    }
    if let Some(f) = first(|d| matches!(d, FieldData::Vector2(_))) {
        let _ = write!(attrs, " Vectors=\"{}\"", xml_escape(f.name));
    }
    if let Some(f) = first(|d| matches!(d, FieldData::Tensor2Sym(_) | FieldData::Tensor2SymZ(_))) {
        let _ = write!(attrs, " Tensors=\"{}\"", xml_escape(f.name));
    }
    let _ = writeln!(s, "      <{tag}{attrs}>");
    for f in fields {
        let nc = f.data.components();
        let ty = if matches!(f.data, FieldData::Int(_)) {
            "Int32"
        } else {
            "Float64"
        };
        let head = format!(
            "type=\"{ty}\" Name=\"{}\" NumberOfComponents=\"{nc}\"",
            xml_escape(f.name)
        );
        match (&f.data, f.data.flat_f64()) {
            (FieldData::Int(v), _) => data_array(s, "        ", &head, Values::I32(v), encoding),
            (_, Some(flat)) => data_array(s, "        ", &head, Values::F64(&flat), encoding),
            (_, None) => unreachable!("only Int has no float representation"),
        }
    }
    let _ = writeln!(s, "      </{tag}>");
}

enum Values<'a> {
    F64(&'a [f64]),
    I64(&'a [i64]),
    I32(&'a [i32]),
    U8(&'a [u8]),
}

fn data_array(s: &mut String, indent: &str, head: &str, values: Values, encoding: Encoding) {
    match encoding {
        Encoding::Base64 => {
            let _ = write!(s, "{indent}<DataArray {head} format=\"binary\">");
            let bytes = binary_block(&values);
            s.push_str(&base64_encode(&bytes));
            s.push_str("</DataArray>\n");
        }
        Encoding::Ascii => {
            let _ = writeln!(s, "{indent}<DataArray {head} format=\"ascii\">");
            s.push_str(indent);
            s.push_str("  ");
            // 12 values per line.
            let mut first = true;
            let mut col = 0usize;
            let mut push = |s: &mut String, tok: &str| {
                if col == 12 {
                    s.push('\n');
                    s.push_str(indent);
                    s.push_str("  ");
                    col = 0;
                } else if !first {
                    s.push(' ');
                }
                first = false;
                s.push_str(tok);
                col += 1;
            };
            match values {
                Values::F64(v) => v.iter().for_each(|x| push(s, &fmt_f64(*x))),
                Values::I64(v) => v.iter().for_each(|x| push(s, &x.to_string())),
                Values::I32(v) => v.iter().for_each(|x| push(s, &x.to_string())),
                Values::U8(v) => v.iter().for_each(|x| push(s, &x.to_string())),
            }
            let _ = write!(s, "\n{indent}</DataArray>\n");
        }
    }
}

/// UInt64 little-endian byte count followed by the little-endian payload.
fn binary_block(values: &Values) -> Vec<u8> {
    let payload_len = match values {
        Values::F64(v) => v.len() * 8,
        Values::I64(v) => v.len() * 8,
        Values::I32(v) => v.len() * 4,
        Values::U8(v) => v.len(),
    };
    let mut out = Vec::with_capacity(8 + payload_len);
    out.extend_from_slice(&(payload_len as u64).to_le_bytes());
    match values {
        Values::F64(v) => v
            .iter()
            .for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
        Values::I64(v) => v
            .iter()
            .for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
        Values::I32(v) => v
            .iter()
            .for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
        Values::U8(v) => out.extend_from_slice(v),
    }
    out
}

/// Shortest round-trip text for a finite float; scientific notation outside
/// `[1e-4, 1e15)` so tiny/huge values stay short.
pub(super) fn fmt_f64(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 {
        "0".to_string()
    } else if (1e-4..1e15).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// Escape a string for use inside an XML attribute value.
pub(super) fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\n' => out.push_str("&#10;"),
            '\t' => out.push_str("&#9;"),
            c => out.push(c),
        }
    }
    out
}

/// Standard base64 (RFC 4648 section 4 alphabet, with `=` padding).
pub fn base64_encode(data: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(data.len().div_ceil(3) * 4);
    for chunk in data.chunks(3) {
        let b0 = chunk[0] as u32;
        let b1 = chunk.get(1).copied().unwrap_or(0) as u32;
        let b2 = chunk.get(2).copied().unwrap_or(0) as u32;
        let n = (b0 << 16) | (b1 << 8) | b2;
        out.push(ALPHABET[(n >> 18) as usize & 63] as char);
        out.push(ALPHABET[(n >> 12) as usize & 63] as char);
        out.push(if chunk.len() > 1 {
            ALPHABET[(n >> 6) as usize & 63] as char
        } else {
            '='
        });
        out.push(if chunk.len() > 2 {
            ALPHABET[n as usize & 63] as char
        } else {
            '='
        });
    }
    out
}

/// Write `bytes` to `path` atomically: write a temporary file in the same
/// directory, flush it to disk, then rename it over `path`. On failure the
/// temporary file is removed and `path` is left untouched.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let tmp = temp_sibling(path, None);
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        drop(f);
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        OutputError::io(path, e)
    })
}

/// A hidden temporary path next to `path`: `.<name>.tmp<pid>-<n>[.<ext>]`.
/// `keep_ext` appends an extension (needed when a library infers the format
/// from the file name, like the PNG encoder).
pub(super) fn temp_sibling(path: &Path, keep_ext: Option<&str>) -> PathBuf {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let name = path
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".to_string());
    let mut tmp_name = format!(".{name}.tmp{}-{n}", std::process::id());
    if let Some(ext) = keep_ext {
        tmp_name.push('.');
        tmp_name.push_str(ext);
    }
    path.with_file_name(tmp_name)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmpdir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("mf_output_vtu_{tag}_{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    type Cells = Vec<(CellKind, Vec<usize>)>;

    /// Two quadratic triangles sharing an edge + one quadratic line on that edge.
    ///
    /// ```text
    /// 3 ----- 6 ----- 2
    /// |           /   |
    /// 7     8        5
    /// |   /           |
    /// 0 ----- 4 ----- 1
    /// ```
    fn sample_mesh() -> (Vec<[f64; 2]>, Cells) {
        let pts = vec![
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [0.0, 1.0],
            [1.0, 0.0],
            [2.0, 0.5],
            [1.0, 1.0],
            [0.0, 0.5],
            [1.0, 0.5],
        ];
        let cells = vec![
            (CellKind::QuadraticTriangle, vec![0, 1, 2, 4, 5, 8]),
            (CellKind::QuadraticTriangle, vec![0, 2, 3, 8, 6, 7]),
            (CellKind::QuadraticLine, vec![0, 2, 8]),
        ];
        (pts, cells)
    }

    struct Sample {
        pressure: Vec<f64>,
        disp: Vec<[f64; 2]>,
        stress: Vec<[f64; 3]>,
        mat: Vec<i32>,
        aperture: Vec<f64>,
    }

    fn sample_fields(pts: &[[f64; 2]]) -> Sample {
        Sample {
            pressure: pts
                .iter()
                .map(|p| 1e6 * (1.0 + p[0] + 2.0 * p[1]))
                .collect(),
            disp: pts.iter().map(|p| [1e-3 * p[0], -2e-3 * p[1]]).collect(),
            stress: vec![[-1e6, -2e6, 3e5], [-1.5e6, -2.5e6, 0.0], [0.0, 0.0, 0.0]],
            mat: vec![1, 2, 7],
            aperture: vec![0.0, 0.0, 1.25e-4],
        }
    }

    fn write_sample(path: &Path, enc: Encoding) {
        let (pts, cells) = sample_mesh();
        let f = sample_fields(&pts);
        let mesh = VtuMesh {
            points: &pts,
            cells: &cells,
        };
        write_vtu_with(
            path,
            &mesh,
            &[
                Field {
                    name: "pressure",
                    data: FieldData::Scalar(&f.pressure),
                },
                Field {
                    name: "displacement",
                    data: FieldData::Vector2(&f.disp),
                },
            ],
            &[
                Field {
                    name: "stress",
                    data: FieldData::Tensor2Sym(&f.stress),
                },
                Field {
                    name: "material",
                    data: FieldData::Int(&f.mat),
                },
                Field {
                    name: "aperture",
                    data: FieldData::Scalar(&f.aperture),
                },
            ],
            Some(2.5),
            enc,
        )
        .unwrap();
    }

    #[test]
    fn base64_rfc4648_vectors() {
        let cases = [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ];
        for (inp, exp) in cases {
            assert_eq!(base64_encode(inp.as_bytes()), exp, "input {inp:?}");
        }
        // High bits / all alphabet corners.
        assert_eq!(base64_encode(&[0xff, 0xfe, 0xfd]), "//79");
        assert_eq!(base64_encode(&[0xfb, 0xff]), "+/8=");
        assert_eq!(base64_encode(&[0, 0, 0]), "AAAA");
    }

    #[test]
    fn binary_block_has_uint64_le_header() {
        let b = binary_block(&Values::F64(&[1.0, -2.0]));
        assert_eq!(b.len(), 8 + 16);
        assert_eq!(&b[..8], &16u64.to_le_bytes());
        assert_eq!(&b[8..16], &1.0f64.to_le_bytes());
        let b = binary_block(&Values::U8(&[5, 22]));
        assert_eq!(&b[..8], &2u64.to_le_bytes());
        assert_eq!(&b[8..], &[5, 22]);
    }

    /// Minimal check of the XML skeleton (no XML crate: string structure).
    fn check_structure(xml: &str, enc: Encoding) {
        assert!(xml.starts_with("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\""));
        assert!(xml.contains("header_type=\"UInt64\""));
        assert!(xml.contains("byte_order=\"LittleEndian\""));
        assert!(xml.contains("<Piece NumberOfPoints=\"9\" NumberOfCells=\"3\">"));
        assert!(xml.trim_end().ends_with("</VTKFile>"));
        // Every opening tag has its closing tag, in order.
        let order = [
            "<UnstructuredGrid>",
            "<FieldData>",
            "Name=\"TimeValue\"",
            "</FieldData>",
            "<Piece",
            "<PointData",
            "Name=\"pressure\"",
            "Name=\"displacement\" NumberOfComponents=\"3\"",
            "</PointData>",
            "<CellData",
            "Name=\"stress\" NumberOfComponents=\"9\"",
            "type=\"Int32\" Name=\"material\"",
            "</CellData>",
            "<Points>",
            "</Points>",
            "<Cells>",
            "type=\"Int64\" Name=\"connectivity\"",
            "type=\"Int64\" Name=\"offsets\"",
            "type=\"UInt8\" Name=\"types\"",
            "</Cells>",
            "</Piece>",
            "</UnstructuredGrid>",
        ];
        let mut pos = 0;
        for tok in order {
            let found = xml[pos..]
                .find(tok)
                .unwrap_or_else(|| panic!("missing or out of order: {tok}\n{xml}"));
            pos += found + tok.len();
        }
        assert_eq!(xml.matches("<DataArray").count(), 10);
        assert_eq!(xml.matches("</DataArray>").count(), 10);
        let fmt = match enc {
            Encoding::Ascii => "format=\"ascii\"",
            Encoding::Base64 => "format=\"binary\"",
        };
        assert_eq!(xml.matches(fmt).count(), 10);
    }

    #[test]
    fn xml_structure_base64_and_ascii() {
        let d = tmpdir("structure");
        for enc in [Encoding::Base64, Encoding::Ascii] {
            let p = d.join(format!("s_{enc:?}.vtu"));
            write_sample(&p, enc);
            let xml = std::fs::read_to_string(&p).unwrap();
            check_structure(&xml, enc);
        }
        // ASCII content spot checks.
        let xml = std::fs::read_to_string(d.join("s_Ascii.vtu")).unwrap();
        let conn = xml
            .split("Name=\"connectivity\" format=\"ascii\">")
            .nth(1)
            .unwrap();
        let conn: Vec<&str> = conn
            .split("</DataArray>")
            .next()
            .unwrap()
            .split_whitespace()
            .collect();
        assert_eq!(conn.join(" "), "0 1 2 4 5 8 0 2 3 8 6 7 0 2 8");
        let offs = xml
            .split("Name=\"offsets\" format=\"ascii\">")
            .nth(1)
            .unwrap();
        let offs: Vec<&str> = offs
            .split("</DataArray>")
            .next()
            .unwrap()
            .split_whitespace()
            .collect();
        assert_eq!(offs, ["6", "12", "15"]);
        let types = xml
            .split("Name=\"types\" format=\"ascii\">")
            .nth(1)
            .unwrap();
        let types: Vec<&str> = types
            .split("</DataArray>")
            .next()
            .unwrap()
            .split_whitespace()
            .collect();
        assert_eq!(types, ["22", "22", "21"]);
        // Base64 connectivity decodes to the expected header + Int64 values.
        let xml = std::fs::read_to_string(d.join("s_Base64.vtu")).unwrap();
        let b64 = xml
            .split("Name=\"types\" format=\"binary\">")
            .nth(1)
            .unwrap();
        let b64 = b64.split("</DataArray>").next().unwrap();
        let mut expect = 3u64.to_le_bytes().to_vec();
        expect.extend_from_slice(&[22, 22, 21]);
        assert_eq!(b64, base64_encode(&expect));
        // No temp files left behind.
        let leftovers: Vec<_> = std::fs::read_dir(&d)
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().contains(".tmp"))
            .collect();
        assert!(leftovers.is_empty());
        let _ = std::fs::remove_dir_all(&d);
    }

    fn meshio_available() -> bool {
        std::process::Command::new("python3")
            .args(["-c", "import meshio"])
            .output()
            .map(|o| o.status.success())
            .unwrap_or(false)
    }

    const MESHIO_SNIPPET: &str = r#"
import sys, meshio, numpy as np
m = meshio.read(sys.argv[1])
print("npoints", len(m.points))
print("pointdim", m.points.shape[1])
print("blocks", " ".join(f"{c.type}:{len(c.data)}" for c in m.cells))
print("conn", " ".join(str(int(v)) for c in m.cells for v in c.data.ravel()))
print("pmax", repr(float(np.max(m.point_data["pressure"]))))
print("disp_shape", "x".join(str(s) for s in m.point_data["displacement"].shape))
print("disp_zmax", repr(float(np.max(np.abs(m.point_data["displacement"][:, 2])))))
print("uy_min", repr(float(np.min(m.point_data["displacement"][:, 1]))))
st = m.cell_data["stress"]
print("stress_shape", "x".join(str(s) for s in st[0].shape))
print("sxy0", repr(float(st[0][0].ravel()[1])), repr(float(st[0][0].ravel()[3])))
print("mat", " ".join(str(int(v)) for b in m.cell_data["material"] for v in b.ravel()))
print("mat_dtype", m.cell_data["material"][0].dtype)
print("ap_max", repr(float(max(np.max(b) for b in m.cell_data["aperture"]))))
print("time", repr(float(np.ravel(m.field_data["TimeValue"])[0])))
"#;

    fn run_meshio(path: &Path) -> std::collections::HashMap<String, String> {
        let out = std::process::Command::new("python3")
            .args(["-c", MESHIO_SNIPPET])
            .arg(path)
            .output()
            .expect("python3 runs");
        let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
        assert!(
            out.status.success(),
            "meshio failed on {}:\n{}\n{}",
            path.display(),
            stdout,
            String::from_utf8_lossy(&out.stderr)
        );
        stdout
            .lines()
            .filter_map(|l| l.split_once(' '))
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect()
    }

    #[test]
    fn meshio_round_trip() {
        if !meshio_available() {
            eprintln!("NOTE: python3/meshio not available; skipping meshio round trip");
            return;
        }
        let d = tmpdir("meshio");
        for enc in [Encoding::Base64, Encoding::Ascii] {
            let p = d.join(format!("rt_{enc:?}.vtu"));
            write_sample(&p, enc);
            let r = run_meshio(&p);
            let ctx = format!("{enc:?}: {r:?}");
            assert_eq!(r["npoints"], "9", "{ctx}");
            assert_eq!(r["pointdim"], "3", "{ctx}");
            assert_eq!(r["blocks"], "triangle6:2 line3:1", "{ctx}");
            assert_eq!(r["conn"], "0 1 2 4 5 8 0 2 3 8 6 7 0 2 8", "{ctx}");
            // pressure max at (2, 1): 1e6 * (1 + 2 + 2) = 5e6, bit-exact.
            assert_eq!(r["pmax"], "5000000.0", "{ctx}");
            assert_eq!(r["disp_shape"], "9x3", "{ctx}");
            assert_eq!(r["disp_zmax"], "0.0", "{ctx}");
            assert_eq!(r["uy_min"], "-0.002", "{ctx}");
            assert_eq!(r["stress_shape"], "2x9", "{ctx}");
            assert_eq!(r["sxy0"], "300000.0 300000.0", "{ctx}");
            assert_eq!(r["mat"], "1 2 7", "{ctx}");
            assert_eq!(r["mat_dtype"], "int32", "{ctx}");
            assert_eq!(r["ap_max"], "0.000125", "{ctx}");
            assert_eq!(r["time"], "2.5", "{ctx}");
        }
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn rejects_nan_and_names_field() {
        let d = tmpdir("nan");
        let p = d.join("nan.vtu");
        let (pts, cells) = sample_mesh();
        let mesh = VtuMesh {
            points: &pts,
            cells: &cells,
        };
        let mut pr = vec![1.0; pts.len()];
        pr[4] = f64::NAN;
        let err = write_vtu(
            &p,
            &mesh,
            &[Field {
                name: "pore_pressure",
                data: FieldData::Scalar(&pr),
            }],
            &[],
            None,
        )
        .unwrap_err();
        let msg = err.to_string();
        assert!(matches!(err, OutputError::Invalid { .. }), "{msg}");
        assert!(
            msg.contains("pore_pressure") && msg.contains("index 4"),
            "{msg}"
        );
        assert!(msg.contains("nan.vtu"), "{msg}");
        assert!(!msg.contains('\n'));
        assert!(!p.exists(), "nothing must be written on error");

        let st = vec![[0.0, f64::INFINITY, 0.0]; 3];
        let msg = write_vtu(
            &p,
            &mesh,
            &[],
            &[Field {
                name: "sigma",
                data: FieldData::Tensor2Sym(&st),
            }],
            None,
        )
        .unwrap_err()
        .to_string();
        assert!(msg.contains("sigma") && msg.contains("index 0"), "{msg}");

        let mut bad_pts = pts.clone();
        bad_pts[2][1] = f64::NAN;
        let bad = VtuMesh {
            points: &bad_pts,
            cells: &cells,
        };
        let msg = write_vtu(&p, &bad, &[], &[], None).unwrap_err().to_string();
        assert!(msg.contains("point 2"), "{msg}");

        let msg = write_vtu(&p, &mesh, &[], &[], Some(f64::NAN))
            .unwrap_err()
            .to_string();
        assert!(msg.contains("time"), "{msg}");
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn rejects_length_mismatch_bad_cells_and_names() {
        let p = Path::new("/nonexistent/never_written.vtu");
        let (pts, cells) = sample_mesh();
        let mesh = VtuMesh {
            points: &pts,
            cells: &cells,
        };
        let short = vec![0.0; pts.len() - 1];
        let msg = write_vtu(
            p,
            &mesh,
            &[Field {
                name: "pressure",
                data: FieldData::Scalar(&short),
            }],
            &[],
            None,
        )
        .unwrap_err()
        .to_string();
        assert!(
            msg.contains("pressure") && msg.contains("8 values, expected 9"),
            "{msg}"
        );

        let v = vec![[0.0; 2]; 9]; // 9 values for 3 cells
        let msg = write_vtu(
            p,
            &mesh,
            &[],
            &[Field {
                name: "jump",
                data: FieldData::Vector2(&v),
            }],
            None,
        )
        .unwrap_err()
        .to_string();
        assert!(msg.contains("cell field 'jump'"), "{msg}");

        let bad_cells = vec![(CellKind::Triangle, vec![0, 1, 99])];
        let bad = VtuMesh {
            points: &pts,
            cells: &bad_cells,
        };
        let msg = write_vtu(p, &bad, &[], &[], None).unwrap_err().to_string();
        assert!(msg.contains("node 99"), "{msg}");

        let bad_cells = vec![(CellKind::QuadraticLine, vec![0, 1])];
        let bad = VtuMesh {
            points: &pts,
            cells: &bad_cells,
        };
        let msg = write_vtu(p, &bad, &[], &[], None).unwrap_err().to_string();
        assert!(msg.contains("2 nodes, expected 3"), "{msg}");

        let z = vec![0.0; 9];
        let dup = [
            Field {
                name: "a",
                data: FieldData::Scalar(&z),
            },
            Field {
                name: "a",
                data: FieldData::Scalar(&z),
            },
        ];
        let msg = write_vtu(p, &mesh, &dup, &[], None)
            .unwrap_err()
            .to_string();
        assert!(msg.contains("duplicate"), "{msg}");
    }

    #[test]
    fn io_error_names_file_and_keeps_old_file() {
        let d = tmpdir("io");
        let (pts, cells) = sample_mesh();
        let mesh = VtuMesh {
            points: &pts,
            cells: &cells,
        };
        let missing = d.join("no_such_dir").join("x.vtu");
        let err = write_vtu(&missing, &mesh, &[], &[], None).unwrap_err();
        assert!(matches!(err, OutputError::Io { .. }));
        assert!(err.to_string().contains("x.vtu"));

        // Overwriting replaces the old content in one step.
        let p = d.join("over.vtu");
        std::fs::write(&p, "old").unwrap();
        write_vtu(&p, &mesh, &[], &[], Some(0.0)).unwrap();
        assert!(std::fs::read_to_string(&p).unwrap().contains("<VTKFile"));
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn tensor_layout_and_xml_escape() {
        assert_eq!(
            sym9(1.0, 2.0, 3.0, 4.0),
            [1.0, 3.0, 0.0, 3.0, 2.0, 0.0, 0.0, 0.0, 4.0]
        );
        assert_eq!(xml_escape("a<b&\"c\""), "a&lt;b&amp;&quot;c&quot;");
        assert_eq!(fmt_f64(1e-300), "1e-300");
        assert_eq!(fmt_f64(0.25), "0.25");
        assert_eq!(fmt_f64(-3.0), "-3");
        assert_eq!(fmt_f64(0.0), "0");
        assert_eq!("1e-300".parse::<f64>().unwrap(), 1e-300);
    }
}
