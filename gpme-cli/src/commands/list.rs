//! `gpme list`: the compiled models, one line each.

use gpme_models::registry;

/// One line per compiled model: coordinates, constraints and the operations of its terms.
pub fn text() -> String {
    let mut text = String::new();
    for e in registry::ENTRIES {
        let info = e.info;
        text += &format!(
            "{:<12} {} coordinates ({}), {} constraints, M+h+g+A+b in {} operations\n",
            e.name,
            info.coordinates.len(),
            info.coordinates.join(", "),
            info.constraints.len(),
            info.ops_of("terms").map_or(0, |o| o.total())
        );
    }
    text
}
