"""An example of a team's own fsae_mbs plug-ins: one module per plug-in, each registered
by an entry point in this package's ``pyproject.toml``."""
