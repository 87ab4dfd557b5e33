//! An importer bug the standard forbids, run once under ThreadSanitizer (docs/verification.md,
//! "Threads"): two threads call fmi2DoStep and fmi2GetReal on ONE instance at the same time.
//! The FMU neither locks nor detects it (fmi_abi::Handle::from_raw hands each call a `&mut`
//! to the instance), so this is a data race: ThreadSanitizer reports it. Not a test: it has
//! undefined behaviour by design.
#![allow(unsafe_code)]

use std::ffi::CString;

#[derive(Clone, Copy)]
struct Shared(*mut std::ffi::c_void);
// SAFETY: deliberately not safe; that is the point of this program.
unsafe impl Send for Shared {}

fn main() {
    let api = fmu_example::fmi2_api();
    let description = fmu_example::fmi2_descriptions().remove(0).expect("description");
    let guid = CString::new(description.guid.clone()).unwrap();
    let c = unsafe {
        (api.instantiate)(
            c"one".as_ptr(),
            fmi2::types::fmi2CoSimulation,
            guid.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0,
        )
    };
    assert!(!c.is_null());
    unsafe {
        (api.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0);
        (api.enter_initialization_mode)(c);
        (api.exit_initialization_mode)(c);
    }
    let shared = Shared(c);
    // Each thread steps from the instance's time and reads every Real: both write the
    // instance's time and state, both read the outputs.
    let vr: Vec<u32> = description
        .variables
        .iter()
        .filter(|v| v.base_type == fmi_core::BaseType::Float64)
        .map(|v| v.value_reference)
        .collect();
    // Both threads start together (a Barrier: std's, which ThreadSanitizer does not see).
    let start = std::sync::Arc::new(std::sync::Barrier::new(2));
    let work = move |c: Shared, start: std::sync::Arc<std::sync::Barrier>| {
        let mut values = vec![0.0; vr.len()];
        let mut ok = 0;
        start.wait();
        for _ in 0..20_000 {
            let mut now = 0.0;
            unsafe {
                (api.get_real_status)(c.0, fmi2::types::fmi2LastSuccessfulTime, &mut now);
                ok += ((api.do_step)(c.0, now, 1e-3, 0) == 0) as usize;
                (api.get_real)(c.0, vr.as_ptr(), vr.len(), values.as_mut_ptr());
            }
        }
        (ok, values[0])
    };
    let (other, other_start) = (work.clone(), start.clone());
    let thread = std::thread::spawn(move || other(shared, other_start));
    let mine = work(shared, start);
    let theirs = thread.join().unwrap();
    println!("successful steps (value): this thread {mine:?}, the other {theirs:?}");
    unsafe { (api.free_instance)(c) };
}
