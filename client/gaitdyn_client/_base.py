"""Transport, retries and error mapping shared by the sync and async clients."""

from __future__ import annotations

import email.utils
import random
import time
from typing import Any

import httpx

from ._constants import INITIAL_RETRY_DELAY_S, MAX_RETRY_DELAY_S, RETRY_STATUSES
from ._exceptions import APIConnectionError, APITimeoutError, status_error

__all__ = ["retry_delay", "should_retry", "raise_for_status", "headers"]


def retry_delay(attempt: int, response: httpx.Response | None) -> float:
    """Capped exponential backoff with jitter; a server's ``Retry-After`` (seconds or HTTP date) wins, capped too."""
    if response is not None:
        ra = response.headers.get("retry-after")
        if ra:
            try:
                return min(max(float(ra), 0.0), MAX_RETRY_DELAY_S)
            except ValueError:
                try:
                    when = email.utils.parsedate_to_datetime(ra).timestamp()
                    return min(max(when - time.time(), 0.0), MAX_RETRY_DELAY_S)
                except (TypeError, ValueError):
                    pass
    base = min(INITIAL_RETRY_DELAY_S * 2 ** attempt, MAX_RETRY_DELAY_S)
    return base * (1 - 0.25 * random.random())


def should_retry(response: httpx.Response) -> bool:
    return response.status_code in RETRY_STATUSES


def raise_for_status(response: httpx.Response) -> None:
    if response.status_code >= 400:
        raise status_error(response)


def headers(api_key: str | None, accept: str = "application/json") -> dict[str, str]:
    h = {"accept": accept, "user-agent": "gaitdyn-client/0.1.0"}
    if api_key:
        h["x-api-key"] = api_key
    return h


def connection_error(exc: Exception, request: httpx.Request | None) -> APIConnectionError:
    if isinstance(exc, httpx.TimeoutException):
        return APITimeoutError(request=request)
    return APIConnectionError(f"could not reach the gaitdyn service: {exc}", request=request)


def parse(cls: Any, data: Any) -> Any:
    return cls.model_validate(data)
