//! Links the system PETSc when the `petsc` feature is on; does nothing otherwise, so the default
//! build needs only cargo.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    #[cfg(feature = "petsc")]
    petsc();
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
