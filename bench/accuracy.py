#!/usr/bin/env python3
"""What accuracy costs in time: error against a known answer versus CPU time, per knob.

Scenes (each with an answer that does not come from the code under test):
  bar      free-free steel bar 40 x 4 x 4 mm, first axial mode: period 2 L / sqrt(E / rho)
           (elastic; plugin and MACHDYN, same binary, same particles)
  plate    Gray-Monaghan-Swift cantilever plate, 2d plane strain, first bending mode:
           plate-theory period (unittest/python/test_plate.py's scene, 1.3 periods)
  upset    frictionless upsetting of a steel cylinder (radius 3, height 12 mm, paper Table 2
           steel) between flat STL dies to 22 % height reduction: punch force against
           F = sigma_y(eps) A0 h0 / h, worst relative error while 0.03 < ln(h0/h) < 0.2
  shear    homogeneous simple shear to gamma 3 prescribed on every particle, with resets:
           cumulative Green strain E_xy = gamma / 2, E_yy = gamma^2 / 2 (worst relative error)
Knobs, one at a time around the paper's Table 4 values (skr 2.01, q1 0.6, Hg 10, up 0.5,
E_c 80), time-step safety factor cfl 0.3 and kernel wendland (the plugin's default; the
paper's MACHDYN has only the spiky kernel): particle spacing l0, skr, cfl, Hg, q1, the
kernel, the reset threshold up, the contact stiffness E_c and the punch speed (the
quasi-static acceleration factor: the press is sped up to it), then a few combinations.

Every run records its error, the CPU seconds of the LAMMPS process (user + system, from
wait4: less sensitive to other jobs on a shared machine than the wall time), the loop
time and particle-steps per second, LAMMPS's memory line and the peak resident memory.

  accuracy.py [--host pypi] [--jobs 2] [--scenes bar,plate,upset,shear] [--out build/accuracy]
  accuracy.py --write-doc [--out build/accuracy]    doc/accuracy-cost.md and its plots
"""
import argparse
import concurrent.futures as cf
import datetime
import json
import os
import platform
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "unittest" / "python"))
sys.path.insert(0, str(ROOT / "bench"))
import bench  # noqa: E402
import stlgen  # noqa: E402
from plate_mode import velocity_variables  # noqa: E402

# the paper's Table 4 values (and the plugin's defaults for what the table does not set)
TABLE4 = dict(skr=2.01, q1=0.6, Hg=10.0, up=0.5, Ec=80.0, cfl=0.3, kernel="wendland")

# the forging examples' low-dissipation method, lowdiss (doc/credibility.md): viscosity with
# the volumetric switch, the elastic hourglass form at a low coefficient, resets at up 0.25
LOWDISS = dict(vsw=1, Hg=1.0, hgform="elastic", up=0.25)
# the forging examples' consistent method: the switch, Hg 1 in MACHDYN's form and the
# volume-consistency penalty at 0.3 K
CONSISTENT = dict(vsw=1, Hg=1.0, kc=0.3)

STEEL = dict(rho=7.7e-6, E=210.0, nu=0.3)          # mm, ms, kg, kN, GPa


# ------------------------------------------------------------------ scenes

class Scene:
    """One scene: its baseline, the knob values to try, its input and its error."""
    name = ""
    answer = ""
    codes = ("plugin",)
    base = {}
    knobs = {}
    combos = []
    error_label = ""
    reading = ""
    base_label = "baseline"

    def runs(self):
        """(code, label, params) of every run: baseline, one knob at a time, combinations."""
        out, seen = [], set()

        def add(code, label, p):
            key = (code, tuple(sorted(p.items())))
            if key not in seen:
                seen.add(key)
                out.append((code, label, p))
        for code in self.codes:
            add(code, "baseline", dict(self.base))
            for k, vals in self.knobs.items():
                if code == "machdyn" and k not in self.machdyn_knobs:
                    continue
                for v in vals:
                    p = dict(self.base, **{k: v})
                    add(code, f"{k}={v}", p)
            if code == "plugin":
                for label, change in self.combos:
                    add(code, label, dict(self.base, **change))
        return out


def pair_line(p, dim3=True):
    visc = f" viscosity {p['q1']} 0" if p["q1"] > 0 else ""
    if visc and p.get("vsw"):
        visc += " switch"
    hg = f" hourglass {p['Hg']}" if p["Hg"] > 0 else ""
    if hg and p.get("hgform") == "elastic":
        hg += " elastic"
    kc = f" consistency {p['kc']}" if p.get("kc", 0.0) > 0 else ""
    return visc + hg + kc


def zero_crossings(t, u):
    s = np.sign(u)
    idx = np.where(s[1:] * s[:-1] < 0)[0]
    return np.array([t[i] - u[i] * (t[i + 1] - t[i]) / (u[i + 1] - u[i]) for i in idx])


def period_from(t, u, t_first=0.0):
    """Period of an oscillation of u(t) around 0 from its zero crossings (half periods)."""
    tc = zero_crossings(t, u)
    tc = tc[tc > t_first]
    if len(tc) < 2:
        return float("nan")
    return 2.0 * np.polyfit(np.arange(len(tc)), tc, 1)[0]


