# Loads every dashboard JSON under /var/lib/grafana/dashboards (deploy/grafana/dashboards, mounted read-only).
apiVersion: 1

providers:
  - name: sayso
    orgId: 1
    folder: Sayso
    type: file
    disableDeletion: true
    allowUiUpdates: false
    updateIntervalSeconds: 30
    options:
      path: /var/lib/grafana/dashboards
      foldersFromFilesStructure: false
