"""Force-stroke plot of the upsetting example: python plot.py OUTDIR"""
import sys
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

out = Path(sys.argv[1] if len(sys.argv) > 1 else "out")
d = np.loadtxt(out / "force_stroke.csv", comments="#")
fig, ax = plt.subplots(figsize=(6, 4))
ax.plot(d[:, 0], d[:, 1], lw=1.5, label="TLSPH (platen reaction)")
# frictionless estimate F = sigma(eps) A0 h0/h, sigma_y 0.5 GPa, H 0.002 GPa
h0, A0 = 12.0, np.pi * 25.0
h = h0 - d[:, 0]
sigma = 0.5 + 0.002 * np.log(h0 / h)
A = A0 * h0 / h
D = 2.0 * np.sqrt(A / np.pi)
ax.plot(d[:, 0], sigma * A, "k--", lw=1, label="homogeneous, frictionless")
# slab method with friction factor m = 1 (sticking): p = sigma (1 + m D / (3 sqrt(3) h))
ax.plot(d[:, 0], sigma * A * (1 + D / (3 * np.sqrt(3) * h)), "k:", lw=1,
        label="slab estimate, sticking (m = 1)")
ax.set_xlabel("stroke (mm)")
ax.set_ylabel("press force (kN)")
ax.set_title("Upsetting of a steel billet, D 10 mm x H 12 mm")
ax.legend()
fig.tight_layout()
fig.savefig(out / "force_stroke.png", dpi=120)
print(f"wrote {out / 'force_stroke.png'}")
