//! `mirror_reflection`: a mirror bounces the beam specularly; the reported range
//! is the whole path, so the return appears behind the mirror.

use serde::{Deserialize, Serialize};

use super::check;

/// Specular bounce on mirrors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MirrorReflection {
    /// Bounces after which the beam is lost (no return).
    pub max_bounces: u32,
    /// Intensity factor per bounce, 0..1.
    pub attenuation: f64,
}

impl Default for MirrorReflection {
    fn default() -> Self {
        Self {
            max_bounces: 4,
            attenuation: 0.9,
        }
    }
}

impl MirrorReflection {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), String> {
        check(
            (0.0..=1.0).contains(&self.attenuation),
            "mirror_reflection",
            "attenuation must be in 0..1",
        )?;
        check(
            self.max_bounces <= 64,
            "mirror_reflection",
            "max_bounces must be at most 64",
        )
    }
}
