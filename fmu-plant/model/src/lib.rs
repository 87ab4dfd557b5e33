//! Aerial-manipulator plant: quadrotor + 4-DOF arm.
