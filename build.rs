//! Links the system PETSc when the `petsc` feature is on, and names the build: the environment
//! variable `MONOFRAC_BUILD` = `<version> (git <commit>)`, with `+changes` when the sources of
//! the binary (src/, Cargo.toml, Cargo.lock, build.rs) differ from that commit, or the version
//! alone outside a git checkout (or without git). The default build needs only cargo.

use std::process::Command;

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    build_name();
    #[cfg(feature = "petsc")]
    petsc();
}

/// Output of `git ARGS` in the package directory, trimmed; None if git fails or is missing.
fn git(args: &[&str]) -> Option<String> {
    let o = Command::new("git").args(args).output().ok()?;
    o.status
        .success()
        .then(|| String::from_utf8_lossy(&o.stdout).trim().to_string())
}

fn build_name() {
    let version = std::env::var("CARGO_PKG_VERSION").unwrap_or_default();
    let name = match git(&["rev-parse", "--short=12", "HEAD"]) {
        Some(commit) => {
            // rerun when HEAD moves or the index or the binary's sources change
            if let Some(dir) = git(&["rev-parse", "--git-dir"]) {
                for f in ["HEAD", "index", "refs", "packed-refs"] {
                    println!("cargo:rerun-if-changed={dir}/{f}");
                }
            }
            for f in ["src", "Cargo.toml", "Cargo.lock"] {
                println!("cargo:rerun-if-changed={f}");
            }
            let changed = git(&[
                "status",
                "--porcelain",
                "--untracked-files=no",
                "--",
                "src",
                "Cargo.toml",
                "Cargo.lock",
                "build.rs",
            ])
            .is_some_and(|s| !s.is_empty());
            format!(
                "{version} (git {commit}{})",
                if changed { "+changes" } else { "" }
            )
        }
        None => version,
    };
    println!("cargo:rustc-env=MONOFRAC_BUILD={name}");
}

#[cfg(feature = "petsc")]
fn petsc() {
    println!("cargo:rerun-if-env-changed=PKG_CONFIG_PATH");
    // PETSc 3.18's PetscInt is 32-bit and PetscScalar a real double: src/linalg/petsc.rs is
    // written for that configuration (Debian's petsc-dev, library petsc_real).
    match pkg_config::Config::new()
        .atleast_version("3.15")
        .probe("PETSc")
    {
        Ok(lib) => {
            // Fail here, not at run time, if the configuration differs from the hand-written FFI.
            for inc in &lib.include_paths {
                let conf = inc.join("petscconf.h");
                if let Ok(text) = std::fs::read_to_string(&conf) {
                    if text.contains("#define PETSC_USE_64BIT_INDICES 1")
                        || text.contains("#define PETSC_USE_COMPLEX 1")
                        || !text.contains("#define PETSC_USE_REAL_DOUBLE 1")
                    {
                        panic!(
                            "{}: monofrac's PETSc bindings need 32-bit indices and real double \
                             scalars (Debian: petsc-dev, library petsc_real)",
                            conf.display()
                        );
                    }
                }
            }
        }
        Err(e) => {
            panic!(
                "feature `petsc` needs the system PETSc through pkg-config (name `PETSc`).\n\
                 On Debian/Ubuntu: apt-get install pkg-config petsc-dev\n\
                 (or point PKG_CONFIG_PATH at the folder holding PETSc.pc)\n\
                 pkg-config said: {e}"
            );
        }
    }
}
