//! Why Zhu et al.'s detector found, or did not find, a mirror on one frame:
//! a line per detection point (Sec. IV: the run of beams above the
//! intensity threshold, its symmetric pairs, its reflection points and their
//! cluster), or why there was none, for the viewer's side panel.

use super::FrameData;

/// The lines that explain Zhu's detections on `data` with the intensity
/// threshold `threshold` (Eq. 1); `has_intensities` is whether the recording
/// has intensities at all.
pub fn zhu_story(data: &FrameData, threshold: f32, has_intensities: bool) -> Vec<String> {
    if !has_intensities {
        return vec!["the recording has no intensities: Zhu's detector needs them".into()];
    }
    if data.zhu.is_empty() {
        let brightest = data
            .beams
            .iter()
            .filter_map(|b| b.intensity.map(|v| (v, b.index)))
            .max_by(|a, b| a.0.total_cmp(&b.0));
        return vec![match brightest {
            None => "no returns on this frame".into(),
            Some((v, i)) => format!(
                "no beam above the intensity threshold {threshold:.0} \
                 (the brightest: {v:.0} at beam {i})"
            ),
        }];
    }
    (0..data.zhu.len())
        .map(|k| detection_story(data, k, threshold))
        .collect()
}

/// The line of [`zhu_story`] for `data`'s detection point `k` (of
/// `data.zhu`): its run, pairs, reflection points, cluster and segment, or
/// why it gave none.
pub fn detection_story(data: &FrameData, k: usize, threshold: f32) -> String {
    let Some(d) = data.zhu.get(k) else {
        return format!("no detection point {k} on this frame");
    };
    let p = d.detection.point;
    let (first, last) = d.detection.run;
    let in_cluster = d.intersections.iter().filter(|(_, c)| *c).count();
    let found = format!(
        "beam {} (beams {first}-{last} above {threshold:.0}), {:.2} m: {} symmetric pairs, \
         {} reflection points, {in_cluster} in its cluster",
        d.detection.beam,
        p[0].hypot(p[1]),
        d.pairs.len(),
        d.intersections.len(),
    );
    let verdict = match d.segment {
        Some([a, b]) => format!("segment {:.2} m", (b[0] - a[0]).hypot(b[1] - a[1])),
        None if d.pairs.is_empty() => "no segment: nothing seen behind its line \
             (glass, or a mirror whose reflection is out of range); \
             the fused detector takes it as a head-on return"
            .into(),
        None => "no segment: no reflection point within reach of the detection point \
             (d_limit, or d_limit_beams beam spacings)"
            .into(),
    };
    let edge = if data.zhu_near_sweep_edge.get(k) == Some(&true) {
        "; its run reaches the sweep's edge, so the fused tracker leaves it out"
    } else {
        ""
    };
    format!("{found}: {verdict}{edge}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::story_scene::mirror_room;
    use crate::pipeline::{Params, Pipeline};
    use crate::record::Recording;
    use std::sync::Arc;

    /// Frame 0 of `rec` as the viewer shows it with the default parameters.
    fn shown(rec: Recording) -> FrameData {
        let p = Pipeline::with_params(Arc::new(rec), Params::default());
        (*p.frame(0).expect("frame 0")).clone()
    }

    /// The hand-worked mirror room with its intensities changed by `change`.
    fn room_with(change: impl Fn(&mut Vec<f32>)) -> FrameData {
        let mut rec = mirror_room(&[None]);
        change(&mut rec.frames[0].scan.intensities);
        shown(rec)
    }

    #[test]
    fn the_mirror_rooms_segment_is_the_mirror() {
        let lines = zhu_story(&room_with(|_| {}), 250.0, true);
        assert_eq!(lines.len(), 1, "{lines:?}");
        // Beams 357-363 are within 1.5 deg of the normal; the mirror is 2 m away.
        assert!(
            lines[0].starts_with("beam 360 (beams 357-363 above 250), 2.00 m: "),
            "{}",
            lines[0]
        );
        // The mirror is 1 m long; its outermost beams meet it within 1.75 cm of its ends.
        let len: f64 = lines[0]
            .rsplit_once("segment ")
            .and_then(|(_, l)| l.strip_suffix(" m"))
            .and_then(|l| l.parse().ok())
            .unwrap_or_else(|| panic!("no segment length in {}", lines[0]));
        assert!((0.96..=1.0).contains(&len), "{len}");
    }

    #[test]
    fn no_bright_beam_names_the_brightest() {
        let lines = zhu_story(
            &room_with(|v| {
                v.iter_mut().for_each(|i| *i = 100.0);
                v[40] = 249.0;
                v[41] = 212.0;
            }),
            250.0,
            true,
        );
        assert_eq!(
            lines,
            ["no beam above the intensity threshold 250 (the brightest: 249 at beam 40)"]
        );
    }

    #[test]
    fn a_head_on_run_with_nothing_behind_it_says_so() {
        // The room's wall is plain where the laser meets it square: beams
        // 179-181 (pointing down at the wall y = -3) saturate.
        let lines = zhu_story(
            &room_with(|v| {
                v.iter_mut().for_each(|i| *i = 100.0);
                v[179..=181].iter_mut().for_each(|i| *i = 255.0);
            }),
            250.0,
            true,
        );
        assert_eq!(lines.len(), 1);
        assert!(
            lines[0].starts_with("beam 180 (beams 179-181 above 250), 3.00 m: 0 symmetric pairs"),
            "{}",
            lines[0]
        );
        assert!(lines[0].contains("no segment: nothing seen behind its line"));
        assert!(
            !lines[0].contains("sweep's edge"),
            "a full turn has no edge"
        );
    }

    #[test]
    fn no_intensities_says_the_detector_needs_them() {
        // Asked of the pipeline, as the side panel asks it: the room's scans
        // without their intensities.
        let mut rec = mirror_room(&[None]);
        rec.frames[0].scan.intensities.clear();
        let p = Pipeline::with_params(Arc::new(rec), Params::default());
        let frame = p.frame(0).expect("frame 0");
        let lines = zhu_story(&frame, 250.0, p.has_intensities());
        assert_eq!(
            lines,
            ["the recording has no intensities: Zhu's detector needs them"]
        );
    }
}
