//! The viewer driven like a user would: open a recording, step with buttons and
//! keys, hover a point, and a snapshot of the main view (GL backend pinned).

mod common;

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use egui::Key;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use mirrorscope::app::{Viewer, headless_wgpu_setup};

/// Relative to the package root (cargo's working directory for tests), so the
/// path the window shows, and so the snapshot, is the same in every checkout.
fn shared(rel: &str) -> PathBuf {
    Path::new("../shared/data").join(rel)
}

fn harness() -> Harness<'static, Viewer> {
    harness_checking_accessibility(true)
}

/// The viewer's harness; `accessible`: fail on widgets without an accessible name.
fn harness_checking_accessibility(accessible: bool) -> Harness<'static, Viewer> {
    Harness::builder()
        .with_size((1100.0, 700.0))
        // A background run that finishes asks for repaints: a few more steps settle it.
        .with_max_steps(16)
        .with_accessibility_check(accessible)
        .wgpu_setup(headless_wgpu_setup())
        .build_ui_state(|ui, v: &mut Viewer| v.ui(ui), Viewer::new())
}

/// Whether the main view's last draw list holds any shape.
fn drew_something(h: &Harness<'static, Viewer>) -> bool {
    let layers = &h.state().map.last_list.layers;
    layers.iter().any(|l| !l.shapes.is_empty())
}

/// Opens `path` through the background loader and waits for it and for the
/// whole-recording run it starts.
fn open(h: &mut Harness<'static, Viewer>, path: &Path) {
    let ctx = h.ctx.clone();
    h.state_mut().open(path.to_path_buf(), &ctx);
    wait_while(h, |v| v.is_loading() || v.params.is_running());
}

/// Steps the harness while `busy` holds (background work), at most two minutes.
fn wait_while(h: &mut Harness<'static, Viewer>, busy: impl Fn(&Viewer) -> bool) {
    let start = Instant::now();
    h.step();
    while busy(h.state()) {
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "background work took over two minutes"
        );
        std::thread::sleep(Duration::from_millis(20));
        h.step();
    }
    h.run();
}

/// Opens the Compare section and switches B on, as a user would.
fn compare_with_b(h: &mut Harness<'static, Viewer>) {
    h.get_by_label("Compare").click();
    h.run();
    h.get_by_label("compare with B").click();
    h.run();
}

/// Compares with B, B's sliders set to detect with `detector` (as a user
/// picks it), and waits for both runs.
fn compare_with_b_detecting(h: &mut Harness<'static, Viewer>, detector: &str) {
    compare_with_b(h);
    h.get_by_label("B").click();
    h.run();
    h.get_by_label(detector).scroll_to_me();
    h.get_by_label(detector).click();
    h.run();
    wait_while(h, |v| v.compare.b.is_running() || v.params.is_running());
}

/// A's last finished run.
fn last_run(h: &Harness<'static, Viewer>) -> Arc<mirrorscope::app::RecordingRun> {
    h.state()
        .params
        .last_run
        .clone()
        .expect("A's run has finished")
}

fn frame(h: &Harness<'static, Viewer>) -> usize {
    h.state().timeline.frame
}

#[test]
fn buttons_and_keys_step_through_frames() {
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    assert_eq!(h.state().pipeline().map(|p| p.len()), Some(399));
    assert_eq!(frame(&h), 0);

    h.get_by_label("+1").click();
    h.run();
    assert_eq!(frame(&h), 1);
    h.get_by_label("+10").click();
    h.run();
    assert_eq!(frame(&h), 11);
    h.get_by_label("-1").click();
    h.run();
    assert_eq!(frame(&h), 10);
    h.get_by_label("-10").click();
    h.get_by_label("-10").click();
    h.run();
    assert_eq!(frame(&h), 0, "clamped at the first frame");

    h.key_press(Key::ArrowRight);
    h.run();
    assert_eq!(frame(&h), 1);
    h.key_press_modifiers(egui::Modifiers::SHIFT, Key::ArrowRight);
    h.run();
    assert_eq!(frame(&h), 11);
    h.key_press(Key::ArrowLeft);
    h.run();
    assert_eq!(frame(&h), 10);
    h.key_press(Key::End);
    h.run();
    assert_eq!(frame(&h), 398);
    h.key_press(Key::Home);
    h.run();
    assert_eq!(frame(&h), 0);

    h.key_press(Key::Space);
    h.step();
    assert!(h.state().timeline.playing, "space starts playback");
    h.key_press(Key::Space);
    h.step();
    assert!(!h.state().timeline.playing, "space pauses");

    // The frame label follows: 10 frames per second in corridor60.
    h.get_by_label("|<").click();
    h.get_by_label("+10").click();
    h.run();
    assert_eq!(frame(&h), 10);
    h.get_by_label("frame 10 / 398   t = 1.000 s");
}

/// F1 or the top bar's "?" shows the keyboard and mouse; F1 again, Esc or
/// the button hides it. While it shows, the frame keys still step.
#[test]
fn f1_and_the_question_mark_show_the_keyboard_and_mouse() {
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    let shows = |h: &Harness<'static, Viewer>| {
        h.query_by_label("Keyboard and mouse").is_some()
            && h.query_by_label("Ctrl+Shift+Z").is_some()
    };
    assert!(!shows(&h));
    h.key_press(egui::Key::F1);
    h.run();
    assert!(shows(&h), "F1 shows the list");
    assert!(h.state().keys_help.open);
    h.get_by_label("Shift+Left / Shift+Right");
    assert_eq!(h.get_all_by_label("10 frames back / on").count(), 2);
    h.key_press(egui::Key::ArrowRight);
    h.run();
    assert_eq!(frame(&h), 1, "the frame keys work beside it");
    h.key_press(egui::Key::F1);
    h.run();
    assert!(!shows(&h), "F1 again hides it");
    h.get_by_label("keyboard and mouse").click();
    h.run();
    assert!(shows(&h), "the top bar's ? shows it");
    h.key_press(egui::Key::Escape);
    h.run();
    assert!(!shows(&h), "Esc hides it");
    h.get_by_label("keyboard and mouse").click();
    h.run();
    h.get_by_label("keyboard and mouse").click();
    h.run();
    assert!(!shows(&h), "the ? again hides it");
}

/// The timeline's rail is marked where the run changed something and where
/// the user bookmarked: the pointer on a mark names it, and a press a little
/// off a mark goes to the mark's frame, not to the frame under the pointer.
#[test]
fn the_timeline_marks_the_runs_changes_and_a_press_near_one_goes_there() {
    use egui::accesskit::Role;
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    let run = last_run(&h);
    h.state_mut().bookmarks.mark(250, "the far end");
    h.run();
    let marked: Vec<usize> = run.events.iter().map(|e| e.frame).chain([250]).collect();
    // A change with no other mark within 6 frames (3 points off it is then
    // nearer it than any other).
    let alone = run
        .events
        .iter()
        .map(|e| e.frame)
        .find(|f| marked.iter().all(|m| m == f || m.abs_diff(*f) > 6))
        .expect("a change standing alone");
    let rail = h.get_by_role_and_label(Role::Slider, "frame").rect();
    // Where egui puts the handle of a frame: the rail inset at each end by
    // the handle's radius, thickness / 2.5.
    let r = rail.height() / 2.5;
    let x = |f: usize| rail.left() + r + f as f32 / 398.0 * (rail.width() - 2.0 * r);
    let y = rail.center().y;
    // Over 900 points, a frame is about 2.3 points: 3 points off is the next frame.
    assert!(rail.width() > 800.0, "{rail:?}");
    h.hover_at(egui::pos2(x(alone) + 3.0, y));
    h.run();
    h.get_by_label(&format!("frame {alone}:"));
    for e in run.events.iter().filter(|e| e.frame == alone) {
        h.get_by_label(&e.describe());
    }
    click_at(&mut h, egui::pos2(x(alone) + 3.0, y));
    assert_eq!(frame(&h), alone, "pressed 3 points right of the mark");
    // A bookmark is marked too, its note under the pointer.
    h.hover_at(egui::pos2(x(250) - 3.0, y));
    h.run();
    h.get_by_label("bookmark: the far end");
    click_at(&mut h, egui::pos2(x(250) - 3.0, y));
    assert_eq!(frame(&h), 250);
    // Away from every mark, a press goes to the frame under it, as always.
    let free = (300..398)
        .find(|f| marked.iter().all(|m| m.abs_diff(*f) > 5))
        .expect("a frame far from every mark");
    click_at(&mut h, egui::pos2(x(free), y));
    assert!(
        frame(&h).abs_diff(free) <= 1,
        "pressed at {free}, went to {}",
        frame(&h)
    );
    // A drag begun on a mark scrubs as any drag does.
    h.drag_at(egui::pos2(x(alone), y));
    h.run();
    for step in 1..=10 {
        let f = alone + (free - alone) * step / 10;
        h.hover_at(egui::pos2(x(f), y));
        h.run();
    }
    h.drop_at(egui::pos2(x(free), y));
    h.run();
    assert!(
        frame(&h).abs_diff(free) <= 1,
        "dragged to {free}, went to {}",
        frame(&h)
    );
}

#[test]
fn hovering_a_scan_point_names_the_beam() {
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    let pipeline = h.state().pipeline().unwrap().clone();
    let data = pipeline.frame(0).unwrap();
    // Beam 180 points to the right (-90 deg) from the laser: the wall at y = 0.
    let beam = data.beams.iter().find(|b| b.index == 180).unwrap();
    let pos = h.state().map.screen_pos(beam.position);
    h.hover_at(pos);
    h.run();
    let hover = h.state().map.hover.clone().expect("a beam under the mouse");
    assert_eq!(hover.index, 180);
    assert_eq!(hover.range, beam.range);
    assert!((hover.angle + std::f64::consts::FRAC_PI_2).abs() < 1e-6);
    // The side panel shows the same, and the line above the intensity plot.
    assert_eq!(
        h.get_all_by_label_contains("beam 180").count(),
        3,
        "tooltip, side panel and intensity plot"
    );
}

/// Where the by-beam plot of `what` (intensity, range) is.
fn by_beam_plot(h: &Harness<'static, Viewer>, what: &str) -> egui::Rect {
    let name = format!("{what} of each beam (point at one to mark it on the map, click to pin it)");
    h.get_by_label(&name).rect()
}

/// Puts the pointer at the middle of the by-beam plot of `what`; where the
/// plot is, and the beam the map then marks.
fn point_at_the_middle_of(h: &mut Harness<'static, Viewer>, what: &str) -> (egui::Rect, usize) {
    let plot = by_beam_plot(h, what);
    h.hover_at(plot.center());
    h.run();
    let beam = h.state().map.linked_beam;
    (
        plot,
        beam.unwrap_or_else(|| panic!("the {what} plot points at no beam")),
    )
}

