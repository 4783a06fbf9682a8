//! Vibration as modes along the path: the linearised natural frequencies and damping ratios of
//! the constrained system at the recorded states, next to a short-time spectrum of the run.
//!
//! At a state, the constraint rows `A` give `D` of eq. (11) (`qd_dc = D qd_ic`), so every
//! velocity is `qd = T qd_ic` with `T = [I; D]` arranged by the model's split. On the
//! independent coordinates:
//!
//! - mass `M_red = T' M T`;
//! - stiffness `K_red = T' K T`, `K = diag(s_j)` of the spring drives ([`Mode::frequency_hz`]),
//!   and a second time with the stiffness of gravity and of the constraint forces added,
//!   `K + dg/dq - sum_k lambda_k d^2 Phi_k / dq^2` by central differences with the recorded
//!   multipliers ([`Mode::frequency_full_hz`]: the curvature of the constraint manifold enters
//!   through the multipliers, since `T' A' = 0`). **Left out** in both: the inertial terms of
//!   the moving path (`d(M qdd + h)/dq`, `dh/dqd`: centrifugal stiffening, gyroscopic
//!   coupling), the drives' and friction's dependence on q, and the stiffness of the bristles;
//! - damping `C_red = T' C T`, `C = diag(c_j)`: the drives' dampers plus, with friction, LuGre
//!   linearised about the recorded bristle state with the normal force frozen. For a small
//!   velocity `dv` at frequency `w`, eq. (6) gives `dzdot = a dv - b dz` with `a = dzdot/dv`
//!   and `b = sigma0 |v| / g(v)`, so the dissipative part of `d mu / dv` is
//!   `sigma2 + a (sigma1 w^2 + sigma0 b) / (w^2 + b^2)`: `sigma1 + sigma2` at a reversal
//!   (`a = 1`, `b = 0`, pre-sliding), and almost only `sigma2` in steady sliding (`a = 0`).
//!   Times `f_n` and the lever: `c_j = f_n,j lever_j (...)`.
//!
//! Frequencies: `sqrt(eig(M_red^-1 K_red)) / 2 pi` for the modes with positive stiffness (as
//! many as there are spring drives). Damping ratio of a mass-normalised mode `phi` (light
//! damping, first order): `zeta = phi' C_red phi / (2 w)`. With one spring drive on `psi3` this
//! is the issue's `sqrt(s (M_red^-1)_33) / 2 pi`.

use gpme::runtime::gpme::{velocity_map, Split};
use gpme::runtime::{Drive, LuGre, Model, Terms};
use nalgebra::{DMatrix, SymmetricEigen};
use serde::Serialize;

use crate::analysis::{derivative, oscillation, spectral_peak, spectrum_with};
use crate::fft::Fft;
use crate::trajectory::Trajectory;

/// The modes are evaluated at recorded samples this far apart (s).
pub const STRIDE: f64 = 1e-3;
/// The short-time spectrum: window length and hop (s).
pub const STFT_WINDOW: f64 = 0.1;
pub const STFT_HOP: f64 = 0.01;

/// One linearised mode along the path.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Mode {
    /// The coordinate whose spring holds most of the mode's strain energy.
    pub spring: String,
    /// Natural frequency (Hz) at each of [`Modes::t`].
    pub frequency_hz: Vec<f64>,
    /// The same with the stiffness of gravity and of the constraint forces added
    /// (`dg/dq - sum_k lambda_k d^2 Phi_k / dq^2`, by central differences); NaN where that
    /// mode's stiffness is not positive.
    pub frequency_full_hz: Vec<f64>,
    /// Damping ratio at each of [`Modes::t`] (drive dampers and linearised LuGre).
    pub damping_ratio: Vec<f64>,
    /// Over the vibration window (`t >= from`): the frequency range (Hz), the plain mean of the
    /// damping ratio, and its mean weighted by the squared velocity of the spring coordinate's
    /// vibration (its trend removed as [`crate::analysis::vibration`] does): the damping the
    /// oscillation feels, since a damper dissipates `c v^2`.
    pub window_min_hz: f64,
    pub window_max_hz: f64,
    pub window_mean_damping_ratio: f64,
    pub window_effective_damping_ratio: f64,
    /// The range of [`Mode::frequency_full_hz`] over the window (Hz).
    pub full_window_min_hz: f64,
    pub full_window_max_hz: f64,
}

