//! The plant FMU through its C ABI, in-process: it reproduces the plant driven directly bit
//! for bit, its external arm mode agrees with the trajectory mode, and its parameters and
//! errors behave as declared.

use aerial_manipulator::fmu::AerialManipulatorFmu;
use aerial_manipulator::{ArmSource, ArmTrajectory, InitialState, Inputs, Params, Plant, StartMode};
use fmi_core::{BaseType, Causality, describe};
use fmi2_conformance::{ERROR, Fmu, Instance, OK};
use nalgebra::Vector3;

/// The communication step [s].
const H: f64 = 1e-3;

fn fmu() -> Fmu {
    Fmu::new(fmu_plant::fmi2_api(), describe::<AerialManipulatorFmu>().unwrap())
}

/// The Real outputs, in the order of the variable table.
const OUTPUTS: [&str; 25] = [
    "x", "y", "z", "vx", "vy", "vz", "phi", "theta", "psi", "p", "q", "r", "q1", "q2", "q3", "q4", "F_cd_x", "F_cd_y",
    "F_cd_z", "tau_cd_x", "tau_cd_y", "tau_cd_z", "r_oc_x", "r_oc_y", "r_oc_z",
];

/// The plant's values of [`OUTPUTS`], with the coupling terms of `d`.
fn plant_outputs(p: &Plant, d: &aerial_manipulator::Derivatives) -> Vec<f64> {
    let mut out = Vec::new();
    out.extend(p.position_world().iter());
    out.extend(p.velocity_world().iter());
    out.extend(p.euler_zyx().iter());
    out.extend(p.omega_body().iter());
    out.extend(p.joint_angles());
    out.extend(d.f_cd_world.iter());
    out.extend(d.tau_cd_body.iter());
    out.extend(d.inertia.r_oc_body.iter());
    out
}

/// Open-loop inputs: hover thrust modulated, small body torques.
fn open_loop_inputs(t: f64) -> Inputs {
    let hover = Params::default().total_mass() * Params::default().gravity;
    Inputs {
        thrust: hover * (1.0 + 0.02 * libm::sin(2.0 * t)),
        torque_body: Vector3::new(0.01 * libm::sin(t), -0.02 * libm::cos(0.5 * t), 0.005 * libm::sin(3.0 * t)),
    }
}

fn set_inputs(i: &Instance<'_>, fmu: &Fmu, u: &Inputs) {
    let names = ["F", "tau_x", "tau_y", "tau_z"];
    let values = [u.thrust, u.torque_body.x, u.torque_body.y, u.torque_body.z];
    assert_eq!(i.set_real(&fmu.vrs(&names), &values), OK, "{:?}", i.log_entries());
}

/// Instantiated, in InitializationMode, with the integer parameters set.
fn instance_in_init<'a>(fmu: &'a Fmu, name: &str, integers: &[(&str, i32)]) -> Instance<'a> {
    let i = fmu.instantiate(name);
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.enter_initialization(), OK);
    for &(n, v) in integers {
        assert_eq!(i.set_integer(&[fmu.vr(n)], &[v]), OK, "{:?}", i.log_entries());
    }
    i
}

