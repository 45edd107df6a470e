"""orthosis endpoints."""
