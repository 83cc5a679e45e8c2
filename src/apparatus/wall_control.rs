//! World-level control of the apparatus: wall motion, servo, activation, load reference points,
//! and the per-step advance of the walls.

use super::wall_motion::{Servo, WallMotion};
use crate::error::{check_finite_vec, DemError, DemResult};
use crate::math::{Point3, Vec3};
use crate::world::world::World;

impl World {
    pub fn check_wall(&self, id: usize) -> DemResult<()> {
        if id >= self.walls.len() {
            return Err(DemError::UnknownIndex {
                kind: "wall",
                index: id,
                count: self.walls.len(),
            });
        }
        Ok(())
    }

    /// Prescribe a wall's motion: a velocity table, rotation about `axis_point` (world).
    pub fn set_wall_motion(
        &mut self,
        id: usize,
        motion: WallMotion,
        axis_point: Vec3,
    ) -> DemResult<()> {
        self.check_wall(id)?;
        check_finite_vec("axis_point", axis_point.as_slice())?;
        let t = self.time;
        let w = &mut self.walls[id];
        let (v, om) = motion.rates(t);
        w.motion = motion;
        w.axis_point = axis_point;
        w.velocity = v + w.servo.map_or(Vec3::zeros(), |s| s.axis * s.speed);
        w.omega = om;
        self.forces_valid = false;
        Ok(())
    }

    /// Drive a wall along `servo.axis` by the PID controller (replaces any earlier servo).
    pub fn set_wall_servo(&mut self, id: usize, servo: Option<Servo>) -> DemResult<()> {
        self.check_wall(id)?;
        self.walls[id].servo = servo;
        Ok(())
    }

    /// Switch a wall on or off now (`at` = None) or at time `at`.
    pub fn set_wall_active(&mut self, id: usize, active: bool, at: Option<f64>) -> DemResult<()> {
        self.check_wall(id)?;
        match at {
            None => {
                self.walls[id].active = active;
                self.walls[id].switch = None;
                self.forces_valid = false;
            }
            Some(t) => {
                if !t.is_finite() {
                    return Err(DemError::invalid("time", t, "must be finite"));
                }
                self.walls[id].switch = Some((t, active));
            }
        }
        Ok(())
    }

    /// The world point (at the wall's current pose) its torque is reported about; it then moves
    /// with the wall.
    pub fn set_wall_torque_point(&mut self, id: usize, point: Vec3) -> DemResult<()> {
        self.check_wall(id)?;
        check_finite_vec("torque_point", point.as_slice())?;
        let w = &mut self.walls[id];
        w.torque_point = w.pose.inverse_transform_point(&Point3::from(point)).coords;
        self.forces_valid = false;
        Ok(())
    }

    /// Move every wall by one step (called between the drift and the force evaluation).
    pub(crate) fn advance_walls(&mut self, dt: f64) {
        let t = self.time;
        for w in self.walls.iter_mut() {
            w.advance(t, dt);
        }
    }
}