/// Whether the beam marker's colour (which no scan point has) is `drawn` at
/// the point `at` gives, once rendered.
#[track_caller]
fn marker_drawn_at(
    h: &mut Harness<'static, Viewer>,
    at: impl Fn(&Harness<'static, Viewer>) -> egui::Pos2,
    drawn: bool,
) {
    let s = at(h) * h.ctx.pixels_per_point();
    let image = h.render().expect("rendered");
    let px = image.get_pixel(s.x as u32, s.y as u32).0;
    let marker = mirrorscope::view::Color::SELECTED.0;
    let is_marker = (0..3).all(|i| px[i].abs_diff(marker[i]) <= 12);
    assert_eq!(
        is_marker, drawn,
        "{px:?} at {s:?}, the marker drawn: {drawn}"
    );
}

/// The intensity plot and the map point at the same beam: the pointer at
/// the middle of the plot (720 beams spread over it with equal margins)
/// points at beam 360 or a neighbour, named above the plot and marked on the
/// map; the pointer on a scan point of the map names that beam above the plot.
/// A click pins it, kept by its recording (through a failed open, across
/// sessions) and by no other.
#[test]
fn the_intensity_plot_and_the_map_point_at_the_same_beam() {
    let mut h = harness();
    open(&mut h, Path::new("recordings/zhu_corridor.mcap"));
    h.state_mut().timeline.frame = 173;
    h.run();
    let (plot, beam) = point_at_the_middle_of(&mut h, "intensity");
    assert!(beam.abs_diff(360) <= 4, "the middle pointed at beam {beam}");
    assert_eq!(h.state().map_right.linked_beam, Some(beam));
    let named = format!("{:?}", h.get_by_label_contains(&format!("; beam {beam}: ")));
    assert!(
        named.contains("(marked on the map; click: pin it)"),
        "{named}"
    );
    // Drawn: the beam's return has the marker's colour, which no scan point has.
    let data = h.state().pipeline().unwrap().frame(173).unwrap();
    let hit = data
        .beams
        .iter()
        .find(|b| b.index == beam)
        .unwrap()
        .position;
    let on_a = |h: &Harness<'static, Viewer>| h.state().map.screen_pos(hit);
    marker_drawn_at(&mut h, on_a, true);
    // Off the plot (every x on it has a beam near), nothing is pointed at.
    h.hover_at(plot.left_top() - egui::vec2(0.0, 40.0));
    h.run();
    assert_eq!(h.state().map.linked_beam, None);
    marker_drawn_at(&mut h, on_a, false);

    // The other way: beam 180 of this frame under the pointer on the map.
    let b = data.beams.iter().find(|b| b.index == 180).unwrap();
    let pos = h.state().map.screen_pos(b.position);
    h.hover_at(pos);
    h.run();
    h.run();
    assert_eq!(h.state().map.hover.as_ref().map(|h| h.index), Some(180));
    assert_eq!(h.state().plots.beams.on_map, Some(180));
    h.get_by_label_contains("under the pointer on the map: beam 180: ");
    assert_eq!(
        h.state().map.linked_beam,
        None,
        "the plot itself points at none"
    );

    // A click pins the beam: marked with the pointer gone, and frame after frame.
    click_at(&mut h, plot.center());
    assert_eq!(h.state().plots.beams.pinned, Some(beam));
    h.hover_at(plot.left_top() - egui::vec2(0.0, 40.0));
    h.run();
    assert_eq!(h.state().map.linked_beam, Some(beam));
    h.get_by_label("+1").click();
    h.run();
    assert_eq!(frame(&h), 174);
    assert_eq!(h.state().map.linked_beam, Some(beam));
    h.get_by_label_contains(&format!("; pinned: beam {beam}: "));
    // Clicked again, it is let go.
    click_at(&mut h, plot.center());
    assert_eq!(h.state().plots.beams.pinned, None);
    click_at(&mut h, plot.center());
    assert_eq!(h.state().plots.beams.pinned, Some(beam));
    // A file that cannot be opened leaves it pinned, with the recording shown.
    h.state_mut().top_bar.path_text = "recordings/zhu_corridor.mcpa".into();
    h.get_by_label("Load path").click();
    wait_while(&mut h, |v| v.is_loading());
    h.get_by_label("(still showing recordings/zhu_corridor.mcap)");
    assert_eq!(h.state().plots.beams.pinned, Some(beam));
    // Another recording's laser has its own beams: none pinned there; back
    // on this one, its beam is pinned again, and the next session keeps it.
    open(&mut h, &shared("independent/corridor60.mcap"));
    assert_eq!(h.state().plots.beams.pinned, None);
    open(&mut h, Path::new("recordings/zhu_corridor.mcap"));
    assert_eq!(h.state().plots.beams.pinned, Some(beam));
    let toml = toml::to_string(&mirrorscope::app::Session::default().capture(h.state())).unwrap();
    let saved: mirrorscope::app::Session = toml::from_str(&toml).unwrap();
    assert_eq!(
        saved.pinned_beams["recordings/zhu_corridor.mcap"], beam,
        "{toml}"
    );
    let mut next = harness();
    saved.apply(next.state_mut());
    open(&mut next, Path::new("recordings/zhu_corridor.mcap"));
    assert_eq!(next.state().plots.beams.pinned, Some(beam));
    open(&mut next, &shared("independent/corridor60.mcap"));
    assert_eq!(next.state().plots.beams.pinned, None);
}

/// The "pinned beam" tab plots the pinned beam over the whole recording:
/// without a pin it says how to pin one; pinned (on "intensity by beam"), its
/// range and intensity at every frame, counted as the file's own ranges
/// count (a return within the sweep's limits), side by side; a click goes
/// to the frame under it.
#[test]
fn the_pinned_beam_is_plotted_over_the_whole_recording() {
    let mut h = harness();
    open(&mut h, Path::new("recordings/zhu_corridor.mcap"));
    h.get_by_label("pinned beam").click();
    h.run();
    h.get_by_label_contains("pin a beam to follow it over the recording");
    h.get_by_label("intensity by beam").click();
    h.run();
    let (plot, beam) = point_at_the_middle_of(&mut h, "intensity");
    click_at(&mut h, plot.center());
    assert_eq!(h.state().plots.beams.pinned, Some(beam));
    h.get_by_label("pinned beam").click();
    wait_while(&mut h, |v| {
        v.plots.over_frames.read() < v.pipeline().map_or(0, |p| p.len())
    });
    let rec = h.state().pipeline().unwrap().recording().clone();
    let returned = rec
        .frames
        .iter()
        .filter(|f| {
            let s = &f.scan;
            s.ranges
                .get(beam)
                .is_some_and(|r| r.is_finite() && *r >= s.range_min && *r <= s.range_max)
        })
        .count();
    assert!(returned > rec.len() / 2, "{returned} of {}", rec.len());
    h.get_by_label(&format!(
        "beam {beam}: returned on {returned} of {} frames read",
        rec.len()
    ));
    let intensity = h
        .get_by_label(&format!(
            "intensity of beam {beam} per frame (click: go to a frame)"
        ))
        .rect();
    let range = h
        .get_by_label(&format!(
            "range of beam {beam} per frame (click: go to a frame)"
        ))
        .rect();
    assert!(intensity.left() > range.right(), "side by side");
    click_at(&mut h, range.center());
    let middle = frame(&h);
    let half = (rec.len() - 1) / 2;
    assert!(
        middle.abs_diff(half) <= 3,
        "the middle went to frame {middle} of {}",
        rec.len()
    );
}

/// The pointer at a beam of a run above the threshold on the intensity plot
/// says beside it what Zhu's detector made of the run, in the side panel's
/// words ("Zhu detection points"); at a beam of no run, nothing.
#[test]
fn the_intensity_plot_says_what_zhu_made_of_the_run_pointed_at() {
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    let p = h.state().pipeline().unwrap().clone();
    let (f, d) = (0..p.len())
        .find_map(|f| {
            let data = p.frame(f)?;
            let d = data
                .zhu
                .iter()
                .find(|z| z.detection.run_len(data.beam_count) >= 3)?;
            Some((f, d.detection.clone()))
        })
        .expect("a frame with a run of three beams above the threshold");
    h.state_mut().timeline.frame = f;
    h.run();
    open_section(&mut h, "Zhu detection points");
    let story = format!(
        "{:?}",
        h.get_by_label_contains(&format!("beam {} (beams ", d.beam))
    );
    let (first, last) = d.run;
    point_at_beam(&mut h, "intensity", first);
    let said = format!(
        "{:?}",
        h.get_by_label_contains(&format!(
            "beam {first} is in the run of Zhu's detection point beam {} (beams {first}-{last}",
            d.beam
        ))
    );
    // The same words as the side panel's.
    let words = |debug: &str| {
        let from = debug.find(&format!("beam {} (beams", d.beam)).unwrap();
        debug[from..].split('"').next().unwrap().to_string()
    };
    assert_eq!(words(&said), words(&story));
    // A beam well away from the run is in none.
    let away = if first > 100 { first - 60 } else { last + 60 };
    point_at_beam(&mut h, "intensity", away);
    assert!(
        h.query_by_label_contains("is in the run of Zhu's detection point")
            .is_none()
    );
}

/// "]" and "[" step from mark to mark on the timeline (the run's changes
/// and the bookmarks, in frame order), and the frame's mark is said beside
/// the frame number: the rail's ticks one by one from the keyboard, for a
/// screen reader too.
#[test]
fn brackets_step_through_the_timelines_marks_and_say_each() {
    use egui::Key;
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    let run = last_run(&h);
    h.state_mut().bookmarks.mark(250, "the far end");
    h.run();
    let mut marked: Vec<usize> = run.events.iter().map(|e| e.frame).chain([250]).collect();
    marked.sort_unstable();
    marked.dedup();
    assert!(marked.len() >= 4, "{marked:?}");
    // Between two marks nothing is said.
    let unmarked = (0..398).find(|f| !marked.contains(f)).unwrap();
    h.state_mut().timeline.frame = unmarked;
    h.run();
    assert!(h.query_by_label_contains("marked: ").is_none());
    let after = marked.iter().position(|&m| m > unmarked).unwrap();
    h.key_press(Key::CloseBracket);
    h.run();
    assert_eq!(frame(&h), marked[after]);
    let event = run
        .events
        .iter()
        .find(|e| e.frame == marked[after])
        .unwrap();
    h.get_by_label_contains(&format!("marked: {}", event.describe()));
    h.key_press(Key::CloseBracket);
    h.run();
    assert_eq!(frame(&h), marked[after + 1]);
    h.key_press(Key::OpenBracket);
    h.run();
    assert_eq!(frame(&h), marked[after]);
    // The bookmark's note, and past the last mark nothing moves.
    h.state_mut().timeline.frame = 249;
    h.run();
    h.key_press(Key::CloseBracket);
    h.run();
    assert_eq!(frame(&h), 250);
    h.get_by_label_contains("marked: bookmark: the far end");
    let last = *marked.last().unwrap();
    h.state_mut().timeline.frame = last;
    h.run();
    h.key_press(Key::CloseBracket);
    h.run();
    assert_eq!(frame(&h), last);
}

/// The map width a view shows, metres.
fn shown_width(view: &mirrorscope::app::MapView) -> f64 {
    let r = view.last_rect;
    let [a, b] = view.camera.visible([r.width() as f64, r.height() as f64]);
    b[0] - a[0]
}

/// Turning A | B on halves the view's width: each half shows the width of
/// the map the one view showed (a world cut off at both sides otherwise),
/// about the same centre; turned off, the camera is what it was. Before |
/// after side by side likewise.
#[test]
fn turning_a_b_on_each_view_shows_what_the_one_did() {
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    h.run();
    let one = h.state().map.camera;
    let width = shown_width(&h.state().map);
    let view_width = h.state().map.last_rect.width();
    compare_with_b(&mut h);
    wait_while(&mut h, |v| v.compare.b.is_running());
    let v = h.state();
    assert!(
        v.map.last_rect.width() < 0.6 * view_width,
        "{:?}",
        v.map.last_rect
    );
    for (name, view) in [("A", &v.map), ("B", &v.compare.view)] {
        let shown = shown_width(view);
        assert!(
            (shown - width).abs() < 1e-6 * width,
            "{name}: {shown} m of {width} m"
        );
        assert_eq!(view.camera.center, one.center, "{name}");
    }
    h.get_by_label("compare with B").click();
    h.run();
    assert_eq!(h.state().map.camera, one);
    // Before | after side by side, and back.
    h.get_by_label("before | after side by side").click();
    h.run();
    let v = h.state();
    for (name, view) in [("before", &v.map), ("after", &v.map_right)] {
        let shown = shown_width(view);
        assert!(
            (shown - width).abs() < 1e-6 * width,
            "{name}: {shown} m of {width} m"
        );
    }
    // A scan point under the pointer on the "after" view is the beam the plot draws.
    let data = h.state().pipeline().unwrap().frame(frame(&h)).unwrap();
    let b = data.beams.iter().find(|b| b.index == 180).unwrap();
    let pos = h.state().map_right.screen_pos(b.position);
    assert!(h.state().map_right.last_rect.contains(pos));
    h.hover_at(pos);
    h.run();
    h.run();
    assert_eq!(h.state().plots.beams.on_map, Some(180));
    h.get_by_label("before | after side by side").click();
    h.run();
    assert_eq!(h.state().map.camera, one);
}

/// Comparing, B's view marks the beam the plot points at, as A's does (the
/// same beam of the same sweep), and a scan point under the pointer on B's
/// view is the beam the plot draws; a pinned beam stays marked with the
/// plots panel hidden.
#[test]
fn comparing_and_with_the_plots_hidden_the_beam_stays_marked() {
    let mut h = harness();
    open(&mut h, Path::new("recordings/zhu_corridor.mcap"));
    h.state_mut().timeline.frame = 173;
    h.run();
    compare_with_b(&mut h);
    wait_while(&mut h, |v| v.compare.b.is_running());
    let (plot, beam) = point_at_the_middle_of(&mut h, "intensity");
    assert_eq!(h.state().compare.view.linked_beam, Some(beam));
    let data = h.state().pipeline().unwrap().frame(173).unwrap();
    let at = |k: usize| data.beams.iter().find(|b| b.index == k).unwrap().position;
    let hit = at(beam);
    let on_a = |h: &Harness<'static, Viewer>| h.state().map.screen_pos(hit);
    let on_b = |h: &Harness<'static, Viewer>| h.state().compare.view.screen_pos(hit);
    // The two views side by side: B's return is right of A's, each in its view.
    assert!(h.state().map.last_rect.contains(on_a(&h)));
    assert!(h.state().compare.view.last_rect.contains(on_b(&h)));
    assert!(on_b(&h).x > on_a(&h).x + 100.0);
    marker_drawn_at(&mut h, on_a, true);
    marker_drawn_at(&mut h, on_b, true);
    // Beam 180 under the pointer on B's view: the plot draws it.
    let pos = h.state().compare.view.screen_pos(at(180));
    h.hover_at(pos);
    h.run();
    h.run();
    assert_eq!(h.state().plots.beams.on_map, Some(180));
    h.get_by_label_contains("under the pointer on the map: beam 180: ");
    // Pinned, then the plots panel hidden from the menu: still marked on both.
    click_at(&mut h, plot.center());
    assert_eq!(h.state().plots.beams.pinned, Some(beam));
    h.get_by_label("Panels").click();
    h.run();
    h.get_by_label("plots panel").click();
    h.run();
    assert!(!h.state().layout.plots);
    h.hover_at(egui::pos2(5.0, 5.0));
    h.run();
    assert_eq!(h.state().map.linked_beam, Some(beam));
    marker_drawn_at(&mut h, on_a, true);
    marker_drawn_at(&mut h, on_b, true);
}

/// Every file of the broken corpus (tests/common/corpus.rs): the window names
/// the file and the problem, or shows what could be read, with its warnings;
/// nothing panics, the whole-recording run finishes, every frame draws.
#[test]
fn broken_files_show_their_problem_or_what_could_be_read() {
    for b in common::corpus::corpus() {
        let mut h = harness();
        open(&mut h, &b.path);
        let name = b.path.file_name().unwrap().to_string_lossy().into_owned();
        match h.state().pipeline().cloned() {
            None => {
                h.get_by_label("Could not open the recording");
                h.get_by_label_contains(&name);
            }
            Some(p) => {
                assert!(
                    h.state().params.last_run.is_some(),
                    "{name} ({}): no run",
                    b.what
                );
                if !p.recording().warnings.is_empty() {
                    h.get_by_label_contains(&format!(
                        "Warnings ({})",
                        p.recording().warnings.len()
                    ));
                }
                for f in [0, p.len() / 2, p.len() - 1] {
                    h.state_mut().timeline.frame = f;
                    h.run();
                    assert!(
                        drew_something(&h) || p.frame(f).unwrap().beams.is_empty(),
                        "{name} frame {f}: nothing drawn"
                    );
                }
            }
        }
    }
}

#[test]
fn unreadable_file_shows_its_error_in_the_window() {
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.world.toml"));
    h.get_by_label("Could not open the recording");
    h.get_by_label_contains("not an MCAP file");
}

/// A mistyped path, then a file that is no recording, typed over the lab at
/// frame 7 with a bookmark: the lab stays as it was (frame, bookmark, its
/// run, the session's last file), the error above it names the file, the
/// path field keeps the typo to correct, and "Dismiss" takes the error away.
#[test]
fn a_file_that_cannot_be_opened_leaves_the_recording_shown() {
    let mut h = harness();
    let lab = PathBuf::from("recordings/lab.mcap");
    open(&mut h, &lab);
    let shown = h.state().pipeline().unwrap().recording().clone();
    let run = h.state().params.last_run.clone().unwrap();
    h.state_mut().timeline.frame = 7;
    h.run();
    h.get_by_label("Bookmark this frame").click();
    h.run();
    assert_eq!(h.state().bookmarks.marks.len(), 1);
    for (typed, problem) in [
        ("recordings/lab.mcpa", "No such file"),
        (
            "../shared/data/independent/box4.world.toml",
            "not an MCAP file",
        ),
    ] {
        h.state_mut().top_bar.path_text = typed.into();
        h.get_by_label("Load path").click();
        wait_while(&mut h, |v| v.is_loading());
        let v = h.state();
        let p = v.pipeline().expect("the lab still shown");
        assert!(Arc::ptr_eq(p.recording(), &shown), "{typed}: not the lab");
        assert!(Arc::ptr_eq(v.params.last_run.as_ref().unwrap(), &run));
        assert_eq!(v.path.as_deref(), Some(lab.as_path()), "{typed}");
        assert_eq!(frame(&h), 7, "{typed}");
        let marks: Vec<usize> = v.bookmarks.marks.iter().map(|m| m.frame).collect();
        assert_eq!(marks, [7], "{typed}");
        assert_eq!(v.top_bar.path_text, typed);
        h.get_by_label("Could not open the recording:");
        h.get_by_label_contains(&format!("{typed}: {problem}"));
        h.get_by_label("(still showing recordings/lab.mcap)");
        let session = mirrorscope::app::Session::default().capture(h.state());
        assert_eq!(session.last_file.as_deref(), Some(lab.as_path()));
    }
    h.get_by_label("Dismiss").click();
    h.run();
    assert!(h.query_by_label("Could not open the recording:").is_none());
    assert!(h.state().load_error.is_none());
    assert!(drew_something(&h), "the map is no longer drawn");
}

/// In the dialog the window draws (titled `title`, just asked for): `hidden`
/// is not offered, `file` is chosen and opened.
fn choose_in_dialog(h: &mut Harness<'static, Viewer>, title: &str, hidden: &str, file: &str) {
    h.run();
    h.get_by_label_contains(title);
    assert!(
        h.query_by_label_contains(hidden).is_none(),
        "{hidden} offered"
    );
    h.get_by_label_contains(file).click();
    h.run();
    h.get_by_label("Open").click();
}

/// Without a desktop dialog (as on CI, a minimal desktop or Xvfb) "Open…"
/// draws its own, beside the file shown and offering only recordings; the
/// file chosen there opens. The parameter file's "..." does the same for
/// TOML files.
#[test]
fn open_chooses_a_recording_in_the_windows_own_dialog() {
    // egui_file's path and name fields carry no accessible name, so kittest's
    // accessibility check fails on its dialog; only this test shows it.
    let mut h = harness_checking_accessibility(false);
    open(&mut h, Path::new("recordings/lab.mcap"));
    h.state_mut().top_bar.picker.native = false;
    h.state_mut().params.picker.native = false;
    h.get_by_label("Open…").click();
    choose_in_dialog(
        &mut h,
        "Open recordings",
        "fleet-example.txt",
        "zhu_corridor.mcap",
    );
    wait_while(&mut h, |v| v.is_loading() || v.params.is_running());
    let shown = h.state().pipeline().unwrap().recording().source.clone();
    assert!(shown.ends_with("zhu_corridor.mcap"), "{shown}");
    assert!(h.query_by_label_contains("Open recordings").is_none());

    h.get_by_label("...").scroll_to_me();
    h.run();
    h.get_by_label("...").click();
    choose_in_dialog(&mut h, "Open parameters", "README.md", "Cargo.toml");
    h.run();
    let chosen = PathBuf::from(&h.state().params.file_text);
    assert_eq!(chosen.file_name().unwrap(), "Cargo.toml");
}

#[test]
fn main_view_snapshot() {
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    // The whole-recording run shows its result in the panel: wait for it, so the
    // image does not depend on timing.
    wait_while(&mut h, |v| v.params.is_running());
    h.state_mut().timeline.frame = 180;
    h.run();
    h.snapshot("viewer_corridor60_frame180");
}

/// The maps of Yang & Wang's corridor side by side at the end of the
/// recording: the raw laser map with the phantom room behind the mirror, and
/// the corrected map with the mirror and the window marked (the README's
/// screenshot of the maps).
#[test]
fn maps_side_by_side_snapshot() {
    let mut h = Harness::builder()
        .with_size((1400.0, 800.0))
        .with_max_steps(16)
        .wgpu_setup(headless_wgpu_setup())
        .build_ui_state(|ui, v: &mut Viewer| v.ui(ui), Viewer::new());
    open(&mut h, &shared("independent/yw_corridor.mcap"));
    let last = h.state().pipeline().unwrap().len() - 1;
    h.state_mut().timeline.frame = last;
    h.state_mut().maps.side_by_side = true;
    h.run();
    // Fit the whole map in view (the grid's image is part of what a fit covers).
    h.get_by_label("Fit").click();
    h.run();
    h.snapshot("viewer_yw_corridor_maps_side_by_side");
}

/// A file dropped on the window, as the windowing integration hands it to egui.
#[derive(Debug)]
struct Dropped(PathBuf);

impl egui::DroppedFile for Dropped {
    fn path(&self) -> &Path {
        &self.0
    }
    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

#[test]
fn dropping_a_file_on_the_window_opens_it() {
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    let yw = shared("independent/yw_corridor.mcap");
    h.input_mut()
        .dropped_files
        .push(std::sync::Arc::new(Dropped(yw.clone())));
    h.step();
    wait_while(&mut h, Viewer::is_loading);
    assert_eq!(h.state().path.as_deref(), Some(yw.as_path()));
    assert_eq!(h.state().pipeline().map(|p| p.len()), Some(465));
    assert_eq!(frame(&h), 0);
}

/// Drops the file at `path` on the window and waits for what it started.
fn drop_file(h: &mut Harness<'static, Viewer>, path: &Path) {
    h.input_mut()
        .dropped_files
        .push(std::sync::Arc::new(Dropped(path.to_path_buf())));
    h.step();
    wait_while(h, |v| {
        v.is_loading() || v.params.is_running() || v.compare.b.is_running()
    });
}

/// A parameter file dropped on the window loads into the set the sliders
/// edit and reruns it, the recording shown staying; a TOML file that holds
/// no parameters says so under the parameter file's field and changes
/// nothing. (It was opened as a recording: "not an MCAP file".)
#[test]
fn dropping_a_parameter_file_loads_it() {
    let mut h = harness();
    let lab = PathBuf::from("recordings/lab.mcap");
    open(&mut h, &lab);
    let shown = h.state().pipeline().unwrap().recording().clone();
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, threshold: f32| {
        let mut p = mirrorscope::pipeline::Params::default();
        p.zhu.intensity_threshold = threshold;
        let file = dir.path().join(name);
        mirrorscope::io::write_params_file(&p, &file).unwrap();
        file
    };
    let a_file = write("a.toml", 240.0);
    drop_file(&mut h, &a_file);
    let v = h.state();
    assert_eq!(v.params.params.zhu.intensity_threshold, 240.0);
    let run = v.params.last_run.as_ref().expect("a run");
    assert_eq!(
        run.params, v.params.params,
        "not rerun with the file's parameters"
    );
    assert!(Arc::ptr_eq(v.pipeline().unwrap().recording(), &shown));
    assert_eq!(v.path.as_deref(), Some(lab.as_path()));
    assert!(v.load_error.is_none(), "{:?}", v.load_error);
    assert_eq!(v.params.file_text, a_file.display().to_string());
    h.get_by_label(&format!("loaded {}", a_file.display()));

    // A world file is no parameter file.
    let world = Path::new("assets/worlds/lab.toml");
    drop_file(&mut h, world);
    let v = h.state();
    assert_eq!(v.params.params.zhu.intensity_threshold, 240.0);
    assert!(Arc::ptr_eq(v.pipeline().unwrap().recording(), &shown));
    assert!(v.load_error.is_none(), "{:?}", v.load_error);
    let status = v.params.file_status.clone().unwrap();
    assert!(status.starts_with("assets/worlds/lab.toml: "), "{status}");

    // While the sliders edit B, B takes it.
    h.state_mut().compare.enabled = true;
    h.state_mut().compare.editing_b = true;
    h.run();
    drop_file(&mut h, &write("b.toml", 230.0));
    let v = h.state();
    assert_eq!(v.compare.b.params.zhu.intensity_threshold, 230.0);
    assert_eq!(v.params.params.zhu.intensity_threshold, 240.0);
    // B's Undo takes the file back; A's history still holds its own file.
    h.get_by_label("Undo").scroll_to_me();
    h.run();
    h.get_by_label("Undo").click();
    h.run();
    let v = h.state();
    assert_eq!(v.compare.b.params.zhu.intensity_threshold, 250.0);
    assert!(!v.compare.b.history.can_undo());
    assert!(v.params.history.can_undo(), "A's dropped file");
    // "B = A" is B's edit too.
    h.get_by_label("Compare").click();
    h.run();
    h.get_by_label("B = A").click();
    h.run();
    assert_eq!(h.state().compare.b.params.zhu.intensity_threshold, 240.0);
    h.get_by_label("Undo").click();
    h.run();
    assert_eq!(h.state().compare.b.params.zhu.intensity_threshold, 250.0);
}

/// Steps the harness until the simulate panel's background work is done.
fn wait_for_simulation(h: &mut Harness<'static, Viewer>) {
    wait_while(h, |v| v.simulate.is_busy());
}

#[test]
fn replay_through_the_model_draws_the_simulated_scan() {
    use mirrorscope::view::{LayerKind, Shape};
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    h.get_by_label("Replay through the model").scroll_to_me();
    h.run();
    h.get_by_label("Replay through the model").click();
    wait_for_simulation(&mut h);
    let replay = h.state().simulate.replay.clone().expect("a replay");
    assert_eq!(replay.sims.len(), 399);
    // corridor60 was made by an independent simulator of the same default model.
    assert!(replay.agreement.within_5cm > 0.98, "{:?}", replay.agreement);
    h.get_by_label_contains("of both-return beams within 5 cm");
    let layer = h
        .state()
        .map
        .last_list
        .layer(LayerKind::Simulated)
        .expect("simulated layer drawn");
    let Shape::Points { positions, .. } = &layer.shapes[0] else {
        panic!("points expected")
    };
    assert!(
        positions.len() > 500,
        "{} simulated returns",
        positions.len()
    );
    // Hiding the layer hides it.
    h.get_by_label("simulated").scroll_to_me();
    h.run();
    h.get_by_label("simulated").click();
    h.run();
    assert!(
        h.state()
            .map
            .last_list
            .layer(LayerKind::Simulated)
            .is_none()
    );
}

/// The frames of the bookmarks shown.
fn bookmarked(h: &Harness<'static, Viewer>) -> Vec<usize> {
    h.state().bookmarks.marks.iter().map(|m| m.frame).collect()
}

/// Bookmarks frame `frame` as a user would.
fn bookmark(h: &mut Harness<'static, Viewer>, frame: usize) {
    h.state_mut().timeline.frame = frame;
    h.run();
    h.get_by_label("Bookmark this frame").scroll_to_me();
    h.run();
    h.get_by_label("Bookmark this frame").click();
    h.run();
}

/// A simulated run is another recording: it opens with none of the file's
/// bookmarks or laser calibration, keeps its own when a file then fails to
/// open, and the file gets its own back when it opens again.
#[test]
fn simulate_a_new_run_opens_it() {
    let mut h = harness();
    let corridor = Path::new("recordings/zhu_corridor.mcap");
    open(&mut h, corridor);
    bookmark(&mut h, 7);
    h.state_mut().params.params.laser.mount_yaw_deg = 1.5;
    h.run();
    // The button sits low in the side panel: scroll to it as a user would.
    h.get_by_label("Simulate a new run").scroll_to_me();
    h.run();
    h.get_by_label("Simulate a new run").click();
    wait_for_simulation(&mut h);
    assert!(
        h.state().simulate.message.is_none(),
        "{:?}",
        h.state().simulate.message
    );
    let p = h.state().pipeline().expect("the new run is shown").clone();
    assert!(
        p.recording().source.starts_with("simulated zhu_corridor"),
        "{}",
        p.recording().source
    );
    // The scene's own trajectory: the same number of sweeps as the bundled recording.
    assert_eq!(p.len(), 508);
    assert!(p.recording().world.is_some());
    assert!(bookmarked(&h).is_empty(), "{:?}", bookmarked(&h));
    assert_eq!(h.state().params.params.laser.mount_yaw_deg, 0.0);

    bookmark(&mut h, 3);
    h.state_mut().top_bar.path_text = "recordings/zhu_corridor.mcpa".into();
    h.get_by_label("Load path").click();
    wait_while(&mut h, |v| v.is_loading());
    let shown = h.state().pipeline().expect("the run still shown").clone();
    assert!(Arc::ptr_eq(shown.recording(), p.recording()), "not the run");
    assert_eq!(bookmarked(&h), [3]);
    h.get_by_label("(still showing the simulated run)");

    open(&mut h, corridor);
    assert_eq!(bookmarked(&h), [7]);
    assert_eq!(frame(&h), 7);
    assert_eq!(h.state().params.params.laser.mount_yaw_deg, 1.5);
}

/// The colours of the Zhu segments drawn in `list`.
fn segment_colors(list: &mirrorscope::view::DrawList) -> Vec<mirrorscope::view::Color> {
    use mirrorscope::view::{LayerKind, Shape};
    match list.layer(LayerKind::ZhuSegments).map(|l| &l.shapes[0]) {
        Some(Shape::Segments { colors, .. }) => colors.clone(),
        _ => Vec::new(),
    }
}

#[test]
fn a_zhu_segment_the_sweeps_edge_may_have_cut_is_drawn_dimmed() {
    let mut h = harness();
    open(&mut h, Path::new("recordings/yw_corridor.mcap"));
    // Frame 260: the robot drives past the mirror, which lies at the first
    // beam of its 180-degree sweep (-90 deg): the strong beams are 0..3, cut
    // by the sweep's edge, and the fused tracker leaves the segment out.
    h.state_mut().timeline.frame = 260;
    h.run();
    let list = h.state().map.last_list.clone();
    assert_eq!(
        segment_colors(&list),
        [mirrorscope::view::Color::ZHU_SEGMENT_AT_EDGE]
    );
}

#[test]
fn zhu_steps_are_drawn_as_layers_on_a_mirror_frame() {
    use mirrorscope::view::{LayerKind, Shape};
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    // Frame 180: the laser stands over the mirror and hits it head on.
    h.state_mut().timeline.frame = 180;
    h.run();
    let list = h.state().map.last_list.clone();
    let points = |kind| match list.layer(kind).map(|l| &l.shapes[0]) {
        Some(Shape::Points { positions, .. }) => positions.clone(),
        _ => Vec::new(),
    };
    let beams = points(LayerKind::ZhuBeams);
    assert_eq!(beams.len(), 1, "one detection point");
    // It lies on the mirror (y = 0, x in 6.0 .. 6.6).
    assert!(
        beams[0][1].abs() < 0.03 && beams[0][0] > 6.0 && beams[0][0] < 6.6,
        "{:?}",
        beams[0]
    );
    assert!(points(LayerKind::ZhuIntersections).len() > 10);
    assert!(
        list.layer(LayerKind::ZhuSegments).is_some() && list.layer(LayerKind::ZhuLines).is_some()
    );
    // Its run of strong beams (178..182 of 720) lies far from the sweep's
    // edges: the segment is drawn as a tracker observation.
    assert_eq!(
        segment_colors(&list),
        [mirrorscope::view::Color::ZHU_SEGMENT]
    );
    assert!(
        list.layer(LayerKind::ZhuPairs).is_none(),
        "pairs are off by default"
    );
    // Frame 0 sees no mirror head on: no detection point.
    h.state_mut().timeline.frame = 0;
    h.run();
    let beams = match h
        .state()
        .map
        .last_list
        .layer(LayerKind::ZhuBeams)
        .map(|l| &l.shapes[0])
    {
        Some(Shape::Points { positions, .. }) => positions.len(),
        _ => 0,
    };
    assert_eq!(beams, 0);
}

#[test]
fn the_intensity_slider_reruns_the_frame_and_the_recording() {
    use egui::accesskit::Role;
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    wait_while(&mut h, |v| v.params.is_running());
    let first = h
        .state()
        .params
        .last_run
        .clone()
        .expect("a run after loading");
    assert_eq!(first.report.mirrors.len(), 1);
    h.state_mut().timeline.frame = 180;
    h.run();
    let count = |h: &Harness<'static, Viewer>| {
        let p = h.state().pipeline().unwrap().clone();
        let d = p.frame(180).unwrap();
        d.zhu
            .iter()
            .map(|z| z.detection.run.1 - z.detection.run.0 + 1)
            .sum::<usize>()
    };
    let before = count(&h);
    h.get_by_label(&format!(
        "beams above the threshold on this frame: {before}"
    ));
    h.get_by_role_and_label(Role::Slider, "intensity threshold")
        .set_value_accesskit(110.0);
    h.run();
    assert_eq!(h.state().params.params.zhu.intensity_threshold, 110.0);
    let after = count(&h);
    assert!(
        after > before,
        "a lower threshold lets more beams through: {before} -> {after}"
    );
    h.get_by_label(&format!("beams above the threshold on this frame: {after}"));
    // The whole recording reruns in the background with the new threshold.
    wait_while(&mut h, |v| v.params.is_running());
    let rerun = h.state().params.last_run.clone().unwrap();
    assert_eq!(rerun.params.zhu.intensity_threshold, 110.0);
    assert!(!Arc::ptr_eq(&rerun, &first));
}

#[test]
fn yang_wang_gaps_are_drawn_verified_or_rejected() {
    use mirrorscope::view::{Color, LayerKind, Shape};
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    let p = h.state().pipeline().unwrap().clone();
    // The first frame with a gap verified as a mirror.
    let frame = (0..p.len())
        .find(|&i| p.frame(i).unwrap().yang_wang.iter().any(|c| c.is_mirror))
        .expect("a verified gap");
    h.state_mut().timeline.frame = frame;
    h.run();
    let list = h.state().map.last_list.clone();
    let Some(Shape::Segments { colors, .. }) = list.layer(LayerKind::YwGaps).map(|l| &l.shapes[0])
    else {
        panic!("no gap layer on frame {frame}");
    };
    assert!(colors.contains(&Color::YW_VERIFIED), "frame {frame}");
    let Some(Shape::Points { positions, .. }) =
        list.layer(LayerKind::YwRestored).map(|l| &l.shapes[0])
    else {
        panic!("no restored points on frame {frame}");
    };
    // Restored points land inside the corridor (0 <= y <= 2), not in the phantom room below it.
    assert!(!positions.is_empty());
    assert!(
        positions.iter().filter(|q| q[1] > -0.05).count() * 10 >= positions.len() * 9,
        "{positions:?}"
    );
    // The side panel lists the frame's gaps with their likelihood and verdict,
    // checked against the map built so far once the whole-recording run is in.
    wait_while(&mut h, |v| v.params.is_running());
    open_section(&mut h, "Yang & Wang gaps");
    h.get_by_label_contains("checked against this scan and the map built before this frame");
    let c = p
        .frame(frame)
        .unwrap()
        .yang_wang
        .iter()
        .find(|c| c.is_mirror)
        .unwrap()
        .clone();
    h.get_by_label_contains(&format!(
        "beams {}-{}: {} restored, likelihood {:.2}",
        c.gap.i,
        c.gap.j,
        c.restored.len(),
        c.likelihood
    ));
    assert!(
        h.state()
            .pipeline()
            .unwrap()
            .frame(frame)
            .unwrap()
            .asked_map
    );
}

/// Opens the side panel's section `name` (collapsed by default).
fn open_section(h: &mut Harness<'static, Viewer>, name: &str) {
    h.get_by_label(name).scroll_to_me();
    h.run();
    h.get_by_label(name).click();
    h.run();
}

#[test]
fn the_side_panel_tells_what_became_of_a_frames_detections() {
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    let run = h.state().params.last_run.clone().unwrap();
    assert_eq!(run.report.mirrors.len(), 1);
    let mirror = run.report.mirrors[0].clone();
    // At the frame the mirror was confirmed, the run's story says so.
    h.state_mut().timeline.frame = mirror.confirmed_frame;
    h.run();
    open_section(&mut h, "The run at this frame");
    h.get_by_label("the fused run over the whole recording");
    h.get_by_label(&format!("mirror #{} confirmed here", mirror.id));
    let updated = format!("updated mirror #{}", mirror.id);
    assert!(
        h.query_all_by_label_contains(&updated).count() >= 1,
        "no observation of frame {} updated the mirror",
        mirror.confirmed_frame
    );
    // A frame with none of the mirror's observations says so too.
    h.state_mut().timeline.frame = 0;
    h.run();
    h.get_by_label("no observation on this frame");
    assert!(h.query_by_label_contains(&updated).is_none());
    // Zhu's detection points: the frame with the most beams above the
    // threshold names its run and its segment.
    let p = h.state().pipeline().unwrap().clone();
    let frame = (0..p.len())
        .find(|&i| p.frame(i).unwrap().zhu.iter().any(|d| d.segment.is_some()))
        .expect("a frame with a Zhu segment");
    h.state_mut().timeline.frame = frame;
    h.run();
    open_section(&mut h, "Zhu detection points");
    let d = p.frame(frame).unwrap().zhu[0].clone();
    let start = format!(
        "beam {} (beams {}-{} above 250)",
        d.detection.beam, d.detection.run.0, d.detection.run.1
    );
    let text = h
        .get_by_label_contains(&start)
        .accesskit_node()
        .value()
        .unwrap_or_default();
    assert!(text.contains(": segment "), "{text}");
}

/// hidden_none's second mirror seen head on from 5 m (frame 88): its
/// reflection points lie 4.4 cm apart, wider than d_limit. The cluster joins
/// them within 1.5 beam spacings; the slider at 0 leaves the paper's d_limit
/// alone, and the frame loses its segment, as the side panel says.
#[test]
fn the_beam_spacing_slider_decides_whether_a_far_mirror_has_a_segment() {
    use egui::accesskit::Role;
    let mut h = harness();
    open(&mut h, &shared("independent/hidden_none.mcap"));
    h.state_mut().timeline.frame = 88;
    h.run();
    let segments = |h: &Harness<'static, Viewer>| {
        let p = h.state().pipeline().unwrap().clone();
        let d = p.frame(88).unwrap();
        (
            d.zhu.len(),
            d.zhu.iter().filter(|z| z.segment.is_some()).count(),
        )
    };
    assert_eq!(segments(&h), (1, 1));
    open_section(&mut h, "Zhu detection points");
    h.get_by_label_contains(": segment 0.4");
    h.get_by_role_and_label(Role::Slider, "d_limit (beam spacings)")
        .set_value_accesskit(0.0);
    h.run();
    assert_eq!(h.state().params.params.zhu.d_limit_beams, 0.0);
    assert_eq!(segments(&h), (1, 0));
    h.get_by_label_contains("no segment: no reflection point within reach");
}

