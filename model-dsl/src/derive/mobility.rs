//! Campion's mobility indices: the degrees of mobility, steerability and
//! maneuverability, and whether they form one of the five classes.

/// The mobility of a robot (`conventions.md`, Mobility).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Mobility {
    /// `delta_m = 3 - rank(C1*)`, the independent rows of `C1*` only.
    pub degree_of_mobility: usize,
    /// `delta_s = rank(C1s)` over the independent steered wheels.
    pub degree_of_steerability: usize,
    /// `delta_M = delta_m + delta_s`.
    pub degree_of_maneuverability: usize,
    /// `(delta_m, delta_s)`.
    pub class: (usize, usize),
    /// Whether `class` is one of Campion's five.
    pub campion: bool,
    /// For a class outside Campion's: which wheels restrict the robot.
    pub note: Option<String>,
}

/// Campion et al.'s five classes of wheeled mobile robots, `(delta_m, delta_s)`.
pub const CAMPION_CLASSES: [(usize, usize); 5] = [(3, 0), (2, 0), (2, 1), (1, 1), (1, 2)];

impl Mobility {
    /// The indices of a robot whose `C1*` has `independent_rows` independent
    /// rows, of which the independent steered wheels span `steerability`;
    /// `restricting` names the wheels of those rows, for the note.
    pub fn new(independent_rows: usize, steerability: usize, restricting: &[String]) -> Mobility {
        let dm = 3 - independent_rows.min(3);
        let class = (dm, steerability);
        let campion = CAMPION_CLASSES.contains(&class);
        let note = (!campion).then(|| {
            format!(
                "class ({dm},{steerability}) is outside Campion's five classes: the sliding \
                 constraints of {} leave {dm} degree{} of mobility",
                super::wheel_list(restricting),
                if dm == 1 { "" } else { "s" }
            )
        });
        Mobility {
            degree_of_mobility: dm,
            degree_of_steerability: steerability,
            degree_of_maneuverability: dm + steerability,
            class,
            campion,
            note,
        }
    }
}