fn open_loop_matches_plant(start_mode: i32, start: StartMode) {
    let fmu = fmu();
    let outputs = fmu.vrs(&OUTPUTS);
    assert_eq!(outputs, fmu.value_references(BaseType::Float64, Some(Causality::Output)));
    let i = instance_in_init(&fmu, "open-loop", &[("arm_start_mode", start_mode)]);
    set_inputs(&i, &fmu, &open_loop_inputs(0.0));
    assert_eq!(i.exit_initialization(), OK, "{:?}", i.log_entries());

    let params = Params { arm: ArmSource::Trajectory(ArmTrajectory::paper(10.0, start)), ..Params::default() };
    let mut plant = Plant::new(params, InitialState::default()).unwrap();
    let initial = plant_outputs(&plant, &plant.evaluate(&open_loop_inputs(0.0)));
    assert_eq!(bits(&i.get_real(&outputs).unwrap()), bits(&initial), "outputs after initialization");

    let mut t = 0.0;
    let n = 12_000;
    for k in 0..n {
        let u = open_loop_inputs(t);
        set_inputs(&i, &fmu, &u);
        assert_eq!(i.do_step(t, H), OK, "doStep at t = {t}: {:?}", i.log_entries());
        plant.step(t, H, &u, None).unwrap();
        t += H;
        let expected = plant_outputs(&plant, plant.derivatives());
        let got = i.get_real(&outputs).unwrap();
        assert_eq!(bits(&got), bits(&expected), "step {k}, t = {t}: {got:?} vs {expected:?}");
    }
    assert!(t > 12.0 - 1e-9);
    // The arm has moved and is coupled to the base.
    let q1 = i.get_real(&[fmu.vr("q1")]).unwrap()[0];
    assert!((q1 - std::f64::consts::PI / 5.0 * libm::sin(std::f64::consts::PI / 15.0 * (t - 10.0))).abs() < 1e-12);
    assert!(q1 > 0.2, "q1 = {q1}");
}

#[test]
fn open_loop_paper_start_matches_the_plant_bit_for_bit() {
    open_loop_matches_plant(0, StartMode::Paper);
}

#[test]
fn open_loop_impulse_start_matches_the_plant_bit_for_bit() {
    open_loop_matches_plant(1, StartMode::Impulse);
}

/// Final state `[x, y, z, vx, vy, vz, phi, theta, psi, p, q, r]` at 12 s with step `h`, hover
/// inputs, and the joints either from the eq. (26) trajectory with `start_mode` or fed from it
/// as external inputs.
fn run_to_12s(external: bool, start_mode: i32, h: f64) -> Vec<f64> {
    let fmu = fmu();
    let source = if external { 1 } else { 0 };
    let i = instance_in_init(&fmu, "arm-source", &[("arm_source", source), ("arm_start_mode", start_mode)]);
    assert_eq!(i.set_real(&[fmu.vr("dt_internal")], &[h]), OK);
    let joint_vrs: Vec<u32> = (1..=4)
        .flat_map(|j| [format!("q{j}_in"), format!("qd{j}_in"), format!("qdd{j}_in")])
        .map(|n| fmu.vr(&n))
        .collect();
    let start = match start_mode {
        0 => StartMode::Paper,
        _ => StartMode::Blended { duration: i.get_real(&[fmu.vr("arm_blend_duration")]).unwrap()[0] },
    };
    let trajectory = ArmTrajectory::paper(10.0, start);
    let set_joints = |t: f64| {
        let jm = trajectory.eval(t);
        let values: Vec<f64> = (0..4).flat_map(|j| [jm.q[j], jm.qd[j], jm.qdd[j]]).collect();
        assert_eq!(i.set_real(&joint_vrs, &values), OK);
    };
    if external {
        set_joints(0.0);
    }
    assert_eq!(i.exit_initialization(), OK, "{:?}", i.log_entries());
    let n = (12.0 / h).round() as usize;
    let mut t = 0.0;
    for _ in 0..n {
        if external {
            set_joints(t);
        }
        assert_eq!(i.do_step(t, h), OK, "{:?}", i.log_entries());
        t += h;
    }
    let q = i.get_real(&fmu.vrs(&["q1", "q2", "q3", "q4"])).unwrap();
    let expected = trajectory.eval(t);
    for (j, (q, expected)) in q.iter().zip(expected.q).enumerate() {
        // Constant-qdd extrapolation over one step: O(h^3) in q.
        assert!((q - expected).abs() < 1e-7, "q{}: {q} vs {expected}", j + 1);
    }
    i.get_real(&fmu.vrs(&OUTPUTS[..12])).unwrap()
}

