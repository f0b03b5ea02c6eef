"""read, extract, validate, project, render: the arrays and counts against `tviv` (a separate
path through the same library: its own option parsing, streaming and writers)."""
import numpy as np
import pytest

import tviv


def test_series_describes_the_grid(ramp):
    assert ramp.grid_kind == "regular"
    assert ramp.cell_kind == "hexahedron"
    assert len(ramp) == ramp.step_count == 2
    nx, ny, nz = ramp.dims
    assert nx * ny * nz == ramp.node_count
    v = ramp.values(0)
    assert v.dtype == np.float64 and v.shape == (ramp.node_count,)
    assert ramp.times.shape == (2,)
    with pytest.raises(IndexError):
        ramp.values(2)


def test_values_adopt_the_loaded_vector(ramp):
    v = ramp.values(1)
    # Not a copy: NumPy does not own the data; a capsule holding the C++ vector is the base.
    assert not v.flags.owndata
    assert type(v.base).__name__ == "PyCapsule"


@pytest.mark.parametrize("name,alpha,beta,args", [
    ("ramp", 8, 12, {}),
    ("linear", 1, 2, {"dims": (6, 5, 4), "steps": 3}),
])
def test_counts_equal_the_command(cli_json, tmp_path, name, alpha, beta, args):
    volume = tviv.extract(tviv.synthetic(name, **args), alpha, beta)
    flags = ["--data", name, "--alpha", str(alpha), "--beta", str(beta),
             "-o", str(tmp_path / "x.tv4"), "--no-validate"]
    if "dims" in args:
        flags += ["--synth-dims", *map(str, args["dims"]), "--synth-steps", str(args["steps"])]
    report = cli_json("extract", *flags)
    assert volume.simplex_count == report["stats"]["simplices"] > 0
    assert volume.vertex_count == report["stats"]["vertices"]
    assert volume.points.shape == (report["stats"]["vertices"], 4)
    assert volume.simplices.shape == (report["stats"]["simplices"], 5)
    assert volume.points.dtype == np.float64 and volume.simplices.dtype == np.uint32
    assert volume.simplices.max() < volume.vertex_count


def test_volume_arrays_share_the_meshes_storage(ramp_volume):
    a, b = ramp_volume.points, ramp_volume.points
    assert np.shares_memory(a, b)  # two views of one C++ vector, not two copies
    assert a.base is ramp_volume and not a.flags.owndata and not a.flags.writeable
    assert ramp_volume.simplices.base is ramp_volume


def test_a_view_keeps_its_volume_alive(ramp):
    volume = tviv.extract(ramp, 8, 12)
    points = volume.points
    expected = float(np.asarray(points).sum())
    del volume
    import gc
    gc.collect()
    assert float(points.sum()) == expected  # the base reference kept the mesh


def test_validate_reports_what_the_command_reports(ramp, ramp_volume, cli_json):
    report = tviv.validate(ramp_volume, ramp, 8, 12)
    assert report["command"] == "validate"
    assert report["validation"]["passed"] is True
    command = cli_json("validate", "--data", "ramp", "--alpha", "8", "--beta", "12")
    # The same volume, checked whole here and streamed there: the same facet and sign counts.
    assert report["validation"]["facets"] == command["validation"]["facets"]
    for key in ("positive", "inverted", "zero", "zero_forced"):
        assert report["validation"]["simplex_volumes"][key] == \
            command["validation"]["simplex_volumes"][key]
    ours = {c["name"] for c in report["validation"]["checks"]}
    theirs = {c["name"] for c in command["validation"]["checks"]}
    assert ours <= theirs and len(ours) >= 4


def test_project_counts_equal_the_command(ramp, ramp_volume, cli_json, tmp_path):
    tets = tviv.project(ramp_volume, ramp)
    report = cli_json("project", "--data", "ramp", "--alpha", "8", "--beta", "12",
                      "-o", str(tmp_path / "p.vtu"))
    assert len(tets) == report["tets_out"] > 0
    assert tets.tets.shape == (report["tets_out"], 4)
    n = tets.points.shape[0]
    assert tets.points.shape == (n, 3) and tets.t.shape == (n,) and tets.dt.shape == (n,)
    assert tets.t.base is tets and np.all(tets.dt >= 0)
    assert np.all(tets.tet_source < ramp_volume.simplex_count)


