//! The library's integration tests, one test binary (`cargo test --release -p ttas --test it`;
//! a module's tests alone: `--test it frames::`). One binary, not one per file: the crate's
//! generic code is instantiated and optimised once for all of them, and linked once.
//!
//! The binary's global allocator counts allocations per thread (`common::counting_alloc`), so
//! the `*_alloc` modules can prove that a loop allocates nothing while other tests run on the
//! harness's other threads.

mod common;

#[global_allocator]
static GLOBAL: common::counting_alloc::Counting = common::counting_alloc::Counting;

mod continuous_law;
mod control;
mod estimation;
mod estimation_alloc;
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
mod sensing_alloc;
mod sensing_loop;
mod sensors;
mod serde;
mod statics;
mod swing;
mod swing_alloc;
mod swing_cartesian;
mod swing_events;
mod tagline;
mod trig;
mod waves;
mod waves_tabulated;
