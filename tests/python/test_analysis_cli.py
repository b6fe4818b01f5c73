"""`polyshear analyze`'s contact-class columns and `polyshear export-vtk` on a tiny real
sphere run: every contact of a sphere packing is simple, so the class columns are
known exactly, and the ParaView files must hold every particle and force-bearing pair."""
import xml.etree.ElementTree as ElementTree

import h5py
import numpy as np
import pandas as pd
import pytest


@pytest.fixture(scope="module")
def run_files(polyshear, tmp_path_factory):
    """A 60-sphere sample through deposit, compress and a short shear with two snapshots."""
    folder = tmp_path_factory.mktemp("analysis")
    polyshear("deposit", "-n", 60, "--seed", 1, "-o", folder / "d.h5")
    polyshear("compress", "-i", folder / "d.h5", "-o", folder / "c.h5",
              "--kinetic-tolerance", "1e-3", "--stress-tolerance", "0.05")
    polyshear("shear", "-i", folder / "c.h5", "-o", folder / "s.h5",
              "--max-strain", "0.004", "--snapshots", "0.001", "0.003", "--series-every", "2")
    polyshear("analyze", folder / "s.h5", "--snapshots", folder / "t.csv", "--pdf", folder / "f.csv")
    return folder


def test_sphere_contacts_are_all_simple_and_the_partial_stresses_add_up(run_files):
    table = pd.read_csv(run_files / "t.csv", comment="#")
    assert len(table) == 2
    assert np.allclose(table["k_s"], 1) and np.allclose(table[["k_d", "k_t"]], 0)
    assert np.allclose(table["f_s"], 1) and np.allclose(table[["f_d", "f_t"]], 0)
    assert np.allclose(table["q_s_over_p"], table["q_over_p"], rtol=1e-9, atol=0)
    assert np.allclose(table["q_sdt_over_p"], table["q_over_p"], rtol=1e-12, atol=0)
    assert (table["partial_stress_residual"] < 1e-12).all()
    assert np.allclose(table["k_s_strong"] + table["k_s_weak"], 1)
    assert np.allclose(table["k_s_weak"], table["weak_fraction"])
    assert np.allclose(table["a_prime_s"], table["a_class_s"])  # one class: its directions are F's
    assert (table["a_class_s"] > 0).all()


def test_force_pdfs_per_class(run_files):
    pdf = pd.read_csv(run_files / "f.csv", comment="#", keep_default_na=False)
    assert set(pdf["class"]) == {"all", "s", "d", "t"}
    every, simple = pdf[pdf["class"] == "all"], pdf[pdf["class"] == "s"]
    assert np.allclose(every["density"].astype(float).to_numpy(), simple["density"].astype(float).to_numpy())
    assert (pdf[pdf["class"].isin(["d", "t"])]["count"].astype(int) == 0).all()
    linear = every[(every["bins"] == "linear") & (every["snapshot"] == 1)]
    width = 6 / len(linear)
    assert (linear["density"].astype(float) * width).sum() == pytest.approx(1, abs=0.02)


def piece(path):
    root = ElementTree.parse(path).getroot()
    assert root.attrib["type"] == "PolyData"
    found = root.find("./PolyData/Piece")
    return {key: int(value) for key, value in found.attrib.items()}, found


def values(element, tag, name):
    array = element.find(f"./{tag}/DataArray[@Name='{name}']")
    return np.array(array.text.split(), dtype=float)


