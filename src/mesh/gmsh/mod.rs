//! Reader for Gmsh `.msh` meshes of 2D models (monofrac).
//!
//! # Supported formats
//!
//! | `$MeshFormat` | file type | status |
//! | --- | --- | --- |
//! | `2.2 0 8` | MSH 2.2 ASCII | read |
//! | `2.2 1 8` | MSH 2.2 binary | rejected ("re-save as 4.1 or 2.2 ascii") |
//! | `4.1 0 8` | MSH 4.1 ASCII | read |
//! | `4.1 1 8` | MSH 4.1 binary (little or big endian, `size_t` of 4 or 8 bytes) | read |
//! | `4.0 ...` | MSH 4.0 | rejected, with a hint to re-save as 4.1 |
//! | anything else | | rejected, naming the version |
//!
//! Sections read: `$MeshFormat`, `$PhysicalNames`, `$Nodes`, `$Elements` and,
//! in 4.1, `$Entities` (elements take their physical tags from their entity).
//! Every other section (`$Periodic`, `$NodeData`, `$PartitionedEntities`,
//! `$GhostElements`, `$Comments`, ...) is skipped by scanning to its `$End...`
//! line; in binary files that is a byte search for `$EndXxx` at a line start.
//!
//! Element types: points (15), 2- and 3-node lines (1, 8), 3- and 6-node
//! triangles (2, 9). Any other element type is an error. Node coordinates keep
//! `x` and `y`; `z` is dropped. Elements refer to nodes by 0-based index into
//! [`RawMesh::nodes`], not by Gmsh tag; node tags may be sparse.
//!
//! In MSH 2.2 an element that belongs to several physical groups is written
//! once per group; identical copies (same type, same elementary entity, same
//! node list) are merged into one [`RawElement`] carrying all physical tags,
//! so the three formats of one mesh give the same [`RawMesh`].
//!
//! # Error policy
//!
//! Malformed input never panics: every problem is a [`MeshError`] naming the
//! file, the 1-based line (ASCII files) or the byte offset (binary files), a
//! one-line message and, where a likely fix is known, a hint. Counts read
//! from the file never size an allocation beyond what the remaining bytes
//! could hold, every loop consumes input, and all arithmetic on input values
//! is checked. Errors that concern the whole file (empty file, missing
//! `$Nodes` / `$Elements`, an unreadable file) carry [`Location::None`].
//! The `$MeshFormat` version line is located by line number even in a binary
//! file; binary mode (byte offsets) starts with the endianness check after it.
//!
//! Checked, besides syntax and counts: unique, non-zero node tags; finite
//! coordinates; element node tags defined in `$Nodes`; element types;
//! in 4.1, that an element block's entity is listed in `$Entities` and has the
//! element type's dimension; `$Nodes` before `$Elements`; sections appear
//! once; quoted names in `$PhysicalNames`. Not checked: uniqueness of
//! element tags, and the min/max tag fields of 4.1 section headers.
//!
//! The ASCII parser is line based, as Gmsh writes the files: every record
//! (a node tag, a coordinate triple, an element) must be on its own line, with
//! exactly the expected number of values. Blank lines are ignored.

#![cfg_attr(
    not(test),
    deny(
        clippy::unwrap_used,
        clippy::expect_used,
        clippy::indexing_slicing,
        clippy::panic
    )
)]

use std::fmt;
use std::path::{Path, PathBuf};

mod common;
mod cursor;
mod msh2;
mod msh4;

use self::cursor::Src;

/// The element types a monofrac mesh may contain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ElementType {
    /// 1-node point (Gmsh type 15).
    Point,
    /// 2-node line (Gmsh type 1).
    Line2,
    /// 3-node second-order line (Gmsh type 8): ends, then middle.
    Line3,
    /// 3-node triangle (Gmsh type 2).
    Tri3,
    /// 6-node second-order triangle (Gmsh type 9): corners, then edge midpoints.
    Tri6,
}

impl ElementType {
    /// The Gmsh element type number.
    pub fn gmsh_code(self) -> i32 {
        match self {
            ElementType::Point => 15,
            ElementType::Line2 => 1,
            ElementType::Line3 => 8,
            ElementType::Tri3 => 2,
            ElementType::Tri6 => 9,
        }
    }

    /// Number of nodes of one element.
    pub fn num_nodes(self) -> usize {
        match self {
            ElementType::Point => 1,
            ElementType::Line2 => 2,
            ElementType::Line3 => 3,
            ElementType::Tri3 => 3,
            ElementType::Tri6 => 6,
        }
    }

    /// Topological dimension (0, 1 or 2).
    pub fn dim(self) -> u8 {
        match self {
            ElementType::Point => 0,
            ElementType::Line2 | ElementType::Line3 => 1,
            ElementType::Tri3 | ElementType::Tri6 => 2,
        }
    }

