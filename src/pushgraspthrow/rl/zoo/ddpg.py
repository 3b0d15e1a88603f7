"""rl-zoo hyperparameters for DDPG (``--conf-file pushgraspthrow.rl.zoo.ddpg``)."""

from pushgraspthrow.rl.zoo import hyperparams_for

hyperparams = hyperparams_for("ddpg")
