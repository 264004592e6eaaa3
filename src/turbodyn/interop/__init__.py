"""Bridges to other tools (optional dependencies, imported only when called)."""
