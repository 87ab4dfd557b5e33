//! The load scenarios, shared by the benchmark (which prints times) and the bounds tests
//! (which check allocator counts and bits).

use std::ffi::c_void;
use std::time::{Duration, Instant};

use fmi_core::{BaseType, Causality};
use fmi2::types::*;
use fmi2_conformance::{Fmu, Instance, OK};

use crate::live_memory::{self, Snapshot};

/// Every shipped model, each served by this crate's library.
pub fn fmus() -> Vec<Fmu> {
    crate::fmi2_descriptions().into_iter().map(|d| Fmu::new(crate::fmi2_api(), d.expect("model description"))).collect()
}

/// The model named `identifier`.
pub fn fmu(identifier: &str) -> Fmu {
    fmus()
        .into_iter()
        .find(|f| f.description.info.model_identifier == identifier)
        .unwrap_or_else(|| panic!("no model {identifier}"))
}

/// Live instances of one model: the heap they hold and the time to create and free them.
#[derive(Debug, Clone, Copy)]
pub struct ManyInstances {
    pub count: usize,
    /// Heap held by the live, initialized instances, from the allocator's counts.
    pub bytes_per_instance: f64,
    pub blocks_per_instance: f64,
    /// Resident set size growth per live instance (None off Linux).
    pub rss_per_instance: Option<f64>,
    pub instantiate: Duration,
    pub initialize: Duration,
    pub free: Duration,
    /// Counts after freeing them all minus counts before the first.
    pub bytes_left: i64,
    pub blocks_left: i64,
}

/// Instantiates `count` instances of `fmu` (raw C calls, no logger: the importer's own
/// per-instance data stays out of the counts), initializes each, then frees them all.
pub fn many_instances(fmu: &Fmu, count: usize) -> ManyInstances {
    let api = &fmu.api;
    let callbacks = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut::<c_void>(),
    };
    let guid = fmu.guid();
    let name = c"load";
    let resources = c"file:///tmp/fmu%20resources/";
    let instantiate = || {
        // SAFETY: valid C strings; `callbacks` outlives every instance (freed below).
        let c = unsafe {
            (api.instantiate)(name.as_ptr(), fmi2CoSimulation, guid.as_ptr(), resources.as_ptr(), &callbacks, 0, 0)
        };
        assert!(!c.is_null(), "fmi2Instantiate failed");
        c
    };
    let initialize = |c: fmi2Component| {
        // SAFETY: live instance.
        unsafe {
            assert_eq!((api.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!((api.enter_initialization_mode)(c), OK);
            assert_eq!((api.exit_initialization_mode)(c), OK);
        }
    };
    // One instance first, so that one-time allocations of the library are not counted.
    let warm_up = instantiate();
    initialize(warm_up);
    // SAFETY: live instance, freed once.
    unsafe { (api.free_instance)(warm_up) };

    let mut handles = Vec::with_capacity(count);
    let rss_before = live_memory::rss_bytes();
    let before = live_memory::snapshot();
    let start = Instant::now();
    for _ in 0..count {
        handles.push(instantiate());
    }
    let instantiate_time = start.elapsed();
    let start = Instant::now();
    for &c in &handles {
        initialize(c);
    }
    let initialize_time = start.elapsed();
    let alive = live_memory::snapshot();
    let rss_alive = live_memory::rss_bytes();
    let start = Instant::now();
    for &c in &handles {
        // SAFETY: live instance, freed once.
        unsafe { (api.free_instance)(c) };
    }
    let free_time = start.elapsed();
    let after = live_memory::snapshot();
    drop(handles);
    let n = count as f64;
    ManyInstances {
        count,
        bytes_per_instance: (alive.live_bytes - before.live_bytes) as f64 / n,
        blocks_per_instance: (alive.live_blocks() - before.live_blocks()) as f64 / n,
        rss_per_instance: rss_before.zip(rss_alive).map(|(b, a)| (a as f64 - b as f64) / n),
        instantiate: instantiate_time,
        initialize: initialize_time,
        free: free_time,
        bytes_left: after.live_bytes - before.live_bytes,
        blocks_left: after.live_blocks() - before.live_blocks(),
    }
}

/// Real inputs of `dst` fed by the Real outputs of `src` with the same name.
#[derive(Debug, Clone)]
pub struct Wiring {
    pub from: Vec<u32>,
    pub to: Vec<u32>,
    buffer: Vec<f64>,
}

impl Wiring {
    pub fn by_name(src: &Fmu, dst: &Fmu) -> Self {
        let (mut from, mut to) = (Vec::new(), Vec::new());
        for input in dst.description.variables.iter() {
            if input.base_type != BaseType::Float64 || input.causality != Causality::Input {
                continue;
            }
            if let Some(output) =
                src.description.variables.iter().find(|v| {
                    v.name == input.name && v.base_type == BaseType::Float64 && v.causality == Causality::Output
                })
            {
                from.push(output.value_reference);
                to.push(input.value_reference);
            }
        }
        let buffer = vec![0.0; from.len()];
        Self { from, to, buffer }
    }

    /// Copies the outputs to the inputs (raw calls into fixed buffers: no allocation).
    pub fn transfer(&mut self, src: &Instance<'_>, dst: &Instance<'_>) {
        // SAFETY: live instances; arrays of the stated lengths.
        unsafe {
            assert_eq!(
                (src.fmu.api.get_real)(src.c, self.from.as_ptr(), self.from.len(), self.buffer.as_mut_ptr()),
                OK
            );
            assert_eq!((dst.fmu.api.set_real)(dst.c, self.to.as_ptr(), self.to.len(), self.buffer.as_ptr()), OK);
        }
    }
}

/// One plant flown by one controller, Gauss-Seidel at the plant's default step: controller
/// outputs -> plant inputs and plant outputs -> controller inputs, by name.
#[derive(Debug)]
pub struct ClosedLoop<'a> {
    pub plant: Instance<'a>,
    pub controller: Instance<'a>,
    to_plant: Wiring,
    to_controller: Wiring,
    pub t: f64,
    pub h: f64,
}

