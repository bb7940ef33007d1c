//! Two runs of one recording with different parameters, side by side: which
//! confirmed mirrors (and windows) only one of them reports, and which
//! parameters differ. What the GUI's A | B comparison lists.

use serde::Serialize;

use super::evaluation::segment_coverage;
use super::{Params, ReportMirror, RunReport};

/// How one kind of confirmed line (mirrors, or windows) differs between runs A and B.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct LinesDiff {
    /// Reported by A with nothing of B's on it.
    pub only_a: Vec<ReportMirror>,
    /// Reported by B with nothing of A's on it.
    pub only_b: Vec<ReportMirror>,
    /// Ids `(a, b)` of lines both report (one lies on the other: see
    /// [`segment_coverage`]).
    pub both: Vec<(usize, usize)>,
}

/// How run B differs from run A.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct RunDiff {
    /// Confirmed mirrors.
    pub mirrors: LinesDiff,
    /// Confirmed windows (the fused detector).
    pub windows: LinesDiff,
}

impl RunDiff {
    /// Whether both runs report the same mirrors and windows.
    pub fn is_empty(&self) -> bool {
        let empty = |d: &LinesDiff| d.only_a.is_empty() && d.only_b.is_empty();
        empty(&self.mirrors) && empty(&self.windows)
    }
}

/// Whether two reported lines are the same mirror: either lies on the other
/// and they overlap (a short detection of part of a long one counts).
fn same_line(a: &ReportMirror, b: &ReportMirror) -> bool {
    let (ea, eb) = ([a.start, a.end], [b.start, b.end]);
    segment_coverage(ea, eb).is_some() || segment_coverage(eb, ea).is_some()
}

fn diff_lines(a: &[ReportMirror], b: &[ReportMirror]) -> LinesDiff {
    let mut both = Vec::new();
    for ma in a {
        for mb in b.iter().filter(|mb| same_line(ma, mb)) {
            both.push((ma.id, mb.id));
        }
    }
    let only_a = a
        .iter()
        .filter(|m| !both.iter().any(|(ia, _)| *ia == m.id))
        .cloned()
        .collect();
    let only_b = b
        .iter()
        .filter(|m| !both.iter().any(|(_, ib)| *ib == m.id))
        .cloned()
        .collect();
    LinesDiff {
        only_a,
        only_b,
        both,
    }
}

/// The confirmed mirrors and windows of `b` against those of `a` (two runs
/// over the same recording).
pub fn diff_runs(a: &RunReport, b: &RunReport) -> RunDiff {
    RunDiff {
        mirrors: diff_lines(&a.mirrors, &b.mirrors),
        windows: diff_lines(&a.windows, &b.windows),
    }
}

/// One parameter that differs: its dotted name (as in the TOML file, e.g.
/// `zhu.intensity_threshold`) and its value in A and in B.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParamChange {
    /// Dotted name.
    pub name: String,
    /// A's value, as TOML writes it.
    pub a: String,
    /// B's value.
    pub b: String,
}

/// The parameters that differ between `a` and `b`, in the file's order.
pub fn params_diff(a: &Params, b: &Params) -> Vec<ParamChange> {
    let (Ok(ta), Ok(tb)) = (toml::Value::try_from(a), toml::Value::try_from(b)) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    diff_values("", &ta, &tb, &mut out);
    out
}

fn diff_values(prefix: &str, a: &toml::Value, b: &toml::Value, out: &mut Vec<ParamChange>) {
    match (a, b) {
        (toml::Value::Table(ta), toml::Value::Table(tb)) => {
            for (key, va) in ta {
                let name = if prefix.is_empty() {
                    key.clone()
                } else {
                    format!("{prefix}.{key}")
                };
                match tb.get(key) {
                    Some(vb) => diff_values(&name, va, vb, out),
                    None => out.push(ParamChange {
                        name,
                        a: va.to_string(),
                        b: "(absent)".into(),
                    }),
                }
            }
        }
        _ if a != b => out.push(ParamChange {
            name: prefix.to_string(),
            a: a.to_string(),
            b: b.to_string(),
        }),
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::Timing;

    fn mirror(id: usize, start: [f64; 2], end: [f64; 2]) -> ReportMirror {
        ReportMirror {
            id,
            start,
            end,
            alpha: 0.0,
            rho: 0.0,
            covariance: [[0.0; 2]; 2],
            observations: 10,
            first_frame: 0,
            last_frame: 0,
            confirmed_frame: 0,
            confidence: 0.5,
            evidence: None,
        }
    }

    fn report(mirrors: Vec<ReportMirror>) -> RunReport {
        RunReport {
            recording: "r".into(),
            topics: Default::default(),
            detector: "fused".into(),
            frames: 1,
            mirrors,
            windows: Vec::new(),
            timing_us: Timing::default(),
            evaluation: None,
            maps: None,
            laser: None,
        }
    }

    #[test]
    fn mirrors_only_in_one_run_by_hand() {
        // A: a mirror along y = 0 from x = 0 to 1, and one along x = 5.
        // B: the first half of A's first mirror 2 cm off its line (the same
        // mirror, seen shorter), and one along y = 3 that A lacks.
        let a = report(vec![
            mirror(0, [0.0, 0.0], [1.0, 0.0]),
            mirror(1, [5.0, 0.0], [5.0, 1.0]),
        ]);
        let b = report(vec![
            mirror(7, [0.1, 0.02], [0.5, 0.02]),
            mirror(8, [0.0, 3.0], [1.0, 3.0]),
        ]);
        let d = diff_runs(&a, &b);
        assert_eq!(d.mirrors.both, vec![(0, 7)]);
        assert_eq!(
            d.mirrors.only_a.iter().map(|m| m.id).collect::<Vec<_>>(),
            [1]
        );
        assert_eq!(
            d.mirrors.only_b.iter().map(|m| m.id).collect::<Vec<_>>(),
            [8]
        );
        assert!(!d.is_empty());
        // A run against itself differs in nothing.
        let same = diff_runs(&a, &a);
        assert!(same.is_empty());
        assert_eq!(same.mirrors.both, vec![(0, 0), (1, 1)]);
        // 6 cm off the line, or 10 deg turned, is another mirror; so is one
        // on the same line that does not overlap.
        for other in [
            mirror(9, [0.0, 0.06], [1.0, 0.06]),
            mirror(9, [0.0, 0.0], [1.0, 1.0f64.to_radians().tan() * 10.0]),
            mirror(9, [1.2, 0.0], [2.0, 0.0]),
        ] {
            let d = diff_runs(
                &report(vec![mirror(0, [0.0, 0.0], [1.0, 0.0])]),
                &report(vec![other]),
            );
            assert!(d.mirrors.both.is_empty(), "{:?}", d.mirrors);
        }
    }

    #[test]
    fn differing_parameters_by_name() {
        let a = Params::default();
        let mut b = a.clone();
        b.zhu.intensity_threshold = 200.0;
        b.detector = crate::pipeline::DetectorKind::Zhu;
        let d = params_diff(&a, &b);
        let names: Vec<&str> = d.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(names, ["detector", "zhu.intensity_threshold"]);
        assert_eq!((d[1].a.as_str(), d[1].b.as_str()), ("250.0", "200.0"));
        assert!(params_diff(&a, &a).is_empty());
    }
}
