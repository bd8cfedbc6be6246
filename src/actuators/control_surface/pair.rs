//! Two in-plane control surfaces evaluated side by side in packed pairs (`wide::f64x2`, lane 0
//! and lane 1): the in-plane path of `evaluate` with the same kernel (`kernel`) at lane type
//! `f64x2`. The vehicle builds a [`PlanePair`] when the poses change and calls its two passes
//! in the derivative.

use super::ControlSurface;
use super::RotationalFlow;
use super::kernel::{angle_of_attack, section_loads};
use super::pose::SurfacePose;
use nalgebra::{Vector3, Vector6};
use wide::f64x2;

/// Two in-plane surfaces at their poses, side by side in packed pairs (lane 0, lane 1): the
/// in-plane evaluation of `ControlSurface::section_flow` and `ControlSurface::loads_from_flow`
/// for both at once, each lane through the same operations in the same order as the one
/// surface, so that each wrench is that of [`ControlSurface::wrench_posed`], bit for bit. The
/// arctangent is the chain of dependent operations that sets the pace of the underwater
/// derivative: a pair takes one chain for two surfaces, and every other operation but the
/// table lookup one packed instruction. Built by [`PlanePair::new`] when a pose changes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct PlanePair {
    // [k][0] = (ĉ_k of lane 0, of lane 1), [k][1] the same of n̂; `flow` and `arm` the
    // same of `PlaneFrame`'s flow_c, flow_n and arm_c, arm_n.
    cn: [[f64x2; 2]; 3],
    flow: [[f64x2; 2]; 3],
    arm: [[f64x2; 2]; 3],
    // All ones in a lane whose surface takes the rotational flow.
    rotational: f64x2,
    half_rho_a: f64x2,
}

/// The section flow of a [`PlanePair`], lane by lane: v_c, v_n (m/s) and α (rad).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct PairFlow {
    vc: f64x2,
    vn: f64x2,
    alpha_rad: f64x2,
}

#[cfg(test)]
impl PairFlow {
    /// NaN in every lane of every field (see `SectionFlow::nan`).
    pub(crate) fn nan() -> Self {
        let nan = f64x2::splat(f64::NAN);
        Self {
            vc: nan,
            vn: nan,
            alpha_rad: nan,
        }
    }
}

impl PlanePair {
    /// Surfaces `a` and `b` at their poses in water of density `rho` (kg/m³), or None unless
    /// both take the in-plane evaluation.
    pub(crate) fn new(
        (a, pose_a): (&ControlSurface, &SurfacePose),
        (b, pose_b): (&ControlSurface, &SurfacePose),
        rho: f64,
    ) -> Option<Self> {
        let (fa, fb) = (pose_a.plane.as_ref()?, pose_b.plane.as_ref()?);
        let two = |x: f64, y: f64| f64x2::from([x, y]);
        // [k][j]: component k of the j-th vector, lane 0 from `a`, lane 1 from `b`.
        let lanes = |a: [&Vector3<f64>; 2], b: [&Vector3<f64>; 2]| {
            std::array::from_fn(|k| std::array::from_fn(|j| two(a[j][k], b[j][k])))
        };
        let all = |s: &ControlSurface| {
            let on = s.rotational_flow == RotationalFlow::Included;
            f64::from_bits(if on { u64::MAX } else { 0 })
        };
        // ½ρA as the one surface's in-plane path forms it.
        let half_rho_a = |s: &ControlSurface| 0.5 * rho * s.area_m2;
        Some(Self {
            cn: lanes(
                [&pose_a.chord, &pose_a.normal],
                [&pose_b.chord, &pose_b.normal],
            ),
            flow: lanes([&fa.flow_c, &fa.flow_n], [&fb.flow_c, &fb.flow_n]),
            arm: lanes([&fa.arm_c, &fa.arm_n], [&fb.arm_c, &fb.arm_n]),
            rotational: two(all(a), all(b)),
            half_rho_a: two(half_rho_a(a), half_rho_a(b)),
        })
    }

    /// The first half, `ControlSurface::section_flow` in both lanes.
    #[inline(always)]
    pub(crate) fn section_flow(&self, v_b: &Vector3<f64>, omega_b: &Vector3<f64>) -> PairFlow {
        // (a_x m_x + a_y m_y) + a_z m_z, as nalgebra's 3-vector `dot` sums.
        let dot = |m: &[[f64x2; 2]; 3], a: &Vector3<f64>, j: usize| {
            let s = |x: f64| f64x2::splat(x);
            (m[0][j] * s(a.x) + m[1][j] * s(a.y)) + m[2][j] * s(a.z)
        };
        let (vc, vn) = (dot(&self.cn, v_b, 0), dot(&self.cn, v_b, 1));
        let vc = self
            .rotational
            .bitselect(vc + dot(&self.flow, omega_b, 0), vc);
        let vn = self
            .rotational
            .bitselect(vn + dot(&self.flow, omega_b, 1), vn);
        let alpha_rad = angle_of_attack(vc, vn);
        PairFlow { vc, vn, alpha_rad }
    }

    /// The second half, `ControlSurface::loads_from_flow`'s wrench in both lanes, for the
    /// pair's surfaces `(a, b)` (whose tables give C_D and C_L, one lane at a time).
    #[inline(always)]
    pub(crate) fn wrenches(
        &self,
        flow: &PairFlow,
        (a, b): (&ControlSurface, &ControlSurface),
    ) -> [Vector6<f64>; 2] {
        let PairFlow { vc, vn, alpha_rad } = *flow;
        let l = section_loads(vc, vn, alpha_rad, [&a.cd_cl, &b.cd_cl], self.half_rho_a);
        let w: [[f64; 2]; 6] = std::array::from_fn(|i| {
            let w = if i < 3 { &self.cn[i] } else { &self.arm[i - 3] };
            (w[0] * l.fc + w[1] * l.fn_).to_array()
        });
        [0, 1].map(|l| Vector6::from_fn(|i, _| w[i][l]))
    }
}
