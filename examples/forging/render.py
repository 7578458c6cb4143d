#!/usr/bin/env python3
"""Headless OVITO pictures of a forging run, like the paper's figures: section views (a
Slice through the billet and the dies) coloured by von Mises stress and plastic strain at
a few key frames, the die shown as a grey surface. A run of a model cut on symmetry planes
is shown as the whole part (its frames mirrored).

  render.py CASE [--out RUN_DIR] [--img doc/img/forging] [--frames N] [--size W H]

RUN_DIR is what run_case.py wrote (default build/forging/CASE-quick). Writes
IMG/CASE_von_mises.png and IMG/CASE_plastic_strain.png (particles as spheres),
IMG/CASE_grains.png (grain ellipsoids coloured by the cumulative strain ezz, as the
paper's Fig. 14), each N frames side by side labelled m/n as in the paper, and
IMG/CASE_force_stroke.png (a copy of the run's plot).
Uses the PyPI `ovito` module; the OpenGL renderer runs off-screen (EGL/Mesa), with the
Tachyon ray tracer as fallback.
"""
import argparse
import re
import shutil
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import forging as fg  # noqa: E402
from run_case import load_case  # noqa: E402

PROPS = {  # picture: (property, legend title, range: None = 0 .. 99.5 % of the last frame)
    "von_mises": ("von_mises", "von Mises stress (GPa)", None),
    "plastic_strain": ("plastic_strain", "equivalent plastic strain", None),
    "grains": ("ezz", "cumulative log strain zz", (-1.0, 1.0)),   # ellipsoids (Fig. 14)
}


def renderer():
    from ovito.vis import OpenGLRenderer, TachyonRenderer
    try:
        return OpenGLRenderer()
    except Exception:           # pragma: no cover - no OpenGL context
        return TachyonRenderer()


def vtp_for_step(run_dir, die, step):
    f = run_dir / f"{die}.{step}.vtp"
    return f if f.exists() else None


def cut_vtp(src, dst, normal, distance):
    """Keep the die faces on the negative side of the section plane (n.x <= d), so the
    section shows the die's cut as well; the map's face data are kept."""
    pts, tris, cells = fg.read_vtp(src)
    c = pts[tris].mean(axis=1)
    keep = c @ np.asarray(normal, float) <= distance
    if not keep.any():
        return None
    used, inv = np.unique(tris[keep], return_inverse=True)
    t = inv.reshape(-1, 3)
    def arr(name, typ, a, ncomp=1):
        fmt = "%d" if typ.startswith("Int") else "%.9g"
        return (f'<DataArray type="{typ}" Name="{name}" NumberOfComponents="{ncomp}" '
                f'format="ascii">\n' + " ".join(fmt % v for v in np.ravel(a)) + "\n</DataArray>\n")
    cd = "".join(arr(k, "Int32" if k == "Contact" else "Float64", v[keep]) for k, v in cells.items())
    dst.write_text(
        '<?xml version="1.0"?>\n<VTKFile type="PolyData" version="0.1" byte_order="LittleEndian">\n'
        f'<PolyData>\n<Piece NumberOfPoints="{len(used)}" NumberOfPolys="{len(t)}">\n'
        "<Points>\n" + arr("Points", "Float64", pts[used], 3) + "</Points>\n"
        "<CellData>\n" + cd + "</CellData>\n<Polys>\n"
        + arr("connectivity", "Int32", t) + arr("offsets", "Int32", 3 * np.arange(1, len(t) + 1))
        + "</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n")
    return dst