class Bar(Scene):
    name = "bar"
    codes = ("plugin", "machdyn")
    L, A = 40.0, 4.0
    V = 1.0                                          # mode velocity amplitude, mm/ms
    answer = ("free-free axial mode of a 40 x 4 x 4 mm steel bar, Rayleigh-Love rod theory "
              "(lateral inertia): T = (2 L / c) sqrt(1 + (nu k r_p)^2), c = sqrt(E / rho), "
              "k = pi / L, r_p^2 = a^2 / 6")
    error_label = "period error |T / T_exact - 1|"
    base = dict(TABLE4, l0=1.0)
    knobs = dict(l0=[1.0, 2 / 3, 0.5, 1 / 3], skr=[1.5, 2.01, 2.5, 3.0],
                 cfl=[0.1, 0.3, 0.6, 0.9], Hg=[0.0, 10.0, 30.0], q1=[0.0, 0.6, 1.2],
                 kernel=["wendland", "cubic", "spiky"])
    machdyn_knobs = ("l0", "skr", "cfl", "Hg", "q1")
    reading = (
        "Axial elastic waves are the easy case for SPH: every plugin setting lands within a "
        "fraction of a percent, and the error falls with the particle spacing. Viscosity, "
        "hourglass control and the kernel hardly matter; the time-step factor can be doubled "
        "from 0.3 to 0.6 for free, while 0.9 costs accuracy. MACHDYN runs the same particles; "
        "its time-step factor multiplies its own stability estimate, which allows larger steps "
        "than the plugin's l0 / (c0 + |v|), so equal factors are not equal steps: MACHDYN "
        "stops with an error or loses the oscillation from 0.6 on, and its q1 1.2 gives no "
        "clean period. The signed column shows the plugin's period slightly long and "
        "MACHDYN's slightly short.")
    combos = [("q1=0 Hg=0", dict(q1=0.0, Hg=0.0)),
              ("q1=0 Hg=0 l0=0.5", dict(q1=0.0, Hg=0.0, l0=0.5))]

    def t_exact(self):
        k, rp2 = np.pi / self.L, self.A ** 2 / 6.0        # polar radius of gyration, square
        return 2 * self.L / np.sqrt(STEEL["E"] / STEEL["rho"]) * np.sqrt(1 + STEEL["nu"] ** 2 * k * k * rp2)

    def script(self, code, p, rundir):
        l0 = p["l0"]
        n_a, n_l = int(round(self.A / l0)), int(round(self.L / l0))
        t_end = 3.3 * self.t_exact()
        vz = f"{self.V}*cos(PI*z/{self.L})"
        top = f"""units si
dimension 3
atom_modify map array
comm_modify vel yes
neighbor {0.3 * l0} bin
lattice sc {l0} origin 0.5 0.5 0.5
region box block 0 {n_a} 0 {n_a} 0 {n_l}
"""
        # MACHDYN's fix smd/adjust_dt changes dt without updating LAMMPS's elapsed time
        # (thermo keyword time): its own scalar is the elapsed time there
        tvar = "time" if code == "plugin" else "f_dtf"
        mid = f"""region rtop block INF INF INF INF {n_l - 1} INF
region rbot block INF INF INF INF INF 1
group top region rtop
group bot region rbot
variable vz atom {vz}
velocity all set 0 0 v_vz
variable t equal {tvar}
variable d equal xcm(top,z)-xcm(bot,z)-{(n_l - 1) * l0}
fix p all print 5 "$(v_t:%.12g) $(v_d:%.12g)" file hist.txt screen no
fix halt all halt 10 v_t > {t_end} error continue
thermo 1000
run 1000000
"""
        if code == "plugin":
            return top + f"""boundary s s s
atom_style atomic
create_box 1 box
create_atoms 1 box
mass 1 {STEEL['rho'] * l0 ** 3}
pair_style tlsph kernel {p['kernel']}
pair_coeff 1 1 rho0 {STEEL['rho']} E {STEEL['E']} nu {STEEL['nu']} skr {p['skr']} eos log strength elastic{pair_line(p)}
fix state all tlsph/state
fix int all tlsph/integrate cfl {p['cfl']}
""" + mid
        return top + f"""boundary sm sm sm
atom_style smd
newton off
create_box 1 box
create_atoms 1 box
group tlsph type 1
set group all volume {l0 ** 3}
set group all smd/mass/density {STEEL['rho']}
set group all diameter {p['skr'] * l0}
pair_style smd/tlsph
pair_coeff 1 1 *COMMON {STEEL['rho']} {STEEL['E']} {STEEL['nu']} {p['q1']} 0 {p['Hg']} 1.0 *STRENGTH_LINEAR *EOS_LINEAR *END
fix int tlsph smd/integrate_tlsph
fix dtf tlsph smd/adjust_dt {p['cfl']}
timestep {0.1 * p['cfl'] * l0 / 6000.0}
""" + mid

    def error(self, rundir, p):
        d = np.loadtxt(rundir / "hist.txt", comments="#")
        T = period_from(d[:, 0], d[:, 1] - d[0, 1])
        return abs(T / self.t_exact() - 1.0), dict(period=T, signed=T / self.t_exact() - 1.0)

    def work(self, p):
        return dict(stroke_mm=None)


class Plate(Scene):
    name = "plate"
    L, H, E, RHO, NU = 0.2, 0.02, 2.0e6, 1000.0, 0.3975
    VF, KL = 0.05, 1.875
    error_label = "period error |T / T_plate - 1|"
    base = dict(TABLE4, ny=9)
    knobs = dict(ny=[6, 9, 12, 16], skr=[1.5, 2.01, 2.5, 3.0], cfl=[0.1, 0.3, 0.6],
                 Hg=[0.0, 10.0, 30.0], q1=[0.0, 0.6, 1.2], kernel=["wendland", "cubic", "spiky"])
    combos = [("q1=0 Hg=0", dict(q1=0.0, Hg=0.0)), ("q1=0 Hg=0 ny=12", dict(q1=0.0, Hg=0.0, ny=12))]
    reading = (
        "Bending is harder: with 6 to 16 particles through the thickness the period is "
        "several percent long and converges from above (positive signed errors), toward the "
        "Timoshenko value about 0.5 % above plate theory. Hourglass control stiffens the plate "
        "and shortens the period, so Hg 30 lands closer to the analytic period by cancelling "
        "part of the resolution error, not by being more accurate; Hg 0 shows the resolution "
        "error alone. Viscosity and the time-step factor up to 0.6 do not change the period; "
        "a smaller support (skr 1.5) is cheaper and stiffer in bending. Resolution is what "
        "buys accuracy here, at about the third power of the particle count per unit length "
        "in 2d (particles times steps).")

    def __init__(self):
        k = self.KL / self.L
        self.c_s = np.sqrt(self.E / (3.0 * (1.0 - 2.0 * self.NU) * self.RHO))
        omega = np.sqrt(self.E * self.H ** 2 * k ** 4 / (12.0 * self.RHO * (1.0 - self.NU ** 2)))
        self.T = 2 * np.pi / omega
        self.answer = (f"cantilever plate L/H = 10, plate-theory period {self.T:.5g} s "
                       "(Timoshenko shear and rotary inertia put the converged period about "
                       "0.5 % above it: the floor of this error)")

    def script(self, code, p, rundir):
        ny, KL, L, H = p["ny"], self.KL, self.L, self.H
        dx = H / ny
        nx = int(round(L / dx))
        return f"""units si
dimension 2
boundary s s p
atom_style atomic
atom_modify map array
comm_modify vel yes
neighbor {0.3 * dx} bin
lattice sq {dx} origin 0.5 0.5 0.0
region box block {-4 * dx} {nx * dx} 0 {H} {-dx / 2} {dx / 2} units box
create_box 1 box
create_atoms 1 box
mass 1 {self.RHO * dx * dx}
pair_style tlsph kernel {p['kernel']}
pair_coeff 1 1 rho0 {self.RHO} E {self.E} nu {self.NU} skr {p['skr']} strength elastic{pair_line(p)}
fix state all tlsph/state
region clamp block INF 0 INF INF INF INF units box
group clamp region clamp
group plate subtract all clamp
region tip block {(nx - 1) * dx} INF INF INF INF INF units box
group tip region tip
{velocity_variables(KL, L, self.VF * self.c_s)}
velocity plate set 0 v_vy 0
fix integ plate tlsph/integrate cfl {p['cfl']}
variable t equal f_integ[2]
variable uy equal xcm(tip,y)-{H / 2}
fix p all print 10 "$(v_t:%.12g) $(v_uy:%.12g)" file hist.txt screen no
fix halt all halt 100 v_t > {1.3 * self.T} error continue
thermo 10000
run 10000000
"""

    def error(self, rundir, p):
        d = np.loadtxt(rundir / "hist.txt", comments="#")
        T = period_from(d[:, 0], d[:, 1])
        return abs(T / self.T - 1.0), dict(period=T, signed=T / self.T - 1.0)

    def work(self, p):
        return dict(stroke_mm=None)


