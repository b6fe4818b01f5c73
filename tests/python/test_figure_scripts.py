"""The figure and table scripts on small inputs with known answers."""
import html
import json

import numpy as np
import pandas as pd
import pytest
from PIL import Image

import fig02_gallery
import shape_library_figure
import shape_statistics

HEADER = "# polyshear 0.1.0 (git abc)\n# seed: 4\n"


def synthetic_table(path):
    table = pd.DataFrame({
        "shape": [0, 1, 2, 3],
        "vertices": [8, 10, 10, 12],
        "faces": [12, 16, 16, 20],
        "edges": [18, 24, 24, 30],
        "facets": [6, 7, 9, 8],
        "coplanar_edge_fraction": [0.33, 0.29, 0.17, 0.4],
        "mean_dihedral_deg": [90.0, 100.0, 110.0, 120.0],
        "volume": [0.1, 0.2, 0.3, 0.4],
        "surface_area": [1.0, 1.1, 1.2, 1.3],
        "elongation": [0.6, 0.7, 0.8, 0.9],
        "flatness": [0.9, 0.8, 0.7, 0.6],
        "sphericity": [0.8, 0.85, 0.9, 0.95],
    })
    path.write_text(HEADER + table.to_csv(index=False))
    return table


def test_statistics_of_a_known_table(tmp_path):
    synthetic_table(tmp_path / "shapes.csv")
    shape_statistics.main([str(tmp_path / "shapes.csv"), "--summary", str(tmp_path / "sum.csv"),
                           "--histograms", str(tmp_path / "hist.csv")])
    summary = pd.read_csv(tmp_path / "sum.csv", comment="#").set_index("quantity")
    assert summary.loc["vertices", "mean"] == 10
    assert summary.loc["vertices", "min"] == 8 and summary.loc["vertices", "max"] == 12
    assert summary.loc["elongation", "mean"] == pytest.approx(0.75)
    assert summary.loc["facets", "mean"] == 7.5 and summary.loc["mean_dihedral_deg", "max"] == 120
    histograms = pd.read_csv(tmp_path / "hist.csv", comment="#")
    assert (histograms.groupby("quantity")["count"].sum() == 4).all()
    vertices = histograms[histograms.quantity == "vertices"].set_index("bin_low")["count"]
    assert vertices[9.5] == 2  # the two 10-vertex shapes share one integer bin
    assert "# seed: 4" in (tmp_path / "sum.csv").read_text()


def test_statistics_refuses_a_table_without_the_columns(tmp_path):
    (tmp_path / "bad.csv").write_text("a,b\n1,2\n")
    with pytest.raises(SystemExit, match="missing columns"):
        shape_statistics.main([str(tmp_path / "bad.csv"), "--summary", "x", "--histograms", "y"])


def test_library_figure_is_written_with_provenance(tmp_path):
    synthetic_table(tmp_path / "shapes.csv")
    png, pdf = tmp_path / "lib.png", tmp_path / "lib.pdf"
    shape_library_figure.main([str(tmp_path / "shapes.csv"), "--dpi", "60", "--output", str(png), "--output", str(pdf)])
    assert json.loads(Image.open(png).text["Description"])["seed"] == "4"
    assert pdf.read_bytes().startswith(b"%PDF")


def test_gallery_renders_a_generated_library(polyshear, tmp_path):
    polyshear("shapes", "--count", 5, "--seed", 2, "-o", tmp_path / "s.h5")
    png, pdf = tmp_path / "fig02.png", tmp_path / "fig02.pdf"
    fig02_gallery.main([str(tmp_path / "s.h5"), "--count", "4", "--dpi", "60", "--output", str(png),
                        "--output", str(pdf)])
    image = Image.open(png)
    assert image.size[0] > 100 and json.loads(image.text["Description"])["seed"] == "2"
    assert pdf.read_bytes().startswith(b"%PDF")
    assert not list(tmp_path.glob(".*tmp*")), "temporary files left behind"


def test_gallery_outlines_facets_not_triangles():
    # a unit cube's 12 triangles: 18 edges, of which the 6 face diagonals lie inside a facet
    corners = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float)
    faces = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                      [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]])
    edges = fig02_gallery.facet_edges(corners, faces)
    assert len(edges) == 12
    assert all(np.count_nonzero(corners[a] != corners[b]) == 1 for a, b in edges)


def test_gallery_refuses_a_file_of_another_kind(tmp_path):
    (tmp_path / "x.h5").write_bytes(b"not hdf5")
    with pytest.raises(SystemExit, match="x.h5"):
        fig02_gallery.main([str(tmp_path / "x.h5"), "--output", str(tmp_path / "f.png")])


def synthetic_shear(path, q_over_p):
    import h5py
    import numpy as np

    epsq = np.linspace(0, 0.4, 50)
    with h5py.File(path, "w") as handle:
        handle.attrs["polyshear_kind"] = np.bytes_("shear")
        series = handle.create_group("series")
        series["epsq"] = epsq
        series["epsp"] = 0.1 * epsq
        series["p"] = np.full_like(epsq, 1e4)
        series["q"] = q_over_p * 1e4 * np.ones_like(epsq)
        series["z"] = np.full_like(epsq, 4.0)


