//! A sensor model: an ordered list of named effects from the catalog
//! (../shared/spec/sensor-model.md), read from and written to TOML.

use serde::{Deserialize, Serialize};

use super::beam_trace::{BeamTrace, Physics};
use super::effects::*;
use super::prediction::Prediction;
use crate::geom::Pose2;

/// One effect with its parameters; the TOML key `name` says which.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "name", rename_all = "snake_case")]
pub enum Effect {
    /// Specular bounce on mirrors.
    MirrorReflection(MirrorReflection),
    /// Near-normal returns of mirrors and glass.
    NormalIncidenceReturn(NormalIncidenceReturn),
    /// Transparent panes.
    GlassTransmission(GlassTransmission),
    /// Gaussian range noise.
    RangeNoise(RangeNoise),
    /// Intensity of diffuse returns.
    IntensityFalloff(IntensityFalloff),
    /// Loss of grazing returns.
    GrazingDropout(GrazingDropout),
    /// A turned laser mount.
    MountYaw(MountYaw),
    /// A laser displaced from its mount.
    MountOffset(MountOffset),
    /// A scan stamped after it was measured.
    Latency(Latency),
    /// Constant range offset.
    RangeBias(RangeBias),
    /// Proportional range error.
    RangeScale(RangeScale),
    /// Each beam from the pose at its own time.
    MotionDistortion(MotionDistortion),
    /// Mixed returns at depth edges.
    MixedPixels(MixedPixels),
    /// Random losses.
    RandomDropout(RandomDropout),
    /// Dark surfaces out of reach.
    LowReflectivityDropout(LowReflectivityDropout),
}

impl Effect {
    /// The catalog name.
    pub fn name(&self) -> &'static str {
        match self {
            Effect::MirrorReflection(_) => "mirror_reflection",
            Effect::NormalIncidenceReturn(_) => "normal_incidence_return",
            Effect::GlassTransmission(_) => "glass_transmission",
            Effect::RangeNoise(_) => "range_noise",
            Effect::IntensityFalloff(_) => "intensity_falloff",
            Effect::GrazingDropout(_) => "grazing_dropout",
            Effect::MountYaw(_) => "mount_yaw",
            Effect::MountOffset(_) => "mount_offset",
            Effect::Latency(_) => "latency",
            Effect::RangeBias(_) => "range_bias",
            Effect::RangeScale(_) => "range_scale",
            Effect::MotionDistortion(_) => "motion_distortion",
            Effect::MixedPixels(_) => "mixed_pixels",
            Effect::RandomDropout(_) => "random_dropout",
            Effect::LowReflectivityDropout(_) => "low_reflectivity_dropout",
        }
    }

    /// The effects the default model lacks, each with its default parameters
    /// (the candidates the model-gap workflow names from).
    pub fn candidates() -> Vec<Effect> {
        vec![
            Effect::GrazingDropout(GrazingDropout::default()),
            Effect::MountYaw(MountYaw::default()),
            Effect::MountOffset(MountOffset::default()),
            Effect::Latency(Latency::default()),
            Effect::RangeBias(RangeBias::default()),
            Effect::RangeScale(RangeScale::default()),
            Effect::MotionDistortion(MotionDistortion::default()),
            Effect::MixedPixels(MixedPixels::default()),
            Effect::RandomDropout(RandomDropout::default()),
            Effect::LowReflectivityDropout(LowReflectivityDropout::default()),
        ]
    }

    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), String> {
        match self {
            Effect::MirrorReflection(e) => e.validate(),
            Effect::NormalIncidenceReturn(e) => e.validate(),
            Effect::GlassTransmission(e) => e.validate(),
            Effect::RangeNoise(e) => e.validate(),
            Effect::IntensityFalloff(e) => e.validate(),
            Effect::GrazingDropout(e) => e.validate(),
            Effect::MountYaw(e) => e.validate(),
            Effect::MountOffset(e) => e.validate(),
            Effect::Latency(e) => e.validate(),
            Effect::RangeBias(e) => e.validate(),
            Effect::RangeScale(e) => e.validate(),
            Effect::MotionDistortion(e) => e.validate(),
            Effect::MixedPixels(e) => e.validate(),
            Effect::RandomDropout(e) => e.validate(),
            Effect::LowReflectivityDropout(e) => e.validate(),
        }
    }
}

/// The sensor model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorModel {
    /// Effects, applied in order.
    #[serde(default)]
    pub effects: Vec<Effect>,
}

