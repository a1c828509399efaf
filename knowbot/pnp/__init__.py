"""Petri Net Plans (placeholder, filled below)."""
