//! What the viewer keeps across runs: the layers shown, the parameters (and
//! the comparison's second set), the map choices, the panels' layout, the
//! "all tracks" table's order and filter, the theme, whether the view
//! follows the robot, the plots' tab and which run they tell, the last file
//! opened and each recording's frame, bookmarks, laser calibrations, topics,
//! line picked and beam pinned ([`super::RecordingMemory`]), in
//! a TOML file (`$MIRRORSCOPE_SESSION`, else
//! `$XDG_CONFIG_HOME/mirrorscope/session.toml`, else
//! `~/.config/mirrorscope/session.toml`). Which file opens stays the
//! command line's choice (../shared/spec/cli.md: the bundled one without FILE;
//! `mirrorscope view --last` reopens `last_file`).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::maps_panel::{MapShown, MapSource};
use super::panel_layout::PanelLayout;
use super::plots_panel::{ByBeam, PlotTab, SelectedMirror};
use super::recording_memory::KeptSelection;
use super::tracks_table::TracksTable;
use super::viewer::Viewer;
use crate::geom::Point2;
use crate::io::IoError;
use crate::io::TopicChoice;
use crate::pipeline::Params;
use crate::record::LaserCalibration;
use crate::view::{LayerKind, LayerSet};

/// The layers added with [`Session::layers_known`]: a session without it was
/// saved by a viewer that had none of them.
const LAYERS_ADDED_WITH_LAYERS_KNOWN: [LayerKind; 4] = [
    LayerKind::Observations,
    LayerKind::SurfaceVotes,
    LayerKind::CornerBounces,
    LayerKind::Sonar,
];

/// The saved state.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Session {
    /// Layers shown, by name.
    pub layers: Vec<String>,
    /// Every layer the viewer that saved it had, by name: a layer added
    /// since (absent here) is shown as it is by default, not taken as hidden.
    pub layers_known: Vec<String>,
    /// The parameters.
    pub params: Params,
    /// The map shown: off, before, after, difference.
    pub map: String,
    /// The map's source: laser, sonar, fused.
    pub map_source: String,
    /// Before | after side by side.
    pub side_by_side: bool,
    /// The light theme instead of the dark one.
    pub light: bool,
    /// The view follows the robot ("follow robot").
    pub follow: bool,
    /// Bookmarks per recording path: (frame, note).
    pub bookmarks: BTreeMap<String, Vec<(usize, String)>>,
    /// The panels open and their sizes.
    pub layout: PanelLayout,
    /// The A | B comparison is on.
    pub compare: bool,
    /// The comparison's second parameter set (B).
    pub params_b: Params,
    /// The last recording file shown (what `mirrorscope view --last` opens).
    pub last_file: Option<PathBuf>,
    /// Laser calibrations per recording path, where any is set. (`params`
    /// and `params_b` hold the last file's too, as sessions written before
    /// this existed held them for every file.)
    pub lasers: BTreeMap<String, RecordingLasers>,
    /// The frame each recording was left at, where it is not the first.
    pub frames: BTreeMap<String, usize>,
    /// The scan topic and pose source picked per recording, where not the defaults.
    pub topics: BTreeMap<String, TopicChoice>,
    /// The "all tracks" table's order and filter.
    pub tracks_table: TracksTable,
    /// The plots' tab shown: intensity, per_frame, evaluation, tracks,
    /// mirror_history, model_gap.
    pub plots_tab: String,
    /// Which run the plots tell when comparing: a or b.
    pub run_told: WhichRun,
    /// What the "intensity by beam" tab plots: intensity or range.
    pub by_beam: ByBeam,
    /// The line picked per recording path, where one is.
    pub selections: BTreeMap<String, SavedSelection>,
    /// The beam pinned on the by-beam plots per recording path, where one is.
    pub pinned_beams: BTreeMap<String, usize>,
}

