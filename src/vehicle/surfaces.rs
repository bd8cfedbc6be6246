//! The control surfaces as a set: their wrenches added to τ in the vehicle's order, one at a
//! time or, for surfaces that take the in-plane evaluation, two at a time in packed lanes
//! ([`PairPlan`]). Each surface's load model is [`crate::actuators::ControlSurface`]'s.

use super::Vehicle;
use crate::actuators::{MAX_SURFACES, PairFlow, PlanePair, SectionFlow, SurfacePose};
use nalgebra::{Vector3, Vector6};

/// The surfaces of a vehicle in packed pairs ([`PlanePair`]): the first `first` (0 or 1, so
/// that the pairs cover the rest) one at a time, then `len` pairs of consecutive surfaces, so
/// that their wrenches are added to τ in the vehicle's order, as one at a time.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PairPlan {
    first: usize,
    pub(super) len: usize,
    pairs: [PlanePair; MAX_SURFACES / 2],
}

impl PairPlan {
    /// No pairs.
    pub(super) fn empty() -> Self {
        Self {
            first: 0,
            len: 0,
            pairs: [PlanePair::default(); MAX_SURFACES / 2],
        }
    }

    /// Makes the plan for `v`'s surfaces at `poses` in place; false for fewer than two surfaces
    /// or when one in a pair does not take the in-plane evaluation (the first, alone, may
    /// take either).
    pub(super) fn make(&mut self, v: &Vehicle, poses: &[SurfacePose; MAX_SURFACES]) -> bool {
        let n = v.surfaces.len();
        if n < 2 {
            return false;
        }
        (self.first, self.len) = (n % 2, n / 2);
        let rho = v.environment.water_density_kg_m3;
        for (j, pair) in self.pairs[..self.len].iter_mut().enumerate() {
            let (a, b) = (self.first + 2 * j, self.first + 2 * j + 1);
            match PlanePair::new(
                (&v.surfaces[a], &poses[a]),
                (&v.surfaces[b], &poses[b]),
                rho,
            ) {
                Some(p) => *pair = p,
                None => return false,
            }
        }
        true
    }
}

/// Where the derivative keeps the surfaces' section flows between its two passes.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct SurfaceScratch {
    flows: [SectionFlow; MAX_SURFACES],
    pair_flows: [PairFlow; MAX_SURFACES / 2],
}

#[cfg(test)]
impl SurfaceScratch {
    /// NaN in every flow: for tests that each flow is written before it is read.
    pub(crate) fn nan() -> Self {
        Self {
            flows: [SectionFlow::nan(); MAX_SURFACES],
            pair_flows: [PairFlow::nan(); MAX_SURFACES / 2],
        }
    }
}

impl Vehicle {
    /// Adds each control surface's wrench at `poses` to `tau`, in the vehicle's order, for body
    /// velocity and rate `(v_b, omega_b)` ({b}, m/s and rad/s), with the section flows kept in
    /// `scratch` between the two passes (whatever it holds: each entry is written before it is
    /// read). Every angle of attack is found first, then the loads, so that the surfaces'
    /// arctangents do not wait on one another; `pairs` takes the in-plane surfaces two at a
    /// time.
    #[inline(always)]
    pub(super) fn add_surface_wrenches(
        &self,
        tau: &mut Vector6<f64>,
        poses: &[SurfacePose; MAX_SURFACES],
        pairs: Option<&PairPlan>,
        (v_b, omega_b): (&Vector3<f64>, &Vector3<f64>),
        scratch: &mut SurfaceScratch,
    ) {
        let rho = self.environment.water_density_kg_m3;
        let SurfaceScratch { flows, pair_flows } = scratch;
        match pairs {
            Some(plan) => {
                // Surface 0 alone when the number is odd, then the pairs.
                let single = plan.first == 1;
                let (s0, pose0) = (&self.surfaces[0], &poses[0]);
                let f0 = if single {
                    s0.section_flow_posed(pose0, v_b, omega_b)
                } else {
                    SectionFlow::default()
                };
                let pairs = &plan.pairs[..plan.len];
                for (pair, flow) in pairs.iter().zip(pair_flows.iter_mut()) {
                    *flow = pair.section_flow(v_b, omega_b);
                }
                if single {
                    *tau += s0.wrench_with_flow(pose0, &f0, v_b, omega_b, rho);
                }
                let paired = self.surfaces[plan.first..].chunks_exact(2);
                for ((pair, flow), two) in pairs.iter().zip(&*pair_flows).zip(paired) {
                    let [a, b] = pair.wrenches(flow, (&two[0], &two[1]));
                    *tau += a;
                    *tau += b;
                }
            }
            None => {
                for ((s, pose), flow) in self.surfaces.iter().zip(poses).zip(&mut *flows) {
                    *flow = s.section_flow_posed(pose, v_b, omega_b);
                }
                for ((s, pose), flow) in self.surfaces.iter().zip(poses).zip(&*flows) {
                    *tau += s.wrench_with_flow(pose, flow, v_b, omega_b, rho);
                }
            }
        }
    }
}
