//! Physical checks of literal rigid-body data.

/// Checks a literal rigid-body inertia: mass >= 0, tensor positive semi-definite, and each
/// principal moment at most the sum of the other two. `None` when it is physical.
pub fn inertia_problem(mass: f64, i: [f64; 6]) -> Option<String> {
    if mass < 0.0 {
        return Some(format!("negative mass {mass}"));
    }
    let ev = sym3_eigenvalues(i);
    let scale = ev.iter().fold(0.0f64, |m, e| m.max(e.abs())).max(1e-300);
    let tol = 1e-9 * scale;
    if ev.iter().any(|&e| e < -tol) {
        return Some(format!(
            "inertia tensor is not positive semi-definite (principal moments {:.6}, {:.6}, {:.6})",
            ev[0], ev[1], ev[2]
        ));
    }
    for k in 0..3 {
        let (a, b, c) = (ev[k], ev[(k + 1) % 3], ev[(k + 2) % 3]);
        if a > b + c + tol {
            return Some(format!(
                "principal moments {a:.6}, {b:.6}, {c:.6} break the triangle inequality ({a:.6} > {b:.6} + {c:.6})"
            ));
        }
    }
    None
}

/// Eigenvalues of the symmetric matrix `[[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]`.
fn sym3_eigenvalues([xx, yy, zz, xy, xz, yz]: [f64; 6]) -> [f64; 3] {
    let p1 = xy * xy + xz * xz + yz * yz;
    if p1 == 0.0 {
        return [xx, yy, zz];
    }
    let q = (xx + yy + zz) / 3.0;
    let p2 = (xx - q).powi(2) + (yy - q).powi(2) + (zz - q).powi(2) + 2.0 * p1;
    let p = (p2 / 6.0).sqrt();
    let b = [[(xx - q) / p, xy / p, xz / p], [xy / p, (yy - q) / p, yz / p], [xz / p, yz / p, (zz - q) / p]];
    let det = b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[2][1]) - b[0][1] * (b[1][0] * b[2][2] - b[1][2] * b[2][0])
        + b[0][2] * (b[1][0] * b[2][1] - b[1][1] * b[2][0]);
    let r = (det / 2.0).clamp(-1.0, 1.0);
    let phi = r.acos() / 3.0;
    let e1 = q + 2.0 * p * phi.cos();
    let e3 = q + 2.0 * p * (phi + 2.0 * std::f64::consts::PI / 3.0).cos();
    [e1, 3.0 * q - e1 - e3, e3]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inertia_checks() {
        assert!(inertia_problem(1.0, [1.0, 1.0, 1.0, 0.0, 0.0, 0.0]).is_none());
        assert!(inertia_problem(-1.0, [1.0, 1.0, 1.0, 0.0, 0.0, 0.0]).unwrap().contains("negative mass"));
        assert!(inertia_problem(0.0, [0.0, 0.35, 0.0, 0.0, 0.0, 0.0]).unwrap().contains("triangle"));
        assert!(inertia_problem(1.0, [1.0, 1.0, 1.0, 2.0, 0.0, 0.0]).unwrap().contains("semi-definite"));
        // A rotated rod is fine.
        assert!(inertia_problem(1.0, [0.5, 0.5, 1.0, -0.5, 0.0, 0.0]).is_none());
    }
}
