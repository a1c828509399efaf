"""Frequent subtree mining: the C++ miner against a brute-force enumerator, Zaki's format, mine-trees."""
from __future__ import annotations

import json
import random

import pytest

from knowbot.errors import KnowbotError
from knowbot.tasks import Forest, TaskTree, mine
from knowbot.tasks.forests import treegen_forest
from knowbot.tasks.trees import induced_occurrences, preorder_code

ZAKI = "0 0 7 1 2 -1 3 4 -1 -1\n1 1 11 2 1 2 -1 4 -1 -1 2 -1 3 -1\n2 2 15 1 3 2 -1 -1 5 1 2 -1 3 4 -1 -1 -1 -1\n"


# ---- brute force ------------------------------------------------------------------------------------------
def random_tree(rng: random.Random, n: int, labels: int) -> tuple[list[int], list[int]]:
    """A random ordered tree in preorder: each node hangs from a node on the current rightmost path."""
    parents = [-1]
    for v in range(1, n):
        path = [v - 1]
        while parents[path[-1]] != -1:
            path.append(parents[path[-1]])
        parents.append(rng.choice(path))
    return [rng.randrange(labels) for _ in range(n)], parents


def is_ancestor(parents: list[int], a: int, v: int) -> bool:
    v = parents[v]
    while v != -1:
        if v == a:
            return True
        v = parents[v]
    return False


def subset_pattern(labels: list[int], parents: list[int], subset: list[int]) -> tuple[int, ...]:
    """The ordered pattern a node subset (in preorder) forms: each node under its nearest ancestor in it."""
    sub_parents = []
    for k, v in enumerate(subset):
        anc = [j for j in range(k) if is_ancestor(parents, subset[j], v)]
        sub_parents.append(max(anc) if anc else -1)
    return tuple(preorder_code([labels[v] for v in subset], sub_parents))


def brute_force(trees: list[tuple[list[int], list[int]]], support: int, induced: bool) -> dict[tuple, int]:
    """Every ordered subtree of every tree by enumerating node subsets with one root (all ancestors of the
    subset's root being outside it) - parents inside it when induced; support = trees containing it."""
    count: dict[tuple, int] = {}
    for labels, parents in trees:
        found = set()
        n = len(labels)
        for mask in range(1, 1 << n):
            sub = [v for v in range(n) if mask >> v & 1]
            if not all(is_ancestor(parents, sub[0], v) for v in sub[1:]):
                continue
            if induced and not all(parents[v] in sub for v in sub[1:]):
                continue
            found.add(subset_pattern(labels, parents, sub))
        for p in found:
            count[p] = count.get(p, 0) + 1
    return {p: c for p, c in count.items() if c >= support}


def forest_of(trees: list[tuple[list[int], list[int]]]) -> Forest:
    return Forest.from_codes([preorder_code(l, p) for l, p in trees])


@pytest.mark.parametrize("induced", [False, True])
@pytest.mark.parametrize("seed", range(6))
def test_miner_equals_brute_force_on_random_forests(induced: bool, seed: int) -> None:
    rng = random.Random(seed)
    for _ in range(25):
        trees = [random_tree(rng, rng.randint(1, 8), rng.randint(1, 4)) for _ in range(rng.randint(1, 6))]
        support = rng.randint(1, 3)
        got = {p.code: p.support for p in mine(forest_of(trees), support, induced=induced).patterns}
        assert got == brute_force(trees, support, induced)


def test_embedded_contains_induced_and_differs_on_known_forest() -> None:
    f = Forest.parse(ZAKI)
    emb = {p.code: p.support for p in mine(f, 2).patterns}
    ind = {p.code: p.support for p in mine(f, 2, induced=True).patterns}
    assert set(ind) < set(emb)
    assert emb[(1, 4)] == 3 and (1, 4) not in ind  # 4 is below 1 in every tree, its child in one
    assert ind[(1, 2, -1, 3, 4)] == 2


