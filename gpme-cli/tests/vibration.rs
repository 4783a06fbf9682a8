//! The vibration figures the README quotes for the paper's study, each with a tolerance: the
//! amplitudes with and without friction, the FFT peaks, the linearised drive mode's frequency
//! range along the path and its damping; and the short window.

use std::sync::OnceLock;

use gpme::runtime::Model;
use gpme_cli::commands::simulate::{simulate, Options};
use gpme_cli::report::{CaseResult, Study};
use nalgebra::{DMatrix, SymmetricEigen};

fn study() -> &'static Study {
    static S: OnceLock<Study> = OnceLock::new();
    S.get_or_init(|| simulate(&Options::new("paper_4link")).unwrap())
}

fn case(key: &str) -> &'static CaseResult {
    study().cases.iter().find(|c| c.key == key).unwrap()
}

fn near(what: &str, got: f64, want: f64, tol: f64) {
    assert!((got - want).abs() <= tol, "{what}: {got} is not {want} +- {tol}");
}

#[test]
fn friction_cuts_the_amplitude_tenfold() {
    let (f, n) = (&case("friction").vibration[0], &case("nofriction").vibration[0]);
    assert_eq!((f.coordinate.as_str(), n.coordinate.as_str()), ("psi3", "psi3"));
    near("amplitude with friction (rad)", f.amplitude, 4.42e-4, 0.1e-4);
    near("amplitude without friction (rad)", n.amplitude, 4.69e-3, 0.1e-3);
    assert!(n.amplitude / f.amplitude > 10.0, "ratio {}", n.amplitude / f.amplitude);
    // The tip on its path, unstabilised.
    near("max |Phi| without friction", case("nofriction").feasibility.max_constraint_residual, 4.3e-11, 0.5e-11);
    // psi3's velocity in the window, against LuGre's Stribeck velocity of 0.175 rad/s.
    let tr = &case("friction").trajectory;
    let v = (0..tr.len()).filter(|&i| tr.t[i] >= 0.5).map(|i| tr.qd[2][i].abs()).fold(0.0, f64::max);
    near("max |psi3_dot| with friction, t >= 0.5 s (rad/s)", v, 0.48, 0.01);
}

#[test]
fn the_fft_peaks_lie_inside_the_modal_sweep_of_either_case() {
    for (key, peak) in [("friction", 78.3), ("nofriction", 85.4)] {
        let c = case(key);
        let m = &c.modes.as_ref().expect("modes").modes;
        assert_eq!(m.len(), 1, "one spring drive, one mode");
        assert_eq!(m[0].spring, "psi3");
        near(&format!("{key}: drive mode, lowest over t >= 0.5 s (Hz)"), m[0].window_min_hz, 73.9, 0.2);
        near(&format!("{key}: drive mode, highest over t >= 0.5 s (Hz)"), m[0].window_max_hz, 87.5, 0.2);
        near(&format!("{key}: with gravity and constraint forces, lowest (Hz)"), m[0].full_window_min_hz, 73.9, 0.2);
        near(&format!("{key}: with gravity and constraint forces, highest (Hz)"), m[0].full_window_max_hz, 87.5, 0.2);
        let shift =
            m[0].frequency_full_hz.iter().zip(&m[0].frequency_hz).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(shift < 0.15 && shift > 1e-4, "{key}: gravity and constraint forces move the mode by {shift} Hz");
        let v = &c.vibration[0];
        near(&format!("{key}: FFT peak (Hz)"), v.frequency, peak, 0.3);
        assert!(v.frequency > m[0].window_min_hz && v.frequency < m[0].window_max_hz);
    }
    // Why the two peaks differ: friction slows link 1, so the arm is elsewhere at a given time.
    let psi1 = |key: &str| case(key).trajectory.q[0].last().copied().unwrap();
    assert!(psi1("friction") < psi1("nofriction") - 0.2, "psi1(1 s): {} vs {}", psi1("friction"), psi1("nofriction"));
}

#[test]
fn the_short_time_spectrum_follows_the_modal_frequency() {
    // Without friction over the whole run after the high-pass's edge; with friction until the
    // vibration has decayed towards the floor (about 0.7 s on).
    for (key, until) in [("nofriction", 0.95), ("friction", 0.66)] {
        let m = case(key).modes.as_ref().unwrap();
        let st = &m.short_time[0];
        let mut compared = 0;
        for (&t, &f) in st.t.iter().zip(&st.frequency_hz).filter(|(&t, _)| (0.15..=until).contains(&t)) {
            let i = m.t.partition_point(|&x| x < t).min(m.t.len() - 1);
            near(
                &format!("{key}: short-time peak at t = {t:.3} s against the mode"),
                f,
                m.modes[0].frequency_hz[i],
                2.0,
            );
            compared += 1;
        }
        assert!(compared >= 50, "{key}: only {compared} windows compared");
    }
}

