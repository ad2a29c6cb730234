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
    # One target per service; the `service` label names it in alerts and on the dashboard.
    # Outside compose (several hosts, replicas), list each instance here or use file_sd_configs.
    static_configs:
      - targets: ["edge:8001"]
        labels:
          service: edge
      - targets: ["perception:8002"]
        labels:
          service: perception
      - targets: ["reasoner:8003"]
        labels:
          service: reasoner
      - targets: ["dispatcher:8004"]
        labels:
          service: dispatcher

  - job_name: prometheus
    static_configs:
      - targets: ["127.0.0.1:9090"]
