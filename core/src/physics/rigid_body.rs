//! Rigid-body kinematics and ground contact for the landing model: attitude as a unit
//! quaternion (no gimbal lock), Euler's equations, regularised Coulomb friction, a
//! Hunt–Crossley contact for airframe points, and the support polygon for tip-over.
//!
//! Frames as in the design's landing section: body `x` forward, `y` left, `z` up; ground `z`
//! along the ground's normal. Angles in radians here; degrees only in the document and UI.

use nalgebra::{Matrix2, Matrix3, Quaternion, UnitQuaternion, Vector2, Vector3};

/// The attitude at touch-down from pitch `θ` (nose-up positive), roll `φ` (right wing down
/// positive) and yaw `ψ` (nose-left positive), all in radians: the rotation body → ground
/// `R = R_z(ψ)·R_y(−θ)·R_x(φ)` (intrinsic yaw, pitch, roll; nose-up is a negative rotation
/// about the left-pointing `y` axis).
pub fn attitude(pitch: f64, roll: f64, yaw: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw)
        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -pitch)
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), roll)
}

/// Pitch, roll and yaw (rad) of the rotation `r` (body → ground), the inverse of
/// [`attitude`]: `sin θ = (R·x̂).z`, `φ = atan2((R·ŷ).z, (R·ẑ).z)`,
/// `ψ = atan2((R·x̂).y, (R·x̂).x)`.
pub fn euler(r: &Matrix3<f64>) -> (f64, f64, f64) {
    let pitch = r[(2, 0)].clamp(-1.0, 1.0).asin();
    let roll = r[(2, 1)].atan2(r[(2, 2)]);
    let yaw = r[(1, 0)].atan2(r[(0, 0)]);
    (pitch, roll, yaw)
}

/// Tilt of the body from level (rad): the angle between its `z` axis and the ground's normal,
/// `acos((R·ẑ).z)`.
pub fn tilt(r: &Matrix3<f64>) -> f64 {
    r[(2, 2)].clamp(-1.0, 1.0).acos()
}

/// The rotation matrix of the quaternion `(w, i, j, k)` after normalising it (integration lets
/// its norm drift by the integration error; the direction is what matters).
#[inline]
pub fn rotation(w: f64, i: f64, j: f64, k: f64) -> Matrix3<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(w, i, j, k))
        .to_rotation_matrix()
        .into_inner()
}

/// Quaternion rate `q̇ = ½·q ⊗ (0, ω)` for the body-frame angular velocity `ω` (rad/s), as
/// `(ẇ, i̇, j̇, k̇)` (e.g. Diebel 2006, *Representing attitude*, eq. 228).
#[inline]
pub fn quaternion_rate(q: [f64; 4], w: &Vector3<f64>) -> [f64; 4] {
    let [qw, qx, qy, qz] = q;
    [
        0.5 * (-qx * w.x - qy * w.y - qz * w.z),
        0.5 * (qw * w.x + qy * w.z - qz * w.y),
        0.5 * (qw * w.y + qz * w.x - qx * w.z),
        0.5 * (qw * w.z + qx * w.y - qy * w.x),
    ]
}

/// Euler's equations for the body-frame angular acceleration (rad/s²):
/// `ω̇ = I⁻¹·(τ − ω × I·ω)` with the inertia `I` and its inverse about the CG (kg·m²) and the
/// body-frame torque `τ` (N·m).
#[inline]
pub fn angular_acceleration(
    inertia: &Matrix3<f64>,
    inverse: &Matrix3<f64>,
    w: &Vector3<f64>,
    torque: &Vector3<f64>,
) -> Vector3<f64> {
    inverse * (torque - w.cross(&(inertia * w)))
}

/// Regularised Coulomb friction (N) on a contact with normal force `n ≥ 0` (N) sliding at the
/// horizontal velocity `v` (m/s): `F = −μ·n·v/√(|v|² + v_ε²)`. It tends to Coulomb's `μ·n`
/// against the slip for `|v| ≫ v_ε` and is smooth through `v = 0` (a viscous law below
/// `v_ε`), so a body at rest creeps at speeds of order `v_ε·F/(μ·n)` rather than sticking.
///
/// Below [`NOISE_SPEED`] the force is taken as zero: a body at rest in exact arithmetic (a
/// level landing) slips at the rounding level, and the viscous branch's stiffness
/// `μ·n/v_ε` would otherwise amplify that noise. The force left out is below
/// `μ·n·NOISE_SPEED/v_ε`.
#[inline]
pub fn friction(mu: f64, n: f64, v: Vector2<f64>, v_eps: f64) -> Vector2<f64> {
    let v2 = v.norm_squared();
    if v2 <= NOISE_SPEED * NOISE_SPEED {
        return Vector2::zeros();
    }
    let s = (v2 + v_eps * v_eps).sqrt();
    v * (-mu * n / s)
}

