//! Properties of the control laws: sliding variables on ideal trajectories, the fractional
//! surface against closed forms, FMU-state snapshots (clone / serde) and parameter checks.

mod common;

use common::{MiniQuad, TestPlant};
use controllers::allocation::allocate;
use controllers::attitude::{euler_rate_matrix, mat_vec, torque_from_euler_acceleration};
use controllers::command_filter::CommandFilter;
use controllers::laws::{SurfaceReading, T2Reading};
use controllers::reference::{TakeoffParams, TakeoffReference};
use controllers::{
    Command, ControlLaw, Disturbance, Foftsmc, FoftsmcParams, Measurement, Pid, PidParams, Reference, sig,
};

const H: f64 = 1e-3;

/// On the ideal trajectory (state = reference, with the attitude equal to the command-filtered
/// desired attitude) every sliding variable is zero, the position loop returns exactly the
/// feed-forward acceleration and the torque is the exact-kinematics feed-forward.
fn ideal_trajectory(params: FoftsmcParams) {
    let mut params = params;
    // continuous reaching law so that round-off-sized S (1e-17) does not flip sign(S)
    params.attitude.boundary_layer = 1e-3;
    let mut law = Foftsmc::new(params, H).unwrap();
    let mut filters =
        [CommandFilter::new(params.command_filter, H).unwrap(), CommandFilter::new(params.command_filter, H).unwrap()];
    // take-off with a lateral component, so that the desired attitude is not trivially level
    let mut takeoff = TakeoffReference::new(TakeoffParams {
        target_position_world: [1.0, -0.5, -1.0],
        target_yaw: 0.3,
        ..Default::default()
    })
    .unwrap();
    let mut max_s_attitude: f64 = 0.0;
    let mut max_tilt: f64 = 0.0;
    for k in 0..7000 {
        let t = k as f64 * H;
        let start = Measurement::default();
        let r = takeoff.sample(t, &start);
        let a = allocate(&params.allocation, r.acceleration, r.yaw);
        let roll = filters[0].step(a.phi_d);
        let pitch = filters[1].step(a.theta_d);
        let euler = [roll.value, pitch.value, r.yaw];
        let euler_rate = [roll.rate, pitch.rate, r.yaw_rate];
        let omega = mat_vec(&euler_rate_matrix(euler), euler_rate);
        let m = Measurement { position_world: r.position, velocity_world: r.velocity, euler, omega_body: omega };
        let c = law.update(t, &m, &r, &Disturbance::default());
        assert_eq!(c.diagnostics.s_position, [0.0; 3], "t={t}");
        assert_eq!(c.diagnostics.u_position_world, r.acceleration, "t={t}");
        assert_eq!(c.diagnostics.euler_reference, euler);
        for i in 0..3 {
            max_s_attitude = max_s_attitude.max(c.diagnostics.s_attitude[i].abs());
        }
        let tau = torque_from_euler_acceleration(params.inertia_body, euler, omega, [roll.acc, pitch.acc, r.yaw_acc]);
        for i in 0..3 {
            assert!((c.torque_body[i] - tau[i]).abs() < 1e-9, "t={t}: {:?} vs {tau:?}", c.torque_body);
        }
        max_tilt = max_tilt.max(roll.value.abs().max(pitch.value.abs()));
    }
    assert!(max_s_attitude < 1e-12, "max |S_a| = {max_s_attitude}");
    assert!(max_tilt > 0.01, "the test trajectory should tilt, got {max_tilt}");
}

#[test]
fn sliding_variables_vanish_on_ideal_trajectory_foftsmc() {
    ideal_trajectory(FoftsmcParams::default());
}

#[test]
fn sliding_variables_vanish_on_ideal_trajectory_ftsmc() {
    ideal_trajectory(FoftsmcParams::ftsmc());
}

