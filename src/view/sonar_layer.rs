//! The current frame's sonar readings (Yang & Wang's ring, where the
//! recording has one): each valid reading's cone, from the sonar out to its
//! range over its field of view, coloured by what the fused run made of it
//! against the tracked lines its axis met: an echo from one (a surface is
//! there: glass, a mirror), an answer from beyond one (an opening), or
//! neither. A sonar that heard no echo within its max range draws its cone
//! out to that range in outline only: sound sent off at a slant by glass or
//! a mirror never comes back, and that silence is what Yang & Wang's sonar
//! map cannot use but an engineer looking at the frame wants to see.

use super::{Color, Layer, LayerKind, Shape};
use crate::geom::Pose2;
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

/// One sonar reading of a frame as the layer draws it.
#[derive(Debug, Clone, PartialEq)]
pub struct SonarCone {
    /// The sonar's pose in the map (its axis along its heading).
    pub sonar: Pose2,
    /// The sonar's frame id, e.g. `sonar_3`.
    pub frame_id: String,
    /// The range it measured, metres; `None` when it heard no echo.
    pub range: Option<f64>,
    /// How far the cone is drawn: the range, or the max range when silent.
    pub reach: f64,
    /// Half the field of view, radians.
    pub half_fov: f64,
    /// What the fused run said of it against each tracked line its axis met
    /// (track id, verdict); empty for a silent reading (the run asks nothing of it).
    pub verdicts: Vec<(usize, SonarVerdict)>,
}

impl SonarCone {
    /// The verdict the cone is coloured by: an echo outranks an answer from
    /// beyond where the reading met two lines.
    pub fn verdict(&self) -> Option<SonarVerdict> {
        let echo = self.verdicts.iter().any(|(_, v)| *v == SonarVerdict::Echo);
        echo.then_some(SonarVerdict::Echo)
            .or_else(|| self.verdicts.first().map(|(_, v)| *v))
    }

    /// Whether map point `p` lies in the cone (out to its reach).
    pub fn contains(&self, p: [f64; 2]) -> bool {
        let (dx, dy) = (p[0] - self.sonar.x, p[1] - self.sonar.y);
        let off = crate::geom::normalize_angle(dy.atan2(dx) - self.sonar.yaw);
        dx.hypot(dy) <= self.reach && off.abs() <= self.half_fov
    }

    /// The cone's outline: the sonar, then its arc from one edge to the other.
    fn outline(&self) -> Vec<[f64; 2]> {
        let s = &self.sonar;
        let mut points = vec![[s.x, s.y]];
        for k in 0..=ARC_STEPS {
            let a = s.yaw - self.half_fov + 2.0 * self.half_fov * k as f64 / ARC_STEPS as f64;
            points.push([s.x + self.reach * a.cos(), s.y + self.reach * a.sin()]);
        }
        points
    }

    /// What the map view's tooltip says of it, e.g. `sonar_3: 2.41 m / echo
    /// from track #2`.
    pub fn words(&self) -> String {
        let Some(range) = self.range else {
            return format!(
                "{}: no echo within {:.2} m\n(sound sent away at a slant, or nothing in range)",
                self.frame_id, self.reach
            );
        };
        let mut lines = vec![format!("{}: {range:.2} m", self.frame_id)];
        for (track, verdict) in &self.verdicts {
            lines.push(match verdict {
                SonarVerdict::Echo => format!("echo from track #{track}: a surface is there"),
                SonarVerdict::Through => {
                    format!("answered from beyond track #{track}: an opening")
                }
            });
        }
        if self.verdicts.is_empty() {
            lines.push("met no tracked line".into());
        }
        lines.join("\n")
    }
}

/// Frame `frame`'s sonar readings as cones: the valid ones first, in the
/// order of [`Recording::sonar_readings`] (the order `verdicts`, the run's
/// of that frame, name them by), then the silent ones.
pub fn sonar_cones(recording: &Recording, frame: usize, verdicts: &[SonarTally]) -> Vec<SonarCone> {
    let cone = |sonar: Pose2, frame_id: &str, range: Option<f64>, reach: f64, fov: f32| SonarCone {
        sonar,
        frame_id: frame_id.to_string(),
        range,
        reach,
        half_fov: fov as f64 / 2.0,
        verdicts: Vec::new(),
    };
    let mut cones: Vec<SonarCone> = recording
        .sonar_readings(frame)
        .enumerate()
        .map(|(k, (sonar, r))| SonarCone {
            verdicts: verdicts
                .iter()
                .filter(|t| t.reading == k)
                .map(|t| (t.track, t.verdict))
                .collect(),
            ..cone(
                sonar,
                &r.frame_id,
                Some(r.range as f64),
                r.range as f64,
                r.field_of_view,
            )
        })
        .collect();
    cones.extend(recording.silent_sonar_readings(frame).map(|(sonar, r)| {
        cone(
            sonar,
            &r.frame_id,
            None,
            r.max_range as f64,
            r.field_of_view,
        )
    }));
    cones
}

