"""The plugin host: the pluggy manager, the registries of each kind, and provenance."""
