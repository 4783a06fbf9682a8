//! What a run demands (feasibility) and how it vibrates, from a [`Trajectory`].

use serde::Serialize;

use crate::fft::Fft;
use crate::trajectory::Trajectory;

fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// Central differences of `x` sampled at `t` (one-sided at the ends).
pub fn derivative(t: &[f64], x: &[f64]) -> Vec<f64> {
    let n = x.len();
    if n < 2 {
        return vec![0.0; n];
    }
    (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
            (x[b] - x[a]) / (t[b] - t[a])
        })
        .collect()
}

/// Demands of one joint over a run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointDemand {
    pub name: String,
    pub max_velocity: f64,
    pub max_acceleration: f64,
    /// From differentiating qdd along the trajectory.
    pub max_jerk: f64,
    /// Peak |required torque (force)|: drive plus constraint force at the joint.
    pub peak_torque: f64,
    pub peak_power: f64,
    /// Time average of the power (net work over the run's duration).
    pub mean_power: f64,
}

/// Demands on one declared point.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PointDemand {
    pub name: String,
    pub max_speed: f64,
    pub max_acceleration: f64,
    pub max_jerk: f64,
}

/// Everything a feasibility check looks at.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Feasibility {
    pub joints: Vec<JointDemand>,
    pub points: Vec<PointDemand>,
    pub max_constraint_residual: f64,
    pub max_constraint_rate_residual: f64,
}

fn norm3(v: &[Vec<f64>; 3], i: usize) -> f64 {
    (v[0][i] * v[0][i] + v[1][i] * v[1][i] + v[2][i] * v[2][i]).sqrt()
}

pub fn feasibility(tr: &Trajectory) -> Feasibility {
    let duration = match (tr.t.first(), tr.t.last()) {
        (Some(a), Some(b)) if b > a => b - a,
        _ => 1.0,
    };
    let joints = tr
        .coordinates
        .iter()
        .enumerate()
        .map(|(j, name)| {
            let jerk = derivative(&tr.t, &tr.qdd[j]);
            let p = &tr.power[j];
            let work: f64 = (1..p.len()).map(|i| 0.5 * (p[i] + p[i - 1]) * (tr.t[i] - tr.t[i - 1])).sum();
            JointDemand {
                name: name.clone(),
                max_velocity: max_abs(&tr.qd[j]),
                max_acceleration: max_abs(&tr.qdd[j]),
                max_jerk: max_abs(&jerk),
                peak_torque: max_abs(&tr.required[j]),
                peak_power: max_abs(p),
                mean_power: work / duration,
            }
        })
        .collect();
    let points = tr
        .points
        .iter()
        .enumerate()
        .map(|(k, name)| {
            let jerk: [Vec<f64>; 3] = std::array::from_fn(|a| derivative(&tr.t, &tr.point_acceleration[k][a]));
            let n = tr.len();
            PointDemand {
                name: name.clone(),
                max_speed: (0..n).map(|i| norm3(&tr.point_velocity[k], i)).fold(0.0, f64::max),
                max_acceleration: (0..n).map(|i| norm3(&tr.point_acceleration[k], i)).fold(0.0, f64::max),
                max_jerk: (0..n).map(|i| norm3(&jerk, i)).fold(0.0, f64::max),
            }
        })
        .collect();
    Feasibility {
        joints,
        points,
        max_constraint_residual: tr.phi.iter().map(|p| max_abs(p)).fold(0.0, f64::max),
        max_constraint_rate_residual: tr.phi_dot.iter().map(|p| max_abs(p)).fold(0.0, f64::max),
    }
}

/// The single-sided amplitude spectrum of `x` sampled every `dt` (Hann window, zero-padded to a
/// power of two): `(frequencies in Hz, amplitudes in the unit of x)`.
pub fn spectrum(x: &[f64], dt: f64) -> (Vec<f64>, Vec<f64>) {
    spectrum_padded(x, dt, x.len().next_power_of_two())
}

/// [`spectrum`] zero-padded to `size` (rounded up to a power of two, at least the length):
/// finer bins, the same resolution.
pub fn spectrum_padded(x: &[f64], dt: f64, size: usize) -> (Vec<f64>, Vec<f64>) {
    spectrum_with(&Fft::new(size.max(x.len()).next_power_of_two()), x, dt)
}

