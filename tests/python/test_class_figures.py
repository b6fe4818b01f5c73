"""The contact-class figures (paper 1, 16-21) on small synthetic tables and files."""
import json

import h5py
import numpy as np
import pandas as pd
import pytest
from PIL import Image

import class_figures
import fig01_contact_types as fig01
import fig15_force_pdf as fig15
import fig19_class_force_map as fig19
import fig20_class_pdf as fig20

HEADER = "# polyshear 0.1.0 (git abc)\n# seed: 4\n"


def write(path, table):
    path.write_text(HEADER + table.to_csv(index=False))
    return path


def outputs(tmp_path, name):
    png, pdf = tmp_path / f"{name}.png", tmp_path / f"{name}.pdf"
    return png, pdf, ["--dpi", "50", "--output", str(png), "--output", str(pdf)]


def assert_written(png, pdf):
    image = Image.open(png)
    assert png.stat().st_size > 1000 and image.size[0] > 100
    assert np.asarray(image.convert("L")).std() > 5, "the picture is blank"
    assert pdf.read_bytes().startswith(b"%PDF")
    assert not list(png.parent.glob(".*tmp*")), "temporary files left behind"
    return json.loads(image.text["Description"])


def class_snapshots(n=6):
    epsq = np.linspace(0.0, 0.4, n)
    k_s = 0.75 - 0.1 * epsq
    k_d = 0.14 + 0.03 * epsq
    f_s = 0.6 - 0.1 * epsq
    table = {"snapshot": np.arange(n), "epsq": epsq, "q_over_p": 0.3 + 0.3 * epsq,
             "k_s": k_s, "k_d": k_d, "k_t": 1 - k_s - k_d, "f_s": f_s, "f_d": 0.2 + 0.0 * epsq, "f_t": 0.2 + 0.1 * epsq,
             "q_s_over_p": 0.1 + 0.1 * epsq, "q_d_over_p": 0.1 + 0.1 * epsq, "q_t_over_p": 0.1 + 0.1 * epsq,
             "a_prime_s": 0.05 - 0.3 * epsq, "a_prime_d": 0.1 * epsq, "a_prime_t": 0.1 * epsq,
             "k_s_strong": 0.15 + 0 * epsq, "k_d_strong": 0.07 + 0 * epsq, "k_t_strong": 0.09 + 0 * epsq}
    table["k_s_weak"] = table["k_s"] - table["k_s_strong"]
    table["k_d_weak"] = table["k_d"] - table["k_d_strong"]
    table["k_t_weak"] = table["k_t"] - table["k_t_strong"]
    return pd.DataFrame(table)


@pytest.mark.parametrize("figure", ["fig16", "fig17", "fig18", "fig21"])
def test_class_figures_from_a_snapshot_table(tmp_path, figure):
    path = write(tmp_path / "S1_snapshots.csv", class_snapshots())
    png, pdf, rest = outputs(tmp_path, figure)
    class_figures.main(["--sample", "S1", str(path), "--figure", figure, *rest])
    assert assert_written(png, pdf)["S1"] == "polyshear 0.1.0 (git abc)"


def test_class_figure_draws_one_line_per_class_and_the_sum():
    samples = {"S1": class_snapshots()}
    axes = class_figures.class_figure("fig16", samples).axes[0]
    labels = [line.get_label() for line in axes.get_lines()]
    assert labels == ["$s$", "$d$", "$t$", "$s+d+t$"]
    total = axes.get_lines()[3].get_ydata()
    assert np.allclose(total, samples["S1"]["q_over_p"])
    axes = class_figures.class_figure("fig17", samples).axes[0]
    assert len(axes.get_lines()) == 6
    dashed = [line.get_label() for line in axes.get_lines() if line.get_linestyle() == "--"]
    assert dashed == ["$k_s$", "$k_d$", "$k_t$"]


def test_class_figure_refuses_a_table_without_the_class_columns(tmp_path):
    path = write(tmp_path / "old.csv", class_snapshots().drop(columns=["a_prime_t"]))
    png, pdf, rest = outputs(tmp_path, "fig18")
    with pytest.raises(SystemExit, match=r"old\.csv: missing columns \['a_prime_t'\]"):
        class_figures.main(["--sample", "S1", str(path), "--figure", "fig18", *rest])


