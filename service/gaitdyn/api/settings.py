"""Service settings (environment prefix ``GAITDYN_``), read once through :func:`get_settings`."""

from __future__ import annotations

from functools import lru_cache

from pydantic import Field
from pydantic_settings import BaseSettings, SettingsConfigDict

__all__ = ["Settings", "get_settings"]


class Settings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="GAITDYN_", extra="ignore")

    host: str = Field("127.0.0.1", description="address `gaitdyn serve` binds to")
    port: int = Field(8000, ge=1, le=65535, description="port `gaitdyn serve` listens on")
    workers: int = Field(1, ge=1, le=64, description="uvicorn worker processes")
    log_level: str = Field("info", description="uvicorn log level")


@lru_cache(maxsize=1)
def get_settings() -> Settings:
    return Settings()