/// The peak of the short-time spectrum of one coordinate's oscillation over time.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ShortTimePeaks {
    pub coordinate: String,
    pub window_s: f64,
    /// Centres of the windows (s) where a peak was resolved, and its frequency (Hz).
    pub t: Vec<f64>,
    pub frequency_hz: Vec<f64>,
}

/// The modes of one case along its path.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Modes {
    /// Start of the vibration window the `window_*` figures cover (s).
    pub from: f64,
    pub stride_s: f64,
    pub t: Vec<f64>,
    pub modes: Vec<Mode>,
    pub short_time: Vec<ShortTimePeaks>,
    pub terms_kept: &'static str,
}

const KEPT: &str = "mass T'MT with T = [I; D] (eq. 11); stiffness T'KT of the drives' springs \
                    (frequency_hz), plus gravity and constraint forces dg/dq - lambda d2Phi/dq2 \
                    (frequency_full_hz); inertial and velocity terms left out; damping of the \
                    drives' dampers and LuGre linearised about the bristle state, f_n frozen";

/// The dissipative part of `d mu / dv` of LuGre at `(v, z)` for small motions at `w` (rad/s).
pub fn lugre_damping(l: &LuGre, v: f64, z: f64, w: f64) -> f64 {
    let e = 1e-6 * l.stribeck_velocity.max(1e-9);
    let a = (l.zdot(v + e, z) - l.zdot(v - e, z)) / (2.0 * e);
    let b = l.sigma0 * v.abs() / l.stribeck(v);
    l.sigma2 + a * (l.sigma1 * w * w + l.sigma0 * b) / (w * w + b * b)
}

/// `(w, phi, strain-energy coordinate)` of the modes with positive stiffness at one state,
/// ascending; `phi` on all coordinates, mass-normalised.
fn modes_at<const N: usize, const M: usize>(
    terms: &Terms<N, M>,
    split: Split,
    stiffness: &[f64; N],
    extra: Option<&DMatrix<f64>>,
    count: usize,
) -> Option<Vec<(f64, Vec<f64>, usize)>> {
    let d = velocity_map(&terms.a, split).ok()?;
    let n = split.independent.len();
    // T[c][r]: d qd_c / d qd_(independent r).
    let mut t = DMatrix::<f64>::zeros(N, n);
    for (r, &i) in split.independent.iter().enumerate() {
        t[(i, r)] = 1.0;
        for (l, &k) in split.dependent.iter().enumerate() {
            t[(k, r)] = d[l][i];
        }
    }
    let m = DMatrix::from_fn(N, N, |r, c| terms.mass[r][c]);
    let mut k = DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(stiffness));
    if let Some(g) = extra {
        k += g;
    }
    let m_red = t.transpose() * &m * &t;
    let k_red = t.transpose() * &k * &t;
    let k_red = (&k_red + k_red.transpose()) * 0.5;
    let chol = m_red.cholesky()?;
    let l_inv = chol.l().try_inverse()?;
    let a = &l_inv * k_red * l_inv.transpose();
    let eig = SymmetricEigen::new((&a + a.transpose()) * 0.5);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&x, &y| eig.eigenvalues[x].total_cmp(&eig.eigenvalues[y]));
    let scale = eig.eigenvalues.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    let out: Vec<_> = order
        .into_iter()
        .skip(n - count.min(n))
        .filter(|&p| eig.eigenvalues[p] > 1e-9 * scale)
        .map(|p| {
            let phi_ic = l_inv.transpose() * eig.eigenvectors.column(p);
            let phi = &t * phi_ic;
            let spring =
                (0..N).max_by(|&x, &y| (stiffness[x] * phi[x] * phi[x]).total_cmp(&(stiffness[y] * phi[y] * phi[y])));
            (eig.eigenvalues[p].sqrt(), phi.iter().copied().collect(), spring.unwrap_or(0))
        })
        .collect();
    (out.len() == count.min(n)).then_some(out)
}

