//! Helpers shared by test binaries.

#![allow(dead_code)]

pub mod corpus;