class Upset(Scene):
    name = "upset"
    R, H0, STROKE = 3.0, 12.0, 2.6
    SIGY, HARD = 0.5, 0.002
    answer = ("frictionless upsetting, F = (sigma_y + H ln(h0/h)) A0 h0 / h, "
              "radius 3 mm, height 12 mm, stroke 2.6 mm")
    error_label = "worst force error |F / F_exact - 1|, 0.03 < ln(h0/h) < 0.2"
    base = dict(TABLE4, l0=0.75, speed=20.0, vsw=0, hgform="switch", kc=0.0, surf=0)
    knobs = dict(l0=[1.0, 0.75, 0.5, 0.375], skr=[1.5, 2.01, 2.5, 3.0], cfl=[0.1, 0.3, 0.6, 0.9],
                 Hg=[0.0, 10.0, 30.0], q1=[0.0, 0.6, 1.2], kernel=["wendland", "cubic", "spiky"],
                 up=[0.0, 0.3, 0.5, 1.0], Ec=[40.0, 80.0, 160.0, 320.0],
                 speed=[5.0, 10.0, 20.0, 40.0, 80.0], vsw=[0, 1], hgform=["switch", "elastic"],
                 kc=[0.0, 0.3, 1.0], surf=[0, 1])
    combos = [("q1=0", dict(q1=0.0)), ("q1=0 Hg=0", dict(q1=0.0, Hg=0.0)),
              ("lowdiss", dict(LOWDISS)),
              ("lowdiss l0=0.5", dict(LOWDISS, l0=0.5)),
              ("consistent", dict(CONSISTENT)), ("consistent l0=0.5", dict(CONSISTENT, l0=0.5)),
              ("q1=0 l0=0.5", dict(q1=0.0, l0=0.5)), ("q1=0 speed=40", dict(q1=0.0, speed=40.0)),
              ("q1=0 l0=0.5 speed=40", dict(q1=0.0, l0=0.5, speed=40.0)),
              ("q1=0 l0=0.375", dict(q1=0.0, l0=0.375)),
              ("q1=0 surf=1", dict(q1=0.0, surf=1)), ("lowdiss surf=1", dict(LOWDISS, surf=1)),
              ("consistent surf=1", dict(CONSISTENT, surf=1)),
              ("consistent surf=1 l0=0.5", dict(CONSISTENT, surf=1, l0=0.5))]
    reading = (
        "For a forging engineer this is the scene that matters: the press force. Two knobs "
        "dominate. Artificial viscosity (Table 4's q1 0.6) adds a viscous stress proportional "
        "to the strain rate, so at a sped-up press it raises the force (all signed errors are "
        "positive); q1 0 removes most of the error and is cheaper. The press speed (the "
        "quasi-static acceleration factor) trades time for inertia: halving the speed doubles "
        "the cost; far above 20 m/s the billet's inertia shows in the force. The particle "
        "spacing converges the rest at about first order, down to the surface-layer floor of "
        "a few percent (the first particle layer at each die deforms less than the interior). "
        "Contact stiffness E_c, kernel, hourglass coefficient and support radius change the "
        "force by less than a percent or two. At time-step factors of 0.6 and 0.9 the "
        "step is set by the damping limit of viscosity and viscous hourglass control (fix "
        "tlsph/integrate keeps it below that limit), not by the CFL factor: 0.6 and 0.9 give "
        "the same step, force and cost (0.9 was unstable before that limit). Resets (up) are "
        "not needed to 22 % height reduction; "
        "where they happen (up 0.3) they raise the force error. The viscosity switch (vsw=1) "
        "keeps q1 but removes its overstress in this isochoric flow (the error of q1 0); the "
        "elastic hourglass form (hgform=elastic) at Hg 10 resists the flow and raises the "
        "force; the forging examples' lowdiss settings (switch, Hg 1 elastic, up 0.25) sit between "
        "(doc/credibility.md). The surface-layer floor is the dies' load on the first particle "
        "layer alone: with the load at the particles' surface points (surf=1, fix tlsph/die "
        "surface yes) the cylinder stays straight, the mean error is below 1 % and what is "
        "left in the worst window is the ringing of the sudden start.")

    def script(self, code, p, rundir):
        stlgen.write_binary(rundir / "plane.stl", stlgen.plane(half=20.0, n=4))
        l0, h = p["l0"], self.H0
        reset = f"fix reset all tlsph/reset up {p['up']}\n" if p["up"] > 0 else ""
        die = f"stiffness {p['Ec']} damping 0.5" + (" surface yes" if p.get("surf") else "")
        return f"""units si
atom_style atomic
atom_modify map array
comm_modify vel yes
boundary s s s
neighbor {0.3 * l0} bin
lattice sc {l0}
region box block -12 12 -12 12 -1 {h + 1} units box
create_box 1 box
region cyl cylinder z 0 0 {self.R} -0.01 {h - l0 + 0.01} units box
create_atoms 1 region cyl
displace_atoms all move 0 0 {l0 / 2} units box
mass 1 {STEEL['rho'] * l0 ** 3}
pair_style tlsph kernel {p['kernel']}
pair_coeff 1 1 rho0 {STEEL['rho']} E {STEEL['E']} nu {STEEL['nu']} skr {p['skr']} strength j2 {self.SIGY} {self.HARD}{pair_line(p)}
fix state all tlsph/state
{reset}fix low all tlsph/die plane.stl {die}
fix top all tlsph/die plane.stl translate 0 0 {h} {die} velocity 0 0 -{p['speed']} stroke {self.STROKE}
fix int all tlsph/integrate cfl {p['cfl']}
variable h equal {h}+f_top[6]
variable F equal f_top[3]
variable n equal count(all)
fix p all print 10 "$(v_h:%.12g) $(v_F:%.12g)" file hist.txt screen no
fix halt all halt 10 v_h < {h - self.STROKE + 1e-9} error continue
thermo 1000
print "particles ${{n}}"
run 10000000
"""

    def error(self, rundir, p):
        d = np.loadtxt(rundir / "hist.txt", comments="#")
        h, F = d[:, 0], d[:, 1]
        log = (rundir / "log.lammps").read_text()
        n = int(re.search(r"^particles (\d+)", log, re.M).group(1))
        layers = int(round(self.H0 / p["l0"]))
        A0 = n / layers * p["l0"] ** 2
        eps = np.log(self.H0 / h)
        # force averaged over windows of 0.01 in ln(h0/h): the ringing of the first contact
        # and the step-to-step noise are not what a press-force prediction is judged on
        edges = np.arange(0.03, 0.2001, 0.01)
        errs = []
        for a, b in zip(edges[:-1], edges[1:]):
            sel = (eps >= a) & (eps < b)
            if sel.sum() < 2:
                continue
            exact = (self.SIGY + self.HARD * eps[sel]) * A0 * self.H0 / h[sel]
            errs.append(F[sel].mean() / exact.mean() - 1.0)
        errs = np.array(errs)
        if len(errs) < 10:
            return float("nan"), dict(note="stroke not reached")
        return float(np.abs(errs).max()), dict(signed=float(errs[np.argmax(np.abs(errs))]))

    def work(self, p):
        return dict(stroke_mm=self.STROKE)


