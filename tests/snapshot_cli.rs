//! `mirrorscope snapshot` as a user's golden-image test calls it
//! (../shared/spec/cli.md): deterministic bytes, --compare passing on its own
//! output and failing (exit 2, diff written) after a change, every layer name,
//! and clear errors.

use std::path::Path;
use std::process::{Command, Output};

fn mirrorscope(args: &[&str]) -> Output {
    let dir = tempfile::tempdir().unwrap();
    Command::new(env!("CARGO_BIN_EXE_mirrorscope"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        // The GL backend (the default) and a private runtime dir for the loader.
        .env("XDG_RUNTIME_DIR", dir.path())
        .output()
        .expect("run mirrorscope")
}

/// `mirrorscope` with a test's fixed arguments, then this call's.
fn mirrorscope_with(fixed: &[&str], extra: &[&str]) -> Output {
    mirrorscope(&[fixed, extra].concat())
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

const CORRIDOR: &str = "../shared/data/independent/corridor60.mcap";

#[test]
fn snapshots_are_deterministic_and_compare_against_goldens() {
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let shot = |out: &str, extra: &[&str]| {
        let fixed = [
            "snapshot", CORRIDOR, "--frame", "180", "--out", out, "--size", "320x240",
        ];
        mirrorscope_with(&fixed, extra)
    };
    let (a, b) = (p("a.png"), p("b.png"));
    let o = shot(&a, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(shot(&b, &[]).status.success());
    let bytes = std::fs::read(&a).unwrap();
    assert_eq!(
        bytes,
        std::fs::read(&b).unwrap(),
        "the same input gives the same bytes"
    );
    let img = image::open(&a).unwrap().to_rgba8();
    assert_eq!(img.dimensions(), (320, 240));
    // Not a blank image: the scan and the walls are drawn.
    let distinct: std::collections::HashSet<_> = img.pixels().map(|p| p.0).collect();
    assert!(distinct.len() > 10, "{}", distinct.len());
    // The sidecar says what is in it.
    let side: serde_json::Value =
        serde_json::from_slice(&std::fs::read(p("a.json")).unwrap()).unwrap();
    assert_eq!(side["frame"], 180);
    assert_eq!(side["detector"], "fused");
    assert_eq!(side["mirrors"].as_array().unwrap().len(), 1);
    // Its own output as the golden: passes.
    let o = shot(&p("c.png"), &["--compare", &a]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // A parameter change (a lower intensity threshold: more detection points
    // drawn) fails with exit 2 and writes the diff and the new image beside the golden.
    let params = p("p.toml");
    std::fs::write(&params, "[zhu]\nintensity_threshold = 100.0\n").unwrap();
    let o = shot(&p("d.png"), &["--params", &params, "--compare", &a]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("pixels differ"), "{}", stderr(&o));
    assert!(Path::new(&p("a.diff.png")).exists() && Path::new(&p("a.new.png")).exists());
    // A golden of another size fails too, saying so and how to match it
    // (and writing the new image, but no all-red diff).
    std::fs::remove_file(p("a.diff.png")).unwrap();
    let o = mirrorscope_with(
        &["snapshot", CORRIDOR, "--frame", "180", "--size", "200x100"],
        &["--out", &p("s.png"), "--compare", &a],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("is 200x100, the golden")
            && stderr(&o).contains("is 320x240: the sizes differ (render it with --size 320x240)"),
        "{}",
        stderr(&o)
    );
    assert!(!Path::new(&p("a.diff.png")).exists());
    let written = image::open(p("a.new.png")).unwrap().to_rgba8();
    assert_eq!(written.dimensions(), (200, 100));
    // --update rewrites the golden, which then passes.
    let o = shot(
        &p("e.png"),
        &["--params", &params, "--compare", &a, "--update"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = shot(&p("f.png"), &["--params", &params, "--compare", &a]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // The maps: the difference layer draws something a plain view does not.
    let o = shot(
        &p("g.png"),
        &["--map", "difference", "--layers", "occupancy"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = shot(&p("h.png"), &["--map", "off", "--layers", "occupancy"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_ne!(
        std::fs::read(p("g.png")).unwrap(),
        std::fs::read(p("h.png")).unwrap()
    );
}

#[test]
fn every_layer_name_renders_and_bad_requests_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.png");
    let out = out.to_str().unwrap();
    let help = mirrorscope(&["snapshot", "--layers", "help"]);
    assert!(help.status.success());
    let names: Vec<String> = String::from_utf8_lossy(&help.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().next().map(String::from))
        .collect();
    assert!(
        names.len() >= 17 && names.contains(&"occupancy".to_string()),
        "{names:?}"
    );
    for name in &names {
        let o = mirrorscope(&[
            "snapshot", CORRIDOR, "--frame", "180", "--out", out, "--size", "64x48", "--layers",
            name,
        ]);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
    }
    let o = mirrorscope(&["snapshot", CORRIDOR, "--frame", "399", "--out", out]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("corridor60.mcap") && stderr(&o).contains("399 frames"),
        "{}",
        stderr(&o)
    );
    let o = mirrorscope(&[
        "snapshot",
        CORRIDOR,
        "--frame",
        "1",
        "--out",
        out,
        "--layers",
        "scan,mirrors",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("\"mirrors\""), "{}", stderr(&o));
    let o = mirrorscope(&["snapshot", "no/such.mcap", "--frame", "1", "--out", out]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("no/such.mcap"), "{}", stderr(&o));
    let o = mirrorscope(&[
        "snapshot", CORRIDOR, "--frame", "1", "--out", out, "--size", "big",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("--size"), "{}", stderr(&o));
    // A size out of range names the flag and the range, not the recording
    // (which is never read: a missing one does not change the message).
    for size in ["0x0", "15x100", "100x8193", "100000x100000"] {
        let o = mirrorscope(&[
            "snapshot",
            "no/such.mcap",
            "--frame",
            "1",
            "--out",
            out,
            "--size",
            size,
        ]);
        assert_eq!(o.status.code(), Some(1));
        assert_eq!(
            stderr(&o).trim(),
            format!("mirrorscope: --size {size}: each side must be 16 to 8192 pixels"),
        );
    }
    // The bounds themselves render.
    let o = mirrorscope(&[
        "snapshot", CORRIDOR, "--frame", "1", "--out", out, "--size", "16x16",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// A series renders each frame as the single-frame command does, byte for byte.
#[test]
fn a_series_is_the_single_frames() {
    let dir = tempfile::tempdir().unwrap();
    let series = dir.path().join("series");
    let o = mirrorscope(&[
        "snapshot",
        CORRIDOR,
        "--frames",
        "178..=180",
        "--out-dir",
        series.to_str().unwrap(),
        "--size",
        "200x150",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut names: Vec<_> = std::fs::read_dir(&series)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "frame_000178.json",
            "frame_000178.png",
            "frame_000179.json",
            "frame_000179.png",
            "frame_000180.json",
            "frame_000180.png"
        ]
    );
    let single = dir.path().join("one.png");
    let o = mirrorscope(&[
        "snapshot",
        CORRIDOR,
        "--frame",
        "180",
        "--out",
        single.to_str().unwrap(),
        "--size",
        "200x150",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read(&single).unwrap(),
        std::fs::read(series.join("frame_000180.png")).unwrap()
    );
    // Ranges past the end, empty or malformed are user errors.
    for bad in ["398..400", "5..5", "x..3", "7"] {
        let o = mirrorscope(&[
            "snapshot",
            CORRIDOR,
            "--frames",
            bad,
            "--out-dir",
            series.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(1), "{bad}");
        assert!(stderr(&o).contains("--frames"), "{bad}: {}", stderr(&o));
    }
}

/// `--view` and `--region` frame the map by hand: corridor60's mirror lies on
/// y = 0 from x = 6.0 to 6.6 between walls. Centred on (6.3, 0) at 100 px/m
/// in a 200x100 image, the mirror spans pixels x = 70..130 on row 50, the
/// walls continue beyond, and rows 20 and 80 (0.3 m off the wall, inside
/// and outside the corridor) hold no segment.
#[test]
fn a_view_and_a_region_frame_the_map_by_hand() {
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let sized = |out: &str, size: &str, how: &[&str]| {
        let fixed = [
            "snapshot", CORRIDOR, "--frame", "0", "--out", out, "--layers", "world", "--size", size,
        ];
        let o = mirrorscope_with(&fixed, how);
        assert!(o.status.success(), "{}", stderr(&o));
        image::open(out).unwrap().to_rgba8()
    };
    let shot = |out: &str, how: &[&str]| sized(out, "200x100", how);
    let img = shot(&p("view.png"), &["--view", "6.3,0,100"]);
    let rgb = |x: u32, y: u32| {
        let px = img.get_pixel(x, y).0;
        [px[0], px[1], px[2]]
    };
    // The mirror's magenta (255, 60, 200) and the wall's grey (150, 150, 150).
    let mirror = |c: [u8; 3]| c[0] > 200 && c[1] < 120 && c[2] > 150;
    let wall = |c: [u8; 3]| c.iter().all(|&v| (120..=180).contains(&v));
    for x in [75, 100, 125] {
        assert!(mirror(rgb(x, 50)), "x {x}: {:?}", rgb(x, 50));
    }
    for x in [10, 60, 140, 190] {
        assert!(wall(rgb(x, 50)), "x {x}: {:?}", rgb(x, 50));
    }
    for (x, y) in [(100, 20), (100, 80), (10, 20)] {
        assert!(
            rgb(x, y).iter().all(|&v| v < 40),
            "({x}, {y}): {:?}",
            rgb(x, y)
        );
    }
    // The sidecar says where the view looked: the map fills the image but
    // for the panel's 8 px margin, so 184 x 84 px about (6.3, 0) at 100 px/m.
    let side: serde_json::Value =
        serde_json::from_slice(&std::fs::read(p("view.json")).unwrap()).unwrap();
    assert_eq!(side["view"]["px_per_m"], 100.0);
    let visible = |side: &serde_json::Value| -> Vec<f64> {
        serde_json::from_value::<Vec<Vec<f64>>>(side["view"]["visible"].clone())
            .unwrap()
            .concat()
    };
    for (got, want) in visible(&side).iter().zip([5.38, -0.42, 7.22, 0.42]) {
        assert!((got - want).abs() < 1e-9, "{:?}", visible(&side));
    }
    // A region is fitted as the GUI's Fit fits: whole, at 90% of the zoom
    // that just holds it (min(184 / 2, 84 / 1) * 0.9 = 75.6 px/m), centred.
    let region = shot(&p("region.png"), &["--region", "5.3,-0.5,7.3,0.5"]);
    let side: serde_json::Value =
        serde_json::from_slice(&std::fs::read(p("region.json")).unwrap()).unwrap();
    assert!((side["view"]["px_per_m"].as_f64().unwrap() - 75.6).abs() < 1e-9);
    let v = visible(&side);
    assert!(
        v[0] < 5.3 && v[1] < -0.5 && v[2] > 7.3 && v[3] > 0.5,
        "{v:?}"
    );
    assert!(mirror(region.get_pixel(100, 50).0[..3].try_into().unwrap()));
    assert!(region != img);
    // Without either, the view is fitted: the whole 14 m corridor.
    let fitted = shot(&p("fit.png"), &[]);
    assert!(fitted != img);
    // Side by side, both maps share the view: with the 8 px margin and
    // spacing, two 188 px maps whose centres are pixels 102 and 298.
    let both = sized(
        &p("both.png"),
        "400x100",
        &["--view", "6.3,0,100", "--side-by-side"],
    );
    let at = |x: u32| -> [u8; 3] { both.get_pixel(x, 50).0[..3].try_into().unwrap() };
    for centre in [102, 298] {
        assert!(
            mirror(at(centre)) && wall(at(centre - 60)) && wall(at(centre + 60)),
            "{centre}"
        );
    }
    // Bad views are named.
    for (how, says) in [
        (["--view", "6.3,0"], "expected X,Y,PX_PER_M"),
        (["--view", "6.3,0,nan"], "finite numbers"),
        (["--view", "6.3,0,0"], "the zoom must be"),
        (["--region", "7,0,5,1"], "XMIN must be below XMAX"),
        (["--region", "0,0,1e9,1"], "pixels per metre, outside"),
    ] {
        let bad = p("bad.png");
        let mut a = vec!["snapshot", CORRIDOR, "--frame", "0", "--out", &bad];
        a.extend_from_slice(&how);
        let o = mirrorscope(&a);
        assert!(
            !o.status.success() && stderr(&o).contains(says),
            "{how:?}: {}",
            stderr(&o)
        );
    }
}

/// `--params-b`: A (the defaults: fused) and B (Zhu with a threshold no beam
/// passes, so no mirror) side by side with one camera, as the GUI's "compare
/// with B" shows them. At 400x200 centred on corridor60's mirror (x = 6.0 to
/// 6.6 on y = 0) at 100 px/m, each map is 188 px wide with its centre at
/// pixel 102 (A) and 298 (B), as side by side: A's confirmed mirror (white)
/// runs to within a pixel of 30 px either side of its centre (its ends lie
/// within a millimetre of 6.0 and 6.6, so the end pixels are partly covered)
/// and stops before 45 px; B draws none.
#[test]
fn an_a_b_comparison_shows_each_parameter_set_with_one_camera() {
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    std::fs::write(
        p("b.toml"),
        "detector = \"zhu\"\n[zhu]\nintensity_threshold = 255.0\n",
    )
    .unwrap();
    let fixed = [
        "snapshot",
        CORRIDOR,
        "--frame",
        "398",
        "--layers",
        "mirror_map",
        "--size",
        "400x200",
        "--view",
        "6.3,0,100",
    ];
    let out = p("ab.png");
    let o = mirrorscope_with(&fixed, &["--out", &out, "--params-b", &p("b.toml")]);
    assert!(o.status.success(), "{}", stderr(&o));
    let img = image::open(&out).unwrap().to_rgba8();
    let white = |x: u32, y: u32| img.get_pixel(x, y).0[..3].iter().all(|&v| v > 230);
    let rows: Vec<u32> = (0..200).filter(|&y| white(102, y)).collect();
    assert!(!rows.is_empty(), "A shows its mirror");
    assert!(
        rows.iter()
            .any(|&y| white(73, y) && white(131, y) && !white(57, y) && !white(147, y)),
        "A's mirror spans 6.0 to 6.6 m: rows {rows:?}"
    );
    for x in [268, 298, 328] {
        assert!(!(0..200).any(|y| white(x, y)), "B shows no mirror at {x}");
    }
    // The sidecar says what each shows.
    let side: serde_json::Value =
        serde_json::from_slice(&std::fs::read(p("ab.json")).unwrap()).unwrap();
    assert_eq!(side["detector"], "fused");
    assert_eq!(side["b"]["detector"], "zhu");
    assert_eq!(side["b"]["params"]["zhu"]["intensity_threshold"], 255.0);
    assert_eq!(side["b"]["mirrors"].as_array().unwrap().len(), 0);
    let a = &side["mirrors"].as_array().unwrap()[0];
    for (end, x) in [("start", 6.0), ("end", 6.6)] {
        assert!((a[end][0].as_f64().unwrap() - x).abs() < 0.03, "{a}");
        assert!(a[end][1].as_f64().unwrap().abs() < 0.03, "{a}");
    }
    // A alone has no "b"; both at once, a bad B file and side by side are refused.
    let alone = p("a.png");
    assert!(
        mirrorscope_with(&fixed, &["--out", &alone])
            .status
            .success()
    );
    let side: serde_json::Value =
        serde_json::from_slice(&std::fs::read(p("a.json")).unwrap()).unwrap();
    assert!(side.get("b").is_none());
    std::fs::write(p("bad.toml"), "[zhu]\nintensity_threshold = 999.0\n").unwrap();
    for (extra, says) in [
        (vec!["--params-b", &p("bad.toml")], "bad.toml"),
        (
            vec!["--params-b", &p("b.toml"), "--side-by-side"],
            "cannot be used with",
        ),
    ] {
        let bad = p("bad.png");
        let mut args = vec!["--out", &bad];
        args.extend(extra);
        let o = mirrorscope_with(&fixed, &args);
        assert!(
            !o.status.success() && stderr(&o).contains(says),
            "{args:?}: {}",
            stderr(&o)
        );
        assert!(!std::path::Path::new(&bad).exists());
    }
}

/// `--follow` in a series: a view centred on the robot at the first frame
/// stays on it (its pose from the recording, read here by the library), as
/// the GUI's "follow robot" keeps it; without, the robot drives out of it.
#[test]
fn a_followed_series_keeps_the_robot_in_view() {
    let rec = mirrorscope::io::read_recording(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join(CORRIDOR),
        &mirrorscope::io::TopicChoice::default(),
        &|_| {},
    )
    .unwrap();
    let pose = |k: usize| rec.frames[k].pose.expect("corridor60 has poses");
    let (first, last) = (pose(120), pose(140));
    assert!(
        (last.x - first.x).hypot(last.y - first.y) > 0.6,
        "it drives past its own length"
    );
    let dir = tempfile::tempdir().unwrap();
    let view = format!("{},{},100", first.x, first.y);
    let series = |name: &str, follow: bool| {
        let out = dir.path().join(name);
        let mut a = vec![
            "snapshot",
            CORRIDOR,
            "--frames",
            "120..=140",
            "--out-dir",
            out.to_str().unwrap(),
            "--size",
            "200x100",
            "--layers",
            "robot",
            "--view",
            &view,
        ];
        if follow {
            a.push("--follow");
        }
        let o = mirrorscope(&a);
        assert!(o.status.success(), "{}", stderr(&o));
        out
    };
    // 10 cm behind the robot's origin, inside its 0.5 m triangle (ahead of the
    // origin the laser's dot may sit): where that is on screen at frame k in
    // a view centred on the robot's frame-k position, at 100 px/m.
    let behind = |k: usize| {
        let p = pose(k);
        let q = p.transform_point([-0.1, 0.0]);
        let (dx, dy) = (q[0] - p.x, q[1] - p.y);
        ((100.0 + dx * 100.0) as u32, (50.0 - dy * 100.0) as u32)
    };
    let robot_fill = |dir: &Path, k: usize, at: (u32, u32)| {
        let img = image::open(dir.join(format!("frame_{k:06}.png")))
            .unwrap()
            .to_rgba8();
        img.get_pixel(at.0, at.1).0[..3].iter().all(|&v| v > 200)
    };
    let followed = series("followed", true);
    for k in [120, 130, 140] {
        assert!(robot_fill(&followed, k, behind(k)), "frame {k}");
    }
    let side: serde_json::Value =
        serde_json::from_slice(&std::fs::read(followed.join("frame_000140.json")).unwrap())
            .unwrap();
    assert_eq!(side["view"]["follows_robot"], true);
    let center: Vec<f64> = serde_json::from_value(side["view"]["center"].clone()).unwrap();
    assert!((center[0] - last.x).abs() < 1e-9 && (center[1] - last.y).abs() < 1e-9);
    // A fixed view: frame 120 the same, and by frame 140 the robot has left the spot.
    let fixed = series("fixed", false);
    assert!(robot_fill(&fixed, 120, behind(120)));
    assert!(!robot_fill(&fixed, 140, behind(120)));
    assert_eq!(
        std::fs::read(fixed.join("frame_000120.png")).unwrap(),
        std::fs::read(followed.join("frame_000120.png")).unwrap()
    );
    // --follow needs a view to move.
    let o = mirrorscope(&[
        "snapshot",
        CORRIDOR,
        "--frame",
        "1",
        "--out",
        "/dev/null",
        "--follow",
    ]);
    assert!(
        stderr(&o).contains("--follow moves a view"),
        "{}",
        stderr(&o)
    );
}

/// `--mark N` draws line N of the run (the lab's first line dropped
/// unconfirmed, numbered as `run --tracks` numbers it) where it stood last:
/// with the view centred on its middle, the image's centre pixel has the
/// selection's colour, and the sidecar names the line. A line the run never
/// tracked is an error naming the flag.
#[test]
fn a_marked_line_is_drawn_where_it_stood_last() {
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let lab = "recordings/lab.mcap";
    let o = mirrorscope(&[
        "run",
        lab,
        "--report",
        &p("r.json"),
        "--tracks",
        &p("t.json"),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let tracks: serde_json::Value =
        serde_json::from_slice(&std::fs::read(p("t.json")).unwrap()).unwrap();
    let line = tracks["tracks"]
        .as_array()
        .unwrap()
        .iter()
        .find(|t| t["fate"] == "dropped_unconfirmed")
        .expect("a line dropped unconfirmed")
        .clone();
    let xy = |v: &serde_json::Value| [v[0].as_f64().unwrap(), v[1].as_f64().unwrap()];
    let (a, b) = (xy(&line["start"]), xy(&line["end"]));
    let mid = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
    let view = format!("{},{},100", mid[0], mid[1]);
    let id = line["id"].as_u64().unwrap().to_string();
    let frame = line["last_frame"].as_u64().unwrap().to_string();
    let shot = |out: &str, extra: &[&str]| {
        let fixed = [
            "snapshot", lab, "--frame", &frame, "--size", "400x300", "--view", &view, "--out", out,
        ];
        mirrorscope_with(&fixed, extra)
    };
    let centre = |png: &str| {
        let img = image::open(png).unwrap().to_rgba8();
        let px = img.get_pixel(200, 150).0;
        [px[0], px[1], px[2]]
    };
    // egui's selection colour, as the GUI marks a line picked.
    let selected = [192u8, 222, 255];
    let near = |c: [u8; 3]| (0..3).all(|i| c[i].abs_diff(selected[i]) <= 12);
    let o = shot(&p("marked.png"), &["--mark", &id]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        near(centre(&p("marked.png"))),
        "{:?}",
        centre(&p("marked.png"))
    );
    let side: serde_json::Value =
        serde_json::from_slice(&std::fs::read(p("marked.json")).unwrap()).unwrap();
    assert_eq!(side["marked"]["id"], line["id"]);
    assert_eq!(side["marked"]["start"], line["start"]);
    assert_eq!(side["marked"]["end"], line["end"]);
    assert_eq!(side["marked"]["fate"], "dropped unconfirmed");
    // Unmarked: not drawn there, and the sidecar has no "marked".
    let o = shot(&p("plain.png"), &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        !near(centre(&p("plain.png"))),
        "{:?}",
        centre(&p("plain.png"))
    );
    let side: serde_json::Value =
        serde_json::from_slice(&std::fs::read(p("plain.json")).unwrap()).unwrap();
    assert!(side.get("marked").is_none());
    // Comparing with B (here the same parameters), A's line is marked over
    // both views, named as A's over B's, as the GUI marks it.
    let shot_ab = |out: &str, extra: &[&str]| {
        let fixed = [
            "snapshot",
            lab,
            "--frame",
            &frame,
            "--size",
            "800x300",
            "--view",
            &view,
            "--params-b",
            "assets/params/default.toml",
            "--out",
            out,
        ];
        mirrorscope_with(&fixed, extra)
    };
    // Somewhere within 8 px of (x, y): each view's centre, below its title.
    let near_at = |png: &str, x: u32, y: u32| {
        let img = image::open(png).unwrap().to_rgba8();
        (x - 8..=x + 8).any(|i| {
            (y - 8..=y + 8).any(|j| {
                let px = img.get_pixel(i, j).0;
                near([px[0], px[1], px[2]])
            })
        })
    };
    for (out, extra, marked) in [
        ("ab.png", vec!["--mark", &id], true),
        ("ab_plain.png", vec![], false),
    ] {
        let o = shot_ab(&p(out), &extra);
        assert!(o.status.success(), "{}", stderr(&o));
        assert_eq!(near_at(&p(out), 200, 158), marked, "A's view of {out}");
        assert_eq!(near_at(&p(out), 598, 158), marked, "B's view of {out}");
    }
    // B's line N (B here has A's parameters, so the same line): marked over
    // both too, and the sidecar says whose run it is of.
    let o = shot_ab(&p("b.png"), &["--mark-b", &id]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(near_at(&p("b.png"), 200, 158) && near_at(&p("b.png"), 598, 158));
    let side: serde_json::Value =
        serde_json::from_slice(&std::fs::read(p("b.json")).unwrap()).unwrap();
    assert_eq!(
        (&side["marked"]["run"], &side["marked"]["id"]),
        (&"b".into(), &line["id"])
    );
    let o = shot_ab(&p("b_none.png"), &["--mark-b", "999"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("--mark-b 999: the run tracked no line #999"),
        "{}",
        stderr(&o)
    );
    // Without B there is no B's line to mark.
    let o = shot(&p("no_b.png"), &["--mark-b", &id]);
    assert_ne!(o.status.code(), Some(0));
    assert!(stderr(&o).contains("--params-b"), "{}", stderr(&o));
    // A line the run never tracked.
    let o = shot(&p("none.png"), &["--mark", "999"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("--mark 999: the run tracked no line #999 (its lines: 0, 1,"),
        "{}",
        stderr(&o)
    );
    assert!(!Path::new(&p("none.png")).exists());
}