/// A recording's line picked, in the session file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SavedSelection {
    /// Its id in the run it was last found in.
    pub id: usize,
    /// Where it lay then (map frame, metres).
    pub ends: [Point2; 2],
    /// The run it is a line of: `a`, or `b` (the comparison's).
    pub run: WhichRun,
}

/// A's run or B's (the comparison's), in the session file: `a` or `b`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WhichRun {
    /// A's: the parameter panel's.
    #[default]
    A,
    /// B's: the comparison's.
    B,
}

impl From<KeptSelection> for SavedSelection {
    fn from(k: KeptSelection) -> Self {
        SavedSelection {
            id: k.line.id,
            ends: k.line.ends,
            run: WhichRun::of_b(k.in_b),
        }
    }
}

impl WhichRun {
    /// B's when `b`, else A's.
    fn of_b(b: bool) -> Self {
        if b { WhichRun::B } else { WhichRun::A }
    }
}

impl SavedSelection {
    /// The selection kept with its recording; none when its ends are not
    /// finite (a hand edit), which no line can lie at.
    fn kept(&self) -> Option<KeptSelection> {
        self.ends
            .iter()
            .flatten()
            .all(|v| v.is_finite())
            .then_some(KeptSelection {
                line: SelectedMirror {
                    id: self.id,
                    ends: self.ends,
                },
                in_b: self.run == WhichRun::B,
            })
    }
}

/// One recording's laser calibrations in the session file.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct RecordingLasers {
    /// The parameters' (A's).
    pub a: LaserCalibration,
    /// The comparison's second set's (B's).
    pub b: LaserCalibration,
}

/// Where the session lives.
pub fn session_path() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("MIRRORSCOPE_SESSION") {
        return Some(PathBuf::from(p));
    }
    let base = std::env::var_os("XDG_CONFIG_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".config")))?;
    Some(base.join("mirrorscope").join("session.toml"))
}

/// The session in the file at `path`, and what to tell the user about it.
/// No file: the defaults, silently (a first start). A file that cannot be
/// read (a hand edit gone wrong, a field of another type): the defaults too,
/// the file set aside ([`crate::io::set_aside`]) so that the session written
/// at exit does not overwrite what the user may want back, and a line
/// saying so. The flag says whether the session may be written at exit: not
/// when the unreadable file could not be moved.
pub fn load_session(path: &Path) -> (Session, Option<String>, bool) {
    let e = match read_session(path) {
        Ok(session) => return (session.unwrap_or_default(), None, true),
        Err(e) => one_line(&e.to_string()),
    };
    let (kept, save) = match crate::io::set_aside(path) {
        Ok(to) => (format!("it was kept as {}", to.display()), true),
        Err(why) => (
            format!("it could not be set aside ({why}), so this session will not be saved"),
            false,
        ),
    };
    let message = format!("The last session could not be read ({e}): started afresh; {kept}.");
    (Session::default(), Some(message), save)
}

/// The session in the file at `path`; none when there is no file.
pub fn read_session(path: &Path) -> Result<Option<Session>, IoError> {
    match crate::io::read_toml_file(path) {
        Ok(session) => Ok(Some(session)),
        Err(IoError::Os { cause, .. }) if cause.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(e),
    }
}

/// A TOML error on one line: its message without the lines that draw the
/// place in the file (`1 | light = yes`, `  |   ^^^`).
fn one_line(error: &str) -> String {
    let draws = |l: &str| {
        let rest = l
            .trim_start()
            .trim_start_matches(|c: char| c.is_ascii_digit());
        rest.trim_start().starts_with('|')
    };
    let lines: Vec<&str> = error
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !draws(l))
        .collect();
    lines.join(": ")
}