/// [`spectrum`] zero-padded to the size of `fft`, which must be at least the length of `x`.
pub fn spectrum_with(fft: &Fft, x: &[f64], dt: f64) -> (Vec<f64>, Vec<f64>) {
    let n = x.len();
    if n < 4 || fft.size() < n {
        return (vec![], vec![]);
    }
    let size = fft.size();
    let mut wsum = 0.0;
    let windowed: Vec<f64> = x
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let w = 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / (n - 1) as f64).cos();
            wsum += w;
            v * w
        })
        .collect();
    let (mut re, mut im) = (vec![0.0; size], vec![0.0; size]);
    fft.run_padded(&windowed, &mut re, &mut im);
    let bins = size / 2;
    let freq = (0..bins).map(|k| k as f64 / (size as f64 * dt)).collect();
    let amp = (0..bins).map(|k| 2.0 * (re[k] * re[k] + im[k] * im[k]).sqrt() / wsum).collect();
    (freq, amp)
}

/// Fewest cycles of the dominant frequency a window must hold for its spectral peak to count.
pub const MIN_CYCLES: f64 = 3.0;

/// The dominant frequency of an amplitude spectrum `(freq, amp)` of a window `duration` long,
/// counting only bins at or above `min_frequency` (never DC): the largest in-band bin, refined
/// by parabolic interpolation over that bin and its two neighbours. `None` when the peak is not
/// resolved: it sits on the band's first or last bin (a neighbour would be excluded), or the
/// window holds fewer than [`MIN_CYCLES`] cycles of it. The result always lies between the
/// neighbours' frequencies, so it is in the band.
pub fn spectral_peak(freq: &[f64], amp: &[f64], min_frequency: f64, duration: f64) -> Option<f64> {
    let first = freq.iter().position(|&f| f > 0.0 && f >= min_frequency)?;
    let k = (first..amp.len()).max_by(|&a, &b| amp[a].total_cmp(&amp[b]))?;
    if k == first || k + 1 >= amp.len() || amp[k] <= 0.0 {
        return None;
    }
    let (a, b, c) = (amp[k - 1], amp[k], amp[k + 1]);
    let den = a - 2.0 * b + c;
    let shift = if den < 0.0 { (0.5 * (a - c) / den).clamp(-0.5, 0.5) } else { 0.0 };
    let frequency = freq[k] + shift * (freq[k + 1] - freq[k]);
    (frequency * duration >= MIN_CYCLES).then_some(frequency)
}

/// The oscillation of one coordinate after the transient.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Vibration {
    pub coordinate: String,
    /// Start of the analysed window (s).
    pub from: f64,
    /// Oscillations slower than this (Hz) count as the task's motion, not as vibration.
    pub min_frequency: f64,
    /// Dominant frequency of the oscillation (Hz), from the spectrum's peak ([`spectral_peak`]).
    pub frequency: f64,
    /// Half the peak-to-peak excursion of the oscillation.
    pub amplitude: f64,
    /// Logarithmic decrement between successive maxima; `None` with fewer than two maxima or
    /// no decay to measure.
    pub log_decrement: Option<f64>,
    /// `delta / sqrt(4 pi^2 + delta^2)`.
    pub damping_ratio: Option<f64>,
}

/// Subtracts the local quadratic trend (Savitzky-Golay smoothing of order 2 over `2 m + 1`
/// samples): motion much slower than the window goes, oscillations of a few cycles per window
/// stay. Near the ends the window is cut short and the result is not used.
fn high_pass(x: &[f64], m: usize) -> Vec<f64> {
    let n = x.len();
    let mf = m as f64;
    let norm = (2.0 * mf - 1.0) * (2.0 * mf + 1.0) * (2.0 * mf + 3.0);
    // The smoothing weights are `alpha - beta k^2`, so the smoothed value is
    // `alpha S0 - beta S2` with `S0 = sum x_(i+k)` and `S2 = sum k^2 x_(i+k)` over the window:
    // both slide by one sample in O(1) (with `S1 = sum k x_(i+k)`), O(n) in all instead of
    // O(n m). Round-off in S0 and S1 feeds S2 at every slide, so its error grows with the
    // square of the slides: the sums are recomputed every REFRESH samples, which bounds it to
    // about 1e-12 of the signal (tested) at a cost of O(n m / REFRESH).
    const REFRESH: usize = 32;
    let (alpha, beta) = (3.0 * (3.0 * mf * mf + 3.0 * mf - 1.0) / norm, 15.0 / norm);
    let sums = |i: usize| {
        let (mut s0, mut s1, mut s2) = (0.0, 0.0, 0.0);
        for (k, v) in x[i - m..=i + m].iter().enumerate() {
            let k = k as f64 - mf;
            (s0, s1, s2) = (s0 + v, s1 + k * v, s2 + k * k * v);
        }
        (s0, s1, s2)
    };
    let mut out = vec![0.0; n];
    if n < 2 * m + 1 {
        return out;
    }
    let (mut s0, mut s1, mut s2) = sums(m);
    for i in m..n - m {
        if (i - m).is_multiple_of(REFRESH) {
            (s0, s1, s2) = sums(i);
        } else {
            // From the window at i - 1 to the one at i: x_(i-1-m) leaves, x_(i+m) enters.
            let (out_, in_) = (x[i - 1 - m], x[i + m]);
            let s0n = s0 - out_ + in_;
            let s1n = s1 + mf * out_ + (mf + 1.0) * in_ - s0n;
            s2 = s2 - mf * mf * out_ + (mf + 1.0) * (mf + 1.0) * in_ - 2.0 * (s1 + mf * out_ + (mf + 1.0) * in_) + s0n;
            (s0, s1) = (s0n, s1n);
        }
        out[i] = x[i] - (alpha * s0 - beta * s2);
    }
    out
}

