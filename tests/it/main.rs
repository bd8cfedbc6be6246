//! The cross-module integration tests, in one binary (one link, one process start):
//! analytic reference problems, structural invariants (proptest), integrator convergence and
//! call counts, and the command-line interface.

mod aerial;
mod analytic;
mod blend;
mod cli;
mod integrators;
mod invariants;
mod reproduction;
mod transition;
mod validation;
mod vehicles;
mod examples;
