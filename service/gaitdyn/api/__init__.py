"""HTTP service (FastAPI). The only package of gaitdyn that imports fastapi. ``gaitdyn.api:app`` is the ASGI app."""

from .app import create_app

app = create_app()

__all__ = ["app", "create_app"]
