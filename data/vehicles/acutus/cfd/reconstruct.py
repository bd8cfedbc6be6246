#!/usr/bin/env python3
"""Writes damping.csv: CFD-like damping runs for the corrected Acutus.

The authors' CFD tables are not published; their fitted direct coefficients are (the published
Simulink model, ridhipuppala/Acutus commit 5132230; data/README.md). This script turns those
direct coefficients back into runs of the kind the paper describes (section 3.1: 10 equally spaced
velocities in -0.5 .. 0.5 m/s per axis, and likewise for the rates), and adds only the
cross-coupling that strip theory gives for a hull whose drag centre is x_c ahead of the CG (the
capsule is symmetric, so its drag centre is its centroid, the centre of buoyancy):

  sway v  -> Y = -(Lv v + Qv v|v|),  N = x_c Y
  heave w -> Z = -(Lw w + Qw w|w|),  M = -x_c Z
  yaw r   -> N = -(Lr r), and Y from the local sway r x along the hull:
             Y = -(Lv x_c r + (Qv/L) r|r| I2)
  pitch q -> M = -(Lq q), and Z from the local heave -q x:
             Z = Lw x_c q + (Qw/L) q|q| I2
  with I2 = integral of x|x| over the hull, (|x_c + L/2|^3 - |x_c - L/2|^3)/3.

The authors' non-physical cross terms (D12, D13, D26, D53, D62) are not carried over. The data
are symmetric in sign (the authors' coefficients are); `acutus estimate damping` fits them back.
Run from this directory: python3 reconstruct.py
"""

L = 0.62  # capsule length, m (paper section 5)
XC = -0.00475  # drag centre (= centre of buoyancy) ahead of the CG, m; see vehicle.toml
# Direct coefficients (linear, quadratic) of the published model's damping matrix.
DIRECT = {
    "u": (9.46, 3.1),
    "v": (0.0, 27.2),
    "w": (14.41, 2.85),
    "p": (3.05, 0.0),
    "q": (7.5, 0.0),
    "r": (4.31, 0.0),
}
I2 = (abs(XC + L / 2) ** 3 - abs(XC - L / 2) ** 3) / 3.0
AXES = "uvwpqr"


def loads(axis, nu):
    """Forces and moments on the body (N, N m, FRD, about the CG) for one run."""
    f = [0.0] * 6
    j = AXES.index(axis)
    lin, quad = DIRECT[axis]
    f[j] = -(lin * nu + quad * nu * abs(nu))
    lv, qv = DIRECT["v"]
    lw, qw = DIRECT["w"]
    if axis == "v":
        f[5] = XC * f[1]
    elif axis == "w":
        f[4] = -XC * f[2]
    elif axis == "r":
        f[1] = -(lv * XC * nu + qv / L * nu * abs(nu) * I2)
    elif axis == "q":
        f[2] = lw * XC * nu + qw / L * nu * abs(nu) * I2
    return f


def main():
    speeds = [-0.5 + k * (1.0 / 9.0) for k in range(10)]
    with open("damping.csv", "w") as out:
        out.write("# CFD-like damping runs for the corrected Acutus, written by cfd/reconstruct.py from the\n")
        out.write("# published model's direct damping coefficients plus strip-theory cross terms\n")
        out.write("# (x_c = -0.00475 m, L = 0.62 m); see the script and data/README.md. FRD, about the CG.\n")
        out.write("axis,velocity,x_n,y_n,z_n,k_n_m,m_n_m,n_n_m\n")
        for axis in AXES:
            for nu in speeds:
                f = loads(axis, nu)
                out.write(",".join([axis, repr(round(nu, 12))] + [repr(round(x, 12) + 0.0) for x in f]) + "\n")


if __name__ == "__main__":
    main()
