"""Speed-limit envelopes: known answers, and the stop envelope against the full backward pass."""

from __future__ import annotations

import numpy as np
import pytest

from planner.profiles import backward_envelope, envelope_with_stop


def test_envelope_before_a_stop_is_the_braking_curve() -> None:
    s = np.arange(0.0, 100.5, 0.5)
    limit = np.full(s.size, 10.0)
    envelope = envelope_with_stop(backward_envelope(s, limit, 1.0), s, 50.0, 1.0)
    # v^2 = 2 b (50 - s), capped by the limit, and 0 from the stop on.
    expected = np.where(s >= 50.0, 0.0, np.minimum(10.0, np.sqrt(2.0 * np.maximum(50.0 - s, 0))))
    np.testing.assert_allclose(envelope, expected, atol=1e-12)


@pytest.mark.parametrize("seed", range(20))
def test_stop_envelope_equals_the_backward_pass_with_the_stop(seed: int) -> None:
    rng = np.random.default_rng(seed)
    s = np.cumsum(rng.uniform(0.1, 1.0, 400)) + rng.uniform(-50.0, 50.0)
    limit = rng.uniform(0.0, 20.0, s.size)
    limit[rng.random(s.size) < 0.1] = np.inf  # no limit there
    limit[rng.random(s.size) < 0.02] = 0.0  # a goal or a stop of the road's own
    decel = float(rng.uniform(0.5, 3.0))
    jerk = None if seed % 3 == 0 else float(rng.uniform(0.5, 2.0))
    stop = float(rng.uniform(s[0] - 5.0, s[-1] + 5.0))
    if seed == 1:
        stop = float(s[123])  # exactly on a sample
    own = backward_envelope(s, limit, decel, jerk)
    with_stop = backward_envelope(s, np.where(s >= stop, 0.0, limit), decel, jerk)
    np.testing.assert_array_equal(envelope_with_stop(own, s, stop, decel, jerk), with_stop)
