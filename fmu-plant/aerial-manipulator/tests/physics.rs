//! Physics tests of the plant: conservation laws, closed forms, finite differences,
//! integrator order, error handling, state save/restore.

use std::f64::consts::PI;

use aerial_manipulator::integrator::substeps;
use aerial_manipulator::*;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

fn rel(a: Vector3<f64>, b: Vector3<f64>) -> f64 {
    (a - b).norm() / b.norm().max(1e-300)
}

/// Deterministic pseudo-random numbers in [-1, 1) (xorshift), no extra dependency.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
    fn vec3(&mut self, s: f64) -> Vector3<f64> {
        Vector3::new(self.next(), self.next(), self.next()) * s
    }
    fn arr4(&mut self, s: f64) -> [f64; 4] {
        [self.next() * s, self.next() * s, self.next() * s, self.next() * s]
    }
    fn quat(&mut self) -> UnitQuaternion<f64> {
        UnitQuaternion::from_scaled_axis(self.vec3(3.0))
    }
}

fn anisotropic_inertia() -> Matrix3<f64> {
    Matrix3::new(0.04, 0.002, -0.001, 0.002, 0.055, 0.003, -0.001, 0.003, 0.08)
}

fn moving_base() -> BaseState {
    BaseState {
        position_world: Vector3::new(1.0, 2.0, -3.0),
        velocity_world: Vector3::new(0.3, -0.2, 0.1),
        world_from_body: quaternion_from_euler_zyx(&Vector3::new(0.1, -0.2, 0.5)),
        omega_body: Vector3::new(0.2, -0.1, 0.3),
    }
}

/// (a) F = 0, tau = 0, g = 0, arm moving by eq. (26): total linear and angular momentum
/// (about the world origin) constant to 1e-9 relative over 20 s.
fn check_conservation(start: StartMode, base_inertia: Matrix3<f64>) {
    let params = Params {
        gravity: 0.0,
        base_inertia_body: base_inertia,
        arm: ArmSource::Trajectory(ArmTrajectory::paper(1.0, start)),
        ..Params::default()
    };
    let init = InitialState { base: moving_base(), ..InitialState::default() };
    let mut plant = Plant::new(params, init).unwrap();
    let m0 = plant.momentum();
    let inputs = Inputs::default();
    let h = 0.01;
    let (mut worst_p, mut worst_l, mut max_q2) = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..2000 {
        plant.step(k as f64 * h, h, &inputs, None).unwrap();
        max_q2 = max_q2.max(plant.joint_angles()[1].abs());
        let m = plant.momentum();
        worst_p = worst_p.max(rel(m.linear_world, m0.linear_world));
        worst_l = worst_l.max(rel(m.angular_world, m0.angular_world));
    }
    assert!((plant.time() - 20.0).abs() < 1e-9);
    // The arm really moved and the base really reacted.
    assert!(max_q2 > 1.0, "arm did not move: max |q2| = {max_q2}");
    assert!(rel(plant.omega_body(), moving_base().omega_body) > 1e-2, "base did not react");
    assert!(worst_p < 1e-9, "linear momentum drift {worst_p:e} ({start:?})");
    assert!(worst_l < 1e-9, "angular momentum drift {worst_l:e} ({start:?})");
    eprintln!("{start:?}: momentum drift linear {worst_p:.2e}, angular {worst_l:.2e}");
}

#[test]
fn a_momentum_conserved_blended_start() {
    check_conservation(StartMode::Blended { duration: 2.0 }, Params::default().base_inertia_body);
}

#[test]
fn a_momentum_conserved_impulse_start() {
    check_conservation(StartMode::Impulse, Params::default().base_inertia_body);
}

#[test]
fn a_momentum_conserved_anisotropic_base_inertia() {
    // Exercises the -w x J_b w term that vanishes for the paper's J_b = 0.05 E.
    check_conservation(StartMode::Impulse, anisotropic_inertia());
}

#[test]
fn a_paper_start_breaks_momentum_but_keeps_base_continuous() {
    let params = Params {
        gravity: 0.0,
        arm: ArmSource::Trajectory(ArmTrajectory::paper(1.0, StartMode::Paper)),
        ..Params::default()
    };
    let init = InitialState { base: moving_base(), ..InitialState::default() };
    let mut plant = Plant::new(params, init).unwrap();
    let m0 = plant.momentum();
    plant.step(0.0, 1.0, &Inputs::default(), None).unwrap(); // ends exactly at t0
    let before = *plant.base_state();
    plant.step(1.0, 1e-9, &Inputs::default(), None).unwrap();
    assert!((plant.omega_body() - before.omega_body).norm() < 1e-6);
    let m1 = plant.momentum();
    assert!(rel(m1.angular_world, m0.angular_world) > 1e-3, "expected a momentum jump");
}