def class_pdf_table():
    rows = []
    rng = np.random.default_rng(1)
    for snapshot, epsq in ((0, 0.1), (1, 0.3)):
        for name, beta in (("all", 1.0), ("s", 1.3), ("d", 0.9), ("t", 0.8)):
            for f in np.linspace(0.25, 5.75, 12):
                rows.append(dict(snapshot=snapshot, epsq=epsq, **{"class": name}, bins="linear", f=f,
                                 density=np.exp(-beta * f) * (1 + 0.05 * rng.standard_normal()), count=10))
            for f in np.geomspace(1.3e-3, 7.7, 12):
                rows.append(dict(snapshot=snapshot, epsq=epsq, **{"class": name}, bins="log", f=f,
                                 density=f ** -0.2 if name != "t" else 0.0, count=10))
    return pd.DataFrame(rows)


def test_class_pdf_figure_of_the_last_snapshot(tmp_path):
    path = write(tmp_path / "S1_force_pdf.csv", class_pdf_table())
    rows = fig20.last_snapshot(path)
    assert set(rows["snapshot"]) == {1}
    assert set(rows["class"]) == {"all", "s", "d", "t"}
    assert not ((rows["class"] == "t") & (rows["bins"] == "log")).any(), "empty bins are left out"
    png, pdf, rest = outputs(tmp_path, "fig20")
    fig20.main(["--sample", "S1", str(path), *rest])
    assert_written(png, pdf)


def test_fig15_reads_only_the_all_rows_of_a_table_with_classes(tmp_path):
    path = write(tmp_path / "pdf.csv", class_pdf_table())
    snapshots = write(tmp_path / "snapshots.csv", pd.DataFrame({"snapshot": [0, 1], "epsq": [0.1, 0.3],
                                                                "beta": [1.0, 1.0], "alpha": [-0.2, -0.2]}))
    rows, row = fig15.last_pdf(path, snapshots)
    assert len(rows) == 24 and set(rows["class"]) == {"all"}


# --------------------------------------------------------------------- renderings


def cube(centre, half=0.5):
    corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
    return np.asarray(centre, float) + half * corners


def synthetic_shear(path, kind_of_pairs=(1, 2, 3)):
    """Four unit cubes in a row along x (centres 0, 1, 2, 3) in a box, pairs (0,1),
    (1,2), (2,3) of the given classes with 1, 2 or 3 points each on the shared face,
    normal +x, f_n 1, 2, 3; one wall contact of particle 0."""
    centres = np.array([[0.5 + k, 1.0, 1.0] for k in range(4)])
    body_a, body_b, kind, point, normal, force = [], [], [], [], [], []
    for pair, k in enumerate(kind_of_pairs):
        x = centres[pair, 0] + 0.5
        offsets = [(0.0, 0.0), (0.2, 0.2), (-0.2, 0.2)][:k]
        for dy, dz in offsets:
            body_a.append(pair), body_b.append(pair + 1), kind.append(k)
            point.append([x, 1.0 + dy, 1.0 + dz]), normal.append([1.0, 0, 0])
            force.append([(pair + 1) / len(offsets), 0.0, 0.0])
    body_a.append(-1), body_b.append(0), kind.append(3), point.append([0, 1, 1]), normal.append([1, 0, 0])
    force.append([5.0, 0, 0])
    with h5py.File(path, "w") as handle:
        handle.attrs["polyshear_kind"] = "shear"
        handle.create_group("provenance").attrs["git_commit"] = "abc"
        snapshots = handle.create_group("snapshots")
        snapshots.attrs["count"] = 1
        state = snapshots.create_group("000")
        state.attrs["vertical_strain"] = 0.2
        state["particles/position"] = centres
        state["particles/diameter"] = np.full(4, 1.0)
        state["walls/position"] = np.array([[0, 0, 0], [4, 0, 0], [0, 0, 0], [0, 2, 0], [0, 0, 0], [0, 0, 2]], float)
        contacts = state.create_group("contacts")
        contacts.attrs["count"] = len(body_a)
        for name, values in (("body_a", body_a), ("body_b", body_b), ("type", kind)):
            contacts[name] = np.asarray(values, dtype=np.int32)
        for name, values in (("point", point), ("normal", normal), ("force", force)):
            contacts[name] = np.asarray(values, dtype=float)
    vertices = pd.DataFrame([dict(particle=k, x=v[0], y=v[1], z=v[2]) for k in range(4) for v in cube(centres[k])])
    return centres, vertices


def test_pairs_carry_their_class_and_summed_force(tmp_path):
    synthetic_shear(tmp_path / "s.h5")
    data = fig19.read_snapshot(tmp_path / "s.h5")
    pairs, fn, classes = fig19.pair_forces_by_class(data["body_a"], data["body_b"], data["normal"], data["force"],
                                                    data["kind"])
    assert pairs.tolist() == [[0, 1], [1, 2], [2, 3]]
    assert fn == pytest.approx([1, 2, 3]) and classes.tolist() == [1, 2, 3]