def test_series_figures_plot_each_sample(tmp_path):
    import series_figures

    synthetic_shear(tmp_path / "s1.h5", 0.46)
    synthetic_shear(tmp_path / "s2.h5", 0.23)
    table = series_figures.read_series(tmp_path / "s1.h5")
    assert table["q_over_p"][10] == pytest.approx(0.46)
    for figure in ("fig04", "fig05", "fig07"):
        png = tmp_path / f"{figure}.png"
        series_figures.main(["--sample", "S1", str(tmp_path / "s1.h5"), "--sample", "S2", str(tmp_path / "s2.h5"),
                             "--figure", figure, "--dpi", "50", "--output", str(png)])
        assert Image.open(png).size[0] > 100


def test_series_figures_refuse_a_packing_file(tmp_path, polyshear):
    import series_figures

    polyshear("deposit", "-n", "20", "-o", tmp_path / "d.h5")
    with pytest.raises(SystemExit, match="expected a 'shear' file"):
        series_figures.main(["--sample", "S2", str(tmp_path / "d.h5"), "--figure", "fig04",
                             "--output", str(tmp_path / "f.png")])


def test_anisotropy_figures_from_a_snapshot_table(tmp_path):
    import anisotropy_figures

    table = pd.DataFrame({"epsq": [0.1, 0.2], "q_over_p": [0.3, 0.28], "a": [0.1, 0.12], "a_l": [0.01, 0.02],
                          "a_n": [0.4, 0.35], "a_t": [0.1, 0.09], "prediction": [0.24, 0.232]})
    (tmp_path / "s2.csv").write_text(HEADER + table.to_csv(index=False))
    for figure in ("fig12", "fig13"):
        png = tmp_path / f"{figure}.png"
        anisotropy_figures.main(["--sample", "S2", str(tmp_path / "s2.csv"), "--figure", figure, "--dpi", "50",
                                 "--output", str(png)])
        assert Image.open(png).size[0] > 100
    (tmp_path / "bad.csv").write_text("epsq,a\n0,1\n")
    with pytest.raises(SystemExit, match="missing columns"):
        anisotropy_figures.main(["--sample", "S2", str(tmp_path / "bad.csv"), "--figure", "fig12",
                                 "--output", str(png)])


def reproduction_csv(path):
    path.write_text("# program: workflow/scripts/reproduction_table.py\n"
                    "# S1 series: x.csv (polyshear 0.1.0 (git 0123456789abcdef, physics 2))\n"
                    "quantity,sample,paper,ours,deviation,note,spread,replicas\n"
                    "q/p at the critical state,S1,0.46,0.462,0.002,short test; small sample,,1\n"
                    "q/p at the critical state,S2,0.23,0.25,0.02,small sample,0.01,3\n"
                    "z,S1,5.5,3.9,-1.6,short test; small sample; our shapes,,1\n"
                    "\"k in phi = k psi + phi0 (slope, whole test)\",S2,1,0.6,-0.4,small sample,,1\n"
                    "eps_q where a'_s turns negative,S1,0.2,,,a'_s does not turn negative,,1\n")


def trends_csv(path):
    path.write_text("# program: workflow/scripts/trends_table.py\ntrend,paper,test,ours,verdict,scatter,note\n"
                    "polyhedra are stronger,\"§3, Fig. 4\",q/p(S1) > q/p(S2),ratio 2,holds,"
                    "margin +0.23 against scatter 0.05,\n"
                    "a claim of no section,the abstract,x,y,not resolved,margin +0.3 against scatter 0.5,\n")


def test_report_puts_the_paper_beside_ours_in_its_sections(tmp_path):
    import report

    synthetic_table(tmp_path / "shapes.csv")
    reproduction_csv(tmp_path / "reproduction.csv")
    trends_csv(tmp_path / "trends.csv")
    (tmp_path / "benchmarks" / "S1").mkdir(parents=True)
    (tmp_path / "benchmarks" / "S1" / "shear.tsv").write_text("s\th:m:s\n123.4\t0:02:03\n")
    png = tmp_path / "fig04.png"
    Image.new("RGB", (20, 10), "white").save(png)
    output = tmp_path / "report.html"
    arguments = ["--study", "t", "--figure", str(png), "--reproduction", str(tmp_path / "reproduction.csv"),
                 "--trends", str(tmp_path / "trends.csv"), "--table", "Shapes", str(tmp_path / "shapes.csv"),
                 "--benchmarks", str(tmp_path / "benchmarks"), "--config", '{"physics": {"friction": 0.5}}',
                 "--output", str(output)]
    report.main(arguments)
    page = output.read_text()
    # at a glance: provenance, wall time, the shared caveat once, the summary figure first
    assert "0123456 (physics 2)" in page and "shear 123" in page and '"friction": 0.5' in html.unescape(page)
    assert page.count("small sample") == 1 and page.index('id="summary"') < page.index("<table")
    # rows coloured: within the paper's last digit; within 15 %; off; the paper's "1" is no licence for 0.6
    assert '<tr class="agrees"><td>q/p at the critical state</td><td>S1' in page
    assert '<tr class="close"><td>q/p at the critical state</td><td>S2' in page and "0.25 ± 0.01" in page
    assert '<tr class="off"><td>k in phi' in page and '<tr class="none"><td>eps_q' in page
    # the trend under its section, the figure there with its caption, the rest after
    section3 = page[page.index('id="sec3"'):page.index('id="sec4"')]
    assert "polyhedra are stronger" in section3 and "q/p against the shear strain" in section3
    assert "margin +0.23 against scatter 0.05" in section3
    assert "a claim of no section" in page[page.index('id="other-trends"'):]
    assert "<h3>Shapes</h3>" in page and "sphericity" in page
    with pytest.raises(SystemExit, match="absent.png"):
        report.main(arguments[:2] + ["--figure", str(tmp_path / "absent.png")] + arguments[4:])
    with pytest.raises(SystemExit, match="--config is not JSON"):
        report.main(arguments[:-4] + ["--config", "{", "--output", str(output)])


