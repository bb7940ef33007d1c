//! Colours shared by every layer and the legend, so a material or an
//! intensity looks the same everywhere.

use crate::record::Material;

/// sRGB colour with alpha, unmultiplied.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Color(pub [u8; 4]);

impl Color {
    /// An opaque colour.
    pub const fn rgb(r: u8, g: u8, b: u8) -> Color {
        Color([r, g, b, 255])
    }

    /// This colour with alpha `a`.
    pub const fn with_alpha(self, a: u8) -> Color {
        let [r, g, b, _] = self.0;
        Color([r, g, b, a])
    }

    /// Scan points when the scan has no intensities.
    pub const SCAN_PLAIN: Color = Color::rgb(255, 140, 40);
    /// The trajectory so far.
    pub const TRAJECTORY: Color = Color::rgb(90, 170, 255);
    /// The robot body.
    pub const ROBOT: Color = Color::rgb(240, 240, 240);
    /// The robot outline and heading.
    pub const ROBOT_OUTLINE: Color = Color::rgb(20, 20, 20);
    /// Simulated scan points.
    pub const SIMULATED: Color = Color::rgb(255, 70, 70);
    /// The scan as the file holds it, under a calibrated one: grey.
    pub const SCAN_RECORDED: Color = Color([175, 175, 175, 200]);
    /// Model gap: a measured return the model does not expect.
    pub const GAP_ONLY_MEASURED: Color = Color::rgb(255, 220, 0);
    /// Model gap: a return the model expects and the laser did not give.
    pub const GAP_ONLY_MODEL: Color = Color::rgb(200, 90, 255);
    /// Model gap: a range more than 3 sigma from the model's.
    pub const GAP_RANGE_OFF: Color = Color::rgb(255, 120, 30);
    /// The band under a true mirror segment.
    pub const TRUE_MIRROR: Color = Color([255, 60, 200, 90]);
    /// Zhu: a beam above the intensity threshold (the detection point).
    pub const ZHU_BEAM: Color = Color::rgb(255, 235, 0);
    /// Zhu: a candidate mirror line.
    pub const ZHU_LINE: Color = Color([255, 230, 120, 170]);
    /// Zhu: a symmetric pair, joined.
    pub const ZHU_PAIR: Color = Color([120, 200, 255, 70]);
    /// Zhu: a reflection point in the mirror's cluster.
    pub const ZHU_IN_CLUSTER: Color = Color::rgb(80, 255, 120);
    /// Zhu: a reflection point outside it.
    pub const ZHU_OUT_OF_CLUSTER: Color = Color::rgb(255, 130, 60);
    /// Zhu: the per-frame mirror segment.
    pub const ZHU_SEGMENT: Color = Color::rgb(40, 220, 40);
    /// A Zhu segment whose run the sweep's edge may have cut (the fused tracker leaves it out).
    pub const ZHU_SEGMENT_AT_EDGE: Color = Color::rgb(50, 120, 50);
    /// A free cell of an occupancy grid.
    pub const CELL_FREE: Color = Color([70, 74, 84, 210]);
    /// An occupied cell.
    pub const CELL_OCCUPIED: Color = Color([235, 235, 225, 255]);
    /// A cell seen but neither free nor occupied.
    pub const CELL_UNSURE: Color = Color([130, 130, 140, 150]);
    /// Difference: occupied before correction, not after (a phantom cleared).
    pub const CELL_CLEARED: Color = Color([255, 70, 70, 230]);
    /// Difference: occupied after correction, not before (a mirror or pane marked).
    pub const CELL_ADDED: Color = Color([70, 230, 110, 230]);
    /// Difference: occupied both before and after.
    pub const CELL_KEPT: Color = Color([160, 160, 160, 140]);
    /// A corrected scan's returns.
    pub const SCAN_CORRECTED: Color = Color::rgb(80, 200, 255);
    /// Yang & Wang: a gap (or its restored points) verified as a mirror.
    pub const YW_VERIFIED: Color = Color::rgb(0, 200, 255);
    /// Yang & Wang: a gap rejected by the likelihood test.
    pub const YW_REJECTED: Color = Color::rgb(230, 60, 60);
    /// A confirmed mirror of the mirror map.
    pub const MIRROR_MAP: Color = Color::rgb(255, 255, 255);
    /// A confirmed window (fused detector).
    pub const WINDOW_MAP: Color = Color::rgb(120, 255, 255);
    /// A tracker observation that updated a track.
    pub const OBS_JOINED: Color = Color::rgb(255, 170, 60);
    /// A tracker observation that started a track.
    pub const OBS_STARTED: Color = Color::rgb(255, 240, 160);
    /// A tracker observation left out: seen through a confirmed mirror.
    pub const OBS_SEEN_THROUGH: Color = Color::rgb(240, 70, 110);
    /// A tracker observation whose fate the run shown does not tell.
    pub const OBS_UNKNOWN: Color = Color([150, 150, 150, 180]);
    /// A beam whose return beyond a tracked line reflects onto a real surface (a mirror's phantom).
    pub const VOTE_REFLECTED: Color = Color::rgb(255, 90, 230);
    /// A beam whose return beyond a tracked line is a real surface seen through it.
    pub const VOTE_PASSED: Color = Color::rgb(110, 230, 255);
    /// A beam returned at a slant from a tracked line's surface (opaque).
    pub const VOTE_OPAQUE: Color = Color::rgb(215, 160, 90);
    /// A beam lost through a tracked line at a slant (no return).
    pub const VOTE_LOST: Color = Color::rgb(175, 175, 255);
    /// A sonar reading that met no tracked line.
    pub const SONAR: Color = Color([210, 200, 140, 160]);
    /// A sonar reading that echoed from a tracked line (a surface is there).
    pub const SONAR_ECHO: Color = Color::rgb(120, 255, 160);
    /// A sonar reading answered from beyond a tracked line (an opening).
    pub const SONAR_THROUGH: Color = Color::rgb(255, 120, 60);
    /// A sonar that heard no echo within its max range (drawn in outline).
    pub const SONAR_SILENT: Color = Color([130, 150, 200, 150]);
    /// Where two mirrors' lines meet in a corner.
    pub const CORNER: Color = Color::rgb(255, 255, 0);
    /// A tracked line confirmed by this frame (the `tracks` layer).
    pub const TRACK_CONFIRMED: Color = Color::rgb(255, 210, 110);
    /// A tracked line still tentative at this frame.
    pub const TRACK_TENTATIVE: Color = Color([175, 160, 215, 190]);
    /// A piece of a line cut off after the last frame by head-on hits seen through it.
    pub const EOR_SIGHTLINE_CUT: Color = Color::rgb(255, 160, 40);
    /// A line dropped after the last frame as a phantom's (seen through a mirror).
    pub const EOR_DROPPED: Color = Color::rgb(190, 50, 50);
    /// A piece of a mirror cut off after the last frame where another mirror crosses it.
    pub const EOR_CROSS_CUT: Color = Color::rgb(255, 80, 80);
    /// A tracked extent this frame's beams cast no vote on.
    pub const VOTE_NONE: Color = Color([200, 200, 200, 120]);
    /// The line selected (clicked on the map or named in the tracks table):
    /// egui's own selection colour, over everything.
    pub const SELECTED: Color = Color::rgb(192, 222, 255);
    /// Minor grid lines.
    pub const GRID_MINOR: Color = Color([128, 128, 128, 40]);
    /// Major grid lines.
    pub const GRID_MAJOR: Color = Color([128, 128, 128, 90]);
}

