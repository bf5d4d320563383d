"""A 2D top-down rigid-body sandbox for FTC mecanum robots."""

__version__ = "0.1.0"
