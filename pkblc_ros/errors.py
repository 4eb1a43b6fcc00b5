"""One error family for the whole package; each subclasses the matching built-in."""
from __future__ import annotations


class PkblcError(Exception):
    """Base of every error this package raises on purpose."""


class ConfigError(PkblcError, ValueError):
    """A parameter, config key or name is invalid; the message names field, value and rule."""


class ShapeError(PkblcError, ValueError):
    """An array argument has the wrong shape or dtype."""


class BagError(PkblcError):
    """A bag cannot be read, or lacks what the tool needs."""
