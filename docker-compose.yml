# Sayso in docker compose: a zenoh router, the four services (one image, four commands),
# Prometheus with the latency-budget alerts, Grafana with the dashboard, Mailpit as the SMTP catcher.
#
#   docker compose up -d --build        # or docker-compose (v1) up -d --build
#   open http://127.0.0.1:3000          # Grafana (admin / $GRAFANA_ADMIN_PASSWORD, default admin)
#
# docs/deployment.md explains every service, port, volume and variable; docs/operations.md how to
# scale out and secure it. No `version:` and no top-level `name:`: docker-compose v1 (1.27+) reads
# this as the Compose Specification, and docker compose v2 would warn that `version` is obsolete.
# Host ports bind to ${SAYSO_PUBLISH_ADDR:-127.0.0.1}: set it to 0.0.0.0 only with SAYSO_API_TOKEN set.
#
#   docker compose --profile ros2 up -d    # also a ROS 2 robot on this host (docs/ros2.md): the
#                                          # zenoh-bridge-ros2dds and an edge fed by its camera topic

x-sayso-environment: &sayso-environment
  SAYSO_HOST: 0.0.0.0
  SAYSO_ZENOH_MODE: client
  SAYSO_ZENOH_CONNECT: tcp/zenoh:7447
  SAYSO_T_MAX_S: ${SAYSO_T_MAX_S:-20}
  SAYSO_LOG_LEVEL: ${SAYSO_LOG_LEVEL:-INFO}
  # Unset (no value) unless set in the shell or .env: an empty token would mean "no token".
  SAYSO_API_TOKEN:
  SAYSO_ZENOH_CONFIG_FILE:
  HF_HOME: /cache/huggingface
  HF_HUB_OFFLINE: ${HF_HUB_OFFLINE:-0}

x-sayso-service: &sayso-service
  image: sayso:${SAYSO_IMAGE_TAG:-latest}
  build:
    context: .
    dockerfile: Dockerfile
  restart: unless-stopped
  init: true
  depends_on:
    - zenoh
  volumes:
    - model-cache:/cache/huggingface
  healthcheck:
    # /readyz: 200 ready or degraded (e.g. a model still loading), 503 when the service cannot work
    # at all (no zenoh router reachable). The script reads SAYSO_PORT.
    test: ["CMD", "sayso-healthcheck", "/readyz"]
    interval: 15s
    timeout: 5s
    retries: 4
    start_period: 60s