def test_export_vtk_holds_every_particle_and_pair(polyshear, run_files):
    out = run_files / "vtk"
    polyshear("export-vtk", run_files / "s.h5", "--out", out, "--ascii")
    with h5py.File(run_files / "s.h5", "r") as handle:
        count = int(handle["snapshots"].attrs["count"])
        position = handle["snapshots/001/particles/position"][()]
        diameter = handle["snapshots/001/particles/diameter"][()]
        contacts = handle["snapshots/001/contacts"]
        a, b, impulse = contacts["body_a"][()], contacts["body_b"][()], contacts["impulse"][()]
    pairs = {}
    for k in range(len(a)):
        if a[k] >= 0 and b[k] >= 0:
            pairs[(a[k], b[k])] = pairs.get((a[k], b[k]), 0) + impulse[k, 0]
    bearing = sum(1 for value in pairs.values() if value > 0)
    for kind in ("particles", "forces", "box"):
        collection = ElementTree.parse(out / f"{kind}.pvd").getroot()
        files = [entry.attrib["file"] for entry in collection.iter("DataSet")]
        assert files == [f"{kind}_{k:03d}.vtp" for k in range(count)]
        assert all((out / name).is_file() for name in files)
    counts, element = piece(out / "particles_001.vtp")
    assert counts["NumberOfPoints"] == len(diameter) == counts["NumberOfVerts"] and counts["NumberOfPolys"] == 0
    assert np.allclose(values(element, "Points", "Points").reshape(-1, 3), position, rtol=0, atol=1e-15)
    assert np.allclose(values(element, "PointData", "diameter"), diameter)
    counts, element = piece(out / "forces_001.vtp")
    assert counts["NumberOfLines"] == bearing > 0 and counts["NumberOfPoints"] == len(diameter)
    fn = values(element, "CellData", "fn")
    assert len(fn) == bearing and (fn > 0).all()
    assert set(values(element, "CellData", "class")) == {1.0}
    connectivity = values(element, "Lines", "connectivity").astype(int).reshape(-1, 2)
    assert {tuple(pair) for pair in connectivity} == {pair for pair, value in pairs.items() if value > 0}
    counts, _ = piece(out / "box_001.vtp")
    assert counts["NumberOfPoints"] == 8 and counts["NumberOfLines"] == 12
    assert not list(out.glob(".*tmp*")), "temporary files left behind"


def test_export_vtk_refuses_a_snapshot_it_lacks(polyshear, run_files):
    result = polyshear("export-vtk", run_files / "s.h5", "--out", run_files / "none", "--snapshot", "5", check=False)
    assert result.returncode != 0 and "no snapshot 5 (the file holds 2)" in result.stderr


@pytest.fixture(scope="module")
def polyhedra_files(polyshear, tmp_path_factory):
    """40 polyhedra through deposit, compress and a short shear (seconds)."""
    folder = tmp_path_factory.mktemp("polyhedra")
    polyshear("shapes", "--count", 10, "--seed", 1, "-o", folder / "shapes.h5")
    polyshear("deposit", "-n", 40, "--seed", 1, "--shapes", folder / "shapes.h5", "--initial-solid-fraction", 0.1,
              "-o", folder / "d.h5")
    polyshear("compress", "-i", folder / "d.h5", "-o", folder / "c.h5", "--friction", 0.5,
              "--kinetic-tolerance", "1e-3", "--stress-tolerance", "0.05")
    polyshear("shear", "-i", folder / "c.h5", "-o", folder / "s.h5", "--friction", 0.5,
              "--max-strain", "0.01", "--snapshots", "0.005", "0.01", "--series-every", "5")
    polyshear("analyze", folder / "s.h5", "--snapshots", folder / "t.csv", "--pdf", folder / "f.csv")
    return folder


def test_polyhedra_classes_add_up(polyhedra_files):
    table = pd.read_csv(polyhedra_files / "t.csv", comment="#")
    assert np.allclose(table[["k_s", "k_d", "k_t"]].sum(axis=1), 1)
    assert np.allclose(table[["f_s", "f_d", "f_t"]].sum(axis=1), 1)
    assert np.allclose(table["q_sdt_over_p"], table["q_over_p"], rtol=1e-12, atol=0)
    assert (table["partial_stress_residual"] < 1e-12).all()
    for c in "sdt":
        assert np.allclose(table[f"k_{c}_strong"] + table[f"k_{c}_weak"], table[f"k_{c}"])
    assert (table["k_d"] + table["k_t"] > 0).all(), "a polyhedra packing has double or triple contacts"
    pdf = pd.read_csv(polyhedra_files / "f.csv", comment="#", keep_default_na=False)
    last = pdf[(pdf["snapshot"] == 1) & (pdf["bins"] == "linear")]
    counts = last.groupby("class")["count"].sum()
    assert counts["s"] + counts["d"] + counts["t"] == counts["all"]


