//! Experiment descriptions: YAML manifests (a scene is a manifest of one run), their
//! validation with errors that name file, line and key, grid expansion with stable run
//! ids, and their translation into [`RunSpec`]s.
//!
//! [`RunSpec`]: crate::simulation::RunSpec

mod build;
mod error;
mod hash;
pub mod locate;
mod manifest;
mod params;
pub mod registry;
mod scene;
pub mod shard;
mod text;

pub use error::SceneError;
pub use manifest::{
    load_grid, load_manifest, parse_grid, parse_manifest, Axis, Grid, Manifest, PlannedRun,
    DEFAULT_MAX_RUNS,
};
/// A YAML value's text in messages, for sections read outside this module (`fit:`).
pub(crate) use params::show;
pub use scene::{parse_scene, Scene};
pub use text::Text;
