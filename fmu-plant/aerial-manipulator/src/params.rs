//! Physical and numerical parameters of the aerial manipulator (paper Section 4.1, Tables 1-2).
//!
//! Frames: world NED (gravity is `+g e3`), body FRD at the UAV centre of mass `O`. The arm's
//! DH base frame 0 coincides with the body frame (origin `O`, axes FRD): with Table 2 this
//! makes the arm hang below the UAV and puts the system COM about 4.9 cm below `O` at the
//! nominal pose `q = (0, 0, -pi/2, 0)` (docs/models.md, "The plant").

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

pub use crate::joints::N_LINKS;
use crate::trajectory::ArmSource;

/// One rigid link of the arm (paper Table 1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Link {
    /// Link mass `m_j` [kg].
    pub mass: f64,
    /// Centre of mass `^j r_cj` in the link's own DH frame `j` [m].
    pub com_link: Vector3<f64>,
    /// Inertia tensor `I_j^{cj}` about the link COM, in link frame `j` axes [kg m^2].
    pub inertia_com_link: Matrix3<f64>,
}

/// One row of the modified (Craig) Denavit-Hartenberg table (paper Table 2):
/// `^{i-1}T_i = RotX(alpha_{i-1}) TransX(a_{i-1}) RotZ(theta_i) TransZ(d_i)` with
/// `theta_i = q_i + theta_offset_i`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DhRow {
    /// `alpha_{i-1}` [rad].
    pub alpha_prev: f64,
    /// `a_{i-1}` [m].
    pub a_prev: f64,
    /// `d_i` [m].
    pub d: f64,
    /// Constant offset added to the joint coordinate: `theta_i = q_i + theta_offset` [rad].
    pub theta_offset: f64,
}

/// All parameters of the plant. `Default` gives the paper's values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// UAV mass `m_b` [kg] (paper: 2.65 kg).
    pub base_mass: f64,
    /// UAV inertia `^B I_b = J_b` about `O`, body axes [kg m^2] (paper: 0.05 I).
    pub base_inertia_body: Matrix3<f64>,
    /// Wheelbase `l` [m] (paper: 0.55 m). Informational only: thrust and torques are inputs,
    /// so no motor mixing uses it.
    pub wheelbase: f64,
    /// Gravitational acceleration `g` [m/s^2]; world gravity is `+g e3` (NED).
    /// The paper gives no value; we use 9.81 m/s^2.
    pub gravity: f64,
    /// Links 1..4 (Table 1).
    pub links: [Link; N_LINKS],
    /// Modified DH rows 1..4 (Table 2).
    pub dh: [DhRow; N_LINKS],
    /// Where the joint motion comes from (eq. 26 trajectory or external inputs).
    pub arm: ArmSource,
    /// Fixed internal step of the classic RK4 integrator [s].
    pub dt_internal: f64,
    /// Divergence guard: a step that ends with `|v_world|` above this fails [m/s].
    pub max_speed: f64,
    /// Divergence guard: a step that ends with `|omega_body|` above this fails [rad/s].
    pub max_rate: f64,
    /// Divergence guard: a step that ends with `|p_world|` above this fails [m].
    pub max_distance: f64,
}

impl Params {
    /// Arm mass `m_m = sum m_j` [kg].
    pub fn arm_mass(&self) -> f64 {
        self.links.iter().map(|l| l.mass).sum()
    }

    /// Total mass `m_UAM = m_b + m_m` [kg] (paper values: 3.353 kg).
    pub fn total_mass(&self) -> f64 {
        self.base_mass + self.arm_mass()
    }

