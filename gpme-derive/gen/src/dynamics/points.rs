//! Point kinematics: world position, Jacobian `C` and drift `d` (eq. 10).

use super::newton_euler::{link_motions, LinkMotion};
use crate::chain::{Chain, Symbols};
use crate::expr::{Arena, Id};
use crate::linalg::{cross, mat_vec, v_add, v_zero, Frame, V3};
use crate::model::JointKind;

#[derive(Debug, Clone)]
pub struct PointExpr {
    pub position: V3,
    /// `C`, 3 rows of n (eq. 10).
    pub jacobian: Vec<[Id; 3]>,
    /// `d = (dC/dt) qd` (eq. 10).
    pub drift: V3,
}

/// C and d of a point fixed in link `link` at `r` (in `J_link` coordinates), by the recursions
/// rather than by differentiating its position `p`: C's column of a revolute joint `i` is `z_i x (p - o_i)` and of a prismatic one `z_i` (`z_i`, `o_i` the axis and origin of
/// `J_i` in the world), and `d`, the point's acceleration when `qdd = 0`, comes from the forward
/// recursion of Newton-Euler (`a_l + wd_l x r + w_l x (w_l x r)` in `J_l`, turned into the world).
/// Against differentiating `p` twice (measured when this replaced it): the Panda's flange 1 391
/// -> 427 operations, the paper's `terms` 376 -> 296 (the drift shares the recursion of h); a
/// Puma wrist point alone 148 -> 247, but the Puma's `terms` with its points 995 -> 974, so there
/// is no per-point choice.
#[allow(clippy::too_many_arguments)]
pub(super) fn jacobian_and_drift(
    a: &mut Arena,
    chain: &Chain,
    frames: &[Frame],
    world: &[Frame],
    syms: &Symbols,
    link: usize,
    r: V3,
) -> (Vec<[Id; 3]>, V3) {
    let z = a.zero();
    let mut columns: Vec<Vec<Id>> = vec![Vec::new(); syms.q.len() * 3];
    // `p - o_i` from the link outwards, as `R_l r` plus each joint frame's offset from the one
    // before (`o_i - o_(i-1) = R_(i-1) p_i`), never as a difference: subtracting `o_i` leaves
    // its terms and their negation side by side, which no later pass cancels.
    let Some(end) = world.get(link) else { return (vec![[z; 3]; syms.q.len()], v_zero(a)) };
    let mut arm = mat_vec(a, &end.r, r);
    for i in (0..=link.min(chain.links.len().saturating_sub(1))).rev() {
        let l = &chain.links[i];
        let axis = [world[i].r[0][2], world[i].r[1][2], world[i].r[2][2]];
        let col = match l.kind {
            JointKind::Revolute => cross(a, axis, arm),
            JointKind::Prismatic => axis,
        };
        for k in 0..3 {
            columns[l.coord.index() * 3 + k].push(col[k]);
        }
        if i > 0 {
            let offset = mat_vec(a, &world[i - 1].r, frames[i].p);
            arm = v_add(a, arm, offset);
        }
    }
    let jac: Vec<[Id; 3]> = (0..syms.q.len()).map(|c| std::array::from_fn(|k| a.add(&columns[c * 3 + k]))).collect();
    let zeros = vec![z; syms.q.len()];
    let g0 = v_zero(a);
    let Some(&LinkMotion { w, wd, acc }) = link_motions(a, chain, frames, &syms.qd, &zeros, g0).get(link) else {
        return (jac, v_zero(a));
    };
    let t1 = cross(a, wd, r);
    let wr = cross(a, w, r);
    let t2 = cross(a, w, wr);
    let s = v_add(a, acc, t1);
    let local = v_add(a, s, t2);
    (jac, mat_vec(a, &end.r, local))
}
