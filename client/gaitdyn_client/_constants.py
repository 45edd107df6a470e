"""Defaults in one place."""

import httpx

DEFAULT_BASE_URL = "http://127.0.0.1:8000"
DEFAULT_TIMEOUT = httpx.Timeout(120.0, connect=5.0)      # finite: a computation has a server-side budget too
DEFAULT_MAX_RETRIES = 2
INITIAL_RETRY_DELAY_S = 0.5
MAX_RETRY_DELAY_S = 8.0
RETRY_STATUSES = frozenset({408, 429, 500, 502, 503, 504})
SERVER_BATCH_LIMIT = 50
