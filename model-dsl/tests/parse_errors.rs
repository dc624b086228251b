//! One test per mistake a model file can hold: the message, and the line and
//! column (1-based) it points at. Grammar that works is in `parse.rs`.

use model_dsl::{parse_expr, parse_str, Diagnostic};

/// The diagnostics of a model that must not parse.
fn errors(src: &str) -> Vec<Diagnostic> {
    match parse_str(src) {
        Ok(model) => panic!("`{}` parsed but should not have", model.name),
        Err(err) => err.diagnostics,
    }
}

/// Asserts that `src` has exactly one mistake, at `line:column`, saying `message`.
fn assert_single(src: &str, line: usize, column: usize, message: &str) {
    let all = errors(src);
    assert_eq!(
        all,
        [Diagnostic {
            line,
            column,
            message: message.to_string()
        }],
        "{src}"
    );
}

/// A model whose `wheels` block is `wheel` (one line, on line 3, at column 9).
fn one_wheel(wheel: &str) -> String {
    format!("robot T {{\n    wheels {{\n        {wheel}\n    }}\n}}\n")
}

const WHEEL: &str = "w: fixed { alpha = 0, beta = 0, l = 1, radius = 1 },";

#[test]
fn unknown_key_lists_the_keys_and_suggests_the_closest() {
    assert_single(
        &one_wheel("left: fixed { alpha = 0, beta = 0, l = 1, radus = 1 },"),
        3,
        51,
        "unknown key `radus` for a `fixed` wheel; expected one of `alpha`, `beta`, `l`, \
         `x`, `y`, `yaw`, `radius`, `actuated`; did you mean `radius`?",
    );
}

#[test]
fn unknown_key_without_a_close_one() {
    let all = errors(&one_wheel(
        "left: fixed { alpha = 0, beta = 0, l = 1, radius = 1, colour = 3 },",
    ));
    assert_eq!((all[0].line, all[0].column), (3, 63));
    assert_eq!(
        all[0].message,
        "unknown key `colour` for a `fixed` wheel; expected one of `alpha`, `beta`, `l`, \
         `x`, `y`, `yaw`, `radius`, `actuated`"
    );
}

#[test]
fn missing_key_points_at_the_wheel_name() {
    assert_single(
        &one_wheel("left: fixed { alpha = 0, beta = 0, l = 1 },"),
        3,
        9,
        "wheel `left` has no `radius`; add `radius = <expr>`",
    );
}

#[test]
fn missing_key_in_a_block_points_at_the_block() {
    assert_single(
        &format!("robot T {{\n    wheels {{ {WHEEL} }}\n    body {{ mass = 1 }}\n}}"),
        3,
        5,
        "`body` has no `inertia`; add `inertia = <expr>`",
    );
}

#[test]
fn duplicate_wheel_name_points_at_the_second() {
    assert_single(
        &format!("robot T {{\n    wheels {{\n        {WHEEL}\n        {WHEEL}\n    }}\n}}"),
        4,
        9,
        "duplicate wheel name `w`; rename one of the wheels",
    );
}

#[test]
fn undefined_parameter_suggests_a_close_name() {
    assert_single(
        &one_wheel("w: fixed { alpha = 0, beta = 0, l = 1, radius = rr },"),
        3,
        57,
        "undefined parameter `rr`; define it in `params { rr = <expr> }`",
    );
    assert_single(
        "robot T {\n    params { radius = 1 }\n    wheels { w: fixed { alpha = 0, beta = 0, l = 1, radius = radus } }\n}",
        3,
        62,
        "undefined parameter `radus`; did you mean `radius`?",
    );
}

#[test]
fn parameter_cycle_is_reported_at_its_first_parameter() {
    assert_single(
        &format!(
            "robot T {{\n    params {{ k = 1, a = b + 1, b = 2*a }}\n    wheels {{ {WHEEL} }}\n}}"
        ),
        2,
        21,
        "parameter cycle: `a` -> `b` -> `a`; define one of them without the others",
    );
}

#[test]
fn a_parameter_defined_from_itself_is_a_cycle() {
    assert_single(
        &format!("robot T {{\n    params {{ a = a }}\n    wheels {{ {WHEEL} }}\n}}"),
        2,
        14,
        "parameter cycle: `a` -> `a`; define one of them without the others",
    );
}

#[test]
fn negative_mass_is_reported_with_its_value() {
    assert_single(
        &format!("robot T {{\n    params {{ m = 0.5 }}\n    wheels {{ {WHEEL} }}\n    body {{ mass = -m, inertia = 1 }}\n}}"),
        4,
        12,
        "`mass` in `body` must be > 0, got -0.5",
    );
}

