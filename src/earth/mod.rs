//! Earth models (placeholder while being written).
