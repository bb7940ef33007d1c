//! Sonar against a tracked line: sound does not pass glass nor reflect
//! away the way light does off a mirror at an angle, so a sonar whose axis
//! meets the line answers from it (an echo) when the line is a surface, and
//! from beyond it when the line is an opening (a doorway a gap was taken for).

use crate::detect::Line2;
use crate::geom::{Point2, Pose2};

/// What one reading says about a line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SonarVerdict {
    /// The echo came from the line: a surface is there.
    Echo,
    /// The sound went past the line: nothing solid there.
    Through,
}

/// How far from the line an echo may come and still be the line's, metres.
const ECHO_TOLERANCE_M: f64 = 0.15;
/// How far beyond the line an answer must come to say "through", metres.
const THROUGH_MARGIN_M: f64 = 0.3;

/// The verdict of a reading of `range` from the sonar at `sonar` (map frame,
/// its axis along its heading) on the segment `ends` (map frame), when the
/// axis meets the segment; `None` when it does not, or when the reading is not
/// a valid range (no echo at all says nothing: the cone may have missed).
pub fn sonar_verdict(sonar: &Pose2, range: f64, ends: [Point2; 2]) -> Option<SonarVerdict> {
    if !range.is_finite() || range <= 0.0 {
        return None;
    }
    let o = [sonar.x, sonar.y];
    let dir = [sonar.yaw.cos(), sonar.yaw.sin()];
    let line = Line2::through_points(ends[0], ends[1])?;
    let nd = line.normal[0] * dir[0] + line.normal[1] * dir[1];
    if nd.abs() < 1e-6 {
        return None;
    }
    let t = -line.distance(o) / nd;
    if t <= 0.0 {
        return None;
    }
    let at = [o[0] + t * dir[0], o[1] + t * dir[1]];
    let (a, b, s) = (line.along(ends[0]), line.along(ends[1]), line.along(at));
    if s < a.min(b) || s > a.max(b) {
        return None;
    }
    if (range - t).abs() <= ECHO_TOLERANCE_M {
        Some(SonarVerdict::Echo)
    } else if range > t + THROUGH_MARGIN_M {
        Some(SonarVerdict::Through)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn echoes_from_the_line_and_answers_from_beyond_by_hand() {
        // A sonar at the origin looking along +x; the segment x = 2 from y -1 to 1.
        let s = Pose2::new(0.0, 0.0, 0.0);
        let ends = [[2.0, -1.0], [2.0, 1.0]];
        assert_eq!(sonar_verdict(&s, 2.05, ends), Some(SonarVerdict::Echo));
        assert_eq!(sonar_verdict(&s, 3.0, ends), Some(SonarVerdict::Through));
        // Nearer than the line (something in front): no verdict; nor without an echo.
        assert_eq!(sonar_verdict(&s, 1.0, ends), None);
        assert_eq!(sonar_verdict(&s, f64::INFINITY, ends), None);
        // Looking past the segment's end, or away from it: no verdict.
        let turned = Pose2::new(0.0, 0.0, 1.0);
        assert_eq!(sonar_verdict(&turned, 2.0, ends), None);
        let back = Pose2::new(0.0, 0.0, std::f64::consts::PI);
        assert_eq!(sonar_verdict(&back, 2.0, ends), None);
        // At 30 deg the axis meets x = 2 at y = 1.155, past the end; at 20 deg at 0.728, 2.128 m away.
        let s20 = Pose2::new(0.0, 0.0, 20f64.to_radians());
        assert_eq!(sonar_verdict(&s20, 2.128, ends), Some(SonarVerdict::Echo));
    }
}
