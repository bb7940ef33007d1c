//! The fused detector's surface votes, frame by frame: what each frame's
//! beams said of each tracked line (reflected, passed, opaque, lost), kept by
//! the whole-recording run and given back beam by beam for the viewer's
//! `surface_votes` layer and the side panel's story.
//!
//! Checked against the scenes' geometry: the office's pane on y = 0 onto
//! open space (`tests/data/window_open`) is voted on only by lost beams,
//! which meet it on its line and return nothing; Yang & Wang's corridor
//! (`recordings/yw_corridor.mcap`) has a mirror whose crossing beams mostly
//! reflect and a pane whose crossing beams mostly pass through to the room
//! behind it.

mod common;

use mirrorscope::io::read_recording;
use mirrorscope::pipeline::{
    DetectorKind, MirrorRun, Params, RunReport, run_mirrors, run_report, surface_beams_at,
};
use mirrorscope::record::Recording;
use mirrorscope::track::{SonarVerdict, SurfaceVote};

fn fused() -> Params {
    Params {
        detector: DetectorKind::Fused,
        ..Params::default()
    }
}

fn run_of(rec: &Recording) -> (MirrorRun, RunReport) {
    let run = run_mirrors(rec, &fused());
    let report = run_report(&rec.file_name(), rec, &run, &fused());
    (run, report)
}

/// Frames of `run` whose tallies of track `id` cast `vote`.
fn frames_voting(run: &MirrorRun, id: usize, vote: SurfaceVote) -> usize {
    run.surface_tallies
        .iter()
        .filter(|t| t.track == id && t.vote == Some(vote))
        .count()
}

#[test]
fn the_pane_onto_open_space_is_voted_on_by_beams_lost_on_its_line() {
    let rec = common::test_scene("window_open");
    let (run, report) = run_of(&rec);
    assert_eq!(report.windows.len(), 1, "{:?}", report.windows);
    let window = &report.windows[0];
    let sigma = fused().yang_wang.likelihood_sigma_m;
    let (mut lost_beams, mut frames, mut worst) = (0, 0, 0f64);
    for frame in 0..rec.len() {
        for s in surface_beams_at(&run, &rec, frame, sigma) {
            let t = &s.tally;
            // Given back beam by beam, each frame counts what the run counted.
            let count = |v: SurfaceVote| s.beams.iter().filter(|(b, _)| b.vote == v).count();
            assert_eq!(
                [
                    count(SurfaceVote::Reflected),
                    count(SurfaceVote::Passed),
                    count(SurfaceVote::Opaque),
                    count(SurfaceVote::Lost)
                ],
                [
                    t.crossing.reflected,
                    t.crossing.passed,
                    t.crossing.opaque,
                    t.lost
                ],
                "frame {frame}, track {}",
                t.track
            );
            if t.track != window.id {
                continue;
            }
            // Nothing stands behind the pane: no beam through it returns.
            assert_eq!(
                (t.crossing.reflected, t.crossing.passed),
                (0, 0),
                "frame {frame}"
            );
            for (b, ret) in s.beams.iter().filter(|(b, _)| b.vote == SurfaceVote::Lost) {
                // Met on the line tallied, between its ends (the pane as the
                // track had it by then, with a 1 m margin each way), and on y = 0
                // once the window is confirmed; with no return.
                let [p, q] = t.ends;
                let (u, len) = ([q[0] - p[0], q[1] - p[1]], (q[0] - p[0]).hypot(q[1] - p[1]));
                let w = [b.at[0] - p[0], b.at[1] - p[1]];
                let along = (w[0] * u[0] + w[1] * u[1]) / len;
                assert!(
                    (w[0] * u[1] - w[1] * u[0]).abs() / len < 1e-6,
                    "frame {frame}: {b:?}"
                );
                assert!((0.0..=len).contains(&along), "frame {frame}: {b:?}");
                if frame >= 100 {
                    worst = worst.max(b.at[1].abs());
                    assert!((0.9..=9.1).contains(&b.at[0]), "frame {frame}: {b:?}");
                }
                assert_eq!(*ret, None);
                // At 10 degrees or more off the tallied line's normal.
                let d = [b.at[0] - s.laser[0], b.at[1] - s.laser[1]];
                let cos = (d[0] * u[1] - d[1] * u[0]).abs() / (len * d[0].hypot(d[1]));
                assert!(
                    cos < 10f64.to_radians().cos() + 1e-9,
                    "frame {frame}: {b:?}"
                );
                lost_beams += 1;
            }
            frames += usize::from(t.vote == Some(SurfaceVote::Lost));
        }
    }
    // The report's lost frames are those votes cast within the pane's extent.
    let lost_frames = window.evidence.as_ref().map(|e| e.lost_frames).unwrap_or(0);
    assert_eq!(frames, frames_voting(&run, window.id, SurfaceVote::Lost));
    assert!(
        lost_frames >= 20 && frames >= lost_frames,
        "{frames} {lost_frames}"
    );
    assert!(
        lost_beams >= 3 * frames,
        "{lost_beams} beams over {frames} frames"
    );
    eprintln!(
        "window #{}: {frames} frames voted lost ({lost_beams} beams; from frame 100 at most \
         {worst:.4} m off y = 0), {lost_frames} within its extent",
        window.id
    );
    assert!(worst < 0.005, "{worst}");
}

