//! An extended Kalman filter for the paper's robot, on the generated code:
//!
//! ```sh
//! cargo run --release -- simulate models/paper_diff_drive.chassis \
//!     --setpoint v=0.5,omega=0.5 --duration 12.57 --dt 0.01 --out out/ekf/truth.csv
//! cargo run --release --example ekf -- out/ekf/truth.csv out/ekf/ekf.svg
//! ```
//!
//! It reads the true trajectory, simulates noisy wheel encoders and a pose
//! sensor (`sensors`), runs the filter (`filter`, `track`) and dead
//! reckoning from the same encoders for contrast, prints the errors and
//! writes the plot.

mod filter;
mod sensors;
mod track;

use plotters::prelude::*;
use track::{track, Config};

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [csv, svg] = args.as_slice() else {
        return Err("usage: ekf TRUTH.csv OUT.svg (TRUTH.csv from `chassis simulate`)".into());
    };
    let text = std::fs::read_to_string(csv).map_err(|e| format!("cannot read `{csv}`: {e}"))?;
    let truth = sensors::read_trajectory(&text)?;
    let config = Config::default();
    let steps = track(&truth, &config, 1, &filter::Ekf::predict);
    // Dead reckoning: the same encoders, never a pose fix.
    let blind = Config {
        update_every: usize::MAX,
        ..config
    };
    let reckoned = track(&truth, &blind, 1, &filter::Ekf::predict);
    let error = |est: &nalgebra::Vector3<f64>, k: usize| (est.xy() - truth[k + 1].pose.xy()).norm();
    let worst = |s: &[track::Step]| {
        s.iter()
            .enumerate()
            .map(|(k, s)| (error(&s.estimate, k), s.t))
            .fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a })
    };
    let mean_nees = steps.iter().map(|s| s.nees).sum::<f64>() / steps.len() as f64;
    let ((ekf, ekf_t), (dead, dead_t)) = (worst(&steps), worst(&reckoned));
    println!(
        "{} samples: EKF position error at most {ekf:.4} m (t = {ekf_t:.2} s, mean pose NEES \
         {mean_nees:.2}, 3 expected); dead reckoning {dead:.4} m (t = {dead_t:.2} s)",
        steps.len(),
    );
    plot(svg, &truth, &steps, &reckoned).map_err(|e| format!("cannot write `{svg}`: {e}"))?;
    println!("wrote {svg}");
    Ok(())
}

fn plot(
    path: &str,
    truth: &[sensors::Truth],
    steps: &[track::Step],
    reckoned: &[track::Step],
) -> Result<(), Box<dyn std::error::Error>> {
    if let Some(dir) = std::path::Path::new(path).parent() {
        std::fs::create_dir_all(dir)?;
    }
    let root = SVGBackend::new(path, (720, 720)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "EKF on the paper's robot: estimate against the truth",
            ("sans-serif", 20),
        )
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(48)
        .build_cartesian_2d(-1.3f64..1.3, -0.3f64..2.3)?;
    chart
        .configure_mesh()
        .x_desc("x [m]")
        .y_desc("y [m]")
        .draw()?;
    let line = |s: &[track::Step]| {
        s.iter()
            .map(|s| (s.estimate[0], s.estimate[1]))
            .collect::<Vec<_>>()
    };
    chart
        .draw_series(LineSeries::new(
            truth.iter().map(|t| (t.pose[0], t.pose[1])),
            BLACK.stroke_width(2),
        ))?
        .label("truth (chassis simulate)")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
    chart
        .draw_series(LineSeries::new(line(reckoned), RED.stroke_width(1)))?
        .label("dead reckoning (encoders only)")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
    chart
        .draw_series(LineSeries::new(line(steps), BLUE.stroke_width(2)))?
        .label("EKF estimate")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE.stroke_width(2)));
    chart
        .draw_series(
            steps
                .iter()
                .filter_map(|s| s.measurement)
                .map(|z| Circle::new((z[0], z[1]), 4, GREEN.filled())),
        )?
        .label("pose fixes (1 Hz)")
        .legend(|(x, y)| Circle::new((x + 10, y), 4, GREEN.filled()));
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperLeft)
        .draw()?;
    root.present()?;
    Ok(())
}
