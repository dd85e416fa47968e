"""Scenes: the validated description of one run, read from TOML, JSON or YAML, and the run itself."""
