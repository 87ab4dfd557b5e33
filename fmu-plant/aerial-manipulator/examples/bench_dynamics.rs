//! Benchmark: ns per dynamics evaluation (and its two parts: the configuration-dependent
//! [`arm_terms`], also with the [`ReducedArm`] kept as the plant keeps it, and one RK4 stage
//! with cached arm terms, [`stage_accelerations`]) and per 1 ms `Plant::step` (4 RK4 stages +
//! the output evaluation, 2 new arm configurations), median of several batches, in wall-clock
//! time and, on Linux, in the thread's on-CPU time (`/proc/thread-self/schedstat`), which is
//! robust to other processes sharing the cores.
//!
//! Run: `cargo run --release --example bench_dynamics -p aerial-manipulator`

use std::hint::black_box;
use std::time::Instant;

use aerial_manipulator::{
    ArmSource, ArmTrajectory, BaseState, InitialState, Inputs, JointMotion, Params, Plant, ReducedArm, StartMode,
    arm_kinematics, arm_terms, arm_terms_reduced, dynamics, dynamics_with_arm_terms, mutable_inertia,
    quaternion_from_euler_zyx, stage_accelerations,
};
use nalgebra::Vector3;

const BATCHES: usize = 15;

/// On-CPU time of this thread [ns], if the kernel exposes it.
fn cpu_ns() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    s.split_whitespace().next()?.parse().ok()
}

/// Median (wall, cpu) ns per call of `f` over `BATCHES` batches of `n` calls.
fn measure(n: usize, mut f: impl FnMut(usize)) -> (f64, Option<f64>) {
    let mut wall = Vec::with_capacity(BATCHES);
    let mut cpu = Vec::with_capacity(BATCHES);
    for _ in 0..BATCHES {
        let c0 = cpu_ns();
        let start = Instant::now();
        for k in 0..n {
            f(k);
        }
        wall.push(start.elapsed().as_nanos() as f64 / n as f64);
        if let (Some(a), Some(b)) = (c0, cpu_ns()) {
            cpu.push((b - a) as f64 / n as f64);
        }
    }
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let cpu = (cpu.len() == BATCHES).then(|| median(cpu));
    (median(wall), cpu)
}

fn report(name: &str, (wall, cpu): (f64, Option<f64>)) {
    match cpu {
        Some(c) => println!("{name}: {wall:8.1} ns wall, {c:8.1} ns on-CPU (median of {BATCHES})"),
        None => println!("{name}: {wall:8.1} ns wall (median of {BATCHES})"),
    }
}

fn main() {
    let params = Params::default();
    let base = BaseState {
        position_world: Vector3::new(0.1, -0.2, -1.0),
        velocity_world: Vector3::new(0.3, -0.1, 0.05),
        world_from_body: quaternion_from_euler_zyx(&Vector3::new(0.05, -0.1, 0.3)),
        omega_body: Vector3::new(0.1, -0.2, 0.05),
    };
    let joints = JointMotion { q: [0.3, -0.5, -1.5, 0.1], qd: [0.2, -0.3, 0.0, 0.0], qdd: [0.1, 0.2, 0.0, 0.0] };
    let inputs = Inputs { thrust: 32.9, torque_body: Vector3::new(0.0, 0.17, 0.0) };
    let mut sink = 0.0;

    let n_eval = 200_000;
    report(
        "dynamics evaluation        ",
        measure(n_eval, |_| {
            let d = dynamics(black_box(&params), black_box(&base), black_box(&joints), black_box(&inputs));
            sink += black_box(d).omega_dot_body.x;
        }),
    );
    report(
        "  of which arm_kinematics  ",
        measure(n_eval, |_| {
            let k = arm_kinematics(black_box(&params), black_box(&joints));
            sink += black_box(k).links[3].com.x;
        }),
    );
    let kin = arm_kinematics(&params, &joints);
    report(
        "  of which mutable_inertia ",
        measure(n_eval, |_| {
            let m = mutable_inertia(black_box(&params), black_box(&kin));
            sink += black_box(m).h_int_body.x;
        }),
    );
    report(
        "  arm_terms (config only)  ",
        measure(n_eval, |_| {
            let a = arm_terms(black_box(&params), black_box(&joints));
            sink += black_box(a).first_moment_body.x;
        }),
    );
    let reduced = ReducedArm::new(&params, &joints);
    report(
        "  arm_terms w/ ReducedArm  ",
        measure(n_eval, |_| {
            let a = arm_terms_reduced(black_box(&params), black_box(&reduced), black_box(&joints));
            sink += black_box(a).first_moment_body.x;
        }),
    );
    let arm = arm_terms(&params, &joints);
    report(
        "RK4 stage, cached arm terms",
        measure(n_eval, |_| {
            let (a, _) = stage_accelerations(black_box(&params), black_box(&arm), black_box(&base), black_box(&inputs));
            sink += black_box(a).x;
        }),
    );
    report(
        "output eval, cached arm    ",
        measure(n_eval, |_| {
            let d = dynamics_with_arm_terms(black_box(&params), black_box(&arm), black_box(&base), black_box(&inputs));
            sink += black_box(d).tau_cd_body.x;
        }),
    );

    let params =
        Params { arm: ArmSource::Trajectory(ArmTrajectory::paper(0.0, StartMode::Paper)), ..Params::default() };
    let h = 1e-3;
    let mut plant = Plant::new(params, InitialState { base, ..InitialState::default() }).expect("valid parameters");
    let mut t = 0.0;
    report(
        "Plant::step, h = 1 ms      ",
        measure(50_000, |_| {
            plant.step(black_box(t), black_box(h), black_box(&inputs), None).expect("step");
            t += h;
        }),
    );
    println!(
        "  (dt_internal = 1 ms: one RK4 step = 4 stages + 1 output evaluation, with arm terms at 2 new \
         configurations: t + h/2 and t + h)"
    );
    black_box(sink);
}
