//! The inertia tensor in other axes and its principal axes (Durham §5.4, problems 5.8–5.9).
//!
//! The tensor is I = [[I_xx, −I_xy, −I_xz], [−I_xy, I_yy, −I_yz], [−I_xz, −I_yz, I_zz]] with
//! the products of inertia defined positive as ∫xy dm, ∫xz dm, ∫yz dm. In axes F₂ reached
//! from F₁ by the passive rotation T_{2,1} ({v}₂ = T_{2,1}{v}₁, Durham eq. 3.1) it is
//! I₂ = T_{2,1} I₁ T_{2,1}ᵀ, since h = I ω transforms like any vector.

use nalgebra::{Matrix3, SymmetricEigen};
use serde::Serialize;

use crate::kinematics::{Dcm, Euler321};

/// Moments and products of inertia (kg·m², or any consistent unit).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Inertia {
    /// I_xx.
    pub ixx: f64,
    /// I_yy.
    pub iyy: f64,
    /// I_zz.
    pub izz: f64,
    /// I_xy = ∫xy dm (enters the tensor as −I_xy).
    pub ixy: f64,
    /// I_xz = ∫xz dm.
    pub ixz: f64,
    /// I_yz = ∫yz dm.
    pub iyz: f64,
}

impl Inertia {
    /// The tensor of Durham eq. 5.14 (products with a minus sign).
    pub fn tensor(&self) -> Matrix3<f64> {
        Matrix3::new(
            self.ixx, -self.ixy, -self.ixz, //
            -self.ixy, self.iyy, -self.iyz, //
            -self.ixz, -self.iyz, self.izz,
        )
    }

    /// Moments and products from a (symmetric) tensor.
    pub fn from_tensor(t: &Matrix3<f64>) -> Inertia {
        let sym = |i: usize, j: usize| 0.5 * (t[(i, j)] + t[(j, i)]);
        Inertia {
            ixx: t[(0, 0)],
            iyy: t[(1, 1)],
            izz: t[(2, 2)],
            ixy: -sym(0, 1),
            ixz: -sym(0, 2),
            iyz: -sym(1, 2),
        }
    }

    /// The same body's inertia in F₂, given T_{2,1} from these axes F₁:
    /// I₂ = T_{2,1} I₁ T_{2,1}ᵀ.
    ///
    /// ```
    /// use phugoid::dynamics::inertia::Inertia;
    /// use phugoid::kinematics::Dcm;
    /// // Durham problem 5.8: principal axes turned by ε about y.
    /// let p = Inertia { ixx: 1.0, iyy: 2.0, izz: 3.0, ixy: 0.0, ixz: 0.0, iyz: 0.0 };
    /// let e = 0.3_f64;
    /// let b2 = p.in_axes(&Dcm::rot_y(e));
    /// assert!((b2.ixx - (e.cos().powi(2) + 3.0 * e.sin().powi(2))).abs() < 1e-12);
    /// assert!((b2.ixz - (3.0 - 1.0) * e.sin() * e.cos()).abs() < 1e-12);
    /// ```
    pub fn in_axes(&self, t21: &Dcm) -> Inertia {
        let t = &t21.0;
        Inertia::from_tensor(&(t * self.tensor() * t.transpose()))
    }
}

/// Principal moments and the rotation from the given axes to the principal axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrincipalAxes {
    /// (I_xp, I_yp, I_zp): principal axis k is the one closest to axis k of the given axes.
    pub moments: [f64; 3],
    /// T_{P,1}: rows are the principal axes in the given axes' components (det +1).
    pub to_principal: Dcm,
    /// 3-2-1 Euler angles from the given axes to the principal axes (eq. 3.12 ranges).
    pub euler: Euler321,
}

