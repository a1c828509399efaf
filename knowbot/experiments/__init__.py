"""Experiments that regenerate the thesis's tables, our figures next to the thesis's."""
from __future__ import annotations

REGISTRY: dict = {}