/// The stiffness of gravity and of the constraint forces at a recorded state, by central
/// differences: `dg/dq - sum_k lambda_k d^2 Phi_k / dq^2` (`M qdd + h + g = Q + A' lambda`,
/// lambda frozen at its recorded value).
fn geometric_stiffness<const N: usize, const M: usize, Mo: Model<N, M>>(
    model: &Mo,
    q: &[f64; N],
    t: f64,
    lambda: &[f64; M],
) -> DMatrix<f64> {
    let eps = 1e-6;
    let mut out = DMatrix::zeros(N, N);
    let (mut g, mut a, mut phi_t) = ([0.0; N], [[0.0; N]; M], [0.0; M]);
    for j in 0..N {
        for (sign, h) in [(1.0, eps), (-1.0, -eps)] {
            let mut p = *q;
            p[j] += h;
            model.gravity(&p, &mut g);
            model.constraint_jacobian(&p, t, &mut a, &mut phi_t);
            for i in 0..N {
                let constraint: f64 = (0..M).map(|k| a[k][i] * lambda[k]).sum();
                out[(i, j)] += sign * (g[i] - constraint) / (2.0 * eps);
            }
        }
    }
    out
}

/// The modes of a recorded run of `model` every [`STRIDE`] along its path, and the short-time
/// spectrum peaks of coordinates `vibration`. `None` without a spring drive.
pub fn along_path<const N: usize, const M: usize, Mo: Model<N, M>>(
    model: &Mo,
    drives: &[Drive; N],
    friction: Option<&[LuGre; N]>,
    tr: &Trajectory,
    vibration: &[usize],
    from: f64,
    min_frequency: f64,
) -> Option<Modes> {
    let info = model.info();
    let split = Split { independent: info.independent, dependent: info.dependent };
    let mut stiffness = [0.0; N];
    let mut damping = [0.0; N];
    for (j, d) in drives.iter().enumerate() {
        if let Drive::Spring { stiffness: s, damping: c, .. } = *d {
            stiffness[j] = s.max(0.0);
            damping[j] = c;
        }
    }
    let count = stiffness.iter().filter(|&&s| s > 0.0).count().min(split.independent.len());
    if count == 0 || tr.is_empty() {
        return None;
    }
    let dt = if tr.len() > 1 { (tr.t[tr.len() - 1] - tr.t[0]) / (tr.len() - 1) as f64 } else { STRIDE };
    let step = ((STRIDE / dt).round() as usize).max(1);
    let mut times = Vec::new();
    // Per mode: frequency (springs), damping ratio, spring coordinate, frequency (full).
    type Series = (Vec<f64>, Vec<f64>, usize, Vec<f64>);
    let mut series: Vec<Series> = vec![(vec![], vec![], 0, vec![]); count];
    let mut terms = Terms::<N, M>::default();
    for i in (0..tr.len()).step_by(step) {
        let q: [f64; N] = std::array::from_fn(|j| tr.q[j][i]);
        let qd: [f64; N] = std::array::from_fn(|j| tr.qd[j][i]);
        model.terms(&q, &qd, tr.t[i], &mut terms);
        let Some(found) = modes_at(&terms, split, &stiffness, None, count) else { continue };
        let lambda: [f64; M] = std::array::from_fn(|k| tr.lambda[k][i]);
        let geometric = geometric_stiffness(model, &q, tr.t[i], &lambda);
        let full = modes_at(&terms, split, &stiffness, Some(&geometric), count);
        times.push(tr.t[i]);
        for (k, (w, phi, spring)) in found.into_iter().enumerate() {
            let c: f64 = (0..N)
                .map(|j| {
                    let lugre = friction.map_or(0.0, |f| {
                        lugre_damping(&f[j], qd[j], tr.z[j][i], w) * tr.normal_force[j][i] * f[j].lever
                    });
                    (damping[j] + lugre) * phi[j] * phi[j]
                })
                .sum();
            series[k].0.push(w / (2.0 * std::f64::consts::PI));
            let w_full = full.as_ref().and_then(|f| f.get(k)).map_or(f64::NAN, |f| f.0);
            series[k].3.push(w_full / (2.0 * std::f64::consts::PI));
            series[k].1.push(c / (2.0 * w));
            series[k].2 = spring;
        }
    }
    let in_window: Vec<usize> = (0..times.len()).filter(|&i| times[i] >= from).collect();
    let modes = series
        .into_iter()
        .map(|(f, z, spring, full)| {
            let wf: Vec<f64> = in_window.iter().map(|&i| f[i]).collect();
            let wfull: Vec<f64> = in_window.iter().map(|&i| full[i]).collect();
            let mean = if in_window.is_empty() {
                f64::NAN
            } else {
                in_window.iter().map(|&i| z[i]).sum::<f64>() / in_window.len() as f64
            };
            let weight = vibration_speed2(tr, spring, from, min_frequency);
            let (mut num, mut den) = (0.0, 0.0);
            for &i in &in_window {
                if let Some(w) = weight(times[i]) {
                    num += z[i] * w;
                    den += w;
                }
            }
            Mode {
                window_effective_damping_ratio: if den > 0.0 { num / den } else { f64::NAN },
                spring: tr.coordinates[spring].clone(),
                window_min_hz: wf.iter().copied().fold(f64::INFINITY, f64::min),
                window_max_hz: wf.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                window_mean_damping_ratio: mean,
                full_window_min_hz: wfull.iter().copied().fold(f64::INFINITY, f64::min),
                full_window_max_hz: wfull.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                frequency_hz: f,
                frequency_full_hz: full,
                damping_ratio: z,
            }
        })
        .collect();
    let short_time = vibration.iter().map(|&j| short_time_peaks(tr, j, min_frequency)).collect();
    Some(Modes { from, stride_s: step as f64 * dt, t: times, modes, short_time, terms_kept: KEPT })
}

