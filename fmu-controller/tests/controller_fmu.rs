//! The controller FMUs through the C ABI against the control laws called directly, sampling
//! with communication steps longer than the sample period, and parameter errors.

use controllers::reference::{ReferenceMode, ReferenceSource, TakeoffParams};
use controllers::{Disturbance, Foftsmc, FoftsmcParams, Measurement, Pid, PidParams, Reference};
use fmi_core::BaseType;
use fmi2_conformance::{ERROR, Fmu, Instance, OK};

fn fmu(identifier: &str) -> Fmu {
    let description = fmu_controller::fmi2_descriptions()
        .into_iter()
        .map(|d| d.unwrap())
        .find(|d| d.info.model_identifier == identifier)
        .unwrap();
    Fmu::new(fmu_controller::fmi2_api(), description)
}

const MEASURED: [&str; 18] = [
    "x", "y", "z", "vx", "vy", "vz", "phi", "theta", "psi", "p", "q", "r", "F_cd_x", "F_cd_y", "F_cd_z", "tau_cd_x",
    "tau_cd_y", "tau_cd_z",
];

/// A deterministic flight-like measurement and coupling disturbance at time `t`.
fn synthetic_inputs(t: f64) -> [f64; 18] {
    let s = |w: f64, a: f64| a * libm::sin(w * t);
    [
        s(0.3, 0.05),
        s(0.2, 0.03),
        -1.0 + s(0.5, 0.02),
        0.3 * 0.05 * libm::cos(0.3 * t),
        0.2 * 0.03 * libm::cos(0.2 * t),
        0.5 * 0.02 * libm::cos(0.5 * t),
        s(1.1, 0.01),
        s(0.9, 0.02),
        s(0.4, 0.005),
        s(1.3, 0.02),
        s(1.7, 0.03),
        s(0.7, 0.01),
        s(0.6, 0.5),
        s(0.4, 0.2),
        s(0.2, 0.1),
        s(0.3, 0.1),
        s(0.2, 0.9),
        s(0.5, 0.05),
    ]
}

fn split(inputs: &[f64; 18]) -> (Measurement, Disturbance) {
    let a = |i: usize| [inputs[i], inputs[i + 1], inputs[i + 2]];
    (
        Measurement { position_world: a(0), velocity_world: a(3), euler: a(6), omega_body: a(9) },
        Disturbance { f_cd_world: a(12), tau_cd_body: a(15) },
    )
}

/// Runs the FMU for `n` communication steps of `h`, inputs refreshed every `input_period`
/// steps; returns F, tau_x, tau_y, tau_z after each step.
fn run_fmu(i: &Instance<'_>, h: f64, n: usize, input_period: usize) -> Vec<[f64; 4]> {
    let inputs: Vec<u32> = MEASURED.iter().map(|name| i.fmu.vr(name)).collect();
    let outputs: Vec<u32> = ["F", "tau_x", "tau_y", "tau_z"].iter().map(|name| i.fmu.vr(name)).collect();
    let mut trace = Vec::new();
    let mut t = 0.0;
    for k in 0..n {
        if k % input_period == 0 {
            assert_eq!(i.set_real(&inputs, &synthetic_inputs(k as f64 * h)), OK);
        }
        assert_eq!(i.do_step(t, h), OK, "{:?}", i.log_entries());
        t += h;
        let y = i.get_real(&outputs).unwrap();
        trace.push([y[0], y[1], y[2], y[3]]);
    }
    trace
}

