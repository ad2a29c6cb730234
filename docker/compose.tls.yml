# Overlay: zenoh over TLS with client certificates and the router ACL (deploy/zenoh/router-tls-acl.json5).
#   deploy/zenoh/make-certs.sh deploy/zenoh/tls zenoh,localhost,<public name> robot-1
#   sudo chown -R 10001 deploy/zenoh/tls/services      # the services run as uid 10001
#   docker compose -f docker-compose.yml -f docker/compose.tls.yml up -d
# Robots then connect with SAYSO_ZENOH_CONNECT=tls/<public name>:7447 and their own certificate
# (docs/operations.md). Not exercised in CI beyond `docker-compose config`.
x-tls-client: &tls-client
  SAYSO_ZENOH_CONNECT: tls/zenoh:7447
  SAYSO_ZENOH_CONFIG_FILE: /etc/sayso/zenoh-client.json5

services:
  zenoh:
    command: ["-c", "/etc/zenoh/router-tls-acl.json5"]
  edge:
    environment: *tls-client
    volumes: &tls-volumes
      - ./deploy/zenoh/client-tls.json5:/etc/sayso/zenoh-client.json5:ro
      - ./deploy/zenoh/tls/services:/etc/sayso/tls:ro
  perception:
    environment: *tls-client
    volumes: *tls-volumes
  reasoner:
    environment: *tls-client
    volumes: *tls-volumes
  dispatcher:
    environment: *tls-client
    volumes: *tls-volumes