#[test]
fn impulse_start_pitch_rate_jump_is_about_minus_0_12() {
    // Paper scenario: hover at the nominal pose, arm starts at t0 = 10 s.
    let params =
        Params { arm: ArmSource::Trajectory(ArmTrajectory::paper(10.0, StartMode::Impulse)), ..Params::default() };
    let plant = Plant::new(params.clone(), InitialState::default()).unwrap();
    let tr = ArmTrajectory::paper(10.0, StartMode::Impulse);
    let after = momentum_conserving_jump(
        &params,
        plant.base_state(),
        &tr.eval_piece(10.0, Piece::Before),
        &tr.eval_piece(10.0, Piece::After),
    );
    let dq = after.omega_body.y;
    eprintln!("impulse start: omega jump {:?}", after.omega_body);
    assert!((-0.13..-0.11).contains(&dq), "pitch-rate jump {dq}");
    // and the momentum before == after
    let m0 = momentum(&params, plant.base_state(), &tr.eval_piece(10.0, Piece::Before));
    let m1 = momentum(&params, &after, &tr.eval_piece(10.0, Piece::After));
    assert!((m1.linear_world - m0.linear_world).norm() < 1e-14);
    assert!((m1.angular_world - m0.angular_world).norm() < 1e-14);
}

/// A smooth motion of all four joints for finite-difference tests.
fn all_joints_moving() -> ArmTrajectory {
    ArmTrajectory {
        t0: 0.0,
        joints: [
            JointSine { bias: 0.3, amplitude: 0.7, omega: 1.3 },
            JointSine { bias: -0.2, amplitude: 0.9, omega: 0.8 },
            JointSine { bias: -1.4, amplitude: 0.6, omega: 1.9 },
            JointSine { bias: 0.5, amplitude: 1.1, omega: 2.3 },
        ],
        start: StartMode::Paper,
    }
}

fn assert_fd_vec(name: &str, analytic: Vector3<f64>, plus: Vector3<f64>, minus: Vector3<f64>, d: f64) {
    let fd = (plus - minus) / (2.0 * d);
    let err = (analytic - fd).norm() / analytic.norm().max(1e-3);
    assert!(err < 1e-7, "{name}: analytic {analytic} vs FD {fd} (rel {err:e})");
}

/// (b) Analytic derivatives of the mutable inertia parameters vs central finite differences.
#[test]
fn b_mutable_inertia_derivatives_match_finite_differences() {
    let params = Params::default();
    let tr = all_joints_moving();
    let mi_at = |t: f64| mutable_inertia(&params, &arm_kinematics(&params, &tr.eval(t)));
    let kin_at = |t: f64| arm_kinematics(&params, &tr.eval(t));
    let d = 1e-5;
    for &t in &[0.37, 1.9, 4.2, 7.7] {
        let (m, p, n) = (mi_at(t), mi_at(t + d), mi_at(t - d));
        assert_fd_vec("r_oc1_dot", m.r_oc1_dot_body, p.r_oc1_body, n.r_oc1_body, d);
        assert_fd_vec("r_oc_dot", m.r_oc_dot_body, p.r_oc_body, n.r_oc_body, d);
        assert_fd_vec("r_oc1_ddot", m.r_oc1_ddot_body, p.r_oc1_dot_body, n.r_oc1_dot_body, d);
        assert_fd_vec("h_int_dot", m.h_int_dot_body, p.h_int_body, n.h_int_body, d);
        let fd = (p.inertia_arm_o_body - n.inertia_arm_o_body) / (2.0 * d);
        let err = (m.inertia_arm_o_dot_body - fd).norm() / m.inertia_arm_o_dot_body.norm();
        assert!(err < 1e-7, "dI_m^o/dt: rel {err:e}");
        assert!(m.inertia_arm_o_dot_body.norm() > 1e-4, "test motion too slow");
        let (k, kp, kn) = (kin_at(t), kin_at(t + d), kin_at(t - d));
        for j in 0..N_LINKS {
            let (l, lp, ln) = (&k.links[j], &kp.links[j], &kn.links[j]);
            assert_fd_vec("com_vel", l.com_vel, lp.com, ln.com, d);
            assert_fd_vec("com_acc", l.com_acc, lp.com_vel, ln.com_vel, d);
            assert_fd_vec("omega_dot", l.omega_dot, lp.omega, ln.omega, d);
            // dR_j/dt = S(w_j) R_j
            let fd = (lp.body_from_link - ln.body_from_link) / (2.0 * d);
            let an = l.omega.cross_matrix() * l.body_from_link;
            assert!((an - fd).norm() < 1e-8 * an.norm().max(1.0), "dR/dt link {j}");
        }
    }
}