impl Session {
    /// The viewer's state (merged into `self`, which keeps other recordings' bookmarks).
    pub fn capture(mut self, v: &Viewer) -> Session {
        self.layers = v.layers.0.iter().map(|k| k.name().to_string()).collect();
        self.layers_known = LayerKind::ALL
            .iter()
            .map(|k| k.name().to_string())
            .collect();
        self.params = v.params.params.clone();
        self.map = match v.maps.shown {
            MapShown::Off => "off",
            MapShown::Before => "before",
            MapShown::After => "after",
            MapShown::Difference => "difference",
        }
        .into();
        self.map_source = match v.maps.source {
            MapSource::Laser => "laser",
            MapSource::Sonar => "sonar",
            MapSource::Fused => "fused",
        }
        .into();
        self.side_by_side = v.maps.side_by_side;
        self.light = v.light_theme;
        self.follow = v.map.follow;
        self.layout = v.layout;
        self.compare = v.compare.enabled;
        self.params_b = v.compare.b.params.clone();
        self.tracks_table = v.plots.tracks;
        self.plots_tab = v.plots.tab.name().into();
        self.run_told = WhichRun::of_b(v.plots.of_b);
        self.by_beam = v.plots.by_beam;
        if v.path.is_some() {
            self.last_file = v.path.clone();
        }
        for (key, memory) in v.recording_memories() {
            if memory.bookmarks.is_empty() {
                self.bookmarks.remove(&key);
            } else {
                self.bookmarks.insert(key.clone(), memory.bookmarks);
            }
            if memory.frame == 0 {
                self.frames.remove(&key);
            } else {
                self.frames.insert(key.clone(), memory.frame);
            }
            if memory.topics == TopicChoice::default() {
                self.topics.remove(&key);
            } else {
                self.topics.insert(key.clone(), memory.topics.clone());
            }
            let lasers = RecordingLasers {
                a: memory.laser,
                b: memory.laser_b,
            };
            match memory.selected {
                Some(k) => self.selections.insert(key.clone(), k.into()),
                None => self.selections.remove(&key),
            };
            match memory.pinned_beam {
                Some(beam) => self.pinned_beams.insert(key.clone(), beam),
                None => self.pinned_beams.remove(&key),
            };
            if lasers == RecordingLasers::default() {
                self.lasers.remove(&key);
            } else {
                self.lasers.insert(key, lasers);
            }
        }
        self
    }

    /// Applies the session to `v` (before its recording opens: the bookmarks
    /// of `v.path` come along). Unknown layer names and invalid parameters are
    /// left out (a session written by another version must not stop the viewer).
    pub fn apply(&self, v: &mut Viewer) {
        if !self.layers.is_empty() {
            let saved = |k: &LayerKind| self.layers.iter().any(|n| n == k.name());
            let known = |k: &LayerKind| {
                if self.layers_known.is_empty() {
                    !LAYERS_ADDED_WITH_LAYERS_KNOWN.contains(k)
                } else {
                    self.layers_known.iter().any(|n| n == k.name())
                }
            };
            let default = LayerSet::default();
            v.layers = LayerSet(
                LayerKind::ALL
                    .into_iter()
                    // Named, it is shown; unnamed, hidden if the saver knew it.
                    .filter(|k| saved(k) || (!known(k) && default.shows(*k)))
                    .collect(),
            );
        }
        if self.params.validate().is_ok() {
            v.params.params = self.params.clone();
        }
        v.maps.shown = match self.map.as_str() {
            "before" => MapShown::Before,
            "after" => MapShown::After,
            "difference" => MapShown::Difference,
            _ => MapShown::Off,
        };
        v.maps.source = match self.map_source.as_str() {
            "sonar" => MapSource::Sonar,
            "fused" => MapSource::Fused,
            _ => MapSource::Laser,
        };
        v.maps.side_by_side = self.side_by_side;
        v.light_theme = self.light;
        v.map.follow = self.follow;
        v.layout = self.layout.sanitized();
        v.compare.enabled = self.compare;
        if self.params_b.validate().is_ok() {
            v.compare.b.params = self.params_b.clone();
        }
        v.plots.tracks = self.tracks_table;
        if let Some(tab) = PlotTab::ALL
            .into_iter()
            .find(|t| t.name() == self.plots_tab)
        {
            v.plots.tab = tab;
        }
        v.plots.of_b = self.run_told == WhichRun::B;
        v.plots.by_beam = self.by_beam;
        v.recordings = self.recordings(v);
        v.recall_recording();
    }

