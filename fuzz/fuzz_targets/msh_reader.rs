//! Fuzz target of the Gmsh reader: any bytes given to the `.msh` parser (MSH 2.2 ASCII, 4.1
//! ASCII and binary) and, when they parse, to the mesh builder (orientation, zero-area and
//! edge checks, P2 elevation, interface insertion along the "crack" group) must give `Ok` or a
//! `MeshError`, never a panic, an overflow or a hang.
//!
//! Run: `cargo +nightly fuzz run msh_reader fuzz/corpus/msh_reader -- -max_total_time=600`
//! (corpus seeded from the committed fixtures by `scripts/fuzz-msh`).
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use monofrac::mesh::{gmsh::read_msh_bytes, Mesh, MeshOptions};

fuzz_target!(|data: &[u8]| {
    let Ok(raw) = read_msh_bytes(Path::new("fuzz.msh"), data) else {
        return;
    };
    // bound the work per input: the builder is linear in the mesh size
    if raw.nodes.len() > 100_000 {
        return;
    }
    for order in [1, 2] {
        let opts = MeshOptions {
            order,
            refine: 0,
            fracture_paths: vec!["crack".into()],
        };
        let _ = Mesh::from_raw(&raw, &opts);
    }
});