class Shear(Scene):
    name = "shear"
    GAMMA, STEPS, DT = 3.0, 600, 1e-5
    answer = "prescribed simple shear to gamma 3: E_xy = 1.5, E_yy = 4.5 (cumulative Green strain)"
    error_label = "worst cumulative-strain error (relative)"
    base = dict(TABLE4, l0=1.0, cut=2.0)
    knobs = dict(up=[0.1, 0.2, 0.3, 0.5, 0.7, 1.0], l0=[1.0, 0.5])
    reading = (
        "The cumulative strain across resets is exact to round-off for every particle that "
        "keeps a positive det F, at any reset threshold: resets compose F exactly. The large "
        "errors at some thresholds come from the few particles at the acute corners of the "
        "sheared block (the particles_off column of summary.json), whose supports become too "
        "thin: they invert (det F <= 0, reported by pair tlsph as a warning) and then keep the "
        "output of their last reset. The threshold changes the cost little here (a reset is a "
        "partner rebuild); in the forging cases it decides how often that rebuild runs.")
    combos = []

    def script(self, code, p, rundir):
        l0 = p["l0"]
        n = int(round(6 / l0))
        rate = self.GAMMA / (self.STEPS * self.DT)
        return f"""units si
dimension 3
boundary s s s
atom_style atomic
atom_modify map array
comm_modify vel yes
neighbor {0.3 * l0} bin
lattice sc {l0}
region box block 0 {n} 0 {n} 0 {n}
create_box 1 box
create_atoms 1 box
mass 1 {STEEL['rho'] * l0 ** 3}
pair_style tlsph kernel {p['kernel']} cut_factor {p['cut']}
pair_coeff 1 1 rho0 {STEEL['rho']} E {STEEL['E']} nu {STEEL['nu']} skr {p['skr']} strength j2 0.5 0.002{pair_line(p)}
fix state all tlsph/state
variable zero atom 0.0
variable rate equal {rate}
fix y0 all store/state 0 y
variable dx atom "v_rate*time*f_y0"
variable vx atom "v_rate*f_y0"
fix m all move variable v_dx v_zero v_zero v_vx v_zero v_zero
fix reset all tlsph/reset up {p['up']}
compute e all tlsph/strain total
timestep {self.DT}
thermo 100
run {self.STEPS}
write_dump all custom final.dump id c_e[2] c_e[4] f_state[24] modify format float %.15g
"""

    def error(self, rundir, p):
        lines = (rundir / "final.dump").read_text().splitlines()
        d = np.array([[float(v) for v in l.split()] for l in lines[9:] if l.strip()])
        g = self.GAMMA
        dev = np.maximum(np.abs(d[:, 2] / (0.5 * g) - 1), np.abs(d[:, 1] / (0.5 * g * g) - 1))
        # the particles off by more than round-off: the acute corners of the sheared block
        # where a particle inverts (det F <= 0, reported by pair tlsph) keep their last output
        return float(dev.max()), dict(resets=float(d[:, 3].mean()),
                                      particles_off=int((dev > 1e-9).sum()))

    def work(self, p):
        return dict(stroke_mm=None)