def render_frame(case, run_dir, frame, step, picture, vrange, size, path, label, dump):
    from ovito.io import import_file
    from ovito.modifiers import ColorCodingModifier, SliceModifier
    from ovito.vis import ColorLegendOverlay, TextLabelOverlay, Viewport
    from ovito import scene

    for p in list(scene.pipelines):
        p.remove_from_scene()
    sec = case.SECTION
    prop, title, _ = PROPS[picture]
    pipe = import_file(str(dump))
    if picture != "grains":      # colour maps on spheres of diameter l0; grains as ellipsoids
        def spheres(frame, data):
            del data.particles_["Aspherical Shape"]
            del data.particles_["Orientation"]
        pipe.modifiers.append(spheres)
    pipe.modifiers.append(SliceModifier(normal=sec["normal"], distance=sec["distance"]))
    cc = ColorCodingModifier(property=prop, start_value=vrange[0], end_value=vrange[1],
                             gradient=ColorCodingModifier.Rainbow())
    pipe.modifiers.append(cc)
    pipe.add_to_scene()
    data = pipe.compute(frame)
    data.particles.vis.radius = 0.5 * float(np.cbrt(np.mean(case_l0(run_dir) ** 3)))
    if data.cell is not None:
        data.cell.vis.enabled = False
    for die in case.DIES:
        f = vtp_for_step(run_dir, die, step)
        if f is None:
            continue
        cut = cut_vtp(f, path.parent / f"cut_{die}.vtp", sec["normal"], sec["distance"])
        if cut is None:         # the die lies wholly on the removed side
            continue
        dp = import_file(str(cut))
        data = dp.compute()
        if "mesh" in data.surfaces:
            vis = data.surfaces["mesh"].vis
            vis.surface_color = (0.62, 0.55, 0.72)
            vis.surface_transparency = 0.0
            vis.show_cap = False
            vis.highlight_edges = False
        dp.add_to_scene()
    view = case.VIEW
    vp = Viewport(type=Viewport.Type.Ortho, camera_dir=tuple(-np.asarray(view["dir"], float)),
                  camera_up=view["up"])
    vp.zoom_all(size=size)
    vp.overlays.append(ColorLegendOverlay(modifier=cc, title=title,
                                          alignment=0x0002 | 0x0080, orientation=0x2,
                                          font_size=0.05, legend_size=0.55))
    vp.overlays.append(TextLabelOverlay(text=label, alignment=0x0001 | 0x0020, font_size=0.05,
                                        text_color=(0, 0, 0)))
    vp.render_image(size=size, frame=frame, filename=str(path), background=(1, 1, 1),
                    renderer=renderer(), crop=True)
    for p in list(scene.pipelines):
        p.remove_from_scene()


def case_l0(run_dir):
    import json
    return np.array(json.loads((run_dir / "run.json").read_text())["l0"])


def strip(images, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    ims = [plt.imread(str(p)) for p in images]
    fig, axes = plt.subplots(1, len(ims), figsize=(3.2 * len(ims), 3.2 * ims[0].shape[0] / ims[0].shape[1]))
    for ax, im in zip(np.atleast_1d(axes), ims):
        ax.imshow(im)
        ax.axis("off")
    fig.subplots_adjust(0, 0, 1, 1, 0.01, 0)
    fig.savefig(str(out), dpi=150)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("case")
    ap.add_argument("--out", type=Path, help="run directory (default build/forging/CASE-quick)")
    ap.add_argument("--img", type=Path, default=fg.ROOT / "doc" / "img" / "forging")
    ap.add_argument("--frames", type=int, default=3)
    ap.add_argument("--size", type=int, nargs=2, default=(640, 560))
    a = ap.parse_args(argv)
    case = load_case(a.case)
    run_dir = (a.out or fg.ROOT / "build" / "forging" / f"{a.case}-quick").resolve()
    a.img.mkdir(parents=True, exist_ok=True)
    frames = fg.read_dump_frames(run_dir / f"{case.NAME}.dump")
    n = len(frames)
    tmp = run_dir / "render"
    tmp.mkdir(exist_ok=True)
    # a model cut on symmetry planes is shown as the whole part (its frames unfolded)
    planes = fg.symmetry_planes((run_dir / "log.lammps").read_text())
    dump = run_dir / f"{case.NAME}.dump"
    if planes:
        frames = [(s, fg.unfold(fr, planes)) for s, fr in frames]
        dump = tmp / "whole.dump"
        fg.write_dump(dump, frames)
    pick = sorted(set(int(round(k)) for k in np.linspace(0, n - 1, a.frames + 1)[1:]))
    written = []
    for picture, (prop, title, rng) in PROPS.items():
        last = frames[-1][1][prop]
        vrange = rng or (0.0, float(np.percentile(last, 99.5)) or 1.0)
        if prop == "von_mises":
            vrange = (0.0, max(case.MATERIAL["sigma_y"] * 1.2, 1e-6))
        images = []
        for k in pick:
            step = frames[k][0]
            path = tmp / f"{picture}_{k:03d}.png"
            render_frame(case, run_dir, k, step, picture, vrange, tuple(a.size), path,
                         f"{case.NAME} {k}/{n - 1}", dump)
            images.append(path)
        out = a.img / f"{case.NAME}_{picture}.png"
        strip(images, out)
        written.append(out)
    if (run_dir / "force_stroke.png").exists():
        shutil.copy(run_dir / "force_stroke.png", a.img / f"{case.NAME}_force_stroke.png")
        written.append(a.img / f"{case.NAME}_force_stroke.png")
    for w in written:
        print(f"wrote {w}")


if __name__ == "__main__":
    main()
