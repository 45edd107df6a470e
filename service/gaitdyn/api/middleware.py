"""Pure-ASGI middleware: request ids, body-size limit (413, with or without Content-Length), optional API key
(constant-time comparison, never logged), Prometheus counters and structured JSON access logs (ids, paths,
status, duration and body size only — never bodies)."""

from __future__ import annotations

import hmac
import json
import logging
import time
import uuid

from prometheus_client import CollectorRegistry, Counter, Histogram

from .problems import PROBLEM_MEDIA_TYPE

__all__ = ["GaitdynMiddleware", "REGISTRY"]

REGISTRY = CollectorRegistry()
REQUESTS = Counter("gaitdyn_requests_total", "HTTP requests", ["method", "route", "status"], registry=REGISTRY)
LATENCY = Histogram("gaitdyn_request_duration_seconds", "request duration", ["route"], registry=REGISTRY,
                    buckets=(0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10))
log = logging.getLogger("gaitdyn.access")


def _problem(status: int, title: str, detail: str, request_id: str, **extra) -> tuple[dict, bytes]:
    body = {"type": "about:blank", "title": title, "status": status, "detail": detail, **extra}
    headers = [(b"content-type", PROBLEM_MEDIA_TYPE.encode()), (b"x-request-id", request_id.encode())]
    return headers, json.dumps(body).encode()


class GaitdynMiddleware:
    def __init__(self, app, *, max_body_bytes: int, api_key: str | None):
        self.app = app
        self.max_body = max_body_bytes
        self.api_key = api_key.encode() if api_key else None

    async def __call__(self, scope, receive, send):
        if scope["type"] != "http":
            return await self.app(scope, receive, send)
        headers = {k.decode("latin-1").lower(): v.decode("latin-1") for k, v in scope.get("headers", [])}
        rid = headers.get("x-request-id", "")[:64] or uuid.uuid4().hex
        path = scope.get("path", "")
        route = path if not path.startswith("/v1/models/") else "/v1/models/{model}"
        t0 = time.perf_counter()
        status_box = {"status": 500}

        async def send_wrapped(message):
            if message["type"] == "http.response.start":
                status_box["status"] = message["status"]
                message.setdefault("headers", [])
                message["headers"] = list(message["headers"]) + [(b"x-request-id", rid.encode())]
            await send(message)

        async def reply(status, title, detail, **extra):
            hdrs, body = _problem(status, title, detail, rid, **extra)
            status_box["status"] = status
            await send({"type": "http.response.start", "status": status, "headers": hdrs})
            await send({"type": "http.response.body", "body": body})

        try:
            if self.api_key is not None and path.startswith("/v1"):
                given = headers.get("x-api-key", "").encode()
                if not hmac.compare_digest(given, self.api_key):
                    return await reply(401, "Unauthorized", "a valid X-API-Key header is required",
                                       field="X-API-Key")
            ctype = headers.get("content-type", "")
            if scope.get("method") == "POST" and path.startswith("/v1") and ctype and \
                    not ctype.split(";")[0].strip().lower().endswith(("/json", "+json")):
                return await reply(415, "Unsupported media type", f"send JSON (got {ctype.split(';')[0]!r})",
                                   field="Content-Type", allowed="application/json")
            length = headers.get("content-length")
            if length is not None and length.isdigit() and int(length) > self.max_body:
                return await reply(413, "Request body too large", f"the body exceeds {self.max_body} bytes",
                                   allowed=f"at most {self.max_body} bytes")
            app_receive = receive
            if length is None and scope.get("method") in ("POST", "PUT", "PATCH"):
                # no Content-Length (chunked): read up to the limit before the app sees anything, then replay
                chunks, n, more = [], 0, True
                while more:
                    message = await receive()
                    if message["type"] != "http.request":
                        break
                    chunks.append(message.get("body", b""))
                    n += len(chunks[-1])
                    more = message.get("more_body", False)
                    if n > self.max_body:
                        return await reply(413, "Request body too large", f"the body exceeds {self.max_body} bytes",
                                           allowed=f"at most {self.max_body} bytes")
                replay = [{"type": "http.request", "body": b"".join(chunks), "more_body": False}]

                async def app_receive():
                    return replay.pop() if replay else await receive()
            await self.app(scope, app_receive, send_wrapped)
        finally:
            dt = time.perf_counter() - t0
            REQUESTS.labels(scope.get("method", ""), route, str(status_box["status"])).inc()
            LATENCY.labels(route).observe(dt)
            log.info(json.dumps({"request_id": rid, "method": scope.get("method"), "path": path,
                                 "status": status_box["status"], "duration_ms": round(dt * 1e3, 2),
                                 "body_bytes": int(headers.get("content-length", "0") or 0)
                                 if (headers.get("content-length", "0") or "0").isdigit() else None}))