def test_trees_and_embeddings_match_direct_matching() -> None:
    rng = random.Random(7)
    trees = [random_tree(rng, rng.randint(2, 7), 3) for _ in range(6)]
    f = forest_of(trees)
    starts = f.starts
    res = mine(f, 2, induced=True, trees=True, embeddings=True)
    task_trees = [TaskTree(tuple(map(str, l)), tuple(p)) for l, p in trees]
    for p in res.patterns:
        pat = TaskTree.from_code([str(x) if x >= 0 else -1 for x in p.code])
        expect = [(t, o) for t, tt in enumerate(task_trees) for o in induced_occurrences(pat, tt)]
        got = []
        for row in p.embeddings:
            t = int(starts.searchsorted(row[0], side="right") - 1)
            got.append((t, tuple(int(x) - int(starts[t]) for x in row)))
        assert sorted(got) == sorted(expect)
        assert p.trees == tuple(sorted({t for t, _ in expect}))


def test_options_limit_the_search() -> None:
    f = Forest.parse(ZAKI)
    assert all(p.size <= 2 for p in mine(f, 1, max_size=2).patterns)
    r = mine(f, 1, max_patterns=5)
    assert r.truncated and len(r.patterns) == 5
    assert not mine(f, 1).truncated
    with pytest.raises(KnowbotError):
        mine(f, 0)


def test_zaki_format_round_trip_and_errors(tmp_path) -> None:
    p = tmp_path / "f.txt"
    p.write_text(ZAKI)
    f = Forest.read(p)
    assert f.trees == 3 and f.ids == [0, 1, 2] and f.code(0) == [1, 2, -1, 3, 4]
    out = f.write(tmp_path / "g.txt")
    assert Forest.read(out).code(2) == f.code(2)
    for text, line in [("0 0 3 1 2\n", "line 1"), ("0 0 2 1 2\n\n1 1 3 1 -1 -1\n", "line 3"),
                       ("0 0 2 1 x\n", "line 1"), ("0 0 1 -1\n", "line 1"), ("7\n", "line 1")]:
        bad = tmp_path / "bad.txt"
        bad.write_text(text)
        with pytest.raises(KnowbotError) as e:
            Forest.read(bad)
        assert e.value.field == line and e.value.path == str(bad)
    with pytest.raises(KnowbotError, match="cannot read"):
        Forest.read(tmp_path / "missing.txt")


def test_synthetic_forest_is_treegen_like() -> None:
    f = treegen_forest(2000, seed=0)
    assert f.trees == 2000
    assert 5 < f.nodes / f.trees < 9
    res = mine(f, 20)
    assert len(res.patterns) > 100 and max(p.size for p in res.patterns) >= 3


def test_mine_trees_cli(tmp_path, run_cli) -> None:
    p = tmp_path / "f.txt"
    p.write_text(ZAKI)
    rc, out, _ = run_cli("mine-trees", p, "--support", "3")
    assert rc == 0
    lines = out.split("\n")
    assert "1 2 -1 4 - 3" in lines and "1 4 - 3" in lines and "5 - 1" not in lines
    rc, out, _ = run_cli("mine-trees", p, "--support", "2", "--induced", "--json")
    doc = json.loads(out)
    assert rc == 0 and doc["trees"] == 3 and doc["induced"] is True
    pats = {d["pattern"]: d["support"] for d in doc["patterns"]}
    assert pats["1 2 -1 3 4"] == 2 and "1 4" not in pats
    assert doc["count"] == len(doc["patterns"])
    bad = tmp_path / "bad.txt"
    bad.write_text("0 0 5 1 2\n")
    rc, _, err = run_cli("mine-trees", bad, "--support", "1")
    assert rc == 2 and "line 1" in err
    rc, _, err = run_cli("mine-trees", p, "--support", "0")
    assert rc == 2 and "support" in err