/// The material palette (same in the view and in the legend).
pub fn material_color(m: Material) -> Color {
    match m {
        Material::Wall => Color::rgb(150, 150, 150),
        Material::Dark => Color::rgb(110, 80, 60),
        Material::Metal => Color::rgb(120, 150, 190),
        Material::Mirror => Color::rgb(255, 60, 200),
        Material::Glass => Color::rgb(60, 220, 220),
    }
}

/// Intensity on the 8-bit scale (0-255) through the viridis map; values
/// outside the scale are clamped.
pub fn intensity_color(intensity: f32) -> Color {
    let t = if intensity.is_finite() {
        (intensity / 255.0).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let c = colorous::VIRIDIS.eval_continuous(t as f64);
    Color::rgb(c.r, c.g, c.b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn intensity_scale_ends() {
        // viridis starts dark purple and ends yellow.
        let lo = intensity_color(0.0).0;
        let hi = intensity_color(255.0).0;
        assert!(lo[2] > lo[1] && lo[0] < 100, "{lo:?}");
        assert!(hi[0] > 200 && hi[1] > 200 && hi[2] < 100, "{hi:?}");
        assert_eq!(intensity_color(1000.0), intensity_color(255.0));
        assert_eq!(intensity_color(f32::NAN), intensity_color(0.0));
    }
}
