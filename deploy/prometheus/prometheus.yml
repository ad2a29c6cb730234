# Prometheus for the compose stack: scrapes the four Sayso services and evaluates rules.yml.
# Checked in CI by `promtool check config` (scripts/check_deploy.sh).
global:
  scrape_interval: 15s
  evaluation_interval: 15s
  external_labels:
    system: sayso

rule_files:
  - rules.yml

scrape_configs:
  - job_name: sayso
    metrics_path: /metrics
    scrape_interval: 5s
    # One target per service instance; the `service` label names it in alerts and on the dashboard.
    # The replicated services (deploy.replicas) are found by DNS: compose resolves a service name to
    # every replica's address. Outside compose, list each instance or use file_sd_configs.
    static_configs:
      - targets: ["edge:8001"]
        labels:
          service: edge
    dns_sd_configs:
      - names: ["perception"]
        type: A
        port: 8002
      - names: ["reasoner"]
        type: A
        port: 8003
      - names: ["dispatcher"]
        type: A
        port: 8004
    relabel_configs:
      # A replica found by DNS: its service is the name it was found by.
      - source_labels: [__meta_dns_name]
        regex: "(.+)"
        target_label: service

  - job_name: prometheus
    static_configs:
      - targets: ["127.0.0.1:9090"]