/// [`friction`] with its derivatives, for a Jacobian: the force `f` (N), `∂f/∂n = −μ·v/σ`
/// (–) and `∂f/∂v = −(μ·n/σ)·(I − v·vᵀ/σ²)` (N·s/m), `σ = √(|v|² + v_ε²)`. The force is zero
/// below [`NOISE_SPEED`] as [`friction`]'s is; the derivatives are the smooth law's there too.
#[inline]
pub fn friction_derivatives(
    mu: f64,
    n: f64,
    v: Vector2<f64>,
    v_eps: f64,
) -> (Vector2<f64>, Vector2<f64>, Matrix2<f64>) {
    let v2 = v.norm_squared();
    let inv = 1.0 / (v2 + v_eps * v_eps).sqrt();
    let dn = v * (-mu * inv);
    let c = -mu * n * inv;
    let c2 = c * inv * inv;
    let dv = Matrix2::new(
        c - c2 * v.x * v.x,
        -c2 * v.x * v.y,
        -c2 * v.x * v.y,
        c - c2 * v.y * v.y,
    );
    let f = if v2 <= NOISE_SPEED * NOISE_SPEED {
        Vector2::zeros()
    } else {
        dn * n
    };
    (f, dn, dv)
}

/// Slip speed below which [`friction`] is zero (m/s): rounding noise, not motion.
pub const NOISE_SPEED: f64 = 1e-12;

/// Hunt–Crossley contact force (N) of a point pressed `δ ≥ 0` (m) into the ground at the rate
/// `δ̇` (m/s): `F = max(0, δ·(k + λ·δ̇))` (Hunt & Crossley 1975, exponent 1). It is continuous at
/// first touch (no jump from the damper) and never pulls.
#[inline]
pub fn contact(k: f64, lambda: f64, depth: f64, rate: f64) -> f64 {
    if depth <= 0.0 {
        0.0
    } else {
        (depth * (k + lambda * rate)).max(0.0)
    }
}

/// The order of [`convex_hull`]: by `x`, then by `y` (a total order on the bits).
#[inline]
pub fn hull_order(a: &Vector2<f64>, b: &Vector2<f64>) -> std::cmp::Ordering {
    a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y))
}

/// The convex hull of `pts` (Andrew's monotone chain), counter-clockwise, into `hull`.
pub fn convex_hull(pts: &mut [Vector2<f64>], hull: &mut Vec<Vector2<f64>>) {
    pts.sort_by(hull_order);
    convex_hull_of_sorted(pts, hull);
}

