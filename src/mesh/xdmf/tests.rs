//! The XDMF reader against the `.msh` reader on the committed conversions
//! (`scripts/msh-to-xdmf`), and bad files that must be errors naming the file and the problem.

use std::path::{Path, PathBuf};

use super::*;
use crate::mesh::gmsh::read_msh;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn tmpdir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("monofrac-xdmfin-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

type Elem = (i32, Vec<usize>, Vec<i32>, i32);

fn sorted_elements(m: &RawMesh) -> Vec<Elem> {
    let mut v: Vec<Elem> = m
        .elements
        .iter()
        .map(|e| {
            let mut p = e.physicals.clone();
            p.sort_unstable();
            (e.kind.gmsh_code(), e.nodes.clone(), p, e.entity)
        })
        .collect();
    v.sort();
    v
}

fn assert_same(msh: &RawMesh, x: &RawMesh) {
    assert_eq!(msh.nodes.len(), x.nodes.len());
    for (i, (a, b)) in msh.nodes.iter().zip(&x.nodes).enumerate() {
        assert!(
            (a[0] - b[0]).abs() <= 1e-12 && (a[1] - b[1]).abs() <= 1e-12,
            "node {i}: {a:?} vs {b:?}"
        );
    }
    assert_eq!(msh.elements.len(), x.elements.len());
    assert_eq!(sorted_elements(msh), sorted_elements(x));
    assert_eq!(msh.groups, x.groups);
}

#[test]
fn xdmf_conversions_give_the_same_mesh_as_the_msh() {
    for (msh, xdmf, format) in [
        (
            "meshes/kgd_half_coarse.msh",
            "meshes/kgd_half_coarse.xdmf",
            "xdmf hdf5",
        ),
        // P2, lines in two groups each ("boundary" and their side)
        (
            "tests/data/msh/rect_o2_v41.msh",
            "tests/data/xdmf/rect_o2.xdmf",
            "xdmf hdf5",
        ),
        // inline XML data
        (
            "tests/data/msh/rect_o1_v41.msh",
            "tests/data/xdmf/rect_o1_inline.xdmf",
            "xdmf xml",
        ),
    ] {
        let a = read_msh(&root().join(msh)).unwrap_or_else(|e| panic!("{e}"));
        let b = read_xdmf(&root().join(xdmf)).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(b.format, format);
        assert!(!a.groups.is_empty() && a.groups.iter().all(|g| !g.name.is_empty()));
        assert_same(&a, &b);
    }
    // the multi-group lines did come back with both tags
    let b = read_xdmf(&root().join("tests/data/xdmf/rect_o2.xdmf")).unwrap();
    let boundary = b.group_by_name("boundary").unwrap().tag;
    let n = b
        .elements
        .iter()
        .filter(|e| e.physicals.contains(&boundary) && e.physicals.len() == 2)
        .count();
    assert_eq!(n, 30);
    assert!(b.elements.iter().any(|e| e.kind == ElementType::Tri6));
    assert!(b.elements.iter().any(|e| e.kind == ElementType::Line3));
}

#[test]
fn xdmf_mesh_builds_like_the_msh() {
    use crate::mesh::{Mesh, MeshOptions};
    let opts = MeshOptions {
        order: 2,
        refine: 0,
        fracture_paths: vec!["crack".into()],
        fracturable_regions: Vec::new(),
    };
    let a = Mesh::build(&root().join("meshes/kgd_half_coarse.msh"), &opts).unwrap();
    let b = Mesh::build(&root().join("meshes/kgd_half_coarse.xdmf"), &opts).unwrap();
    assert_eq!(a.nodes, b.nodes);
    assert_eq!(a.cells, b.cells);
    assert_eq!(a.regions, b.regions);
    assert_eq!(a.interfaces.elements.len(), b.interfaces.elements.len());
    assert!(!b.interfaces.elements.is_empty());
}

/// A meshio-like single grid with inline data: two triangles, one line, one point.
fn inline(geometry: &str, topology: &str, physical: &str, info: &str) -> String {
    format!(
        r#"<?xml version="1.0"?>
<Xdmf Version="3.0"><Domain><Grid Name="Grid">{info}
<Geometry GeometryType="XY">{geometry}</Geometry>
<Topology TopologyType="Mixed" NumberOfElements="4">{topology}</Topology>
<Attribute Name="gmsh:physical" AttributeType="Scalar" Center="Cell">{physical}</Attribute>
</Grid></Domain></Xdmf>
"#
    )
}

const GEO: &str = r#"<DataItem DataType="Float" Dimensions="4 2" Format="XML" Precision="8">0 0 1 0 1 1 0 1</DataItem>"#;
const TOPO: &str = r#"<DataItem DataType="Int" Dimensions="15" Format="XML" Precision="8">4 0 1 2 4 0 2 3 2 2 0 1 1 1 3</DataItem>"#;
const PHYS: &str =
    r#"<DataItem DataType="Int" Dimensions="4" Format="XML" Precision="8">1 1 2 3</DataItem>"#;
const INFO: &str = r#"<Information Name="Information" Value="2"><![CDATA[<main><map key="rock" dim="2">1</map><map key="bottom" dim="1">2</map></main>]]></Information>"#;

fn read(text: &str) -> Result<RawMesh, MeshError> {
    read_xdmf_str(Path::new("meshes/m.xdmf"), text)
}

#[track_caller]
fn err(text: &str) -> String {
    match read(text) {
        Ok(_) => panic!("expected an error"),
        Err(e) => {
            let s = e.to_string();
            assert!(s.starts_with("meshes/m.xdmf"), "{s}");
            s
        }
    }
}

#[test]
fn inline_mixed_mesh_with_and_without_names() {
    let m = read(&inline(GEO, TOPO, PHYS, INFO)).unwrap();
    assert_eq!(
        m.nodes,
        vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
    );
    let kinds: Vec<_> = m.elements.iter().map(|e| e.kind).collect();
    assert_eq!(
        kinds,
        [
            ElementType::Tri3,
            ElementType::Tri3,
            ElementType::Line2,
            ElementType::Point
        ]
    );
    assert_eq!(m.elements[3].nodes, vec![3]);
    assert_eq!(m.elements[2].physicals, vec![2]);
    let names: Vec<_> = m
        .groups
        .iter()
        .map(|g| (g.dim, g.tag, g.name.as_str()))
        .collect();
    assert_eq!(names, [(0, 3, ""), (1, 2, "bottom"), (2, 1, "rock")]);
    // no <Information>: unnamed groups, as a .msh without $PhysicalNames
    let m = read(&inline(GEO, TOPO, PHYS, "")).unwrap();
    assert!(m.groups.iter().all(|g| g.name.is_empty()));
    assert_eq!(m.groups.len(), 3);
}

#[test]
fn bad_files_are_errors_naming_the_problem() {
    let e = err("<Xdmf><Domain><Grid></Domain></Xdmf>");
    assert!(e.contains("bad XML"), "{e}");
    let e = err("<VTKFile/>");
    assert!(e.contains("not <Xdmf>"), "{e}");
    let e = err(
        r#"<Xdmf Version="3.0"><Domain><Grid GridType="Collection" CollectionType="Temporal"/></Domain></Xdmf>"#,
    );
    assert!(e.contains("Collection") && e.contains("hint"), "{e}");
    let e = err(&inline(GEO, TOPO, "", INFO));
    assert!(e.contains("DataItem"), "{e}");
    let e = err(&inline(GEO, TOPO, PHYS, INFO).replace("gmsh:physical", "other"));
    assert!(e.contains("gmsh:physical"), "{e}");
    let e = err(&inline(
        GEO,
        &TOPO.replace(">4 0 1 2", ">4 0 1 9"),
        PHYS,
        INFO,
    ));
    assert!(e.contains("node 9") && e.contains("4 nodes"), "{e}");
    let e = err(&inline(
        GEO,
        &TOPO.replace(">4 0 1 2", ">5 0 1 2"),
        PHYS,
        INFO,
    ));
    assert!(e.contains("cell type id 5"), "{e}");
    let e = err(&inline(
        GEO,
        &TOPO.replace("3</DataItem>", "</DataItem>"),
        PHYS,
        INFO,
    ));
    assert!(e.contains("14 values") && e.contains("15"), "{e}");
    let e = err(&inline(GEO, TOPO, &PHYS.replace("1 1 2 3", "1 1 2"), INFO));
    assert!(e.contains("3 values"), "{e}");
    let e = err(&inline(
        &GEO.replace("0 0 1 0", "0 x 1 0"),
        TOPO,
        PHYS,
        INFO,
    ));
    assert!(e.contains("bad number"), "{e}");
    let e = err(&inline(
        GEO,
        &TOPO.replace("Format=\"XML\"", "Format=\"Binary\""),
        PHYS,
        INFO,
    ));
    assert!(e.contains("Binary"), "{e}");
    let e = err(&inline(
        GEO,
        TOPO,
        PHYS,
        &INFO.replace("dim=\"2\"", "dim=\"two\""),
    ));
    assert!(e.contains("<map>"), "{e}");
    let e = err(&inline(GEO, TOPO, PHYS, INFO).replace("Mixed", "Quadrilateral"));
    assert!(e.contains("Quadrilateral"), "{e}");
    // errors carry the line of the element
    let e = read(&inline(GEO, TOPO, "", INFO)).unwrap_err();
    assert_eq!(e.location, Location::Line(5));
}

#[test]
fn missing_h5_or_dataset_is_an_error_naming_both_files() {
    let d = tmpdir("h5");
    let src = root().join("tests/data/xdmf/rect_o2.xdmf");
    let text = std::fs::read_to_string(&src).unwrap();
    // no .h5 beside the .xdmf
    let x = d.join("rect_o2.xdmf");
    std::fs::write(&x, &text).unwrap();
    let e = read_xdmf(&x).unwrap_err().to_string();
    assert!(
        e.contains("rect_o2.xdmf") && e.contains("rect_o2.h5") && e.contains("not found"),
        "{e}"
    );
    // the .h5 there but a dataset missing
    std::fs::copy(
        root().join("tests/data/xdmf/rect_o2.h5"),
        d.join("rect_o2.h5"),
    )
    .unwrap();
    assert!(read_xdmf(&x).is_ok());
    std::fs::write(&x, text.replace(":/data1<", ":/data9<")).unwrap();
    let e = read_xdmf(&x).unwrap_err().to_string();
    assert!(e.contains("/data9") && e.contains("rect_o2.h5"), "{e}");
    // a dataset of the wrong size
    std::fs::write(&x, text.replace(":/data2<", ":/data0<")).unwrap();
    let e = read_xdmf(&x).unwrap_err().to_string();
    assert!(e.contains("/data0") && e.contains("needs"), "{e}");
    // not an HDF5 file
    std::fs::write(d.join("rect_o2.h5"), b"not hdf5").unwrap();
    std::fs::write(&x, &text).unwrap();
    let e = read_xdmf(&x).unwrap_err().to_string();
    assert!(e.contains("cannot open HDF5 file"), "{e}");
    // no such .xdmf
    let e = read_xdmf(&d.join("none.xdmf")).unwrap_err().to_string();
    assert!(e.contains("none.xdmf") && e.contains("cannot read"), "{e}");
    let _ = std::fs::remove_dir_all(&d);
}

/// A plain `meshio.write` XDMF has no names: groups are then `line_TAG` etc., as documented.
#[test]
fn xdmf_without_names_uses_the_tag_fallback() {
    use crate::mesh::{Mesh, MeshOptions};
    let d = tmpdir("nonames");
    let text = std::fs::read_to_string(root().join("meshes/kgd_half_coarse.xdmf")).unwrap();
    let a = text.find("<Information").unwrap();
    let b = text.find("</Information>").unwrap() + "</Information>".len();
    let stripped = format!("{}{}", &text[..a], &text[b..]);
    let x = d.join("kgd_half_coarse.xdmf");
    std::fs::write(&x, stripped).unwrap();
    std::fs::copy(
        root().join("meshes/kgd_half_coarse.h5"),
        d.join("kgd_half_coarse.h5"),
    )
    .unwrap();
    let raw = read_xdmf(&x).unwrap();
    assert!(raw.groups.iter().all(|g| g.name.is_empty()));
    let crack = read_xdmf(&root().join("meshes/kgd_half_coarse.xdmf"))
        .unwrap()
        .group_by_name("crack")
        .unwrap()
        .tag;
    let opts = MeshOptions {
        order: 1,
        refine: 0,
        fracture_paths: vec![format!("line_{crack}")],
        fracturable_regions: Vec::new(),
    };
    let m = Mesh::build(&x, &opts).unwrap_or_else(|e| panic!("{e}"));
    assert!(!m.interfaces.elements.is_empty());
    assert!(m
        .line_groups
        .iter()
        .any(|g| g.name == format!("line_{crack}")));
    let opts = MeshOptions {
        fracture_paths: vec!["crack".into()],
        fracturable_regions: Vec::new(),
        ..opts
    };
    let e = Mesh::build(&x, &opts).unwrap_err().to_string();
    assert!(
        e.contains("crack") && e.contains(&format!("line_{crack}")),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&d);
}
