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
    /// value = num / den with den ∈ {2, 3, 4}: t^value = (t^(1/den))^num by sqrt / cbrt.
    frac: Option<(i32, u8)>,
}

impl Power {
    pub fn new(value: f64) -> Self {
        let near_int = |x: f64| {
            let r = x.round();
            ((x - r).abs() < 1e-12 && r.abs() < 1000.0).then_some(r as i32)
        };
        let int = near_int(value);
        let frac = if int.is_some() {
            None
        } else {
            [2u8, 3, 4]
                .into_iter()
                .find_map(|den| near_int(value * den as f64).map(|num| (num, den)))
        };
        Power { value, int, frac }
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
            None => match self.frac {
                Some((num, den)) => {
                    let root = match den {
                        2 => t.sqrt(),
                        3 => t.cbrt(),
                        _ => t.sqrt().sqrt(),
                    };
                    root.powi(num)
                }
                None if t == 0.0 => {
                    if self.value > 0.0 {
                        0.0
                    } else {
                        1.0
                    }
                }
                None => t.powf(self.value),
            },
        }
    }
}