#[test]
fn negative_radius_is_reported_with_its_value() {
    assert_single(
        &one_wheel("w: fixed { alpha = 0, beta = 0, l = 1, radius = -0.02 },"),
        3,
        48,
        "`radius` of wheel `w` must be > 0, got -0.02",
    );
}

/// The message for a castor's `d = 0` (conventions.md: only `d = 0` is not a castor).
const NO_OFFSET: &str = "`d` of wheel `c` is 0, but a castor with no offset is a steered wheel; \
     make it `steered` or give `d` a non-zero value (negative puts the wheel ahead of its \
     steering axis)";

#[test]
fn negative_distance_and_castor_offset() {
    let all = errors(&one_wheel(
        "c: castor { alpha = 0, l = -1, d = 0, radius = 1 },",
    ));
    let messages: Vec<&str> = all.iter().map(|d| d.message.as_str()).collect();
    assert_eq!(
        messages,
        ["`l` of wheel `c` must be >= 0, got -1", NO_OFFSET]
    );
    assert_eq!((all[1].line, all[1].column), (3, 40));
}

#[test]
fn castor_without_offset_is_a_steered_wheel() {
    // `d = e - e` is 0 at the model's values, though no literal 0 is written.
    assert_single(
        "robot T {\n    params { e = 0.01 }\n    wheels {\n        \
         c: castor { alpha = pi, l = 0.04, d = e - e, radius = 0.01 },\n    }\n}\n",
        4,
        43,
        NO_OFFSET,
    );
}

#[test]
fn a_division_by_zero_is_not_a_number() {
    assert_single(
        &format!("robot T {{\n    wheels {{ {WHEEL} }}\n    body {{ mass = 1/0, inertia = 1 }}\n}}"),
        3,
        12,
        "`mass` in `body` is not a finite number (it evaluates to inf); check for a division by zero",
    );
}

#[test]
fn static_friction_below_kinetic_points_at_mu_s() {
    assert_single(
        &format!(
            "robot T {{\n    wheels {{ {WHEEL} }}\n    friction {{ mu_k = 0.05, mu_s = 0.01, mu_v = 0, c_s = 1 }}\n}}"
        ),
        3,
        29,
        "`mu_s` (0.01) is less than `mu_k` (0.05); static friction is at least kinetic \
         friction, so raise `mu_s` or lower `mu_k`",
    );
}

#[test]
fn negative_friction_coefficient() {
    assert_single(
        &format!(
            "robot T {{\n    wheels {{ {WHEEL} }}\n    friction {{ mu_k = 0, mu_s = 0, mu_v = -0.1, c_s = 1 }}\n}}"
        ),
        3,
        36,
        "`mu_v` in `friction` must be >= 0, got -0.1",
    );
}

#[test]
fn unknown_wheel_kind_lists_the_kinds() {
    assert_single(
        &one_wheel("w: fixd { alpha = 0, beta = 0, l = 1, radius = 1 },"),
        3,
        12,
        "unknown wheel kind `fixd`; expected one of `fixed`, `steered`, `castor`, `swedish`, \
         `spherical`; did you mean `fixed`?",
    );
}

#[test]
fn duplicate_key_points_at_the_second() {
    assert_single(
        &one_wheel("w: fixed { alpha = 0, beta = 0, alpha = 1, l = 1, radius = 1 },"),
        3,
        41,
        "duplicate key `alpha` in wheel `w`; remove one of them",
    );
}

#[test]
fn duplicate_parameter_points_at_the_second() {
    assert_single(
        &format!("robot T {{\n    params {{ r = 1, r = 2 }}\n    wheels {{ {WHEEL} }}\n}}"),
        2,
        21,
        "duplicate parameter `r`; remove or rename one of them",
    );
}

#[test]
fn unknown_block_suggests_the_closest() {
    assert_single(
        &format!("robot T {{\n    parms {{ r = 1 }}\n    wheels {{ {WHEEL} }}\n}}"),
        2,
        5,
        "unknown block `parms`; expected one of `params`, `wheels`, `body`, `friction`, \
         `controller`; did you mean `params`?",
    );
}

#[test]
fn duplicate_block_points_at_the_second() {
    assert_single(
        &format!(
            "robot T {{\n    wheels {{ {WHEEL} }}\n    body {{ mass = 1, inertia = 1 }}\n    body {{ mass = 2, inertia = 1 }}\n}}"
        ),
        4,
        5,
        "duplicate `body` block; merge it into the first one",
    );
}