def test_export_vtk_draws_polyhedra_as_their_faces(polyshear, polyhedra_files):
    out = polyhedra_files / "vtk"
    polyshear("export-vtk", polyhedra_files / "s.h5", "--out", out, "--snapshot", "-1", "--ascii")
    polyshear("export", polyhedra_files / "s.h5", "--snapshot", "-1", "--vertices", polyhedra_files / "v.csv")
    vertices = pd.read_csv(polyhedra_files / "v.csv", comment="#")
    counts, element = piece(out / "particles_001.vtp")
    assert counts["NumberOfVerts"] == 0 and counts["NumberOfPoints"] == len(vertices)
    points = values(element, "Points", "Points").reshape(-1, 3)
    assert np.allclose(points, vertices[["x", "y", "z"]].to_numpy(), rtol=0, atol=1e-12)
    faces = values(element, "CellData", "particle").astype(int)
    assert len(faces) == counts["NumberOfPolys"] and set(faces) == set(range(40))
    # a closed triangulated convex surface: F = 2V - 4 per particle
    per_particle = vertices.groupby("particle").size()
    assert counts["NumberOfPolys"] == int((2 * per_particle - 4).sum())
    collection = ElementTree.parse(out / "forces.pvd").getroot()
    assert [entry.attrib["file"] for entry in collection.iter("DataSet")] == ["forces_001.vtp"]
    counts, element = piece(out / "forces_001.vtp")
    assert counts["NumberOfLines"] > 0
    assert set(values(element, "CellData", "class")) <= {1.0, 2.0, 3.0}


def read_with_vtk(path):
    """The file as VTK's own XML reader (the one ParaView uses) sees it; any reader error fails."""
    from vtkmodules.vtkCommonCore import vtkCommand
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    errors = []
    reader = vtkXMLPolyDataReader()
    reader.AddObserver(vtkCommand.ErrorEvent, lambda *_: errors.append(path))
    reader.SetFileName(str(path))
    reader.Update()
    assert not errors and reader.GetErrorCode() == 0, f"VTK could not read {path}"
    return reader.GetOutput()


def test_vtk_reads_every_exported_polyhedra_file_as_closed_particles(polyshear, polyhedra_files):
    from vtkmodules.vtkFiltersCore import vtkMassProperties
    from vtkmodules.vtkFiltersCore import vtkThreshold
    from vtkmodules.vtkFiltersGeometry import vtkGeometryFilter
    out = polyhedra_files / "vtk-all"
    polyshear("export-vtk", polyhedra_files / "s.h5", "--out", out)
    for name in sorted(path.name for path in out.glob("*.vtp")):
        data = read_with_vtk(out / name)
        assert data.GetNumberOfPoints() > 0, name
    particles = read_with_vtk(out / "particles_001.vtp")
    assert particles.GetCellData().GetArray("particle") is not None
    with h5py.File(polyhedra_files / "s.h5", "r") as handle:
        snapshot = handle["snapshots/001/particles"]
        mass = snapshot["mass"][()]
    # each particle's faces, cut out by its cell label, enclose its volume (mass / density)
    volumes = []
    for particle in (0, 17, 39):
        threshold = vtkThreshold()
        threshold.SetInputData(particles)
        threshold.SetInputArrayToProcess(0, 0, 0, 1, "particle")  # 1: cell data
        threshold.SetLowerThreshold(particle - 0.5)
        threshold.SetUpperThreshold(particle + 0.5)
        surface = vtkGeometryFilter()
        surface.SetInputConnection(threshold.GetOutputPort())
        properties = vtkMassProperties()
        properties.SetInputConnection(surface.GetOutputPort())
        properties.Update()
        volumes.append(properties.GetVolume())
    density = mass[[0, 17, 39]] / np.array(volumes)
    assert np.allclose(density, density[0], rtol=1e-9), "faces do not enclose the particles' volumes"
    forces = read_with_vtk(out / "forces_001.vtp")
    assert forces.GetNumberOfLines() > 0
    for name in ("fn", "ft", "class", "points", "i", "j", "strong"):
        assert forces.GetCellData().GetArray(name) is not None, name