/// (c) Hover with the arm still at the nominal pose.
#[test]
fn c_hover_torque_is_the_gravity_moment() {
    let params = Params::default();
    let joints = JointMotion::nominal();
    let mi = mutable_inertia(&params, &arm_kinematics(&params, &joints));
    let m = params.total_mass();
    let g = params.gravity;
    let e3 = Vector3::z();
    // Level: F = m g, tau = -(m g r_oc x R^T e3) gives zero accelerations.
    let base = BaseState::default();
    let gravity_moment = mi.r_oc_body.cross(&e3) * (m * g);
    let inputs = Inputs { thrust: m * g, torque_body: -gravity_moment };
    let d = dynamics(&params, &base, &joints, &inputs);
    assert!(d.accel_world.norm() < 1e-12, "accel {}", d.accel_world);
    assert!(d.omega_dot_body.norm() < 1e-12, "omega_dot {}", d.omega_dot_body);
    assert!((d.tau_cd_body - gravity_moment).norm() < 1e-12, "tau_cd {}", d.tau_cd_body);
    assert!(d.f_cd_world.norm() < 1e-12);
    assert!((gravity_moment.y - (-m * g * mi.r_oc_body.x)).abs() < 1e-15);
    // Tilted: with the COM accelerating, tau = -F r_oc x e3 cancels the angular acceleration
    // (the thrust at O is the only force with a moment about the COM).
    for euler in [Vector3::new(0.2, -0.3, 1.0), Vector3::new(-0.5, 0.4, -2.0)] {
        let base = BaseState { world_from_body: quaternion_from_euler_zyx(&euler), ..BaseState::default() };
        let f = 0.9 * m * g;
        let inputs = Inputs { thrust: f, torque_body: -mi.r_oc_body.cross(&e3) * f };
        let d = dynamics(&params, &base, &joints, &inputs);
        assert!(d.omega_dot_body.norm() < 1e-12, "omega_dot {}", d.omega_dot_body);
        let expected = base.world_from_body * (-e3 * f) / m + e3 * g;
        assert!((d.accel_world - expected).norm() < 1e-12);
        // tau_cd is the gravity moment about O minus the COM-acceleration term.
        let rt = base.world_from_body.inverse();
        let tau_cd = mi.r_oc_body.cross(&(rt * (e3 * g - d.accel_world))) * m;
        assert!((d.tau_cd_body - tau_cd).norm() < 1e-12);
    }
}

/// (d) Total mass and COM offset at the nominal pose (docs/models.md, "The plant").
#[test]
fn d_total_mass_and_com_offset() {
    let params = Params::default();
    assert!((params.total_mass() - 3.353).abs() < 1e-12);
    let mi = mutable_inertia(&params, &arm_kinematics(&params, &JointMotion::nominal()));
    let r = mi.r_oc_body;
    eprintln!("nominal r_oc = {r} m, r_oc1 = {} m", mi.r_oc1_body);
    assert!((r.z - 0.049).abs() < 0.001, "COM not ~4.9 cm below O: {r}");
    assert!(r.x.abs() < 0.006 && r.y.abs() < 0.001, "COM offset not mainly vertical: {r}");
    assert!((mi.total_mass - 3.353).abs() < 1e-12 && (mi.arm_mass - 0.703).abs() < 1e-12);
    // Link origins of Table 2 at the nominal pose (frame 4 hangs 34.55 cm below O).
    let kin = arm_kinematics(&params, &JointMotion::nominal());
    let o4 = kin.links[3].origin;
    assert!((o4 - Vector3::new(0.0359932881, 0.0, 0.3455006840)).norm() < 1e-9, "o4 {o4}");
}