impl Default for SensorModel {
    /// The default model of the spec.
    fn default() -> Self {
        SensorModel {
            effects: vec![
                Effect::MirrorReflection(MirrorReflection::default()),
                Effect::NormalIncidenceReturn(NormalIncidenceReturn::default()),
                Effect::GlassTransmission(GlassTransmission::default()),
                Effect::RangeNoise(RangeNoise::default()),
                Effect::IntensityFalloff(IntensityFalloff::default()),
            ],
        }
    }
}

impl SensorModel {
    /// Parses and validates a model file's text.
    pub fn from_toml_str(text: &str) -> Result<SensorModel, String> {
        let model: SensorModel = toml::from_str(text).map_err(|e| e.to_string())?;
        model.validate()?;
        Ok(model)
    }

    /// The model as TOML.
    pub fn to_toml_string(&self) -> String {
        // Plain structs of numbers always serialize.
        toml::to_string(self).unwrap_or_default()
    }

    /// Checks every effect, and that none appears twice.
    pub fn validate(&self) -> Result<(), String> {
        for (i, e) in self.effects.iter().enumerate() {
            e.validate().map_err(|m| format!("effect {i}: {m}"))?;
            if self.effects[..i].iter().any(|o| o.name() == e.name()) {
                return Err(format!("effect {i}: {} appears twice", e.name()));
            }
        }
        Ok(())
    }

    /// The effect of this name, if the model has it.
    pub fn get(&self, name: &str) -> Option<&Effect> {
        self.effects.iter().find(|e| e.name() == name)
    }

    /// Whether the model has an effect of this name.
    pub fn has(&self, name: &str) -> bool {
        self.get(name).is_some()
    }

    /// The tracer's physics from the specular and transparent effects.
    pub fn physics(&self) -> Physics {
        let mut p = Physics {
            mirrors_reflect: false,
            max_bounces: 0,
            mirror_attenuation: 1.0,
            glass_transmits: false,
            glass_attenuation: 1.0,
            mirror_window: None,
            glass_window: None,
        };
        for e in &self.effects {
            match e {
                Effect::MirrorReflection(m) => {
                    p.mirrors_reflect = true;
                    p.max_bounces = m.max_bounces;
                    p.mirror_attenuation = m.attenuation;
                }
                Effect::GlassTransmission(g) => {
                    p.glass_transmits = true;
                    p.glass_attenuation = g.attenuation;
                }
                Effect::NormalIncidenceReturn(n) => {
                    p.mirror_window = Some(n.mirror_window_deg.to_radians());
                    p.glass_window = Some(n.glass_window_deg.to_radians());
                }
                _ => {}
            }
        }
        p
    }

    /// Extra laser yaw (rad) from `mount_yaw`.
    pub fn mount_yaw(&self) -> f64 {
        self.effects
            .iter()
            .find_map(|e| match e {
                Effect::MountYaw(m) => Some(m.yaw()),
                _ => None,
            })
            .unwrap_or(0.0)
    }

    /// Where the laser sits off its mount, `[x, y]` metres in the mount's
    /// frame, from `mount_offset`.
    pub fn mount_offset(&self) -> [f64; 2] {
        self.effects
            .iter()
            .find_map(|e| match e {
                Effect::MountOffset(m) => Some([m.x_m, m.y_m]),
                _ => None,
            })
            .unwrap_or([0.0, 0.0])
    }

    /// `base_link` -> laser as the model places it, from the `/tf_static`
    /// `mount`: moved by `mount_offset` in the mount's frame, then turned by
    /// `mount_yaw` about its own origin.
    pub fn laser_mount(&self, mount: Pose2) -> Pose2 {
        let [x, y] = self.mount_offset();
        mount.compose(&Pose2::new(x, y, self.mount_yaw()))
    }

    /// How long before its stamp a sweep was measured, nanoseconds (`latency`).
    pub fn latency_ns(&self) -> i64 {
        self.effects
            .iter()
            .find_map(|e| match e {
                Effect::Latency(l) => Some(l.latency_ns()),
                _ => None,
            })
            .unwrap_or(0)
    }

    /// Whether beams are placed by their own time (`motion_distortion`).
    pub fn motion_distortion(&self) -> bool {
        self.has("motion_distortion")
    }

    /// The prediction for every beam of a sweep, in beam order.
    pub fn predict_scan(&self, traces: &[BeamTrace]) -> Vec<Prediction> {
        let mut predictions: Vec<Prediction> = traces.iter().map(Prediction::from_trace).collect();
        for e in &self.effects {
            e.shape(traces, &mut predictions);
        }
        predictions
    }
}

