"""RFC 9457 problem details: one schema, one handler per error family, never a stack trace."""

from __future__ import annotations

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from pydantic import BaseModel, ConfigDict, Field
from starlette.exceptions import HTTPException as StarletteHTTPException

from ..errors import GaitdynError, InvalidBody

__all__ = ["Problem", "install_problem_handlers", "PROBLEM_MEDIA_TYPE"]

PROBLEM_MEDIA_TYPE = "application/problem+json"


class Problem(BaseModel):
    """RFC 9457 problem details, with the failing field, the reason and the accepted range where known."""

    model_config = ConfigDict(extra="allow")
    type: str = Field("about:blank", description="problem type URI")
    title: str = Field(description="short summary of the problem type")
    status: int = Field(description="HTTP status code")
    detail: str = Field("", description="human-readable explanation of this occurrence")
    field: str | None = Field(None, description="path of the failing input field, dotted")
    reason: str | None = Field(None, description="why the value was refused")
    allowed: str | None = Field(None, description="accepted values or range")


def _problem(status: int, title: str, detail: str, **extra) -> JSONResponse:
    body = {"type": "about:blank", "title": title, "status": status, "detail": detail}
    body.update({k: v for k, v in extra.items() if v is not None})
    return JSONResponse(body, status_code=status, media_type=PROBLEM_MEDIA_TYPE)


def install_problem_handlers(app: FastAPI) -> None:
    @app.exception_handler(InvalidBody)
    async def _invalid_body(_: Request, exc: InvalidBody) -> JSONResponse:
        field = "subject" if exc.segment == "subject" else f"subject.segments.{exc.segment}"
        if exc.segment.startswith("added_masses["):
            field = f"subject.{exc.segment}"
        return _problem(422, "Invalid body parameter", str(exc), field=f"{field}.{exc.field}", reason=exc.reason,
                        allowed=exc.allowed or None)

    @app.exception_handler(GaitdynError)
    async def _gaitdyn(_: Request, exc: GaitdynError) -> JSONResponse:
        d = exc.to_dict()
        return _problem(422, "Invalid input", str(exc), field=d.get("element") or d.get("argument"),
                        reason=d.get("reason"))

    @app.exception_handler(RequestValidationError)
    async def _validation(_: Request, exc: RequestValidationError) -> JSONResponse:
        errs = exc.errors()
        first = errs[0] if errs else {}
        loc = ".".join(str(p) for p in first.get("loc", ()) if p not in ("body", "query", "path"))
        ctx = first.get("ctx") or {}
        allowed = ", ".join(f"{k} {v}" for k, v in ctx.items() if k in ("ge", "gt", "le", "lt", "expected")) or None
        return _problem(422, "Request validation failed", first.get("msg", "invalid request"), field=loc or None,
                        reason=first.get("type"), allowed=allowed,
                        errors=[{"field": ".".join(str(p) for p in e.get("loc", ())), "reason": e.get("msg")}
                                for e in errs[:20]])

    @app.exception_handler(StarletteHTTPException)
    async def _http(_: Request, exc: StarletteHTTPException) -> JSONResponse:
        resp = _problem(exc.status_code, str(exc.detail), str(exc.detail))
        for k, v in (exc.headers or {}).items():
            resp.headers[k] = v
        return resp

    @app.exception_handler(Exception)
    async def _unexpected(_: Request, exc: Exception) -> JSONResponse:   # last resort: no stack trace leaks
        return _problem(500, "Internal error", "the server could not complete the computation")