class Pipe(Scene):
    """The quick seamless-pipe case (examples/forging/pipe) to PCT % of its punch stroke at
    several particle spacings, against its own finest run (self-convergence)."""
    name = "pipe"
    PCT, RANKS, REF = 25.0, 2, 0.6
    answer = ("seamless pipe by reverse extrusion (examples/forging/pipe), first 25 % of the "
              "punch stroke, 2 MPI ranks: punch-force curve and die fill against the run at "
              "l0 0.6 mm (self-convergence)")
    error_label = ("punch-force error max |F - F_ref| / max F_ref, force averaged over "
                   "0.25 mm of stroke (reference l0 0.6 mm)")
    base = dict(l0=0.8)
    base_label = "l0=0.8"    # the quick case's spacing
    knobs = dict(l0=[1.2, 1.0, 0.8, 0.6])
    reading = (
        "Self-convergence of the quick seamless-pipe case over its first quarter stroke: the "
        "punch-force curve at each spacing against the finest run. The cost grows with about "
        "the fourth power of 1 / l0 (particles times steps). Read the force errors together "
        "with the table below them: a non-monotonic series (one spacing off the trend) means "
        "the quick resolution is not yet in the asymptotic range, and then only the finer "
        "runs tell the force; the die-fill column shows how the filling of the container "
        "wall moves with the spacing.")
    combos = []

    def runs(self):
        # the reference first: the others are scored against it
        return [("plugin", f"l0={v}", dict(l0=v)) for v in sorted(self.knobs["l0"])] 

    def custom_run(self, label, p, host, outdir, build):
        import resource
        sys.path.insert(0, str(ROOT / "examples" / "forging"))
        import run_case
        case = run_case.load_case("pipe")
        res = f"acc{p['l0']}"
        case.RES[res] = p["l0"]
        rundir = outdir / "runs" / key_of(self.name, "plugin", label)
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        os.environ["TLSPH_BUILD_DIR"] = str(build)    # tools/lmp runs the study's copy
        try:
            # 40 frames over the whole stroke: the stop is checked every 2.5 % of it
            run_case.run(case, res, host, self.RANKS, rundir, stop=self.PCT, nframes=40,
                         quiet=True, method="paper")    # the study as documented
            failed = None
        except SystemExit as exc:
            failed = str(exc)[:200]
        finally:
            del os.environ["TLSPH_BUILD_DIR"]
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        log = (rundir / "log.lammps").read_text() if (rundir / "log.lammps").exists() else ""
        facts = run_case.log_facts(rundir) if log else {}
        rec = dict(scene=self.name, code="plugin", label=label, params=p,
                   wall_s=time.perf_counter() - t0, rc=0 if failed is None else 1,
                   cpu_s=(after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime),
                   maxrss_mb=after.ru_maxrss / 1024.0, ranks=self.RANKS,
                   atoms=facts.get("particles"), steps=facts.get("steps"),
                   stroke_mm=case.STROKE * self.PCT / 100.0, mem_mb=parse_log(log).get("mem_mb"))
        if facts.get("loop_time_s"):
            rec["psteps_per_s"] = rec["atoms"] * rec["steps"] / facts["loop_time_s"]
        if failed:
            rec.update(error=None, failed=failed)
        return rec

    def error(self, rundir, p):
        sys.path.insert(0, str(ROOT / "examples" / "forging"))
        import forging as fg
        ref = fg.read_csv(rundir.parent / f"l0={self.REF}" / "force_stroke.csv")
        d = fg.read_csv(rundir / "force_stroke.csv")
        s_end = min(ref["stroke_mm"].max(), d["stroke_mm"].max())

        def binned(run):    # mean force over 0.25 mm of stroke: the curve a press log shows
            edges = np.arange(0.0, s_end + 1e-9, 0.25)
            s, f = run["stroke_mm"], np.abs(run["force_kN"])
            return np.array([f[(s >= a) & (s < b)].mean() for a, b in zip(edges[:-1], edges[1:])])
        f_ref, f = binned(ref), binned(d)
        diff = (f - f_ref) / f_ref.max()
        err = float(np.abs(diff).max())
        return err, dict(signed=float(diff[np.argmax(np.abs(diff))]),
                         max_speed=float(d["max_speed"].max()), resets=float(d["resets"].max()),
                         peak_force_kN=float(f.max()), fill=float(d["fill_container"][-1]),
                         fill_ref=float(ref["fill_container"][-1]),
                         fill_error=float(d["fill_container"][-1] - ref["fill_container"][-1]))

    def work(self, p):
        return dict(stroke_mm=11.0 * self.PCT / 100.0)


SCENES = {s.name: s for s in (Bar(), Plate(), Upset(), Shear(), Pipe())}


# ------------------------------------------------------------------ running

def parse_log(text):
    """Loop time, ranks, steps, atoms and memory from a LAMMPS log (bench.py's reader)."""
    full = bench.parse_log(text)
    out = {k: full[k] for k in ("loop_s", "ranks", "steps", "atoms") if k in full}
    if "loop_s" in out:
        out["psteps_per_s"] = out["atoms"] * out["steps"] / max(out["loop_s"], 1e-9)
    if "mem_mb_per_rank_avg" in full:
        out["mem_mb"] = full["mem_mb_per_rank_avg"]
    return out


def key_of(scene, code, label):
    return f"{scene}/{code}/{re.sub(r'[^A-Za-z0-9.=_-]+', '_', label)}"


def run_one(scene, code, label, p, host, outdir, build):
    rundir = outdir / "runs" / key_of(scene.name, code, label)
    rundir.mkdir(parents=True, exist_ok=True)
    (rundir / "in.lmp").write_text(scene.script(code, p, rundir))
    env = dict(os.environ, OMP_NUM_THREADS="1", TLSPH_BUILD_DIR=str(build))
    cmd = [str(ROOT / "tools" / "lmp"), "--host", host, "-in", "in.lmp", "-log", "log.lammps",
           "-screen", "none"]
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, cwd=rundir, env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE)
    _, status, ru = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    wall = time.perf_counter() - t0
    log = (rundir / "log.lammps").read_text() if (rundir / "log.lammps").exists() else ""
    rec = dict(scene=scene.name, code=code, label=label, params=p, wall_s=wall,
               cpu_s=ru.ru_utime + ru.ru_stime, maxrss_mb=ru.ru_maxrss / 1024.0,
               rc=proc.returncode, **parse_log(log), **scene.work(p))
    errs = [l for l in log.splitlines() if l.startswith("ERROR")]
    if proc.returncode != 0 or errs or "Loop time" not in log:
        rec.update(error=None, failed=(errs[0] if errs else f"exit {proc.returncode}")[:200])
        return rec
    warn = sorted({l[:120] for l in log.splitlines() if l.startswith("WARNING")})
    if warn:
        rec["warnings"] = warn[:3]
    try:
        err, extra = scene.error(rundir, p)
    except Exception as exc:    # a run that did not produce its measurement
        err, extra = float("nan"), dict(note=f"no measurement: {exc}"[:200])
    rec.update(extra)
    rec["error"] = None if not np.isfinite(err) else err
    if rec["error"] is None:
        rec["failed"] = rec.get("note", "no measurement")
    return rec


