//! Deskewing (`[laser] deskew`) against the simulator: the lab driven with a
//! laser that sweeps while the robot moves (`motion_distortion`: beam i from
//! the pose at `stamp + i * time_increment`), deskewed, is the lab the same
//! laser sees when it measures every beam at the stamp. The simulator traces
//! both, the same seed and no range noise, so beam for beam they differ only
//! by what the deskewing gets wrong.

mod common;

use mirrorscope::record::Recording;
use mirrorscope::sim::{Effect, SensorModel};

/// The default model with no range noise, and `extra` after it.
fn noiseless(extra: Option<Effect>) -> SensorModel {
    let mut model = SensorModel::default();
    model
        .effects
        .retain(|e| !matches!(e, Effect::RangeNoise(_)));
    model.effects.extend(extra);
    model
}

/// The share of beams both recordings return on whose ranges agree within
/// `metres`, over every frame.
fn agreeing(a: &Recording, b: &Recording, metres: f32) -> f64 {
    let (mut both, mut close) = (0usize, 0usize);
    for i in 0..a.len() {
        let (sa, sb) = (a.scan(i), b.scan(i));
        for k in 0..sa.len() {
            if sa.is_return(k) && sb.is_return(k) {
                both += 1;
                close += usize::from((sa.ranges[k] - sb.ranges[k]).abs() <= metres);
            }
        }
    }
    close as f64 / both as f64
}

#[test]
fn a_sweep_measured_while_moving_deskews_to_the_sweep_measured_at_once() {
    let at_once = common::simulated("lab", &noiseless(None), 3);
    let mut sweeping = common::simulated(
        "lab",
        &noiseless(Some(Effect::MotionDistortion(Default::default()))),
        3,
    );
    assert_eq!(at_once.len(), sweeping.len());
    // Seen: 53.7% within 1 cm placed by the stamp, 97.1% deskewed. The rest
    // lie at depth edges, which neither sweep pins down to less than a beam,
    // and in the turns, where the recording's poses (one a sweep) cut the
    // corner the robot drove.
    let raw = agreeing(&sweeping, &at_once, 0.01);
    sweeping.laser_calibration.deskew = true;
    let deskewed = agreeing(&sweeping, &at_once, 0.01);
    eprintln!(
        "within 1 cm: {:.1}% placed by the stamp, {:.1}% deskewed",
        100.0 * raw,
        100.0 * deskewed
    );
    assert!(raw < 0.6, "{raw}");
    assert!(deskewed > 0.95, "{deskewed}");
    // Which beams return agrees too: a deskewed sweep keeps its returns.
    let returns = |r: &Recording| -> usize {
        (0..r.len())
            .map(|i| {
                let s = r.scan(i);
                (0..s.len()).filter(|&k| s.is_return(k)).count()
            })
            .sum()
    };
    let (a, b) = (returns(&at_once), returns(&sweeping));
    assert!(a.abs_diff(b) * 1000 < a, "{a} against {b} returns");
}
