"""Evaluation protocols of the paper's tasks."""