#[test]
fn the_detector_selector_reruns_the_recording_with_that_detector() {
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    wait_while(&mut h, |v| v.params.is_running());
    let first = h.state().params.last_run.clone().unwrap();
    assert_eq!(first.report.detector, "fused");
    for name in ["yang-wang", "zhu", "fused"] {
        h.get_by_label(name).scroll_to_me();
        h.get_by_label(name).click();
        h.run();
        wait_while(&mut h, |v| v.params.is_running());
        let run = h.state().params.last_run.clone().unwrap();
        assert_eq!(run.report.detector, name);
        // The corridor's one mirror, whichever detector.
        assert_eq!(run.report.mirrors.len(), 1, "{name}");
        h.get_by_label_contains(&format!("{name}: 1 mirror(s)"));
    }
}

/// Clicks the middle of mirror `id`, lying between `ends`, which selects it.
fn click_mirror(h: &mut Harness<'static, Viewer>, id: usize, [a, b]: [[f64; 2]; 2]) {
    let mid = h
        .state()
        .map
        .screen_pos([(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0]);
    click_at(h, mid);
    assert_eq!(h.state().plots.selected.map(|s| s.id), Some(id));
}

/// Goes to `frame`, clicks the first mirror known by then on the map, and
/// gives what the run's report says of it.
fn click_the_first_known_mirror(
    h: &mut Harness<'static, Viewer>,
    frame: usize,
) -> mirrorscope::pipeline::ReportMirror {
    h.state_mut().timeline.frame = frame;
    h.run();
    let (id, ends) = h.state().params.known_mirrors(frame)[0];
    click_mirror(h, id, ends);
    h.run();
    last_run(h)
        .report
        .mirrors
        .iter()
        .find(|m| m.id == id)
        .cloned()
        .expect("the clicked mirror is reported")
}

/// A press and release at `pos`, as the windowing integration reports a click.
fn click_at(h: &mut Harness<'static, Viewer>, pos: egui::Pos2) {
    h.hover_at(pos);
    h.run();
    for pressed in [true, false] {
        h.input_mut().events.push(egui::Event::PointerButton {
            pos,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        });
        h.run();
    }
}

#[test]
fn clicking_a_confirmed_mirror_shows_its_history() {
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    wait_while(&mut h, |v| v.params.is_running());
    h.state_mut().timeline.frame = 300;
    h.run();
    let known = h.state().params.known_mirrors(300);
    assert_eq!(
        known.len(),
        1,
        "the corridor's mirror is known by frame 300"
    );
    let (id, [a, b]) = known[0];
    // Half a metre off the mirror nothing is selected; on its middle it is.
    let off = h.state().map.screen_pos([(a[0] + b[0]) / 2.0, a[1] + 0.5]);
    click_at(&mut h, off);
    assert_eq!(h.state().plots.selected, None);
    click_mirror(&mut h, id, [a, b]);
    assert_eq!(h.state().plots.tab, mirrorscope::app::PlotTab::Mirror);
    // Marked on the map from the next paint on.
    h.run();
    assert_eq!(h.state().map.marked, Some((id, [a, b])));
    // The fused track's history: its observations by evidence, judged a mirror.
    h.get_by_label_contains(&format!("mirror #{id}:"));
    let evidence = h.get_by_label_contains("evidence:");
    let text = format!("{evidence:?}");
    assert!(text.contains("Mirror"), "{text}");
}

/// A click on a plot over frames goes to the frame under it: the middle of
/// the per-frame plot (whose x axis spans the recording with equal margins)
/// is the middle frame, its left and right edges the first and last frames;
/// on a mirror's history, a frame of the mirror's life.
#[test]
fn a_click_on_a_plot_over_frames_goes_to_that_frame() {
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    let len = h.state().pipeline().map_or(0, |p| p.len());
    assert_eq!(len, 399);
    h.get_by_label("per frame").click();
    h.run();
    let plot = h
        .get_by_label("observations per frame (click: go to a frame)")
        .rect();
    click_at(&mut h, plot.center());
    let middle = frame(&h);
    assert!(
        middle.abs_diff(199) <= 2,
        "the middle went to frame {middle}"
    );
    click_at(&mut h, plot.left_center() + egui::vec2(2.0, 0.0));
    assert_eq!(frame(&h), 0);
    click_at(&mut h, plot.right_center() - egui::vec2(2.0, 0.0));
    assert_eq!(frame(&h), 398);
    // The timing plot beside it too, a quarter of the way along.
    let timing = h
        .get_by_label("detect and track time per frame (click: go to a frame)")
        .rect();
    click_at(&mut h, timing.lerp_inside(egui::vec2(0.25, 0.5)));
    let quarter = frame(&h);
    assert!(
        quarter > 60 && quarter < 140,
        "a quarter went to frame {quarter}"
    );
    // A drag pans the plot and goes nowhere.
    let at = frame(&h);
    h.drag_at(plot.center());
    h.run();
    h.hover_at(plot.center() + egui::vec2(80.0, 0.0));
    h.run();
    h.drop_at(plot.center() + egui::vec2(80.0, 0.0));
    h.run();
    assert_eq!(frame(&h), at, "a drag is not a click");

    // The clicked mirror's history, from the last frame: its uncertainty
    // over its own frames.
    let clicked = click_the_first_known_mirror(&mut h, 398);
    let (id, life) = (clicked.id, (clicked.first_frame, clicked.last_frame));
    let sigma = h
        .get_by_label("uncertainty per frame (click: go to a frame)")
        .rect();
    // Low in the plot: its legend covers the top of a narrow column.
    let low = sigma.lerp_inside(egui::vec2(0.5, 0.92));
    click_at(&mut h, low);
    let went = frame(&h);
    assert!(
        (life.0..=life.1).contains(&went) && went.abs_diff((life.0 + life.1) / 2) <= 40,
        "went to frame {went}, the mirror lives over {life:?}"
    );
    // The plot keeps its scale (the last frame, outside the mirror's life,
    // did not stretch it): the same spot is the same frame.
    click_at(&mut h, low);
    assert_eq!(frame(&h), went);
    // Its observations in (alpha, rho), crowded about the estimate in the
    // plot's middle: a click there goes to the frame of the one clicked.
    h.state_mut().timeline.frame = 398;
    h.run();
    let cloud = h
        .get_by_label("observations in (alpha, rho) (click one: go to its frame)")
        .rect();
    click_at(&mut h, cloud.center());
    let observed = frame(&h);
    assert!(
        observed != 398 && (life.0..=life.1).contains(&observed),
        "went to frame {observed}, the mirror lives over {life:?}"
    );
    let track = match &last_run(&h).run.map {
        mirrorscope::pipeline::RunMap::Tracks(map) => map.find(id).cloned(),
        _ => None,
    };
    let track = track.expect("the fused run tracks the mirror");
    assert!(
        track.history.iter().any(|s| s.frame == observed),
        "frame {observed} holds one of its observations"
    );
}

/// The history shown is of the mirror lying where the clicked one lay: a
/// rerun numbers its mirrors afresh, so the clicked id may name another
/// mirror (or none) in it. Another recording drops the selection.
#[test]
fn the_mirror_history_follows_the_mirror_clicked_not_its_old_id() {
    use mirrorscope::app::SelectedMirror;
    let mut h = harness();
    open(&mut h, Path::new("recordings/lab.mcap"));
    let last = h.state().pipeline().unwrap().len() - 1;
    h.state_mut().timeline.frame = last;
    h.run();
    let known = h.state().params.known_mirrors(last);
    assert_eq!(known.len(), 2, "the lab's two mirrors: {known:?}");
    let [(a, a_ends), (b, _)] = [known[0], known[1]];
    let mid = |e: [[f64; 2]; 2]| [(e[0][0] + e[1][0]) / 2.0, (e[0][1] + e[1][1]) / 2.0];
    let at = h.state().map.screen_pos(mid(a_ends));
    click_at(&mut h, at);
    assert_eq!(
        h.state().plots.selected,
        Some(SelectedMirror {
            id: a,
            ends: a_ends
        })
    );
    h.get_by_label_contains(&format!("mirror #{a}:"));
    // As after a rerun that gave the clicked mirror's id to the other one:
    // the history is still the clicked mirror's, under its id in this run.
    h.state_mut().plots.selected = Some(SelectedMirror {
        id: b,
        ends: a_ends,
    });
    h.run();
    h.get_by_label_contains(&format!("mirror #{a}:"));
    assert!(
        h.query_by_label_contains(&format!("mirror #{b}:"))
            .is_none()
    );
    assert_eq!(h.state().plots.selected.map(|s| s.id), Some(a));
    // And one no mirror of the run lies under: said so.
    let away = a_ends.map(|p| [p[0], p[1] + 2.0]);
    h.state_mut().plots.selected = Some(SelectedMirror { id: a, ends: away });
    h.run();
    h.get_by_label_contains("no mirror of this run lies where the one clicked did");
    // Another recording: nothing selected.
    open(&mut h, &shared("independent/corridor60.mcap"));
    assert_eq!(h.state().plots.selected, None);
    h.get_by_label_contains("click a confirmed mirror on the map");
}

/// The line picked stays with its recording: another file opened shows
/// none, the first opened again has it picked again (marked, its history
/// told), and so has the next session, which keeps the plots' tab too.
#[test]
fn the_line_picked_is_picked_again_when_its_recording_opens_again() {
    use mirrorscope::app::{PlotTab, SelectedMirror, Session};
    let lab = Path::new("recordings/lab.mcap");
    let mut h = harness();
    open(&mut h, lab);
    let last = h.state().pipeline().unwrap().len() - 1;
    h.state_mut().timeline.frame = last;
    h.run();
    let (id, ends) = h.state().params.known_mirrors(last)[0];
    click_mirror(&mut h, id, ends);
    let picked = Some(SelectedMirror { id, ends });
    open(&mut h, &shared("independent/corridor60.mcap"));
    assert_eq!(h.state().plots.selected, None);
    h.get_by_label_contains("click a confirmed mirror on the map");
    open(&mut h, lab);
    assert_eq!(h.state().plots.selected, picked);
    h.run();
    assert_eq!(h.state().map.marked, Some((id, ends)));
    h.get_by_label_contains(&format!("mirror #{id}:"));
    // The next session: the viewer starts with the file's session, then opens the lab.
    let toml = toml::to_string(&Session::default().capture(h.state())).unwrap();
    assert!(toml.contains("plots_tab = \"mirror_history\""), "{toml}");
    let saved: Session = toml::from_str(&toml).unwrap();
    let mut next = harness();
    saved.apply(next.state_mut());
    assert_eq!(next.state().plots.tab, PlotTab::Mirror);
    open(&mut next, lab);
    assert_eq!(next.state().plots.selected, picked);
    assert!(!next.state().plots.selected_in_b);
    next.state_mut().timeline.frame = last;
    next.run();
    assert_eq!(next.state().map.marked, Some((id, ends)));
    next.get_by_label_contains(&format!("mirror #{id}:"));
}

/// The lab's fused run tracks lines the report leaves out: the table lists
/// them all, goes to the frame a line was dropped at, and shows its history.
#[test]
fn the_tracks_table_lists_every_line_and_goes_to_where_one_was_dropped() {
    use mirrorscope::pipeline::TrackFate;
    let mut h = harness();
    open(&mut h, Path::new("recordings/lab.mcap"));
    let run = h
        .state()
        .params
        .last_run
        .clone()
        .expect("a run after loading");
    let reported = run.report.mirrors.len() + run.report.windows.len();
    assert!(
        run.tracks.tracks.len() > reported,
        "lines left out of the report"
    );
    h.get_by_label("all tracks").click();
    h.run();
    h.get_by_label_contains(&format!("{} lines tracked: ", run.tracks.tracks.len()));
    for t in &run.tracks.tracks {
        h.get_by_label(&t.words);
    }
    // The first line dropped while tentative: its button goes to its drop.
    let dropped = run
        .tracks
        .tracks
        .iter()
        .find(|t| matches!(t.fate, TrackFate::DroppedUnconfirmed { .. }))
        .expect("a line dropped unconfirmed");
    let TrackFate::DroppedUnconfirmed { frame: at } = dropped.fate else {
        unreachable!()
    };
    assert_ne!(frame(&h), at);
    let label = format!("frame {at}");
    let go = h.get_all_by_label(&label).next().expect("its frame button");
    go.click();
    h.run();
    assert_eq!(frame(&h), at);
    // "Next change" stops there too (the bookmarks panel and the timeline say it).
    let said = format!(
        "track #{} dropped, unseen before it was confirmed",
        dropped.id
    );
    assert!(h.get_all_by_label_contains(&said).next().is_some());
    h.get_by_label(&format!("history #{}", dropped.id)).click();
    h.run();
    assert_eq!(h.state().plots.tab, mirrorscope::app::PlotTab::Mirror);
    h.get_by_label_contains(&format!(
        "not reported: track #{}, dropped at frame {at}: unseen before it was confirmed",
        dropped.id
    ));
    let n = dropped.observations;
    let observed = if n == 1 {
        "1 observation,".to_string()
    } else {
        format!("{n} observations,")
    };
    h.get_by_label_contains(&format!(
        " m, {observed} frames {}-{}",
        dropped.first_frame, dropped.last_frame
    ));
    // Only the unreported: the reported mirrors' rows are gone.
    h.get_by_label("all tracks").click();
    h.run();
    let first_mirror = run.report.mirrors[0].id;
    h.get_by_label(&format!("history #{first_mirror}"));
    h.get_by_label("only the unreported").click();
    h.run();
    assert!(
        h.query_by_label(&format!("history #{first_mirror}"))
            .is_none()
    );
    h.get_by_label(&format!("history #{}", dropped.id));
}

/// A click on a header orders the lab's lines by that column: most
/// observations first, then longest first, then back by id.
#[test]
fn the_tracks_table_orders_its_lines_by_the_header_clicked() {
    use egui::accesskit::Role;
    let mut h = harness();
    open(&mut h, Path::new("recordings/lab.mcap"));
    let run = h.state().params.last_run.clone().expect("a run");
    h.get_by_label("all tracks").click();
    h.run();
    // The ids from top to bottom, as drawn.
    let drawn = |h: &Harness<'static, Viewer>| -> Vec<usize> {
        let mut rows: Vec<(f32, usize)> = run
            .tracks
            .tracks
            .iter()
            .map(|t| (h.get_by_label(&format!("#{}", t.id)).rect().top(), t.id))
            .collect();
        rows.sort_by(|a, b| a.0.total_cmp(&b.0));
        rows.into_iter().map(|(_, id)| id).collect()
    };
    let by_id: Vec<usize> = run.tracks.tracks.iter().map(|t| t.id).collect();
    assert_eq!(drawn(&h), by_id);
    h.get_by_role_and_label(Role::Button, "observations")
        .click();
    h.run();
    let shown = drawn(&h);
    let observations = |id: usize| {
        run.tracks
            .tracks
            .iter()
            .find(|t| t.id == id)
            .unwrap()
            .observations
    };
    assert!(
        shown
            .windows(2)
            .all(|w| observations(w[0]) >= observations(w[1])),
        "{shown:?}"
    );
    assert_ne!(
        shown, by_id,
        "the lab's lines are not numbered by observations"
    );
    h.get_by_role_and_label(Role::Button, "length").click();
    h.run();
    let shown = drawn(&h);
    let length = |id: usize| {
        let t = run.tracks.tracks.iter().find(|t| t.id == id).unwrap();
        (t.end[0] - t.start[0]).hypot(t.end[1] - t.start[1])
    };
    assert!(
        shown.windows(2).all(|w| length(w[0]) >= length(w[1])),
        "{shown:?}"
    );
    h.get_by_role_and_label(Role::Button, "line").click();
    h.run();
    assert_eq!(drawn(&h), by_id);
}

/// A line named in the tracks table is marked on the map and brought into
/// view: the lab's first line dropped unconfirmed, with the camera left far
/// from it at a close zoom. A click on nothing drops the mark.
#[test]
fn a_line_named_in_the_tracks_table_is_marked_on_the_map_and_brought_into_view() {
    use mirrorscope::pipeline::TrackFate;
    use mirrorscope::view::{Camera, Color};
    let mut h = harness();
    open(&mut h, Path::new("recordings/lab.mcap"));
    let run = h.state().params.last_run.clone().expect("a run");
    let line = run
        .tracks
        .tracks
        .iter()
        .find(|t| matches!(t.fate, TrackFate::DroppedUnconfirmed { .. }))
        .expect("a line dropped unconfirmed")
        .clone();
    let ends = [line.start, line.end];
    let mid = [
        (ends[0][0] + ends[1][0]) / 2.0,
        (ends[0][1] + ends[1][1]) / 2.0,
    ];
    // 300 px/m, 50 m away: the whole lab is off screen.
    h.state_mut().map.camera = Camera {
        center: [mid[0] + 50.0, mid[1]],
        px_per_m: 300.0,
    };
    h.get_by_label("all tracks").click();
    h.run();
    assert_eq!(h.state().map.marked, None);
    let at = mirrorscope::app::fate_frame(&line);
    h.get_all_by_label(&format!("frame {at}"))
        .next()
        .expect("its frame button")
        .click();
    h.run();
    h.run();
    assert_eq!(frame(&h), at);
    assert_eq!(h.state().map.marked, Some((line.id, ends)));
    assert_eq!(h.state().plots.tab, mirrorscope::app::PlotTab::Tracks);
    // In view, its zoom kept unless the line is too long for it.
    let map = &h.state().map;
    let rect = map.last_rect;
    for p in ends {
        assert!(rect.contains(map.screen_pos(p)), "{p:?} off {rect:?}");
    }
    let length = ((ends[1][0] - ends[0][0]).powi(2) + (ends[1][1] - ends[0][1]).powi(2)).sqrt();
    if length * 300.0 < 0.8 * rect.height().min(rect.width()) as f64 {
        assert_eq!(map.camera.px_per_m, 300.0);
    }
    // Drawn: the middle of the line has the selection's colour.
    let ppp = h.ctx.pixels_per_point();
    let pixel_at = |h: &mut Harness<'static, Viewer>, p: [f64; 2]| {
        let s = h.state().map.screen_pos(p);
        let image = h.render().expect("rendered");
        let px = image.get_pixel((s.x * ppp) as u32, (s.y * ppp) as u32).0;
        [px[0], px[1], px[2]]
    };
    let selected = Color::SELECTED.0;
    let near = |a: [u8; 3]| (0..3).all(|i| a[i].abs_diff(selected[i]) <= 12);
    let drawn = pixel_at(&mut h, mid);
    assert!(near(drawn), "{drawn:?} at the line's middle");
    // Exported and copied as a command, the mark goes with the view.
    let dir = tempfile::tempdir().unwrap();
    h.state_mut().export_dir = dir.path().to_path_buf();
    let cmd = copy_snapshot_command(&mut h);
    assert!(cmd.contains(&format!(" --mark {}", line.id)), "{cmd}");
    let png = dir.path().join(format!("lab_frame{at:06}.png"));
    let exported = export_view(&mut h, &png);
    let image = image::load_from_memory(&exported).unwrap().to_rgba8();
    let s = h.state().map.screen_pos(mid) - h.state().map.last_rect.min;
    let px = image.get_pixel(s.x.round() as u32, s.y.round() as u32).0;
    assert!(near([px[0], px[1], px[2]]), "{px:?} in the export");
    assert_eq!(run_copied(&cmd, &png), exported);
    // A click on nothing (the view's corner) drops the mark and the selection.
    let corner = rect.left_top() + egui::vec2(6.0, 6.0);
    click_at(&mut h, corner);
    assert_eq!(h.state().map.marked, None);
    assert_eq!(h.state().plots.selected, None);
    let after = pixel_at(&mut h, mid);
    assert!(!near(after), "{after:?} still drawn");
    // Its history button marks it again and shows the history.
    h.get_by_label(&format!("history #{}", line.id)).click();
    h.run();
    h.run();
    assert_eq!(h.state().map.marked, Some((line.id, ends)));
    assert_eq!(h.state().plots.tab, mirrorscope::app::PlotTab::Mirror);
}

#[test]
fn the_intensity_plot_names_the_beams_above_the_threshold() {
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    h.state_mut().timeline.frame = 180;
    h.run();
    let above = h
        .state()
        .pipeline()
        .unwrap()
        .frame(180)
        .unwrap()
        .beams
        .iter()
        .filter(|b| b.intensity.is_some_and(|i| i > 250.0))
        .count();
    assert!(above > 0);
    h.get_by_label(&format!("frame 180: {above} beams above the threshold 250"));
    // The per-frame and evaluation tabs once the run is in.
    wait_while(&mut h, |v| v.params.is_running());
    h.get_by_label("evaluation").click();
    h.run();
    h.get_by_label_contains("fused: 1 confirmed mirror(s)");
    h.get_by_label("length accuracy");
}

