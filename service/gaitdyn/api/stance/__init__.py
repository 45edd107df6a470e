"""stance endpoints."""
