"""Scenes and results: a validated description of one run, the run itself, and what it computed."""