/// The squared velocity of the vibration of coordinate `j` at a recorded time `t >= from`.
fn vibration_speed2(tr: &Trajectory, j: usize, from: f64, min_frequency: f64) -> impl Fn(f64) -> Option<f64> {
    let (t, v) = oscillation(tr, j, from, min_frequency)
        .map(|(t, d)| {
            let v = derivative(&t, &d);
            (t, v)
        })
        .unwrap_or_default();
    move |at: f64| {
        let i = t.partition_point(|&x| x < at - 1e-12);
        (i < t.len() && (t[i] - at).abs() < 1e-9).then(|| v[i] * v[i])
    }
}

/// The peak frequency of the oscillation of coordinate `j` (its local trend removed as
/// [`crate::analysis::vibration`] does, over the whole run) in windows of [`STFT_WINDOW`],
/// every [`STFT_HOP`]; Hann window, zero-padded to 8 times its length.
pub fn short_time_peaks(tr: &Trajectory, j: usize, min_frequency: f64) -> ShortTimePeaks {
    let mut out = ShortTimePeaks {
        coordinate: tr.coordinates[j].clone(),
        window_s: STFT_WINDOW,
        t: vec![],
        frequency_hz: vec![],
    };
    let t0 = tr.t.first().copied().unwrap_or(0.0);
    let Some((t, d)) = oscillation(tr, j, t0, min_frequency) else { return out };
    if t.len() < 2 {
        return out;
    }
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    let (len, hop) = ((STFT_WINDOW / dt).round() as usize, ((STFT_HOP / dt).round() as usize).max(1));
    if len < 16 || len > d.len() {
        return out;
    }
    let fft = Fft::new(8 * len.next_power_of_two());
    let mut start = 0;
    while start + len <= d.len() {
        let (f, a) = spectrum_with(&fft, &d[start..start + len], dt);
        if let Some(peak) = spectral_peak(&f, &a, min_frequency, dt * (len - 1) as f64) {
            out.t.push(t[start] + 0.5 * dt * (len - 1) as f64);
            out.frequency_hz.push(peak);
        }
        start += hop;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use gpme_models::paper_4link;

    #[test]
    fn the_geometric_stiffness_is_the_hessian_of_the_potential_plus_a_symmetric_constraint_part() {
        let model = paper_4link::Model::default();
        let q = [0.3, 4.5, 0.7, 0.25];
        let k = geometric_stiffness(&model, &q, 0.0, &[0.0, 0.0]);
        let e = 1e-4;
        for i in 0..4 {
            for j in 0..4 {
                let v = |di: f64, dj: f64| {
                    let mut p = q;
                    p[i] += di;
                    p[j] += dj;
                    model.potential_energy(&p)
                };
                let h = (v(e, e) - v(e, -e) - v(-e, e) + v(-e, -e)) / (4.0 * e * e);
                assert!((k[(i, j)] - h).abs() < 1e-4 * (1.0 + h.abs()), "({i}, {j}): {} vs {h}", k[(i, j)]);
            }
        }
        let kc = geometric_stiffness(&model, &q, 0.0, &[3.0, -2.0]) - k;
        assert!(kc.norm() > 1e-3, "the constraint forces add stiffness");
        assert!((&kc - kc.transpose()).norm() < 1e-5 * kc.norm(), "{kc}");
    }
}
