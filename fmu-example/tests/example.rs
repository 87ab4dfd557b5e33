//! Example-specific checks through the C ABI: model faults are contained, and the model is
//! accurate against its closed form.

use fmi_core::{BaseType, describe};
use fmi2_conformance::{ERROR, Fmu, OK};
use oscillator::Oscillator;

fn fmu() -> Fmu {
    Fmu::new(fmu_example::fmi2_api(), describe::<Oscillator>().unwrap())
}

fn instance_with_fault(fmu: &Fmu, fault: i32) -> fmi2_conformance::Instance<'_> {
    let i = fmu.instantiate("faulty");
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.enter_initialization(), OK);
    assert_eq!(i.set_integer(&[fmu.vr("fault_injection")], &[fault]), OK);
    assert_eq!(i.set_real(&[fmu.vr("fault_time")], &[0.045]), OK);
    assert_eq!(i.exit_initialization(), OK);
    i
}

#[test]
fn a_panic_in_model_code_is_an_error_and_the_host_survives() {
    let fmu = fmu();
    let i = instance_with_fault(&fmu, 1);
    i.run(0.0, 0.01, 4);
    assert_eq!(i.do_step(0.04, 0.01), ERROR);
    assert!(i.logged("panic in model code: injected panic"), "{:?}", i.log_entries());
    // The instance is in Error: stepping is refused, reading is allowed (for diagnosis), and
    // fmi2Reset, which replaces all model data, makes it usable again.
    assert_eq!(i.do_step(0.05, 0.01), ERROR);
    assert!(i.get_real(&[fmu.vr("x")]).is_ok());
    assert_eq!(i.reset(), OK);
    assert_eq!(i.set_integer(&[fmu.vr("fault_injection")], &[0]), OK);
    i.initialize();
    assert_eq!(i.do_step(0.0, 0.01), OK);
    // A second instance in the same process is unaffected.
    let healthy = fmu.instantiate("healthy");
    healthy.initialize();
    assert_eq!(healthy.do_step(0.0, 0.01), OK);
}

#[test]
fn a_non_finite_state_is_an_error_with_a_message() {
    let fmu = fmu();
    let i = instance_with_fault(&fmu, 2);
    i.run(0.0, 0.01, 4);
    assert_eq!(i.do_step(0.04, 0.01), ERROR);
    assert!(i.logged("not finite"), "{:?}", i.log_entries());
    // fmi2Reset recovers from the Error state.
    assert_eq!(i.reset(), OK);
}

#[test]
fn a_model_error_is_reported_and_rollback_recovers() {
    let fmu = fmu();
    let i = instance_with_fault(&fmu, 3);
    let mut state = std::ptr::null_mut();
    assert_eq!(i.get_state(&mut state), OK);
    i.run(0.0, 0.01, 4);
    assert_eq!(i.do_step(0.04, 0.01), ERROR);
    assert!(i.logged("injected model error at t = 0.04"), "{:?}", i.log_entries());
    assert_eq!(i.set_state(state), OK, "fmi2SetFMUstate is allowed in the Error state");
    assert_eq!(i.do_step(0.0, 0.01), OK);
}

#[test]
fn undamped_oscillation_matches_the_closed_form() {
    // m = 1, k = 4, x0 = 1: x(t) = cos(2 t), v(t) = -2 sin(2 t).
    let fmu = fmu();
    let i = fmu.instantiate("closed-form");
    i.initialize();
    let h = 0.01;
    let mut t = 0.0;
    let (x, v) = (fmu.vr("x"), fmu.vr("v"));
    for _ in 0..500 {
        assert_eq!(i.do_step(t, h), OK);
        t += h;
        let state = i.get_real(&[x, v]).unwrap();
        assert!((state[0] - libm::cos(2.0 * t)).abs() < 1e-11, "x({t}) = {}", state[0]);
        assert!((state[1] + 2.0 * libm::sin(2.0 * t)).abs() < 1e-11, "v({t}) = {}", state[1]);
    }
    let steps = i.get_integer(&fmu.value_references(BaseType::Int32, Some(fmi_core::Causality::Output))).unwrap();
    assert_eq!(steps, vec![5000], "10 internal RK4 steps of 1 ms per 10 ms communication step");
}

