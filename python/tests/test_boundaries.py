"""tviv.boundaries and tviv.slice on a whole volume against `tviv extract --boundaries --slice`,
which finds the same pieces pair by pair in a stream (its own path: PairBoundaryExtractor), and
against facts of the pieces themselves (iso pieces at f = alpha / beta, the start volume at t1)."""
import numpy as np
import pytest

import tviv

SERIES = ("linear", 1.0, 2.5, (6, 5, 4), 2)


def tet_volumes(points, tets):
    a, b, c, d = (points[tets[:, i]] for i in range(4))
    return np.abs(np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a)) / 6


@pytest.fixture(scope="module")
def volume():
    name, alpha, beta, dims, steps = SERIES
    return tviv.extract(tviv.synthetic(name, dims=dims, steps=steps), alpha, beta)


@pytest.fixture(scope="module")
def command(cli_json, tmp_path_factory):
    name, alpha, beta, dims, steps = SERIES
    out = tmp_path_factory.mktemp("boundaries") / "x.tv4"
    return cli_json("extract", "--data", name, "--synth-dims", *map(str, dims), "--synth-steps",
                    str(steps), "--alpha", str(alpha), "--beta", str(beta), "--boundaries",
                    "--slice", "0.25", "-o", str(out), "--no-validate")


def test_boundary_counts_equal_the_streamed_command(volume, command):
    b = tviv.boundaries(volume)
    counts = command["boundaries"]
    assert len(b["iso_alpha"]["tets"]) == counts["iso_alpha_tets"] > 0
    assert len(b["iso_beta"]["tets"]) == counts["iso_beta_tets"] > 0
    assert len(b["volume_start"]["tets"]) == counts["volume_t1_tets"] > 0
    assert len(b["volume_end"]["tets"]) == counts["volume_t2_tets"] > 0
    assert len(b["surface_alpha_start"]["triangles"]) == counts["surface_alpha_t1_triangles"]
    assert len(b["surface_beta_end"]["triangles"]) == counts["surface_beta_t2_triangles"]
    for key in ("boundary_facets", "grid_facets", "unclassified_facets"):
        assert b[key] == counts[key], key
    assert b["unclassified_facets"] == 0


def test_pieces_lie_where_they_should(volume):
    b = tviv.boundaries(volume)
    # Crossing vertices are interpolated to the isovalue itself, so f equals it exactly there.
    assert np.all(b["iso_alpha"]["f"] == volume.alpha)
    assert np.all(b["iso_beta"]["f"] == volume.beta)
    assert b["iso_alpha"]["points"].shape[1] == 4
    assert np.array_equal(b["iso_alpha"]["t"], b["iso_alpha"]["points"][:, 3])
    t = volume.points[:, 3]
    assert np.all(b["volume_start"]["t"] == t.min()) and np.all(b["volume_end"]["t"] == t.max())
    f = b["volume_start"]["f"]
    assert np.all((f >= volume.alpha) & (f <= volume.beta))
    # Arrays take over the C++ vectors: a capsule is the base, nothing is copied.
    assert type(b["iso_beta"]["tets"].base).__name__ == "PyCapsule"


def test_slice_equals_the_command_and_the_start_volume(volume, command):
    s = tviv.slice(volume, 0.25)
    expected = command["slices"][0]
    assert len(s["tets"]) == expected["tets"] > 0
    assert np.all(s["t"] == 0.25)
    # Volumes summed over some thousand tetrahedra of size ~1 agree to a few hundred ulps.
    assert tet_volumes(s["points"], s["tets"]).sum() == pytest.approx(expected["volume"], rel=1e-12)
    # The slice at the first time is the start volume (same region; tets may differ at ties).
    b = tviv.boundaries(volume)
    t1 = float(volume.points[:, 3].min())
    start = tviv.slice(volume, t1)
    assert tet_volumes(start["points"], start["tets"]).sum() == pytest.approx(
        tet_volumes(b["volume_start"]["points"], b["volume_start"]["tets"]).sum(), rel=1e-12)


def test_slice_outside_the_times_is_refused(volume):
    with pytest.raises(tviv.InputError, match="slice"):
        tviv.slice(volume, 100.0)
