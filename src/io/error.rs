//! Errors of reading and writing files; each names the file and the problem.

use std::path::PathBuf;

use crate::record::WorldError;

/// A file could not be read or written.
#[derive(Debug, thiserror::Error)]
pub enum IoError {
    /// The OS refused (missing file, permissions, disk full).
    #[error("{path}: {cause}")]
    Os {
        /// The file.
        path: PathBuf,
        /// What the OS said (part of the message, so not chained again).
        cause: std::io::Error,
    },
    /// A directory where a file was expected (a memory map of one fails
    /// with "No such device", which says nothing useful).
    #[error("{path}: is a directory, not a file")]
    Directory {
        /// The directory.
        path: PathBuf,
    },
    /// The bytes are not an MCAP file.
    #[error("{path}: not an MCAP file (no MCAP magic at the start)")]
    NotMcap {
        /// The file.
        path: PathBuf,
    },
    /// The MCAP structure is broken beyond what linear reading recovers.
    #[error("{path}: corrupt MCAP: {what}")]
    Mcap {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        what: String,
    },
    /// No channel holds `sensor_msgs/msg/LaserScan`.
    #[error(
        "{path}: no scan topic: no channel of type sensor_msgs/msg/LaserScan (topics: {topics})"
    )]
    NoScanTopic {
        /// The file.
        path: PathBuf,
        /// The topics that are there, comma separated.
        topics: String,
    },
    /// A topic named on the command line is missing or of the wrong type.
    #[error("{path}: topic {topic}: {problem}")]
    Topic {
        /// The file.
        path: PathBuf,
        /// The topic.
        topic: String,
        /// What is wrong.
        problem: String,
    },
    /// A CARMEN log line could not be used.
    #[error("{path}:{line}: {problem}")]
    Carmen {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        problem: String,
    },
    /// The file holds nothing usable (e.g. no laser lines).
    #[error("{path}: {problem}")]
    Empty {
        /// The file.
        path: PathBuf,
        /// What is missing.
        problem: String,
    },
    /// A world description is invalid.
    #[error("{path}: {problem}")]
    World {
        /// The file (or file and channel).
        path: PathBuf,
        /// What is wrong.
        problem: WorldError,
    },
    /// A model, trajectory or parameter file is invalid.
    #[error("{path}: {problem}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        problem: String,
    },
    /// Writing failed.
    #[error("{path}: cannot write: {what}")]
    Write {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        what: String,
    },
}

impl IoError {
    pub(crate) fn os(path: &std::path::Path, cause: std::io::Error) -> Self {
        IoError::Os {
            path: path.to_path_buf(),
            cause,
        }
    }
}
