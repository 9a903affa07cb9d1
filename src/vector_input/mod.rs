//! Ignitions and barriers (placeholder).