/// (e) Euler ZYX <-> quaternion round trips, including near and at pitch +-90 deg.
#[test]
fn e_euler_quaternion_round_trips() {
    let mut rng = Rng(0x1234_5678_9abc_def1);
    for _ in 0..1000 {
        let e = Vector3::new(rng.next() * PI, rng.next() * 1.55, rng.next() * PI);
        let q = quaternion_from_euler_zyx(&e);
        let back = euler_zyx_from_quaternion(&q);
        assert!((back - e).norm() < 1e-12, "{e} -> {back}");
        // R = Rz(psi) Ry(theta) Rx(phi), consistent with nalgebra's roll-pitch-yaw.
        let nq = UnitQuaternion::from_euler_angles(e[0], e[1], e[2]);
        assert!(qdist(&q, &nq) < 1e-15);
        // quaternion -> Euler -> quaternion (up to sign)
        let q2 = rng.quat();
        let q3 = quaternion_from_euler_zyx(&euler_zyx_from_quaternion(&q2));
        assert!(qdist(&q2, &q3) < 1e-14);
    }
    for sign in [1.0, -1.0] {
        for eps in [1e-3, 1e-6, 1e-9] {
            let e = Vector3::new(0.3, sign * (PI / 2.0 - eps), -1.1);
            let q = quaternion_from_euler_zyx(&e);
            let back = euler_zyx_from_quaternion(&q);
            assert!((back[1] - e[1]).abs() < 1e-12, "pitch {e} -> {back}");
            let dq = qdist(&q, &quaternion_from_euler_zyx(&back));
            assert!(dq < 1e-15, "{e} -> {back}: {dq:e}");
            // The individual angles are ill-conditioned near the lock (only one combination
            // of phi and psi is determined), but still recovered here.
            assert!((back - e).norm() < 1e-15 / eps, "{e} -> {back}");
        }
        // Exactly at gimbal lock: phi := 0, the rotation is still reproduced.
        let e = Vector3::new(0.4, sign * PI / 2.0, 0.9);
        let q = quaternion_from_euler_zyx(&e);
        let back = euler_zyx_from_quaternion(&q);
        assert!((back[1] - e[1]).abs() < 1e-7 && back[0] == 0.0, "{back}");
        assert!(qdist(&q, &quaternion_from_euler_zyx(&back)) < 1e-14, "{e} -> {back}");
    }
}