#[test]
fn resource_locations_are_decoded() {
    use fmi_core::resource_directory;
    use std::path::PathBuf;
    assert_eq!(resource_directory("file:///tmp/a%20b/res"), Some(PathBuf::from("/tmp/a b/res")));
    assert_eq!(resource_directory("file:/tmp/x"), Some(PathBuf::from("/tmp/x")));
    assert_eq!(resource_directory("file://localhost/tmp/x"), Some(PathBuf::from("/tmp/x")));
    assert_eq!(resource_directory("http://example.org/x"), None);
}

#[test]
fn a_well_formed_state_with_an_out_of_range_parameter_is_rejected() {
    // An edited blob with a valid checksum: max_internal_step = -1 (declared range [1e-6, 1]).
    let fmu = fmu();
    let i = fmu.instantiate("tamper");
    i.initialize();
    let mut state = std::ptr::null_mut();
    assert_eq!(i.get_state(&mut state), OK);
    let mut bytes = i.serialize(state).unwrap();
    let pattern = 1e-3f64.to_le_bytes();
    let at = bytes.windows(8).position(|w| w == pattern).expect("max_internal_step in the blob");
    bytes[at..at + 8].copy_from_slice(&(-1.0f64).to_le_bytes());
    let body = bytes.len() - 4;
    let crc = fmi2_conformance::crc32(&bytes[..body]);
    bytes[body..].copy_from_slice(&crc.to_le_bytes());
    let checker = fmu.instantiate("checker");
    assert_eq!(checker.deserialize(&bytes), Err(ERROR));
    assert!(
        checker.logged("'max_internal_step' = -1 is not finite or outside its declared range"),
        "{:?}",
        checker.log_entries()
    );
}

#[test]
fn a_model_entry_builds_its_description_once_and_keeps_it() {
    // fmi2Instantiate / fmi3Instantiate* compare the GUID against this kept description.
    static ENTRY: fmi_core::ModelEntry = fmi_core::ModelEntry::of::<Oscillator>();
    let first = ENTRY.description().expect("description");
    let second = ENTRY.description().expect("description");
    assert!(std::ptr::eq(first, second), "the second call built another description");
    assert_eq!(first.guid, describe::<Oscillator>().expect("description").guid);
    assert_eq!(ENTRY.guid().expect("guid"), first.guid);
    // Many instances: each one is found through the kept description.
    let fmu = fmu();
    let instances: Vec<_> = (0..100).map(|k| fmu.instantiate(&format!("kept{k}"))).collect();
    assert!(instances.iter().all(|i| !i.c.is_null()));
}

#[test]
fn an_input_without_a_range_takes_every_finite_value_and_a_refused_set_writes_nothing() {
    let fmu = fmu();
    let force = fmu.vr("force");
    for x in [f64::MAX, -f64::MAX, f64::MIN_POSITIVE, -0.0] {
        let i = fmu.instantiate("finite");
        i.initialize();
        assert_eq!(i.set_real(&[force], &[x]), OK, "{x}: {:?}", i.log_entries());
        assert_eq!(i.get_real(&[force]).unwrap()[0].to_bits(), x.to_bits());
    }
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let i = fmu.instantiate("non-finite");
        i.initialize();
        assert_eq!(i.set_real(&[force], &[1.5]), OK);
        assert_eq!(i.set_real(&[force], &[bad]), ERROR, "{bad} accepted");
        assert!(i.logged("must be finite"), "{:?}", i.log_entries());
        assert_eq!(i.get_real(&[force]).unwrap(), [1.5], "a refused set wrote {bad}");
    }
    // A call that fails on its second value leaves the first unwritten too.
    let i = fmu.instantiate("atomic");
    i.initialize();
    assert_eq!(i.set_real(&[force], &[1.5]), OK);
    assert_eq!(i.set_real(&[force, fmu.vr("x")], &[2.0, 0.0]), ERROR);
    assert!(i.logged("cannot be set"), "{:?}", i.log_entries());
    assert_eq!(i.get_real(&[force]).unwrap(), [1.5]);
}
