//! The engine's math types: nalgebra, f64 throughout.

pub use nalgebra::{Matrix3, Matrix4, Point3, Unit, UnitQuaternion, Vector3, Vector4};

pub type Vec3 = Vector3<f64>;
pub type Mat3 = Matrix3<f64>;
pub type Quat = UnitQuaternion<f64>;

/// An orthonormal pair of tangent vectors perpendicular to the unit vector `n`.
pub fn tangent_basis(n: &Vec3) -> (Vec3, Vec3) {
    let a = if n.x.abs() < 0.6 {
        Vec3::x()
    } else if n.y.abs() < 0.6 {
        Vec3::y()
    } else {
        Vec3::z()
    };
    let t1 = (a - n * n.dot(&a)).normalize();
    let t2 = n.cross(&t1);
    (t1, t2)
}

/// `t^k` for a non-negative base, with integer fast path when the exponent is integral.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Power {
    pub value: f64,
    int: Option<i32>,
}

impl Power {
    pub fn new(value: f64) -> Self {
        let r = value.round();
        let int = if (value - r).abs() < 1e-12 && r.abs() < 1000.0 {
            Some(r as i32)
        } else {
            None
        };
        Power { value, int }
    }
    /// The exponent when it is an integer.
    #[inline]
    pub fn int(&self) -> Option<i32> {
        self.int
    }
    #[inline]
    pub fn pow(&self, t: f64) -> f64 {
        match self.int {
            Some(0) => 1.0,
            Some(1) => t,
            Some(2) => t * t,
            Some(k) => t.powi(k),
            None => {
                if t == 0.0 {
                    if self.value > 0.0 {
                        0.0
                    } else {
                        1.0
                    }
                } else {
                    t.powf(self.value)
                }
            }
        }
    }
}
