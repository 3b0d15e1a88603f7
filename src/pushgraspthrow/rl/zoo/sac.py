"""rl-zoo hyperparameters for SAC (``--conf-file pushgraspthrow.rl.zoo.sac``)."""

from pushgraspthrow.rl.zoo import hyperparams_for

hyperparams = hyperparams_for("sac")
