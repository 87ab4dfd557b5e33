//! In-process cost of the plant FMU's Model Exchange right-hand side: `fmi2SetTime`,
//! `fmi2SetContinuousStates` and `fmi2GetDerivatives` at a new time and new states (one
//! dynamics evaluation: arm terms at the new joint motion, the 6x6 solve), and
//! `fmi2GetDerivatives` alone at unchanged time (the arm terms are cached per joint motion,
//! as in the RK4), beside the Co-Simulation `fmi2DoStep` of 1 ms (4 RK4 stages per internal
//! step). The arm moves from the start (`arm_t0 = -1`), so every new time has new arm terms.
//!
//! ```text
//! cargo run --release -p fmu-plant --example bench_get_derivatives
//! ```

use fmi2_conformance::{Fmu, bench, model_exchange};

fn main() {
    let fmu = Fmu::new(fmu_plant::fmi2_api(), fmu_plant::fmi2_descriptions().remove(0).expect("model description"));
    let instance = model_exchange::continuous_time_instance_with(&fmu, &[("arm_t0", -1.0)]);
    let cost = model_exchange::measure_derivatives(&instance, 1e-4);
    println!(
        "AerialManipulator ME fmi2SetTime + fmi2SetContinuousStates + fmi2GetDerivatives: {:.0} ns \
         (median of 100 batches of 1000 calls, a new time each)",
        cost.set_time_states_derivatives
    );
    println!("AerialManipulator ME fmi2GetDerivatives alone (same time and states): {:.0} ns", cost.derivatives_only);
    bench::print_do_step_cost("AerialManipulator CS", &bench::measure_do_step(&fmu));
}
