//! The library's closed-loop integration tests: the tension laws in the loop, the continuous law
//! with ideal actuators against a Cartesian reference, the located events, the loop under real
//! sensors and the estimators (with the online bias estimation), and the proofs that these runs
//! allocate nothing (`cargo test --release -p ttas --test closed_loop`; a module alone:
//! `--test closed_loop continuous_law::`). The tests of the parts are `tests/it/`.
//!
//! The binary's global allocator counts allocations per thread (`counting_alloc`), so the
//! `*_alloc` modules can prove that a loop allocates nothing while other tests run on the
//! harness's other threads.

#[path = "../it/common/counting_alloc.rs"]
mod counting_alloc;

#[global_allocator]
static GLOBAL: counting_alloc::Counting = counting_alloc::Counting;

mod bias_estimation;
mod continuous_law;
mod control;
mod elastic_taglines;
mod engine;
mod estimation;
mod estimation_alloc;
mod heading;
mod heading_sensed;
mod sensing_alloc;
mod sensing_loop;
mod swing_alloc;
mod swing_events;
mod timing;
