# Overlay: run perception (BLIP) on an NVIDIA GPU with the image of docker/Dockerfile.cuda.
#   docker compose -f docker-compose.yml -f docker/compose.cuda.yml up -d --build
# Needs the NVIDIA Container Toolkit. Not exercised in CI beyond `docker-compose config`.
services:
  perception:
    image: sayso-perception:cuda
    build:
      context: .   # relative to the project directory (where docker-compose.yml is)
      dockerfile: docker/Dockerfile.cuda
    environment:
      SAYSO_DEVICE: cuda
      # Bigger batches pay off on a GPU (SAYSO_CAPTION_BATCH_SIZE, up to 64).
      SAYSO_CAPTION_BATCH_SIZE: ${SAYSO_CAPTION_BATCH_SIZE:-16}
    deploy:
      resources:
        reservations:
          devices:
            - driver: nvidia
              count: 1
              capabilities: [gpu]