#[test]
fn empty_wheels_block() {
    assert_single(
        "robot T {\n    wheels { }\n}",
        2,
        5,
        "the `wheels` block is empty; add a wheel such as \
         `left: fixed { alpha = pi/2, beta = 0, l = 0.05, radius = 0.02 }`",
    );
}

#[test]
fn missing_wheels_block_points_at_the_robot_name() {
    assert_single(
        "robot Empty {\n    params { r = 1 }\n}",
        1,
        7,
        "robot `Empty` has no `wheels` block; add `wheels { NAME: KIND { .. } }`",
    );
}

#[test]
fn exponent_must_be_an_integer() {
    assert_single(
        &one_wheel("w: fixed { alpha = 2^0.5, beta = 0, l = 1, radius = 1 },"),
        3,
        30,
        "exponent of `^` must be an integer",
    );
    let err = parse_expr("x ^ y").unwrap_err();
    assert_eq!((err.first().line, err.first().column), (1, 5));
    assert_eq!(err.message(), "exponent of `^` must be an integer");
}

#[test]
fn gain_list_must_fit_the_loop() {
    assert_single(
        &format!(
            "robot T {{\n    wheels {{ {WHEEL} }}\n    controller {{ loop = body, kp = [1, 2, 3, 4], ki = 1, force_limit = 1 }}\n}}"
        ),
        3,
        31,
        "`kp` has 4 gains but `loop = body` takes 1, or one per mobility velocity (at most 3: `v`, `v_y`, `omega`)",
    );
    assert_single(
        "robot T {\n    wheels { a: fixed { alpha = 0, beta = 0, l = 1, radius = 1 }, \
         c: castor { alpha = pi, l = 1, d = 1, radius = 1 } }\n    \
         controller { loop = wheels, kp = 1, ki = [1, 2], force_limit = 1 }\n}",
        3,
        41,
        "`ki` has 2 gains but `loop = wheels` takes 1 (the one actuated wheel)",
    );
}

#[test]
fn missing_comma_says_what_was_expected() {
    assert_single(
        &one_wheel("w: fixed { alpha = 0 beta = 0, l = 1, radius = 1 },"),
        3,
        30,
        "expected `,` or `}` after the value of `alpha`",
    );
}

#[test]
fn missing_value_says_what_was_expected() {
    assert_single(
        &one_wheel("w: fixed { alpha = , beta = 0, l = 1, radius = 1 },"),
        3,
        28,
        "expected an expression: a number, a parameter, `pi`, `(` or a function call",
    );
}

#[test]
fn unknown_function_suggests_the_closest() {
    assert_single(
        &one_wheel("w: fixed { alpha = son(1), beta = 0, l = 1, radius = 1 },"),
        3,
        28,
        "unknown function `son`; expected one of `sin`, `cos`, `tan`, `sqrt`, `exp`, `abs`, \
         `atan`, `asin`, `acos`, `atan2`, `hypot`; did you mean `sin`?",
    );
}

#[test]
fn atan2_with_one_argument_points_at_the_closing_parenthesis() {
    assert_single(
        &one_wheel("w: fixed { alpha = atan2(1), beta = 0, l = 1, radius = 1 },"),
        3,
        35,
        "`atan2` takes two arguments; expected `,` and a second argument",
    );
}

#[test]
fn hypot_with_three_arguments_points_at_the_second_comma() {
    assert_single(
        &one_wheel("w: fixed { alpha = 0, beta = 0, l = hypot(1, 2, 3), radius = 1 },"),
        3,
        55,
        "`hypot` takes two arguments; expected `)`",
    );
}

#[test]
fn a_unary_function_with_two_arguments_points_at_the_comma() {
    assert_single(
        &one_wheel("w: fixed { alpha = atan(1, 2), beta = 0, l = 1, radius = 1 },"),
        3,
        34,
        "`atan` takes one argument; expected `)`",
    );
}

#[test]
fn asin_outside_its_domain_at_the_parameters_values() {
    assert_single(
        "robot T {\n    params { s = 2 }\n    wheels {\n        \
         w: fixed { alpha = asin(s), beta = 0, l = 1, radius = 1 },\n    }\n}\n",
        4,
        20,
        "`alpha` of wheel `w` cannot be evaluated: `asin` is not defined at 2 (its domain is \
         [-1, 1])",
    );
}

