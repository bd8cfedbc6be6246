//! The cross-module integration tests, in one binary (one link, one process start):
//! analytic reference problems, structural invariants (proptest), integrator convergence and
//! call counts, the command-line interface, and the library's standard output writer.

mod actuator_dynamics;
mod adaptive;
mod aerial;
mod analytic;
mod animate;
mod bad_inputs;
mod blend;
mod cfd_damping;
mod cli;
mod continuity;
mod depth_rating;
mod derivatives;
mod determinism;
mod examples;
mod hull_estimate;
mod imo;
mod in_memory;
mod integrators;
mod invariants;
mod layers;
mod modes;
mod no_panic;
mod output_targets;
mod plots;
mod remus100;
mod reproduction;
mod transition;
mod trim;
mod validation;
mod vehicles;
mod writer;