/// Distance between two unit quaternions up to sign (accurate for tiny angles, unlike
/// `angle_to`, which goes through `acos`).
fn qdist(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> f64 {
    (a.coords - b.coords).norm().min((a.coords + b.coords).norm())
}

fn state_vector(p: &Plant) -> [f64; 13] {
    let b = p.base_state();
    let q = b.world_from_body.coords;
    let mut out = [0.0; 13];
    out[0..3].copy_from_slice(b.position_world.as_slice());
    out[3..6].copy_from_slice(b.velocity_world.as_slice());
    out[6..10].copy_from_slice(q.as_slice());
    out[10..13].copy_from_slice(b.omega_body.as_slice());
    out
}

fn diff(a: &[f64; 13], b: &[f64; 13]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt()
}

/// (f) RK4 convergence order ~4 by halving dt.
#[test]
fn f_rk4_fourth_order() {
    let run = |dt: f64| {
        let params = Params {
            dt_internal: dt,
            base_inertia_body: anisotropic_inertia(),
            arm: ArmSource::Trajectory(ArmTrajectory { t0: 0.0, ..all_joints_moving() }),
            ..Params::default()
        };
        let init = InitialState {
            time: 0.5,
            base: BaseState { omega_body: Vector3::new(0.8, -0.6, 1.2), ..moving_base() },
            ..InitialState::default()
        };
        let mut plant = Plant::new(params, init).unwrap();
        let inputs = Inputs { thrust: 30.0, torque_body: Vector3::new(0.1, -0.05, 0.02) };
        for k in 0..10 {
            plant.step(0.5 + k as f64 * 0.2, 0.2, &inputs, None).unwrap();
        }
        state_vector(&plant)
    };
    let x: Vec<_> = [0.04, 0.02, 0.01, 0.005].iter().map(|&dt| run(dt)).collect();
    let e: Vec<f64> = (0..3).map(|i| diff(&x[i], &x[i + 1])).collect();
    let orders: Vec<f64> = (0..2).map(|i| libm::log2(e[i] / e[i + 1])).collect();
    eprintln!("RK4 successive differences {e:?}, observed orders {orders:?}");
    for o in orders {
        assert!((3.7..4.3).contains(&o), "observed order {o}");
    }
}

/// (g) Non-finite inputs, bad step sizes, wrong arm source and divergence: Err, unchanged.
#[test]
fn g_errors_leave_state_unchanged() {
    let mut plant = Plant::new(Params::default(), InitialState::default()).unwrap();
    plant.step(0.0, 0.01, &Inputs { thrust: 30.0, ..Inputs::default() }, None).unwrap();
    let saved = plant.clone();
    let cases: [(Inputs, &str); 3] = [
        (Inputs { thrust: f64::NAN, ..Inputs::default() }, "thrust"),
        (Inputs { thrust: 1.0, torque_body: Vector3::new(0.0, f64::INFINITY, 0.0) }, "torque_body[1]"),
        (Inputs { thrust: f64::NEG_INFINITY, ..Inputs::default() }, "thrust"),
    ];
    for (inputs, name) in cases {
        let err = plant.step(0.01, 0.01, &inputs, None).unwrap_err();
        assert!(matches!(&err, PlantError::InputNotFinite { name: n, .. } if n == name), "{err} should name {name}");
        assert!(err.to_string().starts_with(&format!("input {name} must be finite, got ")), "{err}");
        assert_eq!(plant, saved);
    }
    let ok = Inputs::default();
    assert_eq!(plant.step(0.01, 0.0, &ok, None).unwrap_err(), PlantError::StepSizeNotPositive { h: 0.0 });
    assert!(plant.step(0.01, f64::NAN, &ok, None).is_err());
    let err = plant.step(f64::NAN, 0.01, &ok, None).unwrap_err();
    assert_eq!(err.to_string(), "currentCommunicationPoint must be finite, got NaN");
    assert!(plant.step(0.01, 0.01, &ok, Some(&JointMotion::nominal())).is_err());
    assert_eq!(plant, saved);
    // Divergence: a large torque drives |omega| past max_rate; an absurd one overflows.
    let mut guarded = Plant::new(Params { max_rate: 10.0, ..Params::default() }, InitialState::default()).unwrap();
    let saved_guarded = guarded.clone();
    let big = Inputs { thrust: 0.0, torque_body: Vector3::new(100.0, 0.0, 0.0) };
    let err = guarded.step(0.0, 0.01, &big, None).unwrap_err();
    assert!(matches!(err, PlantError::Diverged { name: "|omega_body| [rad/s]", limit: 10.0, .. }), "{err}");
    assert!(err.to_string().contains("omega_body") && err.to_string().contains("exceeds"), "{err}");
    assert_eq!(guarded, saved_guarded);
    let huge = Inputs { thrust: 0.0, torque_body: Vector3::new(1e200, 0.0, 0.0) };
    let err = plant.step(0.01, 0.01, &huge, None).unwrap_err();
    assert!(err.to_string().contains("non-finite") || err.to_string().contains("exceeds"), "{err}");
    assert_eq!(plant, saved);
    // External mode: missing or non-finite joint motion.
    let params = Params { arm: ArmSource::External, ..Params::default() };
    let mut ext = Plant::new(params, InitialState::default()).unwrap();
    let saved = ext.clone();
    assert!(ext.step(0.0, 0.01, &ok, None).is_err());
    let mut bad = JointMotion::nominal();
    bad.qd[2] = f64::NAN;
    let err = ext.step(0.0, 0.01, &ok, Some(&bad)).unwrap_err();
    assert!(matches!(err, PlantError::JointMotionNotFinite { .. }), "{err}");
    assert!(err.to_string().contains("joint motion"), "{err}");
    assert_eq!(ext, saved);
    // Bad parameters and initial state.
    assert!(Plant::new(Params { dt_internal: 0.0, ..Params::default() }, InitialState::default()).is_err());
    let mut init = InitialState::default();
    init.base.velocity_world.x = f64::NAN;
    assert!(Plant::new(Params::default(), init).is_err());
}

/// (h) F_cd and tau_cd in the paper's form (8) reproduce the accelerations of the solve.
#[test]
fn h_coupling_terms_reproduce_the_solve() {
    let mut rng = Rng(42);
    for (k, inertia) in
        [Params::default().base_inertia_body, anisotropic_inertia()].into_iter().cycle().take(200).enumerate()
    {
        let params = Params { base_inertia_body: inertia, ..Params::default() };
        let base = BaseState {
            position_world: rng.vec3(5.0),
            velocity_world: rng.vec3(3.0),
            world_from_body: rng.quat(),
            omega_body: rng.vec3(2.0),
        };
        let joints = JointMotion { q: rng.arr4(PI), qd: rng.arr4(2.0), qdd: rng.arr4(5.0) };
        let inputs = Inputs { thrust: 30.0 + 20.0 * rng.next(), torque_body: rng.vec3(1.0) };
        let d = dynamics(&params, &base, &joints, &inputs);
        let m = params.total_mass();
        let e3 = Vector3::z();
        let r = base.world_from_body;
        let w = base.omega_body;
        let vdot = (-(r * e3) * inputs.thrust + d.f_cd_world) / m + e3 * params.gravity;
        let j = params.base_inertia_body;
        let wdot = j.cholesky().unwrap().solve(&(inputs.torque_body - w.cross(&(j * w)) + d.tau_cd_body));
        assert!(rel(vdot, d.accel_world) < 1e-12, "case {k}: vdot {vdot} vs {}", d.accel_world);
        assert!(rel(wdot, d.omega_dot_body) < 1e-12, "case {k}: wdot {wdot} vs {}", d.omega_dot_body);
    }
}

/// Galilean invariance (the paper's inertial-velocity terms in (2)-(5) break it).
#[test]
fn accelerations_do_not_depend_on_base_velocity_or_position() {
    let params = Params::default();
    let joints = JointMotion { q: [0.3, -0.4, -1.2, 0.5], qd: [0.5, -0.3, 0.2, 1.0], qdd: [1.0; 4] };
    let inputs = Inputs { thrust: 33.0, torque_body: Vector3::new(0.1, 0.2, -0.1) };
    let a = dynamics(
        &params,
        &BaseState { omega_body: Vector3::new(0.3, 0.2, -0.4), ..BaseState::default() },
        &joints,
        &inputs,
    );
    let b = dynamics(
        &params,
        &BaseState {
            position_world: Vector3::new(100.0, -50.0, 3.0),
            velocity_world: Vector3::new(20.0, -7.0, 3.0),
            omega_body: Vector3::new(0.3, 0.2, -0.4),
            ..BaseState::default()
        },
        &joints,
        &inputs,
    );
    assert!((a.accel_world - b.accel_world).norm() < 1e-13);
    assert!((a.omega_dot_body - b.omega_dot_body).norm() < 1e-13);
    assert!((a.tau_cd_body - b.tau_cd_body).norm() < 1e-13);
}

#[test]
fn substep_count_is_robust_to_round_off() {
    assert_eq!(substeps(0.001, 0.001), 1);
    assert_eq!(substeps(0.003, 0.001), 3);
    assert_eq!(substeps(0.1, 0.001), 100);
    assert_eq!(substeps(0.7, 0.1), 7);
    assert_eq!(substeps(0.0015, 0.001), 2);
    assert_eq!(substeps(1e-5, 0.001), 1);
    assert_eq!(substeps(0.0010001, 0.001), 2);
}

#[test]
fn one_long_step_equals_many_short_steps() {
    let params =
        Params { arm: ArmSource::Trajectory(ArmTrajectory::paper(0.02, StartMode::Impulse)), ..Params::default() };
    let init = InitialState { base: moving_base(), ..InitialState::default() };
    let inputs = Inputs { thrust: 30.0, torque_body: Vector3::new(0.01, -0.02, 0.0) };
    let mut a = Plant::new(params.clone(), init.clone()).unwrap();
    let mut b = Plant::new(params, init).unwrap();
    a.step(0.0, 0.05, &inputs, None).unwrap();
    let mut t = 0.0;
    for _ in 0..50 {
        b.step(t, 0.001, &inputs, None).unwrap();
        t += 0.001;
    }
    assert!(diff(&state_vector(&a), &state_vector(&b)) < 1e-12);
    // A step that crosses t0 in its middle applies the impulse there too.
    let mut c =
        Plant::new(a.params().clone(), InitialState { base: moving_base(), ..InitialState::default() }).unwrap();
    c.step(0.0, 0.0137, &inputs, None).unwrap();
    c.step(0.0137, 0.05 - 0.0137, &inputs, None).unwrap();
    assert!(diff(&state_vector(&a), &state_vector(&c)) < 1e-9);
}

#[test]
fn blended_trajectory_is_c2_and_consistent() {
    let tr = ArmTrajectory::paper(10.0, StartMode::Blended { duration: 3.0 });
    let d = 1e-6;
    for &t in &[10.0, 13.0] {
        let (l, r) = (tr.eval(t - 1e-12), tr.eval(t + 1e-12));
        for j in 0..N_LINKS {
            assert!((l.q[j] - r.q[j]).abs() < 1e-10);
            assert!((l.qd[j] - r.qd[j]).abs() < 1e-10);
            assert!((l.qdd[j] - r.qdd[j]).abs() < 1e-10, "qdd jump at {t}");
        }
    }
    for &t in &[10.5, 11.7, 12.9, 20.0] {
        let (m, p, n) = (tr.eval(t), tr.eval(t + d), tr.eval(t - d));
        for j in 0..N_LINKS {
            assert!((m.qd[j] - (p.q[j] - n.q[j]) / (2.0 * d)).abs() < 1e-8);
            assert!((m.qdd[j] - (p.qd[j] - n.qd[j]) / (2.0 * d)).abs() < 1e-8);
        }
    }
    // eq. (26) values: q1 peaks at t0 + 7.5 s, q2 at t0 + 5 s; q3 = -pi/2, q4 = 0.
    let paper = ArmTrajectory::default();
    assert!((paper.eval(17.5).q[0] - PI / 5.0).abs() < 1e-15);
    assert!((paper.eval(15.0).q[1] - PI / 3.0).abs() < 1e-15);
    assert_eq!(paper.eval(5.0), JointMotion::nominal());
    let at_start = paper.eval(10.0);
    assert!((at_start.qd[0] - PI * PI / 75.0).abs() < 1e-15 && at_start.q[2] == -PI / 2.0);
}

#[test]
fn external_arm_source_extrapolates_with_constant_acceleration() {
    let params = Params { arm: ArmSource::External, ..Params::default() };
    let mut plant = Plant::new(params.clone(), InitialState::default()).unwrap();
    let jm = JointMotion { q: [0.1, 0.2, -1.5, 0.0], qd: [0.5, -0.2, 0.0, 0.1], qdd: [1.0, 0.0, -2.0, 0.0] };
    let inputs = Inputs { thrust: params.total_mass() * params.gravity, ..Inputs::default() };
    plant.step(0.0, 0.1, &inputs, Some(&jm)).unwrap();
    let end = plant.joints();
    assert!((end.q[0] - (0.1 + 0.05 + 0.005)).abs() < 1e-15);
    assert!((end.qd[2] - (-0.2)).abs() < 1e-15);
    assert!(plant.omega_body().norm() > 1e-4, "base should react to the arm");
    // Fed with samples of a trajectory, the external source converges to the trajectory run
    // at first order in the communication step (qdd is held between samples).
    let tr = all_joints_moving();
    let run = |h: f64| {
        let traj_params = Params { arm: ArmSource::Trajectory(tr), ..Params::default() };
        let mut a = Plant::new(traj_params, InitialState::default()).unwrap();
        let ext = InitialState { external_joints: tr.eval(0.0), ..InitialState::default() };
        let mut b = Plant::new(params.clone(), ext).unwrap();
        let n = (0.2 / h).round() as usize;
        for k in 0..n {
            let t = k as f64 * h;
            a.step(t, h, &inputs, None).unwrap();
            b.step(t, h, &inputs, Some(&tr.eval(t))).unwrap();
        }
        diff(&state_vector(&a), &state_vector(&b))
    };
    let (e1, e2) = (run(2e-3), run(1e-3));
    eprintln!("external vs trajectory: {e1:e} (h = 2 ms), {e2:e} (h = 1 ms)");
    assert!(e2 < 5e-4 && (1.6..2.5).contains(&(e1 / e2)), "{e1} {e2}");
}

#[test]
fn state_is_a_clone_and_serializes() {
    let params = Params {
        arm: ArmSource::Trajectory(ArmTrajectory::paper(0.05, StartMode::Blended { duration: 0.1 })),
        ..Params::default()
    };
    let mut plant = Plant::new(params, InitialState { base: moving_base(), ..InitialState::default() }).unwrap();
    let inputs = Inputs { thrust: 32.0, torque_body: Vector3::new(0.0, 0.1, 0.0) };
    for k in 0..30 {
        plant.step(k as f64 * 0.01, 0.01, &inputs, None).unwrap();
    }
    let bytes = postcard::to_allocvec(&plant).unwrap();
    let mut restored: Plant = postcard::from_bytes(&bytes).unwrap();
    assert_eq!(restored, plant);
    let mut copy = plant.clone();
    for k in 30..60 {
        let t = k as f64 * 0.01;
        plant.step(t, 0.01, &inputs, None).unwrap();
        restored.step(t, 0.01, &inputs, None).unwrap();
        copy.step(t, 0.01, &inputs, None).unwrap();
    }
    assert_eq!(restored, plant, "restored plant must continue bit-identically");
    assert_eq!(copy, plant);
}

#[test]
fn outputs_are_consistent_with_dynamics() {
    let mut plant = Plant::new(Params::default(), InitialState::default()).unwrap();
    let inputs = Inputs { thrust: 33.0, torque_body: Vector3::new(0.0, 0.17, 0.0) };
    plant.step(0.0, 0.5, &inputs, None).unwrap();
    let d = dynamics(plant.params(), plant.base_state(), plant.joints(), &inputs);
    assert_eq!(&d, plant.derivatives());
    assert_eq!(plant.evaluate(&inputs), d);
    assert_eq!(plant.f_cd_world(), d.f_cd_world);
    assert_eq!(plant.tau_cd_body(), d.tau_cd_body);
    assert_eq!(plant.r_oc_body(), d.inertia.r_oc_body);
    assert_eq!(plant.joint_angles(), JointMotion::nominal().q);
    let e = plant.euler_zyx();
    assert!(qdist(&quaternion_from_euler_zyx(&e), &plant.world_from_body()) < 1e-14);
    assert!((plant.world_from_body().norm() - 1.0).abs() < 1e-15);
}

/// docs/models.md, "The plant": in the paper's scenario the coupling is dominated by the gravity
/// moment of the offset COM (up to about 0.93 N m in pitch); the rate-dependent part
/// (here -dh_int/dt with the base at rest) stays under 0.005 N m. Over t in [10, 40] s the
/// pitch gravity moment peaks at 0.925 N m (over the full 60 s period of (26) at 1.049 N m).
#[test]
fn paper_scenario_coupling_magnitudes() {
    let params = Params::default();
    let tr = ArmTrajectory::default();
    let m = params.total_mass();
    let (mut max_gravity, mut max_rate_terms) = (0.0f64, 0.0f64);
    for k in 0..=3000 {
        let t = 10.0 + k as f64 * 0.01;
        let mi = mutable_inertia(&params, &arm_kinematics(&params, &tr.eval(t)));
        let gravity_moment = mi.r_oc_body.cross(&Vector3::z()) * (m * params.gravity);
        max_gravity = max_gravity.max(gravity_moment.y.abs());
        max_rate_terms = max_rate_terms.max(mi.h_int_dot_body.norm());
    }
    eprintln!(
        "paper scenario: max |gravity moment pitch| {max_gravity:.3} N m, max |dh_int/dt| {max_rate_terms:.4} N m"
    );
    assert!((0.92..0.93).contains(&max_gravity), "{max_gravity}");
    assert!(max_rate_terms < 0.005, "{max_rate_terms}");
}

/// The reduced arm (links after the last moving joint merged into one rigid body) gives the
/// same mutable inertia parameters as the link-by-link sums of eqs. (6)-(7), for every
/// choice of held joints, at random angles, rates and accelerations.
#[test]
fn reduced_arm_matches_link_by_link_sums() {
    let params = Params::default();
    let mut rng = Rng(0x5eed_cafe);
    for moving in 0..=N_LINKS {
        for _ in 0..20 {
            let mut joints = JointMotion { q: rng.arr4(3.0), qd: rng.arr4(2.0), qdd: rng.arr4(5.0) };
            for j in moving..N_LINKS {
                joints.qd[j] = 0.0;
                joints.qdd[j] = 0.0;
            }
            let reduced = ReducedArm::new(&params, &joints);
            assert_eq!(reduced.links().len(), moving.max(1), "effective links with {moving} moving joints");
            let fast = arm_terms(&params, &joints).inertia;
            let full = mutable_inertia(&params, &arm_kinematics(&params, &joints));
            let close = |name: &str, a: Vector3<f64>, b: Vector3<f64>, scale: f64| {
                assert!((a - b).norm() <= 1e-14 * scale, "{name} ({moving} moving): {a} vs {b}");
            };
            close("r_oc1", fast.r_oc1_body, full.r_oc1_body, 1.0);
            close("r_oc1_dot", fast.r_oc1_dot_body, full.r_oc1_dot_body, 10.0);
            close("r_oc1_ddot", fast.r_oc1_ddot_body, full.r_oc1_ddot_body, 100.0);
            close("h_int", fast.h_int_body, full.h_int_body, 1.0);
            close("h_int_dot", fast.h_int_dot_body, full.h_int_dot_body, 10.0);
            let m = |a: &Matrix3<f64>, b: &Matrix3<f64>, name: &str| {
                assert!((a - b).norm() <= 1e-14, "{name} ({moving} moving): {a} vs {b}");
            };
            m(&fast.inertia_arm_o_body, &full.inertia_arm_o_body, "I_m^o");
            m(&fast.inertia_arm_o_dot_body, &full.inertia_arm_o_dot_body, "dI_m^o/dt");
            // Same held angles, other motion of the moving joints: the same composite serves.
            let mut other = joints;
            for j in 0..moving {
                other.q[j] += 0.1;
            }
            assert!(reduced.fits(&other));
            if moving < N_LINKS {
                other.q[N_LINKS - 1] += 1e-3;
                assert!(!reduced.fits(&other), "a changed held angle needs a new composite");
            }
        }
    }
}
