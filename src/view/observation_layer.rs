//! The tracker's observations of the current frame (Yang & Wang's verified
//! gaps; for the fused detector also Zhu's segments and the head-on returns),
//! each its seen segment in the map, coloured by what the whole-recording
//! run did with it: updated a track, started one, or left out as seen
//! through a confirmed mirror. A head-on run cut by a wall in the surface's
//! plane or by the sweep's edge is drawn thin (its angle is uncertain:
//! `track.cut_run_sigma_alpha_deg`), and the surface points it hit are dots.

use super::{Color, Layer, LayerKind, Shape};
use crate::detect::LineObservation;
use crate::geom::Pose2;
use crate::pipeline::{Fate, ObservationOutcome};

/// The colour of an observation's fate (`None`: the run shown is not this
/// frame's, as while a rerun is under way).
pub fn fate_color(fate: Option<Fate>) -> Color {
    match fate {
        Some(Fate::Joined(_)) => Color::OBS_JOINED,
        Some(Fate::Started(_)) => Color::OBS_STARTED,
        Some(Fate::SeenThrough(_)) => Color::OBS_SEEN_THROUGH,
        Some(Fate::Waiting | Fate::NoPose) | None => Color::OBS_UNKNOWN,
    }
}

/// The layer for `observations` (laser frame) of a frame whose laser stood
/// at `laser`, with the run's `outcomes` of that frame: paired one to one
/// when they match (the run made them from the same frame in the same order).
pub fn build(
    observations: &[LineObservation],
    outcomes: &[ObservationOutcome],
    laser: Pose2,
) -> Layer {
    let matched = outcomes.len() == observations.len()
        && outcomes
            .iter()
            .zip(observations)
            .all(|(a, o)| a.evidence == o.evidence);
    let (mut whole, mut whole_colors) = (Vec::new(), Vec::new());
    let (mut cut, mut cut_colors) = (Vec::new(), Vec::new());
    let (mut hits, mut hit_colors) = (Vec::new(), Vec::new());
    for (k, o) in observations.iter().enumerate() {
        let fate = matched.then(|| outcomes[k].fate);
        let color = fate_color(fate);
        let ends = o.ends.map(|p| laser.transform_point(p));
        if o.cut_run {
            cut.push(ends);
            cut_colors.push(color);
        } else {
            whole.push(ends);
            whole_colors.push(color);
        }
        for p in o.head_on.iter().flatten() {
            hits.push(laser.transform_point(*p));
            hit_colors.push(color);
        }
    }
    Layer {
        kind: LayerKind::Observations,
        shapes: vec![
            Shape::Segments {
                segments: whole,
                colors: whole_colors,
                width_px: 5.0,
            },
            Shape::Segments {
                segments: cut,
                colors: cut_colors,
                width_px: 2.0,
            },
            Shape::Points {
                positions: hits,
                colors: hit_colors,
                radius_px: 3.5,
            },
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::detect::{Evidence, Line2};

    fn observation(x: f64, evidence: Evidence, cut_run: bool) -> LineObservation {
        let line = Line2::through([x, 0.0], [1.0, 0.0]);
        let mut o = LineObservation::new(
            &line,
            [[x, -0.5], [x, 0.5]],
            [[1e-4, 0.0], [0.0, 1e-4]],
            evidence,
        );
        if evidence == Evidence::HeadOn {
            o = o.hit_at([[x, -0.1], [x, 0.1]]);
        }
        o.cut_run = cut_run;
        o
    }

    fn outcome(evidence: Evidence, fate: Fate) -> ObservationOutcome {
        ObservationOutcome {
            frame: 0,
            evidence,
            cut_run: false,
            fate,
        }
    }

    #[test]
    fn observations_are_placed_in_the_map_and_coloured_by_their_fate() {
        // A gap at x = 2 that updated track 4, and a cut head-on run at x = 3
        // that started track 5, seen by a laser at (1, 1) turned 90 deg: in
        // the map, x = 2 (laser frame) is y = 3, from x = 1.5 to 0.5.
        let obs = [
            observation(2.0, Evidence::Gap, false),
            observation(3.0, Evidence::HeadOn, true),
        ];
        let fates = [
            outcome(Evidence::Gap, Fate::Joined(4)),
            outcome(Evidence::HeadOn, Fate::Started(5)),
        ];
        let laser = Pose2::new(1.0, 1.0, std::f64::consts::FRAC_PI_2);
        let layer = build(&obs, &fates, laser);
        assert_eq!(layer.kind, LayerKind::Observations);
        let close = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]) < 1e-12;
        let Shape::Segments {
            segments,
            colors,
            width_px,
        } = &layer.shapes[0]
        else {
            panic!("{:?}", layer.shapes[0]);
        };
        assert_eq!(colors, &[Color::OBS_JOINED]);
        assert!(close(segments[0][0], [1.5, 3.0]) && close(segments[0][1], [0.5, 3.0]));
        let Shape::Segments {
            segments: cut,
            colors: cut_colors,
            width_px: thin,
        } = &layer.shapes[1]
        else {
            panic!("{:?}", layer.shapes[1]);
        };
        assert!(thin < width_px, "a cut run is drawn thinner");
        assert_eq!(cut_colors, &[Color::OBS_STARTED]);
        assert!(close(cut[0][0], [1.5, 4.0]) && close(cut[0][1], [0.5, 4.0]));
        // The run's hits, (3, -0.1) and (3, 0.1) in the laser's frame.
        let Shape::Points { positions, .. } = &layer.shapes[2] else {
            panic!("{:?}", layer.shapes[2]);
        };
        assert!(close(positions[0], [1.1, 4.0]) && close(positions[1], [0.9, 4.0]));
        // A run that gave other observations (another frame's, or older
        // parameters'): no fate is told.
        for other in [&fates[..1], &[fates[1], fates[0]][..]] {
            let layer = build(&obs, other, laser);
            let Shape::Segments { colors, .. } = &layer.shapes[0] else {
                panic!()
            };
            assert_eq!(colors, &[Color::OBS_UNKNOWN]);
        }
        // Seen through a confirmed mirror: left out.
        let seen = [outcome(Evidence::Gap, Fate::SeenThrough(1))];
        let layer = build(&obs[..1], &seen, laser);
        let Shape::Segments { colors, .. } = &layer.shapes[0] else {
            panic!()
        };
        assert_eq!(colors, &[Color::OBS_SEEN_THROUGH]);
    }
}
