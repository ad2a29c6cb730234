# Grafana data source for the compose stack. The fixed uid is what deploy/grafana/dashboards/sayso.json uses.
apiVersion: 1

datasources:
  - name: Prometheus
    uid: sayso-prometheus
    type: prometheus
    access: proxy
    url: http://prometheus:9090
    isDefault: true
    editable: false
    jsonData:
      timeInterval: 5s
