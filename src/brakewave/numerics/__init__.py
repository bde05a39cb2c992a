"""Integrators that know nothing of trains."""