impl<'a> ClosedLoop<'a> {
    pub fn new(plant: &'a Fmu, controller: &'a Fmu, name: &str) -> Self {
        let to_plant = Wiring::by_name(controller, plant);
        let to_controller = Wiring::by_name(plant, controller);
        assert!(!to_plant.from.is_empty() && !to_controller.from.is_empty(), "no connections by name");
        let plant_instance = plant.instantiate(&format!("{name}.plant"));
        let controller_instance = controller.instantiate(&format!("{name}.controller"));
        plant_instance.initialize();
        controller_instance.initialize();
        let mut system = Self {
            plant: plant_instance,
            controller: controller_instance,
            to_plant,
            to_controller,
            t: 0.0,
            h: plant.step_size(),
        };
        system.to_controller.transfer(&system.plant, &system.controller);
        system
    }

    /// One communication step: controller, its outputs to the plant, plant, its outputs to
    /// the controller.
    pub fn step(&mut self) {
        let (t, h) = (self.t, self.h);
        assert_eq!(self.controller.do_step(t, h), OK, "controller at t = {t}: {:?}", self.controller.log_entries());
        self.to_plant.transfer(&self.controller, &self.plant);
        assert_eq!(self.plant.do_step(t, h), OK, "plant at t = {t}: {:?}", self.plant.log_entries());
        self.to_controller.transfer(&self.plant, &self.controller);
        self.t = t + h;
    }

    /// Bits of every Real output of both instances.
    pub fn output_bits(&self) -> Vec<u64> {
        let mut bits = Vec::new();
        for i in [&self.plant, &self.controller] {
            let outputs = i.fmu.value_references(BaseType::Float64, Some(Causality::Output));
            bits.extend(i.get_real(&outputs).expect("outputs").iter().map(|v| v.to_bits()));
        }
        bits
    }

    /// The controller's serialized FMU-state size [bytes] (its fractional memory included).
    pub fn controller_state_size(&self) -> usize {
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(self.controller.get_state(&mut state), OK);
        let mut size = 0usize;
        // SAFETY: live instance, its own state, writable size.
        let status =
            unsafe { (self.controller.fmu.api.serialized_fmu_state_size)(self.controller.c, state, &mut size) };
        assert_eq!(status, OK);
        assert_eq!(self.controller.free_state(&mut state), OK);
        size
    }
}

/// One block of a long closed-loop run.
#[derive(Debug, Clone, Copy)]
pub struct Block {
    pub end_time: f64,
    pub ns_per_step: f64,
    pub memory: Snapshot,
    pub controller_state_size: usize,
    pub rss: Option<u64>,
}

