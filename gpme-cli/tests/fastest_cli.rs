//! `gpme fastest`: the shortest duration of a timed motion within limits (issue 10, item 4).

const LIMITS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/limits/puma560_line.toml");

mod common;
use common::gpme;

fn check_at(t: f64) -> i32 {
    let param = format!("T={t}");
    let (code, _, err) = gpme(&["check", "puma560_line", "--limits", LIMITS, "--param", &param]);
    assert!(code == 0 || code == 1, "check at T = {t}: {err}");
    code
}

/// The acceptance test: `check` holds at `T*` and fails at 0.95 `T*`; and, to the
/// bisection's tolerance (1 ms), fails 2 ms below `T*`.
#[test]
fn t_star_is_feasible_and_a_shorter_duration_is_not() {
    let (code, out, err) = gpme(&["fastest", "puma560_line", "--limits", LIMITS]);
    assert_eq!(code, 0, "{out}{err}");
    let line = out.lines().find(|l| l.starts_with("T* = ")).unwrap_or_else(|| panic!("{out}"));
    let t_star: f64 = line["T* = ".len()..].split(' ').next().unwrap().parse().unwrap();
    // Inside the default range (the declared T = 1 s: 0.125 to 4 s), above its lower end.
    assert!(t_star > 0.125 && t_star < 4.0, "{out}");
    assert_eq!(check_at(t_star), 0, "{out}");
    assert_eq!(check_at(0.95 * t_star), 1, "{out}");
    assert_eq!(check_at(t_star - 2e-3), 1, "{out}");
    for part in ["binding at T = ", "joint q2 torque exceeds 50", "margins at T*", "joint q1 torque peak", "monotone"] {
        assert!(out.contains(part), "missing `{part}`:\n{out}");
    }
    // The bound from q1's velocity and acceleration limits alone: T^2 max|qdd1| / 50 at T = 1 s
    // is below the T* the torques set.
    let bound = out.lines().find(|l| l.starts_with("kinematic lower bound (")).unwrap_or_else(|| panic!("{out}"));
    let b: f64 = bound.split("T >= ").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
    assert!(b > 0.2 && b < t_star, "{out}");
}

#[test]
fn a_range_with_nothing_feasible_exits_1() {
    let (code, out, err) = gpme(&["fastest", "puma560_line", "--limits", LIMITS, "--range", "0.1,0.3"]);
    assert_eq!(code, 1, "{out}{err}");
    assert!(out.contains("no T in the range is feasible"), "{out}");
    assert!(!out.contains("T* ="), "{out}");
}

#[test]
fn bad_input_is_one_line_naming_the_flag_with_exit_2() {
    let cases: &[(&[&str], &str)] = &[
        (&["--range", "0.3"], "--range"),
        (&["--range", "0.5,0.2"], "--range"),
        (&["--range", "-1,2"], "--range"),
        (&["--tolerance", "-1"], "--tolerance"),
        (&["--t-end", "2"], "--t-end"),
        (&["--param", "T=-1"], "--param T"),
        (&["--time-law", "quintc"], "--time-law"),
    ];
    for (extra, flag) in cases {
        let mut args = vec!["fastest", "puma560_line", "--limits", LIMITS];
        args.extend_from_slice(extra);
        let (code, out, err) = gpme(&args);
        assert_eq!(code, 2, "{extra:?}: {out}{err}");
        assert_eq!(err.lines().count(), 1, "{extra:?}: {err}");
        assert!(err.starts_with("gpme: ") && err.contains(flag), "{extra:?}: {err}");
    }
    let (code, _, err) = gpme(&["fastest", "puma560", "--limits", LIMITS]);
    assert_eq!((code, err.lines().count()), (2, 1), "{err}");
    assert!(err.contains("no timed pattern"), "{err}");
    let (code, _, err) = gpme(&["fastest", "puma560_line", "--limits", "/nonexistent.toml"]);
    assert_eq!((code, err.lines().count()), (2, 1), "{err}");
    assert!(err.contains("limits file"), "{err}");
}

/// The law chosen on the command line is the one searched: with the cycloid (a higher peak
/// acceleration than the quintic for the same T) the answer is longer, and `check` with the
/// same law holds at it and fails 5 % below it.
#[test]
fn the_search_uses_the_time_law_of_the_command_line() {
    let t_star = |extra: &[&str]| -> f64 {
        let mut args = vec!["fastest", "puma560_line", "--limits", LIMITS];
        args.extend_from_slice(extra);
        let (code, out, err) = gpme(&args);
        assert_eq!(code, 0, "{out}{err}");
        let line = out.lines().find(|l| l.starts_with("T* = ")).unwrap_or_else(|| panic!("{out}"));
        line["T* = ".len()..].split(' ').next().unwrap().parse().unwrap()
    };
    let (quintic, cycloid) = (t_star(&[]), t_star(&["--time-law", "cycloidal"]));
    assert!(cycloid > quintic, "cycloidal {cycloid} s, quintic {quintic} s");
    let check = |t: f64| {
        let param = format!("T={t}");
        let args = ["check", "puma560_line", "--limits", LIMITS, "--time-law", "cycloidal", "--param", &param];
        gpme(&args).0
    };
    assert_eq!((check(cycloid), check(0.95 * cycloid)), (0, 1));
}
