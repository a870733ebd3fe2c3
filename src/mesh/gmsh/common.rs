//! Pieces shared by the MSH 2.2 and 4.1 parsers: `$MeshFormat`,
//! `$PhysicalNames`, the node table and the final list of physical groups.

use std::collections::{BTreeMap, HashMap};

use super::cursor::{quote, Src, Tokens, What};
use super::{ElementType, Location, MeshError, PhysicalGroup, RawElement};

pub(super) const ELEMENT_HINT: &str = "monofrac meshes are triangles (2, 9), lines (1, 8) and points (15); set Mesh.RecombineAll = 0 / mesh in 2D";

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Version {
    V22,
    V41,
}

pub(super) struct Header {
    pub version: Version,
    pub binary: bool,
}

impl Header {
    pub fn format_name(&self) -> String {
        let v = match self.version {
            Version::V22 => "2.2",
            Version::V41 => "4.1",
        };
        let t = if self.binary { "binary" } else { "ascii" };
        format!("{v} {t}")
    }
}

/// What a body parser hands back.
pub(super) struct Body {
    pub nodes: Vec<[f64; 2]>,
    pub node_tags: Vec<u64>,
    pub elements: Vec<RawElement>,
    pub groups: Vec<PhysicalGroup>,
}

/// Reads `$MeshFormat ... $EndMeshFormat` at the start of the file and, for
/// binary files, the endianness check; switches `src` to binary mode.
pub(super) fn read_mesh_format(src: &mut Src<'_>) -> Result<Header, MeshError> {
    let Some(first) = src.next_nonblank() else {
        return Err(src.err(Location::None, "empty file"));
    };
    let text = first.trimmed();
    if text != "$MeshFormat" {
        let hint = if text == "$NOD" || text == "$NOE" {
            "this is an MSH 1.0 file; re-save it as MSH 4.1 or 2.2 ascii"
        } else {
            "a Gmsh mesh file starts with $MeshFormat; is this a .msh file?"
        };
        return Err(src
            .err(
                first.loc,
                format!("missing $MeshFormat: the file starts with {}", quote(&text)),
            )
            .or_hint(hint));
    }
    let start = first.loc;
    let mut t = src.data_tokens("MeshFormat", "version, file type and data size")?;
    t.expect_count(3, "version file-type data-size")?;
    let version_text = t.text().split_whitespace().next().unwrap_or_default();
    let version_num = t.f64("the format version")?;
    let file_type = t.u64("the file type")?;
    let data_size = t.u64("the data size")?;
    let binary = match file_type {
        0 => false,
        1 => true,
        _ => {
            return Err(t.err(format!(
                "file type must be 0 (ASCII) or 1 (binary), found {file_type}"
            )))
        }
    };
    let is = |v: f64| (version_num - v).abs() < 1e-9;
    let version = if is(2.2) {
        if binary {
            return Err(t
                .err("unsupported: MSH 2.2 binary, re-save as 4.1 or 2.2 ascii")
                .or_hint("gmsh -save -format msh41 file.msh, or Mesh.Binary = 0"));
        }
        Version::V22
    } else if is(4.1) {
        Version::V41
    } else if is(4.0) {
        return Err(t
            .err(format!(
                "unsupported MSH version {version_text} (MSH 4.0 has a different layout)"
            ))
            .or_hint("re-save as MSH 4.1 (Mesh.MshFileVersion = 4.1)"));
    } else {
        return Err(t
            .err(format!("unsupported MSH version {version_text}"))
            .or_hint("supported versions are 2.2 (ascii) and 4.1 (ascii or binary)"));
    };
    if binary {
        let size_t_bytes = match data_size {
            4 => 4,
            8 => 8,
            _ => {
                return Err(t.err(format!(
                    "data size (size of size_t) must be 4 or 8 in a binary file, found {data_size}"
                )))
            }
        };
        src.set_binary(false, size_t_bytes);
        let check_at = src.here();
        let one = src.take(4, "the binary endianness check (the int 1)")?;
        let big_endian = match one {
            [1, 0, 0, 0] => false,
            [0, 0, 0, 1] => true,
            _ => {
                return Err(src
                    .err(
                        check_at,
                        format!(
                            "binary endianness check failed: expected the int 1 after the $MeshFormat line, found bytes {one:02x?}"
                        ),
                    )
                    .or_hint(
                        "the file may have been damaged by a text-mode transfer (line-ending conversion)",
                    ))
            }
        };
        src.set_binary(big_endian, size_t_bytes);
    }
    src.expect_end("MeshFormat", start)?;
    Ok(Header { version, binary })
}