/// Bit patterns of one row of values (NaN-safe, -0.0 distinct).
fn bits(values: &[f64]) -> Vec<u64> {
    values.iter().map(|v| v.to_bits()).collect()
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

#[test]
fn external_arm_inputs_match_the_trajectory_to_first_order() {
    // Smooth start: the only difference is the constant-qdd extrapolation within each step.
    let reference = run_to_12s(false, 2, H);
    let e1 = max_diff(&reference, &run_to_12s(true, 2, H));
    let e2 = max_diff(&run_to_12s(false, 2, 2.0 * H), &run_to_12s(true, 2, 2.0 * H));
    eprintln!("blended start: max |external - trajectory| at 12 s: h = 1 ms: {e1:e}, 2 ms: {e2:e}, ratio {}", e2 / e1);
    // The state has moved by much more than the difference.
    let moved = max_diff(&reference, &[0.0; 12]);
    eprintln!("largest state component at 12 s: {moved}");
    assert!(e1 < 1e-5 * moved, "external vs trajectory differ by {e1}");
    // First order in h: doubling the step doubles the difference.
    assert!((1.6..2.4).contains(&(e2 / e1)), "e(2h)/e(h) = {}", e2 / e1);
    // Paper start (qd jumps at t0): external inputs see the jump at the first communication
    // point >= t0, which the accumulated time puts up to one step late: still O(h).
    let e_paper = max_diff(&run_to_12s(false, 0, H), &run_to_12s(true, 0, H));
    eprintln!("paper start: max |external - trajectory| at 12 s, h = 1 ms: {e_paper:e}");
    assert!(e_paper < 1e-2, "paper start: external vs trajectory differ by {e_paper}");
}

fn r_oc_after_init(link_mass_scale: f64) -> Vector3<f64> {
    let fmu = fmu();
    let i = instance_in_init(&fmu, "masses", &[]);
    let names = ["link1_mass", "link2_mass", "link3_mass", "link4_mass"];
    let masses: Vec<f64> = i.get_real(&fmu.vrs(&names)).unwrap().iter().map(|m| m * link_mass_scale).collect();
    assert_eq!(i.set_real(&fmu.vrs(&names), &masses), OK);
    assert_eq!(i.exit_initialization(), OK, "{:?}", i.log_entries());
    Vector3::from_vec(i.get_real(&fmu.vrs(&["r_oc_x", "r_oc_y", "r_oc_z"])).unwrap())
}

#[test]
fn link_masses_change_r_oc_as_eq_6_says() {
    let p = Params::default();
    let (m_b, m_m) = (p.base_mass, p.arm_mass());
    let nominal = r_oc_after_init(1.0);
    // Paper values: the system COM is about 4.9 cm below O.
    assert!((nominal.z - 0.049).abs() < 1e-3, "r_oc = {nominal}");
    // r_oc = m_m r_oc1 / m_UAM, and scaling all link masses leaves r_oc1 unchanged.
    let doubled = r_oc_after_init(2.0);
    let expected = nominal * (2.0 * (m_b + m_m) / (m_b + 2.0 * m_m));
    assert!((doubled - expected).norm() < 1e-15, "{doubled} vs {expected}");
}

#[test]
fn bad_parameters_are_errors_with_a_message() {
    let fmu = fmu();
    // Rejected at set time: outside the declared range.
    for (name, value) in [("m_b", -1.0), ("link2_mass", 0.0), ("dt_internal", 1.0), ("dt_internal", 1e-9)] {
        let i = instance_in_init(&fmu, "bad-set", &[]);
        assert_eq!(i.set_real(&[fmu.vr(name)], &[value]), ERROR, "{name} = {value} accepted");
        assert!(i.logged(&format!("of '{name}' is outside its range")), "{:?}", i.log_entries());
    }
    let i = instance_in_init(&fmu, "bad-set", &[]);
    assert_eq!(i.set_integer(&[fmu.vr("arm_start_mode")], &[3]), ERROR);
    // Rejected in fmi2ExitInitializationMode: inertia matrices that are not positive definite.
    for (name, value, needle) in [("link3_I_yy", 0.0, "link3_I_*"), ("J_b_xy", 0.1, "J_b_*")] {
        let i = instance_in_init(&fmu, "bad-exit", &[]);
        assert_eq!(i.set_real(&[fmu.vr(name)], &[value]), OK);
        assert_eq!(i.exit_initialization(), ERROR, "{name} = {value} accepted");
        assert!(i.logged(&format!("parameters {needle} must form a positive definite")), "{:?}", i.log_entries());
        assert_eq!(i.do_step(0.0, H), ERROR);
    }
}

#[test]
fn a_diverging_state_is_an_error_naming_the_quantity() {
    let fmu = fmu();
    let i = instance_in_init(&fmu, "diverging", &[]);
    assert_eq!(i.set_real(&[fmu.vr("F")], &[1e9]), OK);
    assert_eq!(i.exit_initialization(), OK);
    let mut t = 0.0;
    let status = loop {
        let s = i.do_step(t, H);
        t += H;
        if s != OK || t > 1.0 {
            break s;
        }
    };
    assert_eq!(status, ERROR);
    assert!(i.logged("step from currentCommunicationPoint 0: state |"), "{:?}", i.log_entries());
    assert!(i.logged("exceeds the divergence limit"), "{:?}", i.log_entries());
}

#[test]
fn outputs_change_only_in_do_step() {
    let fmu = fmu();
    let outputs = fmu.vrs(&OUTPUTS);
    let i = instance_in_init(&fmu, "no-feedthrough", &[]);
    assert_eq!(i.exit_initialization(), OK);
    let after_init = i.get_real(&outputs).unwrap();
    set_inputs(&i, &fmu, &Inputs { thrust: 0.0, torque_body: Vector3::new(1.0, -1.0, 0.5) });
    assert_eq!(bits(&i.get_real(&outputs).unwrap()), bits(&after_init));
    assert_eq!(i.do_step(0.0, H), OK);
    let after_step = i.get_real(&outputs).unwrap();
    assert_ne!(after_step, after_init);
    set_inputs(&i, &fmu, &open_loop_inputs(0.3));
    assert_eq!(bits(&i.get_real(&outputs).unwrap()), bits(&after_step));
}

#[test]
fn an_unconnected_plant_hovers() {
    let fmu = fmu();
    let i = instance_in_init(&fmu, "hover", &[]);
    assert_eq!(i.exit_initialization(), OK);
    // Start value of F is the hover thrust m_UAM g, so the vertical acceleration of the system
    // COM is zero at first (the COM offset's gravity moment tilts the UAV only slowly; O itself
    // moves as the UAV starts to rotate about the COM).
    let f = i.get_real(&[fmu.vr("F")]).unwrap()[0];
    assert!((f - 3.353 * 9.81).abs() < 1e-12, "F start = {f}");
    i.run(0.0, H, 100);
    let vz_com = i.get_real(&[fmu.vr("momentum_z")]).unwrap()[0] / 3.353;
    assert!(vz_com.abs() < 1e-5, "COM vertical velocity after 0.1 s = {vz_com}");
}

/// Total momentum (linear, angular) before and after the arm start, with g = 0, F = 0, tau = 0.
fn momentum_jump(start_mode: i32) -> (f64, f64) {
    let fmu = fmu();
    let names =
        ["momentum_x", "momentum_y", "momentum_z", "angular_momentum_x", "angular_momentum_y", "angular_momentum_z"];
    let momentum_vrs = fmu.vrs(&names);
    let i = instance_in_init(&fmu, "momentum", &[("arm_start_mode", start_mode)]);
    let zero = ["gravity", "F", "tau_x", "tau_y", "tau_z"];
    assert_eq!(i.set_real(&fmu.vrs(&zero), &[0.0; 5]), OK);
    assert_eq!(i.set_real(&fmu.vrs(&["arm_t0", "vx0", "q0"]), &[0.05, 0.3, 0.2]), OK);
    assert_eq!(i.exit_initialization(), OK, "{:?}", i.log_entries());
    let before = i.get_real(&momentum_vrs).unwrap();
    i.run(0.0, H, 300);
    let after = i.get_real(&momentum_vrs).unwrap();
    (max_diff(&before[..3], &after[..3]), max_diff(&before[3..], &after[3..]))
}

#[test]
fn arm_start_mode_selects_the_impulse() {
    // Momentum-consistent impulse and smooth blend: total momentum is conserved.
    for mode in [1, 2] {
        let (linear, angular) = momentum_jump(mode);
        assert!(linear < 1e-12 && angular < 1e-10, "mode {mode}: momentum changed by {linear:e}, {angular:e}");
    }
    // Paper start: the joint velocity jumps without a reaction on the base.
    let (linear, angular) = momentum_jump(0);
    assert!(linear > 1e-3 && angular > 1e-3, "paper start: momentum changed by {linear:e}, {angular:e}");
}

#[test]
fn external_mode_starts_from_the_joint_inputs() {
    let fmu = fmu();
    let i = instance_in_init(&fmu, "external-start", &[("arm_source", 1)]);
    let q_in = [0.1, -0.2, -1.0, 0.3];
    assert_eq!(i.set_real(&fmu.vrs(&["q1_in", "q2_in", "q3_in", "q4_in"]), &q_in), OK);
    assert_eq!(i.exit_initialization(), OK);
    assert_eq!(i.get_real(&fmu.vrs(&["q1", "q2", "q3", "q4"])).unwrap(), q_in);
    // Joint inputs held with qd: the angle advances by qd h.
    assert_eq!(i.set_real(&[fmu.vr("qd1_in")], &[0.5]), OK);
    assert_eq!(i.do_step(0.0, H), OK);
    assert_eq!(i.get_real(&[fmu.vr("q1")]).unwrap()[0], 0.1 + 0.5 * H);
}

/// Runs from `t0` for `n` steps with thrust slightly above hover, returning all outputs.
fn run_outputs(i: &Instance<'_>, fmu: &Fmu, t0: f64, n: usize) -> Vec<Vec<u64>> {
    let outputs = fmu.vrs(&OUTPUTS);
    let (f, tau_y) = (fmu.vr("F"), fmu.vr("tau_y"));
    let mut t = t0;
    let mut trace = Vec::with_capacity(n);
    for _ in 0..n {
        assert_eq!(i.set_real(&[f, tau_y], &[33.0, 1e-3 * libm::sin(t * 3.0)]), OK);
        assert_eq!(i.do_step(t, H), OK, "{:?}", i.log_entries());
        t += H;
        trace.push(i.get_real(&outputs).unwrap().iter().map(|v| v.to_bits()).collect());
    }
    trace
}

#[test]
fn arm_sines_retuned_before_t0_equal_a_run_that_had_them_from_the_start() {
    let fmu = fmu();
    let tuned = [("arm_q1_amplitude", 0.3), ("arm_q2_omega", 0.5)];
    let names: Vec<u32> = tuned.iter().map(|(n, _)| fmu.vr(n)).collect();
    let values: Vec<f64> = tuned.iter().map(|(_, v)| *v).collect();
    let (prefix, rest) = (2000, 10_000); // arm_t0 = 10 s; 2 s prefix, then to 12 s
    let cold = fmu.instantiate("cold");
    assert_eq!(cold.setup(0.0, None), OK);
    assert_eq!(cold.enter_initialization(), OK);
    assert_eq!(cold.set_real(&names, &values), OK);
    assert_eq!(cold.exit_initialization(), OK);
    let cold_trace = run_outputs(&cold, &fmu, 0.0, prefix + rest);

    let warm = fmu.instantiate("warm");
    warm.initialize();
    run_outputs(&warm, &fmu, 0.0, prefix);
    let t_prefix = (0..prefix).fold(0.0, |t, _| t + H);
    assert_eq!(warm.set_real(&names, &values), OK, "tunable in StepComplete: {:?}", warm.log_entries());
    let warm_trace = run_outputs(&warm, &fmu, t_prefix, rest);
    assert_eq!(warm_trace, cold_trace[prefix..], "retuned run differs from the cold run");

    // After the motion has started, a retune is refused when it is set (not at a later step).
    assert_eq!(warm.set_real(&names[..1], &[0.1]), ERROR);
    assert!(warm.logged("cannot be set now: the arm motion started at arm_t0 = 10 s"), "{:?}", warm.log_entries());
}
