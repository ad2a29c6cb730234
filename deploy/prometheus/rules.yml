# Alert rules for Sayso. Metric names and labels are those of shared/metrics.py
# (tests/deploy/test_dashboard.py checks that every name used here exists there).
#
# T_max: the alerts compare with 20 s, the default of SAYSO_T_MAX_S. If you change SAYSO_T_MAX_S, change
# the `sayso:t_max_seconds` recording rule below (one place; the alerts and the dashboard use it).
# Checked in CI by `promtool check rules` and unit-tested by `promtool test rules rules_test.yml`.
groups:
  - name: sayso-recording
    rules:
      # The latency budget, as a series the alerts can compare with.
      - record: sayso:t_max_seconds
        expr: vector(20)
      # p95 of T_total (Eq. 14: capture to first delivery) over 5 minutes.
      - record: sayso:total_seconds:p95_5m
        expr: histogram_quantile(0.95, sum by (le) (rate(sayso_total_seconds_bucket[5m])))
      # Share of decisions made by the T_max fallback over 10 minutes.
      - record: sayso:fallback_ratio:10m
        expr: >-
          sum(rate(sayso_fallbacks_total[10m]))
          / sum(rate(sayso_decisions_total[10m]))

  - name: sayso-latency-budget
    rules:
      - alert: SaysoLatencyBudgetExceeded
        # NaN (no decisions in the window) compares false: silence means no traffic, not compliance.
        expr: sayso:total_seconds:p95_5m > on() group_left() sayso:t_max_seconds
        for: 5m
        labels:
          severity: critical
        annotations:
          summary: "T_total p95 is {{ $value | humanizeDuration }}, over the T_max budget"
          description: >-
            The 95th percentile of capture-to-delivery latency (Eq. 14) has been above T_max for 5 minutes.
            Check the stage latency panel: a slow LLM (T_llm) or a backed-up captioner (T_caption).
            The T_max fallback should keep alerts flowing; see SaysoFallbackRateHigh.

      - alert: SaysoFallbackRateHigh
        expr: sayso:fallback_ratio:10m > 0.2
        for: 10m
        labels:
          severity: warning
        annotations:
          summary: "{{ $value | humanizePercentage }} of decisions come from the T_max fallback"
          description: >-
            More than 20% of decisions in the last 10 minutes were made by the conservative fallback,
            not the configured reasoner: the LLM or perception is too slow or unreachable.

  - name: sayso-availability
    rules:
      - alert: SaysoServiceDown
        expr: up{job="sayso"} == 0
        for: 1m
        labels:
          severity: critical
        annotations:
          summary: "Sayso {{ $labels.service }} ({{ $labels.instance }}) is down"
          description: Prometheus cannot scrape /metrics of the {{ $labels.service }} service.

      - alert: SaysoBusDisconnected
        expr: sayso_bus_connected{job="sayso"} == 0
        for: 2m
        labels:
          severity: critical
        annotations:
          summary: "Sayso {{ $labels.service }} has no zenoh session"
          description: >-
            The service is up but its zenoh session is not open: observations and decisions do not
            flow. Check the router (docker compose logs zenoh) and SAYSO_ZENOH_CONNECT.

      - alert: SaysoHandOffsRetrying
        # A client session stays "open" while its router is gone (sayso_bus_connected stays 1), so a
        # router lost after start shows here: acknowledged hand-offs that keep being retried.
        expr: sum by (service, topic) (rate(sayso_bus_retries_total{job="sayso"}[5m])) > 0.5
        for: 2m
        labels:
          severity: critical
        annotations:
          summary: "{{ $labels.service }} keeps retrying hand-offs on {{ $labels.topic }}"
          description: >-
            Acknowledged messages are not being acknowledged: the next stage or the zenoh router is
            unreachable. Nothing is lost while the sender retries; check /readyz of both stages and the router.

      - alert: SaysoModelNotReady
        # Models load in the background; BLIP-base takes a while on a first start (download + load).
        expr: sayso_model_ready == 0
        for: 10m
        labels:
          severity: warning
        annotations:
          summary: "Model {{ $labels.model }} on {{ $labels.service }} is not ready"
          description: >-
            The service runs degraded (see its /readyz). Usually weights that cannot be downloaded
            (HF_HUB_OFFLINE, no network, wrong SAYSO_CAPTIONER / SAYSO_CAM_MODEL).

  - name: sayso-delivery
    rules:
      - alert: SaysoDeliveriesDeadLettered
        # Given up for a reason someone must fix (a receiver refusing, or down for a whole retry window);
        # moot ones (resolved, superseded, acknowledged) and overload (shed) are not paged.
        expr: >-
          sum by (channel) (increase(sayso_dead_letters_total{reason=~"refused|window|attempts|unroutable"}[10m]))
          > 0
        labels:
          severity: critical
        annotations:
          summary: "{{ $value | humanize }} {{ $labels.channel }} deliveries dead-lettered in 10 minutes"
          description: >-
            A receiver refused alerts or stayed down for their whole retry window. They are kept in the
            outbox (GET /v1/incidents shows them, with last_error); fix the channel (SMTP, webhook,
            coordination URL), then POST /v1/deliveries/{id}/retry sends each with the same idempotency key.

      - alert: SaysoQueueDepthHigh
        # 800 = 80% of SAYSO_QUEUE_MAX (default 1000), above which Low deliveries are shed.
        expr: max by (queue, service) (sayso_queue_depth) > 800
        for: 2m
        labels:
          severity: warning
        annotations:
          summary: "Queue {{ $labels.queue }} on {{ $labels.service }} holds {{ $value }} items"
          description: >-
            Work is arriving faster than it is done. Near SAYSO_QUEUE_MAX the dispatcher sheds Low
            deliveries (recorded as suppressions with reason `shed`); add a perception replica or a GPU.
