//! The vehicle's flight controller as configured in its file: either the single-loop
//! [`DirectAutopilot`] of the published Acutus model or the [`Cascade`] of commercial flight
//! controllers, each ending in rotor-speed commands.

use super::{Allocation, Cascade, CommandMixer, Measurement, Pid, PidState, PidTiming, Setpoints};
use crate::actuators::{MAX_ROTORS, Rotor};
use crate::math::Table;
use crate::vehicle::{CONTROL_DIM, IDX_CONTROL, Inputs, State, StateVector};

/// Rotor speed per rpm, rad/s.
const RPM: f64 = std::f64::consts::PI / 30.0;
const DEG: f64 = 180.0 / std::f64::consts::PI;

/// Altitude, roll, pitch and yaw PIDs whose outputs are the throttle (%) and the mixer's axis
/// commands, a throttle curve (% → rpm) and a command-space mixer, as the published Acutus
/// model has them:
///
/// ```text
/// throttle = PID_z(z - z_ref)                               z down: altitude setpoint - altitude
/// c_axis   = PID_axis(ref_deg - k·angle_rad)                k = 180/π, or 57.32 as published
/// rpm_i    = row_i · [curve(throttle), c_roll, c_pitch, c_yaw]   (CommandMixer, clipped)
/// ```
#[derive(Debug, Clone)]
pub struct DirectAutopilot {
    timing: PidTiming,
    loops: [Option<Pid>; 4],
    angle_scale_per_rad: f64,
    throttle_curve: Table,
    mixer: CommandMixer,
}

impl DirectAutopilot {
    /// Builds the autopilot; `loops` are altitude, roll, pitch, yaw (absent loops output 0).
    pub fn new(
        timing: PidTiming,
        loops: [Option<Pid>; 4],
        angle_scale_per_rad: f64,
        throttle_curve: Table,
        mixer: CommandMixer,
    ) -> Self {
        Self {
            timing,
            loops,
            angle_scale_per_rad,
            throttle_curve,
            mixer,
        }
    }

    fn errors(&self, sp: &Setpoints, m: &Measurement) -> [f64; 4] {
        let k = self.angle_scale_per_rad;
        [
            sp.altitude_m - m.altitude_m,
            DEG * sp.roll_rad - k * m.euler.roll,
            DEG * sp.pitch_rad - k * m.euler.pitch,
            DEG * sp.yaw_rad - k * m.euler.yaw,
        ]
    }

    fn rotors(&self, outputs: [f64; 4], n: usize, out: &mut [f64; MAX_ROTORS]) {
        let thr_rpm = self.throttle_curve.eval(0, outputs[0]);
        let mut rpm = [0.0; MAX_ROTORS];
        self.mixer
            .mix(thr_rpm, outputs[1], outputs[2], outputs[3], &mut rpm[..n]);
        for (o, r) in out.iter_mut().zip(rpm).take(n) {
            *o = r * RPM;
        }
    }
}

/// The cascaded autopilot with an allocation mixer; rotor thrusts are turned into speeds by
/// each rotor's curve.
#[derive(Debug, Clone)]
pub struct CascadeAutopilot {
    cascade: Cascade,
    timing: PidTiming,
    allocation: Allocation,
}

impl CascadeAutopilot {
    /// Builds the autopilot (`timing` as the cascade was built with).
    pub fn new(cascade: Cascade, timing: PidTiming, allocation: Allocation) -> Self {
        Self {
            cascade,
            timing,
            allocation,
        }
    }

    fn rotors(&self, command: [f64; 4], rotors: &[Rotor], out: &mut [f64; MAX_ROTORS]) {
        let mut thrust = [0.0; MAX_ROTORS];
        self.allocation
            .allocate(command, &mut thrust[..rotors.len()]);
        for (k, r) in rotors.iter().enumerate() {
            out[k] = r.speed_for_thrust(thrust[k]);
        }
    }
}

/// A configured flight controller.
#[derive(Debug, Clone)]
pub enum Autopilot {
    /// Single-loop PIDs, throttle curve, command-space mixer.
    Direct(Box<DirectAutopilot>),
    /// Cascaded PI-PID with allocation.
    Cascade(Box<CascadeAutopilot>),
}

/// What an autopilot keeps between steps: its discrete PID states, the held rotor commands
/// (zero-order hold between ticks) and the time of the next tick.
#[derive(Debug, Clone)]
pub struct AutopilotMemory {
    states: [PidState; 8],
    held_rad_s: [f64; MAX_ROTORS],
    next_tick_s: f64,
    /// The discrete cascade keeps its own states.
    cascade: Option<Cascade>,
}

/// The measurement an autopilot sees, from the state.
pub fn measure(x: &StateVector) -> Measurement {
    let s = State::from_vector(x);
    let v_n = s.attitude.r_nb() * s.v_b_m_s;
    Measurement {
        altitude_m: -s.p_n_m.z,
        climb_rate_m_s: -v_n.z,
        euler: s.euler(),
        omega_b_rad_s: s.omega_b_rad_s,
    }
}

