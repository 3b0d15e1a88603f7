"""What results were measured with (provenance.environment)."""

from __future__ import annotations

import importlib.metadata

from pushgraspthrow.provenance import PACKAGES, environment


def test_the_environment_names_every_package_version_the_python_and_the_cpu() -> None:
    env = environment()
    assert set(PACKAGES) <= set(env) and {"python", "cpu", "cores"} <= set(env)
    assert env["mujoco"] == importlib.metadata.version("mujoco")
    assert isinstance(env["cpu"], str) and env["cpu"] and env["cores"] >= 1
