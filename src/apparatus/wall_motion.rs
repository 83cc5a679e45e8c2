//! Prescribed wall motion (velocity tables) and the servo (PID) controller.

use crate::error::{check_finite_vec, check_positive, DemError, DemResult};
use crate::math::Vec3;

/// One row of a wall's motion table: from `time` on, the translation velocity and the angular
/// velocity (about the wall's axis point) interpolate linearly to the next row.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MotionKey {
    pub time: f64,
    pub velocity: Vec3,
    pub omega: Vec3,
}

/// Piecewise-linear velocity vs time; constant before the first and after the last row. An
/// empty table is a fixed wall; one row is a constant rate.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WallMotion {
    pub keys: Vec<MotionKey>,
}

impl WallMotion {
    pub fn constant(velocity: Vec3, omega: Vec3) -> Self {
        WallMotion {
            keys: vec![MotionKey {
                time: 0.0,
                velocity,
                omega,
            }],
        }
    }

    pub fn table(keys: Vec<MotionKey>) -> DemResult<Self> {
        for (k, key) in keys.iter().enumerate() {
            if !key.time.is_finite() {
                return Err(DemError::invalid(
                    &format!("table[{k}].time"),
                    key.time,
                    "must be finite",
                ));
            }
            check_finite_vec(&format!("table[{k}].velocity"), key.velocity.as_slice())?;
            check_finite_vec(
                &format!("table[{k}].angular_velocity"),
                key.omega.as_slice(),
            )?;
            if k > 0 && key.time <= keys[k - 1].time {
                return Err(DemError::invalid(
                    &format!("table[{k}].time"),
                    key.time,
                    "times must increase strictly",
                ));
            }
        }
        Ok(WallMotion { keys })
    }

    /// (velocity, angular velocity) at time `t`.
    /// No key of the table moves the wall.
    pub fn is_still(&self) -> bool {
        self.keys
            .iter()
            .all(|k| k.velocity == Vec3::zeros() && k.omega == Vec3::zeros())
    }

    pub fn rates(&self, t: f64) -> (Vec3, Vec3) {
        let k = &self.keys;
        match k.len() {
            0 => (Vec3::zeros(), Vec3::zeros()),
            _ if t <= k[0].time => (k[0].velocity, k[0].omega),
            n if t >= k[n - 1].time => (k[n - 1].velocity, k[n - 1].omega),
            _ => {
                let j = k.partition_point(|r| r.time <= t);
                let (a, b) = (&k[j - 1], &k[j]);
                let s = (t - a.time) / (b.time - a.time);
                (
                    a.velocity + (b.velocity - a.velocity) * s,
                    a.omega + (b.omega - a.omega) * s,
                )
            }
        }
    }
}

/// PID control of a wall's speed along `axis` to hold the load the particles put on it.
///
/// The load is the compressive force along the axis, L = −F_wall · axis (the servo moves the
/// wall along +axis to raise it). Error e = L_target − L; speed
/// u = kp e + ki ∫e dt + kd de/dt, clamped to |u| ≤ v_max. Anti-windup by conditional
/// integration: the integral is not advanced in a step where the output saturates in the
/// direction the error pushes, nor while the wall carries no load (no contact yet), so an
/// approach through empty space does not wind it up. The state (integral, last error, speed)
/// is world state.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Servo {
    pub axis: Vec3,
    pub target_force: f64,
    pub kp: f64,
    pub ki: f64,
    pub kd: f64,
    pub v_max: f64,
    pub integral: f64,
    pub last_error: Option<f64>,
    pub speed: f64,
}

impl Servo {
    pub fn new(
        axis: Vec3,
        target_force: f64,
        kp: f64,
        ki: f64,
        kd: f64,
        v_max: f64,
    ) -> DemResult<Self> {
        check_finite_vec("axis", axis.as_slice())?;
        if axis.norm() < 1e-300 {
            return Err(DemError::invalid(
                "axis",
                format!("{:?}", axis.as_slice()),
                "must be non-zero",
            ));
        }
        check_positive("target_force", target_force)?;
        for (name, g) in [("kp", kp), ("ki", ki), ("kd", kd)] {
            if !(g.is_finite() && g >= 0.0) {
                return Err(DemError::invalid(name, g, "must be finite and >= 0"));
            }
        }
        check_positive("v_max", v_max)?;
        Ok(Servo {
            axis: axis.normalize(),
            target_force,
            kp,
            ki,
            kd,
            v_max,
            integral: 0.0,
            last_error: None,
            speed: 0.0,
        })
    }

    /// The load the servo measures from the force the particles exert on the wall.
    pub fn load(&self, wall_force: &Vec3) -> f64 {
        -wall_force.dot(&self.axis)
    }

    /// Advance the controller by `dt` with the current wall force; returns the speed along axis.
    pub fn update(&mut self, wall_force: &Vec3, dt: f64) -> f64 {
        let load = self.load(wall_force);
        let e = self.target_force - load;
        let de = self.last_error.map_or(0.0, |l| (e - l) / dt);
        let trial = self.integral + e * dt;
        let u = self.kp * e + self.ki * trial + self.kd * de;
        let saturated = u.abs() > self.v_max;
        // Anti-windup: no integration while the output saturates in the error's direction, nor
        // while the wall carries no load at all (approach through empty space).
        if !(saturated && u.signum() == e.signum()) && load != 0.0 {
            self.integral = trial;
        }
        let u =
            (self.kp * e + self.ki * self.integral + self.kd * de).clamp(-self.v_max, self.v_max);
        self.last_error = Some(e);
        self.speed = u;
        u
    }
}