/// The principal axes of an inertia (eigenvectors of the tensor), ordered and signed so that
/// T_{P,1} is the proper rotation closest to the identity: each principal axis is matched
/// to the given axis it is nearest (the permutation with the largest |diagonal| product),
/// pointing the same way.
///
/// ```
/// use phugoid::dynamics::inertia::{Inertia, principal_axes};
/// // Plane of symmetry: one rotation ε about y with tan 2ε = 2 I_xz/(I_xx − I_zz)... here
/// // I_xz > 0 tilts the principal x-axis nose-down relative to F₁ (θ_y < 0).
/// let i = Inertia { ixx: 8090.0, iyy: 25900.0, izz: 29200.0, ixy: 0.0, ixz: 1300.0, iyz: 0.0 };
/// let p = principal_axes(&i);
/// let eps = -0.5 * (2.0 * 1300.0_f64).atan2(29200.0 - 8090.0);
/// assert!((p.euler.y - eps).abs() < 1e-12);
/// assert!(p.euler.x.abs() < 1e-12 && p.euler.z.abs() < 1e-12);
/// ```
pub fn principal_axes(inertia: &Inertia) -> PrincipalAxes {
    let eig = SymmetricEigen::new(inertia.tensor());
    let v = &eig.eigenvectors; // columns: principal axes in F₁ components
    let perms = [
        [0, 1, 2],
        [0, 2, 1],
        [1, 0, 2],
        [1, 2, 0],
        [2, 0, 1],
        [2, 1, 0],
    ];
    // perm[k] = eigenvector used for axis k.
    let score = |p: &[usize; 3]| (0..3).map(|k| v[(k, p[k])].abs()).product::<f64>();
    let mut best = perms[0];
    for p in &perms[1..] {
        if score(p) > score(&best) {
            best = *p;
        }
    }
    let mut t = Matrix3::zeros();
    for k in 0..3 {
        let col = v.column(best[k]);
        let sign = if col[k] < 0.0 { -1.0 } else { 1.0 };
        for j in 0..3 {
            t[(k, j)] = sign * col[j];
        }
    }
    if t.determinant() < 0.0 {
        // A degenerate pair can leave a reflection: turn the least-aligned axis round.
        let k = (0..3)
            .min_by(|&a, &b| t[(a, a)].abs().total_cmp(&t[(b, b)].abs()))
            .unwrap_or(2);
        for j in 0..3 {
            t[(k, j)] = -t[(k, j)];
        }
    }
    let to_principal = Dcm(t);
    PrincipalAxes {
        moments: [
            eig.eigenvalues[best[0]],
            eig.eigenvalues[best[1]],
            eig.eigenvalues[best[2]],
        ],
        euler: Euler321::from_dcm(&to_principal),
        to_principal,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn principal_tensor_is_diagonal_and_rotation_proper() {
        let i = Inertia {
            ixx: 10.0,
            iyy: 20.0,
            izz: 25.0,
            ixy: 1.0,
            ixz: -2.0,
            iyz: 0.5,
        };
        let p = principal_axes(&i);
        let d = i.in_axes(&p.to_principal);
        assert!(d.ixy.abs() < 1e-12 && d.ixz.abs() < 1e-12 && d.iyz.abs() < 1e-12);
        for k in 0..3 {
            assert!((d.tensor()[(k, k)] - p.moments[k]).abs() < 1e-12);
        }
        assert!((p.to_principal.0.determinant() - 1.0).abs() < 1e-12);
        // Euler angles reproduce the matrix.
        let back = p.euler.to_dcm();
        assert!((back.0 - p.to_principal.0).abs().max() < 1e-12);
    }

    #[test]
    fn matches_the_stability_axis_rotation_of_the_loader() {
        // Durham's body→stability inertia rotation (aero::inertia_body_to_stability) is the
        // passive rotation T_{S,B} = T_y(−α): stability x is below body x by α.
        let (ixx, izz, ixz, alpha) = (8000.0, 30000.0, 1500.0, 0.2);
        let b = Inertia {
            ixx,
            iyy: 25000.0,
            izz,
            ixy: 0.0,
            ixz,
            iyz: 0.0,
        };
        let s = b.in_axes(&Dcm::rot_y(-alpha));
        let (x, z, xz) = crate::aero::derivatives::inertia_body_to_stability(ixx, izz, ixz, alpha);
        assert!((s.ixx - x).abs() < 1e-9 && (s.izz - z).abs() < 1e-9 && (s.ixz - xz).abs() < 1e-9);
    }
}

crate::choice::choice! {
    /// The axes `phugoid inertia` gives the tensor in.
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    pub enum InertiaAxes {
        /// Body axes of the file (for a derivative model given in stability axes: rotated by α_Ref).
        Body = "body",
        /// Stability axes: x along the reference velocity's projection on the plane of symmetry (derivative models).
        Stability = "stability",
        /// Principal axes: the tensor is diagonal.
        Principal = "principal",
    }
}
