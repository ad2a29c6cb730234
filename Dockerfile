# syntax=docker/dockerfile:1
# Sayso CPU image: one image for all four services (`sayso serve edge|perception|reasoner|dispatcher`)
# and for the all-in-one `sayso up` (the default command).
#
#   docker build -t sayso .
#   docker run --rm -p 127.0.0.1:8080:8080 sayso            # sayso up, embedded zenoh
#
# torch comes from the PyTorch CPU wheel index: plain `pip install torch` on Linux pulls the CUDA build
# (about 5 GB more). GPU and Jetson variants: docker/Dockerfile.cuda, docker/Dockerfile.jetson
# (docs/deployment.md). Building needs internet (PyPI, download.pytorch.org); running does not, once
# the model cache holds the weights.
FROM python:3.11-slim

ARG TORCH_VERSION=2.13.0
ARG TORCH_INDEX_URL=https://download.pytorch.org/whl/cpu
# Bake the configured models into the image, for sites without internet (README: "Models on an offline
# machine"): `sayso models pull` puts SAYSO_CAPTIONER (and SAYSO_CAM_MODEL when it is a hub id; the default
# EfficientNet-Lite0 is inside its wheel) in /opt/sayso/models, where SAYSO_MODELS_DIR finds them at run time.
#   docker build --build-arg PULL_MODELS=1 .
#   docker build --build-arg PULL_MODELS=1 --build-arg SAYSO_CAPTIONER=Salesforce/blip-image-captioning-large .
#     (then run with the same SAYSO_CAPTIONER)
ARG PULL_MODELS=""
ARG SAYSO_CAPTIONER=Salesforce/blip-image-captioning-base
ARG SAYSO_CAM_MODEL=""
# Older form, still honoured: space-separated Hugging Face ids put into the HF cache (the model-cache volume).
ARG PRELOAD_MODELS=""

ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1 \
    HF_HOME=/cache/huggingface \
    SAYSO_MODELS_DIR=/opt/sayso/models \
    SAYSO_HOST=0.0.0.0 \
    SAYSO_PORT=8080 \
    SAYSO_DB_PATH=/data/sayso.db

# espeak-ng: the nearby speech channel (SAYSO_TTS=espeak-ng). opencv-python-headless needs no system
# libraries beyond what python:3.11-slim has (checked with ldd).
RUN apt-get update \
    && apt-get install -y --no-install-recommends espeak-ng \
    && rm -rf /var/lib/apt/lists/*

RUN pip install --index-url "${TORCH_INDEX_URL}" "torch==${TORCH_VERSION}"

WORKDIR /app
# Dependencies first, from pyproject alone, so editing the code does not reinstall them.
COPY pyproject.toml README.md ./
RUN mkdir -p shared services \
    && touch shared/__init__.py services/__init__.py \
    && pip install ".[ml,semantic,ros2,cam]" \
    && pip uninstall -y sayso \
    && python -c "import torch; assert torch.__version__.startswith('${TORCH_VERSION}'), torch.__version__"

COPY shared ./shared
COPY services ./services
RUN pip install --no-deps . && rm -rf build *.egg-info

# Downloads at build time only; the running container never needs the hub for them.
RUN mkdir -p /opt/sayso/models \
    && if [ -n "${PULL_MODELS}" ]; then \
      SAYSO_CAPTIONER="${SAYSO_CAPTIONER}" SAYSO_CAM_MODEL="${SAYSO_CAM_MODEL}" sayso models pull --dir /opt/sayso/models; \
    fi

COPY docker/healthcheck.py /usr/local/bin/sayso-healthcheck

# Non-root. The named volumes (/data: SQLite, /cache/huggingface: model weights) start empty and take
# this ownership from the image.
# chmod: COPY keeps the context's mode, and a checkout may have lost the executable bit.
RUN chmod 0755 /usr/local/bin/sayso-healthcheck \
    && useradd --system --uid 10001 --create-home --home-dir /home/sayso sayso \
    && mkdir -p /data /cache/huggingface \
    && chown -R sayso:sayso /data /cache
USER sayso

RUN if [ -n "${PRELOAD_MODELS}" ]; then \
      python -c "import sys; from huggingface_hub import snapshot_download; [snapshot_download(m) for m in sys.argv[1:]]" ${PRELOAD_MODELS}; \
    fi

VOLUME ["/data", "/cache/huggingface"]
EXPOSE 8080 8001 8002 8003 8004

HEALTHCHECK --interval=15s --timeout=5s --start-period=60s --retries=4 CMD ["sayso-healthcheck", "/readyz"]

ENTRYPOINT ["sayso"]
CMD ["up", "--host", "0.0.0.0", "--port", "8080"]