#[test]
fn friction_damping_linearised_and_from_the_decay() {
    let (f, n) = (case("friction"), case("nofriction"));
    let (mf, mn) = (&f.modes.as_ref().unwrap().modes[0], &n.modes.as_ref().unwrap().modes[0]);
    // No damper on the drive: without friction the linearisation has no damping at all.
    assert_eq!(mn.damping_ratio.iter().fold(0.0f64, |a, z| a.max(z.abs())), 0.0);
    near("linearised LuGre, velocity-weighted over t >= 0.5 s", mf.window_effective_damping_ratio, 0.051, 0.003);
    near("linearised LuGre, plain mean over t >= 0.5 s", mf.window_mean_damping_ratio, 0.111, 0.005);
    near("from the decay, with friction", f.vibration[0].damping_ratio.unwrap(), 0.0067, 0.0005);
    near("from the decay, without friction", n.vibration[0].damping_ratio.unwrap(), 0.0006, 0.0002);
}

/// At the start the drive mode's frequency from a null-space basis of A (nalgebra's SVD), not
/// from `T = [I; D]`: the constrained modes do not depend on the basis.
#[test]
fn the_modal_frequency_at_the_start_agrees_with_a_null_space_basis() {
    let model = gpme_models::paper_4link::Model::default();
    let c = case("nofriction");
    let tr = &c.trajectory;
    let q: [f64; 4] = std::array::from_fn(|j| tr.q[j][0]);
    let qd: [f64; 4] = std::array::from_fn(|j| tr.qd[j][0]);
    let mut terms = gpme::Terms::<4, 2>::default();
    model.terms(&q, &qd, 0.0, &mut terms);
    let a = DMatrix::from_fn(2, 4, |r, c| terms.a[r][c]);
    let svd = nalgebra::linalg::SVD::new(a.transpose() * &a, true, true);
    let v = svd.v_t.unwrap().transpose();
    // The two right singular vectors of A'A with (near) zero singular value.
    let mut order: Vec<usize> = (0..4).collect();
    order.sort_by(|&x, &y| svd.singular_values[x].total_cmp(&svd.singular_values[y]));
    let basis = DMatrix::from_fn(4, 2, |r, k| v[(r, order[k])]);
    let m = DMatrix::from_fn(4, 4, |r, c| terms.mass[r][c]);
    let k = DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(&[0.0, 0.0, 1e4, 0.0]));
    let (mr, kr) = (basis.transpose() * &m * &basis, basis.transpose() * &k * &basis);
    let l_inv = mr.cholesky().unwrap().l().try_inverse().unwrap();
    let e = SymmetricEigen::new(&l_inv * kr * l_inv.transpose());
    let w = e.eigenvalues.iter().fold(0.0f64, |a, b| a.max(*b)).sqrt();
    let ours = c.modes.as_ref().unwrap().modes[0].frequency_hz[0];
    near("drive mode at t = 0 (Hz)", ours, w / (2.0 * std::f64::consts::PI), 1e-6);
    near("drive mode at t = 0 (Hz), the figure", ours, 19.9, 0.05);
}

#[test]
fn a_too_short_window_reports_no_frequency_rather_than_a_negative_one() {
    // The issue: `--t-end 0.01` reported -495 Hz.
    let s = simulate(&Options { t_end: Some(0.01), ..Options::new("paper_4link") }).unwrap();
    for c in &s.cases {
        for v in &c.vibration {
            assert!(v.frequency >= 10.0 && v.frequency <= 5000.0, "{}: {v:?}", c.label);
        }
    }
    assert!(s.cases.iter().all(|c| c.vibration.is_empty()), "a 5 ms window resolves nothing above 10 Hz");
    let table = s.summary_table();
    assert!(table.contains("no vibration: the window t >= 0.005 s is too short"), "{table}");
    assert!(!table.contains("-49"), "{table}");
    let report = s.report();
    assert!(report["cases"][0]["vibration_note"].as_str().unwrap().contains("too short"));
}