#[test]
fn bad_flag_value() {
    assert_single(
        &one_wheel("w: fixed { alpha = 0, beta = 0, l = 1, radius = 1, actuated = yes },"),
        3,
        71,
        "`actuated` takes `true` or `false`, found `yes`",
    );
}

#[test]
fn not_a_robot() {
    assert_single(
        "car T { }",
        1,
        1,
        "expected `robot NAME { .. }`, found `car`",
    );
}

#[test]
fn tokens_after_the_robot() {
    assert_single(
        &format!("robot T {{ wheels {{ {WHEEL} }} }}\nextra"),
        2,
        1,
        "unexpected tokens after the closing `}` of `robot T`",
    );
}

#[test]
fn unclosed_brace_points_at_the_opening() {
    assert_single(
        "robot T {\n    wheels {\n        w: fixed { alpha = 0 \n}",
        2,
        12,
        "unclosed `{`; add a matching `}`",
    );
}

#[test]
fn stray_closing_delimiter() {
    assert_single(
        "robot T { wheels { } ) }",
        1,
        22,
        "unexpected `)`: it closes nothing, or does not match the open delimiter",
    );
}

#[test]
fn bad_character() {
    assert_single(
        "robot T {\n  params { r = 1 \u{20ac} }\n}",
        2,
        18,
        "unexpected character `\u{20ac}`",
    );
}

#[test]
fn parameter_named_like_a_coordinate() {
    assert_single(
        &format!("robot T {{\n    params {{ phi = 1 }}\n    wheels {{ {WHEEL} }}\n}}"),
        2,
        14,
        "parameter `phi` has the name of a robot coordinate; give it another name",
    );
}

#[test]
fn several_mistakes_are_reported_at_once() {
    let all = errors(
        "robot T {\n    params { r = 1 }\n    wheels {\n        a: fixed { alpha = 0, beta = 0, l = 1, radius = q },\n        b: fixd { },\n        c: steered { alpha = 0, radius = -r },\n    }\n}",
    );
    let found: Vec<(usize, usize, &str)> = all
        .iter()
        .map(|d| (d.line, d.column, d.message.as_str()))
        .collect();
    assert_eq!(
        found,
        [
            (
                4,
                57,
                "undefined parameter `q`; define it in `params { q = <expr> }`"
            ),
            (
                5,
                12,
                "unknown wheel kind `fixd`; expected one of `fixed`, `steered`, `castor`, \
                 `swedish`, `spherical`; did you mean `fixed`?"
            ),
            (6, 9, "wheel `c` has no `l`; add `l = <expr>`"),
            (6, 33, "`radius` of wheel `c` must be > 0, got -1"),
        ]
    );
}

#[test]
fn deep_nesting_is_an_error_not_a_stack_overflow() {
    let nested = format!("{}x{}", "(".repeat(200), ")".repeat(200));
    let err = parse_expr(&nested).unwrap_err();
    assert_eq!(
        err.message(),
        "expression nested more than 128 levels deep; simplify it"
    );
    assert_eq!((err.first().line, err.first().column), (1, 129));
    let deep = format!("{}x{}", "(".repeat(50_000), ")".repeat(50_000));
    let err = parse_expr(&deep).unwrap_err();
    assert_eq!(
        err.message(),
        "brackets nested more than 256 levels deep; simplify the model"
    );
    assert_eq!((err.first().line, err.first().column), (1, 257));
    let robot = format!(
        "robot R {{ wheels {} }}",
        "{".repeat(50_000) + &"}".repeat(50_000)
    );
    assert!(parse_str(&robot).is_err());
    let minus = format!("{}x", "-".repeat(5000));
    assert!(parse_expr(&minus).is_err());
    let exponent = format!("x^{}1", "-".repeat(5000));
    assert!(parse_expr(&exponent).is_err());
}

#[test]
fn very_long_expressions_are_an_error_not_a_stack_overflow() {
    let long = vec!["x"; 100_000].join(" + ");
    let err = parse_expr(&long).unwrap_err();
    assert_eq!(
        err.message(),
        "expression more than 1000 operations deep; split it into parameters"
    );
    assert_eq!((err.first().line, err.first().column), (1, 3999));
    let fine = vec!["x"; 900].join(" * ");
    assert!(parse_expr(&fine).is_ok());
}

#[test]
fn both_placements_point_at_the_polar_key() {
    assert_single(
        &one_wheel("w: fixed { x = 1, y = 0, alpha = 0, radius = 1 },"),
        3,
        34,
        "wheel `w` is placed both by `alpha, l` and by `x, y`; give one of the two forms \
         (`alpha = atan2(y, x)`, `l = hypot(x, y)`)",
    );
}

