"""The one exception type knowbot raises for bad input and failed operations."""
from __future__ import annotations


class KnowbotError(Exception):
    """A problem the user can fix: the message names the input, the field and what is wrong.

    Args:
        problem: what is wrong, and what to do about it.
        path: the file involved, if any.
        field: the entry or key inside that file, if any.

    The string form is ``path: field: problem`` with the parts that are known.
    """

    def __init__(self, problem: str, *, path: str | None = None, field: str | None = None) -> None:
        self.problem = problem
        self.path = None if path is None else str(path)
        self.field = field
        super().__init__(": ".join(p for p in (self.path, field, problem) if p))
