//! The FMU-compute floor's replay (`load::do_step_floor`, printed by `examples/bench_floor.rs`)
//! computes what the closed loop computed: each replayed FMU ends with the loop's output bits.
//! (Its times are printed by the benchmark, never checked here.)

use fmu_load::load;

#[test]
fn replayed_inputs_reproduce_the_closed_loop_bit_for_bit() {
    let plant = load::fmu("AerialManipulator");
    for name in ["Foftsmc", "Ftsmc", "Pid"] {
        let floor = load::do_step_floor(&plant, &load::fmu(name), 2500);
        assert!(floor.plant.same_bits, "plant replay in the {name} loop");
        assert!(floor.controller.same_bits, "{name} replay");
        assert!(floor.plant.set_and_step_ns > 0.0 && floor.controller.set_and_step_ns > 0.0);
    }
}