/// [`convex_hull`] of points already in [`hull_order`].
pub fn convex_hull_of_sorted(pts: &[Vector2<f64>], hull: &mut Vec<Vector2<f64>>) {
    hull.clear();
    let cross = |o: &Vector2<f64>, a: &Vector2<f64>, b: &Vector2<f64>| {
        (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
    };
    for p in pts.iter() {
        while hull.len() >= 2 && cross(&hull[hull.len() - 2], &hull[hull.len() - 1], p) <= 0.0 {
            hull.pop();
        }
        hull.push(*p);
    }
    let lower = hull.len() + 1;
    for p in pts.iter().rev().skip(1) {
        while hull.len() >= lower && cross(&hull[hull.len() - 2], &hull[hull.len() - 1], p) <= 0.0 {
            hull.pop();
        }
        hull.push(*p);
    }
    hull.pop();
}

/// Signed distance (m) of `p` from the boundary of the convex polygon `hull`
/// (counter-clockwise): positive inside, negative outside. A hull of fewer than three points
/// has no inside: the distance to it, negated.
pub fn support_margin(hull: &[Vector2<f64>], p: Vector2<f64>) -> f64 {
    let n = hull.len();
    if n == 0 {
        return f64::NEG_INFINITY;
    }
    if n < 3 {
        let d = if n == 1 {
            (p - hull[0]).norm()
        } else {
            segment_distance(hull[0], hull[1], p)
        };
        return -d;
    }
    let mut inside = true;
    let mut d_min = f64::INFINITY;
    for i in 0..n {
        let (a, b) = (hull[i], hull[(i + 1) % n]);
        let e = b - a;
        if e.x * (p.y - a.y) - e.y * (p.x - a.x) < 0.0 {
            inside = false;
        }
        d_min = d_min.min(segment_distance(a, b, p));
    }
    if inside { d_min } else { -d_min }
}

fn segment_distance(a: Vector2<f64>, b: Vector2<f64>, p: Vector2<f64>) -> f64 {
    let e = b - a;
    let l2 = e.norm_squared();
    let t = if l2 > 0.0 {
        ((p - a).dot(&e) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + e * t)).norm()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euler_inverts_attitude() {
        let (p, r, y) = (0.3, -0.2, 0.7);
        let m = attitude(p, r, y).to_rotation_matrix().into_inner();
        let (p2, r2, y2) = euler(&m);
        assert!((p - p2).abs() < 1e-12 && (r - r2).abs() < 1e-12 && (y - y2).abs() < 1e-12);
        // Nose-up lifts the nose; right wing down lowers the right (−y) wing.
        let nose = m * Vector3::x();
        assert!(attitude(0.1, 0.0, 0.0).to_rotation_matrix() * Vector3::x() != nose);
        let up = attitude(0.1, 0.0, 0.0) * Vector3::x();
        assert!(up.z > 0.0);
        let right = attitude(0.0, 0.1, 0.0) * -Vector3::y();
        assert!(right.z < 0.0);
    }

    #[test]
    fn quaternion_rate_matches_a_finite_rotation() {
        let q = attitude(0.2, 0.1, -0.3);
        let w = Vector3::new(0.4, -0.7, 0.2);
        let dt = 1e-6;
        let q1 = q * UnitQuaternion::from_scaled_axis(w * dt);
        let r = quaternion_rate([q.w, q.i, q.j, q.k], &w);
        for (a, b) in [
            (q1.w - q.w, r[0]),
            (q1.i - q.i, r[1]),
            (q1.j - q.j, r[2]),
            (q1.k - q.k, r[3]),
        ] {
            assert!((a / dt - b).abs() < 1e-6, "{a} {b}");
        }
    }

    #[test]
    fn friction_is_coulomb_above_the_regularisation_speed() {
        let f = friction(0.5, 100.0, Vector2::new(3.0, 4.0), 0.05);
        assert!((f.norm() - 50.0).abs() < 0.01);
        assert!(f.x < 0.0 && f.y < 0.0);
        assert_eq!(friction(0.5, 100.0, Vector2::zeros(), 0.05).norm(), 0.0);
    }

    /// The derivatives equal central differences of [`friction`], sliding and near rest.
    #[test]
    fn friction_derivatives_are_the_laws() {
        for (n, v) in [
            (100.0, Vector2::new(3.0, -4.0)),
            (250.0, Vector2::new(0.01, 0.02)),
            (40.0, Vector2::new(-0.2, 0.0)),
        ] {
            let (f, dn, dv) = friction_derivatives(0.5, n, v, 0.05);
            assert!((f - friction(0.5, n, v, 0.05)).norm() <= 1e-12 * f.norm());
            let h = 1e-6;
            let fd_n = (friction(0.5, n + h, v, 0.05) - friction(0.5, n - h, v, 0.05)) / (2.0 * h);
            assert!((fd_n - dn).norm() <= 1e-7 * dn.norm().max(1e-9));
            for k in 0..2 {
                let e = Vector2::ith(k, h);
                let fd =
                    (friction(0.5, n, v + e, 0.05) - friction(0.5, n, v - e, 0.05)) / (2.0 * h);
                let col = dv.column(k).into_owned();
                assert!((fd - col).norm() <= 1e-5 * dv.norm(), "{fd:?} {col:?}");
            }
        }
    }

    #[test]
    fn hull_and_margin() {
        let mut pts = vec![
            Vector2::new(0.0, 0.0),
            Vector2::new(2.0, 0.0),
            Vector2::new(2.0, 1.0),
            Vector2::new(0.0, 1.0),
            Vector2::new(1.0, 0.5),
        ];
        let mut hull = Vec::new();
        convex_hull(&mut pts, &mut hull);
        assert_eq!(hull.len(), 4);
        assert!((support_margin(&hull, Vector2::new(1.0, 0.5)) - 0.5).abs() < 1e-12);
        assert!((support_margin(&hull, Vector2::new(3.0, 0.5)) + 1.0).abs() < 1e-12);
        assert_eq!(contact(1e6, 0.0, -0.1, 1.0), 0.0);
        assert!(contact(1e6, 1e4, 0.01, -1e3) == 0.0);
    }
}
