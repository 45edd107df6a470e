# gaitdyn service image. Multi-stage: the build stage installs the hashed lock into a venv; the runtime stage
# copies the venv without the parts of the Pinocchio wheel the runtime never loads (C++ headers, CMake and
# pkg-config files, static libraries, docs).
#
#   docker build -f docker/Dockerfile -t gaitdyn .
#   docker run --read-only --tmpfs /tmp -p 8000:8000 gaitdyn
#
# BASE_IMAGE must provide python3 (3.11) with venv, as the official slim image does.
ARG BASE_IMAGE=python:3.11-slim

FROM ${BASE_IMAGE} AS build
ENV PIP_DISABLE_PIP_VERSION_CHECK=1 PIP_NO_CACHE_DIR=1 PYTHONDONTWRITEBYTECODE=1
RUN python3 -m venv /opt/venv
COPY requirements.lock requirements-build.lock /src/
# A CA bundle may be mounted at /run/host-ca.crt for this step only (never baked into the image).
RUN if [ -f /run/host-ca.crt ]; then export PIP_CERT=/run/host-ca.crt; fi; \
    /opt/venv/bin/pip install --require-hashes -r /src/requirements.lock && \
    /opt/venv/bin/pip install --require-hashes -r /src/requirements-build.lock
COPY pyproject.toml README.md /src/
COPY service /src/service
RUN /opt/venv/bin/pip install --no-deps --no-build-isolation /src && \
    /opt/venv/bin/pip uninstall -y setuptools && \
    du -sm /opt/venv > /opt/venv-size-before-mb
RUN P=/opt/venv/lib/python3.11/site-packages/cmeel.prefix; \
    rm -rf "$P/include" "$P/lib/cmake" "$P/lib/pkgconfig" "$P/share/cmake" "$P/share/doc" "$P/share/man" \
           "$P/bin" && \
    find "$P" -name '*.a' -delete && \
    find /opt/venv -name '__pycache__' -prune -exec rm -rf {} + && \
    du -sm /opt/venv > /opt/venv-size-after-mb

FROM ${BASE_IMAGE} AS runtime
# Pinocchio's wheel needs the OpenMP runtime; a minimal base may lack it.
RUN if ! ldconfig -p | grep -q 'libgomp.so.1'; then \
      apt-get update && apt-get install -y --no-install-recommends libgomp1 && rm -rf /var/lib/apt/lists/*; \
    fi && \
    (getent passwd gaitdyn || useradd --uid 10001 --user-group --no-create-home --home-dir /nonexistent \
        --shell /usr/sbin/nologin gaitdyn)
COPY --from=build /opt/venv /opt/venv
COPY --from=build /opt/venv-size-before-mb /opt/venv-size-after-mb /opt/
ENV PATH=/opt/venv/bin:$PATH PYTHONDONTWRITEBYTECODE=1 PYTHONUNBUFFERED=1 \
    GAITDYN_HOST=0.0.0.0 GAITDYN_PORT=8000 GAITDYN_WORKERS=2 GAITDYN_GRACEFUL_SHUTDOWN_S=20
USER 10001:10001
EXPOSE 8000
HEALTHCHECK --interval=30s --timeout=5s --start-period=20s --retries=3 \
    CMD ["python3", "-c", "import sys, urllib.request; sys.exit(0 if urllib.request.urlopen('http://127.0.0.1:8000/healthz', timeout=4).status == 200 else 1)"]
STOPSIGNAL SIGTERM
ENTRYPOINT ["/opt/venv/bin/gaitdyn", "serve"]
