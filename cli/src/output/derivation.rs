//! `chassis derive`'s report for a person: the mobility class, each derived
//! matrix as a table, symbolic (eq. 13 and 19) and at the point.

use super::table;
use chassis_runtime::report::{symbolic, Numeric};
use model_dsl::derive::Derivation;
use std::collections::BTreeMap;

/// The report of `d` at `values`, its matrices there `n`.
pub fn text(d: &Derivation, values: &BTreeMap<String, f64>, n: &Numeric) -> String {
    let m = &d.mobility;
    let mut out = format!(
        "robot {}\n\nmobility class ({},{}): degree of mobility {}, steerability {}, maneuverability {}{}\n",
        d.robot,
        m.class.0,
        m.class.1,
        m.degree_of_mobility,
        m.degree_of_steerability,
        m.degree_of_maneuverability,
        if m.campion { "" } else { " (outside Campion's five classes)" },
    );
    if let Some(note) = &m.note {
        out.push_str(&format!("note: {note}\n"));
    }
    for c in &d.steering_coordination {
        out.push_str(&format!("steering coordination: {c} = 0\n"));
    }
    out.push_str("\nconstraint matrix, A(q) q_dot = 0 (paper eq. 13 form)\n");
    let cols: Vec<String> = d
        .constraint_matrix
        .cols
        .iter()
        .map(|c| format!("{c}_dot"))
        .collect();
    out.push_str(&table::render(
        &cols,
        &d.constraint_matrix.rows,
        &symbolic(&d.constraint_matrix),
    ));
    out.push_str(&format!(
        "\nkinematic model, q_dot = S(q) u (paper eq. 19 form), u = [{}]\n",
        d.kinematic_model.cols.join(", ")
    ));
    out.push_str(&table::render(
        &d.kinematic_model.cols,
        &d.kinematic_model.rows,
        &symbolic(&d.kinematic_model),
    ));
    if let Some(fk) = &d.forward_kinematics {
        out.push_str("\nforward kinematics, actuated wheel speeds to global velocity\n");
        out.push_str(&table::render(&fk.cols, &fk.rows, &symbolic(fk)));
    }
    let ik = &d.inverse_kinematics;
    out.push_str("\ninverse kinematics, global velocity to wheel speeds\n");
    out.push_str(&table::render(&ik.cols, &ik.rows, &symbolic(ik)));
    let point: Vec<String> = values.iter().map(|(k, v)| format!("{k} = {v}")).collect();
    out.push_str(&format!("\nat {}:\n", point.join(", ")));
    let fmt = |rows: &[Vec<f64>]| -> Vec<Vec<String>> {
        rows.iter()
            .map(|r| r.iter().map(|&v| table::fixed(v, 6)).collect())
            .collect()
    };
    out.push_str(&table::render(
        &cols,
        &d.constraint_matrix.rows,
        &fmt(&n.constraint_matrix),
    ));
    out.push('\n');
    out.push_str(&table::render(
        &d.kinematic_model.cols,
        &d.kinematic_model.rows,
        &fmt(&n.kinematic_model),
    ));
    for note in &d.notes {
        out.push_str(&format!("\nnote: {note}"));
    }
    if !d.notes.is_empty() {
        out.push('\n');
    }
    out
}
