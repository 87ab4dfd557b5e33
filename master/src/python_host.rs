//! FMUs that leave the Python C API to their host: PythonFMU (FMI 2.0) and PythonFMU3 (FMI 3.0)
//! export a library whose Python symbols (`Py_Initialize`, `_Py_NoneStruct`, ...) are undefined,
//! to be resolved in the importing process. A Python process (FMPy, the native engine) has them;
//! this master, a plain executable, loads libpython into its global symbol namespace the first
//! time an FMU fails to load for want of them, then loads the FMU again.
//!
//! Which libpython: `FMU_MASTER_LIBPYTHON` (a path) when set, else the one of the interpreter
//! `FMU_MASTER_PYTHON` or `python3` on the PATH (its `sysconfig` `LIBDIR`/`INSTSONAME`), so the
//! FMU runs in the same Python as the environment it was built in.

use std::ffi::CString;
use std::path::PathBuf;
use std::process::Command;
use std::sync::OnceLock;

/// Whether a load failure is an undefined Python C API symbol.
pub fn is_missing_python(message: &str) -> bool {
    message.contains("undefined symbol: _Py") || message.contains("undefined symbol: Py")
}

/// libpython in the process's global namespace (loaded once; Ok(path) thereafter).
pub fn ensure_libpython() -> Result<PathBuf, String> {
    static LOADED: OnceLock<Result<PathBuf, String>> = OnceLock::new();
    LOADED.get_or_init(|| load_global(&libpython_path()?)).clone()
}

fn libpython_path() -> Result<PathBuf, String> {
    if let Some(path) = std::env::var_os("FMU_MASTER_LIBPYTHON") {
        return Ok(PathBuf::from(path));
    }
    let python = std::env::var_os("FMU_MASTER_PYTHON").unwrap_or_else(|| "python3".into());
    let script = "import os, sysconfig as s; v = s.get_config_var; \
                  print(os.path.join(v('LIBDIR') or '', v('INSTSONAME') or v('LDLIBRARY') or ''))";
    let out = Command::new(&python).args(["-c", script]).output().map_err(|e| {
        format!(
            "cannot run {} to find libpython: {e} (set FMU_MASTER_PYTHON or FMU_MASTER_LIBPYTHON)",
            python.to_string_lossy()
        )
    })?;
    if !out.status.success() {
        return Err(format!("{} failed: {}", python.to_string_lossy(), String::from_utf8_lossy(&out.stderr).trim()));
    }
    let path = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    if !path.is_file() {
        return Err(format!(
            "{} is a Python without a shared libpython ({} does not exist): set FMU_MASTER_LIBPYTHON",
            python.to_string_lossy(),
            path.display()
        ));
    }
    Ok(path)
}

#[allow(unsafe_code)]
fn load_global(path: &std::path::Path) -> Result<PathBuf, String> {
    let c_path =
        CString::new(path.as_os_str().as_encoded_bytes()).map_err(|_| "libpython path has a NUL".to_owned())?;
    // SAFETY: dlopen with a valid NUL-terminated path; the handle is never closed, so the
    // symbols stay for the process's lifetime. libpython's constructors run no Python code.
    let handle = unsafe { libc::dlopen(c_path.as_ptr(), libc::RTLD_NOW | libc::RTLD_GLOBAL) };
    if handle.is_null() {
        // SAFETY: dlerror returns NULL or a valid C string owned by the loader.
        let reason = unsafe {
            let e = libc::dlerror();
            if e.is_null() {
                "unknown error".to_owned()
            } else {
                std::ffi::CStr::from_ptr(e).to_string_lossy().into_owned()
            }
        };
        return Err(format!("cannot load {}: {reason}", path.display()));
    }
    Ok(path.to_path_buf())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recognises_the_loader_message_of_a_pythonfmu_library() {
        assert!(is_missing_python("/tmp/x/binaries/linux64/PdHover.so: undefined symbol: _Py_NoneStruct"));
        assert!(is_missing_python("libfoo.so: undefined symbol: PyLong_FromLong"));
        assert!(!is_missing_python("libfoo.so: undefined symbol: fmi2GetReal"));
        assert!(!is_missing_python("cannot open shared object file"));
    }
}
