"""Lazy package exports (PEP 562): a public name is imported from its home on first use.

``solver`` and ``solver.numbers`` keep their import cheap this way: ``import
solver.numbers.ranges`` loads neither sympy nor Z3.  A package declares where each public
name lives and binds the two hooks this module builds::

    __getattr__, __dir__ = lazy_exports(__name__, _HOME, __all__)
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable, Mapping, Sequence
from typing import Any


def lazy_exports(
    package: str, homes: Mapping[str, str], public: Sequence[str]
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """The module-level ``__getattr__`` and ``__dir__`` of ``package``.

    ``homes`` maps each public name to the module that defines it.  A loaded name is
    cached in the package's namespace, so the hook runs once per name.
    """

    def __getattr__(name: str) -> Any:
        home = homes.get(name)
        if home is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(home), name)
        setattr(sys.modules[package], name, value)
        return value

    def __dir__() -> list[str]:
        return sorted({*vars(sys.modules[package]), *public})

    return __getattr__, __dir__
