//! XDMF + HDF5 output and XDMF mesh input through the `monofrac` binary (cargo feature `hdf5`):
//! the `.h5` holds exactly the VTU's values, meshio's `TimeSeriesReader` reads the series, a run
//! that fails mid-way leaves a readable series, and a meshio XDMF mesh runs like its `.msh`.
//! Run in release mode: `cargo test --release --features hdf5 --test xdmf`.
#![cfg(feature = "hdf5")]

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use hdf5_metno as h5;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("monofrac-xdmf-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `monofrac run CASE --out DIR -q --set S...`.
fn run(case: &str, out: &Path, sets: &[&str]) -> Output {
    let mut args = vec!["run", case, "--out", out.to_str().unwrap(), "-q"];
    for s in sets {
        args.extend(["--set", s]);
    }
    Command::new(env!("CARGO_BIN_EXE_monofrac"))
        .args(&args)
        .current_dir(root())
        .output()
        .expect("run monofrac")
}

/// The KGD toughness case on the coarse mesh, 0.5 s, fields at 0, 0.25 and 0.5 s.
const SHORT_KGD: [&str; 5] = [
    "mesh.file=../meshes/kgd_half_coarse.msh",
    "time.end=0.5",
    "time.output_times=[0.25, 0.5]",
    "verify.times=[0.5]",
    "output.figures=false",
];

fn run_kgd(out: &Path, extra: &[&str]) -> Output {
    let mut sets: Vec<&str> = SHORT_KGD.to_vec();
    sets.extend_from_slice(extra);
    run("cases/kgd_toughness.toml", out, &sets)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

// ------------------------------------------------------------------ VTU reading (base64 inline)

fn base64_decode(s: &str) -> Vec<u8> {
    let val = |c: u8| -> u32 {
        match c {
            b'A'..=b'Z' => (c - b'A') as u32,
            b'a'..=b'z' => (c - b'a' + 26) as u32,
            b'0'..=b'9' => (c - b'0' + 52) as u32,
            b'+' => 62,
            b'/' => 63,
            _ => panic!("bad base64 byte {c}"),
        }
    };
    let bytes: Vec<u8> = s
        .bytes()
        .filter(|c| !c.is_ascii_whitespace() && *c != b'=')
        .collect();
    let mut out = Vec::with_capacity(bytes.len() * 3 / 4);
    for chunk in bytes.chunks(4) {
        let mut acc = 0u32;
        for (i, &c) in chunk.iter().enumerate() {
            acc |= val(c) << (18 - 6 * i);
        }
        let n = chunk.len() - 1;
        for i in 0..n {
            out.push((acc >> (16 - 8 * i)) as u8);
        }
    }
    out
}

/// Every `DataArray` of a base64 `.vtu` (as f64), by `Name`.
fn vtu_arrays(path: &Path) -> HashMap<String, Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let mut out = HashMap::new();
    for da in doc.descendants().filter(|n| n.has_tag_name("DataArray")) {
        assert_eq!(da.attribute("format"), Some("binary"));
        let raw = base64_decode(da.text().unwrap_or_default());
        let n = u64::from_le_bytes(raw[..8].try_into().unwrap()) as usize;
        let body = &raw[8..8 + n];
        let vals: Vec<f64> = match da.attribute("type").unwrap() {
            "Float64" => body
                .chunks_exact(8)
                .map(|b| f64::from_le_bytes(b.try_into().unwrap()))
                .collect(),
            "Int64" => body
                .chunks_exact(8)
                .map(|b| i64::from_le_bytes(b.try_into().unwrap()) as f64)
                .collect(),
            "Int32" => body
                .chunks_exact(4)
                .map(|b| i32::from_le_bytes(b.try_into().unwrap()) as f64)
                .collect(),
            "UInt8" => body.iter().map(|&b| b as f64).collect(),
            t => panic!("type {t}"),
        };
        out.insert(da.attribute("Name").unwrap().to_string(), vals);
    }
    out
}

// ------------------------------------------------------------------ XDMF reading

/// One grid of a temporal collection: time, and every data item by role
/// (`geometry`, `topology`, or the attribute name) as (center, dims, h5 dataset).
struct XGrid {
    time: f64,
    topology_type: String,
    items: HashMap<String, (String, Vec<usize>, String)>,
}

/// The temporal collections of an XDMF file, by name, in file order.
fn xdmf_series(path: &Path) -> Vec<(String, Vec<XGrid>)> {
    let text = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let domain = doc.root_element().first_element_child().unwrap();
    assert!(domain.has_tag_name("Domain"));
    let mut out = Vec::new();
    for coll in domain.children().filter(|n| n.is_element()) {
        assert_eq!(coll.attribute("CollectionType"), Some("Temporal"));
        let mut grids = Vec::new();
        for g in coll.children().filter(|n| n.is_element()) {
            assert_eq!(g.attribute("GridType"), Some("Uniform"));
            let mut time = f64::NAN;
            let mut tt = String::new();
            let mut items = HashMap::new();
            for c in g.children().filter(|n| n.is_element()) {
                let item = || {
                    let di = c.first_element_child().unwrap();
                    assert_eq!(di.attribute("Format"), Some("HDF"));
                    let dims = di
                        .attribute("Dimensions")
                        .unwrap()
                        .split_whitespace()
                        .map(|d| d.parse().unwrap())
                        .collect();
                    let (file, ds) = di.text().unwrap().split_once(':').unwrap();
                    assert_eq!(file, "fields.h5");
                    (dims, ds.to_string())
                };
                match c.tag_name().name() {
                    "Time" => time = c.attribute("Value").unwrap().parse().unwrap(),
                    "Topology" => {
                        tt = c.attribute("TopologyType").unwrap().to_string();
                        let (d, s) = item();
                        items.insert("topology".into(), ("".into(), d, s));
                    }
                    "Geometry" => {
                        assert_eq!(c.attribute("GeometryType"), Some("XYZ"));
                        let (d, s) = item();
                        items.insert("geometry".into(), ("".into(), d, s));
                    }
                    "Attribute" => {
                        let (d, s) = item();
                        items.insert(
                            c.attribute("Name").unwrap().to_string(),
                            (c.attribute("Center").unwrap().to_string(), d, s),
                        );
                    }
                    t => panic!("unexpected <{t}>"),
                }
            }
            grids.push(XGrid {
                time,
                topology_type: tt,
                items,
            });
        }
        out.push((coll.attribute("Name").unwrap().to_string(), grids));
    }
    out
}

fn h5_f64(f: &h5::File, ds: &str, dims: &[usize]) -> Vec<f64> {
    let d = f.dataset(ds).unwrap_or_else(|e| panic!("{ds}: {e}"));
    assert_eq!(d.shape(), dims, "{ds}");
    d.read_raw::<f64>().unwrap()
}

/// The PVD's (time, part, file) entries.
fn pvd_entries(path: &Path) -> Vec<(f64, usize, String)> {
    let text = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name("DataSet"))
        .map(|n| {
            (
                n.attribute("timestep").unwrap().parse().unwrap(),
                n.attribute("part").unwrap().parse().unwrap(),
                n.attribute("file").unwrap().to_string(),
            )
        })
        .collect()
}

