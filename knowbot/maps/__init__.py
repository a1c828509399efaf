"""Metric maps in, Semantic Grid Map and Topological Graph out (thesis §3.3.2).

Example::

    from knowbot.maps import MetricMap, build_semantic_map
    from knowbot.world import World

    m = MetricMap.load("office.yaml")
    sgm = build_semantic_map(m, World.load("office_world.yaml"))
    sgm.save("out/")            # semantic_map.json, areas.png, world.pl, semantic_map.png
"""
from __future__ import annotations

from knowbot.maps.metric import MetricMap
from knowbot.maps.semantic import (Area, Cell, DoorInfo, MapParams, PlacedObject, SemanticGridMap,
                                   build_semantic_map)
from knowbot.maps.topology import Edge, Node, Route, TopologicalGraph

__all__ = ["Area", "Cell", "DoorInfo", "Edge", "MapParams", "MetricMap", "Node", "PlacedObject", "Route",
           "SemanticGridMap", "TopologicalGraph", "build_semantic_map"]