/// FTSMC limit: on its sliding dynamics `edot = -(c1 sig^D e + c2 sig^I e)` the surface is
/// zero and the equivalent control equals `eddot` (so that `Sdot = 0`), up to the O(h)
/// backward difference `D^1`.
#[test]
fn ftsmc_surface_on_its_sliding_dynamics() {
    let mut params = FoftsmcParams::ftsmc();
    params.position.h1 = [0.0; 3];
    params.position.h2 = [0.0; 3];
    let g = params.position;
    let f = |e: f64| -(g.c1[0] * sig(e, g.d_exp) + g.c2[0] * sig(e, g.i_exp));
    let fprime = |e: f64| {
        -(g.c1[0] * g.d_exp * libm::pow(e.abs(), g.d_exp - 1.0) + g.c2[0] * g.i_exp * libm::pow(e.abs(), g.i_exp - 1.0))
    };
    let mut law = Foftsmc::new(params, H).unwrap();
    let r = Reference::default();
    let mut e: f64 = 0.3;
    for k in 0..400 {
        let t = k as f64 * H;
        let edot = f(e);
        let m = Measurement { position_world: [e, 0.0, 0.0], velocity_world: [edot, 0.0, 0.0], ..Default::default() };
        let c = law.update(t, &m, &r, &Disturbance::default());
        assert!(c.diagnostics.s_position[0].abs() < 1e-15, "S = {}", c.diagnostics.s_position[0]);
        if k > 0 {
            let eddot = fprime(e) * edot;
            let u = c.diagnostics.u_position_world[0];
            assert!((u - eddot).abs() < 0.01 * eddot.abs(), "t={t}: u {u} vs eddot {eddot}");
        }
        // RK4 with 10 sub-steps to the next sample
        for _ in 0..10 {
            let dt = H / 10.0;
            let k1 = f(e);
            let k2 = f(e + 0.5 * dt * k1);
            let k3 = f(e + 0.5 * dt * k2);
            let k4 = f(e + dt * k3);
            e += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        }
    }
}

/// Fractional surface against closed forms, linear exponents D = I = 1, sign inside, exact
/// T2, error `e = t^2`: `S = 2t + (c1 + c2) Gamma(3)/Gamma(3.6) t^2.6` (eq. 9 with
/// `I^0.6 t^2`) and the equivalent control `u = -(c1 + c2) Gamma(3)/Gamma(2.6) t^1.6` (eq. 12
/// with `D^0.4 t^2`). GL is first-order accurate in h.
#[test]
fn fractional_surface_matches_closed_form() {
    const GAMMA_3_6: f64 = 3.717_023_853_036_792_6;
    const GAMMA_2_6: f64 = 1.429_624_559_136_304_7;
    let mut params = FoftsmcParams {
        surface_reading: SurfaceReading::SignInside,
        t2_reading: T2Reading::ExactDerivative,
        ..Default::default()
    };
    let p = &mut params.position;
    p.d_exp = 1.0;
    p.i_exp = 1.0;
    p.h1 = [0.0; 3];
    p.h2 = [0.0; 3];
    let c = p.c1[0] + p.c2[0];
    assert_eq!((p.gamma1, p.gamma2), (0.4, 0.6));
    let mut law = Foftsmc::new(params, H).unwrap();
    let r = Reference::default();
    for k in 0..=1000 {
        let t = k as f64 * H;
        let m = Measurement {
            position_world: [t * t, 0.0, 0.0],
            velocity_world: [2.0 * t, 0.0, 0.0],
            ..Default::default()
        };
        let cmd = law.update(t, &m, &r, &Disturbance::default());
        if k % 250 == 0 && k > 0 {
            let s_exact = 2.0 * t + c * 2.0 / GAMMA_3_6 * libm::pow(t, 2.6);
            let u_exact = -c * 2.0 / GAMMA_2_6 * libm::pow(t, 1.6);
            let s = cmd.diagnostics.s_position[0];
            let u = cmd.diagnostics.u_position_world[0];
            assert!((s - s_exact).abs() < 2e-3 * s_exact.abs(), "t={t}: S {s} vs {s_exact}");
            assert!((u - u_exact).abs() < 5e-3 * u_exact.abs(), "t={t}: u {u} vs {u_exact}");
        }
    }
}

