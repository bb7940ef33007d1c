//! The plots of an iteration: a quantity against the feature of the named
//! effect (return rate against incidence for grazing dropout, range residual
//! against range for a bias, ...), for the held-out frames before and after.

use super::replayed::ReplayedFrame;
use super::report::Curve;
use super::score::predictions;
use crate::record::Material;
use crate::sim::{Effect, Prediction, SensorModel};

/// The feature an effect acts on: its name, unit, bin width and range, and
/// its value for beam `k` of a frame (`None` when the beam has no such value).
struct Feature {
    name: &'static str,
    unit: &'static str,
    bin: f64,
    max: f64,
    value: fn(&ReplayedFrame, usize) -> Option<f64>,
}

fn incidence(f: &ReplayedFrame, k: usize) -> Option<f64> {
    let t = &f.traces[k];
    t.returned().then(|| t.last_incidence().to_degrees())
}
fn range(f: &ReplayedFrame, k: usize) -> Option<f64> {
    let t = &f.traces[k];
    t.returned().then_some(t.path)
}
fn dark_range(f: &ReplayedFrame, k: usize) -> Option<f64> {
    let t = &f.traces[k];
    (t.returned() && t.last.is_some_and(|h| h.material == Material::Dark)).then_some(t.path)
}
fn beam_angle(f: &ReplayedFrame, k: usize) -> Option<f64> {
    Some(f.beam_angles[k].to_degrees() + 180.0)
}
fn turn_rate(f: &ReplayedFrame, _k: usize) -> Option<f64> {
    Some(f.turn_rate.abs().to_degrees())
}
fn depth_step(f: &ReplayedFrame, k: usize) -> Option<f64> {
    let t = &f.traces[k];
    if !t.returned() {
        return None;
    }
    [k.checked_sub(1), Some(k + 1)]
        .into_iter()
        .flatten()
        .filter_map(|j| f.traces.get(j))
        .filter(|o| o.returned())
        .map(|o| t.path - o.path)
        .fold(None, |m: Option<f64>, d| Some(m.map_or(d, |m| m.max(d))))
        .map(|d| d.max(0.0))
}

fn feature_of(effect: &Effect) -> Feature {
    let f = |name, unit, bin, max, value| Feature {
        name,
        unit,
        bin,
        max,
        value,
    };
    match effect {
        Effect::GrazingDropout(_) => f("incidence", "deg", 5.0, 90.0, incidence),
        Effect::LowReflectivityDropout(_) => {
            f("range on dark surfaces", "m", 0.5, 12.0, dark_range)
        }
        Effect::MountYaw(_) | Effect::MountOffset(_) => f(
            "bearing from straight behind the laser",
            "deg",
            15.0,
            360.0,
            beam_angle,
        ),
        Effect::MotionDistortion(_) | Effect::Latency(_) => {
            f("turn rate", "deg/s", 5.0, 90.0, turn_rate)
        }
        Effect::MixedPixels(_) => f("step to the nearer neighbour", "m", 0.1, 3.0, depth_step),
        _ => f("range", "m", 1.0, 12.0, range),
    }
}

/// Bins `(x, y)` pairs; the mean of `y` per bin (NaN for an empty bin).
fn binned(feature: &Feature, values: impl Iterator<Item = (f64, f64)>) -> Vec<f64> {
    let n = (feature.max / feature.bin).ceil() as usize;
    let mut sum = vec![0.0; n];
    let mut count = vec![0usize; n];
    for (x, y) in values {
        if x.is_finite() && x >= 0.0 && y.is_finite() {
            let b = ((x / feature.bin) as usize).min(n - 1);
            sum[b] += y;
            count[b] += 1;
        }
    }
    sum.iter()
        .zip(&count)
        .map(|(s, &c)| if c > 0 { s / c as f64 } else { f64::NAN })
        .collect()
}

