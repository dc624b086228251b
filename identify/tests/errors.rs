//! Bad input: each a typed error naming the file, the row and the column,
//! or the value at fault, before anything is simulated.

use chassis_identify::{Data, Error, Options, Parameter, Problem};
use std::collections::BTreeMap;
use std::path::PathBuf;

fn model() -> (String, String) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../models/paper_diff_drive.chassis"
    );
    (std::fs::read_to_string(path).unwrap(), path.to_string())
}

/// `text` as a CSV file of this test binary's scratch folder.
fn csv(name: &str, text: &str) -> PathBuf {
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("identify-{name}.csv"));
    std::fs::write(&path, text).unwrap();
    path
}

const GOOD: &str = "t,F_right,F_left,v_right\n0,0,0,0\n0.1,0.3,0.3,0.01\n0.2,0.3,0.3,0.05\n";

fn problem(data: Data, fit: Vec<Parameter>, options: &Options) -> Result<Problem, Error> {
    let (source, path) = model();
    Problem::new(&source, &path, vec![data], fit, options)
}

fn good() -> Data {
    Data::read(&csv("good", GOOD)).unwrap()
}

#[test]
fn a_file_without_t_is_refused() {
    let path = csv("no-t", "time,v_right\n0,0\n1,0\n");
    let e = Data::read(&path).unwrap_err();
    assert_eq!(e, Error::NoTime { path: path.clone() });
    assert!(e.to_string().contains("has no time column `t`"), "{e}");
}

#[test]
fn nan_is_refused_with_its_row_and_column() {
    let path = csv("nan", "t,F_right,v_right\n0,0,0\n0.1,0.2,NaN\n");
    let e = Data::read(&path).unwrap_err();
    assert!(
        matches!(&e, Error::NotFinite { row: 2, column, .. } if column == "v_right"),
        "{e:?}"
    );
    assert!(
        e.to_string()
            .ends_with("row 2, column `v_right`: NaN is not a finite number"),
        "{e}"
    );
}

#[test]
fn text_that_is_no_number_is_refused_with_its_row() {
    let path = csv("text", "t,v_right\n0,0\n0.1,fast\n");
    let e = Data::read(&path).unwrap_err();
    assert!(
        e.to_string()
            .ends_with("row 2, column `v_right`: `fast` is not a number"),
        "{e}"
    );
}

#[test]
fn time_that_goes_back_is_refused_with_its_row() {
    let path = csv("back", "t,v_right\n0,0\n0.2,0\n0.1,0\n");
    let e = Data::read(&path).unwrap_err();
    assert_eq!(
        e,
        Error::TimeOrder {
            path,
            row: 3,
            before: 0.2,
            after: 0.1
        }
    );
}

#[test]
fn a_column_the_model_lacks_is_refused() {
    let data = Data::read(&csv("speed", "t,F_right,speed\n0,0,0\n0.1,0,0\n0.2,0,0\n")).unwrap();
    let e = problem(
        data,
        vec![Parameter::free("friction.mu_k")],
        &Options::default(),
    )
    .unwrap_err();
    match &e {
        Error::UnknownColumn {
            column,
            inputs,
            outputs,
            ..
        } => {
            assert_eq!(column, "speed");
            assert_eq!(inputs, &["F_right", "F_left"]);
            assert!(outputs.contains(&"v_right".to_string()), "{outputs:?}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_fitted_name_the_model_lacks_is_refused() {
    let e = problem(
        good(),
        vec![Parameter::free("friction.mu_x")],
        &Options::default(),
    )
    .unwrap_err();
    assert!(
        matches!(&e, Error::UnknownName { name, known } if name == "friction.mu_x" && known.contains(&"friction.mu_k".to_string())),
        "{e:?}"
    );
}

#[test]
fn bounds_the_wrong_way_round_are_refused() {
    let p = Parameter {
        lower: 1.0,
        upper: 0.5,
        ..Parameter::free("friction.mu_k")
    };
    let e = problem(good(), vec![p], &Options::default()).unwrap_err();
    assert_eq!(
        e.to_string(),
        "`friction.mu_k`: the lower bound 1 is above the upper bound 0.5"
    );
}

#[test]
fn a_start_outside_its_bounds_is_refused() {
    let p = Parameter {
        lower: 0.0,
        upper: 0.1,
        guess: Some(0.2),
        ..Parameter::free("friction.mu_k")
    };
    let e = problem(good(), vec![p], &Options::default()).unwrap_err();
    assert_eq!(
        e.to_string(),
        "`friction.mu_k`: the start 0.2 is outside the bounds 0..0.1"
    );
}

#[test]
fn a_weight_for_no_output_and_an_output_not_in_the_file_are_refused() {
    let options = Options {
        weights: BTreeMap::from([("omega".to_string(), 0.1)]),
        ..Options::default()
    };
    let e = problem(good(), vec![Parameter::free("friction.mu_k")], &options).unwrap_err();
    assert!(
        matches!(&e, Error::Weight { column, outputs, .. } if column == "omega" && outputs == &["v_right"]),
        "{e:?}"
    );
    let options = Options {
        outputs: Some(vec!["v_left".into()]),
        ..Options::default()
    };
    let e = problem(good(), vec![Parameter::free("friction.mu_k")], &options).unwrap_err();
    assert!(
        e.to_string().ends_with("has no column `v_left` to match"),
        "{e}"
    );
}
