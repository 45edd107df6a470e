"""The FastAPI application factory. Models are built once in the lifespan; endpoints are ``def`` (CPU-bound)."""

from __future__ import annotations

from contextlib import asynccontextmanager

from fastapi import FastAPI

from .. import __version__
from . import health, models_router
from .problems import install_problem_handlers

__all__ = ["create_app"]


@asynccontextmanager
async def _lifespan(app: FastAPI):
    from ..body import MODEL_NAMES
    from ..dynamics import load_model
    for name in MODEL_NAMES:          # build and cache the reference models before the first request
        load_model(name)
    health.check_dynamics()
    yield


def create_app() -> FastAPI:
    app = FastAPI(
        title="gaitdyn",
        version=__version__,
        summary="Rigid-body dynamics of gait models for clinical biomechanics and orthosis design",
        description="Sagittal plane: x forward, y up, z out of the page. SI units; field names carry their unit. "
                    "Segment angles from vertical, counter-clockwise positive. Errors are RFC 9457 problem+json.",
        lifespan=_lifespan,
    )
    install_problem_handlers(app)
    app.include_router(health.router)
    app.include_router(models_router.router)
    return app