/// The layer for frame `frame` of `recording`, its readings coloured by
/// `verdicts` (the run's of that frame), its silent readings in outline.
pub fn build(recording: &Recording, frame: usize, verdicts: &[SonarTally]) -> Layer {
    let shapes = sonar_cones(recording, frame, verdicts)
        .iter()
        .map(|c| match c.range {
            Some(_) => {
                let color = sonar_color(c.verdict());
                Shape::Polygon {
                    points: c.outline(),
                    fill: color.with_alpha(35),
                    stroke: color,
                    stroke_px: 1.0,
                }
            }
            None => Shape::Polygon {
                points: c.outline(),
                fill: Color::SONAR_SILENT.with_alpha(0),
                stroke: Color::SONAR_SILENT,
                stroke_px: 1.0,
            },
        })
        .collect();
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
    /// each reading 2 m over a 30-degree cone; a third, ahead, reading its
    /// max range (no echo), and a NaN from the one ahead (says nothing).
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
                sonar: vec![
                    reading("a", 2.0),
                    reading("b", 5.0),
                    reading("c", 2.0),
                    reading("a", f32::NAN),
                ],
            }],
            sonar_mounts: vec![
                mount("a", 0.0),
                mount("b", 0.0),
                mount("c", std::f64::consts::FRAC_PI_2),
            ],
            ..Default::default()
        }
    }

    /// The run's word that reading `reading` of frame 0 echoed from track `track`.
    fn echo_of(reading: usize, track: usize) -> SonarTally {
        SonarTally {
            frame: 0,
            reading,
            track,
            verdict: SonarVerdict::Echo,
        }
    }

    #[test]
    fn each_reading_is_its_cone_coloured_by_the_runs_verdict() {
        let rec = recording();
        let echo = echo_of(0, 3);
        let layer = build(&rec, 0, &[echo]);
        assert_eq!(
            layer.shapes.len(),
            3,
            "the two readings, then the silent one; the NaN is left out"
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

    #[test]
    fn a_silent_sonar_is_its_cone_out_to_its_max_range_in_outline() {
        let rec = recording();
        let layer = build(&rec, 0, &[]);
        let Shape::Polygon {
            points,
            fill,
            stroke,
            ..
        } = &layer.shapes[2]
        else {
            panic!("{:?}", layer.shapes[2])
        };
        assert_eq!(*stroke, Color::SONAR_SILENT);
        assert_eq!(fill.0[3], 0, "outline only");
        // Ahead (+y) from (1, 2) out to its max range, 5 m: the arc's middle at (1, 7).
        let middle = points[1 + ARC_STEPS / 2];
        assert!((middle[0] - 1.0).abs() < 1e-6 && (middle[1] - 7.0).abs() < 1e-6);
        // An inf range says the same; a range below min is neither.
        let mut rec = rec;
        rec.frames[0].sonar[1].range = f32::INFINITY;
        rec.frames[0].sonar[2].range = 0.05;
        let cones = sonar_cones(&rec, 0, &[]);
        assert_eq!(cones.len(), 2);
        assert_eq!((cones[1].range, cones[1].reach), (None, 5.0));
        assert_eq!(cones[0].frame_id, "a");
    }

    #[test]
    fn a_cone_holds_the_points_within_its_reach_and_field_of_view_and_names_them() {
        let rec = recording();
        let cones = sonar_cones(&rec, 0, &[echo_of(1, 7)]);
        // Sonar "c" looks along -x from (1, 2): 2 m over +-15 degrees.
        let c = &cones[1];
        assert_eq!(c.frame_id, "c");
        assert!(c.contains([-0.9, 2.0]), "1.9 m along the axis");
        assert!(!c.contains([-1.1, 2.0]), "past its 2 m");
        // 1 m out, tan(14 deg) and tan(16 deg) off the axis.
        assert!(c.contains([0.0, 2.0 + 14f64.to_radians().tan()]));
        assert!(!c.contains([0.0, 2.0 + 16f64.to_radians().tan()]));
        assert!(!c.contains([2.0, 2.0]), "behind it");
        assert_eq!(
            c.words(),
            "c: 2.00 m\necho from track #7: a surface is there"
        );
        assert_eq!(cones[0].words(), "a: 2.00 m\nmet no tracked line");
        // The silent one ahead reaches 5 m.
        assert!(cones[2].contains([1.0, 6.9]) && !cones[2].contains([1.0, 7.1]));
        assert!(cones[2].words().starts_with("b: no echo within 5.00 m"));
    }
}
