# Frozen default gains of every law (empty = each law's documented starting point).
# Written by `pkblc-study tune config/tuning.yaml`; the log is docs/tuning_log.md.
gains: {}
