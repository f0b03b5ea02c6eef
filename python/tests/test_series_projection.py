"""project_series (the command's streamed projection in one call), from_mesh (curvilinear and
tetrahedral series from arrays) and the class histogram: the functions the ParaView plugin uses."""
import numpy as np
import pytest

import tviv


def test_project_series_counts_equal_the_command(cli_json, tmp_path):
    series = tviv.synthetic("linear", dims=(6, 5, 4), steps=3)
    tets = tviv.project_series(series, 1, 2)
    report = cli_json("project", "--data", "linear", "--synth-dims", "6", "5", "4", "--synth-steps", "3",
                      "--alpha", "1", "--beta", "2", "-o", str(tmp_path / "p.vtu"), "--no-validate")
    assert len(tets) == report["tets_out"] > 0
    assert tets.simplex_count == report["simplices_in"]
    assert tets.class_histogram == report["class_histogram"]
    # The whole-volume projection has the same tetrahedra and classes, numbered otherwise.
    whole = tviv.project(tviv.extract(series, 1, 2), series)
    assert len(whole) == len(tets) and whole.class_histogram == tets.class_histogram
    assert np.array_equal(np.bincount(whole.tet_class, minlength=7),
                          np.bincount(tets.tet_class, minlength=7))


def test_project_series_refuses_what_the_command_refuses(ramp):
    with pytest.raises(tviv.InputError, match="alpha .* must not exceed beta"):
        tviv.project_series(ramp, 12, 8)
    with pytest.raises(tviv.InputError, match="--kernel"):
        tviv.project_series(ramp, 8, 12, kernel="fast")
    with pytest.raises(tviv.InputError, match="--direction"):
        tviv.project_series(ramp, 8, 12, direction=(0, 0, 0, 0))


def lattice(nx, ny, nz):
    """The nodes of an nx x ny x nz lattice of unit spacing, x fastest, as (N, 3)."""
    z, y, x = np.meshgrid(np.arange(nz), np.arange(ny), np.arange(nx), indexing="ij")
    return np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1).astype(np.float64)


def test_a_curvilinear_lattice_projects_as_the_regular_grid():
    points = lattice(5, 4, 3)
    values = np.stack([points[:, 0] + 0.3 * points[:, 1], points[:, 0] + 0.3 * points[:, 1] + 1.5])
    regular = tviv.from_numpy(values.reshape(2, 3, 4, 5))
    curvilinear = tviv.from_mesh(points, values, dims=(5, 4, 3))
    assert curvilinear.grid_kind == "curvilinear" and curvilinear.dims == (5, 4, 3)
    a, b = tviv.project_series(regular, 1.2, 2.7), tviv.project_series(curvilinear, 1.2, 2.7)
    assert len(a) == len(b) > 0 and a.class_histogram == b.class_histogram
    assert np.array_equal(a.t, b.t) and np.array_equal(a.dt, b.dt)


# A tetrahedral series from arrays is projected in the ParaView plugin's test (tet-box, against
# `tviv project`): its tet x time prism table takes about a second to build, too long here.


@pytest.mark.parametrize("kwargs,message", [
    ({"points": np.zeros((4, 2)), "values": np.zeros((2, 4)), "tets": [[0, 1, 2, 3]]}, "points"),
    ({"points": np.zeros((4, 3)), "values": np.zeros((2, 5)), "tets": [[0, 1, 2, 3]]}, "values"),
    ({"points": np.zeros((4, 3)), "values": np.zeros((2, 4))}, "dims .* or tets"),
    ({"points": np.zeros((4, 3)), "values": np.zeros((2, 4)), "tets": [[0, 1, 2, 7]]}, ""),
    ({"points": np.zeros((4, 3)), "values": np.zeros((2, 4)), "dims": (2, 2, 2)}, ""),
])
def test_from_mesh_refuses_inconsistent_arrays(kwargs, message):
    with pytest.raises(tviv.InputError, match=message):
        tviv.from_mesh(**kwargs)