services:
  zenoh:
    # The official router image, pinned to the version of the eclipse-zenoh Python package (1.10.2).
    image: eclipse/zenoh:1.10.2
    restart: unless-stopped
    init: true
    command: ["-c", "/etc/zenoh/router.json5"]
    environment:
      RUST_LOG: ${ZENOH_LOG:-info}
    volumes:
      - ./deploy/zenoh:/etc/zenoh:ro
    ports:
      # Robots (edge processes outside compose) connect here: tcp/<host>:7447.
      - "${SAYSO_PUBLISH_ADDR:-127.0.0.1}:7447:7447/tcp"
    # No healthcheck: the image carries no HTTP client. When the router is gone, each service's /readyz
    # reports "no zenoh router reachable" (its container turns unhealthy) and SaysoHandOffsRetrying fires.

  edge:
    <<: *sayso-service
    command: ["serve", "edge", "--port", "8001"]
    environment:
      <<: *sayso-environment
      SAYSO_PORT: "8001"
      SAYSO_CAM_MODEL: ${SAYSO_CAM_MODEL:-microsoft/resnet-18}
      SAYSO_TTS: ${SAYSO_TTS:-espeak-ng}
      # Robots whose nearby alerts this edge acknowledges; unset: all. Robots that run their own edge
      # (docker/Dockerfile.jetson) must not be served here too (docs/operations.md).
      SAYSO_EDGE_ROBOTS:
    ports:
      - "${SAYSO_PUBLISH_ADDR:-127.0.0.1}:8001:8001"

  perception:
    <<: *sayso-service
    command: ["serve", "perception", "--port", "8002"]
    environment:
      <<: *sayso-environment
      SAYSO_PORT: "8002"
      SAYSO_CAPTIONER: ${SAYSO_CAPTIONER:-Salesforce/blip-image-captioning-base}
      SAYSO_DEVICE: ${SAYSO_DEVICE:-auto}
      # A multimodal model reads the frames (docs/reasoner.md, "A model that sees the frame"): perception
      # then attaches the frame and the salient crop to each scene, and in vlm mode skips BLIP for them.
      SAYSO_LLM_VISION: ${SAYSO_LLM_VISION:-false}
      SAYSO_LLM_VISION_MODEL:
      SAYSO_REASONER:
      SAYSO_CAPTION_SKIP_FOR_VLM:
    ports:
      - "${SAYSO_PUBLISH_ADDR:-127.0.0.1}:8002:8002"

  reasoner:
    <<: *sayso-service
    command: ["serve", "reasoner", "--port", "8003"]
    environment:
      <<: *sayso-environment
      SAYSO_PORT: "8003"
      # Unset by default: the reasoner then picks the best local one. Set SAYSO_LLM_BASE_URL (any
      # OpenAI-compatible API) for hybrid; the key comes from the shell or .env, never this file.
      # With the optional llm service below (`--profile llm`): SAYSO_LLM_BASE_URL=http://llm:8080/v1.
      SAYSO_REASONER:
      SAYSO_LLM_BASE_URL:
      SAYSO_LLM_MODEL: ${SAYSO_LLM_MODEL:-gpt-4o-mini}
      SAYSO_LLM_API_KEY:
      # Vision (set SAYSO_LLM_VISION for perception too): the LLM sees the frame and the crop, or a model
      # of its own does (SAYSO_LLM_VISION_MODEL, on SAYSO_LLM_VISION_BASE_URL when it is another endpoint).
      SAYSO_LLM_VISION: ${SAYSO_LLM_VISION:-false}
      SAYSO_LLM_VISION_MODEL:
      SAYSO_LLM_VISION_BASE_URL:
      SAYSO_LLM_VISION_API_KEY:
    ports:
      - "${SAYSO_PUBLISH_ADDR:-127.0.0.1}:8003:8003"

  llm:
    # Optional (docker compose --profile llm up): llama.cpp's own OpenAI-compatible server on a GGUF
    # from the llm-models volume (put the file there as model.gguf, or set SAYSO_LLM_GGUF_FILE). The
    # reasoner uses it when SAYSO_LLM_BASE_URL=http://llm:8080/v1; while it is down, /readyz says so and
    # hybrid answers from its triage. Not built or run here (no Docker engine): `docker-compose config` only.
    image: ghcr.io/ggml-org/llama.cpp:server-b6000
    profiles: ["llm"]
    restart: unless-stopped
    init: true
    command: ["-m", "/models/${SAYSO_LLM_GGUF_FILE:-model.gguf}", "--host", "0.0.0.0", "--port", "8080",
              "-c", "4096", "--jinja"]
    volumes:
      - llm-models:/models:ro
    ports:
      - "${SAYSO_PUBLISH_ADDR:-127.0.0.1}:8080:8080"
    healthcheck:
      test: ["CMD", "curl", "-fsS", "http://127.0.0.1:8080/health"]
      interval: 15s
      timeout: 5s
      retries: 4
      start_period: 60s

  dispatcher:
    <<: *sayso-service
    command: ["serve", "dispatcher", "--port", "8004"]
    depends_on:
      - zenoh
      - mailpit
    environment:
      <<: *sayso-environment
      SAYSO_PORT: "8004"
      SAYSO_DB_PATH: /data/sayso.db
      SAYSO_SMTP_HOST: ${SAYSO_SMTP_HOST:-mailpit}
      SAYSO_SMTP_PORT: ${SAYSO_SMTP_PORT:-1025}
      SAYSO_SMTP_USERNAME:
      SAYSO_SMTP_PASSWORD:
      SAYSO_EMAIL_FROM: ${SAYSO_EMAIL_FROM:-sayso@sayso.local}
      SAYSO_EMAIL_REMOTE_TO: ${SAYSO_EMAIL_REMOTE_TO:-remote-monitor@sayso.local}
      SAYSO_EMAIL_COORDINATION_TO: ${SAYSO_EMAIL_COORDINATION_TO:-coordination@sayso.local}
      SAYSO_WEBHOOK_REMOTE_URL:
      SAYSO_COORDINATION_URL:
    volumes:
      - sayso-data:/data
    ports:
      - "${SAYSO_PUBLISH_ADDR:-127.0.0.1}:8004:8004"

  # --- profile ros2: a ROS 2 robot on this host, through zenoh-bridge-ros2dds (docs/ros2.md) ------------
  ros2-bridge:
    # The robot's DDS topics on this Zenoh network under its namespace (e.g. robot1/camera/image_raw),
    # and Sayso's hazard topics back into DDS. Host networking: DDS discovers the ROS 2 nodes by multicast
    # on the host's interfaces. A client of the router, through its published port.
    image: eclipse/zenoh-bridge-ros2dds:1.10.0
    profiles: ["ros2"]
    restart: unless-stopped
    init: true
    network_mode: host
    depends_on:
      - zenoh
    environment:
      ROS_DOMAIN_ID: ${ROS_DOMAIN_ID:-0}
      RUST_LOG: ${ZENOH_LOG:-info}
    command: ["--mode", "client", "--connect", "tcp/127.0.0.1:7447", "--no-multicast-scouting",
              "--namespace", "${SAYSO_ROS2_NAMESPACE:-/robot1}"]
    # No healthcheck: the image carries no HTTP client; edge-ros2's /readyz says when no frame arrives.

  edge-ros2:
    <<: *sayso-service
    profiles: ["ros2"]
    command: ["serve", "edge", "--port", "8005", "--source", "ros2:${SAYSO_ROS2_CAMERA:-/camera/image_raw/compressed}",
              "--robot", "${SAYSO_ROS2_ROBOT:-robot1}", "--fps", "${SAYSO_ROS2_FPS:-1}"]
    environment:
      <<: *sayso-environment
      SAYSO_PORT: "8005"
      SAYSO_CAM_MODEL: ${SAYSO_CAM_MODEL:-microsoft/resnet-18}
      SAYSO_ROS2_CONFIG: /etc/sayso/ros2/${SAYSO_ROS2_ROBOT:-robot1}.yaml
      SAYSO_ROS2_NAMESPACE: ${SAYSO_ROS2_NAMESPACE:-/robot1}
      SAYSO_ROS2_TRANSPORT: bridge
    volumes:
      - model-cache:/cache/huggingface
      - ./deploy/ros2:/etc/sayso/ros2:ro
    ports:
      - "${SAYSO_PUBLISH_ADDR:-127.0.0.1}:8005:8005"

  prometheus:
    image: prom/prometheus:v3.5.0
    restart: unless-stopped
    command:
      - --config.file=/etc/prometheus/prometheus.yml
      - --storage.tsdb.path=/prometheus
      - --storage.tsdb.retention.time=15d
      - --web.enable-lifecycle
    volumes:
      - ./deploy/prometheus:/etc/prometheus:ro
      - prometheus-data:/prometheus
    ports:
      - "${SAYSO_PUBLISH_ADDR:-127.0.0.1}:9090:9090"
    healthcheck:
      test: ["CMD", "wget", "-q", "--spider", "http://127.0.0.1:9090/-/ready"]
      interval: 15s
      timeout: 5s
      retries: 4
      start_period: 20s

  grafana:
    image: grafana/grafana:11.6.0
    restart: unless-stopped
    depends_on:
      - prometheus
    environment:
      GF_SECURITY_ADMIN_USER: ${GRAFANA_ADMIN_USER:-admin}
      GF_SECURITY_ADMIN_PASSWORD: ${GRAFANA_ADMIN_PASSWORD:-admin}
      GF_USERS_ALLOW_SIGN_UP: "false"
      GF_ANALYTICS_REPORTING_ENABLED: "false"
      GF_DASHBOARDS_DEFAULT_HOME_DASHBOARD_PATH: /var/lib/grafana/dashboards/sayso.json
    volumes:
      - ./deploy/grafana/provisioning:/etc/grafana/provisioning:ro
      - ./deploy/grafana/dashboards:/var/lib/grafana/dashboards:ro
      - grafana-data:/var/lib/grafana
    ports:
      - "${SAYSO_PUBLISH_ADDR:-127.0.0.1}:3000:3000"
    healthcheck:
      test: ["CMD", "wget", "-q", "--spider", "http://127.0.0.1:3000/api/health"]
      interval: 15s
      timeout: 5s
      retries: 4
      start_period: 30s

  mailpit:
    # Catches every e-mail the dispatcher sends (remote and coordination recipients); web UI on 8025.
    image: axllent/mailpit:v1.28.2
    restart: unless-stopped
    environment:
      MP_MAX_MESSAGES: "5000"
      MP_SMTP_AUTH_ACCEPT_ANY: "true"
      MP_SMTP_AUTH_ALLOW_INSECURE: "true"
    ports:
      - "${SAYSO_PUBLISH_ADDR:-127.0.0.1}:8025:8025"
    healthcheck:
      test: ["CMD", "/mailpit", "readyz"]
      interval: 15s
      timeout: 5s
      retries: 4
      start_period: 10s

volumes:
  sayso-data: {}       # the dispatcher's SQLite database: incidents, deliveries, the outbox
  model-cache: {}      # HF_HOME: BLIP, ResNet-18 and MiniLM weights, downloaded once
  llm-models: {}       # GGUF files for the optional llm service
  prometheus-data: {}
  grafana-data: {}
