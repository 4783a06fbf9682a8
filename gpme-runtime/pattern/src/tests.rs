use super::*;
use core::f64::consts::PI;

fn build(shape: Shape, fields: &[(&str, Field<f64>)]) -> Pattern<f64> {
    Pattern::build(shape, |f| fields.iter().find(|(n, _)| *n == f.name).map(|(_, v)| v.clone())).unwrap()
}

fn shapes() -> [Pattern<f64>; 5] {
    let v = |x: [f64; 3]| Field::Vector(x);
    let k = Field::Scalar;
    [
        build(Shape::Line, &[("from", v([0.5, -0.2, 0.4])), ("to", v([0.3, 0.2, 0.45]))]),
        build(Shape::Circle, &[("center", v([0.4, 0.0, 0.3])), ("radius", k(0.15)), ("normal", v([1.0, 0.0, 0.0]))]),
        build(
            Shape::Circle,
            &[("center", v([0.1, 0.2, 0.3])), ("radius", k(0.1)), ("normal", v([1.0, 2.0, 2.0])), ("end", k(1.0))],
        ),
        build(Shape::Ellipse, &[("center", v([0.0, 0.0, 0.1])), ("a", k(0.3)), ("b", k(0.2)), ("start", k(PI))]),
        build(
            Shape::Helix,
            &[("center", v([0.3, 0.1, 0.2])), ("radius", k(0.05)), ("pitch", k(0.02)), ("normal", v([0.0, 1.0, 1.0]))],
        ),
    ]
}

#[test]
fn timed_points_satisfy_the_path_only_equations() {
    for p in shapes() {
        for i in 0..=20 {
            let s = i as f64 / 20.0;
            let r = p.on_path(&p.position(&s));
            assert!(r[0].abs() < 1e-12 && r[1].abs() < 1e-12, "{p:?} at s = {s}: {r:?}");
        }
    }
}

#[test]
fn points_off_the_curve_violate_the_path_only_equations() {
    for p in shapes() {
        let mut q = p.position(&0.3);
        q[0] += 1e-3;
        q[2] -= 2e-3;
        let r = p.on_path(&q);
        assert!(r[0].abs() + r[1].abs() > 1e-4, "{p:?}: {r:?}");
    }
}

#[test]
fn closed_forms() {
    let [line, circle, arc, ellipse, helix] = shapes();
    assert_eq!(line.position(&0.0), [0.5, -0.2, 0.4]);
    let end = line.position(&1.0);
    assert!((end[0] - 0.3).abs() < 1e-15 && (end[1] - 0.2).abs() < 1e-15 && (end[2] - 0.45).abs() < 1e-15);
    // Normal x: angle 0 is along the least aligned base axis, y; angle 90 deg along x cross... z.
    let c = circle.position(&0.25);
    assert!((c[0] - 0.4).abs() < 1e-15 && c[1].abs() < 1e-15 && (c[2] - 0.45).abs() < 1e-15, "{c:?}");
    // An arc of 1 rad has a chord of 2 r sin(1/2).
    let (a0, a1) = (arc.position(&0.0), arc.position(&1.0));
    let chord = ((a0[0] - a1[0]).powi(2) + (a0[1] - a1[1]).powi(2) + (a0[2] - a1[2]).powi(2)).sqrt();
    assert!((chord - 0.2 * 0.5f64.sin()).abs() < 1e-15);
    // The paper's ellipse from its start at (-a, 0, z_a), counter-clockwise seen from above.
    let e = ellipse.position(&0.0);
    assert!((e[0] + 0.3).abs() < 1e-15 && e[1].abs() < 1e-15 && (e[2] - 0.1).abs() < 1e-15);
    assert!(ellipse.position(&0.25)[1] < -0.19);
    // One turn of the helix rises by its pitch along the unit axis.
    let (h0, h1) = (helix.position(&0.0), helix.position(&1.0));
    let s = core::f64::consts::FRAC_1_SQRT_2;
    assert!(((h1[1] - h0[1]) - 0.02 * s).abs() < 1e-15 && ((h1[2] - h0[2]) - 0.02 * s).abs() < 1e-15);
}

#[test]
fn held_axis() {
    let d = [0.0, 0.0, -1.0];
    assert_eq!(axis_along(&[0.0, 0.0, -1.0], &d), [0.0, 0.0]);
    let r = axis_along(&[0.1, 0.0, -0.995], &d);
    assert!((r[0].abs() + r[1].abs() - 0.1).abs() < 1e-15, "{r:?}");
}

#[test]
fn fields_are_checked() {
    let e = Pattern::<f64>::build(Shape::Circle, |f| (f.name == "center").then_some(Field::Vector([0.0; 3])));
    assert_eq!(e, Err(SpecError::Missing(ShapeInfo::of(Shape::Circle).field("radius").unwrap())));
    let e = Pattern::<f64>::build(Shape::Line, |_| Some(Field::Scalar(1.0)));
    assert_eq!(e, Err(SpecError::Kind(ShapeInfo::of(Shape::Line).field("from").unwrap())));
    for s in SHAPES {
        assert_eq!(ShapeInfo::of(s.shape), ShapeInfo::by_name(s.name).unwrap());
    }
}

/// Points worked out by hand: the helix's angle and rise, an explicit `x_axis` (angle 90 deg is
/// along `normal x x_axis`), the ellipse's axes.
#[test]
fn hand_computed_points() {
    let v = Field::Vector;
    let k = Field::Scalar;
    let close = |a: [f64; 3], b: [f64; 3]| (0..3).all(|r| (a[r] - b[r]).abs() < 1e-15);
    let helix = build(Shape::Helix, &[("center", v([0.0; 3])), ("radius", k(0.1)), ("pitch", k(0.05))]);
    let c = 0.1 * core::f64::consts::FRAC_1_SQRT_2;
    assert!(close(helix.position(&0.125), [c, c, 0.05 / 8.0]), "{:?}", helix.position(&0.125));
    let circle = build(Shape::Circle, &[("center", v([0.0; 3])), ("radius", k(1.0)), ("x_axis", v([0.0, 2.0, 0.0]))]);
    assert!(close(circle.position(&0.0), [0.0, 1.0, 0.0]), "{:?}", circle.position(&0.0));
    assert!(close(circle.position(&0.25), [-1.0, 0.0, 0.0]), "{:?}", circle.position(&0.25));
    let ellipse = build(Shape::Ellipse, &[("center", v([1.0, 0.0, 0.0])), ("a", k(2.0)), ("b", k(1.0))]);
    assert!(close(ellipse.position(&0.0), [3.0, 0.0, 0.0]) && close(ellipse.position(&0.25), [1.0, 1.0, 0.0]));
}