def test_paper_precision_is_its_last_digit_within_five_percent():
    import report

    assert report.paper_precision(0.46) == pytest.approx(0.005)
    assert report.paper_precision(34.0) == pytest.approx(0.5)
    assert report.paper_precision(1.0) == pytest.approx(0.05)
    assert report.verdict(0.46, 0.4649) == "agrees" and report.verdict(0.46, 0.47) == "close"
    assert report.verdict(0.46, 0.6) == "off" and report.verdict(float("nan"), 0.2) == "none"


def test_series_figures_draw_replicas_as_mean_and_spread(tmp_path):
    import series_figures

    tables = [{"epsq": np.linspace(0, top, 60), "z": None} for top in (0.3, 0.4)]
    tables[0]["z"] = 4.0 + tables[0]["epsq"]
    tables[1]["z"] = 5.0 + tables[1]["epsq"]
    epsq, mean, spread = series_figures.replica_statistics(tables, "z")
    # the common range is the shorter replica's; mean and s.d. of two curves 1 apart
    assert epsq[0] == 0 and epsq[-1] == pytest.approx(0.3)
    assert np.allclose(mean, 4.5 + epsq) and np.allclose(spread, np.sqrt(0.5))
    one_epsq, one_mean, none = series_figures.replica_statistics(tables[:1], "z")
    assert none is None and np.array_equal(one_mean, tables[0]["z"])
    groups = series_figures.group_replicas({"S1": 1, "S2": 2, "S1-r2": 3, "S1-r3": 4})
    assert groups == {"S1": [1, 3, 4], "S2": [2]}
    for name, q_over_p in (("S1", 0.46), ("S1-r2", 0.5), ("S2", 0.23)):
        synthetic_shear(tmp_path / f"{name}.h5", q_over_p)
    png = tmp_path / "fig04.png"
    series_figures.main(["--sample", "S1", str(tmp_path / "S1.h5"), "--sample", "S1-r2", str(tmp_path / "S1-r2.h5"),
                         "--sample", "S2", str(tmp_path / "S2.h5"), "--figure", "fig04", "--dpi", "50",
                         "--output", str(png)])
    assert Image.open(png).size[0] > 100


def test_a_killed_writers_temporary_is_removed_by_the_next_write(tmp_path):
    from outputs import write_text
    (tmp_path / ".t.csv.tmp-99999.csv").write_text("half a table")
    (tmp_path / ".other.csv.tmp-99999.csv").write_text("another output's")
    write_text(tmp_path / "t.csv", "a\n1\n")
    assert sorted(path.name for path in tmp_path.iterdir()) == [".other.csv.tmp-99999.csv", "t.csv"]


FIGURE_SCRIPTS = ["anisotropy_figures", "class_figures", "fig01_contact_types", "fig02_gallery", "fig03_packing",
                  "fig06_stress_dilatancy", "fig08_connectivity", "fig11_polar", "fig14_force_map", "fig15_force_pdf",
                  "fig19_class_force_map", "fig20_class_pdf", "pareto_figure", "series_figures",
                  "shape_library_figure"]


def test_the_shared_figure_options_default_and_repeat():
    import argparse
    from outputs import add_figure_arguments
    parser = add_figure_arguments(argparse.ArgumentParser())
    args = parser.parse_args(["--output", "a.png", "--output", "a.pdf"])
    assert args.dpi == 200 and args.output == ["a.png", "a.pdf"]
    assert parser.parse_args(["--dpi", "72", "--output", "a.png"]).dpi == 72
    with pytest.raises(SystemExit):
        parser.parse_args(["--dpi", "72"])  # --output is required


@pytest.mark.parametrize("script", FIGURE_SCRIPTS)
def test_every_figure_script_takes_the_shared_options(script, capsys):
    import importlib
    with pytest.raises(SystemExit) as stop:
        importlib.import_module(script).main(["--help"])
    assert stop.value.code == 0
    shown = " ".join(capsys.readouterr().out.split())
    assert "--dpi DPI resolution of raster (.png) outputs in dots per inch (default 200)" in shown
    assert "--output OUTPUT figure file (.png or .pdf); repeatable" in shown
