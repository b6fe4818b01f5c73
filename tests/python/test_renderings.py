"""Figures 3 and 14, rendered from a tiny real deposit, compression and shear."""
import json

import numpy as np
import pytest
from PIL import Image

import fig03_packing
import fig14_force_map


@pytest.fixture(scope="module")
def run_files(polyshear, tmp_path_factory):
    """A 60-sphere sample taken through deposit, compress and a short shear (seconds)."""
    folder = tmp_path_factory.mktemp("renderings")
    polyshear("deposit", "-n", 60, "--seed", 1, "-o", folder / "d.h5")
    polyshear("compress", "-i", folder / "d.h5", "-o", folder / "c.h5",
              "--kinetic-tolerance", "1e-3", "--stress-tolerance", "0.05")
    polyshear("shear", "-i", folder / "c.h5", "-o", folder / "s.h5",
              "--max-strain", "0.002", "--snapshots", "0.001", "--series-every", "2")
    return folder


def check_figure(png, pdf, folder):
    image = Image.open(png)
    assert image.size[0] > 100 and image.size[1] > 100
    assert "git_commit" in json.loads(image.text["Description"])
    pixels = np.asarray(image.convert("L"))
    assert pixels.std() > 10, "the picture is blank"
    assert pdf.read_bytes().startswith(b"%PDF") and pdf.stat().st_size > 5000
    assert not list(folder.glob(".*tmp*")), "temporary files left behind"


def test_fig03_renders_the_compressed_packing(run_files, tmp_path):
    png, pdf = tmp_path / "fig03.png", tmp_path / "fig03.pdf"
    fig03_packing.main(["--sample", "S2", str(run_files / "c.h5"), "--sample", "S1", str(run_files / "c.h5"),
                        "--dpi", "60", "--output", str(png), "--output", str(pdf)])
    check_figure(png, pdf, tmp_path)
    assert Image.open(png).size[0] > Image.open(png).size[1] * 0.5  # two panels side by side


def test_fig14_renders_the_last_snapshot(run_files, tmp_path):
    png, pdf = tmp_path / "fig14.png", tmp_path / "fig14.pdf"
    fig14_force_map.main(["--sample", "S2", str(run_files / "s.h5"), "--dpi", "60",
                          "--output", str(png), "--output", str(pdf)])
    check_figure(png, pdf, tmp_path)


@pytest.mark.parametrize("script, wanted", [(fig03_packing, "c.h5"), (fig14_force_map, "s.h5")])
def test_a_file_of_another_kind_is_refused_by_name(run_files, tmp_path, script, wanted):
    wrong = run_files / ("s.h5" if wanted == "c.h5" else "c.h5")
    with pytest.raises(SystemExit, match=f"{wrong.name}.*expected a '(packing|shear)' file"):
        script.main(["--sample", "S2", str(wrong), "--output", str(tmp_path / "f.png")])
    (tmp_path / "junk.h5").write_bytes(b"not hdf5")
    with pytest.raises(SystemExit, match="junk.h5"):
        script.main(["--sample", "S2", str(tmp_path / "junk.h5"), "--output", str(tmp_path / "f.png")])
    assert not (tmp_path / "f.png").exists()


def test_solid_fraction_of_one_sphere_in_a_box():
    lower, upper = fig03_packing.box_of_walls(
        [[1, 0, 0], [3, 9, 9], [0, 2, 0], [9, 4, 9], [0, 0, -1], [9, 9, 1]])
    assert list(lower) == [1, 2, -1] and list(upper) == [3, 4, 1]
    assert fig03_packing.solid_fraction([2.0], upper - lower) == pytest.approx(np.pi / 6 * 8 / 8)


def test_box_edges_hide_only_the_far_corner_edges():
    _, _, towards = fig03_packing.view_basis(18, -58)
    edges = fig03_packing.box_edges(np.array([1.0, 1.0, 2.0]), towards)
    assert len(edges) == 12
    hidden = [(tuple(a), tuple(b)) for a, b, is_hidden in edges if is_hidden]
    # seen from the front-right-above (x+, y-, z+), the three edges at the corner (0, 1, 0) are hidden
    assert sorted(hidden) == [((0, 0, 0), (0, 1, 0)), ((0, 1, 0), (0, 1, 2)), ((0, 1, 0), (1, 1, 0))]


def test_slab_keeps_the_centres_within_the_half_width():
    position = np.array([[0, 0.0, 0], [5, 0.9, 1], [1, 1.0, 2], [2, 1.1, 3], [3, 2.2, 4], [4, -0.5, 5]])
    mask = fig14_force_map.slab_mask(position, centre=1.0, half_width=0.15)
    assert mask.tolist() == [False, True, True, True, False, False]
    assert fig14_force_map.slab_mask(position, centre=0.0, half_width=0.5, axis=0).tolist() == [
        True, False, False, False, False, False]


def test_normal_forces_sum_the_points_of_a_pair_and_skip_the_walls():
    up = [0.0, 0.0, 1.0]
    body_a = [0, 0, 2, 1, -5, 3]
    body_b = [1, 1, 0, 3, 2, 2]
    normal = [up, up, [1.0, 0, 0], up, up, [0, 0, -1.0]]
    # the pair (0, 1) has two points, 3 N and 1 N along n plus tangential parts that must not count;
    # (2, 0) is listed the other way round; (3, 2) too, with n and the force both reversed;
    # the wall contact (-5, 2) carries a large force that must be left out
    force = [[0.5, 0, 3.0], [0, -2.0, 1.0], [4.0, 1.0, 0], [0, 0, 0], [0, 0, 100.0], [0, 0, -2.5]]
    pairs, fn = fig14_force_map.pair_normal_forces(body_a, body_b, normal, force)
    assert pairs.tolist() == [[0, 1], [0, 2], [1, 3], [2, 3]]
    assert fn.tolist() == pytest.approx([4.0, 4.0, 0.0, 2.5])


def test_no_particle_contacts_give_empty_pairs():
    pairs, fn = fig14_force_map.pair_normal_forces([-1], [0], [[1.0, 0, 0]], [[2.0, 0, 0]])
    assert pairs.shape == (0, 2) and fn.shape == (0,)
