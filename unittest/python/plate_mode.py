"""The first bending mode of a clamped-free plate (Gray, Monaghan & Swift 2001) as the
initial velocity of a LAMMPS input; shared by test_plate.py and bench/accuracy.py.

    v_y(x) = V [M (cos kx - cosh kx) - N (sin kx - sinh kx)] / Q,  x from the clamp,
    M = sin kL + sinh kL, N = cos kL + cosh kL, Q = 2 (cos kL sinh kL - sin kL cosh kL)
"""
import numpy as np


def velocity_variables(kl, length, v):
    """LAMMPS lines defining v_k = kL / L and the atom variable v_vy for tip-scale speed v."""
    M, N = np.sin(kl) + np.sinh(kl), np.cos(kl) + np.cosh(kl)
    Q = 2.0 * (np.cos(kl) * np.sinh(kl) - np.sin(kl) * np.cosh(kl))
    ch = "0.5*(exp(v_k*x)+exp(-v_k*x))"     # cosh, sinh: not LAMMPS variable functions
    sh = "0.5*(exp(v_k*x)-exp(-v_k*x))"
    return (f"variable k equal {kl / length:.17g}\n"
            f'variable vy atom "{v / Q:.17g}*({M:.17g}*(cos(v_k*x)-{ch})-{N:.17g}*(sin(v_k*x)-{sh}))"')