#[test]
fn x_without_y_points_at_the_wheel() {
    assert_single(
        &one_wheel("w: steered { x = 1, radius = 1 },"),
        3,
        9,
        "wheel `w` has `x` but no `y`; add `y = <expr>`",
    );
}

#[test]
fn yaw_without_a_position_points_at_the_wheel() {
    assert_single(
        &one_wheel("w: fixed { yaw = 1, radius = 1 },"),
        3,
        9,
        "wheel `w` has `yaw` but no `x`; add `x = <expr>`",
    );
}

#[test]
fn a_steered_wheel_takes_no_yaw() {
    let all = errors(&one_wheel(
        "w: steered { x = 1, y = 0, yaw = 0, radius = 1 },",
    ));
    assert_eq!((all[0].line, all[0].column), (3, 36));
    assert!(
        all[0]
            .message
            .starts_with("unknown key `yaw` for a `steered` wheel"),
        "{}",
        all[0].message
    );
}

#[test]
fn a_centre_of_mass_takes_two_coordinates() {
    assert_single(
        &format!(
            "robot T {{\n    wheels {{ {WHEEL} }}\n    body {{ mass = 1, inertia = 1, com = [1, 2, 3] }}\n}}"
        ),
        3,
        35,
        "`com` in `body` has 3 values; give the centre of mass as `com = [X, Y]` (metres, robot \
         frame)",
    );
}

/// A differential drive (`right`, `left`, both driven) and a passive ball
/// caster `ball`, whose `friction` block (line 4, from column 5) ends with
/// `entries`.
fn with_friction(entries: &str) -> String {
    format!(
        "robot T {{\n    params {{ g = 9.81 }}\n    wheels {{ right: fixed {{ x = 0, y = -0.1, radius = 0.02 }}, left: fixed {{ x = 0, y = 0.1, radius = 0.02 }}, ball: spherical {{ x = -0.1, y = 0, radius = 0.01 }} }}\n    friction {{ mu_k = 0.03, mu_s = 0.05, mu_v = 0, c_s = 20, {entries} }}\n    body {{ mass = 1, inertia = 0.01 }}\n}}"
    )
}

/// Column 62 of line 4 is where `entries` start.
const ENTRIES: usize = 62;

#[test]
fn a_friction_entry_names_a_wheel_of_the_robot() {
    assert_single(
        &with_friction("rigth { mu_k = 0.04 }"),
        4,
        ENTRIES,
        "`friction` has an entry for `rigth`, which is no wheel of this robot; its wheels are \
         `right`, `left`, `ball`; did you mean `right`?",
    );
}

#[test]
fn a_friction_entry_names_an_actuated_wheel() {
    assert_single(
        &with_friction("ball { mu_k = 0.04 }"),
        4,
        ENTRIES,
        "wheel `ball` is not actuated, and friction acts on the actuated wheels (`right`, \
         `left`); remove its entry from `friction`",
    );
}

#[test]
fn a_friction_entry_takes_the_blocks_keys() {
    assert_single(
        &with_friction("left { mu_kk = 0.04 }"),
        4,
        ENTRIES + 7,
        "unknown key `mu_kk` in `friction { left { .. } }`; expected one of `mu_k`, `mu_s`, \
         `mu_v`, `c_s`, `normal`; did you mean `mu_k`?",
    );
}

#[test]
fn a_wheel_has_one_friction_entry() {
    assert_single(
        &with_friction("left { mu_k = 0.04 }, left { c_s = 10 }"),
        4,
        ENTRIES + 22,
        "`friction` has two entries for wheel `left`; merge them into one",
    );
}

/// A wheel's own `mu_k` above the block's `mu_s` breaks `mu_s >= mu_k` for
/// that wheel (eq. 27), and so does its own negative `normal`.
#[test]
fn a_friction_entry_keeps_the_laws_rules() {
    assert_single(
        &with_friction("left { mu_k = 0.06 }"),
        4,
        ENTRIES + 7,
        "`mu_s` (0.05) is less than `mu_k` (0.06) for wheel `left`; static friction is at least \
         kinetic friction, so raise `mu_s` or lower `mu_k`",
    );
    assert_single(
        &with_friction("right { normal = -1 }"),
        4,
        ENTRIES + 8,
        "`normal` in `friction { right { .. } }` must be > 0, got -1",
    );
}