#[cfg(test)]
fn high_pass_direct(x: &[f64], m: usize) -> Vec<f64> {
    let n = x.len();
    let mf = m as f64;
    let norm = (2.0 * mf - 1.0) * (2.0 * mf + 1.0) * (2.0 * mf + 3.0);
    let c: Vec<f64> =
        (0..=m).map(|k| (3.0 * (3.0 * mf * mf + 3.0 * mf - 1.0) - 15.0 * (k * k) as f64) / norm).collect();
    (0..n)
        .map(|i| {
            if i < m || i + m >= n {
                return 0.0;
            }
            let mut smooth = c[0] * x[i];
            for k in 1..=m {
                smooth += c[k] * (x[i - k] + x[i + k]);
            }
            x[i] - smooth
        })
        .collect()
}

/// The oscillation of coordinate `j` for `t >= from` that [`vibration`] analyses: times and
/// values with the local quadratic trend removed. `None` when the window is too short.
pub fn oscillation(tr: &Trajectory, j: usize, from: f64, min_frequency: f64) -> Option<(Vec<f64>, Vec<f64>)> {
    let start = tr.t.iter().position(|&t| t >= from)?;
    let (t, x) = (&tr.t[start..], &tr.q[j][start..]);
    if x.len() < 16 {
        return None;
    }
    let dt = (t[t.len() - 1] - t[0]) / (x.len() - 1) as f64;
    let m = ((0.25 / (min_frequency * dt)).round() as usize).clamp(2, x.len() / 4);
    let d = high_pass(x, m);
    Some((t[m..t.len() - m].to_vec(), d[m..d.len() - m].to_vec()))
}

