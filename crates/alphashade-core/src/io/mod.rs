//! Reading point sets and writing shapes.

pub mod read;
pub mod write;
