//! The paper's scenario (section 4.1) on the project's exact plant (`aerial_manipulator`):
//! take-off from the origin to hover at 1 m altitude, arm motion eq. (26) from t = 10 s,
//! 40 s at h = 1 ms, for FOFTSMC, FTSMC (same gains, integer orders) and PID (paper gains).
//!
//! Asserted: each law converges and keeps its errors within a few times what it measures
//! here (the sliding-mode laws: 0.5 mm and 10 mrad; PID: 0.3 m and 50 mrad), and the paper's
//! ordering FOFTSMC < FTSMC < PID (RMS over [10, 40] s) in y, phi and theta, where it holds on
//! this plant; in x, z and psi both sliding-mode laws beat PID by 5x or more (their order
//! there, at micrometres, is not a property of the physics). Run with
//! `cargo test -p controllers --test paper_scenario -- --nocapture` to see the table.

mod common;

use common::plant::AerialManipulator;
use common::{AXES, Stats, Trace, fly, format_stats, stats};
use controllers::laws::{SurfaceReading, T2Reading};
use controllers::{ControlLaw, Foftsmc, FoftsmcParams, Pid, PidParams};

const H: f64 = 1e-3;
const T_END: f64 = 40.0;

fn run(law: &mut dyn ControlLaw) -> Trace {
    fly(law, &mut AerialManipulator::paper(), H, T_END)
}

/// The paper's Table 3 (signed max / "root", same units as printed there), for comparison.
const PAPER_TABLE3: &str = "\
paper Table 3 (x,y in 1e-3 m; z in m (absolute altitude, self-inconsistent); phi,theta in 1e-3 rad; psi in 1e-5 rad):
  PID      x 8.46/3.18  y 25.38/9.54  z 1.006/1.040  phi 14.90/7.12  theta -6.40/0.78  psi -14.02/1.65
  FTSMC    x 7.91/1.36  y 15.82/2.73  z 1.006/1.035  phi 9.89/4.74   theta -5.30/0.81  psi -2.20/0.39
  FOFTSMC  x 0.97/0.39  y 0.90/0.51   z 1.005/1.030  phi 0.95/0.48   theta -2.60/0.31  psi -0.067/0.0079
";

/// Converged, and every error within `position` [m] and `attitude` [rad] over the whole flight.
fn assert_converged(name: &str, trace: &Trace, position: f64, attitude: f64) {
    let last = *trace.t.last().unwrap();
    assert!(last >= T_END - 2.0 * H, "{name}: stopped (diverged) at t = {last}");
    let m = trace.final_measurement;
    assert!((m.position_world[2] + 1.0).abs() < 0.02, "{name}: final position {:?}", m.position_world);
    assert!(
        libm::hypot(m.position_world[0], m.position_world[1]) < 0.3,
        "{name}: final position {:?}",
        m.position_world
    );
    let s = stats(trace, 0.0);
    for i in 0..3 {
        assert!(s.signed_max[i].abs() < position, "{name}: {} error {}", AXES[i], s.signed_max[i]);
        assert!(s.signed_max[3 + i].abs() < attitude, "{name}: {} error {}", AXES[3 + i], s.signed_max[3 + i]);
    }
}

#[test]
fn paper_scenario_all_three_controllers() {
    let mut results: Vec<(&str, Stats, Stats)> = Vec::new();
    // Bounds [m], [rad]: measured max |error| 0.13 mm and 3.7 mrad (sliding-mode laws), 0.17 m
    // and 19 mrad (PID).
    let laws: Vec<(&str, Box<dyn ControlLaw>, f64, f64)> = vec![
        ("FOFTSMC", Box::new(Foftsmc::new(FoftsmcParams::default(), H).unwrap()), 5e-4, 1e-2),
        ("FTSMC", Box::new(Foftsmc::new(FoftsmcParams::ftsmc(), H).unwrap()), 5e-4, 1e-2),
        ("PID", Box::new(Pid::new(PidParams::default(), H).unwrap()), 0.3, 5e-2),
    ];
    let mut table = String::from(
        "errors in mm (x, y, z w.r.t. the reference) and mrad (phi, theta w.r.t. level, psi w.r.t. 0):\n\
         law      stat               x          y          z        phi      theta        psi\n",
    );
    for (name, mut law, position, attitude) in laws {
        let trace = run(law.as_mut());
        let (full, late) = (stats(&trace, 0.0), stats(&trace, 10.0));
        table.push_str(&format_stats(name, &full, &late));
        assert_converged(name, &trace, position, attitude);
        results.push((name, full, late));
    }
    eprintln!("{table}{PAPER_TABLE3}");
    // FOFTSMC < FTSMC < PID (RMS over [10, 40] s): reported for every axis, asserted where
    // the paper's ordering holds on this plant; elsewhere both sliding-mode laws beat PID 5x.
    let rms = |law: usize, i: usize| results[law].2.rms[i];
    let order = |i: usize| rms(0, i) < rms(1, i) && rms(1, i) < rms(2, i);
    for (i, axis) in AXES.iter().enumerate() {
        eprintln!("ordering FOFTSMC < FTSMC < PID in rms[10,T] of {axis:<5}: {}", order(i));
    }
    for i in [1, 3, 4] {
        assert!(order(i), "{}: FOFTSMC < FTSMC < PID fails: {} {} {}", AXES[i], rms(0, i), rms(1, i), rms(2, i));
    }
    for i in [0, 2, 5] {
        assert!(5.0 * rms(0, i).max(rms(1, i)) < rms(2, i), "{}: {} {} {}", AXES[i], rms(0, i), rms(1, i), rms(2, i));
    }
}

/// The readings of (9) and (12) on the exact plant (the evidence for the default,
/// SignInside + ExactDerivative). For the integer-order FTSMC all four coincide up to the
/// |e|^{I-1} floor, so only FOFTSMC is compared.
#[test]
fn paper_scenario_readings_of_eq9_and_eq12() {
    let mut table = String::from("FOFTSMC readings, errors in mm / mrad:\n");
    for surface in [SurfaceReading::SignOutside, SurfaceReading::SignInside] {
        for t2 in [T2Reading::AsPrinted, T2Reading::ExactDerivative] {
            let params = FoftsmcParams { surface_reading: surface, t2_reading: t2, ..Default::default() };
            let trace = run(&mut Foftsmc::new(params, H).unwrap());
            table.push_str(&format!("{surface:?} / {t2:?} (ran to t = {:.3} s)\n", trace.t.last().unwrap()));
            table.push_str(&format_stats("", &stats(&trace, 0.0), &stats(&trace, 10.0)));
            if (surface, t2) == (SurfaceReading::SignInside, T2Reading::ExactDerivative) {
                assert_converged("default reading", &trace, 5e-4, 1e-2);
            }
        }
    }
    eprintln!("{table}");
}
