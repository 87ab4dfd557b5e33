//! The controllers' outputs change only in fmi2DoStep (they declare no feedthrough: every
//! output's dependency list is empty): setting every input, to values that would change the
//! command, leaves every output's bits as they were until the next step, which changes them.

use fmi_core::{BaseType, Causality};
use fmi2_conformance::{Fmu, OK, bits};

fn fmu(identifier: &str) -> Fmu {
    let description = fmu_controller::fmi2_descriptions()
        .into_iter()
        .map(|d| d.unwrap())
        .find(|d| d.info.model_identifier == identifier)
        .unwrap();
    Fmu::new(fmu_controller::fmi2_api(), description)
}

fn outputs_change_only_in_do_step(identifier: &str) {
    let fmu = fmu(identifier);
    assert!(fmu.description.output_dependencies.iter().all(Vec::is_empty), "{identifier} declares a feedthrough");
    let outputs = fmu.value_references(BaseType::Float64, Some(Causality::Output));
    let inputs = fmu.value_references(BaseType::Float64, Some(Causality::Input));
    assert!(!outputs.is_empty() && !inputs.is_empty());
    let h = fmu.step_size();
    let i = fmu.instantiate("outputs");
    i.initialize();
    let mut t = 0.0;
    for round in 0..3 {
        // A flight-like input vector that differs every round (and from the start values).
        let values: Vec<f64> = (0..inputs.len()).map(|k| 0.01 * (k as f64 + 1.0) * (round as f64 + 1.0)).collect();
        let before = i.get_real(&outputs).unwrap();
        assert_eq!(i.set_real(&inputs, &values), OK, "{:?}", i.log_entries());
        let after_set = i.get_real(&outputs).unwrap();
        assert_eq!(
            bits(&[after_set]),
            bits(std::slice::from_ref(&before)),
            "{identifier}: an output moved in fmi2SetReal"
        );
        assert_eq!(i.do_step(t, h), OK, "{:?}", i.log_entries());
        t += h;
        let after_step = i.get_real(&outputs).unwrap();
        assert_ne!(bits(&[after_step]), bits(&[before]), "{identifier}: round {round}: no output moved in fmi2DoStep");
    }
}

#[test]
fn foftsmc_outputs_change_only_in_do_step() {
    outputs_change_only_in_do_step("Foftsmc");
}

#[test]
fn ftsmc_outputs_change_only_in_do_step() {
    outputs_change_only_in_do_step("Ftsmc");
}

#[test]
fn pid_outputs_change_only_in_do_step() {
    outputs_change_only_in_do_step("Pid");
}
