"""The Python module against the CLI on the same seeds (bit-identical points, variances, target
grids) and against closed forms and brute force. Run by CTest (Python.Module) with PYTHONPATH
set to the build's python/ folder and ANISAMP to the CLI."""
import json
import os
import signal
import subprocess

import numpy as np
import pytest

import anisamp

EXE = os.environ["ANISAMP"]


def cli(*args):
    out = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True)
    return out.returncode, out.stdout, out.stderr


@pytest.mark.parametrize("spec,n,d,sets,seed", [("dofnet", 1024, 4, 2, 3), ("padded:pairs=mj", 256, 4, 3, 7),
                                                 ("jitter", 64, 2, 1, 1), ("sobol:randomize=owen", 512, 3, 2, 5)])
def test_sample_equals_the_cli_bit_for_bit(tmp_path, spec, n, d, sets, seed):
    path = tmp_path / "p.npy"
    rc, _, err = cli("sample", spec, "-n", n, "-d", d, "-m", sets, "-s", seed, "-o", path)
    assert rc == 0, err
    from_cli = np.load(path)
    if from_cli.ndim == 2:
        from_cli = from_cli[None]
    mine = anisamp.sample(spec, n, d, sets=sets, seed=seed)
    assert mine.shape == (sets, n, d)
    assert np.array_equal(mine, from_cli)


def test_points_round_trip_through_every_format(tmp_path):
    p = anisamp.sample("random", 100, 3, sets=2, seed=9)
    for ext in ("npy", "txt", "bin"):
        path = str(tmp_path / ("p." + ext))
        anisamp.write_points(path, p)
        back = anisamp.read_points(path)
        # .npy and .bin hold the doubles; .txt prints 17 significant digits, which round-trip.
        assert np.array_equal(back, p), ext
    with pytest.raises(ValueError, match="outside the unit torus"):
        anisamp.write_points(str(tmp_path / "bad.npy"), np.full((4, 2), 1.0))


def test_spectrum_matches_a_brute_force_periodogram():
    # P(nu) = mean over sets of |sum_k exp(-2 pi i nu . x_k)|^2 / N, white noise = 1.
    p = anisamp.sample("random", 50, 2, sets=3, seed=2)
    R = 6
    s = anisamp.spectrum(p, "xy", radius=R, method="direct")
    assert s.shape == (2 * R + 1, 2 * R + 1)
    kRelative = 1e-9
    for a in range(-R, R + 1):
        for b in range(-R, R + 1):
            phase = np.exp(-2j * np.pi * (a * p[:, :, 0] + b * p[:, :, 1]))
            expected = np.mean(np.abs(phase.sum(axis=1)) ** 2) / p.shape[1]
            assert abs(s[a + R, b + R] - expected) <= kRelative * max(1.0, expected), (a, b)
    nufft = anisamp.spectrum(p, "xy", radius=R, method="nufft", eps=1e-9)
    assert np.max(np.abs(nufft - s)) < 1e-6 * np.max(s)
    at = anisamp.spectrum_at(p, [[1, 2], [-3, 0]])
    assert abs(at[0] - s[1 + R, 2 + R]) < 1e-9 * s[1 + R, 2 + R]


def test_radial_and_cone_profiles_of_white_noise_hover_at_one():
    p = anisamp.sample("random", 256, 2, sets=64, seed=4)
    r = anisamp.radial_profile(p, "xy", radius=24)
    outer = r["mean"][(r["radius"] > 4)]
    assert abs(np.mean(outer) - 1.0) < 0.05, np.mean(outer)
    cones = anisamp.cone_profiles(p, "xy", radius=16, cones=8)
    assert len(cones) == 8 and all(0 <= c["angle"] < np.pi for c in cones)


