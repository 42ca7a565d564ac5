//! Meshes of the bundled scenes (being written).
