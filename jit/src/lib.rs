//! `tessera-jit`: compiles the typed IR with Cranelift into 8-wide kernels. (Being written.)

#![warn(missing_docs)]