def test_empirical_variance_equals_the_cli():
    integrand = "pixel:s=0.625,tex=gauss,tex.sigma=0.15"
    rc, out, err = cli("variance", "--sampler", "sobol", "-n", 1024, "-d", 4, "--integrand", integrand, "--method",
                       "empirical", "--randomize", "owen", "--trials", 64, "-s", 3, "--json", "-q")
    assert rc == 0, err
    from_cli = json.loads(out)["empirical"]
    mine = anisamp.empirical_variance("sobol:randomize=owen", integrand, 1024, 4, trials=64, seed=3, randomize="none")
    assert mine["variance"] == from_cli["variance"]
    assert mine["ci95"][0] < mine["variance"] < mine["ci95"][1]


def test_exact_variance_of_random_points_is_the_closed_form():
    # Random points: E[P_S] = 1 off DC, so the identity gives sigma_f^2 / N exactly; the disk
    # indicator of radius r has sigma_f^2 = pi r^2 (1 - pi r^2).
    p = anisamp.sample("random", 64, 2, sets=256, seed=1)
    r = 0.3
    v = anisamp.exact_variance(p, "disk:r=0.3")
    expected = np.pi * r * r * (1 - np.pi * r * r) / 64
    # 256 sets: E[P_S] averages 256 periodograms, each off by O(1); the sum over the set's
    # frequencies then moves by a few standard errors at most.
    assert abs(v["variance"] - expected) < 4 * v["standard_error"] + 0.02 * expected, (v, expected)


def test_target_grids_equal_what_the_cli_writes(tmp_path):
    rc, _, err = cli("target", "dof-wedge-joint", "-n", 4096, "-o", tmp_path)
    assert rc == 0, err
    t = anisamp.target("dof-wedge-joint", 4096)
    assert set(t) == {"xy", "uv", "xu", "yv", "xyuv"}
    assert np.array_equal(t["xyuv"]["T"], np.load(tmp_path / "dof-wedge-joint-xyuv-T.npy"))
    assert np.array_equal(t["xyuv"]["W"], np.load(tmp_path / "dof-wedge-joint-xyuv-W.npy"))
    assert t["xu"]["T"].shape == (2 * t["xu"]["radius"] + 1,) * 2


def test_check_decides_what_the_cli_decides(tmp_path):
    for spec, expect in (("jitter", None), ("random", None)):
        p = anisamp.sample(spec, 1024, 2, sets=4, seed=2)
        path = tmp_path / "p.npy"
        anisamp.write_points(str(path), p)
        rc, _, err = cli("check", path, "--target", "blue")
        assert rc in (0, 1), err
        assert anisamp.check(p, "blue")["passes"] == (rc == 0), spec
    assert not anisamp.check(anisamp.sample("random", 1024, 2, sets=4), "blue")["passes"]


def test_optimize_lowers_the_loss_and_reports_progress():
    start = anisamp.sample("random", 128, 2, sets=1, seed=5)
    seen = []
    out = anisamp.optimize(start, "blue", iterations=20, progress=lambda p: seen.append(p["loss"]))
    assert out.shape == start.shape
    assert len(seen) >= 10 and seen[-1] < seen[0]
    assert np.all((out >= 0) & (out < 1))
    assert anisamp.check(out, "blue")["l2"] < anisamp.check(start, "blue")["l2"]


def test_optimize_equals_the_cli_from_a_file_start(tmp_path):
    """optimize() is `anisamp optimize --init FILE` (optimizers/optimize_job.h), bit for bit."""
    start = anisamp.sample("random", 128, 2, sets=2, seed=8)
    anisamp.write_points(str(tmp_path / "start.npy"), start)
    out = tmp_path / "o.npy"
    rc, _, err = cli("optimize", "--target", "blue", "--init", tmp_path / "start.npy", "-m", 2, "--iters", 15,
                     "--no-report", "-q", "-o", out)
    assert rc == 0, err
    mine = anisamp.optimize(start, "blue", iterations=15)
    assert np.array_equal(mine, anisamp.read_points(str(out)))


def test_optimize_stops_on_ctrl_c_with_keyboard_interrupt():
    start = anisamp.sample("random", 128, 2, sets=1, seed=5)
    calls = []

    def interrupt(p):
        calls.append(p)
        if len(calls) == 3:
            signal.raise_signal(signal.SIGINT)  # what Ctrl-C does

    with pytest.raises(KeyboardInterrupt):
        anisamp.optimize(start, "blue", iterations=200, progress=interrupt)
    assert len(calls) < 200