/// Checks every grid of `fields.xdmf` in `out` against the VTU of the same time and part, value
/// for value; returns the number of output times.
fn assert_xdmf_equals_vtu(out: &Path, parts: &[&str]) -> usize {
    let series = xdmf_series(&out.join("fields.xdmf"));
    let names: Vec<&str> = series.iter().map(|s| s.0.as_str()).collect();
    assert_eq!(names, parts, "collections (bulk last, for meshio)");
    let pvd = pvd_entries(&out.join("fields.pvd"));
    let f = h5::File::open(out.join("fields.h5")).unwrap();
    let nsteps = series[0].1.len();
    for (name, grids) in &series {
        assert_eq!(grids.len(), nsteps);
        let part = usize::from(name == "fracture");
        let files: Vec<&(f64, usize, String)> = pvd.iter().filter(|e| e.1 == part).collect();
        assert_eq!(files.len(), grids.len(), "{name}: as many times as the PVD");
        for (g, (t, _, file)) in grids.iter().zip(files) {
            assert_eq!(g.time, *t, "{name}: time");
            let vtu = vtu_arrays(&out.join(file));
            let (_, gd, gs) = &g.items["geometry"];
            assert_eq!(&h5_f64(&f, gs, gd), &vtu["Points"], "{file}: points");
            let (_, td, ts) = &g.items["topology"];
            let conn: Vec<f64> = f
                .dataset(ts)
                .unwrap()
                .read_raw::<i64>()
                .unwrap()
                .iter()
                .map(|&v| v as f64)
                .collect();
            assert_eq!(f.dataset(ts).unwrap().shape(), *td);
            assert_eq!(conn, vtu["connectivity"], "{file}: connectivity");
            let npe = td[1];
            let expect_type = match (name.as_str(), npe) {
                ("bulk", 6) => "Triangle_6",
                ("bulk", 3) => "Triangle",
                ("fracture", 3) => "Edge_3",
                _ => "Polyline",
            };
            assert_eq!(g.topology_type, expect_type);
            let vtk_type = vtu["types"][0];
            assert_eq!(
                vtk_type,
                match expect_type {
                    "Triangle_6" => 22.0,
                    "Triangle" => 5.0,
                    "Edge_3" => 21.0,
                    _ => 3.0,
                }
            );
            let fields: Vec<&String> = g
                .items
                .keys()
                .filter(|k| *k != "geometry" && *k != "topology")
                .collect();
            let vtu_fields = vtu
                .keys()
                .filter(|k| {
                    !["Points", "connectivity", "offsets", "types", "TimeValue"]
                        .contains(&k.as_str())
                })
                .count();
            assert_eq!(fields.len(), vtu_fields, "{file}: same fields");
            for k in fields {
                let (center, dims, ds) = &g.items[k];
                let d = f.dataset(ds).unwrap();
                assert_eq!(d.shape(), *dims, "{ds}");
                let vals = d.read_raw::<f64>().unwrap();
                assert_eq!(&vals, &vtu[k.as_str()], "{file}: field {k}");
                let n = if center == "Node" {
                    vtu["Points"].len() / 3
                } else {
                    vtu["types"].len()
                };
                assert_eq!(dims[0], n, "{k}: one row per {center}");
            }
        }
    }
    nsteps
}

