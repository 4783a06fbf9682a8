//! The schedule on small programs built by hand.

use super::*;
use crate::expr::SymKind;

#[test]
fn shared_nodes_are_computed_once() {
    let mut a = Arena::new();
    let q = a.sym("q0", SymKind::Coord(0));
    let s = a.sin(q);
    let c = a.cos(q);
    let sc = a.mul(&[s, c]);
    let two = a.int(2);
    let r1 = a.add(&[sc, two]);
    let r2 = a.mul(&[sc, s]);
    let p = Program::new(&a, &[r1, r2]);
    // sin_cos, s*c, s*c + 2, s^2*c read as (s*c)*s
    assert_eq!(p.len(), 4);
    let o = p.ops();
    assert_eq!(o.calls, 2);
    assert_eq!(o.adds, 1);
    assert_eq!(o.muls, 1 + 1);
}

#[test]
fn a_shared_part_found_later_in_the_arena_is_computed_first() {
    let mut a = Arena::new();
    let [x, y, z] = [0, 1, 2].map(|i| a.sym(&format!("q{i}"), SymKind::Coord(i)));
    let three = a.int(3);
    let scaled = a.mul(&[three, x, y, z]);
    let plain = a.mul(&[x, y, z]);
    assert!(plain > scaled, "the test needs x*y*z to come after 3*x*y*z in the arena");
    let p = Program::new(&a, &[scaled, plain]);
    // x*y, (x*y)*z, 3*(x*y*z): three multiplications, not 2 + 3.
    assert_eq!(p.ops().muls, 3);
    let v = p.eval(&a, &|k: &SymKind| match k {
        SymKind::Coord(i) => Some([2.0, 5.0, 7.0][*i]),
        _ => None,
    });
    assert_eq!(v, Ok(vec![210.0, 70.0]));
    // Nodes added to the arena afterwards (factoring another program does) take ids that
    // the program's pairs already have; the program still reads its own.
    let grown: Vec<Id> = (11..21).map(|k| a.int(k)).collect();
    assert!(grown.iter().any(|g| g.index() >= p.arena_len), "the arena must grow into the pairs' ids");
    let v = p.eval(&a, &|k: &SymKind| match k {
        SymKind::Coord(i) => Some([2.0, 5.0, 7.0][*i]),
        _ => None,
    });
    assert_eq!(v, Ok(vec![210.0, 70.0]));
}

/// Joint angles are grouped by windows of four coordinates from the lowest up, a window ending
/// at the last coordinate where it would run past it; a window of one angle, an angle that is
/// not a coordinate, and every angle of a model with fewer than four coordinates keep their
/// own `sin_cos`.
#[test]
fn joint_angles_share_windows_of_four_coordinates() {
    let mut a = Arena::new();
    let mut roots = Vec::new();
    let mut angle = |a: &mut Arena, x: Id| {
        let (s, c) = (a.sin(x), a.cos(x));
        roots.push(a.mul(&[s, c]));
    };
    let q = [1, 2, 3, 5, 6, 9].map(|i| (i, a.sym(&format!("q{i}"), SymKind::Coord(i))));
    for &(_, x) in q.iter().rev() {
        angle(&mut a, x);
    }
    let t = a.sym("t", SymKind::Time);
    angle(&mut a, t);
    let p = Program::new(&a, &roots);
    // Each lane as the coordinate whose angle its statement takes.
    let windows = |coords| -> Vec<(usize, [Option<usize>; 4])> {
        let coordinate = |k: usize| p.joint_angle.get(&k).map(|j| j - 1);
        p.angle_windows(coords)
            .into_iter()
            .map(|(start, lanes)| (start, lanes.map(|k| k.and_then(coordinate))))
            .collect()
    };
    // q1, q2, q3 from 1; q5, q6 from 5; q9 alone in the window from 6.
    assert_eq!(windows(10), [(1, [Some(1), Some(2), Some(3), None]), (5, [Some(5), Some(6), None, None])]);
    // With seven coordinates the second window ends at the last: q5, q6 at lanes 2 and 3 of
    // the window from 3 (q9 is past the last coordinate there).
    assert_eq!(windows(7)[1], (3, [None, None, Some(5), Some(6)]));
    assert!(p.angle_windows(3).is_empty());
}
