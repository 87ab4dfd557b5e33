//! Compiles the C-variadic logger callback (Rust cannot define C-variadic functions on stable).
fn main() {
    println!("cargo:rerun-if-changed=src/logger.c");
    cc::Build::new().file("src/logger.c").warnings(true).compile("fmi2_conformance_logger");
}