#[test]
fn the_fused_run_draws_the_window_and_the_mirror_with_its_band() {
    use mirrorscope::view::{Color, LayerKind, Shape};
    let mut h = harness();
    open(
        &mut h,
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("recordings/yw_corridor.mcap"),
    );
    wait_while(&mut h, |v| v.params.is_running());
    let last = h.state().pipeline().unwrap().len() - 1;
    h.state_mut().timeline.frame = last;
    h.run();
    let list = h.state().map.last_list.clone();
    let layer = list
        .layer(LayerKind::MirrorMap)
        .expect("the mirror map layer");
    let segments: Vec<_> = layer
        .shapes
        .iter()
        .filter_map(|s| match s {
            Shape::Segments {
                segments, colors, ..
            } => Some(segments.iter().zip(colors)),
            _ => None,
        })
        .flatten()
        .collect();
    // The pane (9-15 m on y = 0) as a window, the mirror (4-5 m) as a mirror.
    let on = |c: Color, x0: f64, x1: f64| {
        segments.iter().any(|([a, b], col)| {
            **col == c
                && (a[0].min(b[0]) - x0).abs() < 0.05
                && (a[0].max(b[0]) - x1).abs() < 0.05
                && a[1].abs() < 0.05
        })
    };
    assert!(on(Color::WINDOW_MAP, 9.0, 15.0), "{segments:?}");
    assert!(on(Color::MIRROR_MAP, 4.0, 5.0), "{segments:?}");
    // The mirror's 2-sigma band is drawn as a closed outline around it.
    assert!(
        layer
            .shapes
            .iter()
            .any(|s| matches!(s, Shape::Polyline { points, .. } if points.len() > 10)),
        "no band"
    );
    h.get_by_label("confirmed window (fused detector)");
    // Its history: each frame's verdict, by most of its beams through the
    // pane (seen through, never mostly reflected), apart from the frames
    // with some beams reflected (a few of the room's beams mirror a wall).
    let run = last_run(&h);
    let window = &run.report.windows[0];
    let evidence = window.evidence.as_ref().unwrap();
    assert_eq!(evidence.reflected_frames, 0);
    assert!(evidence.see_through_frames > 400, "{evidence:?}");
    click_mirror(&mut h, window.id, [window.start, window.end]);
    h.get_by_label_contains(&format!(
        "beams through it: 0 frames mostly reflected, {} mostly passed, ",
        evidence.see_through_frames
    ));
    let some_reflected = run
        .run
        .surface_tallies
        .iter()
        .filter(|t| t.track == window.id && t.crossing.reflected > 0)
        .count();
    assert!(some_reflected > 100, "{some_reflected}");
    h.get_by_label_contains(&format!(
        "frames with some beams reflected: {some_reflected}, passed: "
    ));
}

#[test]
fn a_loaded_value_beyond_a_sliders_range_is_kept_as_loaded() {
    use egui::accesskit::Role;
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("p.toml");
    // Valid (validate() allows them) but past what the sliders drag over
    // (cell 0.02..0.5 m, no-return clearing 0..20 m).
    std::fs::write(
        &file,
        "[grid]\nresolution_m = 1.0\nno_return_free_m = 50.0\n",
    )
    .unwrap();
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    wait_while(&mut h, |v| v.params.is_running());
    h.state_mut().params.file_text = file.display().to_string();
    h.get_by_label("Load params").scroll_to_me();
    h.run();
    h.get_by_label("Load params").click();
    h.run();
    // The sliders are drawn (scrolled to), and the values stay.
    h.get_by_role_and_label(Role::Slider, "cell (m)")
        .scroll_to_me();
    h.run();
    h.get_by_role_and_label(Role::Slider, "no-return clears (m)");
    for _ in 0..3 {
        h.run();
    }
    let g = &h.state().params.params.grid;
    assert_eq!((g.resolution_m, g.no_return_free_m), (1.0, 50.0));
    wait_while(&mut h, |v| v.params.is_running());
    let run = h.state().params.last_run.clone().unwrap();
    assert_eq!(run.params.grid.resolution_m, 1.0);
}

/// Past a dozen moved parameters the list offers the rest, each with its
/// own reset as the first; the other way back folds them again.
#[test]
fn every_moved_parameter_has_its_reset_past_the_first_dozen() {
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    let mut p = h.state().params.params.clone();
    p.zhu.intensity_threshold = 240.0;
    p.zhu.k_min = -1.1;
    p.zhu.k_max = -0.9;
    p.zhu.d_min = 0.1;
    p.zhu.d_limit = 0.04;
    p.zhu.eps_length = 0.2;
    p.zhu.eps_angle_deg = 3.0;
    p.yang_wang.gap_jump_m = 2.0;
    p.yang_wang.min_likelihood = 0.6;
    p.yang_wang.sigma_alpha_deg = 4.0;
    p.yang_wang.sigma_rho_m = 0.3;
    p.yang_wang.icp_max_distance_m = 0.4;
    p.track.max_end_gap_m = 0.5;
    p.track.max_mean_nis = 7.0;
    assert!(p.validate().is_ok());
    h.state_mut().params.params = p;
    h.run();
    h.get_by_label("14 parameter(s) differ from the papers' values:");
    assert_eq!(h.get_all_by_label_contains("reset ").count(), 12);
    h.get_by_label("show the other 2").scroll_to_me();
    h.run();
    h.get_by_label("show the other 2").click();
    h.run();
    assert_eq!(h.get_all_by_label_contains("reset ").count(), 14);
    // The last listed resets as the first do.
    let last = "reset track.max_mean_nis";
    h.get_by_label(last).scroll_to_me();
    h.get_by_label(last).click();
    h.run();
    assert_eq!(h.state().params.params.track.max_mean_nis, 6.0);
    h.get_by_label("13 parameter(s) differ from the papers' values:");
    h.get_by_label("show the first 12 only").click();
    h.run();
    assert_eq!(h.get_all_by_label_contains("reset ").count(), 12);
    h.get_by_label("show the other 1");
}

#[test]
fn parameters_save_and_load_as_the_run_commands_params_file() {
    use egui::accesskit::Role;
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("p.toml");
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    wait_while(&mut h, |v| v.params.is_running());
    h.get_by_role_and_label(Role::Slider, "intensity threshold")
        .set_value_accesskit(240.0);
    h.run();
    h.state_mut().params.file_text = file.display().to_string();
    h.get_by_label("Save params").scroll_to_me();
    h.run();
    h.get_by_label("Save params").click();
    h.run();
    // The file is what `mirrorscope run --params` reads.
    let saved = mirrorscope::io::read_params_file(&file).unwrap();
    assert_eq!(saved.zhu.intensity_threshold, 240.0);
    h.get_by_label_contains("saved ");
    // The panel lists what differs from the defaults; one reset puts that
    // one back and leaves the other.
    h.get_by_role_and_label(Role::Slider, "gap jump d (m)")
        .set_value_accesskit(2.5);
    h.run();
    h.get_by_label("2 parameter(s) differ from the papers' values:");
    h.get_by_label("zhu.intensity_threshold = 240.0 (default 250.0)");
    h.get_by_label("yang_wang.gap_jump_m = 2.5 (default 1.5)");
    h.get_by_label("reset yang_wang.gap_jump_m").click();
    h.run();
    let p = &h.state().params.params;
    assert_eq!(
        (p.yang_wang.gap_jump_m, p.zhu.intensity_threshold),
        (1.5, 240.0)
    );
    h.get_by_label("1 parameter(s) differ from the papers' values:");
    assert!(h.query_by_label("reset yang_wang.gap_jump_m").is_none());
    wait_while(&mut h, |v| v.params.is_running());
    assert_eq!(last_run(&h).params.yang_wang.gap_jump_m, 1.5);
    // Undo takes the reset back (the recording reruns with the moved gap
    // jump), Ctrl+Z again the jump's move; Redo puts the reset back.
    h.get_by_label("Undo").click();
    h.run();
    assert_eq!(h.state().params.params.yang_wang.gap_jump_m, 2.5);
    wait_while(&mut h, |v| v.params.is_running());
    assert_eq!(last_run(&h).params.yang_wang.gap_jump_m, 2.5);
    // With a slider focused, as one just dragged is (a text field would keep the keys).
    h.get_by_role_and_label(Role::Slider, "gap jump d (m)")
        .focus();
    h.run();
    assert!(h.ctx.egui_wants_keyboard_input());
    h.key_press_modifiers(egui::Modifiers::COMMAND, Key::Z);
    h.run();
    let p = &h.state().params.params;
    assert_eq!(
        (p.yang_wang.gap_jump_m, p.zhu.intensity_threshold),
        (1.5, 240.0),
        "the jump's move undone, the threshold's kept"
    );
    h.get_by_label("Redo").click();
    h.run();
    h.key_press_modifiers(egui::Modifiers::COMMAND | egui::Modifiers::SHIFT, Key::Z);
    h.run();
    assert_eq!(h.state().params.params.yang_wang.gap_jump_m, 1.5);
    assert!(!h.state().params.history.can_redo());
    wait_while(&mut h, |v| v.params.is_running());
    // Reset, then load it back: the slider's value returns and the recording reruns.
    h.get_by_label("Reset to the papers' values").click();
    h.run();
    assert_eq!(h.state().params.params.zhu.intensity_threshold, 250.0);
    h.get_by_label("every parameter is the papers' value (the default)");
    wait_while(&mut h, |v| v.params.is_running());
    h.get_by_label("Load params").click();
    h.run();
    assert_eq!(h.state().params.params.zhu.intensity_threshold, 240.0);
    wait_while(&mut h, |v| v.params.is_running());
    let run = h.state().params.last_run.clone().unwrap();
    assert_eq!(run.params.zhu.intensity_threshold, 240.0);
    // A bad file names itself and the field, and changes nothing.
    std::fs::write(&file, "[zhu]\nintensity_threshold = 300.0\n").unwrap();
    h.get_by_label("Load params").click();
    h.run();
    assert_eq!(h.state().params.params.zhu.intensity_threshold, 240.0);
    let status = h.state().params.file_status.clone().unwrap();
    assert!(
        status.contains("p.toml") && status.contains("intensity_threshold"),
        "{status}"
    );
    // Saving over a file that is not a parameter file (a recording's path
    // typed by mistake) leaves it as it was and says why.
    let rec = file.with_file_name("rec.mcap");
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("recordings/zhu_box.mcap"),
        &rec,
    )
    .unwrap();
    let before = std::fs::read(&rec).unwrap();
    h.state_mut().params.file_text = rec.display().to_string();
    h.get_by_label("Save params").click();
    h.run();
    assert_eq!(std::fs::read(&rec).unwrap(), before);
    let status = h.state().params.file_status.clone().unwrap();
    assert!(
        status.contains("rec.mcap") && status.contains("not a TOML file: not replaced"),
        "{status}"
    );
}

#[test]
fn the_window_threshold_slider_decides_whether_the_pane_is_found() {
    use egui::accesskit::Role;
    let mut h = harness();
    open(
        &mut h,
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("recordings/yw_corridor.mcap"),
    );
    wait_while(&mut h, |v| v.loader.is_some() || v.params.is_running());
    assert_eq!(
        h.state()
            .params
            .last_run
            .clone()
            .unwrap()
            .report
            .windows
            .len(),
        1
    );
    // At Zhu's own threshold no beam seeds a window: the pane goes unreported.
    let slider = h.get_by_role_and_label(Role::Slider, "window threshold");
    slider.scroll_to_me();
    slider.set_value_accesskit(250.0);
    h.run();
    wait_while(&mut h, |v| v.params.is_running());
    let run = h.state().params.last_run.clone().unwrap();
    assert_eq!(run.params.track.window_intensity_threshold, 250.0);
    assert!(run.report.windows.is_empty());
    assert_eq!(run.report.mirrors.len(), 1, "the mirror stays");
}

/// The occupancy maps in the viewer: choosing "after" puts the corrected map,
/// as it stood at the current frame, under the scan; "difference" shows what
/// the correction cleared; side by side gives two views with one camera.
#[test]
fn maps_show_before_after_and_the_difference_as_they_stood() {
    use mirrorscope::view::{LayerKind, Shape};
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    let image = |h: &Harness<'static, Viewer>, right: bool| {
        let v = h.state();
        let list = if right {
            &v.map_right.last_list
        } else {
            &v.map.last_list
        };
        list.layer(LayerKind::Occupancy)
            .and_then(|l| match &l.shapes[0] {
                Shape::Image(i) => Some(i.clone()),
                _ => None,
            })
    };
    assert!(image(&h, false).is_none(), "no map until one is chosen");
    h.get_by_label("after").click();
    h.run();
    assert_eq!(h.state().maps.shown, mirrorscope::app::MapShown::After);
    let early = image(&h, false).expect("the corrected map");
    // Later frames have seen more: more cells known.
    let known = |i: &mirrorscope::view::GridImage| i.pixels.iter().filter(|c| c.0[3] > 0).count();
    h.state_mut().timeline.frame = 300;
    h.run();
    let late = image(&h, false).unwrap();
    assert!(
        known(&late) > known(&early),
        "{} vs {}",
        known(&late),
        known(&early)
    );
    // Stepping back shows the map as it stood then again.
    h.state_mut().timeline.frame = 0;
    h.run();
    assert_eq!(known(&image(&h, false).unwrap()), known(&early));
    // The difference at the end: the phantom room behind the mirror cleared.
    h.state_mut().timeline.frame = 398;
    h.get_by_label("difference").click();
    h.run();
    let diff = image(&h, false).unwrap();
    let cleared = diff
        .pixels
        .iter()
        .filter(|c| **c == mirrorscope::view::Color::CELL_CLEARED)
        .count();
    let added = diff
        .pixels
        .iter()
        .filter(|c| **c == mirrorscope::view::Color::CELL_ADDED)
        .count();
    assert!(
        cleared > 100 && added > 5,
        "cleared {cleared}, added {added}"
    );
    // Side by side: before on the left, after on the right, one camera.
    h.get_by_label("before | after side by side").click();
    h.run();
    let (l, r) = (image(&h, false).unwrap(), image(&h, true).unwrap());
    assert_ne!(l.pixels, r.pixels);
    assert_eq!(h.state().map.camera, h.state().map_right.camera);
}

/// Opening another recording drops the last one's results: until its own
/// run finishes, the view shows no mirrors, windows or evaluation rather
/// than the last file's (A's and B's alike).
#[test]
fn another_recording_shows_none_of_the_last_ones_results() {
    let mut h = harness();
    open(&mut h, Path::new("recordings/lab.mcap"));
    compare_with_b(&mut h);
    wait_while(&mut h, |v| {
        v.params.is_running() || v.compare.b.is_running()
    });
    let ran = |r: &Option<Arc<mirrorscope::app::RecordingRun>>| {
        r.as_ref().map(|r| r.report.recording.clone())
    };
    assert_eq!(ran(&h.state().params.last_run).as_deref(), Some("lab.mcap"));
    assert_eq!(
        ran(&h.state().compare.b.last_run).as_deref(),
        Some("lab.mcap")
    );
    let ctx = h.ctx.clone();
    h.state_mut()
        .open(PathBuf::from("recordings/zhu_corridor.mcap"), &ctx);
    // The first step after the load: the new run has only just started.
    let start = Instant::now();
    while h.state().is_loading() {
        assert!(start.elapsed() < Duration::from_secs(60));
        std::thread::sleep(Duration::from_millis(5));
        h.step();
    }
    for run in [&h.state().params.last_run, &h.state().compare.b.last_run] {
        assert_ne!(ran(run).as_deref(), Some("lab.mcap"));
    }
    let last = h.state().pipeline().unwrap().len() - 1;
    let lab_mirrors = h.state().params.known_mirrors(last);
    assert!(
        lab_mirrors.is_empty() || ran(&h.state().params.last_run).is_some(),
        "{lab_mirrors:?}"
    );
    // And once it has, the new file's.
    wait_while(&mut h, |v| {
        v.params.is_running() || v.compare.b.is_running()
    });
    for run in [&h.state().params.last_run, &h.state().compare.b.last_run] {
        assert_eq!(ran(run).as_deref(), Some("zhu_corridor.mcap"));
    }
}

/// The maps grown while a recording's first run has not finished are that
/// recording's: opening another before it does shows the other's own maps,
/// not the first one's grown on with the second's scans.
#[test]
fn maps_grown_for_one_recording_are_not_drawn_for_the_next() {
    use mirrorscope::app::{MapShown, MapsPanel};
    use mirrorscope::io::{TopicChoice, read_recording};
    let read =
        |p: &str| Arc::new(read_recording(Path::new(p), &TopicChoice::default(), &|_| {}).unwrap());
    let (a, b) = (
        read("recordings/lab.mcap"),
        read("recordings/zhu_corridor.mcap"),
    );
    let params = mirrorscope::pipeline::Params::default();
    let image = |panel: &mut MapsPanel, rec| {
        let i = panel
            .image(rec, None, &params, 20, MapShown::Before)
            .unwrap();
        (i.min, i.width, i.height, i.pixels.clone(), i.key)
    };
    let mut panel = MapsPanel::default();
    let of_a = image(&mut panel, &a);
    let of_b = image(&mut panel, &b);
    let fresh = image(&mut MapsPanel::default(), &b);
    assert_eq!(
        (of_b.0, of_b.1, of_b.2),
        (fresh.0, fresh.1, fresh.2),
        "the second recording's extent"
    );
    assert!(of_b.3 == fresh.3, "the second recording's cells");
    assert_ne!(of_b.4, of_a.4, "a new texture, not the first recording's");
}

/// The map sliders rerun the maps: a coarser cell gives a coarser image.
#[test]
fn the_cell_slider_rebuilds_the_maps() {
    use mirrorscope::view::{LayerKind, Shape};
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    h.get_by_label("after").click();
    h.run();
    let cell = |h: &Harness<'static, Viewer>| {
        let l = h.state().map.last_list.layer(LayerKind::Occupancy)?;
        match &l.shapes[0] {
            Shape::Image(i) => Some(i.cell),
            _ => None,
        }
    };
    assert_eq!(cell(&h), Some(0.05));
    let slider = h.get_by_role_and_label(egui::accesskit::Role::Slider, "cell (m)");
    slider.scroll_to_me();
    h.run();
    h.get_by_role_and_label(egui::accesskit::Role::Slider, "cell (m)")
        .set_value_accesskit(0.1);
    h.run();
    wait_while(&mut h, |v| v.params.is_running());
    assert_eq!(h.state().params.params.grid.resolution_m, 0.1);
    assert_eq!(cell(&h), Some(0.1));
}

/// Clicks "Copy snapshot command" and gives the command it copied.
fn copy_snapshot_command(h: &mut Harness<'static, Viewer>) -> String {
    h.get_by_label("Copy snapshot command").click();
    h.run();
    h.state()
        .last_snapshot_command
        .clone()
        .expect("a copied command")
}

/// Clicks "Export view as PNG" and gives the bytes it wrote: to `png`, or
/// beside it when a file is there (`STEM-2.png`, ...), as its status says.
fn export_view(h: &mut Harness<'static, Viewer>, png: &Path) -> Vec<u8> {
    h.get_by_label("Export view as PNG").click();
    h.run();
    let status = h.state().top_bar.status.clone().unwrap_or_default();
    let written = Path::new(status.strip_prefix("exported ").expect(&status));
    let stem = png.file_stem().unwrap().to_string_lossy();
    let name = written.file_name().unwrap().to_string_lossy();
    assert!(
        written.parent() == png.parent() && name.starts_with(&*stem),
        "{status}"
    );
    std::fs::read(written).expect("the export")
}

/// Asserts that the PNG `bytes` is as large as `rect`, rounded to pixels.
fn assert_sized_as(bytes: &[u8], rect: egui::Rect) {
    let img = image::load_from_memory(bytes).unwrap();
    assert_eq!(
        (img.width(), img.height()),
        (rect.width().round() as u32, rect.height().round() as u32)
    );
}

