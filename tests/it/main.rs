//! The library's integration tests of its parts: frames, taglines, statics, the sea, the swing
//! model, the integrators, serde, reliability and the module picture
//! (`cargo test --release -p ttas --test it`; a module alone: `--test it frames::`). The
//! closed-loop runs are the other test binary, `tests/closed_loop/`. Two binaries, not one per
//! file: the crate's generic code is instantiated and optimised once per binary and linked once,
//! and the two compile side by side.
//!
//! The binary's global allocator counts allocations per thread (`common::counting_alloc`), so
//! `ode_alloc` can prove that stepping allocates nothing while other tests run on the harness's
//! other threads.

mod common;

#[global_allocator]
static GLOBAL: common::counting_alloc::Counting = common::counting_alloc::Counting;

mod any_plant_alloc;
mod bus_timing;
mod frames;
mod gravity;
mod layering;
mod named_params;
mod no_panic;
mod ode;
mod ode_alloc;
mod rao_interpolation;
mod rao_loader;
mod reliability;
mod rigid_body;
mod rigid_statics;
mod sensors;
mod serde;
mod spec;
mod statics;
mod swing;
mod swing_cartesian;
mod tagline;
mod trig;
mod waves;
mod waves_tabulated;
mod wind;