/// Runs `blocks` blocks of `block_steps` closed-loop steps, recording after each.
pub fn long_run(system: &mut ClosedLoop<'_>, blocks: usize, block_steps: usize) -> Vec<Block> {
    (0..blocks)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..block_steps {
                system.step();
            }
            let elapsed = start.elapsed();
            Block {
                end_time: system.t,
                ns_per_step: elapsed.as_nanos() as f64 / block_steps as f64,
                memory: live_memory::snapshot(),
                controller_state_size: system.controller_state_size(),
                rss: live_memory::rss_bytes(),
            }
        })
        .collect()
}

/// Heap counts around FMU-state cycles.
#[derive(Debug, Clone, Copy)]
pub struct StateCycles {
    pub cycles: usize,
    pub serialized_bytes: usize,
    pub before: Snapshot,
    pub after: Snapshot,
    pub elapsed: Duration,
}

/// `cycles` times: fmi2GetFMUstate, fmi2SetFMUstate, serialize, deserialize, set the
/// deserialized state, free both; one step between cycles so the state changes.
pub fn state_cycles(instance: &Instance<'_>, cycles: usize) -> StateCycles {
    let h = instance.fmu.step_size();
    let mut t = 0.0;
    let cycle = |t: &mut f64| -> usize {
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(instance.get_state(&mut state), OK);
        assert_eq!(instance.set_state(state), OK);
        let bytes = instance.serialize(state).expect("serialize");
        let mut restored = instance.deserialize(&bytes).expect("deserialize");
        assert_eq!(instance.set_state(restored), OK);
        assert_eq!(instance.free_state(&mut state), OK);
        assert_eq!(instance.free_state(&mut restored), OK);
        assert_eq!(instance.do_step(*t, h), OK, "{:?}", instance.log_entries());
        *t += h;
        bytes.len()
    };
    // First cycles outside the counts: one-time growth (buffers reaching capacity).
    for _ in 0..10 {
        cycle(&mut t);
    }
    let before = live_memory::snapshot();
    let start = Instant::now();
    let mut serialized_bytes = 0;
    for _ in 0..cycles {
        serialized_bytes = cycle(&mut t);
    }
    let elapsed = start.elapsed();
    StateCycles { cycles, serialized_bytes, before, after: live_memory::snapshot(), elapsed }
}

/// Independent jobs run one after another in one thread, then split over `threads` threads
/// (job k on thread k mod threads); returns each job's result from both and the two times.
pub fn sequential_and_threaded<R: Send>(
    jobs: usize,
    threads: usize,
    job: impl Fn(usize) -> R + Sync,
) -> (Vec<R>, Vec<R>, Duration, Duration) {
    let start = Instant::now();
    let sequential: Vec<R> = (0..jobs).map(&job).collect();
    let sequential_time = start.elapsed();
    let start = Instant::now();
    let mut threaded: Vec<(usize, R)> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads)
            .map(|thread| {
                let job = &job;
                s.spawn(move || (thread..jobs).step_by(threads).map(|k| (k, job(k))).collect::<Vec<_>>())
            })
            .collect();
        handles.into_iter().flat_map(|h| h.join().expect("thread")).collect()
    });
    let threaded_time = start.elapsed();
    threaded.sort_by_key(|(k, _)| *k);
    (sequential, threaded.into_iter().map(|(_, r)| r).collect(), sequential_time, threaded_time)
}

/// One closed-loop system (plant + `controller`) flown for `steps - 7 k` steps (so that the
/// jobs differ); the bits of all outputs at the end.
pub fn closed_loop_job(plant: &Fmu, controller: &Fmu, k: usize, steps: usize) -> Vec<u64> {
    let mut system = ClosedLoop::new(plant, controller, &format!("job{k}"));
    for _ in 0..steps.saturating_sub(7 * k) {
        system.step();
    }
    system.output_bits()
}

/// One instance of `fmu` stepped alone for `steps - 7 k` steps at its default step, inputs
/// at their start values; the bits of its Real outputs at the end.
pub fn standalone_job(fmu: &Fmu, k: usize, steps: usize) -> Vec<u64> {
    let instance = fmu.instantiate(&format!("job{k}"));
    instance.initialize();
    let h = fmu.step_size();
    let mut t = 0.0;
    for _ in 0..steps.saturating_sub(7 * k) {
        assert_eq!(instance.do_step(t, h), OK, "doStep at t = {t}: {:?}", instance.log_entries());
        t += h;
    }
    let outputs = fmu.value_references(BaseType::Float64, Some(Causality::Output));
    instance.get_real(&outputs).expect("outputs").iter().map(|v| v.to_bits()).collect()
}