/// Reads the body of `$PhysicalNames` (ASCII even in binary files) and its end line.
pub(super) fn read_physical_names(
    src: &mut Src<'_>,
    start: Location,
    names: &mut HashMap<(u8, i32), String>,
) -> Result<(), MeshError> {
    const S: &str = "PhysicalNames";
    let mut t = src.data_tokens(S, "the number of physical names")?;
    t.expect_count(1, "number of physical names")?;
    let count = t.u64("the number of physical names")?;
    for i in 0..count {
        let line = src.data_line(S, What::Nth("physical name", i + 1, count))?;
        let text = src.tokens(line)?.text();
        let err = |m: String| src.err(line.loc, m);
        let Some(open) = text.find('"') else {
            return Err(err(format!(
                "physical name must be quoted: expected `dim tag \"name\"`, found {}",
                quote(text.trim())
            ))
            .or_hint("write the name in double quotes, e.g. 1 2 \"left\""));
        };
        let close = text.rfind('"').unwrap_or(open);
        if close == open {
            return Err(err(format!(
                "unterminated quoted physical name in {}",
                quote(text.trim())
            )));
        }
        let head = text.get(..open).unwrap_or_default();
        let name = text.get(open + 1..close).unwrap_or_default();
        let tail = text.get(close + 1..).unwrap_or_default();
        if !tail.trim().is_empty() {
            return Err(err(format!(
                "unexpected text {} after the quoted physical name",
                quote(tail.trim())
            )));
        }
        let mut ht = src.tokens(super::cursor::Line {
            bytes: head.as_bytes(),
            loc: line.loc,
        })?;
        ht.expect_count(2, "dim tag before the quoted name")?;
        let dim = read_dim(&mut ht, "the physical dimension")?;
        let tag = ht.i32("the physical tag")?;
        if names.insert((dim, tag), name.to_string()).is_some() {
            return Err(err(format!(
                "physical group (dim {dim}, tag {tag}) is named twice"
            )));
        }
    }
    src.expect_end(S, start)
}

/// A dimension value 0..=3.
pub(super) fn read_dim(t: &mut Tokens<'_>, what: &str) -> Result<u8, MeshError> {
    let d = t.i32(what)?;
    check_dim(d).ok_or_else(|| t.err(format!("{what} must be 0, 1, 2 or 3, found {d}")))
}

pub(super) fn check_dim(d: i32) -> Option<u8> {
    u8::try_from(d).ok().filter(|&d| d <= 3)
}

/// Human name of a Gmsh element type that monofrac does not support.
fn gmsh_type_name(code: i32) -> Option<&'static str> {
    Some(match code {
        3 => "4-node quadrangle",
        4 => "4-node tetrahedron",
        5 => "8-node hexahedron",
        6 => "6-node prism",
        7 => "5-node pyramid",
        10 => "9-node quadrangle",
        11 => "10-node tetrahedron",
        12 => "27-node hexahedron",
        13 => "18-node prism",
        14 => "14-node pyramid",
        16 => "8-node quadrangle",
        17 => "20-node hexahedron",
        18 => "15-node prism",
        19 => "13-node pyramid",
        20 => "9-node incomplete cubic triangle",
        21 => "10-node cubic triangle",
        22 => "12-node incomplete quartic triangle",
        23 => "15-node quartic triangle",
        24 => "15-node incomplete quintic triangle",
        25 => "21-node quintic triangle",
        26 => "4-node cubic line",
        27 => "5-node quartic line",
        28 => "6-node quintic line",
        29 => "20-node cubic tetrahedron",
        30 => "35-node quartic tetrahedron",
        31 => "56-node quintic tetrahedron",
        92 => "64-node cubic hexahedron",
        93 => "125-node quartic hexahedron",
        _ => return None,
    })
}

/// The supported element type for a Gmsh code, or the "unsupported" error.
pub(super) fn element_type(
    src: &Src<'_>,
    code: i32,
    loc: Location,
) -> Result<ElementType, MeshError> {
    ElementType::from_gmsh_code(code).ok_or_else(|| {
        let what = match gmsh_type_name(code) {
            Some(name) => format!("unsupported element type {code} ({name})"),
            None => format!("unsupported element type {code} (not a known Gmsh type)"),
        };
        src.err(loc, what).or_hint(ELEMENT_HINT)
    })
}

/// Nodes in file order, with a tag -> index map.
#[derive(Default)]
pub(super) struct NodeTable {
    pub coords: Vec<[f64; 2]>,
    pub tags: Vec<u64>,
    index: HashMap<u64, (usize, Location)>,
    /// `dense[tag]` = node index (`usize::MAX` if absent), built by
    /// [`NodeTable::finish`] when the tags are dense enough: the usual case,
    /// and much faster than hashing for every element node.
    dense: Vec<usize>,
}

impl NodeTable {
    pub fn reserve(&mut self, n: usize) {
        self.coords.reserve(n);
        self.tags.reserve(n);
        self.index.reserve(n);
    }