def measure(args):
    outdir = Path(args.out)
    outdir.mkdir(parents=True, exist_ok=True)
    # a copy of the plugin binary: a rebuild during the study does not mix versions
    build = outdir / "plugin"
    build.mkdir(exist_ok=True)
    src = Path(args.plugin) if args.plugin else ROOT / "build" / args.host / "tlsphplugin.so"
    (build / "tlsphplugin.so").write_bytes(src.read_bytes())
    todo = [(SCENES[s], c, l, p) for s in args.scenes.split(",") for c, l, p in SCENES[s].runs()]
    if args.only:
        todo = [t for t in todo if t[2] in args.only.split(",")]
    summ_path = outdir / "summary.json"
    old = json.loads(summ_path.read_text()) if summ_path.exists() else {}
    keep = [r for r in old.get("runs", []) if r["scene"] not in args.scenes.split(",")]
    results = []
    t0 = time.time()
    # whole-case runs (MPI, their own runner) one after the other, the reference first
    for s, c, l, p in [t for t in todo if hasattr(t[0], "custom_run")]:
        r = s.custom_run(l, p, args.host, outdir, build)
        results.append(r)
        print(f"[{time.time() - t0:6.0f} s] {s.name} {l}: cpu {r['cpu_s']:.1f} s "
              f"{r.get('failed') or ''}", flush=True)
    for r in results:
        if r.get("failed"):
            continue
        rundir = outdir / "runs" / key_of(r["scene"], r["code"], r["label"])
        err, extra = SCENES[r["scene"]].error(rundir, r["params"])
        r.update(extra, error=err)
        if r["params"]["l0"] == Pipe.REF:
            r.update(error=None, reference=True)
    todo = [t for t in todo if not hasattr(t[0], "custom_run")]
    with cf.ThreadPoolExecutor(max_workers=args.jobs) as ex:
        futs = {ex.submit(run_one, s, c, l, p, args.host, outdir, build): (s.name, c, l)
                for s, c, l, p in todo}
        for k, fu in enumerate(cf.as_completed(futs), 1):
            r = fu.result()
            results.append(r)
            e = "failed: " + r["failed"] if r.get("error") is None else f"error {r['error']:.4g}"
            print(f"[{k}/{len(todo)} {time.time() - t0:6.0f} s] {r['scene']} {r['code']} "
                  f"{r['label']}: {e}, cpu {r['cpu_s']:.1f} s", flush=True)
    runs = keep + sorted(results, key=lambda r: (r["scene"], r["code"], r["label"]))
    summary = dict(
        command=" ".join(["bench/accuracy.py"] + sys.argv[1:]),
        date=datetime.datetime.now().isoformat(timespec="seconds"),
        host=args.host, jobs=args.jobs, machine=machine(),
        scenes={n: dict(answer=s.answer, error=s.error_label, base=s.base)
                for n, s in SCENES.items()},
        runs=runs)
    summary["derived"] = derive(summary)
    summ_path.write_text(json.dumps(summary, indent=1))
    print(f"wrote {summ_path}")


def rescore(args):
    """Recompute every run's error from its run directory with the current scene code."""
    outdir = Path(args.out)
    path = outdir / "summary.json"
    summary = json.loads(path.read_text())
    for r in summary["runs"]:
        if r.get("failed") and "Loop time" not in r.get("failed", "") and r.get("rc"):
            continue
        rundir = outdir / "runs" / key_of(r["scene"], r["code"], r["label"])
        try:
            err, extra = SCENES[r["scene"]].error(rundir, r["params"])
        except Exception:
            continue
        r.update(extra)
        r["error"] = None if not np.isfinite(err) or r.get("reference") else float(err)
    summary["scenes"] = {n: dict(answer=s.answer, error=s.error_label, base=s.base)
                         for n, s in SCENES.items()}
    summary["derived"] = derive(summary)
    summary["rescored"] = datetime.datetime.now().isoformat(timespec="seconds")
    path.write_text(json.dumps(summary, indent=1))
    print(f"rescored {path}")


def machine():
    try:
        load = os.getloadavg()
    except OSError:
        load = None
    try:
        commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"],
                                capture_output=True, text=True).stdout.strip() or None
    except OSError:
        commit = None
    return dict(cpus=os.cpu_count(), platform=platform.platform(), loadavg_at_end=load,
                commit=commit)


# ------------------------------------------------------------------ analysis

def ok(r):
    return r.get("error") is not None


def pareto(points):
    """Indices of the non-dominated (cpu, error) points, cheapest first."""
    order = sorted(range(len(points)), key=lambda i: (points[i][0], points[i][1]))
    front, best = [], float("inf")
    for i in order:
        if points[i][1] < best:
            front.append(i)
            best = points[i][1]
    return front


def convergence(runs, knob, spacing=lambda v: v):
    """Observed order p of error ~ l0^p from the runs that vary only the resolution."""
    pts = sorted((spacing(r["params"][knob]), r["error"]) for r in runs
                 if ok(r) and (r["label"].startswith(knob + "=") or r["label"] == "baseline")
                 and r["error"] > 0)
    if len(pts) < 3:
        return None
    x = np.log([p[0] for p in pts])
    y = np.log([p[1] for p in pts])
    return dict(order=float(np.polyfit(x, y, 1)[0]), points=[list(p) for p in pts])


TARGETS = {"bar": [0.01, 0.003, 0.001], "plate": [0.05, 0.03, 0.02], "pipe": [0.10, 0.05],
           "upset": [0.10, 0.05, 0.03], "shear": [0.01, 1e-3, 1e-4]}


