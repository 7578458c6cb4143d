"""OVITO reads the documented dump recipe directly: positions, Aspherical Shape and
Orientation from the grain ellipsoid, and the named TLSPH tensors as properties."""
import numpy as np

from conftest import STEEL, header, lmp

RECIPE = """
compute stress all tlsph/stress
compute strain all tlsph/strain log
compute F all tlsph/defgrad
compute ell all tlsph/ellipsoid
dump ov all custom 1 grains.dump id type x y z vx vy vz c_ell[*] c_stress[*] c_strain[*] &
     c_F[10] f_state[12] f_state[14]
dump_modify ov format float %.10g colname c_ell[1] shapex colname c_ell[2] shapey &
     colname c_ell[3] shapez colname c_ell[4] quatw colname c_ell[5] quati &
     colname c_ell[6] quatj colname c_ell[7] quatk &
     colname c_stress[1] sxx colname c_stress[2] syy colname c_stress[3] szz &
     colname c_stress[4] sxy colname c_stress[5] sxz colname c_stress[6] syz &
     colname c_stress[7] von_mises colname c_stress[8] pressure &
     colname c_strain[1] exx colname c_strain[2] eyy colname c_strain[3] ezz &
     colname c_strain[4] exy colname c_strain[5] exz colname c_strain[6] eyz &
     colname c_F[10] detF colname f_state[12] plastic_strain colname f_state[14] partners
"""


def test_ovito_maps_grain_ellipsoids_and_tensors(tmp_path):
    import ovito.io as ovito_io
    # stretch the block by 10 % along x, rotate by 30 degrees about z: ellipsoids are
    # l0 x (1.1, 1, 1) along the rotated x axis
    c, s = np.cos(np.pi / 6), np.sin(np.pi / 6)
    M = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]) @ np.diag([1.1, 1.0, 1.0])
    v = [f"variable x{k} atom " + "+".join(f"({M[k][j]})*f_state[{j + 1}]" for j in range(3))
         for k in range(3)]
    script = header(box="0 6 0 6 0 6", coeff=STEEL + " skr 2.01") + "run 0\n" + \
        "\n".join(v) + "\nset group all x v_x0 y v_x1 z v_x2\n" + RECIPE + "run 0\n"
    lmp(script, tmp_path)
    data = ovito_io.import_file(str(tmp_path / "grains.dump")).compute()
    props = data.particles
    assert props.count == 343
    shape = np.asarray(props["Aspherical Shape"])
    quat = np.asarray(props["Orientation"])    # OVITO order x y z w
    # OVITO halves the LAMMPS diameters: semi-axes 0.5 l0 x stretches, sorted ascending
    np.testing.assert_allclose(np.sort(shape, axis=1), [[0.5, 0.5, 0.55]] * 343, atol=1e-6)    # float32 in OVITO
    # the longest axis points along the rotated x axis (cos 30, sin 30, 0)
    for sh, q in zip(shape, quat):
        x, y, z, w = q
        R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                      [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                      [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
        axis = R[:, int(np.argmax(sh))]
        assert abs(abs(axis @ np.array([c, s, 0.0])) - 1.0) < 1e-6    # OVITO stores orientations as float32
    for name in ["von_mises", "pressure", "sxx", "exx", "detf", "plastic_strain", "partners"]:
        assert name in props.keys() or name.lower() in [k.lower() for k in props.keys()], name
    detf = np.asarray(props[[k for k in props.keys() if k.lower() == "detf"][0]])
    np.testing.assert_allclose(detf, 1.1, rtol=1e-9)
    exx = np.asarray(props["exx"])
    np.testing.assert_allclose(exx, np.log(1.1), atol=1e-9)    # Lagrangian: ln U, U = diag(1.1, 1, 1)
