//! mirrorscope: see and fix what mirrors and windows do to a 2D LiDAR.
//!
//! Data flows one way: [`io`] reads files into a [`record::Recording`];
//! the [`pipeline`] answers per-frame queries over it; [`view`] turns answers
//! into backend-free draw lists per layer; [`app`] paints them with egui;
//! [`cli`] drives everything from the command line.

pub mod app;
pub mod cli;
pub mod correct;
pub mod detect;
pub mod gap;
pub mod geom;
pub mod grid;
pub mod io;
pub mod pipeline;
pub mod record;
pub mod sim;
pub mod snapshot;
pub mod track;
pub mod validate;
pub mod view;
pub mod words;