def derive(summary):
    out = {}
    for name in SCENES:
        runs = [r for r in summary["runs"] if r["scene"] == name]
        if not runs:
            continue
        d = dict()
        for code in ("plugin", "machdyn"):
            rr = [r for r in runs if r["code"] == code and ok(r)]
            if not rr:
                continue
            front = pareto([(r["cpu_s"], r["error"]) for r in rr])
            d[code] = dict(pareto=[rr[i]["label"] for i in front],
                           failed=[r["label"] + ": " + r["failed"] for r in runs
                                   if r["code"] == code and not ok(r) and r.get("failed")])
            res_knob = "ny" if name == "plate" else "l0"
            conv = convergence([r for r in runs if r["code"] == code], res_knob,
                               (lambda ny: Plate.H / ny) if name == "plate" else (lambda v: v))
            if conv:
                d[code]["convergence_" + res_knob] = conv
            base = next((r for r in rr if r["label"] == SCENES[name].base_label), None)
            if base:
                d[code]["baseline"] = dict(error=base["error"], cpu_s=base["cpu_s"])
            rec = []
            for tgt in TARGETS[name]:
                good = [r for r in rr if r["error"] <= tgt]
                if not good:
                    rec.append(dict(target=tgt, label=None))
                    continue
                best = min(good, key=lambda r: r["cpu_s"])
                item = dict(target=tgt, label=best["label"], error=best["error"],
                            cpu_s=best["cpu_s"], atoms=best.get("atoms"))
                if best.get("stroke_mm") and best.get("atoms"):
                    # CPU time per 100k particles and per mm of stroke, at this spacing and speed
                    item["cpu_s_per_100k_per_mm"] = (best["cpu_s"] * 1e5 / best["atoms"]
                                                     / best["stroke_mm"])
                rec.append(item)
            d[code]["recommended"] = rec
        out[name] = d
    return out


# ------------------------------------------------------------------ doc

def knob_of(label):
    return label.split("=")[0] if "=" in label and " " not in label else None


def short(label):
    """A run label with its numbers to 4 significant digits (l0=0.6666666666666666 -> 0.6667)."""
    return re.sub(r"\d+\.\d{5,}", lambda m: f"{float(m.group(0)):.4g}", label)


