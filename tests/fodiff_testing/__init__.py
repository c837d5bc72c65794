"""Helpers shared by fodiff's tests (importable: pyproject puts tests/ on the path)."""
