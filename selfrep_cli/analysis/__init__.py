"""Metrics, tables and figures from what a run measured."""
