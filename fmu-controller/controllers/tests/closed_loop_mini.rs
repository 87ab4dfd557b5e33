//! Closed loop on the minimal rigid-body quadrotor (tests/common): all three laws converge to
//! hover at 1 m and reject the arm-like gravity moment; comparison of the readings of (9)/(12).

mod common;

use common::{MiniQuad, fly, format_stats, stats};
use controllers::laws::{SurfaceReading, T2Reading};
use controllers::{ControlLaw, Foftsmc, FoftsmcParams, Pid, PidParams};

const H: f64 = 1e-3;

fn check_converged(name: &str, trace: &common::Trace, t_end: f64, pos_tol: f64, att_tol: f64) {
    let last_t = *trace.t.last().unwrap();
    assert!(last_t >= t_end - 2.0 * H, "{name}: diverged at t = {last_t}");
    let m = trace.final_measurement;
    assert!((m.position_world[2] + 1.0).abs() < pos_tol, "{name}: final z {:?}", m.position_world);
    let late = stats(trace, 10.0);
    for i in 0..3 {
        assert!(late.signed_max[i].abs() < pos_tol, "{name}: axis {i} max error {:?}", late.signed_max);
        assert!(late.signed_max[3 + i].abs() < att_tol, "{name}: angle {i} max error {:?}", late.signed_max);
    }
}

#[test]
fn all_laws_converge_to_hover_on_minimal_plant() {
    let t_end = 25.0;
    // (name, law, position tolerance m, attitude tolerance rad) after t = 10 s. The PID's
    // rate integrator needs seconds to build up the 0.93 N m moment, hence its larger bound.
    let laws: Vec<(&str, Box<dyn ControlLaw>, f64, f64)> = vec![
        ("FOFTSMC", Box::new(Foftsmc::new(FoftsmcParams::default(), H).unwrap()), 0.01, 0.02),
        ("FTSMC", Box::new(Foftsmc::new(FoftsmcParams::ftsmc(), H).unwrap()), 0.01, 0.02),
        ("PID", Box::new(Pid::new(PidParams::default(), H).unwrap()), 0.3, 0.05),
    ];
    for (name, mut law, pos_tol, att_tol) in laws {
        let trace = fly(law.as_mut(), &mut MiniQuad::default(), H, t_end);
        eprint!("{}", format_stats(name, &stats(&trace, 0.0), &stats(&trace, 10.0)));
        check_converged(name, &trace, t_end, pos_tol, att_tol);
    }
}

#[test]
fn readings_of_eq9_and_eq12_on_minimal_plant() {
    let t_end = 25.0;
    for surface in [SurfaceReading::SignOutside, SurfaceReading::SignInside] {
        for t2 in [T2Reading::AsPrinted, T2Reading::ExactDerivative] {
            let params = FoftsmcParams { surface_reading: surface, t2_reading: t2, ..Default::default() };
            let mut law = Foftsmc::new(params, H).unwrap();
            let trace = fly(&mut law, &mut MiniQuad::default(), H, t_end);
            let name = format!("{surface:?}/{t2:?}");
            eprintln!("{name}:");
            eprint!("{}", format_stats("", &stats(&trace, 0.0), &stats(&trace, 10.0)));
            // every reading must at least fly; the default must meet the convergence bounds
            check_converged(&name, &trace, t_end, 0.05, 0.2);
            if (surface, t2) == (SurfaceReading::SignInside, T2Reading::ExactDerivative) {
                check_converged(&name, &trace, t_end, 0.01, 0.02);
            }
        }
    }
}
