"""The record of the run: the summary of results, the resolved configuration."""

from __future__ import annotations

from ..io import (
    write_text,
)


def config_used(resolved: dict, out: str) -> None:
    """The resolved configuration as run, key-sorted YAML."""
    import yaml

    write_text(yaml.safe_dump(dict(resolved), sort_keys=True), out)
