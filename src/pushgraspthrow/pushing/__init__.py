"""Pushes and what they are planned on: the push (``push``), the robot's view and a push's futility
(``view``), and the hand-written singulation rule (``singulation``: the ``heuristic`` baseline and the
base push of PushGrasp-v0's residual action)."""
