//! `gpme equations`: a compiled model's generated equations as text or LaTeX; for a model file,
//! its D-H table and inertia, the data the numeric path composes at run time.

use gpme::runtime::numeric::NumericModel;
use gpme_models::registry;

use crate::names::unknown_model;
use crate::select;
use crate::ToolError;

/// What `gpme equations` prints.
pub fn text(model: &str, latex: bool) -> Result<String, ToolError> {
    if select::is_file(model) {
        return Ok(describe_numeric(&select::numeric_model(model)?, latex));
    }
    let info = registry::entry(model).ok_or_else(|| ToolError(unknown_model(model)))?.info;
    Ok(if latex { info.equations_latex } else { info.equations }.to_string())
}

/// A model file is evaluated numerically: its "equations" are its D-H table and inertia, the
/// data the numeric path composes at run time.
fn describe_numeric(m: &NumericModel, latex: bool) -> String {
    let mut s = format!(
        "{}: evaluated on the numeric path (no generated equations; declare it with gpme_model! for those)\nconvention {:?}, gravity [{}, {}, {}]\n",
        m.name, m.chain.convention, m.chain.gravity.x, m.chain.gravity.y, m.chain.gravity.z
    );
    if latex {
        s += "\\begin{tabular}{lrrrrr}\njoint & $\\theta$ & $d$ & $a$ & $\\alpha$ & $m$ \\\\\n";
    }
    for (j, (c, l)) in m.coordinates.iter().zip(&m.chain.joints).enumerate() {
        let (theta, d) = match l.kind {
            gpme::runtime::JointKind::Revolute => (c.clone(), format!("{}", l.d)),
            gpme::runtime::JointKind::Prismatic => (format!("{}", l.theta), c.clone()),
        };
        if latex {
            s += &format!("{} & {theta} & {d} & {} & {:.6} & {} \\\\\n", j + 1, l.a, l.alpha, l.mass);
        } else {
            s += &format!(
                "joint {} {:?}: theta {theta}, d {d}, a {}, alpha {:.6} rad; mass {}, com [{}, {}, {}]\n",
                j + 1,
                l.kind,
                l.a,
                l.alpha,
                l.mass,
                l.com.x,
                l.com.y,
                l.com.z
            );
        }
    }
    if latex {
        s += "\\end{tabular}\n";
    }
    for c in &m.constraints {
        s += &format!("constraint {}\n", c.name);
    }
    s
}