/// Flies `law` on the minimal plant to t = 11 s (past the disturbance start), snapshots it by
/// clone and by a postcard round trip, and checks that all three continue bit-identically.
fn snapshot_continues_bit_identically<L>(mut law: L)
where
    L: ControlLaw + Clone + serde::Serialize + serde::de::DeserializeOwned,
{
    let mut plant = MiniQuad::default();
    let mut takeoff = TakeoffReference::new(TakeoffParams::default()).unwrap();
    let n_before = 11_000;
    let n_after = 3_000;
    let step = |law: &mut L, plant: &mut MiniQuad, takeoff: &mut TakeoffReference, k: usize| -> Command {
        let t = k as f64 * H;
        let m = plant.measurement();
        let r = takeoff.sample(t, &m);
        let c = law.update(t, &m, &r, &plant.disturbance());
        plant.step(t, H, &c);
        c
    };
    for k in 0..n_before {
        step(&mut law, &mut plant, &mut takeoff, k);
    }
    let mut cloned = law.clone();
    let bytes = postcard::to_allocvec(&law).unwrap();
    let mut restored: L = postcard::from_bytes(&bytes).unwrap();
    let (mut plant_b, mut plant_c) = (plant, plant);
    let (mut takeoff_b, mut takeoff_c) = (takeoff.clone(), takeoff.clone());
    for k in n_before..n_before + n_after {
        let a = step(&mut law, &mut plant, &mut takeoff, k);
        let b = step(&mut cloned, &mut plant_b, &mut takeoff_b, k);
        let c = step(&mut restored, &mut plant_c, &mut takeoff_c, k);
        let bits = |c: &Command| {
            [c.thrust.to_bits(), c.torque_body[0].to_bits(), c.torque_body[1].to_bits(), c.torque_body[2].to_bits()]
        };
        assert_eq!(bits(&a), bits(&b), "clone diverged at step {k}");
        assert_eq!(bits(&a), bits(&c), "serde round trip diverged at step {k}");
    }
    assert!(plant.p[2] < -0.9, "still hovering: {:?}", plant.p);
}

#[test]
fn snapshots_continue_bit_identically_foftsmc() {
    snapshot_continues_bit_identically(Foftsmc::new(FoftsmcParams::default(), H).unwrap());
}

#[test]
fn snapshots_continue_bit_identically_ftsmc() {
    snapshot_continues_bit_identically(Foftsmc::new(FoftsmcParams::ftsmc(), H).unwrap());
}

#[test]
fn snapshots_continue_bit_identically_pid() {
    snapshot_continues_bit_identically(Pid::new(PidParams::default(), H).unwrap());
}

/// `reset` returns to the freshly constructed behaviour.
#[test]
fn reset_restores_initial_behaviour() {
    let run = |law: &mut dyn ControlLaw| -> Vec<u64> {
        let mut plant = MiniQuad::default();
        let mut takeoff = TakeoffReference::new(TakeoffParams::default()).unwrap();
        (0..2000)
            .map(|k| {
                let t = k as f64 * H;
                let m = plant.measurement();
                let r = takeoff.sample(t, &m);
                let c = law.update(t, &m, &r, &plant.disturbance());
                plant.step(t, H, &c);
                c.torque_body[1].to_bits() ^ c.thrust.to_bits()
            })
            .collect()
    };
    let mut laws: Vec<Box<dyn ControlLaw>> = vec![
        Box::new(Foftsmc::new(FoftsmcParams::default(), H).unwrap()),
        Box::new(Pid::new(PidParams::default(), H).unwrap()),
    ];
    for law in laws.iter_mut() {
        let first = run(law.as_mut());
        law.reset();
        assert_eq!(first, run(law.as_mut()));
    }
}

#[test]
fn invalid_parameters_are_rejected_with_names() {
    use controllers::ParameterError;
    let mut p = FoftsmcParams::default();
    p.position.gamma1 = 1.5;
    let err = Foftsmc::new(p, H).unwrap_err();
    assert_eq!(err, ParameterError::OutsideUnitInterval { name: "position.gamma1".into(), value: 1.5 });
    assert_eq!(err.to_string(), "position.gamma1 must be in [0, 1], got 1.5");
    let err = Foftsmc::new(FoftsmcParams::default(), 0.0).unwrap_err();
    assert_eq!(err.to_string(), "sample period h must be finite and > 0, got 0");
    let mut p = FoftsmcParams::default();
    p.allocation.tilt_max = 2.0;
    assert_eq!(Foftsmc::new(p, H).unwrap_err(), ParameterError::TiltMax(2.0));
    let mut p = PidParams::default();
    p.kp_rate[2] = -1.0;
    let err = Pid::new(p, H).unwrap_err();
    assert_eq!(err.to_string(), "kp_rate[2] must be finite and >= 0, got -1");
}
