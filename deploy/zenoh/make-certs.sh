#!/usr/bin/env bash
# Make a small CA and the certificates for zenoh TLS with client certificates (router-tls-acl.json5).
#
#   deploy/zenoh/make-certs.sh [OUT_DIR] [ROUTER_NAMES] [ROBOT_ID...]
#   deploy/zenoh/make-certs.sh deploy/zenoh/tls zenoh,localhost,sayso.example.org robot-1 robot-2
#
# OUT_DIR (default deploy/zenoh/tls) receives
#   ca.pem ca-key.pem                   the CA; keep ca-key.pem offline in production
#   router.pem router-key.pem           the router; SAN = ROUTER_NAMES (DNS names or IPs, comma-separated)
#   services/{ca,client,client-key}.pem CN=sayso-services, for the compose services
#   robots/<id>/{ca,client,client-key}.pem  CN=<id>, one per robot, for its edge
# An existing CA is reused, so running it again with a new robot id only adds that robot.
# Needs openssl. Keys are written mode 600; never commit them (the folder has its own .gitignore).
set -euo pipefail

OUT="${1:-deploy/zenoh/tls}"
NAMES="${2:-zenoh,localhost,127.0.0.1}"
shift $(( $# > 2 ? 2 : $# ))
DAYS="${SAYSO_CERT_DAYS:-365}"

command -v openssl >/dev/null || { echo "make-certs: openssl is needed" >&2; exit 1; }
mkdir -p "$OUT"
umask 077
printf '*\n!.gitignore\n' > "$OUT/.gitignore"

san_of() {  # "a,b,1.2.3.4" -> "DNS:a,DNS:b,IP:1.2.3.4"
  local out="" item
  IFS=',' read -ra items <<< "$1"
  for item in "${items[@]}"; do
    if [[ "$item" =~ ^[0-9.]+$ || "$item" == *:* ]]; then out+="IP:$item,"; else out+="DNS:$item,"; fi
  done
  printf '%s' "${out%,}"
}

if [ ! -f "$OUT/ca.pem" ]; then
  openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -days "$DAYS" \
    -subj "/CN=sayso-zenoh-ca" -keyout "$OUT/ca-key.pem" -out "$OUT/ca.pem" 2>/dev/null
  echo "make-certs: new CA in $OUT/ca.pem"
fi

issue() {  # DIR FILE_STEM CN SAN
  local dir="$1" stem="$2" cn="$3" san="$4" ext
  mkdir -p "$dir"
  ext="$(mktemp)"
  printf 'subjectAltName=%s\nbasicConstraints=CA:FALSE\nkeyUsage=digitalSignature\nextendedKeyUsage=serverAuth,clientAuth\n' \
    "$san" > "$ext"
  openssl req -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -subj "/CN=$cn" \
    -keyout "$dir/$stem-key.pem" -out "$dir/$stem.csr" 2>/dev/null
  openssl x509 -req -in "$dir/$stem.csr" -CA "$OUT/ca.pem" -CAkey "$OUT/ca-key.pem" -CAcreateserial \
    -days "$DAYS" -extfile "$ext" -out "$dir/$stem.pem" 2>/dev/null
  rm -f "$dir/$stem.csr" "$ext"
  chmod 644 "$dir/$stem.pem"
  echo "make-certs: $dir/$stem.pem (CN=$cn)"
}

issue "$OUT" router zenoh "$(san_of "$NAMES")"
issue "$OUT/services" client sayso-services "DNS:sayso-services"
cp "$OUT/ca.pem" "$OUT/services/ca.pem" && chmod 644 "$OUT/services/ca.pem"
for robot in "$@"; do
  [[ "$robot" =~ ^[A-Za-z0-9_-]{1,64}$ ]] || { echo "make-certs: bad robot id '$robot'" >&2; exit 2; }
  issue "$OUT/robots/$robot" client "$robot" "DNS:$robot"
  cp "$OUT/ca.pem" "$OUT/robots/$robot/ca.pem" && chmod 644 "$OUT/robots/$robot/ca.pem"
done
chmod 644 "$OUT/ca.pem"