def test_fig19_renders_the_classes(tmp_path):
    synthetic_shear(tmp_path / "s.h5")
    png, pdf, rest = outputs(tmp_path, "fig19")
    fig19.main(["--sample", "S1", str(tmp_path / "s.h5"), "--slab", "2", *rest])
    assert "git_commit" in assert_written(png, pdf)


def test_fig01_picks_the_strongest_pair_of_each_class(tmp_path):
    centres, vertices = synthetic_shear(tmp_path / "s.h5", kind_of_pairs=(2, 2, 3))
    contacts = fig01.read_contacts(tmp_path / "s.h5")
    chosen = fig01.strongest_pair_of_each_class(contacts)
    assert sorted(chosen) == [2, 3]
    assert chosen[2][:2] == (1, 2) and len(chosen[2][2]) == 2  # f_n 2 beats f_n 1
    assert chosen[3][:2] == (2, 3) and len(chosen[3][2]) == 3  # the wall contact is not a pair
    write(tmp_path / "v.csv", vertices)
    png, pdf, rest = outputs(tmp_path, "fig01")
    fig01.main(["--shear", str(tmp_path / "s.h5"), "--vertices", str(tmp_path / "v.csv"), *rest])
    assert_written(png, pdf)


def test_fig01_refuses_vertices_of_another_snapshot(tmp_path):
    _, vertices = synthetic_shear(tmp_path / "s.h5")
    write(tmp_path / "v.csv", vertices[vertices.particle < 2])
    png, pdf, rest = outputs(tmp_path, "fig01")
    with pytest.raises(SystemExit, match="no vertices for particle 2"):
        fig01.main(["--shear", str(tmp_path / "s.h5"), "--vertices", str(tmp_path / "v.csv"), *rest])


# --------------------------------------------------------------------- polyhedra geometry (fig03)

import fig03_packing  # noqa: E402
import geometry  # noqa: E402

CUBE_FACES = np.array([[0, 2, 1], [1, 2, 3], [4, 5, 6], [5, 7, 6], [0, 1, 4], [1, 5, 4],
                       [2, 6, 3], [3, 6, 7], [0, 4, 2], [2, 4, 6], [1, 3, 5], [3, 7, 5]])[:, ::-1]  # outward


def test_rotation_of_a_quarter_turn_about_z_and_the_cube_volume():
    half = np.sqrt(0.5)
    rotation = geometry.rotation_matrices([[half, 0, 0, half]])[0]
    assert rotation @ np.array([1.0, 0, 0]) == pytest.approx([0, 1, 0])
    corners = cube([0, 0, 0], 0.5)  # index = 4x + 2y + z over (-1, 1)
    assert geometry.polyhedron_volume(corners, CUBE_FACES) == pytest.approx(1.0)


def polyhedra_packing(path):
    """Two unit cubes (one turned a quarter about z) in a 4 x 2 x 2 box."""
    with h5py.File(path, "w") as handle:
        handle.attrs["polyshear_kind"] = "packing"
        handle.create_group("provenance").attrs["git_commit"] = "abc"
        handle["particles/shape"] = np.array([1, 1], dtype=np.int32)
        handle["particles/hull"] = np.array([0, 0], dtype=np.int32)
        handle["particles/position"] = np.array([[1.0, 1, 1], [3.0, 1, 1]])
        half = np.sqrt(0.5)
        handle["particles/orientation"] = np.array([[1.0, 0, 0, 0], [half, 0, 0, half]])
        handle["particles/diameter"] = np.full(2, np.sqrt(3))
        handle["walls/position"] = np.array([[0, 0, 0], [4, 0, 0], [0, 0, 0], [0, 2, 0], [0, 0, 0], [0, 0, 2]], float)
        handle["hulls/vertex_offset"] = np.array([0, 8])
        handle["hulls/vertices"] = cube([0, 0, 0], 0.5)
        handle["hulls/face_offset"] = np.array([0, 12])
        handle["hulls/faces"] = CUBE_FACES.astype(np.int32)
    return path


def test_fig03_renders_polyhedra_from_their_hulls(tmp_path):
    path = polyhedra_packing(tmp_path / "c.h5")
    position, diameter, extent, polyhedra = fig03_packing.read_packing(path)
    assert sorted(polyhedra) == [0, 1]
    vertices, faces = polyhedra[1]
    assert vertices.mean(axis=0) == pytest.approx([3, 1, 1])
    assert fig03_packing.solid_fraction(diameter, extent, polyhedra) == pytest.approx(2 / 16)
    png, pdf, rest = outputs(tmp_path, "fig03")
    fig03_packing.main(["--sample", "S1", str(path), *rest])
    assert "git_commit" in assert_written(png, pdf)