    /// Checks that the parameters describe a physical system and a usable integrator.
    pub fn validate(&self) -> Result<(), crate::PlantError> {
        use crate::PlantError;
        let finite_pos = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(PlantError::ParameterNotPositive { name: name.to_string(), value: v })
            }
        };
        finite_pos("base_mass", self.base_mass)?;
        finite_pos("dt_internal", self.dt_internal)?;
        finite_pos("max_speed", self.max_speed)?;
        finite_pos("max_rate", self.max_rate)?;
        finite_pos("max_distance", self.max_distance)?;
        if !(self.gravity.is_finite()) {
            return Err(PlantError::ParameterNotFinite { name: "gravity".to_string(), value: self.gravity });
        }
        if !self.wheelbase.is_finite() {
            return Err(PlantError::ParameterNotFinite { name: "wheelbase".to_string(), value: self.wheelbase });
        }
        spd("base_inertia_body", &self.base_inertia_body)?;
        for (j, l) in self.links.iter().enumerate() {
            finite_pos(&format!("links[{j}].mass"), l.mass)?;
            if !l.com_link.iter().all(|x| x.is_finite()) {
                return Err(PlantError::ParameterComponentNotFinite { name: format!("links[{j}].com_link") });
            }
            spd(&format!("links[{j}].inertia_com_link"), &l.inertia_com_link)?;
        }
        for (j, r) in self.dh.iter().enumerate() {
            if ![r.alpha_prev, r.a_prev, r.d, r.theta_offset].iter().all(|x| x.is_finite()) {
                return Err(PlantError::ParameterComponentNotFinite { name: format!("dh[{j}]") });
            }
        }
        self.arm.validate()
    }
}

/// Symmetric positive definite check of an inertia tensor.
fn spd(name: &str, m: &Matrix3<f64>) -> Result<(), crate::PlantError> {
    let sym = (m - m.transpose()).abs().max() <= 1e-12 * m.abs().max();
    if m.iter().all(|x| x.is_finite()) && sym && m.cholesky().is_some() {
        Ok(())
    } else {
        Err(crate::PlantError::InertiaNotPositiveDefinite { name: name.to_string(), matrix: *m })
    }
}

/// Table 1 inertia tensor, `x 1e-6 kg m^2`. NOTE: the paper prints the *same* tensor for all
/// four links, which is almost certainly a copy error (link 1 and link 4 differ in mass by a
/// factor 2); we use the values as given because there is no better source.
fn table1_inertia() -> Matrix3<f64> {
    Matrix3::new(
        290.2, 0.3, 32.5, //
        0.3, 324.2, 2.1, //
        32.5, 2.1, 141.3,
    ) * 1e-6
}

impl Default for Params {
    fn default() -> Self {
        let link = |mass: f64, com_mm: [f64; 3]| Link {
            mass,
            com_link: Vector3::from(com_mm) * 1e-3,
            inertia_com_link: table1_inertia(),
        };
        let deg = std::f64::consts::PI / 180.0;
        Params {
            base_mass: 2.65,
            base_inertia_body: Matrix3::identity() * 0.05,
            wheelbase: 0.55,
            gravity: 9.81,
            // Table 1: masses (Section 4.1) and COMs in link frames [mm].
            links: [
                link(0.238, [-6.8, 0.3, -48.8]),
                link(0.123, [107.1, -10.6, 0.5]),
                link(0.118, [94.3, 0.0, 0.5]),
                link(0.224, [60.5, 6.1, 0.0]),
            ],
            // Table 2 (modified DH, Craig).
            dh: [
                DhRow { alpha_prev: 0.0, a_prev: 0.012, d: 0.0935, theta_offset: 0.0 },
                DhRow { alpha_prev: -90.0 * deg, a_prev: 0.0, d: 0.0, theta_offset: -1.3855 },
                DhRow { alpha_prev: 0.0, a_prev: 0.13023, d: 0.0, theta_offset: 1.3855 },
                DhRow { alpha_prev: 0.0, a_prev: 0.124, d: 0.0, theta_offset: 0.0 },
            ],
            arm: ArmSource::default(),
            dt_internal: 1e-3,
            max_speed: 1e4,
            max_rate: 1e4,
            max_distance: 1e7,
        }
    }
}
