//! CPU mirrors of the WGSL kernels in `shaders/`, one file per shader with the same name,
//! written to read like the shader (same operations in the same order, in `f32`), so the two
//! backends can be compared tightly.

pub mod huygens;