#[test]
fn each_fmu_computes_exactly_what_its_law_computes() {
    let h = 1e-3;
    let n = 3000;
    for identifier in ["Foftsmc", "Ftsmc", "Pid"] {
        let fmu = fmu(identifier);
        let i = fmu.instantiate(identifier);
        i.initialize();
        let through_fmu = run_fmu(&i, h, n, 1);

        let mut source = ReferenceSource::new(ReferenceMode::Takeoff, TakeoffParams::default()).unwrap();
        let mut foftsmc = match identifier {
            "Foftsmc" => Some(Foftsmc::new(FoftsmcParams::default(), h).unwrap()),
            "Ftsmc" => Some(Foftsmc::new(FoftsmcParams::ftsmc(), h).unwrap()),
            _ => None,
        };
        let mut pid = Pid::new(PidParams::default(), h).unwrap();
        for (k, expected) in through_fmu.iter().enumerate() {
            let t = k as f64 * h;
            let (m, d) = split(&synthetic_inputs(t));
            let reference = source.reference(t, &m, &Reference::default());
            let c = match foftsmc.as_mut() {
                Some(law) => law.update(t, &m, &reference, &d),
                None => pid.update(t, &m, &reference, &d),
            };
            let direct = [c.thrust, c.torque_body[0], c.torque_body[1], c.torque_body[2]];
            assert_eq!(direct.map(f64::to_bits), expected.map(f64::to_bits), "{identifier} differs at sample {k}");
        }
    }
}

#[test]
fn a_long_communication_step_runs_every_sample() {
    // 5 ms communication steps with 1 ms sampling equal 1 ms steps with inputs held for 5 ms.
    for identifier in ["Foftsmc", "Pid"] {
        let fmu = fmu(identifier);
        let fine = fmu.instantiate("fine");
        fine.initialize();
        let fine_trace = run_fmu(&fine, 1e-3, 2000, 5);
        let coarse = fmu.instantiate("coarse");
        coarse.initialize();
        let coarse_trace = run_fmu(&coarse, 5e-3, 400, 1);
        for (k, c) in coarse_trace.iter().enumerate() {
            let f = fine_trace[5 * k + 4];
            let rel = (0..4).map(|j| (c[j] - f[j]).abs() / (1.0 + f[j].abs())).fold(0.0, f64::max);
            // Sample instants are k * 1 ms in both runs; only the inputs' timing could differ.
            assert!(rel < 1e-12, "{identifier}: step {k}: {c:?} vs {f:?}");
        }
    }
}

#[test]
fn external_reference_mode_tracks_the_reference_inputs() {
    let fmu = fmu("Foftsmc");
    let i = fmu.instantiate("external");
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.enter_initialization(), OK);
    assert_eq!(i.set_integer(&[fmu.vr("reference_mode")], &[1]), OK);
    assert_eq!(i.exit_initialization(), OK);
    assert_eq!(i.set_real(&[fmu.vr("x_ref_in"), fmu.vr("z_ref_in")], &[0.25, -2.0]), OK);
    assert_eq!(i.do_step(0.0, 1e-3), OK);
    assert_eq!(i.get_real(&[fmu.vr("x_r"), fmu.vr("z_r")]).unwrap(), vec![0.25, -2.0]);
}

#[test]
fn invalid_parameters_are_rejected_with_a_message() {
    let fmu = fmu("Foftsmc");
    // Outside the declared range: refused when set.
    let i = fmu.instantiate("range");
    assert_eq!(i.set_real(&[fmu.vr("gamma_p1")], &[1.5]), ERROR);
    assert!(i.logged("outside its range"), "{:?}", i.log_entries());
    // Inconsistent values: refused when initialization ends, naming the parameter.
    let i = fmu.instantiate("inconsistent");
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.enter_initialization(), OK);
    assert_eq!(i.set_real(&[fmu.vr("thrust_max")], &[0.0]), OK);
    assert_eq!(i.exit_initialization(), ERROR);
    assert!(i.logged("thrust_max"), "{:?}", i.log_entries());
    // Each FMU lists only its own parameters.
    let names =
        |id: &str| -> Vec<&'static str> { self::fmu(id).description.variables.iter().map(|v| v.name).collect() };
    assert!(names("Foftsmc").contains(&"gamma_p1"));
    assert!(!names("Ftsmc").contains(&"gamma_p1"), "Ftsmc has the integer orders built in");
    assert!(!names("Pid").contains(&"c1_x") && names("Pid").contains(&"kp_vx"));
    assert!(fmu.value_references(BaseType::Float64, Some(fmi_core::Causality::Output)).len() >= 4);
}
