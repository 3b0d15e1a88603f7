"""Gradient steps that overlap the env steps (``overlap_updates: true``).

SB3's off-policy loop takes turns: the env subprocesses step while the learner waits, then the
learner updates while they wait. On a machine where both cost about as much (issue #32: two fast
training envs ~82 ms a step, a SAC update of the paper's networks ~110 ms) half of it idles. Here the
gradient steps that the loop asks for after a step are made at the next ``step_async``, once the
actions are on their way to the subprocesses: each update then sees the replay buffer one env step
behind (and the action chosen before it, one update behind), deterministically, as asynchronous
actor-learner loops do.
"""

from __future__ import annotations

from typing import Any

from stable_baselines3 import DDPG, SAC
from stable_baselines3.common.vec_env import VecEnv


class OverlappedUpdates:
    """Mixin for SB3's off-policy algorithms: after :meth:`overlap_with`, :meth:`train` defers its
    gradient steps to the env's next ``step_async``. Without it the algorithm is SB3's own."""

    _deferred: list[tuple[int, int]] | None = None  #: None: SB3's turn-taking

    def overlap_with(self, env: VecEnv) -> None:
        """Make the deferred gradient steps at each ``env.step_async``, after the actions are sent."""
        self._deferred = []
        send = env.step_async

        def send_then_update(actions: Any) -> None:
            send(actions)
            self.flush_updates()

        env.step_async = send_then_update

    def train(self, gradient_steps: int, batch_size: int = 256) -> None:
        if self._deferred is None:
            super().train(gradient_steps=gradient_steps, batch_size=batch_size)  # type: ignore[misc]
        else:
            self._deferred.append((gradient_steps, batch_size))

    def flush_updates(self) -> None:
        """Make the deferred gradient steps now: before anything reads or saves the model."""
        while self._deferred:
            gradient_steps, batch_size = self._deferred.pop(0)
            super().train(gradient_steps=gradient_steps, batch_size=batch_size)  # type: ignore[misc]

    def _excluded_save_params(self) -> list[str]:
        return [*super()._excluded_save_params(), "_deferred"]  # type: ignore[misc]


class OverlappedSAC(OverlappedUpdates, SAC):
    """SB3's SAC, whose updates can overlap the env steps."""


class OverlappedDDPG(OverlappedUpdates, DDPG):
    """SB3's DDPG, whose updates can overlap the env steps."""


def overlapping(model: Any) -> bool:
    """Whether a model's gradient steps overlap its env steps."""
    return isinstance(model, OverlappedUpdates) and model._deferred is not None


def flush_updates(model: Any) -> None:
    """Make a model's deferred gradient steps, if it defers any."""
    if isinstance(model, OverlappedUpdates):
        model.flush_updates()
