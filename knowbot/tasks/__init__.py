"""Task library (thesis §4.2): Instruction Graphs, their generalisation by frequent subtree mining
(GeneralizeTasks, Algorithm 1) and autocompletion while teaching (Autocomplete, Algorithm 2)."""
from __future__ import annotations
