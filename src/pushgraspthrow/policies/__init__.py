"""The policies: push (``push``: sac, ddpg, random, heuristic), throw (``throw``: sac, ddpg, kernel,
ballistic) and the shipped trained weights beside them (SB3 zip files, each with its provenance JSON;
loaded by :mod:`pushgraspthrow.weights`)."""