#[test]
fn the_corridors_mirror_reflects_and_its_pane_passes_frame_by_frame() {
    let path = std::path::Path::new("recordings/yw_corridor.mcap");
    let rec = read_recording(path, &Default::default(), &|_| {}).expect("the bundled corridor");
    let (run, report) = run_of(&rec);
    assert_eq!((report.mirrors.len(), report.windows.len()), (1, 1));
    let (mirror, window) = (report.mirrors[0].id, report.windows[0].id);
    let votes = |id: usize| SurfaceVote::ALL.map(|v| frames_voting(&run, id, v));
    let [reflected, passed, opaque, _] = votes(mirror);
    eprintln!(
        "mirror #{mirror}: {:?}, window #{window}: {:?}",
        votes(mirror),
        votes(window)
    );
    // The mirror: its phantoms are the corridor seen by reflection.
    assert!(
        reflected >= 20 && passed * 10 <= reflected && opaque == 0,
        "{:?}",
        votes(mirror)
    );
    // The pane: the room behind the glass, which no reflection explains.
    let [reflected, passed, opaque, _] = votes(window);
    assert!(
        passed >= 20 && reflected * 20 <= passed && opaque == 0,
        "{:?}",
        votes(window)
    );
    // Its sonar ring: the readings whose axis met the pane echoed from it
    // (sound does not pass glass), and the run kept each verdict by its
    // frame: they add up to the report's evidence (the track was never
    // merged with another).
    let pane = &report.windows[0];
    let evidence = pane.evidence.as_ref().expect("evidence");
    let sonar = |v: SonarVerdict| {
        run.sonar_tallies
            .iter()
            .filter(|t| t.track == window && t.verdict == v)
            .count()
    };
    let (echo, through) = (sonar(SonarVerdict::Echo), sonar(SonarVerdict::Through));
    eprintln!("window #{window}'s sonar: {echo} echoes, {through} answers from beyond");
    assert!(echo >= 100 && through * 10 <= echo, "{echo} {through}");
    assert_eq!(
        (echo, through),
        (evidence.sonar_echoes, evidence.sonar_through)
    );
    assert!(
        run.sonar_tallies
            .windows(2)
            .all(|w| w[0].frame <= w[1].frame)
    );
    // Every tally lies in frame order, and each frame's are found by it.
    assert!(
        run.surface_tallies
            .windows(2)
            .all(|w| w[0].frame <= w[1].frame)
    );
    let at = |f: usize| run.surface_tallies_at(f).len();
    assert_eq!(
        (0..rec.len()).map(at).sum::<usize>(),
        run.surface_tallies.len()
    );
}