def test_project_gives_the_papers_class_numbers_and_f(ramp, ramp_volume):
    tets = tviv.project(ramp_volume, ramp)
    code_to_paper = np.array([0, 1, 2, 3, 3, 4, 5])  # ProjectionClass codes -> the paper's numbers
    assert np.array_equal(tets.paper_class, code_to_paper[tets.tet_class])
    assert np.array_equal(tets.subclass != 0, tets.paper_class == 3)
    assert np.array_equal(tets.subclass[tets.tet_class == 4], np.full(np.sum(tets.tet_class == 4), 2))
    assert tets.f.shape == tets.t.shape and tets.f.base is tets
    assert np.all((tets.f >= 8) & (tets.f <= 12))  # inside [alpha, beta] of ramp_volume


def test_render_series_and_tets(ramp, ramp_volume, tmp_path):
    image = tviv.render(ramp, 8, 12, width=48, height=32)
    assert image.shape == (32, 48, 4) and image.dtype == np.float32
    assert image[..., 3].max() > 0.1  # something is drawn
    assert np.all((image >= 0) & (image <= 1))
    from_tets = tviv.render(tviv.project(ramp_volume, ramp), width=48, height=32)
    assert from_tets.shape == image.shape and from_tets[..., 3].max() > 0.1
    png = tmp_path / "ramp.png"
    tviv.write_png(str(png), image)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_tutorial_runs(tmp_path):
    import os
    import pathlib
    import subprocess
    import sys
    tutorial = pathlib.Path(__file__).resolve().parents[2] / "examples" / "python_tutorial.py"
    p = subprocess.run([sys.executable, str(tutorial), str(tmp_path)], capture_output=True,
                       text=True, env=dict(os.environ))
    assert p.returncode == 0, p.stderr
    assert "validation passed: True" in p.stdout
    assert (tmp_path / "blobs_20_40.png").read_bytes()[:4] == b"\x89PNG"


def test_table_equals_the_commands(cli, tmp_path):
    import json
    xit = tmp_path / "py.xit"
    ours = tviv.table("cube", 3, interval=True, output=str(xit))
    code, out, err = cli("table", "generate", "--cell", "cube", "--dim", "3", "--interval",
                         "--json", "-o", str(tmp_path / "cli.xit"))
    assert code == 0, err
    theirs = json.loads(out)
    for key in ("cases", "entries", "simplices", "checksum", "type"):
        assert ours[key] == theirs[key], key
    assert int(ours["simplex_counts"].sum()) == ours["simplices"]
    assert xit.read_bytes() == (tmp_path / "cli.xit").read_bytes()


def test_numpy_arrays_in(ramp):
    nx, ny, nz = ramp.dims
    lo, hi = (np.array(b) for b in ramp.bounds)
    spacing = (hi - lo) / (np.array([nx, ny, nz]) - 1)
    values = np.stack([ramp.values(k).reshape(nz, ny, nx) for k in range(len(ramp))])
    series = tviv.from_numpy(values, times=ramp.times, origin=lo, spacing=spacing)
    assert series.dims == ramp.dims and np.array_equal(series.times, ramp.times)
    assert np.array_equal(series.values(1), ramp.values(1))
    ours, theirs = tviv.extract(series, 8, 12), tviv.extract(ramp, 8, 12)
    assert ours.simplex_count == theirs.simplex_count
    assert np.array_equal(ours.simplices, theirs.simplices)


def test_numpy_nan_is_refused_naming_the_step():
    values = np.zeros((2, 3, 3, 3))
    values[1, 2, 1, 0] = np.nan
    series = tviv.from_numpy(values, name="field")
    with pytest.raises(tviv.InputError, match="field"):
        tviv.extract(series, -1, 1)
    with pytest.raises(tviv.InputError, match="shape"):
        tviv.from_numpy(np.zeros((3, 3, 3)))


def test_render_of_a_series_is_the_commands_image(cli, tmp_path):
    # tviv.render runs `tviv render`'s scene runner: framing on the volume, the paper's colours,
    # the image rule's tau. The command parses its own options and writes its own PNG.
    series = tviv.synthetic("blobs", dims=(12, 12, 12), steps=4)
    image = tviv.render(series, 20, 40, width=40, height=30)
    ours = tmp_path / "python.png"
    tviv.write_png(str(ours), image)
    theirs = tmp_path / "command.png"
    code, _, err = cli("render", "--data", "blobs", "--synth-dims", "12,12,12", "--synth-steps",
                       "4", "--interval", "20,40", "--size", "40,30", "-o", str(theirs), "--quiet")
    assert code == 0, err
    assert ours.read_bytes() == theirs.read_bytes()
