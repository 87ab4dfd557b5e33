//! The FMU-compute floor of the Rust master's loop (issue 23), on the closed loop's own
//! inputs: each FMU replays the input values it was given at every step of one 40 s closed-loop
//! run on fresh instances, 5 times (`load::REPLAYS`); a figure is the fastest replay's total
//! over the steps, less the same fmi2SetReal calls timed alone (the loop's mean per step: the
//! step costs about twice as much once the arm moves, at 10 s). `scripts/bench` passes the
//! figures to `fmu-master bench --do-step-ns`, which takes its fastest of 5 loops.
//!
//! ```text
//! cargo run --release -p fmu-load --example bench_floor
//! ```

use fmu_load::load;

fn main() {
    let plant = load::fmu("AerialManipulator");
    let steps = (plant.description.info.default_experiment.stop_time / plant.step_size()).round() as usize;
    println!("{steps} steps of {} s, each FMU replaying its closed-loop inputs on a fresh instance", plant.step_size());
    for name in ["Foftsmc", "Ftsmc", "Pid"] {
        let controller = load::fmu(name);
        let floor = load::do_step_floor(&plant, &controller, steps);
        for (who, cost) in [("plant", floor.plant), (name, floor.controller)] {
            assert!(cost.same_bits, "{who}: the replay did not reproduce the closed loop's outputs");
            println!(
                "{name} loop: {who} fmi2DoStep on closed-loop inputs: {:.0} ns (set+doStep {:.0} ns, set alone {:.0} ns; outputs bit-identical to the loop's)",
                cost.do_step_ns, cost.set_and_step_ns, cost.set_only_ns
            );
        }
    }
}
