//! Experiment descriptions: YAML scenes (one run each, for now), their validation with
//! errors that name file, line and key, and their translation into [`RunSpec`]s.
//!
//! [`RunSpec`]: crate::simulation::RunSpec

mod error;
pub mod locate;
mod scene;

pub use error::SceneError;
pub use scene::{load_scene, parse_scene, Scene};
