//! Bounds of the FMUs under load, from the allocator's counts (never from time): live
//! instances give back every byte, FMU-state cycles and a long closed-loop flight hold the heap
//! flat, and the fractional memory's serialized size stops growing. The counts are this
//! thread's (see `live_memory`).

use fmu_load::live_memory::{self, LiveMemory};
use fmu_load::load;

#[global_allocator]
static ALLOCATOR: LiveMemory = LiveMemory;

#[test]
fn memory_returns_to_its_start_and_stays_flat_under_load() {
    assert!(live_memory::installed(), "LiveMemory is not the global allocator");
    let fmus = load::fmus();
    assert_eq!(fmus.len(), 6);

    // 1 000 live instances of each model: every byte and block comes back.
    for fmu in &fmus {
        let name = fmu.description.info.model_identifier;
        let r = load::many_instances(fmu, 1_000);
        assert!(r.bytes_per_instance > 0.0, "{name}: no heap per instance measured");
        assert_eq!((r.bytes_left, r.blocks_left), (0, 0), "{name}: heap left after freeing 1000 instances");
    }

    // FMU-state cycles: as many frees as allocations, the same live bytes.
    for fmu in &fmus {
        let name = fmu.description.info.model_identifier;
        let instance = fmu.instantiate("states");
        instance.initialize();
        let r = load::state_cycles(&instance, 300);
        assert!(r.serialized_bytes > 0, "{name}");
        assert_eq!(r.after.live_bytes, r.before.live_bytes, "{name}: heap grew over state cycles");
        assert_eq!(
            r.after.allocations - r.before.allocations,
            r.after.frees - r.before.frees,
            "{name}: allocations and frees differ over state cycles"
        );
    }

    // Closed loop, plant + Foftsmc: from 20 s of flight on, the heap and the controller's
    // serialized state (its bounded fractional memory) no longer grow. (The state's step
    // counters are postcard varints: they gain a byte at 2^14 steps, 16.4 s, and 2^21 steps,
    // 35 min; the benchmark's 10^7 steps show both.)
    let plant = load::fmu("AerialManipulator");
    let foftsmc = load::fmu("Foftsmc");
    let mut system = load::ClosedLoop::new(&plant, &foftsmc, "flight");
    // The first fmi2GetFMUstate keeps its bookkeeping: once, before the counts.
    system.controller_state_size();
    let blocks = load::long_run(&mut system, 5, 10_000);
    let settled = blocks[1];
    for b in &blocks[2..] {
        assert_eq!(
            (b.memory.live_bytes, b.memory.live_blocks()),
            (settled.memory.live_bytes, settled.memory.live_blocks()),
            "heap grew between t = {} s and t = {} s",
            settled.end_time,
            b.end_time
        );
        assert_eq!(
            b.controller_state_size, settled.controller_state_size,
            "fractional memory grew at t = {} s",
            b.end_time
        );
    }
    let z = system.plant.get_real(&[plant.vr("z")]).unwrap()[0];
    assert!((z + 1.0).abs() < 0.05, "the closed loop does not hover at z = -1 m after 50 s: z = {z}");
}
