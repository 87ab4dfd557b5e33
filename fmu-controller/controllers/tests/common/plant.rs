//! Adapter: the `aerial_manipulator` plant as a [`TestPlant`].

use aerial_manipulator::{InitialState, Inputs, Params, Plant};
use controllers::{Command, Disturbance, Measurement};

use super::TestPlant;

/// The physically exact plant of the project (quadrotor + 4-DOF arm, eq. 26 from t = 10 s).
#[derive(Debug, Clone)]
pub struct AerialManipulator(pub Plant);

impl AerialManipulator {
    pub fn paper() -> Self {
        Self::with_params(Params::default())
    }
    pub fn with_params(params: Params) -> Self {
        Self(Plant::new(params, InitialState::default()).expect("plant"))
    }
}

fn arr<V: std::ops::Index<usize, Output = f64>>(v: V) -> [f64; 3] {
    [v[0], v[1], v[2]]
}

impl TestPlant for AerialManipulator {
    fn measurement(&self) -> Measurement {
        Measurement {
            position_world: arr(self.0.position_world()),
            velocity_world: arr(self.0.velocity_world()),
            euler: arr(self.0.euler_zyx()),
            omega_body: arr(self.0.omega_body()),
        }
    }
    fn disturbance(&self) -> Disturbance {
        Disturbance { f_cd_world: arr(self.0.f_cd_world()), tau_cd_body: arr(self.0.tau_cd_body()) }
    }
    fn step(&mut self, t: f64, h: f64, cmd: &Command) {
        let inputs = Inputs { thrust: cmd.thrust, torque_body: cmd.torque_body.into() };
        self.0.step(t, h, &inputs, None).expect("plant step");
    }
}