/// Runs a copied `mirrorscope snapshot` command (its `--out` is `png`, which
/// is removed first) and returns the bytes it wrote.
fn run_copied(cmd: &str, png: &Path) -> Vec<u8> {
    std::fs::remove_file(png).unwrap();
    let runtime = tempfile::tempdir().unwrap();
    let args: Vec<&str> = cmd.split_whitespace().skip(1).collect();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_mirrorscope"))
        .args(&args)
        .env("XDG_RUNTIME_DIR", runtime.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::read(png).unwrap()
}

/// "Export view as PNG" and "Copy snapshot command" agree: the copied
/// command, run, writes the very bytes the export wrote, fitted and zoomed.
#[test]
fn export_and_the_copied_snapshot_command_give_the_same_image() {
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    let dir = tempfile::tempdir().unwrap();
    h.state_mut().export_dir = dir.path().to_path_buf();
    h.state_mut().timeline.frame = 180;
    h.get_by_label("after").click();
    h.run();
    let cmd = copy_snapshot_command(&mut h);
    assert!(
        cmd.starts_with(
            "mirrorscope snapshot ../shared/data/independent/corridor60.mcap --frame 180 "
        ),
        "{cmd}"
    );
    assert!(
        cmd.contains("--map after") && !cmd.contains("--params"),
        "{cmd}"
    );
    let png = dir.path().join("corridor60_frame000180.png");
    let exported = export_view(&mut h, &png);
    assert_eq!(run_copied(&cmd, &png), exported);
    // Zoomed in 4x about the mirror, as a user looking at why it was missed:
    // the export is what the view shows now, and so is the command's image.
    let known = h.state().params.known_mirrors(180);
    let (_, [a, b]) = known[0];
    let mid = h
        .state()
        .map
        .screen_pos([(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0]);
    let fitted_zoom = h.state().map.camera.px_per_m;
    h.hover_at(mid);
    h.run();
    h.input_mut().events.push(egui::Event::Zoom(4.0));
    h.run();
    let zoom = h.state().map.camera.px_per_m;
    assert!(
        (zoom / fitted_zoom - 4.0).abs() < 1e-6,
        "{fitted_zoom} -> {zoom}"
    );
    let cmd = copy_snapshot_command(&mut h);
    assert!(cmd.contains(&format!(",{zoom}")), "{cmd}");
    let zoomed = export_view(&mut h, &png);
    assert_ne!(zoomed, exported, "the export follows the zoom");
    // Exported again: beside the last one, not over it.
    let again = dir.path().join("corridor60_frame000180-2.png");
    assert_eq!(std::fs::read(&again).unwrap(), zoomed);
    assert_eq!(std::fs::read(&png).unwrap(), exported);
    assert_eq!(run_copied(&cmd, &png), zoomed);
    // Parameters other than the defaults go into a file the command names.
    let threshold = |file: &str| {
        let file = dir.path().join(file);
        mirrorscope::io::read_params_file(&file).map(|p| p.zhu.intensity_threshold)
    };
    h.state_mut().params.params.zhu.intensity_threshold = 240.0;
    let cmd = copy_snapshot_command(&mut h);
    let first = dir.path().join("corridor60_frame000180_params.toml");
    assert!(
        cmd.ends_with(&format!(" --params {}", first.display())),
        "{cmd}"
    );
    assert_eq!(
        threshold("corridor60_frame000180_params.toml").unwrap(),
        240.0
    );
    // Copied again with other parameters: a file of its own, the first
    // command's left as it was; with the first ones again, the first file.
    h.state_mut().params.params.zhu.intensity_threshold = 230.0;
    let cmd = copy_snapshot_command(&mut h);
    assert!(cmd.ends_with("_params-2.toml"), "{cmd}");
    assert_eq!(
        threshold("corridor60_frame000180_params-2.toml").unwrap(),
        230.0
    );
    assert_eq!(
        threshold("corridor60_frame000180_params.toml").unwrap(),
        240.0
    );
    h.state_mut().params.params.zhu.intensity_threshold = 240.0;
    assert!(copy_snapshot_command(&mut h).ends_with(&first.display().to_string()));
}

/// Bookmarks and "next change": a bookmarked frame is one click away, and
/// "change >" steps to the frames where something changed.
#[test]
fn bookmarks_and_next_change_jump_to_frames() {
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    wait_while(&mut h, |v| v.params.is_running());
    let run = h.state().params.last_run.clone().unwrap();
    let mirror = &run.report.mirrors[0];
    // Events: the mirror's first sight and confirmation among them, in order.
    let frames: Vec<usize> = run.events.iter().map(|e| e.frame).collect();
    assert!(frames.windows(2).all(|w| w[0] <= w[1]));
    assert!(frames.contains(&mirror.first_frame) && frames.contains(&mirror.confirmed_frame));
    // Next change from frame 0: the first event after it.
    let first = run.events.iter().find(|e| e.frame > 0).unwrap().frame;
    h.get_by_label("change >").click();
    h.run();
    assert_eq!(frame(&h), first);
    h.get_by_label("change >").click();
    h.run();
    assert!(frame(&h) > first);
    h.get_by_label("< change").click();
    h.run();
    assert_eq!(frame(&h), first);
    // Bookmark the mirror's confirmation with a note, go elsewhere, jump back.
    h.state_mut().timeline.frame = mirror.confirmed_frame;
    h.run();
    h.state_mut().bookmarks.note = "the mirror is confirmed".into();
    h.run();
    h.get_by_label("Bookmark this frame").click();
    h.run();
    assert_eq!(h.state().bookmarks.marks.len(), 1);
    h.state_mut().timeline.frame = 3;
    h.run();
    h.get_by_label(&format!(
        "frame {}: the mirror is confirmed",
        mirror.confirmed_frame
    ))
    .click();
    h.run();
    assert_eq!(frame(&h), mirror.confirmed_frame);
}

/// The session keeps layers, parameters, map choices, the theme, following
/// the robot and each recording's bookmarks across runs (written at exit, read at start).
#[test]
fn the_session_round_trips_through_its_file() {
    use mirrorscope::app::{MapShown, Session};
    use mirrorscope::view::LayerKind;
    let mut v = Viewer::new();
    v.path = Some(shared("independent/corridor60.mcap"));
    v.layers.set(LayerKind::ZhuPairs, true);
    v.layers.set(LayerKind::World, false);
    v.params.params.zhu.intensity_threshold = 240.0;
    v.maps.shown = MapShown::Difference;
    v.maps.side_by_side = true;
    v.light_theme = true;
    v.map.follow = true;
    v.bookmarks.mark(42, "phantom room");
    v.layout.params = false;
    v.layout.side_width = 333.0;
    v.compare.enabled = true;
    v.compare.b.params.detector = mirrorscope::pipeline::DetectorKind::Zhu;
    v.plots.tracks.order = mirrorscope::app::TracksOrder::Observations;
    v.plots.tracks.only_unreported = true;
    v.plots.tab = mirrorscope::app::PlotTab::Evaluation;
    v.plots.of_b = true;
    // Another recording's bookmarks already in the file stay.
    let mut earlier = Session::default();
    earlier
        .bookmarks
        .insert("other.mcap".into(), vec![(7, "door".into())]);
    let session = earlier.capture(&v);
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("nested/session.toml");
    mirrorscope::io::write_toml_file(&session, &file).unwrap();
    let back: Session = mirrorscope::io::read_toml_file(&file).unwrap();
    assert_eq!(back, session);
    assert_eq!(back.bookmarks["other.mcap"], vec![(7, "door".to_string())]);
    let mut w = Viewer::new();
    w.path = v.path.clone();
    back.apply(&mut w);
    assert_eq!(w.layers, v.layers);
    assert_eq!(w.params.params, v.params.params);
    assert_eq!(
        (
            w.maps.shown,
            w.maps.side_by_side,
            w.light_theme,
            w.map.follow
        ),
        (MapShown::Difference, true, true, true)
    );
    assert_eq!(w.bookmarks.marks, v.bookmarks.marks);
    assert_eq!(w.layout, v.layout);
    assert!(w.compare.enabled);
    assert_eq!(w.compare.b.params, v.compare.b.params);
    assert_eq!(w.plots.tracks, v.plots.tracks);
    assert_eq!(w.plots.tab, mirrorscope::app::PlotTab::Evaluation);
    assert!(w.plots.of_b, "the plots tell B's run");
    assert!(
        std::fs::read_to_string(&file)
            .unwrap()
            .contains("order = \"observations\"")
    );
    assert_eq!(back.last_file, v.path);
    // A damaged file is an error naming it, not a panic; bad values in a
    // readable one are left out.
    std::fs::write(&file, "layers = 3\n").unwrap();
    let err = mirrorscope::io::read_toml_file::<Session>(&file)
        .unwrap_err()
        .to_string();
    assert!(err.contains("session.toml"), "{err}");
    let odd = Session {
        layers: vec!["scan".into(), "no_such_layer".into()],
        ..Session::default()
    };
    let mut x = Viewer::new();
    odd.apply(&mut x);
    // The unknown name left out; the layers added since such a session (it
    // lists none as known) as by default: of them, the observations are on.
    let on: Vec<LayerKind> = x.layers.0.iter().copied().collect();
    assert_eq!(on, [LayerKind::Scan, LayerKind::Observations]);
}

#[test]
fn the_theme_switch_turns_the_panels_light() {
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    assert_eq!(h.ctx.theme(), egui::Theme::Dark);
    h.get_by_label("light theme").click();
    h.run();
    assert!(h.state().light_theme);
    assert_eq!(h.ctx.theme(), egui::Theme::Light);
}

/// The layer checkboxes toggle what the view draws, and the evaluation tab
/// sets the run against the truth (one row per true mirror, with its accuracy).
#[test]
fn layer_checkboxes_and_the_evaluation_tab() {
    use mirrorscope::view::LayerKind;
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    h.state_mut().timeline.frame = 180;
    h.run();
    assert!(h.state().map.last_list.layer(LayerKind::Scan).is_some());
    let scan = h.get_by_label("scan");
    scan.scroll_to_me();
    h.run();
    h.get_by_label("scan").click();
    h.run();
    assert!(!h.state().layers.shows(LayerKind::Scan));
    assert!(h.state().map.last_list.layer(LayerKind::Scan).is_none());
    h.get_by_label("scan").click();
    h.run();
    assert!(h.state().map.last_list.layer(LayerKind::Scan).is_some());
    // The evaluation tab: the corridor's one true mirror, found, and the summary line.
    h.get_by_label("evaluation").click();
    h.run();
    let run = h.state().params.last_run.clone().unwrap();
    let acc = run.report.evaluation.as_ref().unwrap().true_mirrors[0].length_accuracy;
    h.get_by_label_contains(
        "fused: 1 confirmed mirror(s), 0 window(s); false mirrors 0, glass as mirror 0",
    );
    h.get_by_label(&format!("{:.1}%", 100.0 * acc));
}

#[test]
fn compare_a_with_b_lists_the_mirrors_only_one_has_and_jumps_to_them() {
    use egui::accesskit::Role;
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    let a = h.state().params.last_run.clone().unwrap();
    assert_eq!(a.report.mirrors.len(), 1);
    let a_mirror = a.report.mirrors[0].clone();

    let side_by_side_off_limits = |h: &Harness<'_, Viewer>| {
        h.get_by_label("before | after side by side")
            .accesskit_node()
            .is_disabled()
    };
    assert!(!side_by_side_off_limits(&h));
    compare_with_b(&mut h);
    wait_while(&mut h, |v| {
        v.compare.b.is_running() || v.params.is_running()
    });
    // B starts as A's defaults: nothing differs.
    h.get_by_label("A and B have the same parameters");
    h.get_by_label("same mirrors and windows (1 mirrors, 0 windows)");
    // Two views side by side, one camera; before | after side by side is
    // then off limits (the comparison already shows two views).
    assert!(side_by_side_off_limits(&h));
    let (ra, rb) = (h.state().map.last_rect, h.state().compare.view.last_rect);
    assert!(ra.is_positive() && rb.is_positive());
    assert!(rb.left() >= ra.right() - 1.0, "B beside A: {ra:?} {rb:?}");
    assert_eq!(h.state().map.camera, h.state().compare.view.camera);

    // The sliders now edit B: Zhu alone, with a threshold no beam passes.
    h.get_by_label("B").click();
    h.run();
    h.get_by_label("Parameters (B)");
    h.get_by_label("zhu").scroll_to_me();
    h.get_by_label("zhu").click();
    h.run();
    h.get_by_role_and_label(Role::Slider, "intensity threshold")
        .set_value_accesskit(255.0);
    h.run();
    wait_while(&mut h, |v| {
        v.compare.b.is_running() || v.params.is_running()
    });
    // A is untouched; B found nothing.
    assert_eq!(
        h.state().params.params,
        mirrorscope::pipeline::Params::default()
    );
    let b = h.state().compare.b.last_run.clone().unwrap();
    assert_eq!(b.params.detector, mirrorscope::pipeline::DetectorKind::Zhu);
    assert!(b.report.mirrors.is_empty());
    h.get_by_label("2 parameters differ (A -> B):");
    h.get_by_label("mirrors only in A (1)");
    // The listed mirror jumps to the frame that first saw it.
    h.state_mut().timeline.frame = 0;
    h.run();
    h.get_by_label_contains(&format!("#{} ", a_mirror.id))
        .scroll_to_me();
    h.run();
    h.get_by_label_contains(&format!("#{} ", a_mirror.id))
        .click();
    h.run();
    assert_eq!(frame(&h), a_mirror.first_frame);
    // By then A draws its mirror and B does not.
    let drawn = |v: &mirrorscope::app::MapView| {
        v.last_list
            .layer(mirrorscope::view::LayerKind::MirrorMap)
            .is_some_and(|l| {
                l.shapes.iter().any(|s| {
                    matches!(s, mirrorscope::view::Shape::Segments { segments, .. } if !segments.is_empty())
                })
            })
    };
    assert!(drawn(&h.state().map));
    assert!(!drawn(&h.state().compare.view));
    h.snapshot("viewer_corridor60_compare_a_b");

    // The export is A | B as shown: both views and their titles, B's
    // parameters written beside it for the copied command, which gives the
    // export's bytes.
    let dir = tempfile::tempdir().unwrap();
    h.state_mut().export_dir = dir.path().to_path_buf();
    let cmd = copy_snapshot_command(&mut h);
    let stem = format!("corridor60_frame{:06}", a_mirror.first_frame);
    let b_file = dir.path().join(format!("{stem}_params_b.toml"));
    assert!(
        cmd.ends_with(&format!(" --params-b {}", b_file.display())),
        "{cmd}"
    );
    assert!(!cmd.contains("--side-by-side"), "{cmd}");
    let b_params = mirrorscope::io::read_params_file(&b_file).unwrap();
    assert_eq!(b_params, h.state().compare.b.params);
    assert_eq!(b_params.zhu.intensity_threshold, 255.0);
    let png = dir.path().join(format!("{stem}.png"));
    let exported = export_view(&mut h, &png);
    let v = h.state();
    let title = v.compare.title_rect.expect("A's title was drawn");
    let shown = v.map.last_rect.union(v.compare.view.last_rect);
    assert!(title.bottom() <= shown.top(), "{title:?} above {shown:?}");
    assert_sized_as(&exported, shown.union(title));
    assert_eq!(run_copied(&cmd, &png), exported);

    // A's mirror clicked on A's view is marked on both: B's view shows
    // where A's line lies (B found nothing there).
    let ends = [a_mirror.start, a_mirror.end];
    let mid = [
        (ends[0][0] + ends[1][0]) / 2.0,
        (ends[0][1] + ends[1][1]) / 2.0,
    ];
    let at = h.state().map.screen_pos(mid);
    click_at(&mut h, at);
    h.run();
    assert_eq!(h.state().map.marked, Some((a_mirror.id, ends)));
    assert_eq!(h.state().compare.view.marked, Some((a_mirror.id, ends)));
    let ppp = h.ctx.pixels_per_point();
    let s = h.state().compare.view.screen_pos(mid);
    assert!(h.state().compare.view.last_rect.contains(s));
    let image = h.render().expect("rendered");
    let px = image.get_pixel((s.x * ppp) as u32, (s.y * ppp) as u32).0;
    let selected = mirrorscope::view::Color::SELECTED.0;
    assert!(
        (0..3).all(|i| px[i].abs_diff(selected[i]) <= 12),
        "{px:?} at A's mirror on B's view"
    );
    // The intensity plot tells A's frame or B's, under each one's threshold.
    h.get_by_label("intensity by beam").click();
    h.run();
    let f = frame(&h);
    h.get_by_label_contains(&format!("frame {f}: "));
    h.get_by_label_contains("above the threshold 250");
    h.get_by_label("B's run").click();
    h.run();
    h.get_by_label_contains("0 beams above the threshold 255");
    assert!(
        h.query_by_label_contains("above the threshold 250")
            .is_none()
    );
}

#[test]
fn panels_hide_from_the_menu_and_reopen_at_their_saved_size() {
    let mut h = harness();
    // As a session would set it before the file opens.
    h.state_mut().layout.side_width = 333.0;
    open(&mut h, &shared("independent/corridor60.mcap"));
    let left = h.state().map.last_rect.left();
    assert!(
        (left - 333.0 - MAP_OFFSET).abs() < 1.0,
        "the map starts at the left panel's saved width: {left}"
    );
    h.get_by_label("Parameters");
    // Hide the parameter panel from the menu: the map grows into its room.
    let right = h.state().map.last_rect.right();
    h.get_by_label("Panels").click();
    h.run();
    h.get_by_label("parameter panel").click();
    h.run();
    assert!(!h.state().layout.params);
    assert!(h.query_by_label("Parameters").is_none());
    let wider = h.state().map.last_rect.right();
    assert!(wider > right + 200.0, "{right} -> {wider}");
    // And the size it had is what it reopens with.
    let width = h.state().layout.params_width;
    h.state_mut().layout.params = true;
    h.run();
    h.get_by_label("Parameters");
    assert_eq!(h.state().layout.params_width, width);
}

/// Where the map starts right of the left panel's outer edge (the central
/// panel's margin).
const MAP_OFFSET: f32 = 16.0;

/// A window made small for a moment (a tiling window manager, a laptop
/// undocked) gives the panels back their sizes when it grows again; egui kept
/// the sizes the small window forced, and the session kept them too. The
/// width a user drags a panel's edge to is kept, also on the next frame,
/// whose rows differ (the panel took the width of its widest row again).
#[test]
fn a_window_made_small_for_a_moment_gives_the_panels_their_sizes_back() {
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    let layout = h.state().layout;
    let map = h.state().map.last_rect;
    assert!((map.left() - layout.side_width - MAP_OFFSET).abs() < 1.0);
    h.set_size(egui::vec2(640.0, 300.0));
    h.run();
    h.set_size(egui::vec2(1100.0, 700.0));
    for _ in 0..3 {
        h.run();
    }
    assert_eq!(h.state().layout, layout);
    let back = h.state().map.last_rect;
    assert!(
        (back.bottom() - map.bottom()).abs() < 1.0 && (back.left() - map.left()).abs() < 1.0,
        "the map was {map:?}, now {back:?}"
    );
    // Dragging the left panel's edge (its handle lies just outside it) 60
    // points right.
    let edge = egui::pos2(layout.side_width + 2.0, 300.0);
    h.hover_at(edge);
    h.run();
    h.drag_at(edge);
    h.run();
    for x in [10.0, 30.0, 60.0] {
        h.hover_at(edge + egui::vec2(x, 0.0));
        h.run();
    }
    h.drop_at(edge + egui::vec2(60.0, 0.0));
    h.run();
    let wide = h.state().layout.side_width;
    assert!(
        wide > layout.side_width + 40.0,
        "{} -> {wide}",
        layout.side_width
    );
    let left = h.state().map.last_rect.left();
    assert!((left - wide - MAP_OFFSET).abs() < 1.0, "{left}");
    h.get_by_label("+1").click();
    h.run();
    assert_eq!(h.state().layout.side_width, wide);
    assert_eq!(h.state().map.last_rect.left(), left);
}

/// "reset layout" gives the panels their default sizes, not only their
/// switches: egui kept the sizes it had, and the layout took them back.
#[test]
fn reset_layout_gives_the_panels_their_default_sizes() {
    let mut h = harness();
    h.state_mut().layout.side_width = 400.0;
    h.state_mut().layout.plots_height = 300.0;
    open(&mut h, &shared("independent/corridor60.mcap"));
    let left = h.state().map.last_rect.left();
    assert!((left - 400.0 - MAP_OFFSET).abs() < 1.0, "{left}");
    h.get_by_label("Panels").click();
    h.run();
    h.get_by_label("reset layout").click();
    for _ in 0..3 {
        h.run();
    }
    let d = mirrorscope::app::PanelLayout::default();
    let v = h.state();
    assert_eq!(v.layout, d);
    let left = v.map.last_rect.left();
    assert!((left - d.side_width - MAP_OFFSET).abs() < 1.0, "{left}");
}

/// A tab with little to show (intel.mcap's evaluation: no truth) leaves the
/// plots panel at its size, so the other tabs' plots are not squashed and
/// the session does not keep a sliver.
#[test]
fn the_plots_panel_keeps_its_size_whatever_its_tab_shows() {
    let mut h = harness();
    open(&mut h, Path::new("recordings/intel.mcap"));
    // Its scans carry no intensities: the tab plots range by beam instead.
    h.get_by_label_contains("no intensities on this scan: range by beam. frame 0:");
    // The parameter panel says why Zhu's threshold finds nothing, not "0 beams above it".
    h.get_by_label("this frame's scan carries no intensities: Zhu's threshold finds nothing");
    assert!(
        h.query_by_label_contains("beams above the threshold on this frame")
            .is_none()
    );
    let default = mirrorscope::app::PanelLayout::default().plots_height;
    for tab in [
        "intensity by beam",
        "per frame",
        "evaluation",
        "mirror history",
    ] {
        h.get_by_label(tab).click();
        for _ in 0..3 {
            h.run();
        }
        let height = h.state().layout.plots_height;
        assert!(
            (height - default).abs() < 1.0,
            "{tab}: {height} (was {default})"
        );
    }
}

#[test]
fn the_legend_follows_the_layers_and_the_per_frame_tab_marks_the_frame() {
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    let mirror_entry = "confirmed mirror (mirror map), 2-sigma band";
    h.get_by_label(mirror_entry);
    h.get_by_label("intensity (0-255)");
    // Switching the mirror map layer off takes its entries out of the legend.
    h.get_by_label("mirror_map").scroll_to_me();
    h.run();
    h.get_by_label("mirror_map").click();
    h.run();
    assert!(
        !h.state()
            .layers
            .shows(mirrorscope::view::LayerKind::MirrorMap)
    );
    assert!(h.query_by_label(mirror_entry).is_none());
    assert!(
        h.query_by_label("confirmed window (fused detector)")
            .is_none()
    );
    h.get_by_label("scan").scroll_to_me();
    h.run();
    h.get_by_label("scan").click();
    h.run();
    assert!(h.query_by_label("intensity (0-255)").is_none());
    h.get_by_label("mirror_map").scroll_to_me();
    h.run();
    h.get_by_label("mirror_map").click();
    h.run();
    h.get_by_label(mirror_entry);

    // The per-frame tab plots the run's observations and timing with the frame marked.
    h.get_by_label("per frame").click();
    h.run();
    assert_eq!(h.state().plots.tab, mirrorscope::app::PlotTab::PerFrame);
    h.get_by_label_contains("fused observations");
    h.get_by_label_contains("detect + track (us)");
    assert_eq!(h.query_all_by_label("current frame").count(), 2);
}

/// The beams the model-gap layer highlights on the current frame.
fn gap_beams(h: &Harness<'static, Viewer>) -> usize {
    use mirrorscope::view::{LayerKind, Shape};
    match h.state().map.last_list.layer(LayerKind::ModelGap) {
        Some(l) => match &l.shapes[0] {
            Shape::Points { positions, .. } => positions.len(),
            _ => 0,
        },
        None => 0,
    }
}

/// How far each true mirror's line lies from the last whole-recording run's, degrees.
fn true_mirror_angles(h: &Harness<'static, Viewer>) -> Vec<f64> {
    let run = h.state().params.last_run.clone().expect("a finished run");
    let e = run
        .report
        .evaluation
        .clone()
        .expect("the recording has a world");
    e.true_mirrors
        .iter()
        .map(|r| r.angle_error_deg.unwrap_or(f64::INFINITY))
        .collect()
}

/// The Laser sliders: the mount yaw moved to hidden_mount_yaw's 2 deg reruns
/// the recording with its mirrors true and warns while it is set; a range
/// bias leaves which beams return as they were; reset clears both.
#[test]
fn the_laser_sliders_calibrate_the_detectors_and_warn_while_set() {
    use egui::accesskit::Role;
    let mut h = harness();
    open(&mut h, &shared("independent/hidden_mount_yaw.mcap"));
    h.state_mut().timeline.frame = 300;
    wait_while(&mut h, |v| v.params.is_running());
    assert!(true_mirror_angles(&h).iter().all(|a| *a > 1.0));
    assert!(h.query_by_label_contains("the laser is taken as").is_none());
    let returns = |h: &Harness<'static, Viewer>| {
        let p = h.state().pipeline().unwrap().clone();
        p.frame(300).unwrap().beams.len()
    };
    let before = returns(&h);
    h.get_by_role_and_label(Role::Slider, "mount yaw (deg)")
        .set_value_accesskit(2.0);
    h.run();
    assert_eq!(h.state().params.params.laser.mount_yaw_deg, 2.0);
    h.get_by_label_contains("the laser is taken as turned 2.0000 deg");
    h.get_by_label_contains("detected with the laser turned 2.0000 deg");
    wait_while(&mut h, |v| v.params.is_running());
    assert!(
        true_mirror_angles(&h).iter().all(|a| *a <= 0.15),
        "{:?}",
        true_mirror_angles(&h)
    );
    h.get_by_role_and_label(Role::Slider, "range bias (m)")
        .set_value_accesskit(0.02);
    h.run();
    assert_eq!(h.state().params.params.laser.range_bias_m, 0.02);
    h.get_by_label_contains(
        "taken as turned 2.0000 deg from its mount, reporting 1.0000 r + 0.0200 m",
    );
    assert_eq!(returns(&h), before);
    wait_while(&mut h, |v| v.params.is_running());
    h.get_by_label("Reset to the papers' values").scroll_to_me();
    h.run();
    h.get_by_label("Reset to the papers' values").click();
    h.run();
    assert!(h.state().params.params.laser.is_none());
    assert!(h.query_by_label_contains("the laser is taken as").is_none());
    assert!(
        h.query_by_label_contains("detected with the laser")
            .is_none()
    );
    wait_while(&mut h, |v| v.params.is_running());
}

/// Two mirrors meeting at a right angle (`tests/data/mirror_corner`): the
/// corner reach slider at 0 reruns the recording with both stopping short of
/// their corner, where beams bounce off both; back at 1.5 m they reach it.
#[test]
fn the_corner_reach_slider_decides_whether_mirrors_reach_their_corner() {
    use egui::accesskit::Role;
    let (mut h, _dir) = open_test_scene("mirror_corner");
    // The true mirrors in the world's order: the corner's two first.
    let corner = |h: &Harness<'static, Viewer>| true_mirror_lengths(h)[..2].to_vec();
    assert!(corner(&h).iter().all(|l| *l >= 0.98), "{:?}", corner(&h));
    for (reach, reaches) in [(0.0, false), (1.5, true)] {
        h.get_by_role_and_label(Role::Slider, "corner reach (m)")
            .set_value_accesskit(reach);
        h.run();
        assert_eq!(h.state().params.params.track.corner_reach_m, reach);
        wait_while(&mut h, |v| v.params.is_running());
        let lengths = corner(&h);
        assert_eq!(
            lengths.iter().all(|l| *l >= 0.98),
            reaches,
            "{reach}: {lengths:?}"
        );
        assert!(
            reaches || lengths.iter().all(|l| *l < 0.9),
            "{reach}: {lengths:?}"
        );
    }
    // The history of the mirror along y = 0 says how it reached the corner.
    let (id, ends) = known_on_last_frame(&mut h, &|e| e.iter().all(|p| p[1].abs() < 0.05));
    click_mirror(&mut h, id, ends);
    h.get_by_label_contains("grown into a corner with another mirror on");
}

