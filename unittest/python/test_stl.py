"""STL input of fix tlsph/die: format detection, degenerate facets, and every bad input
(missing file, truncated binary, wrong vertex count, NaN, empty mesh) stopping with one
clear ERROR line that names fix tlsph/die, the file and the position in it."""
import struct

import pytest

import stlgen
from conftest import header, lmp

SCENE = header(box="-1 3 -1 3 -1 3", region="0 2 0 2 0 2", boundary="s s s") + """
fix die all tlsph/die {file} stiffness 80
run 0
"""


def run_die(tmp_path, name, content):
    path = tmp_path / name
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content)
    return lmp(SCENE.format(file=name), tmp_path, check=False)


def error_line(run):
    errors = run.errors()
    assert run.rc != 0 and len(errors) >= 1, run.out[-2000:]
    return errors[0]


ONE = stlgen.plane(half=2.0, n=1)      # two triangles
GRID = stlgen.plane(half=2.0, n=3)     # 18 triangles, 16 vertices


def test_ascii_and_binary_are_detected_and_merged(tmp_path):
    r = run_die(tmp_path, "a.stl", stlgen.ascii_text(GRID))
    assert r.rc == 0, r.out[-2000:]
    assert "'a.stl' (ASCII STL), 18 faces, 16 vertices, area 16" in r.out
    # a binary file whose 80-byte header starts with "solid" is still binary
    r = run_die(tmp_path, "b.stl", stlgen.binary_bytes(GRID, header=b"solid but binary"))
    assert r.rc == 0, r.out[-2000:]
    assert "'b.stl' (binary STL), 18 faces, 16 vertices, area 16" in r.out


def test_degenerate_facets_are_skipped_and_counted(tmp_path):
    a, b, c = (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (2.0, 0.0, 0.0)
    bad = [[a, b, c], [a, a, b], [b, b, b]]    # collinear, repeated vertex, a point
    tris = list(GRID) + bad
    r = run_die(tmp_path, "deg.stl", stlgen.ascii_text(stlgen.np.array(tris)))
    assert r.rc == 0, r.out[-2000:]
    assert "18 faces" in r.out
    warn = [l for l in r.out.splitlines() if l.startswith("WARNING") and "degenerate" in l]
    assert len(warn) == 1 and "3 degenerate facets in 'deg.stl'" in warn[0]


def test_missing_file(tmp_path):
    r = lmp(SCENE.format(file="nowhere.stl"), tmp_path, check=False)
    e = error_line(r)
    assert "Fix tlsph/die" in e and "cannot open STL file 'nowhere.stl'" in e
    assert "No such file" in e


def test_unreadable_file(tmp_path):
    (tmp_path / "dir.stl").mkdir()
    e = error_line(lmp(SCENE.format(file="dir.stl"), tmp_path, check=False))
    assert "Fix tlsph/die" in e and "STL file 'dir.stl' is not a regular file" in e


def test_truncated_binary(tmp_path):
    data = stlgen.binary_bytes(GRID)[:84 + 50 * 7 + 20]    # 7 complete facets, then 20 bytes
    e = error_line(run_die(tmp_path, "cut.stl", data))
    assert "Fix tlsph/die" in e and "'cut.stl'" in e
    assert "at byte 434" in e and "announces 18 facets" in e and "facet 8 is incomplete" in e


def test_binary_shorter_than_its_header(tmp_path):
    e = error_line(run_die(tmp_path, "tiny.stl", b"\x00" * 40))
    assert "Fix tlsph/die" in e and "'tiny.stl'" in e and "84-byte header" in e


def test_ascii_wrong_vertex_count(tmp_path):
    text = stlgen.ascii_text(ONE).splitlines()
    # drop the third vertex of the second facet (lines: solid, 7 per facet)
    del text[1 + 7 + 4]
    e = error_line(run_die(tmp_path, "two.stl", "\n".join(text) + "\n"))
    assert "Fix tlsph/die" in e and "'two.stl' line 13" in e
    assert "facet 2 has 2 vertices, expected 3" in e


def test_ascii_nan_coordinate(tmp_path):
    text = stlgen.ascii_text(ONE).replace("vertex 2 2 0", "vertex 2 nan 0", 1)
    e = error_line(run_die(tmp_path, "nan.stl", text))
    assert "Fix tlsph/die" in e and "'nan.stl' line 6" in e
    assert "facet 1 vertex 3 has a non-finite coordinate" in e


def test_binary_nan_coordinate(tmp_path):
    data = bytearray(stlgen.binary_bytes(ONE))
    data[84 + 50 + 12 + 12 + 4:84 + 50 + 12 + 12 + 8] = struct.pack("<f", float("nan"))
    e = error_line(run_die(tmp_path, "nanb.stl", bytes(data)))
    assert "Fix tlsph/die" in e and "'nanb.stl' (binary) facet 2 at byte 162" in e
    assert "vertex 2 has a non-finite coordinate" in e


def test_ascii_garbage_names_the_line(tmp_path):
    text = stlgen.ascii_text(ONE).replace("outer loop", "outer lop", 1)
    e = error_line(run_die(tmp_path, "typo.stl", text))
    assert "'typo.stl' line 3: expected 'loop', got 'lop'" in e


@pytest.mark.parametrize("content, what", [
    ("solid empty\nendsolid empty\n", "(ASCII): empty mesh: no facets"),
    (b"x" * 80 + struct.pack("<I", 0), "(binary): empty mesh: no facets"),
    (stlgen.ascii_text(stlgen.np.zeros((2, 3, 3))), "(ASCII): empty mesh: all 2 facets are degenerate"),
])
def test_empty_mesh(tmp_path, content, what):
    e = error_line(run_die(tmp_path, "empty.stl", content))
    assert "Fix tlsph/die" in e and f"'empty.stl' {what}" in e