    /// Each recording's frame, bookmarks, (valid) calibrations, topics,
    /// line picked and beam pinned. A session
    /// from before calibrations were kept per recording had one for all, in
    /// the parameters: it was the last file's, so only that file keeps it.
    fn recordings(&self, v: &Viewer) -> super::RecordingMemories {
        let mut all = super::RecordingMemories::new();
        for (key, marks) in &self.bookmarks {
            all.entry(key.clone()).or_default().bookmarks = marks.clone();
        }
        let valid = |l: LaserCalibration| {
            if l.validate().is_ok() {
                l
            } else {
                LaserCalibration::default()
            }
        };
        for (key, frame) in &self.frames {
            all.entry(key.clone()).or_default().frame = *frame;
        }
        for (key, topics) in &self.topics {
            all.entry(key.clone()).or_default().topics = topics.clone();
        }
        for (key, saved) in &self.selections {
            if let Some(kept) = saved.kept() {
                all.entry(key.clone()).or_default().selected = Some(kept);
            }
        }
        for (key, beam) in &self.pinned_beams {
            all.entry(key.clone()).or_default().pinned_beam = Some(*beam);
        }
        for (key, lasers) in &self.lasers {
            let memory = all.entry(key.clone()).or_default();
            memory.laser = valid(lasers.a);
            memory.laser_b = valid(lasers.b);
        }
        if let Some(key) = v.recording_key()
            && !self.lasers.contains_key(&key)
            && self.last_file == v.path
        {
            let memory = all.entry(key).or_default();
            memory.laser = v.params.params.laser;
            memory.laser_b = v.compare.b.params.laser;
        }
        all
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_recordings_line_picked_is_read_back_and_ends_not_finite_are_left_out() {
        let session: Session = toml::from_str(
            "plots_tab = \"no_such_tab\"\nrun_told = \"b\"\n\
             [selections.\"a.mcap\"]\nid = 3\nends = [[4.0, 0.0], [5.0, 0.25]]\nrun = \"b\"\n\
             [selections.\"b.mcap\"]\nid = 1\nends = [[nan, 0.0], [1.0, 0.0]]\nrun = \"a\"\n",
        )
        .unwrap();
        let mut v = Viewer::new();
        session.apply(&mut v);
        let kept = v.recordings["a.mcap"].selected.unwrap();
        assert_eq!(kept.line.id, 3);
        assert_eq!(kept.line.ends, [[4.0, 0.0], [5.0, 0.25]]);
        assert!(kept.in_b);
        assert!(!v.recordings.contains_key("b.mcap"));
        // An unknown tab leaves the default; B's run is told.
        assert_eq!(v.plots.tab, super::super::PlotTab::Intensity);
        assert!(v.plots.of_b);
        // And written as read.
        let again = Session::default().capture(&v);
        assert_eq!(again.selections["a.mcap"], session.selections["a.mcap"]);
        assert_eq!(again.run_told, WhichRun::B);
        // A run named neither a nor b makes the file unreadable, as any field of another type.
        let odd = "[selections.\"a.mcap\"]\nid = 3\nends = [[4.0, 0.0], [5.0, 0.0]]\nrun = \"c\"\n";
        assert!(toml::from_str::<Session>(odd).is_err());
    }

    #[test]
    fn a_layer_added_since_the_session_was_saved_is_shown_as_by_default() {
        let shown = |toml: &str| {
            let session: Session = toml::from_str(toml).unwrap();
            let mut v = Viewer::new();
            session.apply(&mut v);
            v.layers
        };
        // Saved before `layers_known`: the layers it names are shown, those
        // it leaves out hidden, and the four added since take their defaults.
        let old = shown("layers = [\"scan\", \"world\", \"no_such_layer\"]\n");
        let on: Vec<LayerKind> = old.0.iter().copied().collect();
        assert_eq!(
            on,
            [LayerKind::World, LayerKind::Scan, LayerKind::Observations]
        );
        // One that names a layer it could not have known (edited by hand) shows it.
        let edited = shown("layers = [\"sonar\"]\n");
        let on: Vec<LayerKind> = edited.0.iter().copied().collect();
        assert_eq!(on, [LayerKind::Sonar, LayerKind::Observations]);
        // Saved by a viewer that knew every layer but the sonar's: the
        // observations it left out stay hidden, the sonar is as by default (off).
        let known: Vec<String> = LayerKind::ALL
            .iter()
            .filter(|k| **k != LayerKind::Sonar)
            .map(|k| format!("\"{}\"", k.name()))
            .collect();
        let newer = shown(&format!(
            "layers = [\"scan\"]\nlayers_known = [{}]\n",
            known.join(", ")
        ));
        assert_eq!(
            newer.0.iter().copied().collect::<Vec<_>>(),
            [LayerKind::Scan]
        );
        // What a viewer saves, it gets back, whatever the defaults.
        let mut v = Viewer::new();
        v.layers.set(LayerKind::Observations, false);
        v.layers.set(LayerKind::Sonar, true);
        let saved = Session::default().capture(&v);
        let mut w = Viewer::new();
        saved.apply(&mut w);
        assert_eq!(w.layers, v.layers);
    }

    #[test]
    fn an_unreadable_session_starts_afresh_and_is_kept() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("session.toml");
        // No file: the defaults, nothing to say.
        assert_eq!(load_session(&path), (Session::default(), None, true));
        // A readable one is read.
        std::fs::write(&path, "light = true\nfollow = true\n").unwrap();
        let (session, problem, save) = load_session(&path);
        assert!(session.light && session.follow && problem.is_none() && save);
        // A hand edit gone wrong: the defaults, the file moved aside with its
        // bytes, and one line naming the file, the place and the problem.
        let typo = "light = yes\nlast_file = \"recordings/lab.mcap\"\n";
        std::fs::write(&path, typo).unwrap();
        let (session, problem, save) = load_session(&path);
        assert_eq!(session, Session::default());
        assert!(save);
        let kept = dir.path().join("session.toml.unreadable");
        assert_eq!(std::fs::read_to_string(&kept).unwrap(), typo);
        assert!(
            !path.exists(),
            "left where the exit's session would overwrite it"
        );
        let problem = problem.expect("the user is told");
        assert!(!problem.contains('\n'), "{problem}");
        for part in [
            &path.display().to_string(),
            "line 1, column 9",
            "string values must be quoted",
            &format!("kept as {}", kept.display()),
        ] {
            assert!(problem.contains(part), "{part:?} not in {problem:?}");
        }
        assert!(!problem.contains("light = yes"), "{problem}");
    }

    #[test]
    fn a_session_that_cannot_be_set_aside_is_not_saved_over() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("session.toml");
        std::fs::write(&path, "light = 3\n").unwrap();
        // Every name it could go to is taken (by earlier unreadable ones).
        let mut taken = vec![dir.path().join("session.toml.unreadable")];
        taken.extend((2..=100).map(|k| dir.path().join(format!("session.toml.unreadable-{k}"))));
        for t in &taken {
            std::fs::write(t, "older").unwrap();
        }
        let (session, problem, save) = load_session(&path);
        assert_eq!(session, Session::default());
        assert!(!save, "the exit would write over it");
        let problem = problem.unwrap();
        assert!(problem.contains("will not be saved"), "{problem}");
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "light = 3\n");
        assert!(
            taken
                .iter()
                .all(|t| std::fs::read_to_string(t).unwrap() == "older")
        );
    }
}
