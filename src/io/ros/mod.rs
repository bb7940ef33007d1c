//! ROS 2 messages mirrorscope reads and writes, and their CDR encoding.
//!
//! Decoding is by schema name; variants that differ between ROS 2 releases are
//! told apart by the schema text (e.g. `sensor_msgs/msg/Range` gained
//! `variance` in Jazzy).

mod cdr;
mod convert;
mod messages;
mod schemas;
mod tf_buffer;
mod tf_tree;

pub use cdr::{CdrError, decode_cdr, encode_cdr};
pub use convert::{
    cdr_channel, laser_scan_msg, odometry_msg, range_msg, tf_msg, transform_msg, world_channel,
};
pub use messages::*;
pub use schemas::{RosType, range_has_variance, schema_text};
pub use tf_buffer::{TfBuffer, TfLookupError};
pub use tf_tree::{PlanarMount, TfTree, frame_name, planar, transform_of};
