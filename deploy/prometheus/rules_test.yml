# Unit tests for rules.yml: `promtool test rules rules_test.yml` (scripts/check_deploy.sh runs it).
# Series notation: 'a+bxN' = start at a, add b per interval, N more samples.
# Histogram buckets are those of shared/metrics.py LATENCY_BUCKETS; the tests use the ones around T_max.
rule_files:
  - rules.yml

evaluation_interval: 1m

tests:
  # --- T_total p95 over T_max ------------------------------------------------------------------
  - name: latency budget exceeded when most decisions take 20-30 s
    interval: 1m
    input_series:
      # 60 decisions a minute, 10 under 15 s, the other 50 between 20 s and 30 s.
      - series: 'sayso_total_seconds_bucket{job="sayso",service="dispatcher",le="15.0"}'
        values: '0+10x20'
      - series: 'sayso_total_seconds_bucket{job="sayso",service="dispatcher",le="20.0"}'
        values: '0+10x20'
      - series: 'sayso_total_seconds_bucket{job="sayso",service="dispatcher",le="30.0"}'
        values: '0+60x20'
      - series: 'sayso_total_seconds_bucket{job="sayso",service="dispatcher",le="+Inf"}'
        values: '0+60x20'
    promql_expr_test:
      - expr: sayso:total_seconds:p95_5m
        eval_time: 10m
        exp_samples:
          # 95th of 60 = 57th, 47 into the 50 of (20, 30]: 20 + 10 * 47/50.
          - labels: 'sayso:total_seconds:p95_5m'
            value: 29.4
    alert_rule_test:
      # Pending, not yet firing: the breach must last 5 minutes (first evaluation with data: 1m).
      - alertname: SaysoLatencyBudgetExceeded
        eval_time: 4m
        exp_alerts: []
      - alertname: SaysoLatencyBudgetExceeded
        eval_time: 10m
        exp_alerts:
          - exp_labels:
              severity: critical
            exp_annotations:
              summary: "T_total p95 is 29.4s, over the T_max budget"
              description: >-
                The 95th percentile of capture-to-delivery latency (Eq. 14) has been above T_max for 5 minutes.
                Check the stage latency panel: a slow LLM (T_llm) or a backed-up captioner (T_caption).
                The T_max fallback should keep alerts flowing; see SaysoFallbackRateHigh.

  - name: latency budget kept when decisions take about 12 s (the paper's average)
    interval: 1m
    input_series:
      - series: 'sayso_total_seconds_bucket{job="sayso",service="dispatcher",le="10.0"}'
        values: '0+5x20'
      - series: 'sayso_total_seconds_bucket{job="sayso",service="dispatcher",le="15.0"}'
        values: '0+60x20'
      - series: 'sayso_total_seconds_bucket{job="sayso",service="dispatcher",le="20.0"}'
        values: '0+60x20'
      - series: 'sayso_total_seconds_bucket{job="sayso",service="dispatcher",le="+Inf"}'
        values: '0+60x20'
    alert_rule_test:
      - alertname: SaysoLatencyBudgetExceeded
        eval_time: 15m
        exp_alerts: []

  - name: no traffic is not a latency alert
    interval: 1m
    input_series:
      - series: 'sayso_total_seconds_bucket{job="sayso",service="dispatcher",le="20.0"}'
        values: '0x20'
      - series: 'sayso_total_seconds_bucket{job="sayso",service="dispatcher",le="+Inf"}'
        values: '0x20'
    alert_rule_test:
      - alertname: SaysoLatencyBudgetExceeded
        eval_time: 15m
        exp_alerts: []

  # --- fallback rate -------------------------------------------------------------------------------
  - name: fallback rate high when a quarter of decisions are fallbacks
    interval: 1m
    input_series:
      - series: 'sayso_decisions_total{job="sayso",service="dispatcher",criticality="High",source="llm"}'
        values: '0+30x30'
      - series: 'sayso_decisions_total{job="sayso",service="dispatcher",criticality="Medium",source="fallback"}'
        values: '0+10x30'
      - series: 'sayso_fallbacks_total{job="sayso",service="dispatcher",reason="timeout"}'
        values: '0+10x30'
    promql_expr_test:
      - expr: sayso:fallback_ratio:10m
        eval_time: 15m
        exp_samples:
          - labels: 'sayso:fallback_ratio:10m'
            value: 0.25
    alert_rule_test:
      - alertname: SaysoFallbackRateHigh
        eval_time: 8m
        exp_alerts: []
      - alertname: SaysoFallbackRateHigh
        eval_time: 25m
        exp_alerts:
          - exp_labels:
              severity: warning
            exp_annotations:
              summary: "25% of decisions come from the T_max fallback"
              description: >-
                More than 20% of decisions in the last 10 minutes were made by the conservative fallback,
                not the configured reasoner: the LLM or perception is too slow or unreachable.

  - name: occasional fallbacks do not alert
    interval: 1m
    input_series:
      - series: 'sayso_decisions_total{job="sayso",service="dispatcher",criticality="Low",source="rules"}'
        values: '0+19x30'
      - series: 'sayso_decisions_total{job="sayso",service="dispatcher",criticality="Low",source="fallback"}'
        values: '0+1x30'
      - series: 'sayso_fallbacks_total{job="sayso",service="dispatcher",reason="timeout"}'
        values: '0+1x30'
    alert_rule_test:
      - alertname: SaysoFallbackRateHigh
        eval_time: 25m
        exp_alerts: []

  # --- availability --------------------------------------------------------------------------------
  - name: a service that stops answering scrapes is down after a minute
    interval: 15s
    input_series:
      - series: 'up{job="sayso",service="perception",instance="perception:8002"}'
        values: '1 1 1 1 0 0 0 0 0 0 0 0'
      - series: 'up{job="sayso",service="edge",instance="edge:8001"}'
        values: '1 1 1 1 1 1 1 1 1 1 1 1'
    alert_rule_test:
      - alertname: SaysoServiceDown
        eval_time: 2m30s
        exp_alerts:
          - exp_labels:
              severity: critical
              job: sayso
              service: perception
              instance: perception:8002
            exp_annotations:
              summary: "Sayso perception (perception:8002) is down"
              description: Prometheus cannot scrape /metrics of the perception service.

  - name: hand-offs retried for minutes alert, a one-off retry does not
    interval: 1m
    input_series:
      # The edge retries observations about twice a second (router gone); perception retried once.
      - series: 'sayso_bus_retries_total{job="sayso",service="edge",topic="observation"}'
        values: '0+120x10'
      - series: 'sayso_bus_retries_total{job="sayso",service="perception",topic="scene"}'
        values: '0 1 1 1 1 1 1 1 1 1 1'
    alert_rule_test:
      - alertname: SaysoHandOffsRetrying
        eval_time: 8m
        exp_alerts:
          - exp_labels:
              severity: critical
              service: edge
              topic: observation
            exp_annotations:
              summary: "edge keeps retrying hand-offs on observation"
              description: >-
                Acknowledged messages are not being acknowledged: the next stage or the zenoh router is
                unreachable. Nothing is lost while the sender retries; check /readyz of both stages and the router.

  - name: a model that never loads is reported, a loaded one is not
    interval: 1m
    input_series:
      - series: 'sayso_model_ready{job="sayso",service="perception",model="captioner"}'
        values: '0x15'
      - series: 'sayso_model_ready{job="sayso",service="edge",model="cam"}'
        values: '0 0 1x13'
    alert_rule_test:
      - alertname: SaysoModelNotReady
        eval_time: 12m
        exp_alerts:
          - exp_labels:
              severity: warning
              job: sayso
              service: perception
              model: captioner
            exp_annotations:
              summary: "Model captioner on perception is not ready"
              description: >-
                The service runs degraded (see its /readyz). Usually weights that cannot be downloaded
                (HF_HUB_OFFLINE, no network, wrong SAYSO_CAPTIONER / SAYSO_CAM_MODEL).

  # --- delivery ------------------------------------------------------------------------------------
  - name: a dead-lettered e-mail alerts, moot dead letters and delivered ones do not
    interval: 1m
    input_series:
      - series: 'sayso_dead_letters_total{job="sayso",service="dispatcher",channel="email",reason="window"}'
        values: '0 0 0 0 0 1 1 1 1 1 1'
      - series: 'sayso_dead_letters_total{job="sayso",service="dispatcher",channel="alarm",reason="superseded"}'
        values: '0+2x10'
      - series: 'sayso_deliveries_total{job="sayso",service="dispatcher",channel="speech",status="delivered"}'
        values: '0+5x10'
    alert_rule_test:
      - alertname: SaysoDeliveriesDeadLettered
        eval_time: 3m
        exp_alerts: []
      - alertname: SaysoDeliveriesDeadLettered
        eval_time: 7m
        exp_alerts:
          - exp_labels:
              severity: critical
              channel: email
            exp_annotations:
              summary: "1 email deliveries dead-lettered in 10 minutes"
              description: >-
                A receiver refused alerts or stayed down for their whole retry window. They are kept in the
                outbox (GET /v1/incidents shows them, with last_error); fix the channel (SMTP, webhook,
                coordination URL), then POST /v1/deliveries/{id}/retry sends each with the same idempotency key.

  - name: queue depth near the shedding limit
    interval: 1m
    input_series:
      - series: 'sayso_queue_depth{job="sayso",service="dispatcher",queue="deliveries"}'
        values: '100 900 900 900 900 900'
      - series: 'sayso_queue_depth{job="sayso",service="perception",queue="captions"}'
        values: '3 3 3 3 3 3'
    alert_rule_test:
      - alertname: SaysoQueueDepthHigh
        eval_time: 4m
        exp_alerts:
          - exp_labels:
              severity: warning
              service: dispatcher
              queue: deliveries
            exp_annotations:
              summary: "Queue deliveries on dispatcher holds 900 items"
              description: >-
                Work is arriving faster than it is done. Near SAYSO_QUEUE_MAX the dispatcher sheds Low
                deliveries (recorded as suppressions with reason `shed`); add a perception replica or a GPU.
