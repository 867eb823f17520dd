"""The package version: one place, read by the package metadata and every result."""

__version__ = "0.1.0"
