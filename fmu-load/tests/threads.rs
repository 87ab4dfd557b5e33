//! Instances stepped in 4 threads give the bits of the same instances stepped in one thread:
//! plant + Foftsmc closed loops, and each other model alone.

use fmu_load::load;

#[test]
fn four_threads_give_the_bits_of_one() {
    let fmus = load::fmus();
    let plant = load::fmu("AerialManipulator");
    let foftsmc = load::fmu("Foftsmc");
    let (jobs, steps) = (8, 2_000);
    let (one, four, _, _) =
        load::sequential_and_threaded(jobs, 4, |k| load::closed_loop_job(&plant, &foftsmc, k, steps));
    assert_eq!(one, four, "plant + Foftsmc: 4 threads differ from 1");
    // The jobs differ (7 k fewer steps each), so a mix-up between threads would show.
    assert_ne!(one[0], one[1]);
    for fmu in fmus.iter().filter(|f| f.description.info.model_identifier != "AerialManipulator") {
        let name = fmu.description.info.model_identifier;
        let (one, four, _, _) = load::sequential_and_threaded(jobs, 4, |k| load::standalone_job(fmu, k, steps));
        assert_eq!(one, four, "{name}: 4 threads differ from 1");
    }
}
