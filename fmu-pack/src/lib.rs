//! `fmu-pack`: writes the modelDescription.xml of every FMU of the workspace and zips the FMUs.
//!
//! - [`registry`]: which FMUs the workspace produces (library crate + model types);
//! - [`fmi2_xml`]: the FMI 2.0 modelDescription.xml from `fmi_core::describe`;
//! - [`fmi3_xml`]: the FMI 3.0 modelDescription.xml from the same description;
//! - [`archive`]: the reproducible FMU zip archive, one binary per platform;
//! - [`platforms`]: the platforms the FMUs carry binaries for, and the toolchain of each;
//! - [`documentation`]: `documentation/index.html` and the licenses inside each FMU;
//! - [`descriptions`]: the committed `modelDescription/` folder (write, drift check);
//! - [`workspace`]: workspace root, cargo build, target directory;
//! - [`cross_check`]: the FMI Cross-Check packages (references computed from the models).
//!
//! The command line is in `main.rs`.

pub mod archive;
pub mod cross_check;
pub mod descriptions;
pub mod documentation;
pub mod fmi2_xml;
pub mod fmi3_xml;
pub mod platforms;
pub mod registry;
pub mod workspace;
