"""The Topological Graph: static locations (doors, passages, room entrances) and variable locations
(one per area), with the navigation behaviour on every edge (thesis §3.2.2)."""
from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

from knowbot import _core
from knowbot.errors import KnowbotError

NODE_KINDS = ("area", "door", "passage", "entrance")
BEHAVIOURS = ("navigate", "cross_door", "cross_passage")


@dataclass
class Node:
    """A location. kind: 'area' (variable location), 'door', 'passage' or 'entrance' (static)."""
    id: int
    name: str
    kind: str
    x: float
    y: float
    cell: int
    areas: list[int] = field(default_factory=list)
    door: str | None = None


@dataclass
class Edge:
    """A connection and the behaviour that traverses it; length in metres."""
    a: int
    b: int
    behaviour: str
    length: float


@dataclass
class Route:
    """A shortest path: the node ids, the behaviours between them and the length in metres."""
    nodes: list[int]
    behaviours: list[str]
    length: float


@dataclass
class TopologicalGraph:
    """Nodes and edges; ``area_node[area_id]`` is the variable location of an area."""
    nodes: list[Node] = field(default_factory=list)
    edges: list[Edge] = field(default_factory=list)
    area_node: dict[int, int] = field(default_factory=dict)

    def node(self, name_or_id: str | int) -> Node:
        """The node with this id or name. \\raises KnowbotError when there is none."""
        for n in self.nodes:
            if n.id == name_or_id or n.name == name_or_id:
                return n
        raise KnowbotError(f"no node {name_or_id!r} in the topological graph")

    def shortest_path(self, source: str | int, target: str | int) -> Route | None:
        """Shortest route between two nodes (ids or names); None when they are not connected."""
        a, b = self.node(source).id, self.node(target).id
        edges = np.array([[e.a, e.b, e.length] for e in self.edges], dtype=float).reshape(-1, 3)
        path, length = _core.gridmap.shortest_path(len(self.nodes), edges, a, b)
        if not path:
            return None
        beh = {(e.a, e.b): e.behaviour for e in self.edges} | {(e.b, e.a): e.behaviour for e in self.edges}
        return Route(list(path), [beh[(u, v)] for u, v in zip(path, path[1:])], float(length))

    def to_dict(self) -> dict:
        return {"nodes": [asdict(n) for n in self.nodes], "edges": [asdict(e) for e in self.edges],
                "area_node": {str(k): v for k, v in self.area_node.items()}}

    @classmethod
    def from_dict(cls, d: dict) -> TopologicalGraph:
        return cls(nodes=[Node(**n) for n in d["nodes"]], edges=[Edge(**e) for e in d["edges"]],
                   area_node={int(k): int(v) for k, v in d["area_node"].items()})
