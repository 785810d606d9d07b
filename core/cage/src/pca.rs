//! Principal component analysis of a point set (thesis §4.1.3 takes the PCA of G_p): the
//! eigen-decomposition of a 3×3 symmetric matrix by cyclic Jacobi rotations (exact enough, no
//! dependency, deterministic).

use glam::DVec3;

/// PCA of `points` (#P×3, P ≥ 1): (centroid, eigenvalues λ1 ≥ λ2 ≥ λ3 of the covariance,
/// the matching unit eigenvectors forming a right-handed frame).
pub fn pca(points: &[DVec3]) -> (DVec3, [f64; 3], [DVec3; 3]) {
    let n = points.len().max(1) as f64;
    let c = points.iter().copied().sum::<DVec3>() / n;
    let mut m = [[0.0f64; 3]; 3];
    for p in points {
        let d = *p - c;
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += d[i] * d[j] / n;
            }
        }
    }
    let (vals, vecs) = symmetric_eigen(m);
    (c, vals, vecs)
}

/// Eigenvalues (descending) and unit eigenvectors (right-handed: v0 × v1 = v2) of symmetric `m`.
pub fn symmetric_eigen(mut a: [[f64; 3]; 3]) -> ([f64; 3], [DVec3; 3]) {
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _sweep in 0..32 {
        let off = a[0][1].abs() + a[0][2].abs() + a[1][2].abs();
        let scale = a[0][0].abs() + a[1][1].abs() + a[2][2].abs();
        if off <= 1e-300 || off <= 1e-17 * scale {
            break;
        }
        for (p, q) in [(0usize, 1usize), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            // A ← Jᵀ A J with the rotation J in the (p, q) plane
            for k in 0..3 {
                let (akp, akq) = (a[k][p], a[k][q]);
                a[k][p] = c * akp - s * akq;
                a[k][q] = s * akp + c * akq;
            }
            for k in 0..3 {
                let (apk, aqk) = (a[p][k], a[q][k]);
                a[p][k] = c * apk - s * aqk;
                a[q][k] = s * apk + c * aqk;
            }
            for row in v.iter_mut() {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    let mut idx = [0usize, 1, 2];
    idx.sort_by(|&i, &j| a[j][j].total_cmp(&a[i][i]));
    let vals = idx.map(|i| a[i][i]);
    let col = |i: usize| DVec3::new(v[0][i], v[1][i], v[2][i]).normalize_or_zero();
    let e0 = col(idx[0]);
    let e1 = col(idx[1]);
    (vals, [e0, e1, e0.cross(e1).normalize_or_zero()])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigen_of_a_rotated_diagonal_matrix() {
        // R diag(5, 2, 1) Rᵀ with R a rotation about (1, 1, 1)
        let r = glam::DMat3::from_axis_angle(DVec3::ONE.normalize(), 0.7);
        let m = r * glam::DMat3::from_diagonal(DVec3::new(2.0, 5.0, 1.0)) * r.transpose();
        let a = [[m.x_axis.x, m.y_axis.x, m.z_axis.x], [m.x_axis.y, m.y_axis.y, m.z_axis.y], [m.x_axis.z, m.y_axis.z, m.z_axis.z]];
        let (vals, vecs) = symmetric_eigen(a);
        assert!((vals[0] - 5.0).abs() < 1e-12 && (vals[1] - 2.0).abs() < 1e-12 && (vals[2] - 1.0).abs() < 1e-12);
        assert!((vecs[0].dot(r.y_axis).abs() - 1.0).abs() < 1e-12);
        assert!((vecs[1].dot(r.x_axis).abs() - 1.0).abs() < 1e-12);
        assert!((vecs[0].cross(vecs[1]) - vecs[2]).length() < 1e-12);
    }
}
