"""The whole tests' verdicts (bench/solver_whole_tests.py compare) on synthetic packings
whose bias and scatter are known."""
import importlib.util
import math
import pathlib

import numpy as np
import pytest

SCRIPT = pathlib.Path(__file__).resolve().parents[2] / "bench" / "solver_whole_tests.py"


@pytest.fixture(scope="module")
def whole_tests():
    spec = importlib.util.spec_from_file_location("solver_whole_tests", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_a_constant_shift_is_a_bias_however_small_against_the_scatter(whole_tests):
    old = [3.58, 3.60, 3.55, 3.62]
    verdict = whole_tests.compare(old, [v - 0.004 + 1e-4 * k for k, v in enumerate(old)])
    assert verdict["difference"] == pytest.approx(-0.004 + 1.5e-4)
    assert verdict["inside"]  # 0.004 against a scatter of 0.03
    assert verdict["bias"]  # the paired differences hardly vary


def test_differences_of_both_signs_resolve_no_bias_even_outside_the_scatter(whole_tests):
    old = [3.580, 3.582, 3.576]
    new = [3.600, 3.560, 3.590]
    verdict = whole_tests.compare(old, new)
    assert not verdict["inside"]  # mean +0.004 against a scatter of 0.003
    assert not verdict["bias"]
    # Student's quantile for 2 degrees of freedom, 4.303, times the standard error
    assert verdict["interval"] == pytest.approx(4.303 * verdict["standard_error"], rel=1e-3)


def test_the_test_rejects_a_true_null_about_one_time_in_twenty(whole_tests):
    generator = np.random.default_rng(7)
    trials = 4000
    rejected = 0
    for _ in range(trials):
        old = generator.normal(0.24, 0.005, size=6)
        new = old + generator.normal(0, 0.004, size=6)  # no bias, paired noise
        rejected += whole_tests.compare(list(old), list(new))["bias"]
    share = rejected / trials
    # binomial s.d. at 5 % over 4000 trials: 0.0034
    assert abs(share - 0.05) < 4 * math.sqrt(0.05 * 0.95 / trials)


def test_unpaired_or_single_packings_are_refused(whole_tests):
    with pytest.raises(ValueError):
        whole_tests.compare([1.0, 2.0], [1.0])
    with pytest.raises(ValueError):
        whole_tests.compare([1.0], [1.0])