fn control_states(x: &StateVector) -> [PidState; 8] {
    std::array::from_fn(|i| PidState {
        integral: x[IDX_CONTROL + 2 * i],
        filter: x[IDX_CONTROL + 2 * i + 1],
    })
}

impl Autopilot {
    /// The discrete rate, Hz, or `None` in continuous time.
    pub fn rate_hz(&self) -> Option<f64> {
        match self.timing() {
            PidTiming::Discrete { rate_hz } => Some(rate_hz),
            PidTiming::Continuous => None,
        }
    }

    fn timing(&self) -> PidTiming {
        match self {
            Autopilot::Direct(d) => d.timing,
            Autopilot::Cascade(c) => c.timing,
        }
    }

    /// Initial memory, and the initial continuous states written into `x`.
    pub fn initialize(
        &self,
        t0: f64,
        sp: &Setpoints,
        rotors: &[Rotor],
        x: &mut StateVector,
    ) -> AutopilotMemory {
        let states: [PidState; 8] = match self {
            Autopilot::Direct(d) => std::array::from_fn(|i| {
                d.loops
                    .get(i)
                    .and_then(|l| l.as_ref())
                    .map_or(PidState::default(), |p| p.initial_state())
            }),
            Autopilot::Cascade(c) => c.cascade.initial_states(),
        };
        if self.timing() == PidTiming::Continuous {
            for (i, s) in states.iter().enumerate() {
                x[IDX_CONTROL + 2 * i] = s.integral;
                x[IDX_CONTROL + 2 * i + 1] = s.filter;
            }
        }
        let mut mem = AutopilotMemory {
            states,
            held_rad_s: [0.0; MAX_ROTORS],
            next_tick_s: t0,
            cascade: match self {
                Autopilot::Cascade(c) => Some(c.cascade.clone()),
                Autopilot::Direct(_) => None,
            },
        };
        self.tick(t0, sp, rotors, x, &mut mem);
        mem
    }

    /// Discrete timing: runs a controller tick when one is due at `t` and holds its rotor
    /// commands until the next; continuous timing: nothing to do.
    pub fn tick(
        &self,
        t: f64,
        sp: &Setpoints,
        rotors: &[Rotor],
        x: &StateVector,
        mem: &mut AutopilotMemory,
    ) {
        let PidTiming::Discrete { rate_hz } = self.timing() else {
            return;
        };
        let m = measure(x);
        match self {
            Autopilot::Cascade(c) => {
                // The cascade keeps its own tick clock (t = k/rate) and holds between ticks.
                let cascade = mem.cascade.as_mut().expect("set for a cascade");
                let cmd = cascade.update(t, sp, &m);
                c.rotors(cmd, rotors, &mut mem.held_rad_s);
            }
            Autopilot::Direct(d) => {
                if t + 1e-9 < mem.next_tick_s {
                    return;
                }
                let dt = 1.0 / rate_hz;
                let e = d.errors(sp, &m);
                let mut out = [0.0; 4];
                for (k, l) in d.loops.iter().enumerate() {
                    if let Some(p) = l {
                        out[k] = p.update_discrete(e[k], &mut mem.states[k], dt);
                    }
                }
                d.rotors(out, rotors.len(), &mut mem.held_rad_s);
                mem.next_tick_s += dt;
            }
        }
    }

    /// Rotor commands (and, in continuous time, the controller state derivatives) at state `x`.
    pub fn inputs(
        &self,
        sp: &Setpoints,
        rotors: &[Rotor],
        x: &StateVector,
        mem: &AutopilotMemory,
        u: &mut Inputs,
    ) {
        match self.timing() {
            PidTiming::Discrete { .. } => u.rotors_rad_s = mem.held_rad_s,
            PidTiming::Continuous => {
                let m = measure(x);
                let states = control_states(x);
                let mut dots = [PidState::default(); 8];
                match self {
                    Autopilot::Direct(d) => {
                        let e = d.errors(sp, &m);
                        let mut out = [0.0; 4];
                        for (k, l) in d.loops.iter().enumerate() {
                            if let Some(p) = l {
                                out[k] = p.output(e[k], &states[k]);
                                dots[k] = p.state_derivative(e[k], &states[k]);
                            }
                        }
                        d.rotors(out, rotors.len(), &mut u.rotors_rad_s);
                    }
                    Autopilot::Cascade(c) => {
                        let cmd = c.cascade.continuous_output(sp, &m, &states);
                        c.cascade.continuous_derivatives(sp, &m, &states, &mut dots);
                        c.rotors(cmd, rotors, &mut u.rotors_rad_s);
                    }
                }
                let mut cd = [0.0; CONTROL_DIM];
                for (i, d) in dots.iter().enumerate() {
                    cd[2 * i] = d.integral;
                    cd[2 * i + 1] = d.filter;
                }
                u.control_dot = cd;
            }
        }
    }
}