#[test]
fn the_corner_bounces_layer_draws_each_beam_bounced_off_both_mirrors() {
    use mirrorscope::view::{LayerKind, Shape};
    let (mut h, _dir) = open_test_scene("mirror_corner");
    let run = h.state().params.last_run.clone().expect("a finished run");
    let t = *run
        .run
        .corner_tallies
        .iter()
        .find(|t| t.grown.iter().any(|g| g.is_some()))
        .expect("a corner pass that grew a mirror");
    h.state_mut().timeline.frame = t.frame;
    h.run();
    let layer = switch_layer_on(&mut h, LayerKind::CornerBounces);
    h.get_by_label("corner: where the two mirrors meet");
    // Three legs per bounce (laser to the first mirror, to the second, to
    // the return restored through both), a dot at each restored return.
    let bounced: usize = run
        .run
        .corner_tallies_at(t.frame)
        .iter()
        .map(|t| t.bounces)
        .sum();
    let (Shape::Segments { segments, .. }, Shape::Points { positions, .. }) =
        (&layer.shapes[0], &layer.shapes[1])
    else {
        panic!("{:?}", layer.shapes);
    };
    assert_eq!((segments.len(), positions.len()), (3 * bounced, bounced));
    open_section(&mut h, "The run at this frame");
    h.get_by_label_contains(&format!(
        "meet in a corner at (10.00, 0.00): {} beams bounced off both, {} onto a real surface",
        t.bounces, t.verified
    ));
}

#[test]
fn the_end_of_run_layer_draws_what_the_lifts_back_mirror_lost_and_its_history_says_it() {
    use mirrorscope::pipeline::EndOfRunStep;
    use mirrorscope::view::{Color, LayerKind, Shape};
    let (mut h, _dir) = open_test_scene("mirror_lift");
    let run = h.state().params.last_run.clone().expect("a finished run");
    let cut = run
        .run
        .end_of_run
        .iter()
        .find(|e| e.step == EndOfRunStep::CutWhereMirrorsCross)
        .cloned()
        .expect("the back mirror cut where the side mirrors cross it");
    // The back mirror, y = 6.5, on the last frame.
    let (id, ends) = known_on_last_frame(&mut h, &|e| e.iter().all(|p| (p[1] - 6.5).abs() < 0.05));
    assert_eq!(id, cut.track);
    let layer = switch_layer_on(&mut h, LayerKind::EndOfRun);
    h.get_by_label("end: cut off, a mirror crosses");
    let Shape::Segments {
        segments, colors, ..
    } = &layer.shapes[0]
    else {
        panic!("{:?}", layer.shapes);
    };
    // Its two pieces seen only through the side mirrors, each from a corner
    // of the cabin (x = 3.2 and 4.8) outward along y = 6.5; the rest are the
    // ends the join moved to those corners.
    let cross_cut: Vec<_> = segments
        .iter()
        .zip(colors)
        .filter(|(_, c)| **c == Color::EOR_CROSS_CUT)
        .map(|(s, _)| *s)
        .collect();
    assert_eq!(cross_cut.len(), 2, "{segments:?}");
    for [from, to] in cross_cut {
        let outward = if from[0] < 4.0 { -1.0 } else { 1.0 };
        assert!(
            (from[0] - 4.0).abs() > 0.77 && (to[0] - from[0]) * outward > 0.3,
            "{from:?} {to:?}"
        );
        assert!((from[1] - 6.5).abs() < 0.01 && (to[1] - 6.5).abs() < 0.01);
    }
    assert!(colors.contains(&Color::CORNER), "the joins at the corners");
    let [a, b] = cut.others[..] else {
        panic!("{cut:?}: cut by both side mirrors")
    };
    let said = format!("cut where mirror #{a} and mirror #{b} cross it");
    open_section(&mut h, "The run at this frame");
    h.get_by_label_contains(&format!("after the last frame, mirror #{id} {said}"));
    click_mirror(&mut h, id, ends);
    h.get_by_label_contains(&format!("after the last frame: {said}"));
}

#[test]
fn the_tracks_layer_draws_the_tracks_as_they_stood_at_the_frame() {
    use mirrorscope::pipeline::tracks_at;
    use mirrorscope::view::{Color, LayerKind, Shape};
    let (mut h, _dir) = open_test_scene("mirror_lift");
    let run = h.state().params.last_run.clone().expect("a finished run");
    // Frame 200: the back mirror confirmed, running on past the cabin's
    // corners; the side mirrors not tracked yet.
    h.state_mut().timeline.frame = 200;
    h.run();
    let layer = switch_layer_on(&mut h, LayerKind::Tracks);
    h.get_by_label("track as it stood: tentative");
    let stood = tracks_at(&run.run, 200);
    let Some(Shape::Segments {
        segments, colors, ..
    }) = layer.shapes.last()
    else {
        panic!("{:?}", layer.shapes);
    };
    assert_eq!(segments.len(), stood.len());
    assert_eq!(layer.shapes.len(), stood.len() + 1, "a band per track");
    let back = segments
        .iter()
        .zip(colors)
        .find(|(s, _)| s.iter().all(|p| (p[1] - 6.5).abs() < 0.05))
        .expect("the back mirror's track");
    assert_eq!(*back.1, Color::TRACK_CONFIRMED);
    assert!(back.0[0][0].min(back.0[1][0]) < 2.7, "{back:?}");
    // Hovered, it names itself as the side panel's story does.
    let id = stood
        .iter()
        .find(|t| t.ends == *back.0)
        .map(|t| t.track)
        .unwrap();
    // Where along it no scan point lies (a beam under the mouse names the beam).
    let [a, b] = *back.0;
    let data = h.state().pipeline().unwrap().frame(200).unwrap();
    let on = (1..20)
        .map(|k| k as f64 / 20.0)
        .map(|u| {
            h.state()
                .map
                .screen_pos([a[0] + (b[0] - a[0]) * u, a[1] + (b[1] - a[1]) * u])
        })
        .max_by(|p, q| {
            let clear = |s: &egui::Pos2| {
                data.beams
                    .iter()
                    .map(|beam| h.state().map.screen_pos(beam.position).distance(*s))
                    .fold(f32::INFINITY, f32::min)
            };
            clear(p).total_cmp(&clear(q))
        })
        .unwrap();
    h.hover_at(on);
    h.run();
    assert_eq!(
        h.state().map.hover_track.map(|t| t.track),
        Some(id),
        "{:?} at {on:?} in {:?}",
        h.state().map.hover,
        h.state().map.last_rect
    );
    h.get_by_label_contains(&format!(
        "track #{id} at the end of this frame\nconfirmed: "
    ));
    // On the last frame the side mirrors stand too.
    let last = h.state().pipeline().unwrap().len() - 1;
    h.state_mut().timeline.frame = last;
    h.run();
    let shown = h
        .state()
        .map
        .last_list
        .layer(LayerKind::Tracks)
        .unwrap()
        .clone();
    assert_eq!(shown.shapes.len(), tracks_at(&run.run, last).len() + 1);
    assert!(shown.shapes.len() > layer.shapes.len());
}

#[test]
fn a_tentative_track_clicked_shows_its_history_and_why_it_was_never_reported() {
    use mirrorscope::pipeline::tracks_at;
    use mirrorscope::track::DropReason;
    use mirrorscope::view::LayerKind;
    // The corner room: a track seen on two frames and never confirmed.
    let (mut h, _dir) = open_test_scene("mirror_corner");
    let run = h.state().params.last_run.clone().expect("a finished run");
    let mirrorscope::pipeline::RunMap::Tracks(map) = &run.run.map else {
        panic!("the fused run tracks")
    };
    let (t, at) = map
        .dropped
        .iter()
        .find(|(_, _, r)| *r == DropReason::Unconfirmed)
        .map(|(t, at, _)| (t.clone(), *at))
        .expect("a track dropped unconfirmed");
    let frame = t.frames().1;
    h.state_mut().timeline.frame = frame;
    h.run();
    switch_layer_on(&mut h, LayerKind::Tracks);
    let stood = tracks_at(&run.run, frame);
    let s = stood
        .iter()
        .find(|s| s.track == t.id)
        .expect("it stood then");
    assert!(!s.confirmed);
    click_mirror(&mut h, t.id, s.ends);
    h.get_by_label_contains(&format!(
        "not reported: track #{}, dropped at frame {at}: unseen before it was confirmed",
        t.id
    ));
    h.get_by_label_contains(&format!("track #{}: (", t.id));
    h.get_by_label_contains(&format!("{} observations, frames", t.observations()));
}

#[test]
fn the_sonar_layer_draws_each_reading_and_colours_the_echoes_from_the_pane() {
    use mirrorscope::view::{Color, LayerKind, Shape};
    let mut h = harness();
    open(
        &mut h,
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("recordings/yw_corridor.mcap"),
    );
    let run = h.state().params.last_run.clone().expect("a finished run");
    let window = run.report.windows[0].id;
    let t = *run
        .run
        .sonar_tallies
        .iter()
        .find(|t| t.track == window)
        .expect("a sonar reading that met the pane");
    h.state_mut().timeline.frame = t.frame;
    h.run();
    let layer = switch_layer_on(&mut h, LayerKind::Sonar);
    h.get_by_label("sonar: echo from a tracked line");
    // A cone per valid reading of the frame, the pane's echoes in green.
    let rec = h.state().pipeline().unwrap().recording().clone();
    assert_eq!(
        layer.shapes.len(),
        rec.sonar_readings(t.frame).count() + rec.silent_sonar_readings(t.frame).count()
    );
    let echoes = layer
        .shapes
        .iter()
        .filter(|s| matches!(s, Shape::Polygon { stroke, .. } if *stroke == Color::SONAR_ECHO))
        .count();
    let told = run.run.sonar_tallies_at(t.frame);
    let mut echoing: Vec<usize> = told
        .iter()
        .filter(|t| t.verdict == mirrorscope::track::SonarVerdict::Echo)
        .map(|t| t.reading)
        .collect();
    echoing.dedup();
    assert!(
        echoes >= 1 && echoes == echoing.len(),
        "{echoes} of {told:?}"
    );
    open_section(&mut h, "The run at this frame");
    let n = told.iter().filter(|s| s.track == window).count();
    h.get_by_label(&format!(
        "window #{window}'s sonar: {n} echoed from it (a surface)"
    ));
    // Hovered inside a cone that echoed from the pane, the reading names
    // its range and the pane's track.
    let echo = echoing[0];
    let (sonar, reading) = rec.sonar_readings(t.frame).nth(echo).unwrap();
    hover_in_cone(&mut h, &rec, t.frame, sonar, reading.range as f64);
    let cone = h
        .state()
        .map
        .hover_sonar
        .clone()
        .expect("a cone under the mouse");
    assert_eq!(cone.frame_id, reading.frame_id);
    assert_eq!(cone.range, Some(reading.range as f64));
    h.get_by_label_contains(&format!(
        "{}: {:.2} m\necho from track #{window}: a surface is there",
        reading.frame_id, reading.range
    ));
}

/// Hovers the map view inside the cone of the sonar at `sonar` (reaching
/// `reach` metres) of frame `frame`, on its axis where no other cone of the
/// frame reaches and no scan point lies near.
fn hover_in_cone(
    h: &mut Harness<'static, Viewer>,
    rec: &mirrorscope::record::Recording,
    frame: usize,
    sonar: mirrorscope::geom::Pose2,
    reach: f64,
) {
    let cones = mirrorscope::view::sonar_cones(rec, frame, &[]);
    let data = h.state().pipeline().unwrap().frame(frame).unwrap();
    let clear = |p: [f64; 2]| {
        let s = h.state().map.screen_pos(p);
        data.beams
            .iter()
            .map(|beam| h.state().map.screen_pos(beam.position).distance(s))
            .fold(f32::INFINITY, f32::min)
    };
    let at = (4..19)
        .map(|k| k as f64 / 20.0 * reach)
        .map(|r| [sonar.x + r * sonar.yaw.cos(), sonar.y + r * sonar.yaw.sin()])
        .filter(|p| cones.iter().filter(|c| c.contains(*p)).count() == 1)
        .max_by(|p, q| clear(*p).total_cmp(&clear(*q)))
        .expect("a point on the axis in this cone alone");
    assert!(clear(at) > 10.0, "a scan point under the mouse");
    let pos = h.state().map.screen_pos(at);
    h.hover_at(pos);
    h.run();
}

#[test]
fn a_sonar_that_heard_nothing_is_drawn_in_outline_and_says_so() {
    use mirrorscope::view::{Color, LayerKind, Shape};
    // Yang & Wang's corridor: the ring's sonars that heard no echo within 5 m.
    let mut h = harness();
    open(
        &mut h,
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("recordings/yw_corridor.mcap"),
    );
    let rec = h.state().pipeline().unwrap().recording().clone();
    let frame = (0..rec.frames.len())
        .find(|&f| rec.silent_sonar_readings(f).count() > 0)
        .expect("a frame with a silent sonar");
    h.state_mut().timeline.frame = frame;
    h.run();
    let layer = switch_layer_on(&mut h, LayerKind::Sonar);
    h.get_by_label("sonar: no echo within its max range (outline)");
    let (sonar, reading) = rec.silent_sonar_readings(frame).next().unwrap();
    assert!(reading.heard_nothing() && !reading.is_valid());
    let outlines: Vec<&Vec<[f64; 2]>> = layer
        .shapes
        .iter()
        .filter_map(|s| match s {
            Shape::Polygon { points, stroke, .. } if *stroke == Color::SONAR_SILENT => Some(points),
            _ => None,
        })
        .collect();
    assert_eq!(outlines.len(), rec.silent_sonar_readings(frame).count());
    // Its cone runs out to the max range, 5 m.
    let far = outlines[0][1..]
        .iter()
        .map(|p| (p[0] - sonar.x).hypot(p[1] - sonar.y))
        .fold(0.0, f64::max);
    assert!((far - reading.max_range as f64).abs() < 1e-6, "{far}");
    hover_in_cone(&mut h, &rec, frame, sonar, reading.max_range as f64);
    h.get_by_label_contains(&format!(
        "{}: no echo within {:.2} m",
        reading.frame_id, reading.max_range
    ));
}

/// A mirror-clad octagonal column (`tests/data/mirror_octagon`): the run
/// finds all eight faces, and the history of the face that ran on toward the
/// room's corner says head-on hits seen past it cut it short.
#[test]
fn a_columns_face_cut_short_by_the_hits_seen_past_it_says_so_in_its_history() {
    let (mut h, _dir) = open_test_scene("mirror_octagon");
    let lengths = true_mirror_lengths(&h);
    assert_eq!(lengths.len(), 8);
    assert!(
        lengths.iter().all(|l| (0.97..1.04).contains(l)),
        "{lengths:?}"
    );
    // The lower-right face, on x - y = 1.98 from (4.83, 2.85) to (5.15, 3.17).
    let (id, ends) = known_on_last_frame(&mut h, &|e| {
        e.iter()
            .all(|p| (p[0] - p[1] - 1.984).abs() < 0.05 && p[0] > 4.7)
    });
    click_mirror(&mut h, id, ends);
    h.get_by_label_contains("times by head-on hits seen past it");
}

/// An office whose glass front opens onto nothing (`tests/data/window_open`):
/// the run finds the pane as a window, and its history says no beam through
/// it came back, and beams were lost through it.
#[test]
fn a_pane_onto_open_space_is_judged_a_window_by_its_lost_beams_in_its_history() {
    let (mut h, _dir) = open_test_scene("window_open");
    let run = h.state().params.last_run.clone().expect("a finished run");
    assert_eq!(run.report.windows.len(), 1, "{:?}", run.report.windows);
    // The pane, on y = 0 from x = 2 to 8: a window, which a click picks as it does a mirror.
    let last = h.state().pipeline().unwrap().len() - 1;
    h.state_mut().timeline.frame = last;
    h.run();
    let on_the_pane = |e: &[[f64; 2]; 2]| {
        e.iter()
            .all(|p| p[1].abs() < 0.05 && (1.9..8.1).contains(&p[0]))
    };
    let params = &h.state().params;
    assert!(
        !params
            .known_mirrors(last)
            .iter()
            .any(|(_, e)| on_the_pane(e))
    );
    let (id, ends) = *params
        .known_surfaces(last)
        .iter()
        .find(|(_, e)| on_the_pane(e))
        .expect("the window known on the last frame");
    click_mirror(&mut h, id, ends);
    h.get_by_label_contains(&format!("window #{id}: (2.00, "));
    h.get_by_label_contains("0 frames mostly reflected, 0 mostly passed, ");
    h.get_by_label_contains(" lost; ");
    h.get_by_label_contains("judged Window");
    // Below it, its beams frame by frame: lost ones on every frame that counted any.
    let lost = run
        .run
        .surface_tallies
        .iter()
        .filter(|t| t.track == id && t.lost > 0)
        .count();
    assert!(lost >= 20, "{lost}");
    h.get_by_label_contains("frames with some beams reflected: 0, passed: 0, ");
    h.get_by_label_contains(&format!(", lost: {lost} (plotted right: beams per frame"));
}

#[test]
fn the_surface_votes_layer_draws_the_beams_lost_through_the_pane_and_the_story_counts_them() {
    use mirrorscope::view::{Color, LayerKind, Shape};
    let (mut h, _dir) = open_test_scene("window_open");
    let run = h.state().params.last_run.clone().expect("a finished run");
    let window = run.report.windows[0].id;
    // A frame well into the loop whose beams voted lost on the window.
    let t = *run
        .run
        .surface_tallies
        .iter()
        .find(|t| t.frame >= 150 && t.track == window && t.lost > 0)
        .expect("a frame voting on the window");
    h.state_mut().timeline.frame = t.frame;
    h.run();
    // Off by default; its checkbox switches it on, with its legend.
    let lost_entry = "fused: beam lost at a slant";
    assert!(h.query_by_label(lost_entry).is_none());
    let left = h.state().map.last_rect.left();
    let layer = switch_layer_on(&mut h, LayerKind::SurfaceVotes);
    h.get_by_label(lost_entry);
    // Its legend fits the side panel: the map does not move.
    assert_eq!(h.state().map.last_rect.left(), left);
    // A ray from the laser per beam counted: every tally of the frame's beams.
    let counted: usize = run
        .run
        .surface_tallies_at(t.frame)
        .iter()
        .map(|t| t.crossing.reflected + t.crossing.passed + t.crossing.opaque + t.lost)
        .sum();
    let Shape::Segments {
        segments, colors, ..
    } = &layer.shapes[0]
    else {
        panic!("rays first: {:?}", layer.shapes[0]);
    };
    assert_eq!(segments.len(), counted);
    let lavender = Color::VOTE_LOST.with_alpha(70);
    let on_the_pane = segments
        .iter()
        .zip(colors)
        .filter(|(s, c)| **c == lavender && s[1][1].abs() < 0.01)
        .count();
    assert!(on_the_pane >= t.lost, "{on_the_pane} of {}", t.lost);
    // The run at this frame says what the window's beams said.
    open_section(&mut h, "The run at this frame");
    h.get_by_label(&format!(
        "window #{window}'s beams: {} lost at a slant: a vote for glass or a mirror onto open space",
        t.lost
    ));
}

/// Switches layer `kind` on by its checkbox in the side panel (a checkbox:
/// the maps' "from: sonar" shares the sonar layer's label), as a user would,
/// and gives what the map then draws of it.
fn switch_layer_on(
    h: &mut Harness<'static, Viewer>,
    kind: mirrorscope::view::LayerKind,
) -> mirrorscope::view::Layer {
    use egui::accesskit::Role;
    assert!(
        h.state().map.last_list.layer(kind).is_none(),
        "{kind:?} is on"
    );
    h.get_by_role_and_label(Role::CheckBox, kind.name())
        .scroll_to_me();
    h.run();
    h.get_by_role_and_label(Role::CheckBox, kind.name()).click();
    h.run();
    assert!(h.state().layers.shows(kind));
    h.state()
        .map
        .last_list
        .layer(kind)
        .expect("the layer drawn")
        .clone()
}

/// A viewer on the test scene `tests/data/NAME`, written to a directory that
/// lives as long as the returned guard, once its whole-recording run is done.
fn open_test_scene(name: &str) -> (Harness<'static, Viewer>, tempfile::TempDir) {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join(name).with_extension("mcap");
    mirrorscope::io::write_mcap(&common::test_scene_store(name), &file).unwrap();
    let mut h = harness();
    open(&mut h, &file);
    wait_while(&mut h, |v| v.params.is_running());
    (h, dir)
}

/// Goes to the last frame and gives the mirror known there whose ends pass `wanted`.
fn known_on_last_frame(
    h: &mut Harness<'static, Viewer>,
    wanted: &dyn Fn(&[[f64; 2]; 2]) -> bool,
) -> (usize, [[f64; 2]; 2]) {
    let last = h.state().pipeline().unwrap().len() - 1;
    h.state_mut().timeline.frame = last;
    h.run();
    let known = h.state().params.known_mirrors(last);
    *known
        .iter()
        .find(|(_, e)| wanted(e))
        .expect("a mirror known on the last frame")
}

/// Each true mirror's length in the last whole-recording run, over its true length.
fn true_mirror_lengths(h: &Harness<'static, Viewer>) -> Vec<f64> {
    let run = h.state().params.last_run.clone().expect("a finished run");
    let e = run.report.evaluation.clone().expect("a world");
    e.true_mirrors.iter().map(|r| r.length_accuracy).collect()
}

/// Opens the lab simulated with a laser that sweeps while the robot moves
/// (`motion_distortion`), written to a directory that lives as long as the
/// returned guard.
fn open_sweeping_lab(h: &mut Harness<'static, Viewer>) -> tempfile::TempDir {
    use mirrorscope::sim::Effect;
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("lab-sweeping.mcap");
    let model = common::default_model_with(Effect::MotionDistortion(Default::default()));
    mirrorscope::io::write_mcap(&common::simulated_store("lab", &model, 5), &file).unwrap();
    open(h, &file);
    dir
}

/// The Laser section's deskew box on the lab simulated with a laser that
/// sweeps while the robot moves: set, the frame's beams move onto the walls
/// seen from the stamp, the recording reruns with its mirrors at their
/// length, and the panel warns while it is set.
#[test]
fn the_deskew_box_places_each_beam_by_its_own_time() {
    let mut h = harness();
    let _dir = open_sweeping_lab(&mut h);
    assert!(
        true_mirror_lengths(&h).iter().any(|l| *l > 1.1),
        "{:?}",
        true_mirror_lengths(&h)
    );
    // Frame 212 drives at 0.5 m/s: 5 cm over its sweep.
    h.state_mut().timeline.frame = 212;
    h.run();
    let points = |h: &Harness<'static, Viewer>| {
        let p = h.state().pipeline().unwrap().clone();
        p.frame(212).unwrap().beams.clone()
    };
    let smeared = points(&h);
    let deskew = "deskew: each beam at its own time";
    h.get_by_label(deskew).scroll_to_me();
    h.run();
    h.get_by_label(deskew).click();
    h.run();
    assert!(h.state().params.params.laser.deskew);
    h.get_by_label_contains("the laser is taken as sweeping while the robot moves");
    assert_ne!(points(&h), smeared, "the frame's beams move at once");
    wait_while(&mut h, |v| v.params.is_running());
    let fixed = true_mirror_lengths(&h);
    assert!(fixed.iter().all(|l| (0.98..=1.05).contains(l)), "{fixed:?}");
    let no_times = "no scan gives its beams' times";
    assert!(h.query_by_label_contains(no_times).is_none());
    // The deskew is the sweeping lab's: the next recording opens without it.
    // A CARMEN log, which gives no beam times, says it has nothing to deskew.
    open(&mut h, Path::new("recordings/intel.mcap"));
    assert!(h.state().params.params.laser.is_none());
    assert!(h.query_by_label_contains(no_times).is_none());
    h.get_by_label(deskew).scroll_to_me();
    h.run();
    h.get_by_label(deskew).click();
    h.run();
    assert!(h.state().params.params.laser.deskew);
    h.get_by_label_contains(no_times);
}

