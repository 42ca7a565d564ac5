//! (lowering: being written)
