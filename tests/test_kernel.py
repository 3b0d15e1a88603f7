"""The throwing kernel: shipped file, file format, fitting a demonstration, kinesthetic teaching."""

from __future__ import annotations

import json

import numpy as np
import pytest

from pushgraspthrow.errors import ConfigError
from pushgraspthrow.sim.trajectory import JointPath
from pushgraspthrow.throwing.kernel import ThrowKernel, fit_kernel
from pushgraspthrow.throwing.teach import teach_headless


def test_shipped_kernel_is_feasible_and_documented() -> None:
    k = ThrowKernel.load()
    assert k.feasible and 0 <= k.t_r < k.tau
    assert k.source.startswith("pgt teach --headless")
    assert len(k.recording["t"]) == len(k.recording["q"]) > 50


def test_round_trip_and_bad_files(tmp_path) -> None:
    k = ThrowKernel(-3.0, -1.2, 1.3, 0.6, source="test")
    k.save(tmp_path / "k.json")
    assert ThrowKernel.load(tmp_path / "k.json").params().tolist() == [-3.0, -1.2, 1.3, 0.6]
    (tmp_path / "bad.json").write_text(json.dumps({"format": "pushgraspthrow-throw-kernel", "j_i": -3.0}))
    with pytest.raises(ConfigError, match="missing field 'j_f'"):
        ThrowKernel.load(tmp_path / "bad.json")
    (tmp_path / "junk.json").write_text("not json")
    with pytest.raises(ConfigError, match="not valid JSON"):
        ThrowKernel.load(tmp_path / "junk.json")
    with pytest.raises(ConfigError, match="t_r"):
        ThrowKernel(-3.0, -1.2, 1.0, 1.5)


def test_fit_recovers_a_known_swing() -> None:
    q0 = np.array([0.0, -2.8, 0.0, 0.0, 1.57, 0.0])
    q1 = q0.copy()
    q1[1] = -1.3
    swing = JointPath(np.stack([q0, q1]), 1.2)
    times = np.arange(0.0, 1.8, 0.01)
    q = np.array([swing.sample(t - 0.3)[0] for t in times])  # still for 0.3 s, then the swing
    k = fit_kernel(times, q, release_time=0.3 + 0.55)
    assert k.j_i == pytest.approx(-2.8, abs=0.01) and k.j_f == pytest.approx(-1.3, abs=0.01)
    assert k.tau == pytest.approx(1.2, abs=0.1) and k.t_r == pytest.approx(0.55, abs=0.06)
    with pytest.raises(ConfigError, match="never moved"):
        fit_kernel(times, np.tile(q0, (len(times), 1)), 0.5)


def test_headless_teaching_reproduces_the_shipped_kernel() -> None:
    taught, shipped = teach_headless(), ThrowKernel.load()
    np.testing.assert_allclose(taught.params(), shipped.params(), atol=1e-9)


def test_interactive_teaching_without_a_display_is_a_clear_error(monkeypatch) -> None:
    import os

    from pushgraspthrow.errors import PgtError
    from pushgraspthrow.throwing.teach import teach_interactive

    if os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"):
        pytest.skip("a display exists here: the viewer would open")
    with pytest.raises(PgtError, match="needs a display"):
        teach_interactive()
