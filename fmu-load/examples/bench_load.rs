//! The FMUs under load (issue 22, item 4), in-process through the FMI 2.0 C ABI: memory and
//! time per live instance, 4-thread stepping vs one thread, a long closed-loop flight, FMU-state
//! cycles. Figures of one run on a shared machine: read the spread, not one digit.
//!
//! ```text
//! cargo run --release -p fmu-load --example bench_load [-- --instances 10000 --thread-steps 1000000 --long-steps 10000000 --state-cycles 100000]
//! ```

use fmu_load::live_memory::{self, LiveMemory};
use fmu_load::load;

#[global_allocator]
static ALLOCATOR: LiveMemory = LiveMemory;

fn arg(name: &str, default: usize) -> usize {
    let args: Vec<String> = std::env::args().collect();
    args.iter()
        .position(|a| a == name)
        .map(|i| args.get(i + 1).and_then(|v| v.parse::<f64>().ok()).expect("a number after the option") as usize)
        .unwrap_or(default)
}

fn mib(bytes: f64) -> f64 {
    bytes / (1024.0 * 1024.0)
}

fn main() {
    let instances = arg("--instances", 10_000);
    let thread_steps = arg("--thread-steps", 1_000_000);
    let long_steps = arg("--long-steps", 10_000_000);
    let state_cycles = arg("--state-cycles", 100_000);
    let threads = 4;
    assert!(live_memory::installed());
    let fmus = load::fmus();

    // fmi2Instantiate finds the model by its GUID, in each listed model's description; the
    // descriptions are built on the first instantiation and kept (ModelEntry::description), so
    // only the first instance of a process pays for them.
    let describe_us = |describe: fn() -> Result<fmi_core::ModelDescription, fmi_core::DescriptionError>| {
        let start = std::time::Instant::now();
        for _ in 0..100 {
            std::hint::black_box(describe().expect("description"));
        }
        start.elapsed().as_secs_f64() * 1e6 / 100.0
    };
    use fmi_core::describe;
    let describe_costs = [
        ("AerialManipulator", describe_us(describe::<aerial_manipulator::fmu::AerialManipulatorFmu>), "fmu-plant"),
        ("Foftsmc", describe_us(describe::<controllers::fmu::FoftsmcFmu>), "fmu-controller"),
        ("Ftsmc", describe_us(describe::<controllers::fmu::FtsmcFmu>), "fmu-controller"),
        ("Pid", describe_us(describe::<controllers::fmu::PidFmu>), "fmu-controller"),
        ("Sensors", describe_us(describe::<sensors::Sensors>), "fmu-sensors"),
        ("Oscillator", describe_us(describe::<oscillator::Oscillator>), "fmu-example"),
    ];
    println!("-- one model description (built once per process, on the first fmi2Instantiate of its library)");
    for (name, us, library) in &describe_costs {
        println!("{name:<18} {us:>7.1} us ({library})");
    }

    println!(
        "-- {instances} live instances of each model (instantiated, initialized; heap from the allocator's counts)"
    );
    for fmu in &fmus {
        let r = load::many_instances(fmu, instances);
        let n = r.count as f64;
        println!(
            "{:<18} {:>8.0} B/instance in {:>5.1} blocks (RSS {}), instantiate {:>6.2} us, initialize {:>6.2} us, free {:>6.2} us per instance; after freeing all: {} B, {} blocks left",
            fmu.description.info.model_identifier,
            r.bytes_per_instance,
            r.blocks_per_instance,
            r.rss_per_instance.map_or("n/a".into(), |b| format!("{b:.0} B/instance")),
            r.instantiate.as_secs_f64() * 1e6 / n,
            r.initialize.as_secs_f64() * 1e6 / n,
            r.free.as_secs_f64() * 1e6 / n,
            r.bytes_left,
            r.blocks_left,
        );
    }

    let plant = load::fmu("AerialManipulator");
    let foftsmc = load::fmu("Foftsmc");
    println!("-- {threads} threads vs 1: {thread_steps} steps in total per model, 16 instances each stepping its own");
    let jobs = 16;
    let per_job = thread_steps / jobs;
    let report = |name: &str,
                  seq: Vec<Vec<u64>>,
                  par: Vec<Vec<u64>>,
                  t1: std::time::Duration,
                  t4: std::time::Duration| {
        println!(
            "{name:<18} 1 thread {:>6.2} s, {threads} threads {:>6.2} s: throughput x{:.2}; results bit-identical: {}",
            t1.as_secs_f64(),
            t4.as_secs_f64(),
            t1.as_secs_f64() / t4.as_secs_f64(),
            seq == par
        );
    };
    let (seq, par, t1, t4) =
        load::sequential_and_threaded(jobs, threads, |k| load::closed_loop_job(&plant, &foftsmc, k, per_job));
    report("plant+Foftsmc loop", seq, par, t1, t4);
    for fmu in fmus.iter().filter(|f| f.description.info.model_identifier != "AerialManipulator") {
        let (seq, par, t1, t4) =
            load::sequential_and_threaded(jobs, threads, |k| load::standalone_job(fmu, k, per_job));
        report(fmu.description.info.model_identifier, seq, par, t1, t4);
    }

    let block = (long_steps / 10).max(1);
    println!(
        "-- closed loop, plant + Foftsmc: {} steps of {} s ({:.2} h simulated), in 10 blocks",
        block * 10,
        plant.step_size(),
        (block * 10) as f64 * plant.step_size() / 3600.0
    );
    let mut system = load::ClosedLoop::new(&plant, &foftsmc, "long");
    let start = live_memory::snapshot();
    let early_size = {
        for _ in 0..((5.0 / plant.step_size()) as usize).min(block) {
            system.step();
        }
        system.controller_state_size()
    };
    let blocks = load::long_run(&mut system, 10, block);
    for b in &blocks {
        println!(
            "t = {:>9.1} s: {:>6.0} ns/step, heap {:>+8} B / {:>+5} blocks since the start, RSS {:.1} MiB, controller state {} B",
            b.end_time,
            b.ns_per_step,
            b.memory.live_bytes - start.live_bytes,
            b.memory.live_blocks() - start.live_blocks(),
            mib(b.rss.unwrap_or(0) as f64),
            b.controller_state_size
        );
    }
    let (first, last) = (blocks[0], blocks[blocks.len() - 1]);
    println!(
        "first vs last block: {:.0} vs {:.0} ns/step (x{:.3}); heap growth {} B, {} blocks; controller state {} B at t = 5 s, {} B at the end",
        first.ns_per_step,
        last.ns_per_step,
        last.ns_per_step / first.ns_per_step,
        last.memory.live_bytes - first.memory.live_bytes,
        last.memory.live_blocks() - first.memory.live_blocks(),
        early_size,
        last.controller_state_size
    );
    let z = system.plant.get_real(&[plant.vr("z")]).expect("z")[0];
    println!("plant z at the end: {z:.4} m (flying, not tipped over)");
    drop(system);

    println!("-- {state_cycles} cycles of get, set, serialize, deserialize, set, free (both) FMU state");
    for fmu in &fmus {
        let instance = fmu.instantiate("states");
        instance.initialize();
        let r = load::state_cycles(&instance, state_cycles);
        println!(
            "{:<18} {:>5.2} us/cycle, state {} B; heap before {} B, after {} B ({:+}); {} allocations, {} frees",
            fmu.description.info.model_identifier,
            r.elapsed.as_secs_f64() * 1e6 / state_cycles as f64,
            r.serialized_bytes,
            r.before.live_bytes,
            r.after.live_bytes,
            r.after.live_bytes - r.before.live_bytes,
            r.after.allocations - r.before.allocations,
            r.after.frees - r.before.frees
        );
    }
}