/// Bookmarks and laser calibrations belong to their recording: opening
/// another file shows its own (none for one not seen before), opening the
/// first again gives its back, and the session keeps them per file. (The
/// bookmarks of the file shown went over to the next file opened, and a
/// calibration set for one file turned every other.)
#[test]
fn each_recording_keeps_its_own_bookmarks_and_calibration() {
    use mirrorscope::app::{RecordingLasers, Session};
    let corridor = shared("independent/corridor60.mcap");
    let intel = PathBuf::from("recordings/intel.mcap");
    let mut h = harness();
    open(&mut h, &corridor);
    h.state_mut().timeline.frame = 123;
    h.state_mut().bookmarks.mark(5, "phantom");
    let mut turned = h.state().params.params.laser;
    turned.mount_yaw_deg = 1.0;
    h.state_mut().calibrate_laser(turned, 0.0);
    wait_while(&mut h, |v| v.params.is_running());
    open(&mut h, &intel);
    assert_eq!(frame(&h), 0);
    assert!(h.state().bookmarks.marks.is_empty());
    assert!(h.state().params.params.laser.is_none());
    assert!(h.query_by_label_contains("the laser is taken as").is_none());
    h.state_mut().bookmarks.mark(2, "door");
    open(&mut h, &corridor);
    let marks = |h: &Harness<'static, Viewer>| -> Vec<(usize, String)> {
        let v = h.state();
        v.bookmarks
            .marks
            .iter()
            .map(|m| (m.frame, m.note.clone()))
            .collect()
    };
    assert_eq!(marks(&h), [(5, "phantom".to_string())]);
    assert_eq!(frame(&h), 123, "where it was left");
    assert_eq!(h.state().params.params.laser, turned);
    h.get_by_label_contains("the laser is taken as turned 1.0000 deg");
    // Through the session's file, each file gets its own at the next start.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("session.toml");
    let session = Session::default().capture(h.state());
    mirrorscope::io::write_toml_file(&session, &file).unwrap();
    let back: Session = mirrorscope::io::read_toml_file(&file).unwrap();
    assert_eq!(back, session);
    let key = |p: &Path| p.display().to_string();
    assert_eq!(
        back.lasers.get(&key(&corridor)),
        Some(&RecordingLasers {
            a: turned,
            b: Default::default()
        })
    );
    assert!(!back.lasers.contains_key(&key(&intel)), "nothing to keep");
    assert_eq!(back.frames.get(&key(&corridor)), Some(&123));
    assert!(
        !back.frames.contains_key(&key(&intel)),
        "left at its first frame"
    );
    let started_on = |path: &Path, session: &Session| {
        let mut v = Viewer::new();
        v.path = Some(path.to_path_buf());
        session.apply(&mut v);
        let marks: Vec<(usize, String)> = v
            .bookmarks
            .marks
            .iter()
            .map(|m| (m.frame, m.note.clone()))
            .collect();
        (marks, v.params.params.laser)
    };
    assert_eq!(
        started_on(&intel, &back),
        (vec![(2, "door".into())], Default::default())
    );
    assert_eq!(
        started_on(&corridor, &back),
        (vec![(5, "phantom".into())], turned)
    );
    // And the next start's window opens it where it was left.
    let mut next = harness();
    next.state_mut().path = Some(corridor.clone());
    back.apply(next.state_mut());
    open(&mut next, &corridor);
    assert_eq!(frame(&next), 123);
    // A session written before calibrations were kept per file held one
    // for all, in its parameters: only its last file keeps it.
    let mut older = Session {
        last_file: Some(intel.clone()),
        ..Session::default()
    };
    older.params.laser.mount_yaw_deg = 1.5;
    assert_eq!(started_on(&intel, &older).1.mount_yaw_deg, 1.5);
    assert!(started_on(&corridor, &older).1.is_none());
}

/// Comparing with a B that deskews (A does not): B's map is drawn from B's
/// recording, calibrated by B's laser; it is the map A draws once A deskews
/// too. (It was drawn from A's recording with B's parameters.)
#[test]
fn compare_draws_bs_map_with_bs_laser() {
    use mirrorscope::app::MapShown;
    use mirrorscope::view::{LayerKind, Shape};
    let mut h = harness();
    let _dir = open_sweeping_lab(&mut h);
    let last = h.state().pipeline().unwrap().len() - 1;
    {
        let v = h.state_mut();
        v.maps.shown = MapShown::Before;
        v.timeline.frame = last;
        v.compare.enabled = true;
        v.compare.b.params.laser.deskew = true;
    }
    let busy = |v: &Viewer| v.compare.b.is_running() || v.params.is_running();
    wait_while(&mut h, busy);
    // The map's pixels where they lie (its key only names the texture).
    let occupancy = |v: &mirrorscope::app::MapView| {
        let layer = v
            .last_list
            .layer(LayerKind::Occupancy)
            .expect("a map is shown");
        match &layer.shapes[0] {
            Shape::Image(i) => (i.min, i.cell, i.width, i.pixels.clone()),
            other => panic!("{other:?}"),
        }
    };
    let (a, b) = (
        occupancy(&h.state().map),
        occupancy(&h.state().compare.view),
    );
    assert_ne!(a, b, "B's map is deskewed, A's is not");
    let mut laser = h.state().params.params.laser;
    laser.deskew = true;
    h.state_mut().calibrate_laser(laser, 0.0);
    wait_while(&mut h, busy);
    assert!(occupancy(&h.state().map) == b, "A deskewed draws B's map");
}

#[test]
fn the_model_gap_panel_names_the_hidden_yaw_and_apply_closes_the_gap_on_the_view() {
    let mut h = harness();
    open(&mut h, &shared("independent/hidden_mount_yaw.mcap"));
    h.state_mut().timeline.frame = 300;
    h.run();
    // Replayed through the default model, the frame disagrees in many beams.
    h.get_by_label("Replay through the model").scroll_to_me();
    h.run();
    h.get_by_label("Replay through the model").click();
    wait_for_simulation(&mut h);
    let before = gap_beams(&h);
    assert!(
        before > 30,
        "{before} disagreeing beams with the default model"
    );
    // Half the beams are off: the Simulate panel warns that world, poses or model do not fit.
    h.get_by_label_contains("the replay in the world is off on");
    h.get_by_label("Model-gap workflow").scroll_to_me();
    h.run();
    h.get_by_label("Model-gap workflow").click();
    h.run();
    h.get_by_label("Run workflow").scroll_to_me();
    h.run();
    h.get_by_label("Run workflow").click();
    h.run();
    assert!(h.state().gap.is_running());
    wait_while(&mut h, |v| v.gap.is_running());
    let out = h.state().gap.outcome.clone().expect("a finished workflow");
    assert_eq!(out.report.found, ["mount_yaw"]);
    h.get_by_label_contains("effects found: gap");
    h.get_by_label_contains("1. mount_yaw {\"yaw_deg\":");
    // Its plots are in the plots panel's tab.
    h.get_by_label("model gap").click();
    h.run();
    h.get_by_label("gap per iteration (held-out frames)");
    // The gap frame by frame: a click low in its middle (its legend holds the
    // top) goes to a frame among the held-out ones; then back.
    h.get_by_label("gap per held-out frame");
    let plot = h
        .get_by_label("gap per held-out frame (click: go to a frame)")
        .rect();
    let at = frame(&h);
    click_at(&mut h, plot.lerp_inside(egui::vec2(0.5, 0.95)));
    let went = frame(&h);
    let held_out = out.per_frame.first().unwrap().frame..=out.per_frame.last().unwrap().frame;
    assert!(
        went != at && held_out.contains(&went),
        "went to {went}, held out {held_out:?}"
    );
    h.state_mut().timeline.frame = at;
    h.run();
    // Apply: the model becomes the Simulate panel's, the frame is replayed with it.
    let dir = tempfile::tempdir().unwrap();
    h.state_mut().export_dir = dir.path().to_path_buf();
    h.get_by_label("Apply").scroll_to_me();
    h.run();
    h.get_by_label("Apply").click();
    h.run();
    wait_for_simulation(&mut h);
    let path = h.state().simulate.model_path.clone();
    let model = mirrorscope::io::read_model_file(Path::new(&path)).unwrap();
    assert!(model.has("mount_yaw"), "{path}");
    let after = gap_beams(&h);
    assert!(after * 5 < before, "{before} -> {after} disagreeing beams");
    assert!(
        h.query_by_label_contains("the replay in the world is off on")
            .is_none()
    );
    h.get_by_label_contains("applied: ");
    // The model turns the laser; the detectors do not know it yet, so every
    // mirror of their run lies turned.
    wait_while(&mut h, |v| v.params.is_running());
    let angles = true_mirror_angles;
    assert!(angles(&h).iter().all(|a| *a > 1.0), "{:?}", angles(&h));
    // "Detect with this calibration": the parameters take the turn, the
    // rerun's mirrors lie true.
    h.get_by_label("Detect with this calibration")
        .scroll_to_me();
    h.run();
    h.get_by_label("Detect with this calibration").click();
    h.run();
    let yaw = h.state().params.params.laser.mount_yaw_deg;
    assert!((yaw - 2.0).abs() < 0.05, "laser yaw {yaw}");
    h.get_by_label_contains("detecting with the laser turned 2.0");
    h.get_by_label_contains("the laser is taken as turned 2.0");
    h.get_by_label_contains("detected with the laser turned 2.0");
    assert!(!h.state().params.params.laser.corrects_ranges());
    wait_while(&mut h, |v| v.params.is_running());
    assert!(angles(&h).iter().all(|a| *a <= 0.15), "{:?}", angles(&h));
    // The replay is the sensor model's: it turns the laser by the model's yaw
    // alone, so it disagrees no more than before the detectors took the turn.
    h.get_by_label("Replay through the model").scroll_to_me();
    h.run();
    h.get_by_label("Replay through the model").click();
    wait_for_simulation(&mut h);
    assert_eq!(gap_beams(&h), after);
    // The messages name a temporary directory and the turn: not in the image.
    h.state_mut().gap.message = None;
    h.get_by_label("Model-gap workflow").scroll_to_me();
    h.run();
    h.snapshot("viewer_hidden_mount_yaw_model_gap");
}

/// A recording opened paged (as the viewer opens a file of
/// `io::paged_from_bytes()` or more, 512 MiB: each scan read from the file when shown or
/// run) shows its scans, and its background run finds what the recording
/// held whole gives.
#[test]
fn a_paged_recording_shows_its_scans_and_runs_as_held_whole() {
    use mirrorscope::io::{TopicChoice, open_paged, read_recording};
    use mirrorscope::pipeline::{Params, Pipeline, run_mirrors, run_report};
    use mirrorscope::view::LayerKind;
    let file = Path::new("recordings/lab.mcap");
    let rec = open_paged(file, &TopicChoice::default(), &|_| {})
        .unwrap()
        .expect("an indexed MCAP in stamp order");
    let pipeline = Arc::new(Pipeline::new(Arc::new(rec)));
    let mut h = Harness::builder()
        .with_size((1100.0, 700.0))
        .with_max_steps(16)
        .wgpu_setup(headless_wgpu_setup())
        .build_ui_state(
            |ui, v: &mut Viewer| v.ui(ui),
            Viewer::with_pipeline(pipeline),
        );
    wait_while(&mut h, |v| v.params.is_running());
    h.state_mut().timeline.frame = 120;
    h.run();
    let scan = h.state().map.last_list.layer(LayerKind::Scan).cloned();
    assert!(
        scan.is_some_and(|l| !l.shapes.is_empty()),
        "the scan is drawn"
    );
    let whole = read_recording(file, &TopicChoice::default(), &|_| {}).unwrap();
    let params = Params::default();
    let want = run_report("lab", &whole, &run_mirrors(&whole, &params), &params);
    let got = h.state().params.last_run.clone().expect("the run finished");
    let ends = |r: &mirrorscope::pipeline::RunReport| {
        r.mirrors
            .iter()
            .chain(&r.windows)
            .map(|m| (m.id, m.start, m.end))
            .collect::<Vec<_>>()
    };
    assert_eq!(ends(&got.report), ends(&want));
    assert_eq!(got.report.mirrors.len(), 2);
}

/// "follow robot": zoomed in on the robot, stepping on keeps it where it was
/// on screen (the camera moves by as far as the recording's poses say it
/// drove); switched off, the view stays and the robot drives out of it.
#[test]
fn a_followed_robot_stays_put_on_screen() {
    let path = shared("independent/corridor60.mcap");
    let rec =
        mirrorscope::io::read_recording(&path, &mirrorscope::io::TopicChoice::default(), &|_| {})
            .unwrap();
    let at = |k: usize| {
        let p = rec.frames[k].pose.expect("corridor60 has poses");
        [p.x, p.y]
    };
    let mut h = harness();
    open(&mut h, &path);
    h.state_mut().timeline.frame = 100;
    h.run();
    let robot = h.state().map.screen_pos(at(100));
    h.hover_at(robot);
    h.run();
    h.input_mut().events.push(egui::Event::Zoom(4.0));
    h.run();
    let zoom = h.state().map.camera.px_per_m;
    let start = h.state().map.screen_pos(at(100));
    let before = h.state().map.camera.center;
    h.get_by_label("follow robot").click();
    h.run();
    for _ in 0..2 {
        h.get_by_label("+10").click();
        h.run();
    }
    assert_eq!(frame(&h), 120);
    let (a, b) = (at(100), at(120));
    let drove = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
    assert!(drove > 0.3, "the robot drives {drove} m in 20 frames");
    let now = h.state().map.screen_pos(b);
    assert!(now.distance(start) < 0.01, "{start:?} -> {now:?}");
    let c = h.state().map.camera.center;
    let moved = [c[0] - before[0], c[1] - before[1]];
    assert!(
        (moved[0] - (b[0] - a[0])).abs() < 1e-9 && (moved[1] - (b[1] - a[1])).abs() < 1e-9,
        "the camera moved {moved:?}, the robot {:?}",
        [b[0] - a[0], b[1] - a[1]]
    );
    // Off again: ten frames on, the robot has moved on screen as far as it drove, zoomed.
    h.get_by_label("follow robot").click();
    h.run();
    h.get_by_label("+10").click();
    h.run();
    let c = at(130);
    let moved = h.state().map.screen_pos(c).distance(now) as f64;
    let drove = ((c[0] - b[0]).powi(2) + (c[1] - b[1]).powi(2)).sqrt();
    assert!(
        (moved - drove * zoom).abs() < 0.5,
        "{moved} px for {drove} m at {zoom} px/m"
    );
    // The copied command says the view follows (switched on by its key, F,
    // also while a slider has the focus, but not while typing a note).
    h.get_by_role_and_label(egui::accesskit::Role::Slider, "intensity threshold")
        .focus();
    h.run();
    h.key_press(Key::F);
    h.run();
    assert!(h.state().map.follow);
    // (The top bar's path field, the first of the window's text fields.)
    h.get_all_by_role(egui::accesskit::Role::TextInput)
        .next()
        .expect("a text field")
        .focus();
    h.run();
    assert!(h.ctx.text_edit_focused());
    h.key_press(Key::F);
    h.run();
    assert!(h.state().map.follow, "F typed into the note");
    h.key_press(Key::Escape);
    h.run();
    let cmd = copy_snapshot_command(&mut h);
    assert!(
        cmd.contains(" --view ") && cmd.ends_with(" --follow"),
        "{cmd}"
    );
}

/// Side by side, "Export view as PNG" is both maps, and the copied command
/// (with `--side-by-side`) gives the same bytes.
#[test]
fn a_side_by_side_view_exports_both_maps() {
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    let dir = tempfile::tempdir().unwrap();
    h.state_mut().export_dir = dir.path().to_path_buf();
    h.state_mut().timeline.frame = 300;
    h.get_by_label("before | after side by side").click();
    h.run();
    let (left, right) = (h.state().map.last_rect, h.state().map_right.last_rect);
    assert!(right.left() > left.right(), "{left:?} {right:?}");
    let cmd = copy_snapshot_command(&mut h);
    assert!(cmd.ends_with(" --side-by-side"), "{cmd}");
    let png = dir.path().join("corridor60_frame000300.png");
    let exported = export_view(&mut h, &png);
    assert_sized_as(&exported, left.union(right));
    assert_eq!(run_copied(&cmd, &png), exported);
}

/// A window made narrower wraps the top bar onto a second row, drawn in the
/// same frame: the pass that wrapped it drew that row clipped to the bar's
/// old height, blank until the next input.
#[test]
fn a_narrowed_window_draws_the_top_bars_second_row_at_once() {
    let mut h = harness();
    h.set_size(egui::vec2(1300.0, 700.0));
    open(&mut h, Path::new("recordings/zhu_corridor.mcap"));
    let row = |h: &Harness<'static, Viewer>| h.get_by_label("light theme").rect();
    let one_row = row(&h);
    // One frame, as a window manager's resize gives one.
    h.set_size(egui::vec2(1000.0, 700.0));
    h.step();
    let wrapped = row(&h);
    assert!(
        wrapped.top() > one_row.bottom(),
        "{wrapped:?} not below {one_row:?}"
    );
    let image = h.render().expect("rendered");
    // The checkbox's label is drawn: some pixel of it differs from the bar's fill.
    let ppp = h.ctx.pixels_per_point();
    let px = |x: f32, y: f32| *image.get_pixel((x * ppp) as u32, (y * ppp) as u32);
    let fill = px(wrapped.right() + 20.0, wrapped.center().y);
    let drawn = (wrapped.left() as u32..wrapped.right() as u32)
        .filter(|&x| px(x as f32, wrapped.center().y) != fill)
        .count();
    assert!(drawn > 10, "{drawn} pixels of the second row drawn");
}

/// A driver reporting intensities from 0 to 1 (the lab's divided by 255):
/// the intensity plot says they lie off the scale and what puts them on it;
/// the Laser section's intensity scale at 255 lets the mirror met head on
/// (frame 389) pass the threshold again.
#[test]
fn the_intensity_scale_slider_puts_a_drivers_intensities_on_the_scale() {
    use egui::accesskit::Role;
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("unit.mcap");
    let store = common::robot_files::lab_intensities_times(1.0 / 255.0);
    mirrorscope::io::write_mcap(&store, &file).unwrap();
    let mut h = harness();
    open(&mut h, &file);
    h.state_mut().timeline.frame = 389;
    h.run();
    let strong = |h: &Harness<'static, Viewer>| {
        let p = h.state().pipeline().unwrap().clone();
        p.frame(389).unwrap().zhu.len()
    };
    assert_eq!(strong(&h), 0);
    h.get_by_label_contains("a fraction of the 0-255 scale the threshold is on");
    h.get_by_role_and_label(Role::Slider, "intensity scale")
        .set_value_accesskit(255.0);
    h.run();
    assert_eq!(h.state().params.params.laser.intensity_scale, 255.0);
    assert_eq!(strong(&h), 1);
    assert!(
        h.query_by_label_contains("a fraction of the 0-255 scale")
            .is_none()
    );
    // Said where the calibration is set and where the recording is described.
    assert!(
        h.query_all_by_label_contains("reporting intensities on a scale of 0 to 1")
            .count()
            >= 1
    );
}

#[test]
fn the_scan_topic_and_pose_source_are_picked_in_the_side_panel() {
    // Two lasers and no /scan: the blind /rear/scan is first in the file.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("two-lasers.mcap");
    mirrorscope::io::write_mcap(&common::robot_files::two_lasers(), &file).unwrap();
    let mut h = harness();
    open(&mut h, &file);
    let rec = h.state().pipeline().unwrap().recording().clone();
    assert_eq!(rec.scan_topic, "/rear/scan");
    assert!(rec.warnings.iter().any(|w| w.contains("2 laser topics")));
    let run = h.state().params.last_run.clone().unwrap();
    assert_eq!(run.report.mirrors.len(), 0, "a blind laser sees no mirror");

    h.get_by_label("scan topic").click();
    h.run();
    h.get_by_label("/front/scan").click();
    h.run();
    wait_while(&mut h, |v| v.is_loading() || v.params.is_running());
    let rec = h.state().pipeline().unwrap().recording().clone();
    assert_eq!(rec.scan_topic, "/front/scan");
    assert_eq!(h.state().topics.scan.as_deref(), Some("/front/scan"));
    let run = h.state().params.last_run.clone().unwrap();
    assert_eq!(run.report.mirrors.len(), 2, "the lab's two mirrors");
    // The pick is the file's: kept for when it opens again (and in the session).
    let key = h.state().recording_key().unwrap();
    let kept = h.state().recording_memories()[&key].topics.clone();
    assert_eq!(kept.scan.as_deref(), Some("/front/scan"));

    // The pose source: wheel odometry instead of the ground truth.
    assert_eq!(rec.pose_topic.as_deref(), Some("/ground_truth/odom"));
    h.get_by_label("pose source").click();
    h.run();
    h.get_by_label("/odom").click();
    h.run();
    wait_while(&mut h, |v| v.is_loading() || v.params.is_running());
    let rec = h.state().pipeline().unwrap().recording().clone();
    assert_eq!(rec.pose_topic.as_deref(), Some("/odom"));
    assert_eq!(rec.scan_topic, "/front/scan", "the scan pick stays");
    let shown = h
        .get_by_label("pose source")
        .accesskit_node()
        .value()
        .unwrap_or_default();
    assert_eq!(shown, "/odom (odom -> base_link)");
    // The copied snapshot command reads the same topics: its image is the export's.
    h.state_mut().export_dir = dir.path().to_path_buf();
    h.state_mut().timeline.frame = 300;
    h.run();
    let cmd = copy_snapshot_command(&mut h);
    assert!(
        cmd.contains(" --scan-topic /front/scan --pose-topic /odom "),
        "{cmd}"
    );
    let png = dir.path().join("two-lasers_frame000300.png");
    let exported = export_view(&mut h, &png);
    assert_eq!(run_copied(&cmd, &png), exported);

    // Through the session's file: the next start reads the file with both picks.
    let session = mirrorscope::app::Session::default().capture(h.state());
    let toml = dir.path().join("session.toml");
    mirrorscope::io::write_toml_file(&session, &toml).unwrap();
    let back: mirrorscope::app::Session = mirrorscope::io::read_toml_file(&toml).unwrap();
    let mut next = harness();
    next.state_mut().path = Some(file.clone());
    back.apply(next.state_mut());
    open(&mut next, &file);
    let rec = next.state().pipeline().unwrap().recording().clone();
    assert_eq!(
        (rec.scan_topic.as_str(), rec.pose_topic.as_deref()),
        ("/front/scan", Some("/odom"))
    );
}

/// The corrected scan layer's points on the corridor's pane (y = 0,
/// 9 <= x <= 15) at the frame shown.
fn corrected_points_on_the_pane(h: &Harness<'static, Viewer>) -> usize {
    use mirrorscope::view::{LayerKind, Shape};
    let Some(layer) = h.state().map.last_list.layer(LayerKind::CorrectedScan) else {
        return 0;
    };
    layer
        .shapes
        .iter()
        .filter_map(|s| match s {
            Shape::Points { positions, .. } => Some(positions),
            _ => None,
        })
        .flatten()
        .filter(|p| p[1].abs() < 0.03 && (9.0..=15.0).contains(&p[0]))
        .count()
}