def test_bad_input_is_a_value_error_naming_it():
    with pytest.raises(ValueError, match="nosuch"):
        anisamp.sample("nosuch", 16)
    with pytest.raises(ValueError, match="key"):
        anisamp.sample("jitter:bogus=1", 16)
    with pytest.raises(ValueError):
        anisamp.target("no-such-target")


def test_render_gives_an_image_and_a_variance_map():
    scene = os.path.join(os.path.dirname(__file__), "..", "..", "scenes", "dof-occluder.json")
    r = anisamp.render(scene, "padded:pairs=mj", spp=8, trials=3)
    assert r["mean"].shape == (32, 48) and r["variance"].shape == (32, 48)
    assert np.all(r["variance"] >= 0)


def test_variance_of_a_file_equals_the_cli(tmp_path):
    p = anisamp.sample("jitter", 256, 2, sets=4, seed=8)
    path = tmp_path / "j.npy"
    anisamp.write_points(str(path), p)
    rc, out, err = cli("variance", path, "--integrand", "disk:r=0.3", "--method", "empirical", "--trials", 100,
                       "--json", "-q")
    assert rc == 0, err
    assert anisamp.empirical_variance_of_sets(p, "disk:r=0.3", trials=100)["variance"] == \
        json.loads(out)["empirical"]["variance"]


def test_every_variance_method_equals_the_cli(tmp_path):
    args = ["--integrand", "disk:r=0.3", "--method", "all", "--trials", 50, "-m", 4, "--json", "-q"]
    rc, out, err = cli("variance", "--sampler", "sheared", "--base", "jitter", "--shear", "0.5", "-n", 64, "-d", 2,
                       "--randomize", "base-cp", *args)
    assert rc == 0, err
    mine = anisamp.variance("sheared:base=jitter,shear=0.5", "disk:r=0.3", 64, 2, sets=4, methods="all",
                            randomize="base-cp", trials=50)
    from_cli = json.loads(out)
    assert mine == from_cli
    assert {"exact", "cones", "empirical"} <= set(mine)
    p = anisamp.sample("jitter", 64, 2, sets=4, seed=2)
    path = tmp_path / "j.npy"
    anisamp.write_points(str(path), p)
    rc, out, err = cli("variance", path, *args[:4], "--trials", 50, "--json", "-q")
    assert rc == 0, err
    from_file = json.loads(out)
    mine = anisamp.variance_of_sets(p, "disk:r=0.3", trials=50)
    from_file.pop("source"), mine.pop("source")
    assert mine == from_file
    with pytest.raises(ValueError, match="randomize"):
        anisamp.variance("jitter", "disk:r=0.3", 64, randomize="base-cp")


def test_listings_are_the_clis():
    """samplers(), integrands() and shapes() hold what the CLI lists (one set of declarations)."""
    listed = lambda *args: [line.split()[0] for line in cli(*args)[1].splitlines()[1:] if line.strip()]
    assert [s["name"] for s in anisamp.samplers()] == listed("sample", "--list")
    assert [e["name"] for e in anisamp.integrands()] == listed("variance", "--list-integrands")
    shapes = cli("target", "--list-shapes")[1].splitlines()
    assert [s["type"] for s in anisamp.shapes()] == [line.split()[0].rstrip(":") for line in shapes]
    assert all(("[" + s["keys"] + "]") in line for s, line in zip(anisamp.shapes(), shapes))


def test_design_equals_the_main_jobs_tables(tmp_path):
    """design() is what `anisamp optimize` makes with its defaults (start choice, optimization, snap)."""
    out = tmp_path / "t.npy"
    rc, _, err = cli("optimize", "-n", 256, "-m", 2, "-s", 3, "--iters", 20, "--no-report", "-q", "-o", out)
    assert rc == 0, err
    mine = anisamp.design(256, sets=2, seed=3, iterations=20)
    assert np.array_equal(mine, anisamp.read_points(str(out)))