fn per_beam(
    frames: &[ReplayedFrame],
    feature: &Feature,
    y: impl Fn(&ReplayedFrame, usize, usize) -> Option<f64>,
) -> std::vec::IntoIter<(f64, f64)> {
    let mut out = Vec::new();
    for (fi, f) in frames.iter().enumerate() {
        for k in 0..f.traces.len() {
            if let (Some(x), Some(v)) = ((feature.value)(f, k), y(f, fi, k)) {
                out.push((x, v));
            }
        }
    }
    out.into_iter()
}

/// A model, held-out frames traced under it, and their per-beam excess surprise.
pub type Side<'a> = (&'a SensorModel, &'a [ReplayedFrame], &'a [Vec<f64>]);

/// The curves of `effect`, added to the model of `before` to make the model
/// of `after` (the same held-out frames in the same order, each traced under
/// its model, with their per-beam excess surprise).
pub fn curves(effect: &Effect, before: Side<'_>, after: Side<'_>) -> Vec<Curve> {
    let feature = feature_of(effect);
    let preds = |m: &SensorModel, fs: &[ReplayedFrame]| -> Vec<Vec<Prediction>> {
        fs.iter().map(|f| predictions(m, f)).collect()
    };
    let (frames_before, frames_after) = (before.1, after.1);
    let (pb, pa) = (preds(before.0, frames_before), preds(after.0, frames_after));
    let (eb, ea) = (before.2, after.2);
    let n = (feature.max / feature.bin).ceil() as usize;
    let x: Vec<f64> = (0..n).map(|b| (b as f64 + 0.5) * feature.bin).collect();
    let x_label = format!("{} ({})", feature.name, feature.unit);
    let mut out = vec![Curve {
        title: format!("excess surprise against {}", feature.name),
        x_label: x_label.clone(),
        y_label: "excess surprise (nats per beam)".into(),
        x: x.clone(),
        measured: Vec::new(),
        before: binned(
            &feature,
            per_beam(frames_before, &feature, |_, fi, k| Some(eb[fi][k])),
        ),
        after: binned(
            &feature,
            per_beam(frames_after, &feature, |_, fi, k| Some(ea[fi][k])),
        ),
    }];
    let dropout = matches!(
        effect,
        Effect::GrazingDropout(_) | Effect::RandomDropout(_) | Effect::LowReflectivityDropout(_)
    );
    if dropout {
        let rate = |ps: &[Vec<Prediction>], fi: usize, k: usize, f: &ReplayedFrame| {
            let p = &ps[fi][k];
            p.p_return * (1.0 - p.p_out_of_limits(f.limits))
        };
        out.push(Curve {
            title: format!("return rate against {}", feature.name),
            x_label,
            y_label: "beams returned (fraction)".into(),
            x,
            measured: binned(
                &feature,
                per_beam(frames_before, &feature, |f, _, k| {
                    Some(if f.measured[k].range.is_some() {
                        1.0
                    } else {
                        0.0
                    })
                }),
            ),
            before: binned(
                &feature,
                per_beam(frames_before, &feature, |f, fi, k| {
                    Some(rate(&pb, fi, k, f))
                }),
            ),
            after: binned(
                &feature,
                per_beam(frames_after, &feature, |f, fi, k| Some(rate(&pa, fi, k, f))),
            ),
        });
    } else {
        // Range residual where both return (a stray mismatch of surfaces left out).
        let residual = |ps: &[Vec<Prediction>], f: &ReplayedFrame, fi: usize, k: usize| {
            let r = f.measured[k].range?;
            let d = r - ps[fi][k].range;
            (f.traces[k].returned() && d.abs() < 0.5).then_some(d)
        };
        out.push(Curve {
            title: format!("range residual against {}", feature.name),
            x_label,
            y_label: "measured - predicted range (m)".into(),
            x,
            measured: Vec::new(),
            before: binned(
                &feature,
                per_beam(frames_before, &feature, |f, fi, k| residual(&pb, f, fi, k)),
            ),
            after: binned(
                &feature,
                per_beam(frames_after, &feature, |f, fi, k| residual(&pa, f, fi, k)),
            ),
        });
    }
    out
}
