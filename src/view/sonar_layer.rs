//! The current frame's sonar readings (Yang & Wang's ring, where the
//! recording has one): each valid reading's cone, from the sonar out to its
//! range over its field of view, coloured by what the fused run made of it
//! against the tracked lines its axis met: an echo from one (a surface is
//! there: glass, a mirror), an answer from beyond one (an opening), or
//! neither.

use super::{Color, Layer, LayerKind, Shape};
use crate::pipeline::SonarTally;
use crate::record::Recording;
use crate::track::SonarVerdict;

/// Arc points per cone.
const ARC_STEPS: usize = 8;

/// The colour of a reading's verdict (`None`: it met no tracked line).
pub fn sonar_color(verdict: Option<SonarVerdict>) -> Color {
    match verdict {
        Some(SonarVerdict::Echo) => Color::SONAR_ECHO,
        Some(SonarVerdict::Through) => Color::SONAR_THROUGH,
        None => Color::SONAR,
    }
}

/// The layer for frame `frame` of `recording`, its readings coloured by
/// `verdicts` (the run's of that frame; an echo outranks an answer from
/// beyond where a reading met two lines).
pub fn build(recording: &Recording, frame: usize, verdicts: &[SonarTally]) -> Layer {
    let mut shapes = Vec::new();
    for (k, (sonar, reading)) in recording.sonar_readings(frame).enumerate() {
        let said: Vec<SonarVerdict> = verdicts
            .iter()
            .filter(|t| t.reading == k)
            .map(|t| t.verdict)
            .collect();
        let verdict = if said.contains(&SonarVerdict::Echo) {
            Some(SonarVerdict::Echo)
        } else {
            said.first().copied()
        };
        let color = sonar_color(verdict);
        let (r, half) = (reading.range as f64, reading.field_of_view as f64 / 2.0);
        let mut points = vec![[sonar.x, sonar.y]];
        for s in 0..=ARC_STEPS {
            let a = sonar.yaw - half + 2.0 * half * s as f64 / ARC_STEPS as f64;
            points.push([sonar.x + r * a.cos(), sonar.y + r * a.sin()]);
        }
        shapes.push(Shape::Polygon {
            points,
            fill: color.with_alpha(35),
            stroke: color,
            stroke_px: 1.0,
        });
    }
    Layer {
        kind: LayerKind::Sonar,
        shapes,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Pose2;
    use crate::record::{Frame, SonarMount, SonarReading};

    /// One frame, the robot at (1, 2) facing +y, two sonars: one looking
    /// ahead (mounted at yaw 0 on the robot), one to its left (yaw 90 deg),
    /// each reading 2 m over a 30-degree cone; a third reading beyond its
    /// max range (no echo) is not drawn.
    fn recording() -> Recording {
        let reading = |frame_id: &str, range: f32| SonarReading {
            topic: format!("/sonar/{frame_id}"),
            frame_id: frame_id.into(),
            stamp_ns: 0,
            field_of_view: 30f32.to_radians(),
            min_range: 0.1,
            max_range: 5.0,
            range,
        };
        let mount = |frame_id: &str, yaw: f64| SonarMount {
            frame_id: frame_id.into(),
            pose: Pose2::new(0.0, 0.0, yaw),
        };
        Recording {
            frames: vec![Frame {
                stamp_ns: 0,
                scan: Default::default(),
                pose: Some(Pose2::new(1.0, 2.0, std::f64::consts::FRAC_PI_2)),
                sonar: vec![reading("a", 2.0), reading("b", 5.0), reading("c", 2.0)],
            }],
            sonar_mounts: vec![
                mount("a", 0.0),
                mount("b", 0.0),
                mount("c", std::f64::consts::FRAC_PI_2),
            ],
            ..Default::default()
        }
    }

    #[test]
    fn each_reading_is_its_cone_coloured_by_the_runs_verdict() {
        let rec = recording();
        let echo = SonarTally {
            frame: 0,
            reading: 0,
            track: 3,
            verdict: SonarVerdict::Echo,
        };
        let layer = build(&rec, 0, &[echo]);
        assert_eq!(
            layer.shapes.len(),
            2,
            "the reading beyond max range is left out"
        );
        // (The field of view is an f32: its half angle to about 1e-7 rad.)
        let close = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]) < 1e-6;
        let cone = |k: usize| match &layer.shapes[k] {
            Shape::Polygon { points, stroke, .. } => (points.clone(), *stroke),
            other => panic!("{other:?}"),
        };
        // Ahead of the robot (+y): from (1, 2) out to 2 m, from 75 to 105 deg.
        let (points, stroke) = cone(0);
        assert_eq!(stroke, Color::SONAR_ECHO);
        assert!(close(points[0], [1.0, 2.0]));
        let at = |deg: f64| {
            [
                1.0 + 2.0 * deg.to_radians().cos(),
                2.0 + 2.0 * deg.to_radians().sin(),
            ]
        };
        assert!(close(points[1], at(75.0)) && close(points[ARC_STEPS + 1], at(105.0)));
        assert!(close(points[1 + ARC_STEPS / 2], [1.0, 4.0]));
        // To its left (-x), met no tracked line: the plain colour.
        let (points, stroke) = cone(1);
        assert_eq!(stroke, Color::SONAR);
        assert!(close(points[1 + ARC_STEPS / 2], [-1.0, 2.0]));
        // A reading that met two lines, one through and one echoing: echo.
        let through = SonarTally {
            verdict: SonarVerdict::Through,
            track: 4,
            ..echo
        };
        let layer = build(&rec, 0, &[through, echo]);
        let Shape::Polygon { stroke, .. } = &layer.shapes[0] else {
            panic!()
        };
        assert_eq!(*stroke, Color::SONAR_ECHO);
        let layer = build(&rec, 0, &[through]);
        let Shape::Polygon { stroke, .. } = &layer.shapes[0] else {
            panic!()
        };
        assert_eq!(*stroke, Color::SONAR_THROUGH);
    }
}