def plot_scene(summary, name, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    runs = [r for r in summary["runs"] if r["scene"] == name and ok(r)]
    fig, ax = plt.subplots(figsize=(7.5, 5))
    markers = dict(l0="o", ny="o", skr="s", cfl="^", Hg="v", q1="D", kernel="P", up="X",
                   Ec="*", speed=">")
    for code, face in (("plugin", None), ("machdyn", "none")):
        rr = [r for r in runs if r["code"] == code]
        if not rr:
            continue
        groups = {}
        for r in rr:
            k = knob_of(r["label"]) or ("baseline" if r["label"] == "baseline" else "combination")
            groups.setdefault(k, []).append(r)
        for gi, (k, g) in enumerate(groups.items()):
            x = [max(r["error"], 1e-7) for r in g]
            col = f"C{gi % 10}"
            ax.scatter([r["cpu_s"] for r in g], x, marker=markers.get(k, "o"),
                       s=90 if k == "baseline" else 40,
                       facecolors=face if face else col,
                       edgecolors="k" if k == "baseline" else col,
                       label=f"{code}: {k}")
            for r in g:
                if k not in ("baseline",):
                    ax.annotate(short(r["label"]),
                                (r["cpu_s"], max(r["error"], 1e-7)), fontsize=6,
                                xytext=(3, 2), textcoords="offset points")
        front = pareto([(r["cpu_s"], r["error"]) for r in rr])
        ax.plot([rr[i]["cpu_s"] for i in front], [max(rr[i]["error"], 1e-7) for i in front],
                "k--" if code == "plugin" else "k:", lw=1, label=f"{code}: Pareto front")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("CPU time of the run [s]")
    ax.set_ylabel(SCENES[name].error_label)
    ax.set_title(f"{name}: error versus cost (baseline = Table 4 settings, ringed)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def psteps_cpu(r):
    """Particle-steps per CPU second (loop-time rates suffer from other jobs' load)."""
    if r.get("atoms") and r.get("steps") and r.get("cpu_s"):
        return r["atoms"] * r["steps"] / r["cpu_s"]
    return None


def fmt(v, f="{:.3g}"):
    return "-" if v is None else f.format(v)


def table4_words(summary, name, code):
    """What the Table 4 settings buy on this scene, against the other runs."""
    rr = [r for r in summary["runs"] if r["scene"] == name and r["code"] == code and ok(r)]
    base = next((r for r in rr if r["label"] == SCENES[name].base_label), None)
    if base is None:
        return ""
    best = min(rr, key=lambda r: r["error"])
    cheaper = [r for r in rr if r["error"] <= base["error"] and r["cpu_s"] < base["cpu_s"]]
    w = (f"Table 4 settings: error {base['error']:.3g}"
         + (f" (signed {base['signed']:+.3g})" if base.get("signed") is not None else "")
         + f" for {base['cpu_s']:.3g} CPU s ({base['label']}); the most accurate run is {best['label']} "
         f"(error {best['error']:.3g}, {best['cpu_s'] / base['cpu_s']:.2g} x the cost)")
    if cheaper:
        c = min(cheaper, key=lambda r: r["cpu_s"])
        w += (f"; {len(cheaper)} run(s) are at least as accurate for less, the cheapest "
              f"{c['label']} (error {c['error']:.3g}, {c['cpu_s'] / base['cpu_s']:.2g} x the cost)")
    return w + "."


def write_doc(outdir):
    summary = json.loads((Path(outdir) / "summary.json").read_text())
    img = ROOT / "doc" / "img" / "accuracy"
    img.mkdir(parents=True, exist_ok=True)
    lines = [
        "# What accuracy costs: error against known answers versus CPU time",
        "",
        "Generated by `bench/accuracy.py --write-doc` from `build/accuracy/summary.json`, which",
        f"`{summary['command']}` wrote on {summary['date']} (host {summary['host']},",
        f"{summary['jobs']} runs at a time on {summary['machine']['cpus']} cores; load average at",
        f"the end {summary['machine']['loadavg_at_end']}). `make accuracy` reruns it all. Every",
        "number below comes from that file; nothing is typed by hand.",
        "",
        "How to read it. Each scene has an answer that does not come from the code: an analytic",
        "period or force, or the exact strain of a prescribed motion. Every run changes one knob",
        "from the paper's Table 4 settings (the *baseline*: skr 2.01, q1 0.6, Hg 10, up 0.5,",
        "E_c 80, time-step safety factor cfl 0.3, Wendland kernel) or combines a few changes.",
        "Cost is the CPU time of the LAMMPS process (user + system), which other jobs on a",
        "shared machine disturb less than the wall time. The plots show error against cost on",
        "log axes; points on the dashed Pareto front are those no other run beats on both. For a",
        "forging engineer the question is the punch force: the *upset* scene answers it most",
        "directly (a press-force error against the analytic frictionless upsetting force).",
        "Forces with friction, against forming theory and an axisymmetric finite-element",
        "solution (upsetting with Coulomb friction, backward extrusion), are in",
        "[forming-theory.md](forming-theory.md).",
        "",
    ]
    for name, s in SCENES.items():
        runs = [r for r in summary["runs"] if r["scene"] == name]
        if not runs:
            continue
        der = summary["derived"].get(name, {})
        plot_scene(summary, name, img / f"{name}.png")
        lines += [f"## {name}: {s.answer}", "", f"Error: {s.error_label}.", "",
                  f"![{name}](img/accuracy/{name}.png)", "", s.reading, ""]
        for code in ("plugin", "machdyn"):
            d = der.get(code)
            if not d:
                continue
            b = d.get("baseline", {})
            lines.append(f"**{code}**: Table 4 baseline error {fmt(b.get('error'))} at "
                         f"{fmt(b.get('cpu_s'))} CPU s.")
            conv = d.get("convergence_ny") or d.get("convergence_l0")
            if conv:
                lines.append(f" Observed convergence order in the particle spacing: "
                             f"{conv['order']:.2f} (error ~ spacing^p, from "
                             f"{len(conv['points'])} spacings).")
            lines.append(f" Pareto front: {', '.join(d['pareto'])}.")
            lines.append(" " + table4_words(summary, name, code))
            if d.get("failed"):
                lines.append(" Runs that failed or gave no measurement: " +
                             "; ".join(d["failed"]) + ".")
            lines.append("")
        lines += ["| code | run | error | signed | CPU s | particles | steps | particle-steps per CPU s | "
                  "memory MB (LAMMPS) | peak RSS MB |",
                  "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
        for r in sorted(runs, key=lambda r: (r["code"] != "plugin", r["label"] != "baseline",
                                             r["label"])):
            e = fmt(r.get("error")) if ok(r) else ("reference" if r.get("reference") else "failed")
            sg = fmt(r.get("signed"), "{:+.3g}") if ok(r) else ""
            lines.append(f"| {r['code']} | {short(r['label'])} | {e} | {sg} | {r['cpu_s']:.1f} | "
                         f"{fmt(r.get('atoms'), '{}')} | {fmt(r.get('steps'), '{}')} | "
                         f"{fmt(psteps_cpu(r), '{:.3g}')} | {fmt(r.get('mem_mb'), '{:.1f}')} | "
                         f"{r['maxrss_mb']:.0f} |")
        lines.append("")
        ref = next((r for r in runs if r.get("reference")), None)
        if name == "pipe" and ref and ref.get("max_speed", 0) > 5 * 20.0:
            lines += [f"**The reference run is not converged:** a particle reached "
                      f"{ref['max_speed']:.0f} m/s, more than 5 x the 20 m/s punch, after one "
                      f"of its {ref['resets']:.0f} resets: the reset blow-up that the damping "
                      "time-step limit of fix tlsph/integrate cfl now prevents (commit "
                      "c7489c9, [forging.md](forging.md)); these runs predate it, rerun "
                      "`bench/accuracy.py --scenes pipe --write-doc`. Until then this scene "
                      "cannot say which spacing gives a 5 % punch force.", ""]
        if name == "pipe":
            lines += ["| l0 [mm] | particles | peak punch force [kN] | container fill | fill minus "
                      "reference fill | resets | fastest particle [m/s] |",
                      "|---:|---:|---:|---:|---:|---:|---:|"]
            for r in sorted(runs, key=lambda r: -r["params"]["l0"]):
                if r.get("fill") is not None:
                    lines.append(f"| {r['params']['l0']} | {r.get('atoms')} | "
                                 f"{r['peak_force_kN']:.1f} | {r['fill']:.3f} | "
                                 f"{r['fill_error']:+.3f} | {r['resets']:.0f} | "
                                 f"{r['max_speed']:.0f} |")
            lines.append("")
        rec = der.get("plugin", {}).get("recommended", [])
        if rec:
            lines += ["Cheapest plugin run for each accuracy target:", "",
                      "| target | run | error | CPU s | CPU s per 100k particles per mm of stroke |",
                      "|---:|---|---:|---:|---:|"]
            for it in rec:
                if it["label"] is None:
                    lines.append(f"| {it['target']:g} | none reached | | | |")
                else:
                    lines.append(f"| {it['target']:g} | {it['label']} | {it['error']:.3g} | "
                                 f"{it['cpu_s']:.1f} | {fmt(it.get('cpu_s_per_100k_per_mm'))} |")
            lines.append("")
    path = ROOT / "doc" / "accuracy-cost.md"
    path.write_text("\n".join(lines) + "\n")
    print(f"wrote {path}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--host", default="pypi")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--scenes", default="bar,plate,upset,shear,pipe")
    ap.add_argument("--out", default=str(ROOT / "build" / "accuracy"))
    ap.add_argument("--write-doc", action="store_true")
    ap.add_argument("--plugin", default=None,
                    help="plugin binary to study (default build/HOST/tlsphplugin.so)")
    ap.add_argument("--list", action="store_true", help="print the runs and exit")
    ap.add_argument("--only", default=None,
                    help="comma-separated run labels to run (with a separate --out: the summary "
                         "then holds only these)")
    ap.add_argument("--rescore", action="store_true",
                    help="recompute the errors from the run directories (no runs)")
    args = ap.parse_args(argv)
    if args.list:
        for s in args.scenes.split(","):
            for c, l, p in SCENES[s].runs():
                print(s, c, l)
        return
    if args.rescore:
        rescore(args)
        if not args.write_doc:
            return
    if args.write_doc:
        write_doc(args.out)
        return
    measure(args)


if __name__ == "__main__":
    main()
