"""Results: what a run computed, its views and figures, and how it is written to disk safely."""