/// Vibration of coordinate `j` for `t >= from`: its oscillation above `min_frequency` (Hz),
/// the slower motion of the task removed by a local quadratic trend half a period of
/// `min_frequency` wide. `None` when the window is too short to resolve an oscillation (see
/// [`spectral_peak`]).
pub fn vibration(tr: &Trajectory, j: usize, from: f64, min_frequency: f64) -> Option<Vibration> {
    let (t, d) = oscillation(tr, j, from, min_frequency)?;
    let d = &d[..];
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    let (freq, amp) = spectrum(d, dt);
    let frequency = spectral_peak(&freq, &amp, min_frequency, dt * (d.len() - 1) as f64)?;
    let (lo, hi) = d.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(*v), h.max(*v)));
    let peaks: Vec<f64> =
        (1..d.len() - 1).filter(|&i| d[i] > d[i - 1] && d[i] >= d[i + 1] && d[i] > 0.0).map(|i| d[i]).collect();
    let log_decrement = match (peaks.first(), peaks.last()) {
        (Some(&a), Some(&b)) if peaks.len() >= 2 && b > 0.0 => Some((a / b).ln() / (peaks.len() - 1) as f64),
        _ => None,
    };
    let damping_ratio =
        log_decrement.map(|dl| dl / (4.0 * std::f64::consts::PI * std::f64::consts::PI + dl * dl).sqrt());
    Some(Vibration {
        coordinate: tr.coordinates[j].clone(),
        from,
        min_frequency,
        frequency,
        amplitude: (hi - lo) / 2.0,
        log_decrement,
        damping_ratio,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sliding_high_pass_equals_the_direct_sum() {
        // A slow trend (kept out) plus a fast oscillation (kept), 5 000 samples, a 250-sample
        // half window: as the paper's psi3 after the ramp.
        let x: Vec<f64> = (0..5000)
            .map(|i| {
                let t = i as f64 * 1e-4;
                1.2 + 3.0 * t - 2.0 * t * t + 4e-4 * (2.0 * std::f64::consts::PI * 80.0 * t).sin()
            })
            .collect();
        for m in [2, 17, 250] {
            let (a, b) = (high_pass(&x, m), high_pass_direct(&x, m));
            let worst = a.iter().zip(&b).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max);
            assert!(worst < 1e-11, "m = {m}: {worst:e}");
            // The window of 250 samples is four periods: the oscillation stays, the trend goes.
            if m == 250 {
                let kept = b[250..4750].iter().fold(0.0f64, |a, v| a.max(v.abs()));
                assert!((kept - 4e-4).abs() < 4e-5, "{kept:e}");
            }
        }
    }

    #[test]
    fn damped_sine_is_measured() {
        let (f, zeta) = (40.0, 0.02);
        let w = 2.0 * std::f64::consts::PI * f;
        let t: Vec<f64> = (0..10000).map(|i| i as f64 * 1e-4).collect();
        // A slow 2 Hz motion underneath, as the task's motion is under the vibration of link 3.
        let x: Vec<f64> = t
            .iter()
            .map(|t| {
                0.3 * (2.0 * std::f64::consts::PI * 2.0 * t).sin()
                    + 0.01 * (-zeta * w * t).exp() * (w * (1.0 - zeta * zeta).sqrt() * t).cos()
            })
            .collect();
        let tr = Trajectory { coordinates: vec!["x".into()], t, q: vec![x], ..Trajectory::default() };
        let v = vibration(&tr, 0, 0.0, 10.0).unwrap();
        assert!((v.frequency - f * (1.0 - zeta * zeta).sqrt()).abs() < 0.5, "{v:?}");
        assert!((v.damping_ratio.unwrap() - zeta).abs() < 0.003, "{v:?}");
        assert!((v.amplitude - 0.01).abs() < 0.002, "{v:?}");
    }

    #[test]
    fn a_short_window_reports_no_vibration_rather_than_a_wrong_frequency() {
        // 5 ms after a slow, curved motion (the issue's `--t-end 0.01`): the in-band bins hold
        // only the leakage of the trend's remainder, and the old interpolation reached into the
        // DC bin and reported a negative frequency.
        for from in [0.0, 0.002, 0.005] {
            let t: Vec<f64> = (0..=100).map(|i| i as f64 * 1e-4).collect();
            let x: Vec<f64> = t.iter().map(|t| 0.5 * t * t * t * 1e4 + 2.0 * t).collect();
            let tr = Trajectory { coordinates: vec!["x".into()], t, q: vec![x], ..Trajectory::default() };
            if let Some(v) = vibration(&tr, 0, from, 10.0) {
                let nyquist = 0.5 / 1e-4;
                assert!(v.frequency >= 10.0 && v.frequency <= nyquist, "from {from}: {v:?}");
                assert!(v.frequency * (0.01 - from) >= MIN_CYCLES, "from {from}: {v:?}");
            }
        }
    }

    #[test]
    fn the_peak_never_uses_an_excluded_bin() {
        // A large DC bin next to the first in-band bin: interpolating over it moved the peak
        // below zero.
        let freq = [0.0, 312.5, 625.0, 937.5];
        assert_eq!(spectral_peak(&freq, &[1.0, 0.4, 0.1, 0.0], 10.0, 0.1), None);
        // An interior peak is refined between its neighbours.
        let f = spectral_peak(&freq, &[1.0, 0.2, 0.5, 0.3], 10.0, 0.1).unwrap();
        // Towards the larger neighbour, by less than half a bin.
        assert!(f > 625.0 && f < 781.25, "{f}");
        // Too few cycles in the window.
        assert_eq!(spectral_peak(&freq, &[1.0, 0.2, 0.5, 0.3], 10.0, 0.003), None);
    }

    #[test]
    fn the_spectrum_of_a_sine_on_a_bin_is_its_amplitude() {
        // A sine of amplitude 2 on a bin: its single-sided amplitude is 2 (Hann-corrected).
        let x: Vec<f64> =
            (0..1024).map(|i| 2.0 * (2.0 * std::f64::consts::PI * 50.0 * i as f64 / 1024.0).sin()).collect();
        let (f, a) = spectrum(&x, 1.0 / 1024.0);
        let k = (0..a.len()).max_by(|&i, &j| a[i].total_cmp(&a[j])).unwrap();
        assert_eq!(f[k], 50.0);
        assert!((a[k] - 2.0).abs() < 0.01, "{}", a[k]);
    }

    #[test]
    fn derivative_of_a_line() {
        let t = [0.0, 0.1, 0.2, 0.3];
        assert_eq!(
            derivative(&t, &[1.0, 1.2, 1.4, 1.6]).iter().map(|v| (v * 1e6).round() / 1e6).collect::<Vec<_>>(),
            vec![2.0; 4]
        );
    }
}