    /// Adds a node; `tag_loc` / `coord_loc` locate its tag and coordinates.
    pub fn add(
        &mut self,
        src: &Src<'_>,
        tag: u64,
        xyz: [f64; 3],
        tag_loc: Location,
        coord_loc: Location,
    ) -> Result<(), MeshError> {
        if tag == 0 {
            return Err(src.err(tag_loc, "node tag 0 is invalid (Gmsh tags start at 1)"));
        }
        if let Some(bad) = xyz.iter().find(|v| !v.is_finite()) {
            return Err(src.err(
                coord_loc,
                format!("node {tag} has a non-finite coordinate ({bad}) (hint: the binary data is corrupt; export the mesh again)"),
            ));
        }
        let index = self.coords.len();
        if let Some(&(_, first)) = self.index.get(&tag) {
            return Err(src.err(
                tag_loc,
                format!(
                    "duplicate node tag {tag} (first defined at {})",
                    Src::describe(first)
                ),
            ));
        }
        self.index.insert(tag, (index, tag_loc));
        self.coords.push([xyz[0], xyz[1]]);
        self.tags.push(tag);
        Ok(())
    }

    /// Call once all nodes are added: builds the dense tag lookup if the
    /// largest tag is at most about twice the node count.
    pub fn finish(&mut self) {
        let max = self.tags.iter().copied().max().unwrap_or(0);
        let limit = self.tags.len().saturating_mul(2).saturating_add(1024);
        match usize::try_from(max) {
            Ok(max) if max <= limit => {
                let mut dense = vec![usize::MAX; max + 1];
                for (i, &tag) in self.tags.iter().enumerate() {
                    if let Some(slot) = usize::try_from(tag).ok().and_then(|t| dense.get_mut(t)) {
                        *slot = i;
                    }
                }
                self.dense = dense;
            }
            _ => self.dense = Vec::new(),
        }
    }

    /// Index of the node with this tag, or an "undefined node" error at `loc`.
    pub fn lookup(&self, src: &Src<'_>, tag: u64, loc: Location) -> Result<usize, MeshError> {
        let found = if self.dense.is_empty() {
            self.index.get(&tag).map(|&(i, _)| i)
        } else {
            usize::try_from(tag)
                .ok()
                .and_then(|t| self.dense.get(t))
                .copied()
                .filter(|&i| i != usize::MAX)
        };
        match found {
            Some(i) => Ok(i),
            None => Err(src
                .err(loc, format!("element refers to undefined node tag {tag}"))
                .or_hint("the node is not in $Nodes")),
        }
    }
}

/// All `(dim, tag)` groups, sorted, named from `$PhysicalNames` (or `""`).
pub(super) fn build_groups(
    names: &HashMap<(u8, i32), String>,
    used: impl IntoIterator<Item = (u8, i32)>,
) -> Vec<PhysicalGroup> {
    let mut all: BTreeMap<(u8, i32), String> = BTreeMap::new();
    for key in used {
        all.entry(key).or_default();
    }
    for (key, name) in names {
        all.insert(*key, name.clone());
    }
    all.into_iter()
        .map(|((dim, tag), name)| PhysicalGroup { dim, tag, name })
        .collect()
}

/// Human name of a supported element type.
pub(super) fn type_name(kind: ElementType) -> &'static str {
    match kind {
        ElementType::Point => "point",
        ElementType::Line2 => "2-node line",
        ElementType::Line3 => "3-node line",
        ElementType::Tri3 => "3-node triangle",
        ElementType::Tri6 => "6-node triangle",
    }
}

/// Errors if a section that may appear once was already seen at `first`.
pub(super) fn check_not_seen(
    src: &Src<'_>,
    name: &str,
    first: Option<Location>,
    here: Location,
) -> Result<(), MeshError> {
    match first {
        None => Ok(()),
        Some(first) => Err(src.err(
            here,
            format!(
                "second ${name} section (the first one is at {})",
                Src::describe(first)
            ),
        )),
    }
}

/// Handles a top-level line that is not one of the sections a parser reads:
/// unknown sections are skipped, anything else is an error.
pub(super) fn other_section(src: &mut Src<'_>, text: &str, loc: Location) -> Result<(), MeshError> {
    if text == "$MeshFormat" {
        return Err(src.err(loc, "second $MeshFormat section"));
    }
    if text.starts_with("$End") {
        return Err(src.err(
            loc,
            format!("{} without a matching section start", quote(text)),
        ));
    }
    match text.strip_prefix('$') {
        Some(name) if !name.is_empty() && !name.contains(char::is_whitespace) => {
            src.skip_section(name, loc)
        }
        _ => Err(src
            .err(
                loc,
                format!("unexpected text outside any section: {}", quote(text)),
            )
            .or_hint("data must be inside a $Section ... $EndSection block")),
    }
}
