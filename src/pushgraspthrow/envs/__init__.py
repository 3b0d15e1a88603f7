"""Gymnasium environments of the paper's tasks (registered as ``pushgraspthrow/...``)."""
