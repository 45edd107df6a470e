"""grf endpoints."""