    /// The supported type with this Gmsh element type number, if any.
    pub fn from_gmsh_code(code: i32) -> Option<ElementType> {
        match code {
            15 => Some(ElementType::Point),
            1 => Some(ElementType::Line2),
            8 => Some(ElementType::Line3),
            2 => Some(ElementType::Tri3),
            9 => Some(ElementType::Tri6),
            _ => None,
        }
    }
}

/// One element as read from the file.
#[derive(Debug, Clone, PartialEq)]
pub struct RawElement {
    pub kind: ElementType,
    /// 0-based indices into [`RawMesh::nodes`] (not Gmsh tags), in Gmsh node order.
    pub nodes: Vec<usize>,
    /// Physical tags (of dimension `kind.dim()`) this element belongs to; may be empty.
    pub physicals: Vec<i32>,
    /// Elementary entity tag (0 in MSH 2.2 files written without tags).
    pub entity: i32,
}

/// A physical group: every `(dim, tag)` used by an element or an entity, or
/// listed in `$PhysicalNames`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PhysicalGroup {
    pub dim: u8,
    pub tag: i32,
    /// `""` if `$PhysicalNames` has no name for it.
    pub name: String,
}

/// The mesh as stored in the file, before any FEM-specific processing.
#[derive(Debug, Clone, PartialEq)]
pub struct RawMesh {
    pub source: PathBuf,
    /// `"2.2 ascii"`, `"4.1 ascii"` or `"4.1 binary"`.
    pub format: String,
    /// `x, y` of each node (`z` dropped), in file order.
    pub nodes: Vec<[f64; 2]>,
    /// Gmsh tag of each node, same order as `nodes`.
    pub node_tags: Vec<u64>,
    pub elements: Vec<RawElement>,
    /// Sorted by `(dim, tag)`.
    pub groups: Vec<PhysicalGroup>,
}

impl RawMesh {
    /// The first physical group (in `(dim, tag)` order) with this name.
    pub fn group_by_name(&self, name: &str) -> Option<&PhysicalGroup> {
        self.groups.iter().find(|g| g.name == name)
    }
}

/// Where in the file an error was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Location {
    /// 1-based line number (ASCII files).
    Line(usize),
    /// 0-based byte offset (binary files).
    Byte(usize),
    /// The error concerns the whole file.
    None,
}

/// A mesh reading error. `Display` is one line:
/// `file:LINE: message (hint: ...)`, `file: byte N: message` or `file: message`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}{}: {}{}", .file.display(), LocationPrefix(*.location), .message, HintSuffix(.hint))]
pub struct MeshError {
    pub file: PathBuf,
    pub location: Location,
    pub message: String,
    pub hint: Option<String>,
}

impl MeshError {
    fn new(file: &Path, location: Location, message: impl Into<String>) -> MeshError {
        MeshError {
            file: file.to_path_buf(),
            location,
            message: message.into(),
            hint: None,
        }
    }

    /// Adds a hint unless the error already has one.
    pub(crate) fn or_hint(mut self, hint: impl Into<String>) -> MeshError {
        if self.hint.is_none() {
            self.hint = Some(hint.into());
        }
        self
    }
}

struct LocationPrefix(Location);

impl fmt::Display for LocationPrefix {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Location::Line(n) => write!(f, ":{n}"),
            Location::Byte(n) => write!(f, ": byte {n}"),
            Location::None => Ok(()),
        }
    }
}

struct HintSuffix<'a>(&'a Option<String>);

impl fmt::Display for HintSuffix<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Some(h) => write!(f, " (hint: {h})"),
            None => Ok(()),
        }
    }
}

/// Reads a Gmsh mesh file.
pub fn read_msh(path: &Path) -> Result<RawMesh, MeshError> {
    let bytes = std::fs::read(path).map_err(|e| {
        MeshError::new(
            path,
            Location::None,
            format!(
                "cannot read file: {e} (hint: mesh.file is relative to the case file's folder)"
            ),
        )
    })?;
    read_msh_bytes(path, &bytes)
}

/// Parses the contents of a Gmsh mesh file; `source` is only used in
/// [`RawMesh::source`] and in error messages.
pub fn read_msh_bytes(source: &Path, bytes: &[u8]) -> Result<RawMesh, MeshError> {
    if bytes.iter().all(u8::is_ascii_whitespace) {
        return Err(MeshError::new(source, Location::None, "empty file")
            .or_hint("expected a Gmsh mesh starting with $MeshFormat"));
    }
    let mut src = Src::new(source, bytes);
    let header = common::read_mesh_format(&mut src)?;
    let body = match header.version {
        common::Version::V22 => msh2::parse_body(&mut src)?,
        common::Version::V41 => msh4::parse_body(&mut src)?,
    };
    Ok(RawMesh {
        source: source.to_path_buf(),
        format: header.format_name(),
        nodes: body.nodes,
        node_tags: body.node_tags,
        elements: body.elements,
        groups: body.groups,
    })
}

#[cfg(test)]
mod tests;
