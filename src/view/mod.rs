//! Backend-free drawing: each layer turns pipeline answers into a list of
//! shapes in map coordinates (metres); `app` paints them with egui, and a
//! headless renderer can paint the very same lists.

mod beam_marker;
mod camera;
mod color;
mod corner_layer;
mod corrected_scan_layer;
mod draw_list;
mod end_of_run_layer;
mod layers;
mod legend;
mod metric_grid;
mod model_gap_layer;
mod observation_layer;
mod occupancy_layer;
mod recorded_scan_layer;
mod robot_layer;
mod scan_layer;
mod selection_marker;
mod simulated_layer;
mod sonar_layer;
mod surface_vote_layer;
mod track_layer;
mod trajectory_layer;
mod true_mirror_layer;
mod world_layer;
mod yang_wang_layers;
mod zhu_layers;

pub use beam_marker::beam_marker;
pub use camera::Camera;
pub use color::{Color, intensity_color, material_color};
pub use corner_layer::bounce_color;
pub use draw_list::{DrawList, GridImage, Layer, Shape};
pub use end_of_run_layer::edit_color;
pub use layers::{FrameExtras, LayerKind, LayerSet, build_frame_view};
pub use legend::{ColorBar, Legend, LegendEntry, legend_for};
pub use metric_grid::{ScaleBar, grid_layer, grid_step, scale_bar};
pub use observation_layer::fate_color;
pub use occupancy_layer::{difference_image, occupancy_image};
pub use selection_marker::selection_marker;
pub use sonar_layer::{SonarCone, sonar_color, sonar_cones};
pub use surface_vote_layer::vote_color;
pub use track_layer::track_color;
