//! Simulating a whole run: the robot drives a trajectory through a world; the
//! laser sweeps at its rate; odometry drifts; sonar answers when the world has a ring.

use rand::Rng;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use rayon::prelude::*;

use super::model::SensorModel;
use super::scan_sim::{ScanGeometry, frame_rng, simulate_scan};
use super::sonar::sonar_reading;
use super::tracer::Tracer;
use super::trajectory::{LaserPreset, MotionSample, Trajectory};
use crate::geom::{Pose2, normalize_angle};
use crate::record::{PoseTrack, Scan, SonarMount, World, seconds_to_ns};

/// Where the laser sits on the robot (`base_link` -> `laser`), metres.
pub const LASER_MOUNT: Pose2 = Pose2 {
    x: 0.1,
    y: 0.0,
    yaw: 0.0,
};
/// First stamp of a simulated run, ns (2023-11-14T22:13:20Z, as the independent recordings).
pub const START_NS: i64 = 1_700_000_000_000_000_000;
/// Odometry: standard deviation of the run's scale error on speed and turn rate.
const ODOM_SCALE_SIGMA: f64 = 0.02;
/// Odometry: standard deviation of the run's turn-rate bias, rad/s.
const ODOM_BIAS_SIGMA: f64 = 0.005;
/// Salt of the sonar's random stream (kept apart from the laser's).
const SONAR_SALT: u64 = 0x50_4E_41_52;
/// Salt of the odometry's random stream.
const ODOM_SALT: u64 = 0x0D_0D_0D;

/// One simulated sweep with the truth of its moment.
#[derive(Debug, Clone)]
pub struct SimFrame {
    /// Stamp, ns.
    pub stamp_ns: i64,
    /// The sweep.
    pub scan: Scan,
    /// True pose of `base_link` at the stamp.
    pub truth: Pose2,
    /// Odometry pose at the stamp (drifts).
    pub odom: Pose2,
    /// Speed and turn rate at the stamp.
    pub twist: (f64, f64),
    /// One reading per sonar mount (m; +inf for no echo).
    pub sonar: Vec<f32>,
}

/// A simulated run, ready to be written as a recording.
#[derive(Debug, Clone)]
pub struct SimRun {
    /// The world.
    pub world: World,
    /// The laser's beam geometry.
    pub geometry: ScanGeometry,
    /// `base_link` -> laser.
    pub laser_mount: Pose2,
    /// `base_link` -> `sonar_<k>`.
    pub sonar_mounts: Vec<SonarMount>,
    /// Sonar cone opening, rad.
    pub sonar_fov: f64,
    /// Sweeps in time order.
    pub frames: Vec<SimFrame>,
    /// Whether the drive stopped at [`MAX_DURATION_S`](super::MAX_DURATION_S)
    /// short of the trajectory's last waypoint.
    pub cut_short: bool,
}

/// The sonar mounts of the world's ring (sonar 0 forward, counter-clockwise).
pub fn sonar_mounts(world: &World) -> Vec<SonarMount> {
    let Some(ring) = &world.sonar else {
        return Vec::new();
    };
    (0..ring.count)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / ring.count as f64;
            SonarMount {
                frame_id: format!("sonar_{k}"),
                pose: Pose2::new(ring.radius_m * a.cos(), ring.radius_m * a.sin(), a),
            }
        })
        .collect()
}

/// Drives `trajectory` through `world` and simulates every sweep with `model`.
/// The same inputs and seed give the same run, whatever the thread count.
pub fn simulate_run(
    world: &World,
    model: &SensorModel,
    trajectory: &Trajectory,
    seed: u64,
) -> SimRun {
    let geometry = match trajectory.laser {
        LaserPreset::Default => ScanGeometry::default_laser(),
        LaserPreset::Sick => ScanGeometry::sick_like(),
        LaserPreset::Rplidar => ScanGeometry::rplidar_like(),
    };
    let motion = trajectory.drive();
    let truth = PoseTrack::new(
        motion
            .iter()
            .map(|s| (START_NS + seconds_to_ns(s.t), s.pose))
            .collect(),
    );
    let odom = odometry(&motion, seed);
    let end = motion.last().map_or(0.0, |s| s.t);
    let cut_short = trajectory.cut_short(&motion);
    let period = geometry.scan_time as f64;
    let count = (end / period).floor() as usize + 1;
    let tracer = Tracer::new(world);
    let mounts = sonar_mounts(world);
    let fov = world.sonar.as_ref().map_or(0.0, |r| r.fov_deg.to_radians());
    let robot_at = |t: i64| truth.at(t);
    let frames = (0..count)
        .into_par_iter()
        .filter_map(|k| {
            let t = k as f64 * period;
            let stamp_ns = START_NS + seconds_to_ns(t);
            let pose = truth.at(stamp_ns)?;
            let mut rng = frame_rng(seed, k as u64);
            let sim = simulate_scan(
                &tracer,
                model,
                &geometry,
                stamp_ns,
                &robot_at,
                LASER_MOUNT,
                &mut rng,
            )?;
            let mut sonar_rng = frame_rng(seed ^ SONAR_SALT, k as u64);
            let sonar = mounts
                .iter()
                .map(|m| sonar_reading(&tracer, pose.compose(&m.pose), fov, &mut sonar_rng))
                .collect();
            let i = ((t / super::trajectory::STEP_S).round() as usize).min(motion.len() - 1);
            Some(SimFrame {
                stamp_ns,
                scan: sim.scan,
                truth: pose,
                odom: odom[i],
                twist: (motion[i].v, motion[i].w),
                sonar,
            })
        })
        .collect();
    SimRun {
        world: world.clone(),
        geometry,
        laser_mount: LASER_MOUNT,
        sonar_mounts: mounts,
        sonar_fov: fov,
        frames,
        cut_short,
    }
}

impl SimRun {
    /// What to tell the user when the drive was cut short.
    pub fn cut_warning(&self) -> Option<String> {
        self.cut_short.then(|| {
            format!(
                "the drive was cut at the {:.0} s limit before the path's end (its turns \
                 slowed it down): raise speed or max_turn_rate_deg, or drive fewer laps",
                super::MAX_DURATION_S
            )
        })
    }
}

/// Wheel odometry: the true speed and turn rate with a scale error and a
/// turn-rate bias drawn once per run, integrated from the true start pose.
fn odometry(motion: &[MotionSample], seed: u64) -> Vec<Pose2> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ ODOM_SALT);
    let scale_v = 1.0 + ODOM_SCALE_SIGMA * rng.sample::<f64, _>(StandardNormal);
    let scale_w = 1.0 + ODOM_SCALE_SIGMA * rng.sample::<f64, _>(StandardNormal);
    let bias_w = ODOM_BIAS_SIGMA * rng.sample::<f64, _>(StandardNormal);
    let mut pose = motion.first().map_or(Pose2::IDENTITY, |s| s.pose);
    let mut out = Vec::with_capacity(motion.len());
    out.push(pose);
    for w in motion.windows(2) {
        let dt = w[1].t - w[0].t;
        let (v, om) = (w[1].v * scale_v, w[1].w * scale_w + bias_w);
        let mid = pose.yaw + 0.5 * om * dt;
        pose = Pose2::new(
            pose.x + v * dt * mid.cos(),
            pose.y + v * dt * mid.sin(),
            normalize_angle(pose.yaw + om * dt),
        );
        out.push(pose);
    }
    out
}
