"""knowbot: a robot knowledge layer that learns from people.

The map layer is ready: :mod:`knowbot.maps` turns a metric map (ROS map_server YAML + image) and a
guided tour's tags into a Semantic Grid Map and a Topological Graph (thesis §3.3.2).
"""
from __future__ import annotations

from knowbot.errors import KnowbotError

__version__ = "0.1.0"
__all__ = ["KnowbotError", "__version__"]
