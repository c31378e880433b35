"""The analytic engine: the Beverloo law as a run (engine.py), a reference for the hoppers."""
