//! The surveyed or simulated environment: line segments with materials
//! (`../shared/spec/recording.md`, "World").

use serde::{Deserialize, Serialize};

use crate::geom::Point2;
use crate::words::ordinal;

/// What a segment is made of; decides how the laser sees it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Material {
    /// Diffuse, reflectivity 0.55.
    Wall,
    /// Diffuse, reflectivity 0.06.
    Dark,
    /// Polished: correct range, strong intensity near normal incidence, reflectivity 0.9.
    Metal,
    /// Specular: the beam continues reflected.
    Mirror,
    /// Transparent: the beam passes, except near normal incidence.
    Glass,
}

impl Material {
    /// All materials, in legend order.
    pub const ALL: [Material; 5] = [
        Material::Wall,
        Material::Dark,
        Material::Metal,
        Material::Mirror,
        Material::Glass,
    ];

    /// The name used in world files.
    pub fn name(self) -> &'static str {
        match self {
            Material::Wall => "wall",
            Material::Dark => "dark",
            Material::Metal => "metal",
            Material::Mirror => "mirror",
            Material::Glass => "glass",
        }
    }

    /// Default reflectivity of the diffuse-like materials (spec values).
    pub fn default_reflectivity(self) -> Option<f64> {
        match self {
            Material::Wall => Some(0.55),
            Material::Dark => Some(0.06),
            Material::Metal => Some(0.9),
            Material::Mirror | Material::Glass => None,
        }
    }
}

/// A straight piece of the world.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Segment {
    /// Start point, metres, map frame.
    pub from: Point2,
    /// End point, metres, map frame.
    pub to: Point2,
    /// Material.
    pub material: Material,
    /// Optional reflectivity 0..1 (diffuse materials only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reflectivity: Option<f64>,
}

impl Segment {
    /// A segment of `material` with the material's own reflectivity.
    pub fn new(from: Point2, to: Point2, material: Material) -> Segment {
        Segment {
            from,
            to,
            material,
            reflectivity: None,
        }
    }

    /// Length in metres.
    pub fn length(&self) -> f64 {
        (self.to[0] - self.from[0]).hypot(self.to[1] - self.from[1])
    }
}

/// A ring of ultrasonic transducers the world asks the simulator for
/// (mirrorscope's extension of the world file).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SonarRing {
    /// Transducers, evenly spaced, the first facing forward.
    pub count: usize,
    /// Distance from `base_link`, metres.
    #[serde(default = "default_ring_radius")]
    pub radius_m: f64,
    /// Cone opening, degrees.
    #[serde(default = "default_sonar_fov")]
    pub fov_deg: f64,
}

fn default_ring_radius() -> f64 {
    0.2
}
fn default_sonar_fov() -> f64 {
    25.0
}

/// A world: a name and its segments.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct World {
    /// Name of the scene.
    #[serde(default)]
    pub name: String,
    /// Segments.
    #[serde(default)]
    pub segments: Vec<Segment>,
    /// A sonar ring to simulate, if the scene has one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sonar: Option<SonarRing>,
}

/// What is wrong with a world description (the caller adds the file name).
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum WorldError {
    /// The text does not parse (includes unknown materials).
    #[error("cannot parse world: {0}")]
    Parse(String),
    /// A segment is not usable. Named both ways, as the file's array index
    /// and as a person counts (`segments[1] (the 2nd segment)`), so the
    /// index from 0 is not read as a count from 1.
    #[error("segments[{index}] (the {} segment): {problem}", ordinal(*index + 1))]
    Segment {
        /// Index of the segment, from 0.
        index: usize,
        /// What is wrong.
        problem: String,
    },
}

impl World {
    /// Parses the TOML world-file form and validates it.
    pub fn from_toml_str(text: &str) -> Result<World, WorldError> {
        let world: World = toml::from_str(text).map_err(|e| WorldError::Parse(e.to_string()))?;
        world.validate()?;
        Ok(world)
    }

    /// Parses the JSON form (the `/ground_truth/world` channel) and validates it.
    pub fn from_json_slice(bytes: &[u8]) -> Result<World, WorldError> {
        let world: World =
            serde_json::from_slice(bytes).map_err(|e| WorldError::Parse(e.to_string()))?;
        world.validate()?;
        Ok(world)
    }

    /// Checks coordinates are finite, segments have length, reflectivity is in 0..1
    /// and only given for diffuse materials.
    pub fn validate(&self) -> Result<(), WorldError> {
        if let Some(r) = &self.sonar {
            let ok = (1..=64).contains(&r.count)
                && (0.0..5.0).contains(&r.radius_m)
                && r.fov_deg > 0.0
                && r.fov_deg < 180.0;
            if !ok {
                return Err(WorldError::Parse(format!(
                    "sonar: need 1..64 transducers, radius 0..5 m, fov 0..180 deg (got {r:?})"
                )));
            }
        }
        for (index, s) in self.segments.iter().enumerate() {
            let bad = |problem: String| WorldError::Segment { index, problem };
            if !s.from.iter().chain(s.to.iter()).all(|v| v.is_finite()) {
                return Err(bad(format!(
                    "non-finite coordinate (from {:?} to {:?})",
                    s.from, s.to
                )));
            }
            if s.length() <= 1e-9 {
                return Err(bad(format!("zero length at {:?}", s.from)));
            }
            if let Some(r) = s.reflectivity {
                if !(0.0..=1.0).contains(&r) {
                    return Err(bad(format!("reflectivity {r} outside 0..1")));
                }
                if s.material.default_reflectivity().is_none() {
                    return Err(bad(format!(
                        "reflectivity given for {} (diffuse materials only)",
                        s.material.name()
                    )));
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_the_spec_example() {
        let w = World::from_toml_str(
            "name = \"c\"\n[[segments]]\nfrom = [0.0, 0.0]\nto = [6.0, 0.0]\nmaterial = \"wall\"\n\
             [[segments]]\nfrom = [6.0, 0.0]\nto = [6.6, 0.0]\nmaterial = \"mirror\"\n",
        )
        .unwrap();
        assert_eq!(w.segments.len(), 2);
        assert_eq!(w.segments[1].material, Material::Mirror);
        assert!((w.segments[1].length() - 0.6).abs() < 1e-12);
    }

    #[test]
    fn names_the_bad_segment() {
        let zero = "[[segments]]\nfrom = [0.0, 0.0]\nto = [1.0, 0.0]\nmaterial = \"wall\"\n\
                    [[segments]]\nfrom = [1.0, 1.0]\nto = [1.0, 1.0]\nmaterial = \"wall\"\n";
        match World::from_toml_str(zero) {
            Err(e @ WorldError::Segment { index: 1, .. }) => {
                assert_eq!(
                    e.to_string(),
                    "segments[1] (the 2nd segment): zero length at [1.0, 1.0]"
                )
            }
            other => panic!("expected segment 1 error, got {other:?}"),
        }
        let unknown = "[[segments]]\nfrom = [0.0, 0.0]\nto = [1.0, 0.0]\nmaterial = \"cheese\"\n";
        assert!(
            matches!(World::from_toml_str(unknown), Err(WorldError::Parse(m)) if m.contains("cheese"))
        );
        let nan =
            br#"{"segments":[{"from":[0,0],"to":[1,0],"material":"glass","reflectivity":0.5}]}"#;
        assert!(matches!(
            World::from_json_slice(nan),
            Err(WorldError::Segment { index: 0, .. })
        ));
    }
}