impl Effect {
    /// Shapes the predictions of a sweep's beams (`traces`, in beam order) as
    /// this effect does when it comes next in a model's list; geometry and
    /// physics effects act on the tracing instead and change nothing here.
    pub fn shape(&self, traces: &[BeamTrace], predictions: &mut [Prediction]) {
        match self {
            Effect::MixedPixels(m) => m.predict_scan(traces, predictions),
            _ => {
                for (t, p) in traces.iter().zip(predictions.iter_mut()) {
                    apply_beam_effect(self, t, p);
                }
            }
        }
    }

    /// Whether the effect changes where beams go (tracing), not only what a beam reports.
    pub fn changes_geometry(&self) -> bool {
        matches!(
            self,
            Effect::MountYaw(_)
                | Effect::MountOffset(_)
                | Effect::Latency(_)
                | Effect::MotionDistortion(_)
                | Effect::MirrorReflection(_)
                | Effect::GlassTransmission(_)
                | Effect::NormalIncidenceReturn(_)
        )
    }
}

fn apply_beam_effect(e: &Effect, t: &BeamTrace, p: &mut Prediction) {
    match e {
        Effect::NormalIncidenceReturn(x) => x.predict(t, p),
        Effect::RangeNoise(x) => x.predict(p),
        Effect::IntensityFalloff(x) => x.predict(t, p),
        Effect::GrazingDropout(x) => x.predict(t, p),
        Effect::RangeBias(x) => x.predict(p),
        Effect::RangeScale(x) => x.predict(p),
        Effect::RandomDropout(x) => x.predict(p),
        Effect::LowReflectivityDropout(x) => x.predict(t, p),
        // Geometry and physics effects act before tracing; mixed pixels per sweep.
        Effect::MirrorReflection(_)
        | Effect::GlassTransmission(_)
        | Effect::MountYaw(_)
        | Effect::MountOffset(_)
        | Effect::Latency(_)
        | Effect::MotionDistortion(_)
        | Effect::MixedPixels(_) => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The default model exactly as the spec writes it.
    const SPEC_DEFAULT: &str = r#"
[[effects]]
name = "mirror_reflection"
max_bounces = 4
attenuation = 0.9

[[effects]]
name = "normal_incidence_return"
mirror_window_deg = 1.5
glass_window_deg = 3.0

[[effects]]
name = "glass_transmission"
attenuation = 0.85

[[effects]]
name = "range_noise"
sigma0_m = 0.01
sigma1 = 0.0

[[effects]]
name = "intensity_falloff"
i0 = 230.0
beta_per_m = 0.08
"#;

    #[test]
    fn default_is_the_spec_model_and_round_trips() {
        assert_eq!(
            SensorModel::from_toml_str(SPEC_DEFAULT).unwrap(),
            SensorModel::default()
        );
        let text = SensorModel::default().to_toml_string();
        assert_eq!(
            SensorModel::from_toml_str(&text).unwrap(),
            SensorModel::default()
        );
        let mut all = SensorModel::default();
        all.effects.extend(Effect::candidates());
        assert_eq!(
            SensorModel::from_toml_str(&all.to_toml_string()).unwrap(),
            all
        );
    }

    #[test]
    fn bad_models_are_refused_with_the_reason() {
        let unknown = "[[effects]]\nname = \"lens_flare\"\n";
        assert!(
            SensorModel::from_toml_str(unknown)
                .unwrap_err()
                .contains("lens_flare")
        );
        let typo = "[[effects]]\nname = \"range_bias\"\nbias = 0.1\n";
        assert!(
            SensorModel::from_toml_str(typo)
                .unwrap_err()
                .contains("bias")
        );
        let bad = "[[effects]]\nname = \"random_dropout\"\nprob = 1.5\n";
        assert!(
            SensorModel::from_toml_str(bad)
                .unwrap_err()
                .contains("prob")
        );
        let twice = "[[effects]]\nname = \"range_bias\"\n[[effects]]\nname = \"range_bias\"\n";
        assert!(
            SensorModel::from_toml_str(twice)
                .unwrap_err()
                .contains("twice")
        );
        // Omitted parameters take the defaults.
        let m = SensorModel::from_toml_str("[[effects]]\nname = \"grazing_dropout\"\n").unwrap();
        assert_eq!(
            m.effects[0],
            Effect::GrazingDropout(GrazingDropout::default())
        );
    }
}