/// "corrected scan stops at windows": on Yang & Wang's corridor, once the
/// glass is confirmed, the scan_corrected layer's beams through it end on
/// the pane; off, they go on into the room behind.
#[test]
fn the_window_cut_checkbox_ends_the_corrected_beams_on_the_pane() {
    use egui::accesskit::Role;
    let mut h = harness();
    open(
        &mut h,
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("recordings/yw_corridor.mcap"),
    );
    let run = h.state().params.last_run.clone().expect("a run");
    assert_eq!(run.report.windows.len(), 1);
    let confirmed = run.report.windows[0].confirmed_frame;
    let last = h.state().pipeline().unwrap().len() - 1;
    // The frame after the confirmation with the most beams through the pane.
    let through = |h: &Harness<'static, Viewer>, f: usize| {
        let rec = h.state().pipeline().unwrap().recording().clone();
        let laser = rec.laser_pose(f).unwrap();
        rec.scan(f)
            .directions()
            .iter()
            .filter(|d| {
                let (s, c) = laser.yaw.sin_cos();
                let dy = s * d[0] + c * d[1];
                // Where the beam's line meets y = 0, ahead of the laser.
                let t = -laser.y / dy;
                let x = laser.x + t * (c * d[0] - s * d[1]);
                t > 0.0 && (9.0..=15.0).contains(&x)
            })
            .count()
    };
    let f = (confirmed..=last)
        .step_by(10)
        .max_by_key(|&f| through(&h, f))
        .unwrap();
    assert!(
        through(&h, f) > 50,
        "{} beams through the pane at {f}",
        through(&h, f)
    );
    h.state_mut().timeline.frame = f;
    h.run();
    let off = corrected_points_on_the_pane(&h);
    let checkbox = || Role::CheckBox;
    h.get_by_role_and_label(checkbox(), "corrected scan stops at windows")
        .scroll_to_me();
    h.run();
    h.get_by_role_and_label(checkbox(), "corrected scan stops at windows")
        .click();
    h.run();
    assert!(h.state().params.params.correction.cut_at_windows);
    wait_while(&mut h, |v| v.params.is_running());
    let on = corrected_points_on_the_pane(&h);
    eprintln!(
        "frame {f}: {} beams through, on the pane {off} off, {on} on",
        through(&h, f)
    );
    assert!(on as f64 >= 0.9 * through(&h, f) as f64, "{on} on the pane");
    assert!(off * 10 < on, "{off} on the pane without the cut");
}

/// A rerun numbers its lines afresh: the line picked, held under another
/// line's id as a renumbering leaves it, takes the id of the new run's line
/// lying where it lay once the run finishes, and the map marks that one.
#[test]
fn the_line_picked_takes_its_id_in_the_run_that_replaces_the_one_it_was_picked_in() {
    use egui::accesskit::Role;
    use mirrorscope::app::SelectedMirror;
    use mirrorscope::pipeline::TrackFate;
    let mut h = harness();
    open(&mut h, Path::new("recordings/lab.mcap"));
    let run = h.state().params.last_run.clone().expect("a run");
    let mut dropped = run
        .tracks
        .tracks
        .iter()
        .filter(|t| matches!(t.fate, TrackFate::DroppedUnconfirmed { .. }));
    let (line, other) = (
        dropped.next().expect("a dropped line").clone(),
        dropped.next().expect("another").clone(),
    );
    let ends = [line.start, line.end];
    h.state_mut().plots.selected = Some(SelectedMirror { id: other.id, ends });
    h.run();
    // A change that reruns the recording and moves none of its lines.
    h.get_by_role_and_label(Role::CheckBox, "corrected scan stops at windows")
        .scroll_to_me();
    h.run();
    h.get_by_role_and_label(Role::CheckBox, "corrected scan stops at windows")
        .click();
    h.run();
    wait_while(&mut h, |v| v.params.is_running());
    let rerun = h.state().params.last_run.clone().unwrap();
    assert!(!Arc::ptr_eq(&rerun, &run), "no rerun");
    let now = rerun
        .tracks
        .tracks
        .iter()
        .find(|t| [t.start, t.end] == ends)
        .expect("the line where it lay");
    assert_eq!(
        h.state().plots.selected,
        Some(SelectedMirror { id: now.id, ends })
    );
    assert_eq!(h.state().map.marked, Some((now.id, ends)));
    assert_ne!(now.id, other.id);
}

/// The "intensity by beam" tab plots range by beam at a click on "range"
/// (and by itself on a scan without intensities, whose "intensity" is then
/// off limits), with Yang & Wang's gaps: on yw_corridor at frame 275 the
/// mirror's gap is beams 3-20 (the mirror 3.8 m off across the beams that
/// see the wall's 1.2 m each side of it). The pointer there points at a beam
/// as on the intensity plot.
#[test]
fn the_range_plot_shows_yang_and_wangs_gaps_and_points_at_beams() {
    let mut h = harness();
    open(&mut h, Path::new("recordings/yw_corridor.mcap"));
    h.state_mut().timeline.frame = 275;
    h.run();
    h.get_by_label("range").click();
    h.run();
    assert_eq!(h.state().plots.by_beam, mirrorscope::app::ByBeam::Range);
    let data = h.state().pipeline().unwrap().frame(275).unwrap();
    let gap = &data.yang_wang[0].gap;
    assert!(gap.i <= 3 && gap.j >= 20 && gap.j <= 24, "{gap:?}");
    // The gap opens at one of the frame's jumps out over d, all marked.
    assert!(
        data.jump_outs.iter().any(|o| o.beam == gap.i),
        "{:?}",
        data.jump_outs
    );
    h.get_by_label_contains(&format!(
        "frame 275: {} jump(s) out over d, 1 gap(s), 1 taken for a mirror",
        data.jump_outs.len()
    ));
    let (plot, beam) = point_at_the_middle_of(&mut h, "range");
    // 361 beams with equal margins: the middle is beam 180 or a neighbour.
    assert!(beam.abs_diff(180) <= 3, "the middle pointed at beam {beam}");
    // The line above, longer now it names the beam, moved the plot not a point.
    assert_eq!(by_beam_plot(&h, "range"), plot);
    // The next session plots range too.
    let toml = toml::to_string(&mirrorscope::app::Session::default().capture(h.state())).unwrap();
    assert!(toml.contains("by_beam = \"range\""), "{toml}");
    let saved: mirrorscope::app::Session = toml::from_str(&toml).unwrap();
    let mut next = harness();
    saved.apply(next.state_mut());
    assert_eq!(next.state().plots.by_beam, mirrorscope::app::ByBeam::Range);
    h.get_by_label("intensity").click();
    h.run();
    h.get_by_label_contains("frame 275: 3 beams above the threshold 250");

    // A scan without intensities: range by beam, "intensity" off limits.
    open(&mut h, Path::new("recordings/intel.mcap"));
    h.get_by_label_contains("no intensities on this scan: range by beam.");
    assert!(h.get_by_label("intensity").accesskit_node().is_disabled());
}

/// Puts the pointer on the by-beam plot of `what` at `beam` (the plot's
/// beams spread evenly: found from the beams at the middle and 100 pixels
/// right of it, then a pixel at a time).
fn point_at_beam(h: &mut Harness<'static, Viewer>, what: &str, beam: usize) {
    let (plot, middle) = point_at_the_middle_of(h, what);
    // Pixels per beam, from the beam 100 pixels right of the middle.
    h.hover_at(plot.center() + egui::vec2(100.0, 0.0));
    h.run();
    let right = h
        .state()
        .map
        .linked_beam
        .expect("a beam right of the middle");
    let per_beam = 100.0 / (right as f32 - middle as f32);
    let mut x = plot.center().x + (beam as f32 - middle as f32) * per_beam;
    for _ in 0..40 {
        h.hover_at(egui::pos2(x, plot.center().y));
        h.run();
        match h.state().map.linked_beam {
            Some(b) if b == beam => return,
            Some(b) if b < beam => x += 1.0,
            _ => x -= 1.0,
        }
    }
    panic!("the {what} plot never pointed at beam {beam}");
}

/// On yw_corridor's frame 275 beam 147 jumps out over d and opens no gap:
/// the side panel and the range plot (the pointer at it) say why, and the
/// scan's own ranges bear it out: every beam from 148 lies over d beyond
/// beam 147 (or gives no return) up to beam 205, the first back within d,
/// and beam 204 lies within d of beam 205, so no jump back closes it. Beam
/// 2's jump out opens the mirror's gap, said with its verdict.
#[test]
fn the_range_plot_and_the_side_panel_say_why_a_jump_out_opened_no_gap() {
    let mut h = harness();
    open(&mut h, Path::new("recordings/yw_corridor.mcap"));
    h.state_mut().timeline.frame = 275;
    h.run();
    h.get_by_label("range").click();
    h.run();
    let data = h.state().pipeline().unwrap().frame(275).unwrap();
    let d = h.state().pipeline().unwrap().params().yang_wang.gap_jump_m as f32;
    let range = |k: usize| data.beams.iter().find(|b| b.index == k).map(|b| b.range);
    let r147 = range(147).unwrap();
    assert!((148..205).all(|k| range(k).is_none_or(|r| r - r147 > d)));
    let r205 = range(205).unwrap();
    assert!(r205 - r147 <= d && (range(204).unwrap() - r205).abs() <= d);
    let why = format!(
        "beam 205 ({r205:.2} m) is the first back within d (1.50 m) of its {r147:.2} m, but \
         beam 204 ({:.2} m) lies within d of it: the ranges come back gradually, with no \
         jump back (Eq. 4): no gap",
        range(204).unwrap()
    );
    open_section(&mut h, "Yang & Wang gaps");
    h.get_by_label("1 jump(s) out over d (1.50 m) opened no gap:");
    h.get_by_label(&format!("beam 147: {why}"));
    // The range plot says it beside the pointer at beam 147; at beam 2 the gap's verdict.
    point_at_beam(&mut h, "range", 147);
    h.get_by_label(&format!("beam 147 jumps out over d: {why}"));
    point_at_beam(&mut h, "range", 2);
    h.get_by_label_contains(
        "beam 2 jumps out over d: opens the gap 2-22: taken for a mirror (likelihood",
    );
    // Not at a beam that does not jump out.
    point_at_beam(&mut h, "range", 100);
    assert!(!data.jump_outs.iter().any(|o| o.beam == 100));
    assert!(
        h.query_by_label_contains("beam 2 jumps out over d")
            .is_none()
    );
    assert!(
        h.query_by_label_contains("beam 100 jumps out over d")
            .is_none()
    );
}

/// Comparing A (fused) with B (Zhu), the per-frame plots draw both runs'
/// curves, named by their run; without B, A's alone, unnamed.
#[test]
fn comparing_the_per_frame_plots_draw_a_and_b_together() {
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    h.get_by_label("per frame").click();
    h.run();
    h.get_by_label("fused observations");
    compare_with_b_detecting(&mut h, "zhu");
    for name in [
        "A: fused observations",
        "B: zhu observations",
        "A: detect + track (us)",
        "B: detect + track (us)",
    ] {
        h.get_by_label(name);
    }
    assert!(h.query_by_label("fused observations").is_none());
    // Both curves at once: no run to pick for this tab.
    assert!(h.query_by_label("run told:").is_none());
    // Two curves to tell apart: Zhu and the fused detector count
    // observations differently on some frames.
    let (a, b) = (last_run(&h), h.state().compare.b.last_run.clone().unwrap());
    assert_ne!(a.run.detections, b.run.detections);
}

/// Comparing A (fused) with B (Zhu), a mirror clicked on B's view is B's:
/// its history is told from B's run, with B's numbers, and A's view marks
/// it as `B #N`; a mirror clicked on A's view is A's again; the all-tracks
/// and evaluation tabs tell either run; B's line is dropped when B is no
/// longer shown.
#[test]
fn a_line_of_b_clicked_on_bs_view_or_in_its_table_shows_its_history_in_bs_run() {
    use mirrorscope::app::SelectedMirror;
    use mirrorscope::pipeline::ReportMirror;
    let mut h = harness();
    open(&mut h, &shared("independent/corridor60.mcap"));
    compare_with_b_detecting(&mut h, "zhu");
    let a = h.state().params.last_run.clone().unwrap().report.mirrors[0].clone();
    let b = h.state().compare.b.last_run.clone().unwrap();
    assert_eq!(b.params.detector, mirrorscope::pipeline::DetectorKind::Zhu);
    let b = b.report.mirrors[0].clone();
    // The history's first line, as it names a mirror of the report.
    let told = |m: &ReportMirror| {
        format!(
            "mirror #{}: ({:.2}, {:.2})-({:.2}, {:.2}) m, {} observations",
            m.id, m.start[0], m.start[1], m.end[0], m.end[1], m.observations
        )
    };
    assert_ne!(told(&a), told(&b), "A's and B's mirror told alike");
    let last = h.state().pipeline().unwrap().len() - 1;
    h.state_mut().timeline.frame = last;
    h.run();
    let mid = |m: &ReportMirror| [(m.start[0] + m.end[0]) / 2.0, (m.start[1] + m.end[1]) / 2.0];
    let at = h.state().compare.view.screen_pos(mid(&b));
    assert!(h.state().compare.view.last_rect.contains(at));
    click_at(&mut h, at);
    h.run();
    let b_ends = [b.start, b.end];
    let v = h.state();
    assert_eq!(
        v.plots.selected,
        Some(SelectedMirror {
            id: b.id,
            ends: b_ends
        })
    );
    assert!(v.plots.selected_in_b);
    assert_eq!(v.plots.tab, mirrorscope::app::PlotTab::Mirror);
    assert_eq!(v.map.marked, Some((b.id, b_ends)));
    assert_eq!(v.map.mark_label_prefix, "B ");
    assert_eq!(v.compare.view.mark_label_prefix, "");
    h.get_by_label("B's run (zhu):");
    h.get_by_label_contains(&told(&b));
    assert!(h.query_by_label_contains(&told(&a)).is_none());
    // Its export marks B's line, and the copied command says so.
    let dir = tempfile::tempdir().unwrap();
    h.state_mut().export_dir = dir.path().to_path_buf();
    let cmd = copy_snapshot_command(&mut h);
    assert!(cmd.contains(&format!(" --mark-b {} ", b.id)), "{cmd}");
    let png = dir.path().join(format!("corridor60_frame{last:06}.png"));
    let exported = export_view(&mut h, &png);
    assert_eq!(run_copied(&cmd, &png), exported);
    // A's mirror on A's view: A's again.
    let at = h.state().map.screen_pos(mid(&a));
    click_at(&mut h, at);
    h.run();
    let v = h.state();
    assert_eq!(
        v.plots.selected,
        Some(SelectedMirror {
            id: a.id,
            ends: [a.start, a.end]
        })
    );
    assert!(!v.plots.selected_in_b);
    assert_eq!(v.compare.view.mark_label_prefix, "A ");
    h.get_by_label_contains(&told(&a));
    assert!(h.query_by_label_contains("B's run").is_none());
    // The all-tracks tab lists B's lines when asked; a history there is
    // B's line's, told from B's run.
    h.get_by_label("all tracks").click();
    h.run();
    h.get_by_label("B's run").click();
    h.run();
    h.get_by_label(&format!("history #{}", b.id)).click();
    h.run();
    assert!(h.state().plots.selected_in_b);
    assert_eq!(
        h.state().plots.selected,
        Some(SelectedMirror {
            id: b.id,
            ends: b_ends
        })
    );
    h.get_by_label("B's run (zhu):");
    h.get_by_label_contains(&told(&b));
    // And A's again.
    h.get_by_label("all tracks").click();
    h.run();
    h.get_by_label("A's run").click();
    h.run();
    h.get_by_label(&format!("history #{}", a.id)).click();
    h.run();
    assert!(!h.state().plots.selected_in_b);
    h.get_by_label_contains(&told(&a));
    // The evaluation tells either run too, as the table does.
    h.get_by_label("evaluation").click();
    h.run();
    h.get_by_label_contains("fused: 1 confirmed mirror(s)");
    h.get_by_label("B's run").click();
    h.run();
    h.get_by_label_contains("zhu: 1 confirmed mirror(s)");
    assert!(h.query_by_label_contains("fused: ").is_none());
    // B's line again, then B switched off: nothing selected.
    let at = h.state().compare.view.screen_pos(mid(&b));
    click_at(&mut h, at);
    h.run();
    assert!(h.state().plots.selected_in_b);
    // Held under another id, as a renumbering rerun leaves it: B's next run
    // (a change of B's that moves no line) gives it its id in that run (with
    // another tab shown, whose plots do not look the line up).
    h.state_mut().plots.selected = Some(SelectedMirror {
        id: b.id + 7,
        ends: b_ends,
    });
    h.state_mut().plots.tab = mirrorscope::app::PlotTab::Intensity;
    use egui::accesskit::Role;
    let cut = "corrected scan stops at windows";
    h.get_by_role_and_label(Role::CheckBox, cut).scroll_to_me();
    h.run();
    h.get_by_role_and_label(Role::CheckBox, cut).click();
    h.run();
    wait_while(&mut h, |v| v.compare.b.is_running());
    assert!(h.state().compare.b.params.correction.cut_at_windows);
    assert!(!h.state().params.params.correction.cut_at_windows);
    assert_eq!(
        h.state().plots.selected,
        Some(SelectedMirror {
            id: b.id,
            ends: b_ends
        })
    );
    h.get_by_label("compare with B").click();
    h.run();
    h.run();
    assert_eq!(h.state().plots.selected, None);
    h.get_by_label("mirror history").click();
    h.run();
    h.get_by_label("click a confirmed mirror on the map to see its history");
}

/// A clicked mirror's history tells its life: where it started, the
/// stretches that did not observe it (a click goes to the first such frame,
/// where the side panel says what the run made of it), the line lost there
/// before it, and how it ended. On zhu_corridor the fused run's mirror #1
/// was first a track #0 of two gaps, dropped unseen (`explain_cli` checks
/// the words against `run --tracks`).
#[test]
fn a_mirrors_life_is_listed_and_goes_to_its_frames() {
    use egui::accesskit::Toggled;
    let mut h = harness();
    open(&mut h, Path::new("recordings/zhu_corridor.mcap"));
    wait_while(&mut h, |v| v.params.is_running());
    let last = h.state().pipeline().unwrap().len() - 1;
    let clicked = click_the_first_known_mirror(&mut h, last);
    let (id, first) = (clicked.id, clicked.first_frame);
    // Folded away until opened.
    assert!(h.query_by_label_contains("started by").is_none());
    h.get_by_label("its life, frame by frame (why it was lost, or not reported)")
        .click();
    h.run();
    h.get_by_label(&format!("frame {first}: started by a Yang & Wang gap"));
    h.get_by_label("frame 25: track #0 first seen, where it lies");
    let end = format!("frame {last}: at the end: reported as mirror #{id}");
    // The frame shown is the last: its line is the one marked.
    assert_eq!(
        h.get_by_label(&end).accesskit_node().toggled(),
        Some(Toggled::True)
    );
    // The first stretch that did not observe it: a click goes to its first
    // frame, whose line is then the one marked, and the run observed nothing there.
    let unseen = h
        .get_all_by_label_contains(": not observed (")
        .next()
        .unwrap();
    let words = unseen.accesskit_node().label().unwrap_or_default();
    let from: usize = words
        .strip_prefix("frames ")
        .and_then(|w| w.split('-').next())
        .and_then(|f| f.parse().ok())
        .unwrap_or_else(|| panic!("{words}"));
    assert!(from > first, "{words}");
    unseen.click();
    h.run();
    assert_eq!(frame(&h), from);
    h.run();
    assert_eq!(
        h.get_by_label(&words).accesskit_node().toggled(),
        Some(Toggled::True)
    );
    assert_eq!(
        h.get_by_label(&end).accesskit_node().toggled(),
        Some(Toggled::False)
    );
    assert!(words.ends_with("nothing was observed on them"), "{words}");
    open_section(&mut h, "The run at this frame");
    h.get_by_label("no observation on this frame");

    // The life copied as a command prints the lines the history lists.
    let dir = tempfile::tempdir().unwrap();
    h.state_mut().export_dir = dir.path().to_path_buf();
    h.get_by_label("Copy explain command for this line").click();
    h.run();
    let cmd = h
        .state()
        .last_explain_command
        .clone()
        .expect("a copied command");
    assert_eq!(
        cmd,
        format!("mirrorscope explain recordings/zhu_corridor.mcap --track {id}")
    );
    let printed = run_copied_explain(&cmd);
    let lines: Vec<&str> = printed.lines().collect();
    assert_eq!(
        lines[0],
        format!("recordings/zhu_corridor.mcap: mirror #{id}")
    );
    // Its lines are indented by two; what lay where it lay, under an
    // unseen stretch, by four (the command's alone: the GUI's life is the run's).
    let life: Vec<&str> = lines[1..]
        .iter()
        .filter(|l| !l.starts_with("    "))
        .filter_map(|l| l.strip_prefix("  "))
        .collect();
    assert!(lines.iter().any(|l| l.starts_with("    where it lies: ")));
    assert!(life.len() >= 5, "{printed}");
    for line in &life {
        h.get_by_label(line);
    }
    // The frame's story with the parameters shown: saved beside the exports.
    h.state_mut().params.params.yang_wang.min_likelihood = 0.4;
    h.run();
    wait_while(&mut h, |v| v.params.is_running());
    let cmd = copy_frame_explain(&mut h);
    let params = dir
        .path()
        .join(format!("zhu_corridor_frame{from:06}_params.toml"));
    assert_eq!(
        cmd,
        format!(
            "mirrorscope explain recordings/zhu_corridor.mcap --frame {from} --run --params {}",
            params.display()
        )
    );
    let printed = run_copied_explain(&cmd);
    assert!(printed.contains(" vs l 0.40: "), "{printed}");
    assert!(
        printed.contains("The whole-recording run at this frame:\n"),
        "{printed}"
    );
    // Only the detector picked: `--detector`, and no parameter file saved.
    std::fs::remove_file(&params).unwrap();
    h.state_mut().params.params = mirrorscope::pipeline::Params {
        detector: mirrorscope::pipeline::DetectorKind::YangWang,
        ..Default::default()
    };
    h.run();
    wait_while(&mut h, |v| v.params.is_running());
    let cmd = copy_frame_explain(&mut h);
    assert_eq!(
        cmd,
        format!(
            "mirrorscope explain recordings/zhu_corridor.mcap --frame {from} --run --detector yang-wang"
        )
    );
    assert!(!params.exists());
    let printed = run_copied_explain(&cmd);
    assert!(
        printed
            .lines()
            .next()
            .unwrap()
            .ends_with(", detector yang-wang"),
        "{printed}"
    );
}

/// Clicks the side panel's "Copy explain command for this frame" and gives
/// the command copied. Brought into the panel's view first: below it, a
/// click would land on the plots panel under it.
fn copy_frame_explain(h: &mut Harness<'static, Viewer>) -> String {
    let label = "Copy explain command for this frame";
    h.get_by_label(label).scroll_to_me();
    h.run();
    h.get_by_label(label).click();
    h.run();
    h.state()
        .last_explain_command
        .clone()
        .expect("a copied command")
}

/// Runs a copied `mirrorscope explain` command and gives what it printed.
fn run_copied_explain(cmd: &str) -> String {
    let args: Vec<&str> = cmd.split_whitespace().skip(1).collect();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_mirrorscope"))
        .args(&args)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The side panel's story of a frame names the lines its observations went
/// to; a button per line shows that line's history. On zhu_corridor's frame
/// 25 the fused run's gap started track #0, later dropped unseen.
#[test]
fn the_runs_story_at_a_frame_opens_the_history_of_a_line_it_names() {
    let mut h = harness();
    open(&mut h, Path::new("recordings/zhu_corridor.mcap"));
    wait_while(&mut h, |v| v.params.is_running());
    h.state_mut().timeline.frame = 25;
    h.run();
    open_section(&mut h, "The run at this frame");
    h.get_by_label_contains("Yang & Wang gap: started track #0");
    h.get_by_label("history of:");
    // The frame names no other line.
    assert!(h.query_by_label("#1").is_none());
    h.get_by_role_and_label(egui::accesskit::Role::Button, "#0")
        .click();
    h.run();
    h.run();
    assert_eq!(h.state().plots.tab, mirrorscope::app::PlotTab::Mirror);
    assert_eq!(h.state().plots.selected.map(|s| s.id), Some(0));
    h.get_by_label("not reported: track #0, dropped at frame 56: unseen before it was confirmed");
    // Frame 27 observed nothing, but its beams voted on track #0: still named.
    h.state_mut().timeline.frame = 27;
    h.run();
    h.get_by_label_contains("track #0's beams: ");
    h.get_by_role_and_label(egui::accesskit::Role::Button, "#0");
    // Frame 10 names no line: no buttons.
    h.state_mut().timeline.frame = 10;
    h.run();
    h.get_by_label("no observation on this frame");
    assert!(h.query_by_label("history of:").is_none());
}
