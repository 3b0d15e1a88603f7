"""The project's exception hierarchy: every error a caller can handle is a :class:`PgtError`."""


class PgtError(Exception):
    """Base class of all pushgraspthrow errors."""


class ScenarioError(PgtError, ValueError):
    """A scenario (file or object) is malformed; the message names the field and what is valid."""


class ConfigError(PgtError, ValueError):
    """A configuration value is invalid."""


class SimulationError(PgtError, RuntimeError):
    """The physics diverged (NaN/inf state, bodies through the table or out of the world)."""


class ActionError(PgtError, ValueError):
    """A primitive or env action is invalid (NaN, wrong shape, out of range)."""