#[test]
fn xdmf_output_holds_the_vtu_values() {
    let out = tmp("kgd");
    let o = run_kgd(&out, &["output.formats=[\"vtu\", \"xdmf\"]"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let n = assert_xdmf_equals_vtu(&out, &["fracture", "bulk"]);
    assert_eq!(n, 3);
    // the mesh is written once: one mesh group per part
    let f = h5::File::open(out.join("fields.h5")).unwrap();
    let mut bulk = f.group("bulk").unwrap().member_names().unwrap();
    bulk.sort();
    assert_eq!(bulk, ["mesh0", "step0000", "step0001", "step0002"]);
    // fields move: the last opening is not the first
    let ap = |k: usize| {
        f.dataset(&format!("/fracture/step{k:04}/aperture"))
            .unwrap()
            .read_raw::<f64>()
            .unwrap()
    };
    let (a0, a2) = (ap(0), ap(2));
    assert!(a2.iter().cloned().fold(0.0, f64::max) > a0.iter().cloned().fold(0.0, f64::max));
    let s: Vec<f64> = h5_f64(&f, "/bulk/step0002/stress", &[330, 9]);
    assert!(s.iter().any(|v| v.abs() > 1e3));
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn xdmf_only_writes_no_vtu_and_poro_fields_come_along() {
    let out = tmp("mandel");
    let o = run(
        "cases/mandel.toml",
        &out,
        &[
            "mesh.file=../meshes/mandel_coarse.msh",
            "time.end=6.5",
            "time.output_times=[1.3, 6.5]",
            "verify.times=[6.5]",
            "output.figures=false",
            "output.formats=[\"xdmf\"]",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!out.join("fields.pvd").exists() && !out.join("fields").exists());
    let series = xdmf_series(&out.join("fields.xdmf"));
    assert_eq!(series.len(), 1, "no interface elements: bulk only");
    let (name, grids) = &series[0];
    assert_eq!(name, "bulk");
    assert_eq!(
        grids.iter().map(|g| g.time).collect::<Vec<_>>(),
        [0.0, 1.3, 6.5]
    );
    let f = h5::File::open(out.join("fields.h5")).unwrap();
    let (center, dims, ds) = &grids[1].items["pore_pressure"];
    assert_eq!(center, "Node");
    let p = h5_f64(&f, ds, dims);
    assert!(p.iter().all(|v| v.is_finite()) && p.iter().any(|v| v.abs() > 0.0));
    let _ = std::fs::remove_dir_all(&out);
}

/// A step that cannot converge ends the run: the series written so far (t = 0) stays readable.
#[test]
fn failed_run_leaves_a_readable_series() {
    let out = tmp("fail");
    let o = run_kgd(
        &out,
        &[
            "output.formats=[\"vtu\", \"xdmf\"]",
            "solver.max_newton_iterations=1",
            "solver.max_step_cuts=0",
        ],
    );
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let n = assert_xdmf_equals_vtu(&out, &["fracture", "bulk"]);
    assert_eq!(n, 1);
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn xdmf_mesh_input_runs_like_the_msh() {
    let a = tmp("in-msh");
    let b = tmp("in-xdmf");
    let o = run_kgd(&a, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run_kgd(&b, &["mesh.file=../meshes/kgd_half_coarse.xdmf"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // history.csv without its wall-time column (factor_s)
    let hist = |d: &Path| -> Vec<String> {
        let text = std::fs::read_to_string(d.join("history.csv")).unwrap();
        let mut lines = text.lines();
        let head: Vec<&str> = lines.next().unwrap().split(',').collect();
        let skip = head.iter().position(|h| *h == "factor_s").unwrap();
        text.lines()
            .map(|l| {
                l.split(',')
                    .enumerate()
                    .filter(|(i, _)| *i != skip)
                    .map(|(_, v)| v)
                    .collect::<Vec<_>>()
                    .join(",")
            })
            .collect()
    };
    let (ha, hb) = (hist(&a), hist(&b));
    assert!(ha.len() > 10);
    assert_eq!(ha.len(), hb.len());
    for (la, lb) in ha.iter().zip(&hb) {
        assert_eq!(la, lb, "same mesh, same run");
    }
    // a bad XDMF mesh is a one-line error naming the file, exit 2
    let d = tmp("in-bad");
    let bad = d.join("bad.xdmf");
    std::fs::write(&bad, "<Xdmf Version=\"3.0\"><Domain>").unwrap();
    let set = format!("mesh.file={}", bad.display());
    let o = run_kgd(&d, &[set.as_str()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(!e.contains("panicked"), "{e}");
    assert!(e.contains("bad.xdmf") && e.contains("bad XML"), "{e}");
    for d in [a, b, d] {
        let _ = std::fs::remove_dir_all(&d);
    }
}

// ------------------------------------------------------------------ meshio

/// A Python interpreter that has meshio and h5py: `$MONOFRAC_PYTHON`, `python3` or
/// `/usr/bin/python3` (Debian's python3-meshio and python3-h5py install there).
fn python_with_meshio() -> Option<String> {
    let mut cands: Vec<String> = std::env::var("MONOFRAC_PYTHON").into_iter().collect();
    cands.extend(["python3".to_string(), "/usr/bin/python3".to_string()]);
    cands.into_iter().find(|p| {
        Command::new(p)
            .args(["-c", "import meshio, h5py"])
            .output()
            .map(|o| o.status.success())
            .unwrap_or(false)
    })
}

const MESHIO_SNIPPET: &str = r#"
import sys, meshio, numpy as np
with meshio.xdmf.TimeSeriesReader(sys.argv[1]) as r:
    points, cells = r.read_points_cells()
    print("steps", r.num_steps)
    print("points", len(points))
    print("cells", " ".join(f"{c.type}:{len(c.data)}" for c in cells))
    for k in range(r.num_steps):
        t, pd, cd = r.read_data(k)
        u = pd["displacement"]
        print(f"step{k}", repr(float(t)), repr(float(np.sum(np.abs(u)))), repr(float(u[7, 1])),
              repr(float(np.sum(cd["stress"][0][:, 4]))), int(np.sum(cd["region"][0])))
"#;

#[test]
fn meshio_time_series_reader_reads_the_series() {
    let Some(py) = python_with_meshio() else {
        eprintln!("NOTE: no python3 with meshio and h5py; skipping the meshio readback (CI installs python3-meshio python3-h5py)");
        return;
    };
    let out = tmp("meshio");
    let o = run_kgd(&out, &["output.formats=[\"xdmf\"]"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let r = Command::new(&py)
        .args(["-c", MESHIO_SNIPPET])
        .arg(out.join("fields.xdmf"))
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&r.stdout).into_owned();
    assert!(
        r.status.success(),
        "meshio failed:\n{text}\n{}",
        String::from_utf8_lossy(&r.stderr)
    );
    let kv: HashMap<&str, &str> = text.lines().filter_map(|l| l.split_once(' ')).collect();
    let series = xdmf_series(&out.join("fields.xdmf"));
    let bulk = &series.last().unwrap().1;
    assert_eq!(kv["steps"], "3");
    let f = h5::File::open(out.join("fields.h5")).unwrap();
    let (_, gd, _) = &bulk[0].items["geometry"];
    assert_eq!(kv["points"], gd[0].to_string());
    let (_, td, _) = &bulk[0].items["topology"];
    assert_eq!(kv["cells"], format!("triangle6:{}", td[0]));
    for (k, g) in bulk.iter().enumerate() {
        let vals: Vec<&str> = kv[format!("step{k}").as_str()].split(' ').collect();
        let (_, ud, us) = &g.items["displacement"];
        let u = h5_f64(&f, us, ud);
        let (_, sd, ss) = &g.items["stress"];
        let s = h5_f64(&f, ss, sd);
        let (_, _, rs) = &g.items["region"];
        let region: i64 = f
            .dataset(rs)
            .unwrap()
            .read_raw::<i32>()
            .unwrap()
            .iter()
            .map(|&v| v as i64)
            .sum();
        assert_eq!(vals[0].parse::<f64>().unwrap(), g.time);
        let sum_u: f64 = u.iter().map(|v| v.abs()).sum();
        let got = vals[1].parse::<f64>().unwrap();
        assert!(
            (got - sum_u).abs() <= 1e-12 * sum_u.max(1e-300),
            "{got} vs {sum_u}"
        );
        assert_eq!(vals[2].parse::<f64>().unwrap(), u[7 * 3 + 1]);
        let syy: f64 = s.chunks_exact(9).map(|t| t[4]).sum();
        let got = vals[3].parse::<f64>().unwrap();
        assert!(
            (got - syy).abs() <= 1e-9 * syy.abs().max(1.0),
            "{got} vs {syy}"
        );
        assert_eq!(vals[4].parse::<i64>().unwrap(), region);
        if k == 2 {
            assert!(sum_u > 0.0, "the last step has moved");
        }
    }
    let _ = std::fs::remove_dir_all(&out);
}
