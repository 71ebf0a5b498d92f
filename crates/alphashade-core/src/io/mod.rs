//! Reading point sets and writing shapes.

pub mod output;
pub mod picture;
#[cfg(feature = "png")]
pub mod png;
pub mod read;
pub mod write;
