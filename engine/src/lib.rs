//! `tessera-engine`: the OpenGL 2.x state machine. (Being written.)

#![warn(missing_docs)]