def vtk_arrays(data):
    """{(kind, name): numpy array} of every point and cell array, and the points."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    arrays = {("points", "Points"): vtk_to_numpy(data.GetPoints().GetData())}
    for kind, attributes in (("point", data.GetPointData()), ("cell", data.GetCellData())):
        for k in range(attributes.GetNumberOfArrays()):
            arrays[(kind, attributes.GetArrayName(k))] = vtk_to_numpy(attributes.GetArray(k))
    return arrays


def test_compressed_vtk_holds_the_same_numbers_as_text_and_the_state(polyshear, polyhedra_files):
    binary, text = polyhedra_files / "vtk-binary", polyhedra_files / "vtk-text"
    polyshear("export-vtk", polyhedra_files / "s.h5", "--out", binary)
    polyshear("export-vtk", polyhedra_files / "s.h5", "--out", text, "--ascii")
    for name in ("particles_001.vtp", "forces_001.vtp", "box_001.vtp"):
        assert b"vtkZLibDataCompressor" in (binary / name).read_bytes()[:400], name
        packed, plain = vtk_arrays(read_with_vtk(binary / name)), vtk_arrays(read_with_vtk(text / name))
        assert packed.keys() == plain.keys(), name
        for key in packed:
            assert np.array_equal(packed[key], plain[key], equal_nan=True), (name, key)
    assert (binary / "particles_001.vtp").stat().st_size < (text / "particles_001.vtp").stat().st_size / 3
    # each particle's arrays are its state in the shear file, bit for bit
    particles = vtk_arrays(read_with_vtk(binary / "particles_001.vtp"))
    owner = particles[("point", "particle")]
    with h5py.File(polyhedra_files / "s.h5", "r") as handle:
        state = handle["snapshots/001/particles"]
        for name, dataset in (("velocity", "velocity"), ("spin", "angular_velocity"), ("orientation", "orientation")):
            assert np.array_equal(particles[("point", name)], state[dataset][()][owner]), name
        assert np.array_equal(particles[("point", "diameter")], state["diameter"][()][owner])
    assert set(particles[("point", "shape")]) <= set(range(10))
    forces = vtk_arrays(read_with_vtk(binary / "forces_001.vtp"))
    force, fn = forces[("cell", "force")], forces[("cell", "fn")]
    assert force.shape == (len(fn), 3) and (np.linalg.norm(force, axis=1) >= fn * (1 - 1e-12)).all()


def test_any_packing_file_exports_to_vtk(polyshear, polyhedra_files):
    out = polyhedra_files / "vtk-compress"
    polyshear("export-vtk", polyhedra_files / "c.h5", "--out", out)
    assert sorted(path.name for path in out.iterdir()) == ["box.pvd", "box_000.vtp", "particles.pvd",
                                                           "particles_000.vtp"]
    particles = vtk_arrays(read_with_vtk(out / "particles_000.vtp"))
    with h5py.File(polyhedra_files / "c.h5", "r") as handle:
        velocity = handle["particles/velocity"][()]
    assert np.array_equal(particles[("point", "velocity")], velocity[particles[("point", "particle")]])
    result = polyshear("export-vtk", polyhedra_files / "c.h5", "--out", out, "--snapshot", "0", check=False)
    assert result.returncode == 1 and "a packing file, one state without snapshots" in result.stderr
